//! Reading an `.ssp` archive: unpacked (once per content and process, within
//! [`crate::archive`]'s limits) when its FMUs are wanted, else only its `.ssd` and `.ssv`
//! members read into memory.

use std::collections::BTreeMap;
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

use super::super::error::SystemError;
use super::super::{LoadOptions, Loaded};
use super::files::{member_name, Files};
use super::ssd::parse_ssd;
use super::SSD_NAME;

fn archive_err(file: &str, message: String) -> SystemError {
    SystemError::Archive {
        file: file.to_string(),
        message,
    }
}

/// Open an archive for reading: a regular file only (a FIFO would block the open).
fn open_archive(
    file: &str,
    path: &Path,
) -> Result<zip::ZipArchive<std::io::BufReader<fs::File>>, SystemError> {
    crate::archive::open(path).map_err(|e| match e {
        crate::archive::OpenError::Io(e) => SystemError::Io {
            file: file.to_string(),
            source: e,
        },
        crate::archive::OpenError::Zip(e) => {
            archive_err(file, format!("not a readable zip file: {e}"))
        }
    })
}

/// SHA-256 of a file, read in blocks.
fn sha256_file(path: &Path) -> std::io::Result<[u8; 32]> {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    let mut f = fs::File::open(path)?;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(h.finalize().into())
}

/// Archives this process has unpacked, by the SHA-256 of their bytes (a sweep loading one
/// `.ssp` per case unpacks it once). The directories are private to the process.
static UNPACKED: std::sync::Mutex<BTreeMap<[u8; 32], PathBuf>> =
    std::sync::Mutex::new(BTreeMap::new());

/// Unpack the archive at `path` into a private directory of this process (or return the one
/// it was unpacked to before, if its content is the same).
fn unpack(file: &str, path: &Path) -> Result<PathBuf, SystemError> {
    let digest = sha256_file(path).map_err(|e| SystemError::Io {
        file: file.to_string(),
        source: e,
    })?;
    // Held while unpacking: threads of a sweep wait for the first one instead of unpacking twice.
    let mut cache = UNPACKED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(d) = cache.get(&digest) {
        if d.join(SSD_NAME).is_file() {
            return Ok(d.clone());
        }
    }
    let mut zip = open_archive(file, path)?;
    let limits = crate::archive::policy().limits;
    let dir = crate::archive::extract(&mut zip, "ssp-", &limits)
        .map_err(|m| archive_err(file, m))?
        .keep();
    cache.insert(digest, dir.clone());
    Ok(dir)
}

/// Read an `.ssp` archive.
pub fn read_archive(path: &Path, opts: &LoadOptions) -> Result<Loaded, SystemError> {
    let file = path.display().to_string();
    let mut zip = open_archive(&file, path)?;
    if zip.by_name(SSD_NAME).is_err() {
        let names: Vec<&str> = zip.file_names().take(8).collect();
        return Err(archive_err(
            &file,
            format!(
                "expected {SSD_NAME} at the archive root, found: {}",
                names.join(", ")
            ),
        ));
    }
    let ssd_label = format!("{file}!{SSD_NAME}");
    let (files, text) = if opts.require_fmus {
        let dir = unpack(&file, path)?;
        let text = crate::input::read_text(&dir.join(SSD_NAME), crate::input::MAX_TEXT_BYTES)
            .map_err(|e| archive_err(&file, format!("{SSD_NAME}: {e}")))?;
        (
            Files::Dir {
                dir,
                archive: Some(file.clone()),
            },
            text,
        )
    } else {
        let members = system_members(&file, &mut zip)?;
        let text = members
            .get(SSD_NAME)
            .and_then(|b| String::from_utf8(b.clone()).ok())
            .ok_or_else(|| archive_err(&file, format!("{SSD_NAME} is not UTF-8 text")))?;
        (
            Files::Zip {
                archive: path.to_path_buf(),
                label: file.clone(),
                members,
            },
            text,
        )
    };
    Ok(parse_ssd(&ssd_label, &text, &files, opts, path.to_path_buf())?.0)
}

/// The `.ssd` and `.ssv` members of an archive, read into memory (each at most
/// [`crate::input::MAX_TEXT_BYTES`], all together within the archive limits), by member name.
fn system_members<R: Read + std::io::Seek>(
    file: &str,
    zip: &mut zip::ZipArchive<R>,
) -> Result<BTreeMap<String, Vec<u8>>, SystemError> {
    let limits = crate::archive::policy().limits;
    crate::archive::check_entries(zip.len(), &limits).map_err(|m| archive_err(file, m))?;
    let mut members = BTreeMap::new();
    let mut total = 0u64;
    for i in 0..zip.len() {
        let m = zip
            .by_index(i)
            .map_err(|e| archive_err(file, format!("member #{i}: {e}")))?;
        let name = m.name().to_string();
        if !(name.ends_with(".ssd") || name.ends_with(".ssv")) {
            continue;
        }
        let max = crate::input::MAX_TEXT_BYTES;
        let mut data = Vec::new();
        m.take(max + 1)
            .read_to_end(&mut data)
            .map_err(|e| archive_err(file, format!("member {name}: {e}")))?;
        if data.len() as u64 > max {
            return Err(archive_err(
                file,
                format!("member {name}: larger than {max} bytes, the most accepted"),
            ));
        }
        total += data.len() as u64;
        if total > limits.max_bytes {
            return Err(archive_err(
                file,
                format!("the system files unpack to more than {} bytes (--archive-limits bytes=N raises the limit)", limits.max_bytes),
            ));
        }
        members.insert(member_name(&name), data);
    }
    Ok(members)
}
