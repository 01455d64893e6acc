//! The master's private scratch directory, and cleanup on exit and on SIGINT / SIGTERM /
//! SIGHUP.
//!
//! Everything the master unpacks (`.ssp` archives, `.fmu` archives) goes below one directory
//! per process, `$TMPDIR/sahc-<random>/`, created atomically with mode 0700 by the `tempfile`
//! crate (so no other user can plant or read anything in it), never shared and never reused.
//! [`remove_all`] deletes it, together with every file registered with [`register_file`]
//! (the hidden temporary result files next to the outputs). The binary calls it when it
//! ends, and [`install_signal_cleanup`] calls it when the process is interrupted, before the
//! signal's default action (termination) is carried out.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

struct Scratch {
    dir: Option<tempfile::TempDir>,
    /// Files to delete on interruption (temporary outputs not yet renamed into place).
    files: Vec<PathBuf>,
    /// Set once cleanup has run: no new directory is created afterwards.
    closed: bool,
}

static SCRATCH: Mutex<Scratch> = Mutex::new(Scratch {
    dir: None,
    files: Vec::new(),
    closed: false,
});

fn lock() -> MutexGuard<'static, Scratch> {
    // A panic while the lock was held leaves plain data behind; keep going.
    SCRATCH.lock().unwrap_or_else(|p| p.into_inner())
}

/// The process's private scratch directory, created (mode 0700) on first use.
pub fn dir() -> io::Result<PathBuf> {
    let mut s = lock();
    if s.closed {
        return Err(io::Error::other(
            "the master is shutting down: no new scratch directory",
        ));
    }
    if s.dir.is_none() {
        let mut b = tempfile::Builder::new();
        b.prefix("sahc-");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            b.permissions(std::fs::Permissions::from_mode(0o700));
        }
        s.dir = Some(b.tempdir()?);
    }
    Ok(s.dir
        .as_ref()
        .map(|d| d.path().to_path_buf())
        .unwrap_or_default())
}

/// A directory of its own below [`dir`] (e.g. one unpacked archive). It lives until
/// [`remove_all`] or until the caller removes it.
pub fn subdir(prefix: &str) -> io::Result<tempfile::TempDir> {
    let root = dir()?;
    tempfile::Builder::new().prefix(prefix).tempdir_in(root)
}

/// Delete `file` too when the process is interrupted (until [`unregister_file`]).
pub fn register_file(file: &Path) {
    lock().files.push(file.to_path_buf());
}

/// Forget a file given to [`register_file`] (it was renamed into place or removed).
pub fn unregister_file(file: &Path) {
    let mut s = lock();
    if let Some(i) = s.files.iter().rposition(|f| f == file) {
        s.files.swap_remove(i);
    }
}

/// Remove the scratch directory and every registered file. Safe to call more than once; no
/// scratch directory is created after it.
pub fn remove_all() {
    let mut s = lock();
    s.closed = true;
    for f in std::mem::take(&mut s.files) {
        let _ = std::fs::remove_file(f);
    }
    if let Some(d) = s.dir.take() {
        let _ = d.close();
    }
}

/// Allow scratch directories again after [`remove_all`] (for long-lived library users and
/// tests that clean up between runs).
pub fn reopen() {
    lock().closed = false;
}

/// Install handlers for SIGINT, SIGTERM and SIGHUP (a maintained crate, `signal-hook`, owns
/// the signal handler; the cleanup runs on an ordinary thread): on the first signal,
/// [`remove_all`] runs and the process then terminates as that signal's default action does,
/// so the parent still sees "killed by SIGTERM". Call once, early in `main`.
pub fn install_signal_cleanup() -> io::Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
        std::thread::Builder::new()
            .name("sahc-signal-cleanup".into())
            .spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    remove_all();
                    // Restore the default disposition and re-deliver: terminated by `sig`.
                    let _ = signal_hook::low_level::emulate_default_handler(sig);
                    std::process::exit(128 + sig);
                }
            })?;
    }
    Ok(())
}

/// Calls [`remove_all`] when dropped: hold one in `main` so that every normal return, error
/// return and unwinding panic cleans up.
pub struct CleanupGuard;

impl Drop for CleanupGuard {
    fn drop(&mut self) {
        remove_all();
    }
}
