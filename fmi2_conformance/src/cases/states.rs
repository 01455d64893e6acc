//! The state machine: every function in every state, and what an instance accepts after
//! fmi2Terminate, after an fmi2Error and once poisoned (Fatal).

use crate::ctx::{count, Ctx};
use crate::harness::Harness;
use crate::inspect::state_of;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Func, Model, State};
use std::ffi::CStr;

/// Every instance-taking function in every state an instance can be in: where the table
/// refuses, fmi2Error and a message naming function and state; where it allows, no refusal.
/// Also the two instance-less functions.
pub fn state_table<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for state in State::ALL
        .iter()
        .copied()
        .filter(|s| *s != State::StartAndEnd)
    {
        for f in Func::ALL.iter().copied().filter(|f| f.takes_instance()) {
            let c = h.in_state(state);
            let r = unsafe { h.call(c, f, &fx) };
            let case = format!("{} in {}", f.name(), state.name());
            let refusal = format!("not allowed in state {}", state.name());
            let allowed = f.allowed_in(state);
            match (r, allowed) {
                (Some(s), false) => h.check(&case, s, fmi2Error, &[f.name(), &refusal]),
                (None, false) => {
                    // fmi2FreeInstance refused: void, so only the message tells.
                    h.check(&case, fmi2Error, fmi2Error, &[f.name(), &refusal]);
                }
                (_, true) => {
                    count();
                    let msgs = h.take();
                    assert!(
                        !msgs
                            .iter()
                            .any(|m| m.message.contains("not allowed in state")),
                        "{case}: refused although the table allows it: {msgs:?}"
                    );
                }
            }
            let freed = f == Func::FreeInstance && allowed;
            if !freed {
                h.free(c);
            }
        }
    }
    unsafe {
        count();
        assert_eq!(
            CStr::from_ptr(abi::get_types_platform()).to_str().ok(),
            Some("default")
        );
        count();
        assert_eq!(
            CStr::from_ptr(abi::get_version()).to_str().ok(),
            Some("2.0")
        );
    }
    h.free_fixture(fx);
}

/// After `fmi2Terminate`: stepping, setting and terminating again are refused; getters and
/// `fmi2Reset` work.
pub fn calls_after_terminate<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let refused: [(&str, Func); 4] = [
        ("fmi2DoStep", Func::DoStep),
        ("fmi2SetReal", Func::SetReal),
        ("fmi2Terminate", Func::Terminate),
        ("fmi2ExitInitializationMode", Func::ExitInitializationMode),
    ];
    let fx = h.fixture();
    for (name, f) in refused {
        let c = h.in_state(State::Terminated);
        let r = unsafe { h.call(c, f, &fx) }.unwrap_or(fmi2OK);
        h.check(
            &format!("{name} after terminate"),
            r,
            fmi2Error,
            &[name, "state Terminated"],
        );
        h.free(c);
    }
    let c = h.in_state(State::Terminated);
    let _ = h.all_values(c);
    h.check_ok("getters after terminate", fmi2OK, false);
    h.check_ok(
        "fmi2Reset after terminate",
        unsafe { abi::reset::<M>(c) },
        true,
    );
    assert_eq!(unsafe { state_of::<M>(c) }, Some(State::Instantiated));
    h.free(c);
    h.free_fixture(fx);
}

/// After an fmi2Error: only getters, FMU-state functions, Reset and FreeInstance work; an
/// earlier FMU state or a Reset brings the instance back.
pub fn calls_after_error<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for f in [
        Func::DoStep,
        Func::SetReal,
        Func::Terminate,
        Func::EnterInitializationMode,
    ] {
        let c = h.in_state(State::Error);
        let r = unsafe { h.call(c, f, &fx) }.unwrap_or(fmi2OK);
        h.check(
            &format!("{} after error", f.name()),
            r,
            fmi2Error,
            &[f.name(), "state Error"],
        );
        h.free(c);
    }
    let c = h.in_state(State::Error);
    let _ = h.all_values(c);
    h.check_ok("getters after error", fmi2OK, false);
    unsafe {
        h.check_ok(
            "fmi2SetFMUstate after error",
            abi::set_fmu_state::<M>(c, fx.1),
            false,
        );
        assert_eq!(state_of::<M>(c), Some(State::StepComplete));
        h.check_ok(
            "step after restoring",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            true,
        );
    }
    h.free(c);
    let c = h.in_state(State::Error);
    unsafe {
        h.check_ok("fmi2Reset after error", abi::reset::<M>(c), true);
        h.ok(
            "setup",
            abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        );
        h.ok("enter", abi::enter_initialization_mode::<M>(c));
        h.ok("exit", abi::exit_initialization_mode::<M>(c));
        h.check_ok(
            "step after reset",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            true,
        );
    }
    h.free(c);
    h.free_fixture(fx);
}

/// A poisoned (Fatal) instance refuses everything but fmi2FreeInstance and stays Fatal.
pub fn fatal_instance_accepts_only_free<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::Fatal);
    unsafe {
        h.check(
            "fmi2DoStep when Fatal",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            fmi2Error,
            &["state Fatal"],
        );
        h.check(
            "fmi2Reset when Fatal",
            abi::reset::<M>(c),
            fmi2Error,
            &["state Fatal"],
        );
        count();
        assert_eq!(
            state_of::<M>(c),
            Some(State::Fatal),
            "a refused call must not un-poison"
        );
        abi::free_instance::<M>(c);
    }
    h.take();
}
