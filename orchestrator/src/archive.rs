//! Bounded, streaming extraction of zip archives (`.ssp`, `.fmu`) into the private scratch
//! directory ([`crate::scratch`]), and the process-wide policy for archives.
//!
//! An archive comes from someone else: its member count, its uncompressed size and its
//! compression ratio are limited ([`ArchiveLimits`], defaults in the orchestrator README,
//! raised with `sahc-master --archive-limits`), and so is what all archives unpacked at one
//! time hold together. Sizes are counted while the bytes are written (a zip header may
//! lie), members are copied in blocks (never read whole into memory), a member whose path
//! leaves the archive, a symbolic link and a member given twice are refused.

use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::RwLock;

/// Limits on what one archive may unpack to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArchiveLimits {
    /// Most uncompressed bytes of one archive (all members together).
    pub max_bytes: u64,
    /// Most members in one archive (directories included).
    pub max_entries: usize,
    /// Largest ratio uncompressed / compressed of a member of at least [`RATIO_MIN_BYTES`].
    pub max_ratio: u64,
    /// Most bytes that all archives unpacked at one time hold together (an `.ssp`, the
    /// FMUs it carries and every other FMU loaded by the process).
    pub max_live_bytes: u64,
}

/// Members smaller than this are not subject to [`ArchiveLimits::max_ratio`] (a short text
/// file of spaces compresses 100:1 and harms no one).
pub const RATIO_MIN_BYTES: u64 = 1 << 20;

impl Default for ArchiveLimits {
    /// 64 MiB per archive, 4096 members, 200:1, 160 MiB at one time: the project's largest
    /// FMU unpacks to about 3 MB; an interrupted or hostile run stays below 200 MB of
    /// temporary disk.
    fn default() -> Self {
        DEFAULT_LIMITS
    }
}

const DEFAULT_LIMITS: ArchiveLimits = ArchiveLimits {
    max_bytes: 64 << 20,
    max_entries: 4096,
    max_ratio: 200,
    max_live_bytes: 160 << 20,
};

/// What the master accepts from archives and system files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Policy {
    pub limits: ArchiveLimits,
    /// Let an `.ssp`'s components name FMUs outside the archive (an absolute path, `..`, or
    /// a file found by name in `SAHC_FMU_DIR`). Off by default: an archive is self-contained.
    pub allow_external_fmus: bool,
}

static POLICY: RwLock<Policy> = RwLock::new(Policy {
    limits: DEFAULT_LIMITS,
    allow_external_fmus: false,
});

/// The policy in force.
pub fn policy() -> Policy {
    *POLICY.read().unwrap_or_else(|p| p.into_inner())
}

/// Replace the policy (the binary does it once from its flags).
pub fn set_policy(p: Policy) {
    *POLICY.write().unwrap_or_else(|e| e.into_inner()) = p;
}

impl ArchiveLimits {
    /// Apply `key=value[,key=value...]` with keys `bytes`, `entries`, `ratio`, `live`; sizes
    /// take a K, M or G suffix (powers of 1024). Limits may be raised or lowered.
    pub fn parse_overrides(&self, spec: &str) -> Result<ArchiveLimits, String> {
        let mut l = *self;
        for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| format!("archive limit {item:?}: expected key=value"))?;
            let bad = || {
                format!("archive limit {k}={v:?}: expected a positive integer (K, M, G suffix for sizes)")
            };
            match k.trim() {
                "bytes" => l.max_bytes = parse_size(v).ok_or_else(bad)?,
                "live" => l.max_live_bytes = parse_size(v).ok_or_else(bad)?,
                "entries" => {
                    l.max_entries = v.trim().parse().ok().filter(|&n| n > 0).ok_or_else(bad)?
                }
                "ratio" => {
                    l.max_ratio = v.trim().parse().ok().filter(|&n| n > 0).ok_or_else(bad)?
                }
                other => {
                    return Err(format!(
                        "archive limit {other:?}: expected bytes, entries, ratio or live"
                    ))
                }
            }
        }
        Ok(l)
    }
}

fn parse_size(s: &str) -> Option<u64> {
    let s = s.trim();
    let (num, shift) = match s.chars().last()? {
        'K' | 'k' => (&s[..s.len() - 1], 10),
        'M' | 'm' => (&s[..s.len() - 1], 20),
        'G' | 'g' => (&s[..s.len() - 1], 30),
        _ => (s, 0),
    };
    let n: u64 = num.trim().parse().ok()?;
    let v = n.checked_mul(1u64 << shift)?;
    (v > 0).then_some(v)
}

/// Bytes held by all [`Extracted`] directories alive now.
static LIVE: AtomicU64 = AtomicU64::new(0);

/// Bytes unpacked by this process and not yet removed.
pub fn live_bytes() -> u64 {
    LIVE.load(Ordering::Relaxed)
}

/// An unpacked archive: a directory below the scratch directory, removed when dropped.
pub struct Extracted {
    dir: Option<tempfile::TempDir>,
    bytes: u64,
}

impl Extracted {
    pub fn path(&self) -> &Path {
        self.dir.as_ref().map(|d| d.path()).unwrap_or(Path::new(""))
    }
    /// Uncompressed bytes written.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }
    /// Keep the directory until the scratch directory is removed (its bytes stay counted).
    pub fn keep(mut self) -> PathBuf {
        self.bytes = 0;
        match self.dir.take() {
            Some(d) => d.keep(),
            None => PathBuf::new(),
        }
    }
}

impl Drop for Extracted {
    fn drop(&mut self) {
        LIVE.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

/// Why an archive could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// Not readable, or not a regular file (a FIFO would block the open).
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Not a zip file.
    #[error("{0}")]
    Zip(#[from] zip::result::ZipError),
}

/// Open the archive at `path` for reading: a regular file only (a FIFO would block the open).
pub fn open(path: &Path) -> Result<zip::ZipArchive<std::io::BufReader<std::fs::File>>, OpenError> {
    if !std::fs::metadata(path)?.is_file() {
        return Err(OpenError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    let f = std::fs::File::open(path)?;
    Ok(zip::ZipArchive::new(std::io::BufReader::new(f))?)
}

/// Refuse an archive of more than [`ArchiveLimits::max_entries`] members.
pub fn check_entries(members: usize, limits: &ArchiveLimits) -> Result<(), String> {
    if members > limits.max_entries {
        return Err(format!(
            "{} members, at most {} accepted (sahc-master --archive-limits entries=N raises the limit)",
            members, limits.max_entries
        ));
    }
    Ok(())
}

/// Unpack `zip` into a new directory (`prefix` + random) below the scratch directory, within
/// `limits`. On error nothing is left behind. Messages name the member (the caller names the
/// archive).
pub fn extract<R: Read + Seek>(
    zip: &mut zip::ZipArchive<R>,
    prefix: &str,
    limits: &ArchiveLimits,
) -> Result<Extracted, String> {
    check_entries(zip.len(), limits)?;
    let dir = crate::scratch::subdir(prefix)
        .map_err(|e| format!("cannot create a private unpack directory: {e}"))?;
    let mut out = Extracted {
        dir: Some(dir),
        bytes: 0,
    };
    let root = out.path().to_path_buf();
    unpack_members(zip, &root, limits, &mut out.bytes)?;
    Ok(out)
}

/// Unpack `zip` into the existing directory `dir`, which the caller owns, with the same
/// guards and limits as [`extract`]; the number of bytes written. On error, what was written
/// stays in `dir`. The bytes count towards [`ArchiveLimits::max_live_bytes`] only while
/// unpacking.
pub fn extract_to<R: Read + Seek>(
    zip: &mut zip::ZipArchive<R>,
    dir: &Path,
    limits: &ArchiveLimits,
) -> Result<u64, String> {
    check_entries(zip.len(), limits)?;
    // counts the bytes as live until it is dropped, on success and on error
    let mut counted = Extracted {
        dir: None,
        bytes: 0,
    };
    unpack_members(zip, dir, limits, &mut counted.bytes)?;
    Ok(counted.bytes)
}

/// Write every member of `zip` below `dir`, adding the bytes written to `bytes` and to the
/// live count as they are written.
fn unpack_members<R: Read + Seek>(
    zip: &mut zip::ZipArchive<R>,
    dir: &Path,
    limits: &ArchiveLimits,
    bytes: &mut u64,
) -> Result<(), String> {
    for i in 0..zip.len() {
        let mut m = zip.by_index(i).map_err(|e| format!("member #{i}: {e}"))?;
        let name = m.name().to_string();
        let Some(rel) = m.enclosed_name() else {
            return Err(format!("member {name:?}: path leaves the archive"));
        };
        if m.unix_mode()
            .is_some_and(|mode| mode & 0o170000 == 0o120000)
        {
            return Err(format!("member {name:?}: symbolic links are not accepted"));
        }
        let dest = dir.join(rel);
        let ioe =
            |e: std::io::Error| format!("member {name:?}: cannot write {}: {e}", dest.display());
        if m.is_dir() {
            std::fs::create_dir_all(&dest).map_err(ioe)?;
            continue;
        }
        if let Some(p) = dest.parent() {
            std::fs::create_dir_all(p).map_err(ioe)?;
        }
        write_member(&mut m, &name, &dest, limits, bytes)?;
    }
    Ok(())
}

/// Copy one file member to `dest` (a new file), at most as many bytes as the limits leave.
fn write_member<R: Read>(
    m: &mut zip::read::ZipFile<'_, R>,
    name: &str,
    dest: &Path,
    limits: &ArchiveLimits,
    bytes: &mut u64,
) -> Result<(), String> {
    let ioe = |e: std::io::Error| format!("member {name:?}: cannot write {}: {e}", dest.display());
    let left_archive = limits.max_bytes - (*bytes).min(limits.max_bytes);
    let left_live = limits
        .max_live_bytes
        .saturating_sub(LIVE.load(Ordering::Relaxed));
    let by_ratio = limits
        .max_ratio
        .saturating_mul(m.compressed_size().max(1))
        .max(RATIO_MIN_BYTES);
    let bound = left_archive.min(left_live).min(by_ratio);
    let mut w = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(dest)
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                format!("member {name:?} is given twice")
            } else {
                ioe(e)
            }
        })?;
    let written = std::io::copy(&mut (&mut *m).take(bound.saturating_add(1)), &mut w)
        .map_err(|e| format!("member {name:?}: {e}"))?;
    w.flush().map_err(ioe)?;
    *bytes += written.min(bound);
    LIVE.fetch_add(written.min(bound), Ordering::Relaxed);
    if written <= bound {
        return Ok(());
    }
    Err(if bound == by_ratio {
        format!(
            "member {name:?}: inflates {}:1 or more (compressed {} bytes), at most {}:1 accepted (--archive-limits ratio=N raises the limit)",
            limits.max_ratio,
            m.compressed_size(),
            limits.max_ratio
        )
    } else if bound == left_archive {
        format!(
            "member {name:?}: the archive unpacks to more than {} bytes (--archive-limits bytes=N raises the limit)",
            limits.max_bytes
        )
    } else {
        format!(
            "member {name:?}: the archives unpacked at one time would hold more than {} bytes (--archive-limits live=N raises the limit)",
            limits.max_live_bytes
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_parse_sizes_and_refuse_unknown_keys() {
        let l = ArchiveLimits::default()
            .parse_overrides("bytes=2G, entries=10,ratio=5,live=3M")
            .unwrap();
        assert_eq!(l.max_bytes, 2 << 30);
        assert_eq!(l.max_entries, 10);
        assert_eq!(l.max_ratio, 5);
        assert_eq!(l.max_live_bytes, 3 << 20);
        assert!(ArchiveLimits::default().parse_overrides("size=1").is_err());
        assert!(ArchiveLimits::default().parse_overrides("bytes=0").is_err());
        assert!(ArchiveLimits::default()
            .parse_overrides("bytes=99999999999G")
            .is_err());
    }
}
