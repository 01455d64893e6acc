//! The `sling_set` FMU: nine slings, algebraic (no state), feedthrough from every input.

use crate::physics::{self, Params, Pose, N};
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, Causality, ModelDescription, Variability};
use serde::{Deserialize, Serialize};

/// Value references (Real unless noted).
pub mod vr {
    use super::N;
    pub const BARGE_HEAVE: u32 = 0;
    pub const BARGE_PITCH: u32 = 1;
    pub const WRECK_HEAVE: u32 = 2;
    pub const WRECK_PITCH: u32 = 3;
    /// `sling[i].x_c` = X_C + i − 1.
    pub const X_C: u32 = 4;
    pub const STIFFNESS: u32 = X_C + N as u32;
    pub const STATIC_TENSION: u32 = STIFFNESS + 1;
    pub const STATIC_TENSION_WRECK: u32 = STIFFNESS + 2;
    pub const OVERLOAD_TENSION: u32 = STIFFNESS + 3;
    /// `barge_x[i]` = BARGE_X + i − 1.
    pub const BARGE_X: u32 = STIFFNESS + 4;
    /// `wreck_x[i]` = WRECK_X + i − 1.
    pub const WRECK_X: u32 = BARGE_X + N as u32;
    /// `sling[i].tension` = TENSION + i − 1.
    pub const TENSION: u32 = WRECK_X + N as u32;
    /// `sling[i].elongation` = ELONGATION + i − 1.
    pub const ELONGATION: u32 = TENSION + N as u32;
    pub const FORCE: u32 = ELONGATION + N as u32;
    pub const MOMENT: u32 = FORCE + 1;
    pub const MAX_TENSION: u32 = FORCE + 2;
    /// Boolean `sling[i].slack` = SLACK + i − 1.
    pub const SLACK: u32 = 0;
    /// Boolean `sling[i].overload` = OVERLOAD + i − 1.
    pub const OVERLOAD: u32 = N as u32;
}

/// The sling set (parameters only; it has no state).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SlingSet {
    pub params: Params,
    any_slack: bool,
}

impl SlingSet {
    fn read_params(values: &Values) -> Result<Params, ModelError> {
        let mut p = Params {
            stiffness_n_m: values.real(vr::STIFFNESS),
            static_tension_top_n: values.real(vr::STATIC_TENSION),
            static_tension_wreck_n: values.real(vr::STATIC_TENSION_WRECK),
            overload_tension_n: values.real(vr::OVERLOAD_TENSION),
            ..Params::default()
        };
        for (i, (bx, wx)) in p
            .barge_x_m
            .iter_mut()
            .zip(p.wreck_x_m.iter_mut())
            .enumerate()
        {
            *bx = values.real(vr::BARGE_X + i as u32);
            *wx = values.real(vr::WRECK_X + i as u32);
        }
        p.validate().map_err(ModelError::Error)?;
        Ok(p)
    }

    fn compute(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let barge = Pose {
            heave_m: values.real(vr::BARGE_HEAVE),
            pitch_rad: values.real(vr::BARGE_PITCH),
        };
        let wreck = Pose {
            heave_m: values.real(vr::WRECK_HEAVE),
            pitch_rad: values.real(vr::WRECK_PITCH),
        };
        let mut xc = [0.0; N];
        for (i, x) in xc.iter_mut().enumerate() {
            *x = values.real(vr::X_C + i as u32);
        }
        let finite = [
            barge.heave_m,
            barge.pitch_rad,
            wreck.heave_m,
            wreck.pitch_rad,
        ]
        .iter()
        .chain(xc.iter())
        .all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::Error(format!(
                "inputs at t = {t}: expected finite barge_heave/barge_pitch/wreck_heave/wreck_pitch/sling[i].x_c, found {barge:?} {wreck:?} {xc:?}"
            )));
        }
        let l = physics::tensions(&self.params, &barge, &wreck, &xc);
        let mut slack = false;
        for (i, s) in l.slings.iter().enumerate() {
            values.set_real(vr::TENSION + i as u32, s.tension_top_n);
            values.set_real(vr::ELONGATION + i as u32, s.elongation_m);
            values.set_boolean(vr::SLACK + i as u32, s.slack);
            values.set_boolean(vr::OVERLOAD + i as u32, s.overload);
            slack |= s.slack;
        }
        values.set_real(vr::FORCE, l.force_n);
        values.set_real(vr::MOMENT, l.moment_n_m);
        values.set_real(vr::MAX_TENSION, l.max_tension_n);
        if slack && !self.any_slack {
            log.log_with(LogLevel::Warning, "logPhysics", &|| {
                format!("a sling went slack at t = {t}")
            });
        }
        self.any_slack = slack;
        Ok(())
    }
}

fn name(prefix: &str, i: usize, suffix: &str) -> String {
    format!("{prefix}[{}]{suffix}", i + 1)
}

impl Model for SlingSet {
    fn description() -> ModelDescription {
        use Causality::{Input, Output, Parameter};
        use Variability::{Continuous, Discrete, Fixed};
        let d = Params::default();
        let mut b = Builder::new(
            "sling_set",
            "Nine vertical linear-spring lifting slings (Zhang et al. 2023, Eqs. 2-6, 10), algebraic, deviation force and moment on the wreck",
        );
        b.log_category("logPhysics", "Slack onsets");
        b.default_experiment(0.0, 200.0, 1e-3);
        b.real(vr::BARGE_HEAVE, "barge_heave", Input, Continuous)
            .unit("m")
            .start(0.0)
            .describe("True barge heave z_b");
        b.real(vr::BARGE_PITCH, "barge_pitch", Input, Continuous)
            .unit("rad")
            .display_unit("deg")
            .start(0.0)
            .describe("True barge pitch, paper convention (+x end up)");
        b.real(vr::WRECK_HEAVE, "wreck_heave", Input, Continuous)
            .unit("m")
            .start(0.0)
            .describe("Wreck heave about static equilibrium");
        b.real(vr::WRECK_PITCH, "wreck_pitch", Input, Continuous)
            .unit("rad")
            .display_unit("deg")
            .start(0.0)
            .describe("Wreck pitch, paper convention (+x end up)");
        let xc_names: Vec<String> = (0..N).map(|i| name("sling", i, ".x_c")).collect();
        for (i, n) in xc_names.iter().enumerate() {
            b.real(vr::X_C + i as u32, n, Input, Continuous)
                .unit("m")
                .start(0.0)
                .describe("SAHC displacement of this lifter (extension lengthens the sling)");
        }
        b.real(vr::STIFFNESS, "stiffness", Parameter, Fixed)
            .unit("N/m")
            .start(d.stiffness_n_m)
            .describe("k_s per sling (Table 3)");
        b.real(vr::STATIC_TENSION, "static_tension", Parameter, Fixed)
            .unit("N")
            .display_unit("kN")
            .start(d.static_tension_top_n)
            .describe("Static top tension per sling, 572 t*g (Sect. 2.1)");
        b.real(vr::STATIC_TENSION_WRECK, "static_tension_wreck", Parameter, Fixed)
            .unit("N")
            .display_unit("kN")
            .start(d.static_tension_wreck_n)
            .describe("Static wreck-end tension per sling, 518 t*g (Sect. 2.1); slack when the wreck end reaches 0");
        b.real(vr::OVERLOAD_TENSION, "overload_tension", Parameter, Fixed)
            .unit("N")
            .display_unit("kN")
            .start(d.overload_tension_n)
            .describe("Top tension flagged as overload: (500 t claw rating + 240 t claw + 53.98 t sling)*g");
        for (i, x) in d.barge_x_m.iter().enumerate() {
            b.real(
                vr::BARGE_X + i as u32,
                &name("barge_x", i, ""),
                Parameter,
                Fixed,
            )
            .unit("m")
            .start(*x)
            .describe("Lifter x on the barge");
        }
        for (i, x) in d.wreck_x_m.iter().enumerate() {
            b.real(
                vr::WRECK_X + i as u32,
                &name("wreck_x", i, ""),
                Parameter,
                Fixed,
            )
            .unit("m")
            .start(*x)
            .describe("Lifted point x on the wreck");
        }
        let base: [&str; 4] = ["barge_heave", "barge_pitch", "wreck_heave", "wreck_pitch"];
        for (i, xn) in xc_names.iter().enumerate() {
            let deps = [base[0], base[1], base[2], base[3], xn.as_str()];
            b.real(
                vr::TENSION + i as u32,
                &name("sling", i, ".tension"),
                Output,
                Continuous,
            )
            .unit("N")
            .display_unit("kN")
            .depends_on(&deps)
            .describe("Top tension, static + k_s*dl, wreck end clamped at 0 when slack");
        }
        for (i, xn) in xc_names.iter().enumerate() {
            let deps = [base[0], base[1], base[2], base[3], xn.as_str()];
            b.real(
                vr::ELONGATION + i as u32,
                &name("sling", i, ".elongation"),
                Output,
                Continuous,
            )
            .unit("m")
            .depends_on(&deps)
            .describe("Elongation dl from the static state (Eq. 4)");
        }
        let mut all: Vec<&str> = base.to_vec();
        all.extend(xc_names.iter().map(|s| s.as_str()));
        b.real(vr::FORCE, "force", Output, Continuous)
            .unit("N")
            .display_unit("kN")
            .depends_on(&all)
            .describe("Deviation force on the wreck (upward), sum of dynamic sling tensions");
        b.real(vr::MOMENT, "moment", Output, Continuous)
            .unit("N.m")
            .depends_on(&all)
            .describe("Deviation moment on the wreck (Eq. 10), positive raises +x");
        b.real(vr::MAX_TENSION, "max_tension", Output, Continuous)
            .unit("N")
            .display_unit("kN")
            .depends_on(&all)
            .describe("Largest top tension");
        for (i, xn) in xc_names.iter().enumerate() {
            let deps = [base[0], base[1], base[2], base[3], xn.as_str()];
            b.boolean(
                vr::SLACK + i as u32,
                &name("sling", i, ".slack"),
                Output,
                Discrete,
            )
            .depends_on(&deps)
            .describe("Wreck end slack (tension clamped)");
        }
        for (i, xn) in xc_names.iter().enumerate() {
            let deps = [base[0], base[1], base[2], base[3], xn.as_str()];
            b.boolean(
                vr::OVERLOAD + i as u32,
                &name("sling", i, ".overload"),
                Output,
                Discrete,
            )
            .depends_on(&deps)
            .describe("Top tension above overload_tension");
        }
        b.finish()
    }

    fn instantiate(
        _ctx: &InstantiateContext,
        values: &mut Values,
        log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        let mut m = SlingSet {
            params: Params::default(),
            any_slack: false,
        };
        m.compute(values, 0.0, log)?;
        Ok(m)
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.params = Self::read_params(values)?;
        self.compute(values, t, log)
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.compute(values, t + h, log)
    }

    fn update_outputs(&mut self, values: &mut Values, t: f64) -> Result<(), ModelError> {
        self.compute(values, t, &mut fmi2_export::NoLog)
    }
}
