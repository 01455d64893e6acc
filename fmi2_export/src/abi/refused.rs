//! The capabilities this layer does not provide (directional derivatives, input and output
//! derivatives): refused with `fmi2Error` and a message naming the capability flag.

use crate::guard::{error, guard};
use crate::model::Model;
use crate::state::Func;
use crate::types::*;

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
pub unsafe extern "C" fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetDirectionalDerivative, |_| {
            Err(error(
                "not provided by this FMU (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}

/// `fmi2SetRealInputDerivatives`: refused (`canInterpolateInputs="false"`).
pub unsafe extern "C" fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetRealInputDerivatives, |_| {
            Err(error(
                "this FMU cannot interpolate inputs (canInterpolateInputs=\"false\")",
            ))
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: refused (`maxOutputDerivativeOrder="0"`).
pub unsafe extern "C" fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetRealOutputDerivatives, |_| {
            Err(error(
                "this FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")",
            ))
        })
    }
}
