//! Null pointers: a null instance for every function, null arrays with `nvr > 0` and every
//! other null argument, and `nvr == 0` with null arrays (fmi2OK, pointers untouched).

use crate::ctx::{count, Ctx};
use crate::harness::Harness;
use fmi2_export::abi;
use fmi2_export::log::take_orphan_messages;
use fmi2_export::types::*;
use fmi2_export::{Func, Model, State};
use std::ptr::{null, null_mut};

/// Every instance-taking function with a null `fmi2Component`: fmi2Error and a message naming
/// the function (to the orphan channel: there is no logger to reach). `fmi2FreeInstance(NULL)`
/// is a no-op (FMI 2.0).
pub fn null_instance_every_function<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for f in Func::ALL.iter().copied().filter(|f| f.takes_instance()) {
        let r = unsafe { h.call(null_mut(), f, &fx) };
        match r {
            None => {
                count(); // fmi2FreeInstance(NULL): returned without crashing
                let _ = take_orphan_messages();
            }
            Some(s) => {
                assert_eq!(s, fmi2Error, "{}(NULL)", f.name());
                h.check_orphan(&format!("{}(NULL)", f.name()), &[f.name(), "null"]);
            }
        }
    }
    h.take();
    h.free_fixture(fx);
}

/// Null `vr[]` / `value[]` with `nvr > 0`, and every other null pointer argument.
pub fn null_arrays_with_nvr<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let vr = [0u32];
    let mut r = [0.0f64];
    let mut i = [0i32];
    let mut b = [0i32];
    let mut s: [fmi2String; 1] = [null()];
    let (rp, ip, bp, sp) = (
        r.as_mut_ptr(),
        i.as_mut_ptr(),
        b.as_mut_ptr(),
        s.as_mut_ptr(),
    );
    let sv = [c"x".as_ptr()];
    type Call<'a> = (
        &'a str,
        Box<dyn Fn(fmi2Component) -> fmi2Status + 'a>,
        &'a str,
    );
    unsafe {
        let vrp = vr.as_ptr();
        let cases: Vec<Call> = vec![
            (
                "fmi2GetReal vr null",
                Box::new(|c| abi::get_real::<M>(c, null(), 1, rp)),
                "vr[]",
            ),
            (
                "fmi2GetReal value null",
                Box::new(|c| abi::get_real::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetInteger vr null",
                Box::new(|c| abi::get_integer::<M>(c, null(), 1, ip)),
                "vr[]",
            ),
            (
                "fmi2GetInteger value null",
                Box::new(|c| abi::get_integer::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetBoolean vr null",
                Box::new(|c| abi::get_boolean::<M>(c, null(), 1, bp)),
                "vr[]",
            ),
            (
                "fmi2GetBoolean value null",
                Box::new(|c| abi::get_boolean::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetString vr null",
                Box::new(|c| abi::get_string::<M>(c, null(), 1, sp)),
                "vr[]",
            ),
            (
                "fmi2GetString value null",
                Box::new(|c| abi::get_string::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2SetReal vr null",
                Box::new(|c| abi::set_real::<M>(c, null(), 1, r.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetReal value null",
                Box::new(|c| abi::set_real::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetInteger vr null",
                Box::new(|c| abi::set_integer::<M>(c, null(), 1, i.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetInteger value null",
                Box::new(|c| abi::set_integer::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetBoolean vr null",
                Box::new(|c| abi::set_boolean::<M>(c, null(), 1, b.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetBoolean value null",
                Box::new(|c| abi::set_boolean::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetString vr null",
                Box::new(|c| abi::set_string::<M>(c, null(), 1, sv.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetString value null",
                Box::new(|c| abi::set_string::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetDebugLogging categories null",
                Box::new(|c| abi::set_debug_logging::<M>(c, fmi2True, 1, null())),
                "categories[]",
            ),
        ];
        for (case, f, needle) in &cases {
            let c = h.in_state(State::InitializationMode);
            h.check(case, f(c), fmi2Error, &[needle, "null"]);
            h.free(c);
        }

        // FMU-state and status functions, in StepComplete.
        let fx = h.fixture();
        let (fs, bytes) = (fx.1, fx.2.clone());
        let mut buf = vec![0u8; bytes.len()];
        let bufp = buf.as_mut_ptr() as *mut fmi2Byte;
        let mut out: fmi2FMUstate = null_mut();
        let outp: *mut fmi2FMUstate = &mut out;
        let mut n = 0usize;
        let np: *mut usize = &mut n;
        let cases: Vec<Call> = vec![
            (
                "fmi2GetFMUstate out null",
                Box::new(|c| abi::get_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2SetFMUstate null",
                Box::new(|c| abi::set_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2FreeFMUstate null",
                Box::new(|c| abi::free_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2SerializedFMUstateSize state null",
                Box::new(|c| abi::serialized_fmu_state_size::<M>(c, null_mut(), np)),
                "FMUstate",
            ),
            (
                "fmi2SerializedFMUstateSize size null",
                Box::new(|c| abi::serialized_fmu_state_size::<M>(c, fs, null_mut())),
                "size",
            ),
            (
                "fmi2SerializeFMUstate state null",
                Box::new(|c| abi::serialize_fmu_state::<M>(c, null_mut(), bufp, bytes.len())),
                "FMUstate",
            ),
            (
                "fmi2SerializeFMUstate buffer null",
                Box::new(|c| abi::serialize_fmu_state::<M>(c, fs, null_mut(), bytes.len())),
                "serializedState[]",
            ),
            (
                "fmi2DeSerializeFMUstate bytes null",
                Box::new(|c| abi::de_serialize_fmu_state::<M>(c, null(), bytes.len(), outp)),
                "serializedState[]",
            ),
            (
                "fmi2DeSerializeFMUstate out null",
                Box::new(|c| {
                    abi::de_serialize_fmu_state::<M>(
                        c,
                        bytes.as_ptr() as *const fmi2Byte,
                        bytes.len(),
                        null_mut(),
                    )
                }),
                "FMUstate",
            ),
            (
                "fmi2GetStatus value null",
                Box::new(|c| abi::get_status::<M>(c, fmi2DoStepStatus, null_mut())),
                "value",
            ),
            (
                "fmi2GetRealStatus value null",
                Box::new(|c| abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, null_mut())),
                "value",
            ),
            (
                "fmi2GetIntegerStatus value null",
                Box::new(|c| abi::get_integer_status::<M>(c, fmi2DoStepStatus, null_mut())),
                "value",
            ),
            (
                "fmi2GetBooleanStatus value null",
                Box::new(|c| abi::get_boolean_status::<M>(c, fmi2Terminated, null_mut())),
                "value",
            ),
            (
                "fmi2GetStringStatus value null",
                Box::new(|c| abi::get_string_status::<M>(c, fmi2PendingStatus, null_mut())),
                "value",
            ),
        ];
        for (case, f, needle) in &cases {
            let c = h.in_state(State::StepComplete);
            h.check(case, f(c), fmi2Error, &[needle, "null"]);
            h.free(c);
        }
        assert!(
            out.is_null(),
            "no FMU state may be created by a failed call"
        );
        h.free_fixture(fx);
    }
}

/// `nvr == 0` with null arrays is fmi2OK for every getter and setter (pointers untouched).
pub fn nvr_zero_with_null_arrays_is_ok<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for state in [State::InitializationMode, State::StepComplete] {
        let c = h.in_state(state);
        unsafe {
            h.check_ok(
                "fmi2GetReal nvr=0",
                abi::get_real::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetInteger nvr=0",
                abi::get_integer::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetBoolean nvr=0",
                abi::get_boolean::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetString nvr=0",
                abi::get_string::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2SetReal nvr=0",
                abi::set_real::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetInteger nvr=0",
                abi::set_integer::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetBoolean nvr=0",
                abi::set_boolean::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetString nvr=0",
                abi::set_string::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetDebugLogging n=0",
                abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
                false,
            );
        }
        h.free(c);
    }
}
