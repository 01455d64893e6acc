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
    pub(crate) unsafe fn call(
        &self,
        c: fmi2Component,
        f: Func,
        fx: &(fmi2Component, fmi2FMUstate, Vec<u8>),
    ) -> Option<fmi2Status> {
        let (fx_c, fx_state, fx_bytes) = (fx.0, fx.1, &fx.2);
        let discard_state = |s: fmi2FMUstate| {
            if !s.is_null() {
                let mut s = s;
                unsafe {
                    let _ = abi::free_fmu_state::<M>(fx_c, &mut s);
                }
            }
        };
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
                Func::GetFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    let r = abi::get_fmu_state::<M>(c, &mut s);
                    discard_state(s);
                    r
                }
                Func::SetFMUstate => abi::set_fmu_state::<M>(c, fx_state),
                Func::FreeFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    self.ok(
                        "fixture fmi2GetFMUstate",
                        abi::get_fmu_state::<M>(fx_c, &mut s),
                    );
                    let r = abi::free_fmu_state::<M>(c, &mut s);
                    discard_state(s);
                    r
                }
                Func::SerializedFMUstateSize => {
                    let mut n = 0usize;
                    abi::serialized_fmu_state_size::<M>(c, fx_state, &mut n)
                }
                Func::SerializeFMUstate => {
                    let mut buf = vec![0u8; fx_bytes.len()];
                    abi::serialize_fmu_state::<M>(
                        c,
                        fx_state,
                        buf.as_mut_ptr() as *mut fmi2Byte,
                        buf.len(),
                    )
                }
                Func::DeSerializeFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    let r = abi::de_serialize_fmu_state::<M>(
                        c,
                        fx_bytes.as_ptr() as *const fmi2Byte,
                        fx_bytes.len(),
                        &mut s,
                    );
                    discard_state(s);
                    r
                }
                Func::GetDirectionalDerivative => abi::get_directional_derivative::<M>(
                    c,
                    null(),
                    0,
                    null(),
                    0,
                    null(),
                    null_mut(),
                ),
                Func::SetRealInputDerivatives => {
                    abi::set_real_input_derivatives::<M>(c, null(), 0, null(), null())
                }
                Func::GetRealOutputDerivatives => {
                    abi::get_real_output_derivatives::<M>(c, null(), 0, null(), null_mut())
                }
                Func::DoStep => abi::do_step::<M>(c, 0.0, self.h, fmi2True),
                Func::CancelStep => abi::cancel_step::<M>(c),
                Func::GetStatus => {
                    let mut v = fmi2OK;
                    abi::get_status::<M>(c, fmi2DoStepStatus, &mut v)
                }
                Func::GetRealStatus => {
                    let mut v = 0.0;
                    abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut v)
                }
                Func::GetIntegerStatus => {
                    let mut v = 0;
                    abi::get_integer_status::<M>(c, fmi2DoStepStatus, &mut v)
                }
                Func::GetBooleanStatus => {
                    let mut v = 0;
                    abi::get_boolean_status::<M>(c, fmi2Terminated, &mut v)
                }
                Func::GetStringStatus => {
                    let mut v: fmi2String = null();
                    abi::get_string_status::<M>(c, fmi2PendingStatus, &mut v)
                }
            })
        }
    }
}
