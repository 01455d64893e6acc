//! Reading files that someone else wrote (resource files of an FMU, and, through the
//! master's `orchestrator::input`, system files and checkpoints): only regular files (a FIFO,
//! a device such as `/dev/zero` or a directory is refused before it is opened, so nothing
//! blocks or grows without end), and at most a given number of bytes.

use std::io::Read;
use std::path::Path;

/// Read `path` whole if it is a regular file of at most `max` bytes.
pub fn read_bytes(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("not a regular file ({})", kind(&meta)),
        ));
    }
    if meta.len() > max {
        return Err(too_big(max));
    }
    let f = std::fs::File::open(path)?;
    // The file may have been replaced or grown since the check: check the open handle too.
    let m2 = f.metadata()?;
    if !m2.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("not a regular file ({})", kind(&m2)),
        ));
    }
    let mut out = Vec::with_capacity(m2.len().min(max) as usize);
    f.take(max + 1).read_to_end(&mut out)?;
    if out.len() as u64 > max {
        return Err(too_big(max));
    }
    Ok(out)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: &Path, max: u64) -> std::io::Result<String> {
    String::from_utf8(read_bytes(path, max)?).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text: {e}"),
        )
    })
}

fn too_big(max: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("larger than {max} bytes, the most accepted"),
    )
}

fn kind(m: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = m.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if m.is_dir() {
        "a directory"
    } else {
        "not a plain file"
    }
}
