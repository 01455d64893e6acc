//! Assembling an `.ssp` archive from an `.ssd`, the `.ssv` files it binds and the FMUs of its
//! components, written atomically.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::super::error::SystemError;
use super::super::{find_fmu, resolve_source, LoadOptions};
use super::files::{inside_archive, member_name, Files};
use super::ssd::{parse_ssd, Refs};
use super::SSD_NAME;

/// Assemble an `.ssp` archive: `ssd` (a `.ssd` file, or a directory holding
/// `SystemStructure.ssd`) is stored as `SystemStructure.ssd` at the root, with each component's
/// parameter values and the OSP step annotations added for other SSP tools
/// ([`super::super::ssp_export`]); every `.ssv` it binds
/// is stored under its relative path; every component's FMU is stored under its `source` path
/// (e.g. `resources/barge_motion.fmu`), taken from beside the `.ssd` if there, else from
/// `fmu_dir` by file name (the packaged `target/fmu/<id>.fmu`). Written atomically to `out`.
///
/// Example (the salvage system with the packaged FMUs):
/// `pack("examples/salvage/SystemStructure.ssd", "target/fmu", "target/salvage.ssp")`.
pub fn pack(
    ssd: impl AsRef<Path>,
    fmu_dir: impl AsRef<Path>,
    out: impl AsRef<Path>,
) -> Result<PathBuf, SystemError> {
    let ssd = ssd.as_ref();
    let ssd = if ssd.is_dir() {
        ssd.join(SSD_NAME)
    } else {
        ssd.to_path_buf()
    };
    let (fmu_dir, out) = (fmu_dir.as_ref(), out.as_ref());
    let file = ssd.display().to_string();
    let text = fs::read_to_string(&ssd).map_err(|e| SystemError::Io {
        file: file.clone(),
        source: e,
    })?;
    let dir = ssd
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let opts = LoadOptions {
        fmu_dirs: vec![fmu_dir.to_path_buf()],
        require_fmus: false,
    };
    let files = Files::Dir {
        dir: dir.clone(),
        archive: None,
    };
    let (loaded, refs) = parse_ssd(&file, &text, &files, &opts, ssd.clone())?;
    // parameters on each component, OSP step annotations (super::super::ssp_export)
    let packed = super::super::ssp_export::packed_ssd(&file, &text, &loaded)?;
    let w = Packer {
        file,
        dir,
        opts,
        out_s: out.display().to_string(),
    };
    w.write(out, &packed, &refs)
}

/// What writing the archive needs to know.
struct Packer {
    /// The `.ssd`, for messages.
    file: String,
    /// Where its relative references resolve.
    dir: PathBuf,
    opts: LoadOptions,
    /// The archive written, for messages.
    out_s: String,
}

type Writer = zip::ZipWriter<tempfile::NamedTempFile>;

impl Packer {
    fn wio(&self, e: std::io::Error) -> SystemError {
        SystemError::Io {
            file: self.out_s.clone(),
            source: e,
        }
    }

    fn wzip(&self, e: zip::result::ZipError) -> SystemError {
        self.wio(std::io::Error::other(e))
    }

    /// Write the archive to an exclusive temporary file (O_EXCL, random name, never a symlink
    /// followed) in the destination's directory, renamed over `out` at the end.
    fn write(&self, out: &Path, packed: &str, refs: &Refs) -> Result<PathBuf, SystemError> {
        let out_dir = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".sahc-pack-")
            .suffix(".tmp")
            .tempfile_in(&out_dir)
            .map_err(|e| self.wio(e))?;
        let tmp_path = tmp.path().to_path_buf();
        crate::scratch::register_file(&tmp_path);
        let result = (|| {
            let mut zw = zip::ZipWriter::new(tmp);
            self.add(&mut zw, SSD_NAME, packed.as_bytes(), true)?;
            self.add_members(&mut zw, refs)?;
            let tmp = zw.finish().map_err(|e| self.wzip(e))?;
            tmp.persist(out).map_err(|e| self.wio(e.error))?;
            Ok(())
        })();
        crate::scratch::unregister_file(&tmp_path);
        result.map(|()| out.to_path_buf())
    }

    /// Store `data` as member `name`, deflated or stored.
    fn add(
        &self,
        zw: &mut Writer,
        name: &str,
        data: &[u8],
        deflate: bool,
    ) -> Result<(), SystemError> {
        let method = if deflate {
            zip::CompressionMethod::Deflated
        } else {
            zip::CompressionMethod::Stored
        };
        let opts = zip::write::SimpleFileOptions::default().compression_method(method);
        zw.start_file(name, opts).map_err(|e| self.wzip(e))?;
        zw.write_all(data).map_err(|e| self.wio(e))
    }

    /// Every `.ssv` the description binds, then every component's FMU, once each.
    fn add_members(&self, zw: &mut Writer, refs: &Refs) -> Result<(), SystemError> {
        let mut done = std::collections::BTreeSet::new();
        for src in &refs.ssvs {
            let name = member_name(src);
            if !inside_archive(&name) {
                return Err(SystemError::Schema {
                    file: self.file.clone(),
                    line: 1,
                    element: "ssd:ParameterBinding".into(),
                    message: format!(
                        "source=\"{src}\": expected a path inside the archive (relative, no ..)"
                    ),
                });
            }
            if done.insert(name.clone()) {
                let path = resolve_source(&self.dir, src);
                let data = fs::read(&path).map_err(|e| SystemError::Io {
                    file: path.display().to_string(),
                    source: e,
                })?;
                self.add(zw, &name, &data, true)?;
            }
        }
        for (instance, src, line) in &refs.fmus {
            let name = member_name(src);
            if !inside_archive(&name) {
                return Err(SystemError::Schema {
                    file: self.file.clone(),
                    line: *line,
                    element: "ssd:Component".into(),
                    message: format!("component {instance}: source=\"{src}\": expected a path inside the archive (relative, no ..)"),
                });
            }
            if done.insert(name.clone()) {
                let data = self.fmu_bytes(instance, src, *line)?;
                self.add(zw, &name, &data, false)?;
            }
        }
        Ok(())
    }

    /// The bytes of the FMU component `instance` names with `src`.
    fn fmu_bytes(&self, instance: &str, src: &str, line: usize) -> Result<Vec<u8>, SystemError> {
        let path = find_fmu(&self.dir, src, &self.opts).ok_or_else(|| SystemError::MissingFmu {
            file: self.file.clone(),
            line,
            instance: instance.to_string(),
            source_attr: src.to_string(),
            path: resolve_source(&self.dir, src),
            searched: self.opts.fmu_dirs.clone(),
        })?;
        fs::read(&path).map_err(|e| SystemError::Io {
            file: path.display().to_string(),
            source: e,
        })
    }
}
