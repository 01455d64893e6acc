//! `fmi2DoStep` arguments, the refused capabilities and the status inquiries.

use crate::ctx::{count, Ctx};
use crate::harness::Harness;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Model, State};
use std::ptr::{null, null_mut};

/// `fmi2DoStep` with a wrong communication point, h <= 0, h = NaN/inf, and beyond the stop
/// time: fmi2Error with a message; steps at `k*h` (as a master with integer time computes
/// them) and a step ending exactly at the stop time are accepted.
pub fn do_step_arguments<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let dt = h.h;
    let bad: [(&str, f64, f64, &str); 8] = [
        (
            "wrong time",
            1.0 + 1000.0 * dt,
            dt,
            "currentCommunicationPoint",
        ),
        ("time NaN", f64::NAN, dt, "currentCommunicationPoint"),
        ("time behind", -dt, dt, "currentCommunicationPoint"),
        ("h = 0", 0.0, 0.0, "communicationStepSize"),
        ("h < 0", 0.0, -dt, "communicationStepSize"),
        ("h NaN", 0.0, f64::NAN, "communicationStepSize"),
        ("h inf", 0.0, f64::INFINITY, "communicationStepSize"),
        ("h -0", 0.0, -0.0, "communicationStepSize"),
    ];
    for (case, t, step, needle) in bad {
        let c = h.in_state(State::StepComplete);
        let s = unsafe { abi::do_step::<M>(c, t, step, fmi2True) };
        h.check(case, s, fmi2Error, &["fmi2DoStep", needle]);
        h.free(c);
    }
    // Stop time 2h: two steps fine (the second ends exactly at stop), the third is refused.
    let c = h.in_state_with(State::StepComplete, false, Some(2.0 * dt));
    unsafe {
        h.check_ok("step 1 of 2", abi::do_step::<M>(c, 0.0, dt, fmi2True), true);
        h.check_ok(
            "step 2 of 2 (ends at stop)",
            abi::do_step::<M>(c, dt, dt, fmi2True),
            true,
        );
        h.check(
            "beyond stop time",
            abi::do_step::<M>(c, 2.0 * dt, dt, fmi2True),
            fmi2Error,
            &["fmi2DoStep", "stopTime"],
        );
    }
    h.free(c);
    // Repeating a communication point after a step is refused.
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check_ok("first step", abi::do_step::<M>(c, 0.0, dt, fmi2True), true);
        h.check(
            "repeated time",
            abi::do_step::<M>(c, 0.0, dt, fmi2True),
            fmi2Error,
            &["currentCommunicationPoint"],
        );
    }
    h.free(c);
    // 100 steps at k*h and at an accumulated t += h: both within tolerance.
    let c = h.in_state(State::StepComplete);
    let mut t_acc = 0.0;
    for k in 0..100u32 {
        let tk = if k % 2 == 0 { f64::from(k) * dt } else { t_acc };
        let s = unsafe { abi::do_step::<M>(c, tk, dt, fmi2True) };
        h.ok(&format!("step {k}"), s);
        t_acc += dt;
    }
    count();
    let mut t_end = 0.0;
    unsafe {
        h.check_ok(
            "last successful time",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t_end),
            false,
        );
    }
    assert_eq!(t_end, 100.0 * dt, "time is t0 + n*h");
    h.free(c);
}

/// Directional derivatives, input derivatives, output derivatives: refused with a message;
/// the description declares exactly the capabilities the layer implements.
pub fn refused_capabilities<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    unsafe {
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2GetDirectionalDerivative",
            abi::get_directional_derivative::<M>(c, null(), 0, null(), 0, null(), null_mut()),
            fmi2Error,
            &["providesDirectionalDerivative"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2SetRealInputDerivatives",
            abi::set_real_input_derivatives::<M>(c, null(), 0, null(), null()),
            fmi2Error,
            &["canInterpolateInputs"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2GetRealOutputDerivatives",
            abi::get_real_output_derivatives::<M>(c, null(), 0, null(), null_mut()),
            fmi2Error,
            &["maxOutputDerivativeOrder"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2CancelStep without a pending step",
            abi::cancel_step::<M>(c),
            fmi2Error,
            &["fmi2CancelStep"],
        );
        h.free(c);
    }
    let cs = &h.desc.md.co_simulation;
    count();
    assert!(
        !cs.can_interpolate_inputs
            && cs.max_output_derivative_order == 0
            && !cs.provides_directional_derivative
    );
    count();
    assert!(
        cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state && !cs.can_run_asynchronuously
    );
    count();
    assert_eq!(
        cs.model_identifier,
        h.desc.md.co_simulation.model_identifier
    );
}

/// Status inquiries: last successful time, terminated flag; the Pending-only kinds are a
/// Discard with a message; an unknown kind is an error.
pub fn status_functions<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::StepComplete);
    let _ = h.steps(c, 0, 2);
    unsafe {
        let mut t = 0.0;
        h.check_ok(
            "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t),
            false,
        );
        count();
        assert_eq!(t, 2.0 * h.h);
        let mut b = fmi2True;
        h.check_ok(
            "fmi2GetBooleanStatus(fmi2Terminated)",
            abi::get_boolean_status::<M>(c, fmi2Terminated, &mut b),
            false,
        );
        count();
        assert_eq!(b, fmi2False);
        let mut st = fmi2OK;
        h.check(
            "fmi2GetStatus(fmi2DoStepStatus)",
            abi::get_status::<M>(c, fmi2DoStepStatus, &mut st),
            fmi2Discard,
            &["fmi2Pending"],
        );
        let mut i = 0;
        h.check(
            "fmi2GetIntegerStatus",
            abi::get_integer_status::<M>(c, fmi2PendingStatus, &mut i),
            fmi2Discard,
            &["fmi2Pending"],
        );
        let mut s: fmi2String = null();
        h.check(
            "fmi2GetStringStatus",
            abi::get_string_status::<M>(c, fmi2PendingStatus, &mut s),
            fmi2Discard,
            &["fmi2Pending"],
        );
        h.check(
            "fmi2GetRealStatus(fmi2Terminated)",
            abi::get_real_status::<M>(c, fmi2Terminated, &mut t),
            fmi2Discard,
            &["fmi2GetBooleanStatus"],
        );
        h.check(
            "unknown status kind",
            abi::get_boolean_status::<M>(c, 99, &mut b),
            fmi2Error,
            &["unknown fmi2StatusKind", "99"],
        );
    }
    h.free(c);
}
