//! Where an `.ssd`'s relative references (FMUs, `.ssv` files) are looked up: beside the
//! `.ssd`, in an unpacked archive, or among an archive's members held in memory; and the rule
//! that an archive's FMUs are its own members.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::super::{find_fmu, resolve_source, LoadOptions};

/// Where the `.ssd`'s relative references (FMUs, `.ssv`) are looked up.
pub(super) enum Files {
    /// A directory: the `.ssd`'s own, or an unpacked archive (then `archive` labels messages).
    Dir {
        dir: PathBuf,
        archive: Option<String>,
    },
    /// Members of an archive held in memory (structure-only reading: no FMU is unpacked).
    Zip {
        archive: PathBuf,
        label: String,
        members: BTreeMap<String, Vec<u8>>,
    },
}

/// The archive member a `source` names: `file:` and leading `./` removed, `\\` as `/`.
pub(super) fn member_name(src: &str) -> String {
    let s = src.strip_prefix("file:").unwrap_or(src).replace('\\', "/");
    let mut s = s.as_str();
    while let Some(r) = s.strip_prefix("./") {
        s = r;
    }
    s.to_string()
}

/// Does member name `name` stay inside the archive (relative, no `..`)?
pub(super) fn inside_archive(name: &str) -> bool {
    !name.starts_with('/') && !name.split('/').any(|s| s == "..")
}

impl Files {
    /// How messages name the file `src`.
    pub(super) fn label(&self, src: &str) -> String {
        match self {
            Files::Dir { dir, archive: None } => resolve_source(dir, src).display().to_string(),
            Files::Dir {
                archive: Some(a), ..
            } => format!("{a}!{}", member_name(src)),
            Files::Zip { label, .. } => format!("{label}!{}", member_name(src)),
        }
    }

    /// The path `src` names (for messages and [`LoadOptions::require_fmus`] off).
    pub(super) fn path(&self, src: &str) -> PathBuf {
        match self {
            Files::Dir { dir, .. } => resolve_source(dir, src),
            Files::Zip { archive, .. } => archive.join(member_name(src)),
        }
    }

    /// The text of the file `src` (bounded by [`crate::input::MAX_TEXT_BYTES`]).
    pub(super) fn read(&self, src: &str) -> std::io::Result<String> {
        match self {
            Files::Dir { dir, .. } => {
                crate::input::read_text(&resolve_source(dir, src), crate::input::MAX_TEXT_BYTES)
            }
            Files::Zip { members, .. } => match members.get(&member_name(src)) {
                Some(b) => String::from_utf8(b.clone()).map_err(|e| {
                    std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string())
                }),
                None => Err(std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "no such member in the archive",
                )),
            },
        }
    }

    /// An archive's FMU must be one of its members unless the policy allows otherwise.
    pub(super) fn confined(&self, src: &str) -> Result<(), String> {
        let in_archive = matches!(
            self,
            Files::Zip { .. }
                | Files::Dir {
                    archive: Some(_),
                    ..
                }
        );
        if !in_archive || crate::archive::policy().allow_external_fmus {
            return Ok(());
        }
        let name = member_name(src);
        if name.is_empty() || src.starts_with("file://") || !inside_archive(&name) {
            return Err(format!(
                "source=\"{src}\": expected a member of the archive (a relative path without ..); sahc-master --allow-external-fmus accepts FMUs outside it"
            ));
        }
        Ok(())
    }

    /// The FMU's path; `None` if it must exist and does not.
    pub(super) fn fmu(&self, src: &str, opts: &LoadOptions) -> Option<PathBuf> {
        match self {
            Files::Dir {
                dir,
                archive: Some(_),
            } if !crate::archive::policy().allow_external_fmus => {
                // Only the member itself: no search by name in other directories.
                let p = dir.join(member_name(src));
                if p.is_file() || !opts.require_fmus {
                    Some(super::super::absolute(&p))
                } else {
                    None
                }
            }
            Files::Dir { dir, .. } => match find_fmu(dir, src, opts) {
                Some(p) => Some(p),
                None if !opts.require_fmus => {
                    Some(super::super::absolute(&resolve_source(dir, src)))
                }
                None => None,
            },
            Files::Zip { archive, .. } => {
                Some(super::super::absolute(&archive.join(member_name(src))))
            }
        }
    }
}
