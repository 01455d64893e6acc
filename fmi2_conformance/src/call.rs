//! Every instance-taking FMI function called with benign arguments (the state-table and
//! null-instance cases run each function through this).

use crate::harness::Harness;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Func, Model};
use std::ptr::{null, null_mut};

impl<M: Model> Harness<M> {
    /// Call `f` on `c` with benign arguments. `None` for `fmi2FreeInstance` (void); `freed`
    /// tells whether the instance is gone afterwards.
    ///
    /// One exhaustive match, one arm per function, so that a function added to [`Func`] does
    /// not compile until it has a call here; the arms that need a state, a buffer or an output
    /// variable call the helpers below.
    pub(crate) unsafe fn call(
        &self,
        c: fmi2Component,
        f: Func,
        fx: &(fmi2Component, fmi2FMUstate, Vec<u8>),
    ) -> Option<fmi2Status> {
        let (fx_c, fx_state, fx_bytes) = (fx.0, fx.1, &fx.2);
        unsafe {
            Some(match f {
                Func::GetTypesPlatform | Func::GetVersion | Func::Instantiate => return None,
                Func::FreeInstance => {
                    abi::free_instance::<M>(c);
                    return None;
                }
                Func::SetDebugLogging => abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
                Func::SetupExperiment => {
                    abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                }
                Func::EnterInitializationMode => abi::enter_initialization_mode::<M>(c),
                Func::ExitInitializationMode => abi::exit_initialization_mode::<M>(c),
                Func::Terminate => abi::terminate::<M>(c),
                Func::Reset => abi::reset::<M>(c),
                Func::GetReal => abi::get_real::<M>(c, null(), 0, null_mut()),
                Func::GetInteger => abi::get_integer::<M>(c, null(), 0, null_mut()),
                Func::GetBoolean => abi::get_boolean::<M>(c, null(), 0, null_mut()),
                Func::GetString => abi::get_string::<M>(c, null(), 0, null_mut()),
                Func::SetReal => abi::set_real::<M>(c, null(), 0, null()),
                Func::SetInteger => abi::set_integer::<M>(c, null(), 0, null()),
                Func::SetBoolean => abi::set_boolean::<M>(c, null(), 0, null()),
                Func::SetString => abi::set_string::<M>(c, null(), 0, null()),
                Func::GetFMUstate => get_state::<M>(c, fx_c),
                Func::SetFMUstate => abi::set_fmu_state::<M>(c, fx_state),
                Func::FreeFMUstate => self.free_fixture_state_copy(c, fx_c),
                Func::SerializedFMUstateSize => serialized_size::<M>(c, fx_state),
                Func::SerializeFMUstate => serialize::<M>(c, fx_state, fx_bytes.len()),
                Func::DeSerializeFMUstate => de_serialize::<M>(c, fx_c, fx_bytes),
                Func::GetDirectionalDerivative => directional_derivative::<M>(c),
                Func::SetRealInputDerivatives => {
                    abi::set_real_input_derivatives::<M>(c, null(), 0, null(), null())
                }
                Func::GetRealOutputDerivatives => {
                    abi::get_real_output_derivatives::<M>(c, null(), 0, null(), null_mut())
                }
                Func::DoStep => abi::do_step::<M>(c, 0.0, self.h, fmi2True),
                Func::CancelStep => abi::cancel_step::<M>(c),
                Func::GetStatus => get_status::<M>(c),
                Func::GetRealStatus => get_real_status::<M>(c),
                Func::GetIntegerStatus => get_integer_status::<M>(c),
                Func::GetBooleanStatus => get_boolean_status::<M>(c),
                Func::GetStringStatus => get_string_status::<M>(c),
            })
        }
    }

    /// `fmi2FreeFMUstate` on `c` with a fresh copy of the fixture's state (taken from `fx_c`);
    /// whatever `c` leaves of it is freed on the fixture.
    unsafe fn free_fixture_state_copy(&self, c: fmi2Component, fx_c: fmi2Component) -> fmi2Status {
        let mut s: fmi2FMUstate = null_mut();
        unsafe {
            self.ok(
                "fixture fmi2GetFMUstate",
                abi::get_fmu_state::<M>(fx_c, &mut s),
            );
            let r = abi::free_fmu_state::<M>(c, &mut s);
            discard_state::<M>(fx_c, s);
            r
        }
    }
}

/// Free a state a call handed out (none when null), through the fixture instance `fx_c`.
unsafe fn discard_state<M: Model>(fx_c: fmi2Component, s: fmi2FMUstate) {
    if !s.is_null() {
        let mut s = s;
        unsafe {
            let _ = abi::free_fmu_state::<M>(fx_c, &mut s);
        }
    }
}

/// `fmi2GetFMUstate` on `c`; the state it hands out is freed on the fixture `fx_c`.
unsafe fn get_state<M: Model>(c: fmi2Component, fx_c: fmi2Component) -> fmi2Status {
    let mut s: fmi2FMUstate = null_mut();
    unsafe {
        let r = abi::get_fmu_state::<M>(c, &mut s);
        discard_state::<M>(fx_c, s);
        r
    }
}

/// `fmi2SerializedFMUstateSize` on `c` for the fixture's state.
unsafe fn serialized_size<M: Model>(c: fmi2Component, fx_state: fmi2FMUstate) -> fmi2Status {
    let mut n = 0usize;
    unsafe { abi::serialized_fmu_state_size::<M>(c, fx_state, &mut n) }
}

/// `fmi2SerializeFMUstate` on `c` for the fixture's state, into a buffer of `len` bytes (the
/// size of the fixture's serialization).
unsafe fn serialize<M: Model>(c: fmi2Component, fx_state: fmi2FMUstate, len: usize) -> fmi2Status {
    let mut buf = vec![0u8; len];
    unsafe {
        abi::serialize_fmu_state::<M>(c, fx_state, buf.as_mut_ptr() as *mut fmi2Byte, buf.len())
    }
}

/// `fmi2DeSerializeFMUstate` on `c` of the fixture's bytes; the state it hands out is freed on
/// the fixture `fx_c`.
unsafe fn de_serialize<M: Model>(
    c: fmi2Component,
    fx_c: fmi2Component,
    bytes: &[u8],
) -> fmi2Status {
    let mut s: fmi2FMUstate = null_mut();
    unsafe {
        let r = abi::de_serialize_fmu_state::<M>(
            c,
            bytes.as_ptr() as *const fmi2Byte,
            bytes.len(),
            &mut s,
        );
        discard_state::<M>(fx_c, s);
        r
    }
}

/// `fmi2GetDirectionalDerivative` on `c` with no unknowns and no knowns.
unsafe fn directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { abi::get_directional_derivative::<M>(c, null(), 0, null(), 0, null(), null_mut()) }
}

/// `fmi2GetStatus(fmi2DoStepStatus)` on `c`.
unsafe fn get_status<M: Model>(c: fmi2Component) -> fmi2Status {
    let mut v = fmi2OK;
    unsafe { abi::get_status::<M>(c, fmi2DoStepStatus, &mut v) }
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` on `c`.
unsafe fn get_real_status<M: Model>(c: fmi2Component) -> fmi2Status {
    let mut v = 0.0;
    unsafe { abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut v) }
}

/// `fmi2GetIntegerStatus(fmi2DoStepStatus)` on `c`.
unsafe fn get_integer_status<M: Model>(c: fmi2Component) -> fmi2Status {
    let mut v = 0;
    unsafe { abi::get_integer_status::<M>(c, fmi2DoStepStatus, &mut v) }
}

/// `fmi2GetBooleanStatus(fmi2Terminated)` on `c`.
unsafe fn get_boolean_status<M: Model>(c: fmi2Component) -> fmi2Status {
    let mut v = 0;
    unsafe { abi::get_boolean_status::<M>(c, fmi2Terminated, &mut v) }
}

/// `fmi2GetStringStatus(fmi2PendingStatus)` on `c`.
unsafe fn get_string_status<M: Model>(c: fmi2Component) -> fmi2Status {
    let mut v: fmi2String = null();
    unsafe { abi::get_string_status::<M>(c, fmi2PendingStatus, &mut v) }
}
