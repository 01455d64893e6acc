//! The [`Harness`]: one model type's description, GUID, step size and recording logger, and
//! the checks every case ends with (status returned, message logged as data).

use crate::ctx::{count, Ctx};
use crate::recorder::{recording_callbacks, Logged, Recorder};
use fmi2_export::describe::{described, Described};
use fmi2_export::log::{capture_orphan_messages, take_orphan_messages};
use fmi2_export::types::*;
use fmi2_export::Model;
use std::cell::RefCell;
use std::ffi::CString;
use std::marker::PhantomData;

/// Drives instances of `M` and checks outcomes.
pub struct Harness<M: Model> {
    pub(crate) rec: Box<Recorder>,
    pub(crate) callbacks: Box<fmi2CallbackFunctions>,
    pub name: CString,
    pub guid: CString,
    pub resources: Option<CString>,
    pub desc: &'static Described,
    /// Communication step used (the default experiment's, else 1e-2).
    pub h: f64,
    _m: PhantomData<M>,
}

impl<M: Model> Harness<M> {
    /// A harness; orphan messages on this thread are captured from now on.
    pub fn new(ctx: &Ctx) -> Self {
        capture_orphan_messages();
        let _ = take_orphan_messages();
        let rec = Box::new(Recorder {
            msgs: RefCell::new(Vec::new()),
        });
        let callbacks = Box::new(recording_callbacks(&*rec as *const Recorder));
        let desc = described::<M>();
        let h = desc
            .md
            .default_experiment
            .as_ref()
            .and_then(|d| d.step_size)
            .filter(|h| h.is_finite() && *h > 0.0)
            .unwrap_or(1e-2);
        let resources = ctx
            .resources
            .as_ref()
            .map(|p| CString::new(fmi2_export::uri::path_to_uri(p)).unwrap_or_default());
        Harness {
            rec,
            callbacks,
            name: c"conformance".to_owned(),
            guid: CString::new(desc.guid.clone()).unwrap_or_default(),
            resources,
            desc,
            h,
            _m: PhantomData,
        }
    }

    /// The recording callback struct (alive as long as the harness).
    pub fn callbacks_ptr(&self) -> *const fmi2CallbackFunctions {
        &*self.callbacks
    }

    /// Messages logged since the last call.
    pub fn take(&self) -> Vec<Logged> {
        std::mem::take(&mut *self.rec.msgs.borrow_mut())
    }

    pub(crate) fn dump(msgs: &[Logged]) -> String {
        msgs.iter()
            .map(|m| format!("[{}|{}] {}", m.status, m.category, m.message))
            .collect::<Vec<_>>()
            .join("\n  ")
    }

    /// Check a failing case: status `want` returned and a message of that status containing
    /// every needle was logged (as data).
    pub fn check(&self, case: &str, got: fmi2Status, want: fmi2Status, needles: &[&str]) {
        count();
        let msgs = self.take();
        assert_eq!(
            got,
            want,
            "{case}: status; messages:\n  {}",
            Self::dump(&msgs)
        );
        assert!(
            msgs.iter().all(|m| m.as_data),
            "{case}: a message was passed as format string"
        );
        let hit = msgs
            .iter()
            .any(|m| m.status == want && needles.iter().all(|n| m.message.contains(n)));
        assert!(
            hit,
            "{case}: no {} message containing {needles:?}; got:\n  {}",
            status_name(want),
            Self::dump(&msgs)
        );
    }

    /// Check a succeeding case: `fmi2OK` (or `fmi2Warning` when `warning_ok`) and no message of
    /// status Discard or worse.
    pub fn check_ok(&self, case: &str, got: fmi2Status, warning_ok: bool) {
        count();
        let msgs = self.take();
        let ok = got == fmi2OK || (warning_ok && got == fmi2Warning);
        assert!(
            ok,
            "{case}: expected fmi2OK, got {}; messages:\n  {}",
            status_name(got),
            Self::dump(&msgs)
        );
        assert!(
            msgs.iter().all(|m| m.as_data),
            "{case}: a message was passed as format string"
        );
        assert!(
            msgs.iter().all(|m| m.status < fmi2Discard),
            "{case}: unexpected failure message:\n  {}",
            Self::dump(&msgs)
        );
    }

    /// Check that an orphan message (no instance / no logger) containing the needles exists.
    pub fn check_orphan(&self, case: &str, needles: &[&str]) {
        count();
        let o = take_orphan_messages();
        assert!(
            o.iter().any(|m| needles.iter().all(|n| m.contains(n))),
            "{case}: no orphan message containing {needles:?}; got {o:?}"
        );
    }
}

/// The C name of a status, for failure messages.
pub(crate) fn status_name(s: fmi2Status) -> &'static str {
    status_enumerator(s).unwrap_or("not an fmi2Status")
}
