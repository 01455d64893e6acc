//! The layer's own behaviour with misbehaving models (panics, model errors, discards,
//! warnings) and the lag model through the whole sequence, through the same `abi` functions
//! the exported symbols call.
#![allow(clippy::missing_safety_doc)]

mod common;

use common::*;
use fmi2_conformance::{state_of, Ctx, Harness};
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, State, Values};
use modeldesc::{Builder, Causality as C, ModelDescription, Variability as V};
use serde::{Deserialize, Serialize};
use std::ptr::{null, null_mut};

/// What a misbehaving model does wrong.
trait Mischief {
    const NAME: &'static str;
    fn on_instantiate() -> Result<(), ModelError> {
        Ok(())
    }
    fn on_exit_init() -> Result<(), ModelError> {
        Ok(())
    }
    fn on_step(_n: u32) -> Result<(), ModelError> {
        Ok(())
    }
    fn panics_in_description() -> bool {
        false
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Bad<X> {
    n: u32,
    #[serde(skip)]
    _x: std::marker::PhantomData<X>,
}

impl<X: Mischief + Clone + Send + 'static> Model for Bad<X> {
    fn description() -> ModelDescription {
        if X::panics_in_description() {
            panic!("boom in description");
        }
        let mut b = Builder::new(X::NAME, "misbehaving test model");
        b.real(0, "x", C::Output, V::Continuous).depends_on(&[]);
        b.finish()
    }
    fn instantiate(
        _: &InstantiateContext,
        _: &mut Values,
        _: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        X::on_instantiate()?;
        Ok(Bad {
            n: 0,
            _x: std::marker::PhantomData,
        })
    }
    fn exit_initialization(
        &mut self,
        _: &mut Values,
        _: f64,
        _: &mut dyn Log,
    ) -> Result<(), ModelError> {
        X::on_exit_init()
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        _: f64,
        _: f64,
        _: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.n += 1;
        X::on_step(self.n)?;
        v.set_real(0, f64::from(self.n));
        Ok(())
    }
}

macro_rules! mischief {
    ($t:ident, $name:literal, $($body:tt)*) => {
        #[derive(Debug, Clone, Serialize, Deserialize)]
        struct $t;
        impl Mischief for $t {
            const NAME: &'static str = $name;
            $($body)*
        }
    };
}

mischief!(
    PanicStep,
    "panic_step",
    fn on_step(n: u32) -> Result<(), ModelError> {
        if n == 2 {
            panic!("boom in do_step at step {n}")
        }
        Ok(())
    }
);
mischief!(
    PanicInst,
    "panic_inst",
    fn on_instantiate() -> Result<(), ModelError> {
        panic!("boom in instantiate")
    }
);
mischief!(
    PanicDesc,
    "panic_desc",
    fn panics_in_description() -> bool {
        true
    }
);
mischief!(
    DiscardStep,
    "discard_step",
    fn on_step(n: u32) -> Result<(), ModelError> {
        if n == 2 {
            return Err(ModelError::Discard("solver did not converge".into()));
        }
        Ok(())
    }
);
mischief!(
    ErrorInit,
    "error_init",
    fn on_exit_init() -> Result<(), ModelError> {
        Err(ModelError::Error(
            "parameter \"mass\" = -1 kg, expected > 0".into(),
        ))
    }
);
mischief!(
    FatalStep,
    "fatal_step",
    fn on_step(_n: u32) -> Result<(), ModelError> {
        Err(ModelError::Fatal("internal state corrupt".into()))
    }
);
mischief!(
    IndexPanic,
    "index_panic",
    fn on_step(_n: u32) -> Result<(), ModelError> {
        let v: Vec<f64> = Vec::new();
        let i = v.len() + 3;
        #[allow(clippy::indexing_slicing)]
        let _ = v[i];
        Ok(())
    }
);

fn ctx() -> Ctx {
    Ctx::none()
}

#[test]
fn panic_in_do_step_is_fatal_logged_and_the_host_survives() {
    let h = Harness::<Bad<PanicStep>>::new(&ctx());
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check_ok(
            "step 1",
            abi::do_step::<Bad<PanicStep>>(c, 0.0, 0.1, fmi2True),
            false,
        );
        h.check(
            "step 2 panics",
            abi::do_step::<Bad<PanicStep>>(c, 0.1, 0.1, fmi2True),
            fmi2Fatal,
            &[
                "fmi2DoStep",
                "panic",
                "boom in do_step at step 2",
                "poisoned",
            ],
        );
        assert_eq!(state_of::<Bad<PanicStep>>(c), Some(State::Fatal));
        h.check(
            "step after fatal",
            abi::do_step::<Bad<PanicStep>>(c, 0.1, 0.1, fmi2True),
            fmi2Error,
            &["state Fatal"],
        );
        let mut x = 0.0;
        h.check(
            "get after fatal",
            abi::get_real::<Bad<PanicStep>>(c, &0, 1, &mut x),
            fmi2Error,
            &["state Fatal"],
        );
        abi::free_instance::<Bad<PanicStep>>(c);
    }
    // Still alive: a second instance works.
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check_ok(
            "new instance step",
            abi::do_step::<Bad<PanicStep>>(c, 0.0, 0.1, fmi2True),
            false,
        );
    }
    h.free(c);
}

#[test]
fn an_indexing_panic_is_caught_too() {
    let h = Harness::<Bad<IndexPanic>>::new(&ctx());
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check(
            "index out of bounds",
            abi::do_step::<Bad<IndexPanic>>(c, 0.0, 0.1, fmi2True),
            fmi2Fatal,
            &["panic", "index out of bounds"],
        );
        abi::free_instance::<Bad<IndexPanic>>(c);
    }
}

#[test]
fn panic_in_instantiate_returns_null_with_a_fatal_message() {
    let h = Harness::<Bad<PanicInst>>::new(&ctx());
    let c = h.instantiate_raw(
        h.name.as_ptr(),
        fmi2CoSimulation,
        h.guid.as_ptr(),
        null(),
        h_callbacks(&h),
        false,
    );
    assert!(c.is_null());
    h.check(
        "instantiate panics",
        fmi2Fatal,
        fmi2Fatal,
        &["fmi2Instantiate", "panic", "boom in instantiate"],
    );
}

#[test]
fn panic_in_description_returns_null_with_a_fatal_message() {
    // The harness itself needs the description; build the call by hand.
    let h = Harness::<Bad<ErrorInit>>::new(&ctx()); // only for its recording logger
    let c = unsafe {
        abi::instantiate::<Bad<PanicDesc>>(
            h.name.as_ptr(),
            fmi2CoSimulation,
            c"{x}".as_ptr(),
            null(),
            h_callbacks(&h),
            fmi2False,
            fmi2False,
        )
    };
    assert!(c.is_null());
    h.check(
        "description panics",
        fmi2Fatal,
        fmi2Fatal,
        &["fmi2Instantiate", "boom in description"],
    );
    assert!(abi::model_description_xml::<Bad<PanicDesc>>().is_null());
}

/// The harness's callback struct (same recorder).
fn h_callbacks<M: Model>(h: &Harness<M>) -> *const fmi2CallbackFunctions {
    h.callbacks_ptr()
}

#[test]
fn model_discard_gives_step_failed_and_status_queries_work() {
    type M = Bad<DiscardStep>;
    let h = Harness::<M>::new(&ctx());
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check_ok("step 1", abi::do_step::<M>(c, 0.0, 0.1, fmi2True), false);
        h.check(
            "step 2 discards",
            abi::do_step::<M>(c, 0.1, 0.1, fmi2True),
            fmi2Discard,
            &["fmi2DoStep", "solver did not converge"],
        );
        assert_eq!(state_of::<M>(c), Some(State::StepFailed));
        let mut t = -1.0;
        h.check_ok(
            "last successful time",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t),
            false,
        );
        assert_eq!(t, 0.1);
        let mut b = fmi2True;
        h.check_ok(
            "terminated?",
            abi::get_boolean_status::<M>(c, fmi2Terminated, &mut b),
            false,
        );
        assert_eq!(b, fmi2False);
        h.check(
            "no step from StepFailed",
            abi::do_step::<M>(c, 0.1, 0.1, fmi2True),
            fmi2Error,
            &["state StepFailed"],
        );
    }
    h.free(c);
    let c = h.in_state(State::StepComplete);
    unsafe {
        let _ = abi::do_step::<M>(c, 0.0, 0.1, fmi2True);
        let _ = abi::do_step::<M>(c, 0.1, 0.1, fmi2True);
        h.take();
        h.check_ok("terminate from StepFailed", abi::terminate::<M>(c), false);
    }
    h.free(c);
}

#[test]
fn model_error_and_fatal_map_to_status_and_state() {
    let h = Harness::<Bad<ErrorInit>>::new(&ctx());
    let c = h.in_state(State::InitializationMode);
    unsafe {
        h.check(
            "exit init error",
            abi::exit_initialization_mode::<Bad<ErrorInit>>(c),
            fmi2Error,
            &["fmi2ExitInitializationMode", "\"mass\"", "expected > 0"],
        );
        assert_eq!(state_of::<Bad<ErrorInit>>(c), Some(State::Error));
    }
    h.free(c);
    let h = Harness::<Bad<FatalStep>>::new(&ctx());
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check(
            "fatal step",
            abi::do_step::<Bad<FatalStep>>(c, 0.0, 0.1, fmi2True),
            fmi2Fatal,
            &["internal state corrupt"],
        );
        assert_eq!(state_of::<Bad<FatalStep>>(c), Some(State::Fatal));
        abi::free_instance::<Bad<FatalStep>>(c);
    }
}

// ---- the lag model through the whole sequence -------------------------------------------------

unsafe fn get(c: fmi2Component, vr: u32) -> f64 {
    let mut x = f64::NAN;
    assert_eq!(unsafe { abi::get_real::<Lag>(c, &vr, 1, &mut x) }, fmi2OK);
    x
}

unsafe fn set(c: fmi2Component, vr: u32, x: f64) -> fmi2Status {
    unsafe { abi::set_real::<Lag>(c, &vr, 1, &x) }
}

#[test]
fn lag_step_response_matches_the_closed_form() {
    let h = Harness::<Lag>::new(&ctx());
    let c = h.in_state(State::InitializationMode);
    unsafe {
        assert_eq!(set(c, U, 1.0), fmi2OK);
        // feedthrough refreshed before a Get in initialization mode
        assert_eq!(get(c, U_GAIN), 2.0);
        assert_eq!(abi::exit_initialization_mode::<Lag>(c), fmi2OK);
        let dt = 0.1;
        for k in 0..50u32 {
            assert_eq!(
                abi::do_step::<Lag>(c, f64::from(k) * dt, dt, fmi2False),
                fmi2OK
            );
            let t = f64::from(k + 1) * dt;
            let exact = 2.0 * (1.0 - (-t / 0.5).exp());
            assert!(
                (get(c, Y) - exact).abs() < 1e-12,
                "t = {t}: {} vs {exact}",
                get(c, Y)
            );
        }
        let mut n = 0;
        assert_eq!(abi::get_integer::<Lag>(c, &STEPS, 1, &mut n), fmi2OK);
        assert_eq!(n, 50);
        // Setting an input in StepComplete refreshes the feedthrough output.
        assert_eq!(set(c, U, -1.5), fmi2OK);
        assert_eq!(get(c, U_GAIN), -3.0);
        // Tunable parameter after init is fine; hold freezes the output.
        assert_eq!(set(c, TAU, 1.0), fmi2OK);
        let hold = fmi2True;
        assert_eq!(abi::set_boolean::<Lag>(c, &HOLD, 1, &hold), fmi2OK);
        let y = get(c, Y);
        assert_eq!(abi::do_step::<Lag>(c, 5.0, dt, fmi2False), fmi2OK);
        assert_eq!(get(c, Y), y);
        let mut label: fmi2String = null();
        assert_eq!(abi::get_string::<Lag>(c, &LABEL, 1, &mut label), fmi2OK);
        assert_eq!(std::ffi::CStr::from_ptr(label).to_str().unwrap(), "lag");
        assert_eq!(abi::terminate::<Lag>(c), fmi2OK);
    }
    h.free(c);
}

#[test]
fn model_warning_gives_fmi2_warning_and_is_logged_only_when_enabled() {
    let h = Harness::<Lag>::new(&ctx());
    for on in [false, true] {
        let c = h.in_state_with(State::StepComplete, on, None);
        // h = 100 s >> tau = 0.5 s: the model logs a warning
        let s = unsafe { abi::do_step::<Lag>(c, 0.0, 100.0, fmi2True) };
        assert_eq!(s, fmi2Warning);
        let msgs = h.take();
        let warned = msgs
            .iter()
            .any(|m| m.status == fmi2Warning && m.message.contains("much longer than tau"));
        assert_eq!(warned, on, "logging {on}: {msgs:?}");
        h.free(c);
    }
}

#[test]
fn input_out_of_range_is_a_warning_parameter_out_of_range_an_error() {
    let h = Harness::<Lag>::new(&ctx());
    let c = h.in_state_with(State::StepComplete, true, None);
    unsafe {
        h.check(
            "u = 200",
            set(c, U, 200.0),
            fmi2Warning,
            &["\"u\"", "outside", "[-100, 100]"],
        );
        assert_eq!(get(c, U), 200.0, "an input out of range is kept");
    }
    h.free(c);
    let c = h.in_state(State::InitializationMode);
    unsafe {
        let before = get(c, K);
        let vrs = [TAU, K];
        let vals = [0.7, -1.0];
        h.check(
            "k = -1",
            abi::set_real::<Lag>(c, vrs.as_ptr(), 2, vals.as_ptr()),
            fmi2Error,
            &["\"k\"", "outside"],
        );
        // nothing was written, not even the valid first value
        assert_eq!(get(c, K), before);
        assert_eq!(get(c, TAU), 0.5);
    }
    h.free(c);
}

#[test]
fn messages_are_passed_as_data_never_as_format() {
    let h = Harness::<Lag>::new(&ctx());
    let c = h.in_state(State::InitializationMode);
    unsafe {
        let bogus = [c"%s%s%n%x".as_ptr()];
        // The recorder asserts the format string is exactly "%s" and the text arrives intact.
        h.check(
            "format specifiers in a category name",
            abi::set_debug_logging::<Lag>(c, fmi2True, 1, bogus.as_ptr()),
            fmi2Error,
            &["%s%s%n%x"],
        );
    }
    h.free(c);
}

#[test]
fn get_types_platform_version_and_description_symbol() {
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(abi::get_types_platform())
                .to_str()
                .unwrap(),
            "default"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(abi::get_version())
                .to_str()
                .unwrap(),
            "2.0"
        );
        assert!(!abi::model_description_xml::<Lag>().is_null());
    }
    let _ = (null_mut::<u8>(), LogLevel::Ok);
}
