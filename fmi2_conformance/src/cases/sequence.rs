//! The whole life cycle twice (with a Reset between), and [`run_all`], every case in one go.

use crate::cases::*;
use crate::ctx::cases_on_this_thread;
use crate::ctx::Ctx;
use crate::harness::Harness;
use crate::values::start_val;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::Model;
use modeldesc::{Causality, VarType};

/// The whole sequence with logging on, twice (with a Reset between): every call OK (or
/// Warning), outputs readable after every step, Real outputs finite.
pub fn full_sequence_and_reset<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.instance(true);
    for round in 0..2 {
        unsafe {
            h.check_ok(
                "fmi2SetupExperiment",
                abi::setup_experiment::<M>(c, fmi2True, 1e-6, 0.0, fmi2True, 20.0 * h.h),
                true,
            );
            h.check_ok(
                "fmi2EnterInitializationMode",
                abi::enter_initialization_mode::<M>(c),
                true,
            );
            for v in h
                .desc
                .md
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
            {
                let s = h.set1(c, v.kind.var_type(), v.value_reference, start_val(&v.kind));
                h.check_ok(&format!("set input {} to its start", v.name), s, true);
            }
            h.check_ok(
                "fmi2ExitInitializationMode",
                abi::exit_initialization_mode::<M>(c),
                true,
            );
            for k in 0..20u32 {
                h.check_ok(
                    &format!("round {round} step {k}"),
                    abi::do_step::<M>(c, f64::from(k) * h.h, h.h, fmi2False),
                    true,
                );
                for o in h
                    .desc
                    .md
                    .outputs()
                    .filter(|o| o.kind.var_type() == VarType::Real)
                {
                    let mut x = 0.0;
                    let s = abi::get_real::<M>(c, &o.value_reference, 1, &mut x);
                    h.ok("get output", s);
                    assert!(x.is_finite(), "output {} = {x} after step {k}", o.name);
                }
            }
            h.check_ok("fmi2Terminate", abi::terminate::<M>(c), true);
            h.check_ok("fmi2Reset", abi::reset::<M>(c), true);
        }
    }
    h.free(c);
}

/// Run every conformance case for `M` on this thread; returns the number of cases checked.
pub fn run_all<M: Model>(ctx: &Ctx) -> usize {
    let before = cases_on_this_thread();
    null_instance_every_function::<M>(ctx);
    null_arrays_with_nvr::<M>(ctx);
    nvr_zero_with_null_arrays_is_ok::<M>(ctx);
    unknown_value_references::<M>(ctx);
    state_table::<M>(ctx);
    instantiate_misuse::<M>(ctx);
    non_finite_real_inputs::<M>(ctx);
    setting_what_cannot_be_set::<M>(ctx);
    do_step_arguments::<M>(ctx);
    calls_after_terminate::<M>(ctx);
    calls_after_error::<M>(ctx);
    fatal_instance_accepts_only_free::<M>(ctx);
    refused_capabilities::<M>(ctx);
    status_functions::<M>(ctx);
    debug_logging::<M>(ctx);
    fmu_state_round_trip::<M>(ctx);
    fmu_state_misuse::<M>(ctx);
    fmu_state_flipped_bytes::<M>(ctx);
    deserialize_ignores_stale_pointer::<M>(ctx);
    start_values::<M>(ctx);
    value_references_unique::<M>(ctx);
    outputs_depend_on_inputs_only::<M>(ctx);
    full_sequence_and_reset::<M>(ctx);
    cases_on_this_thread() - before
}
