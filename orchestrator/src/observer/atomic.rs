//! Atomic result files: written to a temporary file in the destination's directory, then
//! flushed, fsync'ed and renamed over the destination. Until [`AtomicFile::commit`], the
//! destination is untouched; dropping an uncommitted file removes the temporary.

use super::ObserverError;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A buffered writer whose content appears at `dest` only on [`commit`](AtomicFile::commit).
pub struct AtomicFile {
    dest: PathBuf,
    w: Option<BufWriter<tempfile::NamedTempFile>>,
}

fn io(file: &Path, e: impl std::fmt::Display) -> ObserverError {
    ObserverError::Io {
        file: file.display().to_string(),
        message: e.to_string(),
    }
}

impl AtomicFile {
    /// Create the temporary file next to `dest`.
    pub fn create(dest: &Path) -> Result<AtomicFile, ObserverError> {
        let dir = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = dest
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .tempfile_in(&dir)
            .map_err(|e| {
                io(
                    dest,
                    format!("cannot create a temporary file in {}: {e}", dir.display()),
                )
            })?;
        // Removed on SIGINT / SIGTERM / SIGHUP too (see crate::scratch).
        crate::scratch::register_file(tmp.path());
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            w: Some(BufWriter::with_capacity(1 << 16, tmp)),
        })
    }

    /// Destination path.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// The writer (error if already committed).
    pub fn writer(&mut self) -> Result<&mut BufWriter<tempfile::NamedTempFile>, ObserverError> {
        let dest = self.dest.clone();
        self.w
            .as_mut()
            .ok_or_else(|| io(&dest, "already committed"))
    }

    /// Flush, fsync, rename over the destination (and fsync the directory).
    pub fn commit(&mut self) -> Result<(), ObserverError> {
        let Some(w) = self.w.take() else {
            return Ok(());
        };
        let tmp = w.into_inner().map_err(|e| io(&self.dest, e.error()))?;
        // the temporary is created 0600; a result file is as readable as any other output
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            tmp.as_file()
                .set_permissions(std::fs::Permissions::from_mode(0o644))
                .map_err(|e| io(&self.dest, e))?;
        }
        tmp.as_file().sync_all().map_err(|e| io(&self.dest, e))?;
        let tmp_path = tmp.path().to_path_buf();
        let persisted = tmp.persist(&self.dest);
        crate::scratch::unregister_file(&tmp_path);
        persisted.map_err(|e| io(&self.dest, e.error))?;
        if let Some(dir) = self.dest.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }

    /// Write a whole file atomically.
    pub fn write_all(dest: &Path, bytes: &[u8]) -> Result<(), ObserverError> {
        let mut f = AtomicFile::create(dest)?;
        f.writer()?.write_all(bytes).map_err(|e| io(dest, e))?;
        f.commit()
    }
}

impl Drop for AtomicFile {
    /// An uncommitted temporary is removed (by `tempfile`); stop tracking it for signals.
    fn drop(&mut self) {
        if let Some(w) = &self.w {
            crate::scratch::unregister_file(w.get_ref().path());
        }
    }
}
