//! The status inquiries `fmi2Get[Real|Integer|Boolean|String]Status`: last successful time
//! and the terminated flag; the kinds that exist only for asynchronous steps are a Discard.

use super::ptr::put;
use crate::guard::{discard, error, guard, Fail};
use crate::model::Model;
use crate::state::Func;
use crate::types::*;

/// Message for a status kind that has no value of the asked type.
fn no_status(kind: fmi2StatusKind) -> Fail {
    match kind {
        fmi2DoStepStatus | fmi2PendingStatus => discard(
            "only available after fmi2DoStep returned fmi2Pending, which this FMU never does",
        ),
        fmi2LastSuccessfulTime => {
            discard("fmi2LastSuccessfulTime is a Real status: use fmi2GetRealStatus")
        }
        fmi2Terminated => discard("fmi2Terminated is a Boolean status: use fmi2GetBooleanStatus"),
        k => error(format!("unknown fmi2StatusKind {k} (expected 0..3)")),
    }
}

/// `fmi2GetStatus`: no `fmi2Status`-valued status exists without asynchronous steps -> Discard.
pub unsafe extern "C" fn get_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` = the time reached by the last successful step.
pub unsafe extern "C" fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetRealStatus, |inst| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            if s == fmi2LastSuccessfulTime {
                put(value, inst.clock.now(), "value")?;
                return Ok(fmi2OK);
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetIntegerStatus`: no Integer status is defined -> Discard.
pub unsafe extern "C" fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetIntegerStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (models never ask to end early).
pub unsafe extern "C" fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetBooleanStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            if s == fmi2Terminated {
                put(value, fmi2False, "value")?;
                return Ok(fmi2OK);
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` only exists for asynchronous steps -> Discard.
pub unsafe extern "C" fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetStringStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}
