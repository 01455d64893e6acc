//! A first-order lag, the test model of this crate: y' = (k*u - y)/tau, solved exactly per
//! step (`y(t+h) = k*u + (y - k*u) * exp(-h/tau)`), with one variable of every FMI type and
//! causality so the conformance tests have something to bite on.
#![allow(dead_code)]

use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, Causality as C, ModelDescription, Variability as V};
use serde::{Deserialize, Serialize};

/// Real value references.
pub const U: u32 = 0;
pub const Y: u32 = 1;
pub const K: u32 = 2;
pub const TAU: u32 = 3;
pub const Y0: u32 = 4;
pub const U_GAIN: u32 = 5;
pub const PI: u32 = 6;
/// Integer value references.
pub const STEPS: u32 = 0;
pub const SUBSTEPS: u32 = 1;
/// Boolean value references.
pub const HOLD: u32 = 0;
/// String value references.
pub const LABEL: u32 = 0;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Lag {
    y: f64,
    steps: i32,
}

impl Model for Lag {
    fn description() -> ModelDescription {
        let mut b = Builder::new("lag", "First-order lag test model");
        b.default_experiment(0.0, 10.0, 0.1);
        b.real(U, "u", C::Input, V::Continuous)
            .start(0.0)
            .min(-100.0)
            .max(100.0)
            .describe("input");
        b.real(Y, "y", C::Output, V::Continuous)
            .depends_on(&[])
            .describe("lagged output");
        b.real(K, "k", C::Parameter, V::Fixed)
            .start(2.0)
            .min(0.0)
            .describe("gain");
        b.real(TAU, "tau", C::Parameter, V::Tunable)
            .unit("s")
            .start(0.5)
            .min(1e-6)
            .describe("time constant");
        b.real(Y0, "y0", C::Parameter, V::Fixed)
            .start(0.0)
            .describe("initial output");
        b.real(U_GAIN, "u_gain", C::Output, V::Continuous)
            .depends_on(&["u"])
            .describe("k*u (feedthrough)");
        b.real(PI, "pi", C::Local, V::Constant)
            .start(std::f64::consts::PI)
            .describe("a constant");
        b.integer(STEPS, "steps", C::Output, V::Discrete)
            .depends_on(&[])
            .describe("steps taken");
        b.integer(SUBSTEPS, "substeps", C::Parameter, V::Fixed)
            .start_int(4)
            .min(1.0)
            .max(1000.0);
        b.boolean(HOLD, "hold", C::Input, V::Discrete)
            .start_bool(false)
            .describe("freeze the output");
        b.string(LABEL, "label", C::Parameter, V::Fixed)
            .start_str("lag");
        b.finish()
    }

    fn instantiate(
        _ctx: &InstantiateContext,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        Ok(Lag { y: 0.0, steps: 0 })
    }

    fn exit_initialization(
        &mut self,
        v: &mut Values,
        _t: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        if v.real(TAU) <= 0.0 {
            return Err(ModelError::Error(format!(
                "tau = {} must be > 0",
                v.real(TAU)
            )));
        }
        self.y = v.real(Y0);
        self.steps = 0;
        self.write(v);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let target = v.real(K) * v.real(U);
        if !v.boolean(HOLD) {
            self.y = target + (self.y - target) * (-h / v.real(TAU)).exp();
        }
        if h > 100.0 * v.real(TAU) {
            log.log(
                LogLevel::Warning,
                "logStatusWarning",
                "step much longer than tau",
            );
        }
        self.steps += 1;
        self.write(v);
        Ok(())
    }

    fn update_outputs(&mut self, v: &mut Values, _t: f64) -> Result<(), ModelError> {
        self.write(v);
        Ok(())
    }
}

impl Lag {
    fn write(&self, v: &mut Values) {
        v.set_real(Y, self.y);
        v.set_real(U_GAIN, v.real(K) * v.real(U));
        v.set_integer(STEPS, self.steps);
    }
}
