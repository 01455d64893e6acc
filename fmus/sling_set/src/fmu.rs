//! The `sling_set` FMU: nine slings, algebraic (no state), feedthrough from every input.
//!
//! Each variable is declared once, in the `variables!` table: the value references, the model
//! description and the parameter range checks come from it.

use crate::physics::{self, Params, Pose, N};
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, ModelDescription};
use serde::{Deserialize, Serialize};

/// Every input: the feedthrough dependencies of the outputs that sum over the slings.
const ALL_INPUTS: &[&str] = &[
    "barge_heave",
    "barge_pitch",
    "wreck_heave",
    "wreck_pitch",
    "sling[1].x_c",
    "sling[2].x_c",
    "sling[3].x_c",
    "sling[4].x_c",
    "sling[5].x_c",
    "sling[6].x_c",
    "sling[7].x_c",
    "sling[8].x_c",
    "sling[9].x_c",
];

/// The inputs one sling's outputs depend on: the two poses and its own lifter.
const OWN_INPUTS: &[&str] = &[
    "barge_heave",
    "barge_pitch",
    "wreck_heave",
    "wreck_pitch",
    "sling[{}].x_c",
];

fmi2_export::variables! {
    fn table() -> [Params] { let d = Params::default(); };
    Real BARGE_HEAVE: Input Continuous "barge_heave" .unit("m").start(0.0)
        .describe("True barge heave z_b");
    Real BARGE_PITCH: Input Continuous "barge_pitch" .unit("rad").display_unit("deg").start(0.0)
        .describe("True barge pitch, paper convention (+x end up)");
    Real WRECK_HEAVE: Input Continuous "wreck_heave" .unit("m").start(0.0)
        .describe("Wreck heave about static equilibrium");
    Real WRECK_PITCH: Input Continuous "wreck_pitch" .unit("rad").display_unit("deg").start(0.0)
        .describe("Wreck pitch, paper convention (+x end up)");
    /// `sling[i].x_c` = X_C + i − 1.
    Real X_C[N]: Input Continuous "sling[{}].x_c" .unit("m").start(0.0)
        .describe("SAHC displacement of this lifter (extension lengthens the sling)");
    Real STIFFNESS: Parameter Fixed "stiffness" .unit("N/m").start(d.stiffness_n_m).above(0.0)
        .bind_f64(|p| &mut p.stiffness_n_m).describe("k_s per sling (Table 3)");
    Real STATIC_TENSION: Parameter Fixed "static_tension" .unit("N").display_unit("kN")
        .start(d.static_tension_top_n).above(0.0).bind_f64(|p| &mut p.static_tension_top_n)
        .describe("Static top tension per sling, 572 t*g (Sect. 2.1)");
    Real STATIC_TENSION_WRECK: Parameter Fixed "static_tension_wreck" .unit("N")
        .display_unit("kN").start(d.static_tension_wreck_n).above(0.0)
        .bind_f64(|p| &mut p.static_tension_wreck_n)
        .describe("Static wreck-end tension per sling, 518 t*g (Sect. 2.1); slack when the wreck end reaches 0");
    Real OVERLOAD_TENSION: Parameter Fixed "overload_tension" .unit("N").display_unit("kN")
        .start(d.overload_tension_n).above(0.0).bind_f64(|p| &mut p.overload_tension_n)
        .describe("Top tension flagged as overload: (500 t claw rating + 240 t claw + 53.98 t sling)*g");
    /// `barge_x[i]` = BARGE_X + i − 1.
    Real BARGE_X[N]: Parameter Fixed "barge_x[{}]" .unit("m").start(d.barge_x_m.to_vec())
        .bind_f64_at(|p, i| p.barge_x_m.get_mut(i)).describe("Lifter x on the barge");
    /// `wreck_x[i]` = WRECK_X + i − 1.
    Real WRECK_X[N]: Parameter Fixed "wreck_x[{}]" .unit("m").start(d.wreck_x_m.to_vec())
        .bind_f64_at(|p, i| p.wreck_x_m.get_mut(i)).describe("Lifted point x on the wreck");
    /// `sling[i].tension` = TENSION + i − 1.
    Real TENSION[N]: Output Continuous "sling[{}].tension" .unit("N").display_unit("kN")
        .depends_on(OWN_INPUTS)
        .describe("Top tension, static + k_s*dl, wreck end clamped at 0 when slack");
    /// `sling[i].elongation` = ELONGATION + i − 1.
    Real ELONGATION[N]: Output Continuous "sling[{}].elongation" .unit("m")
        .depends_on(OWN_INPUTS).describe("Elongation dl from the static state (Eq. 4)");
    Real FORCE: Output Continuous "force" .unit("N").display_unit("kN").depends_on(ALL_INPUTS)
        .describe("Deviation force on the wreck (upward), sum of dynamic sling tensions");
    Real MOMENT: Output Continuous "moment" .unit("N.m").depends_on(ALL_INPUTS)
        .describe("Deviation moment on the wreck (Eq. 10), positive raises +x");
    Real MAX_TENSION: Output Continuous "max_tension" .unit("N").display_unit("kN")
        .depends_on(ALL_INPUTS).describe("Largest top tension");
    /// Boolean `sling[i].slack` = SLACK + i − 1.
    Boolean SLACK[N]: Output Discrete "sling[{}].slack" .depends_on(OWN_INPUTS)
        .describe("Wreck end slack (tension clamped)");
    /// Boolean `sling[i].overload` = OVERLOAD + i − 1.
    Boolean OVERLOAD[N]: Output Discrete "sling[{}].overload" .depends_on(OWN_INPUTS)
        .describe("Top tension above overload_tension");
}

/// The sling set (parameters only; it has no state).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SlingSet {
    pub params: Params,
    any_slack: bool,
}

impl SlingSet {
    /// The parameters, range-checked by the table; the one rule across two of them here.
    fn read_params(values: &Values) -> Result<Params, ModelError> {
        let mut p = Params::default();
        fmi2_export::table::read(table(), values, &mut p)?;
        if p.static_tension_wreck_n > p.static_tension_top_n {
            return Err(ModelError::Error(format!(
                "static_tension_wreck: expected static_tension_wreck <= static_tension = {} N, found {}",
                p.static_tension_top_n, p.static_tension_wreck_n
            )));
        }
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

impl Model for SlingSet {
    fn description() -> ModelDescription {
        let mut b = Builder::new(
            "sling_set",
            "Nine vertical linear-spring lifting slings (Zhang et al. 2023, Eqs. 2-6, 10), algebraic, deviation force and moment on the wreck",
        );
        b.log_category("logPhysics", "Slack onsets");
        b.default_experiment(0.0, 200.0, 1e-3);
        fmi2_export::table::describe(&mut b, table());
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

#[cfg(test)]
mod tests {
    use super::*;
    use modeldesc::Causality;

    #[test]
    fn summed_outputs_depend_on_every_input() {
        let md = SlingSet::description();
        let inputs: Vec<&str> = md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(inputs, ALL_INPUTS);
    }

    #[test]
    fn wreck_end_tension_above_the_top_tension_is_refused() {
        let mut values = Values::from_description(&SlingSet::description());
        values.set_real(vr::STATIC_TENSION_WRECK, 6e6);
        let e = SlingSet::read_params(&values).unwrap_err();
        let ModelError::Error(m) = e else {
            panic!("{e:?}")
        };
        assert!(
            m.starts_with("static_tension_wreck: expected static_tension_wreck <= static_tension"),
            "{m}"
        );
        assert!(m.ends_with("found 6000000"), "{m}");
    }
}
