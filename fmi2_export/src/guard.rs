//! THE guard every instance-taking entry point goes through, in this order:
//! 1. null `fmi2Component` -> `fmi2Error` (message to the orphan channel: there is no logger);
//! 2. the state table ([`Func::allowed`]) -> `fmi2Error` naming the function and the state;
//! 3. the body (argument checks, then the work) under `catch_unwind`;
//! 4. the outcome mapped to `fmi2Status`, logged, and the state updated:
//!    `fmi2Error` -> state `Error` (a `Fatal` instance stays `Fatal`), `fmi2Fatal` or a panic ->
//!    state `Fatal` (poisoned), `fmi2OK` with a warning logged during the call -> `fmi2Warning`.

use crate::instance::Instance;
use crate::log::{orphan, status_category};
use crate::model::{Model, ModelError};
use crate::state::{Func, State};
use crate::types::*;
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A failed call: the status to return and the message (without the function-name prefix,
/// which the guard adds).
#[derive(Debug, Clone, PartialEq)]
pub struct Fail {
    pub status: fmi2Status,
    pub msg: String,
}

/// Result of a guarded body.
pub type Res<T> = Result<T, Fail>;

/// An `fmi2Error` failure.
pub fn error(msg: impl Into<String>) -> Fail {
    Fail {
        status: fmi2Error,
        msg: msg.into(),
    }
}

/// An `fmi2Discard` failure.
pub fn discard(msg: impl Into<String>) -> Fail {
    Fail {
        status: fmi2Discard,
        msg: msg.into(),
    }
}

/// A model error as a failure. `discard_ok`: whether the calling function may return
/// `fmi2Discard` (only `fmi2DoStep` and the setters may); elsewhere a Discard is an Error.
pub fn from_model(e: ModelError, discard_ok: bool) -> Fail {
    match e {
        ModelError::Discard(m) if discard_ok => Fail {
            status: fmi2Discard,
            msg: m,
        },
        ModelError::Discard(m) | ModelError::Error(m) => Fail {
            status: fmi2Error,
            msg: m,
        },
        ModelError::Fatal(m) => Fail {
            status: fmi2Fatal,
            msg: m,
        },
    }
}

/// The text of a panic payload.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(panic payload is not a string)".to_string()
    }
}

/// Log the refusal of `f` in the instance's current state and move it to `Error`.
pub fn refuse<M: Model>(inst: &mut Instance<M>, f: Func) {
    let msg = format!(
        "{}: not allowed in state {} (allowed in: {})",
        f.name(),
        inst.state.name(),
        State::names_in(f.allowed())
    );
    inst.log.message(fmi2Error, "logStatusError", &msg);
    if inst.state != State::Fatal {
        inst.state = State::Error;
    }
}

/// Map a failure to a status, log it, update the state.
#[allow(non_upper_case_globals)] // the C enumerator names as patterns
pub fn fail<M: Model>(inst: &mut Instance<M>, f: Func, e: Fail) -> fmi2Status {
    let msg = format!("{}: {}", f.name(), e.msg);
    inst.log.message(e.status, status_category(e.status), &msg);
    match e.status {
        fmi2Error if inst.state != State::Fatal => inst.state = State::Error,
        fmi2Fatal => inst.state = State::Fatal,
        _ => {}
    }
    e.status
}

/// Poison the instance after a panic in `f`.
pub fn poisoned<M: Model>(
    inst: &mut Instance<M>,
    f: Func,
    payload: Box<dyn Any + Send>,
) -> fmi2Status {
    let m = panic_message(payload.as_ref());
    // A payload whose destructor panics would abort at the C boundary: leak it instead.
    std::mem::forget(payload);
    let msg = format!(
        "{}: panic in model code: {m}; the instance is poisoned (state Fatal, only fmi2FreeInstance is allowed)",
        f.name()
    );
    inst.log.message(fmi2Fatal, "logStatusFatal", &msg);
    inst.state = State::Fatal;
    fmi2Fatal
}

/// Run `body` on the instance behind `c` as function `f` (see the module doc).
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` of the same model type `M` and not
/// yet freed, not used concurrently (FMI 2.0 forbids concurrent calls on one instance).
#[inline]
pub unsafe fn guard<M: Model>(
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Res<fmi2Status>,
) -> fmi2Status {
    // SAFETY: per the contract above, a non-null `c` is a live, exclusively used Instance<M>.
    let inst = match unsafe { (c as *mut Instance<M>).as_mut() } {
        Some(i) => i,
        None => {
            orphan(&format!(
                "{}: the fmi2Component (instance pointer) is null",
                f.name()
            ));
            return fmi2Error;
        }
    };
    inst.log.begin_call();
    if !f.allowed_in(inst.state) {
        refuse(inst, f);
        return fmi2Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(st)) if st == fmi2OK && inst.log.worst() >= fmi2Warning => fmi2Warning,
        Ok(Ok(st)) => st,
        Ok(Err(e)) => fail(inst, f, e),
        Err(payload) => poisoned(inst, f, payload),
    }
}
