//! What the generated tests know about the model crate ([`Ctx`]), and the per-thread count of
//! checked cases.

use std::cell::Cell;
use std::path::PathBuf;

/// What the generated tests know about the model crate.
pub struct Ctx {
    /// The resource directory handed to `fmi2Instantiate` (if it exists).
    pub resources: Option<PathBuf>,
}

impl Ctx {
    /// A context whose resources are at `dir` (ignored if it is not a directory).
    pub fn new(dir: &str) -> Ctx {
        let p = PathBuf::from(dir);
        Ctx {
            resources: p.is_dir().then_some(p),
        }
    }
    /// No resources.
    pub fn none() -> Ctx {
        Ctx { resources: None }
    }
}

thread_local! {
    static CASES: Cell<usize> = const { Cell::new(0) };
}

/// Number of cases checked on this thread so far.
pub fn cases_on_this_thread() -> usize {
    CASES.with(|c| c.get())
}

/// Count one checked case.
pub(crate) fn count() {
    CASES.with(|c| c.set(c.get() + 1));
}
