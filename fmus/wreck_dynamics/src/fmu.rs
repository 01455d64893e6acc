//! The `wreck_dynamics` FMU: RK4 sub-steps on the grid `t0 + n·dt`, force and moment held.
//!
//! Each variable is declared once, in the `variables!` table: the value references, the model
//! description and the parameter range checks come from it.

use crate::physics::{self, MassVariant, Params, State};
use fmi2_export::stepping::Grid;
use fmi2_export::{InstantiateContext, Log, Model, ModelError, Values};
use modeldesc::{Builder, ModelDescription};
use serde::{Deserialize, Serialize};

/// The parameters as read, before the mass variant picks the mass and inertia in use.
#[derive(Default)]
struct Settings {
    params: Params,
    mass_variant: i32,
    internal_step_s: f64,
    heave_start_m: f64,
    pitch_start_rad: f64,
}

fmi2_export::variables! {
    fn table() -> [Settings] { let d = Params::default(); };
    Real FORCE: Input Continuous "force" .unit("N").display_unit("kN").start(0.0)
        .describe("Deviation of the total sling force from its static value (upward)");
    Real MOMENT: Input Continuous "moment" .unit("N.m").start(0.0)
        .describe("Deviation sling moment (Eq. 10), positive raises +x");
    Real MASS: Parameter Fixed "mass" .unit("kg").start(d.mass_kg).above(0.0)
        .bind_f64(|s| &mut s.params.mass_kg)
        .describe("Wreck mass before k_add; used when mass_variant = 2 (default = variant B, 4660 t)");
    Real INERTIA: Parameter Fixed "inertia" .unit("kg.m2").start(d.inertia_kg_m2).above(0.0)
        .bind_f64(|s| &mut s.params.inertia_kg_m2)
        .describe("Pitch inertia before k_add; used when mass_variant = 2 (default = variant B)");
    Real ADDED_MASS_FACTOR: Parameter Fixed "added_mass_factor" .start(d.added_mass_factor)
        .above(0.0).bind_f64(|s| &mut s.params.added_mass_factor)
        .describe("k_add on mass and inertia (Table 3)");
    Real CD: Parameter Fixed "cd" .start(d.cd).min(0.0).bind_f64(|s| &mut s.params.cd)
        .describe("Drag shape coefficient C_D (not in the paper; 0 = no drag)");
    Real LENGTH: Parameter Fixed "length" .unit("m").start(d.length_m).above(0.0)
        .bind_f64(|s| &mut s.params.length_m).describe("L_w (Sect. 2.1)");
    Real BREADTH: Parameter Fixed "breadth" .unit("m").start(d.breadth_m).above(0.0)
        .bind_f64(|s| &mut s.params.breadth_m).describe("B_w (Sect. 2.1)");
    Real RHO_SEA: Parameter Fixed "rho_sea" .unit("kg/m3").start(d.rho_sea_kg_m3).above(0.0)
        .bind_f64(|s| &mut s.params.rho_sea_kg_m3).describe("Sea water density");
    Real INTERNAL_STEP: Parameter Fixed "internal_step" .unit("s").start(1e-3).above(0.0)
        .max(0.05).bind_f64(|s| &mut s.internal_step_s)
        .describe("Fixed RK4 sub-step on the grid t0 + n*dt");
    Real HEAVE_START: Parameter Fixed "heave_start" .unit("m").start(0.0)
        .bind_f64(|s| &mut s.heave_start_m).describe("Initial heave deviation");
    Real PITCH_START: Parameter Fixed "pitch_start" .unit("rad").start(0.0)
        .bind_f64(|s| &mut s.pitch_start_rad).describe("Initial pitch deviation");
    Integer MASS_VARIANT: Parameter Fixed "mass_variant" .start(1).range(0.0, 2.0)
        .bind_i32(|s| &mut s.mass_variant)
        .describe("0 = paper-literal 2500 t / 1.7e9 kg.m2, 1 = wreck + claws 4660 t / 3.14e9 (9 x 518 t per sling), 2 = mass/inertia parameters");
    Real HEAVE: Output Continuous "heave" .unit("m").depends_on(&[])
        .describe("Wreck heave about static equilibrium, upward");
    Real PITCH: Output Continuous "pitch" .unit("rad").display_unit("deg").depends_on(&[])
        .describe("Wreck pitch, +x end up");
    Real HEAVE_RATE: Output Continuous "heave_rate" .unit("m/s").depends_on(&[])
        .describe("Heave velocity");
    Real PITCH_RATE: Output Continuous "pitch_rate" .unit("rad/s").depends_on(&[])
        .describe("Pitch rate");
    Real DYNAMIC_MASS: CalculatedParameter Fixed "dynamic_mass" .unit("kg")
        .describe("k_add * mass in use");
    Real DYNAMIC_INERTIA: CalculatedParameter Fixed "dynamic_inertia" .unit("kg.m2")
        .describe("k_add * inertia in use");
}

/// The wreck.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WreckDynamics {
    pub params: Params,
    pub grid: Grid,
    pub state: State,
}

impl WreckDynamics {
    /// A wreck at rest in static equilibrium with grid t0, dt (for in-process use).
    pub fn with_params(params: Params, dt_s: f64, t0_s: f64) -> Self {
        WreckDynamics {
            params,
            grid: Grid::new(t0_s, dt_s),
            state: State::default(),
        }
    }

    /// Advance to `t_end_s` with the loads held.
    pub fn advance(&mut self, t_end_s: f64, force_n: f64, moment_n_m: f64) {
        while let Some(s) = self.grid.next(t_end_s) {
            self.state = physics::rk4_step(&self.params, &self.state, force_n, moment_n_m, s.h_s);
        }
    }

    fn write_outputs(&self, values: &mut Values) {
        values.set_real(vr::HEAVE, self.state.heave_m);
        values.set_real(vr::PITCH, self.state.pitch_rad);
        values.set_real(vr::HEAVE_RATE, self.state.heave_rate_m_s);
        values.set_real(vr::PITCH_RATE, self.state.pitch_rate_rad_s);
        values.set_real(vr::DYNAMIC_MASS, self.params.dynamic_mass());
        values.set_real(vr::DYNAMIC_INERTIA, self.params.dynamic_inertia());
    }
}

impl Model for WreckDynamics {
    fn description() -> ModelDescription {
        let mut b = Builder::new(
            "wreck_dynamics",
            "Wreck heave and pitch about static equilibrium with quadratic drag (Zhang et al. 2023, Eqs. 7-14)",
        );
        b.default_experiment(0.0, 200.0, 1e-3);
        fmi2_export::table::describe(&mut b, table());
        b.finish()
    }

    fn instantiate(
        _ctx: &InstantiateContext,
        values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        let m = WreckDynamics::with_params(Params::default(), 1e-3, 0.0);
        m.write_outputs(values);
        Ok(m)
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let mut s = Settings::default();
        fmi2_export::table::read(table(), values, &mut s)?;
        let variant = MassVariant::from_int(s.mass_variant).ok_or_else(|| {
            ModelError::Error(format!("mass_variant: no variant {}", s.mass_variant))
        })?;
        let mut p = s.params;
        (p.mass_kg, p.inertia_kg_m2) = variant.mass_inertia((p.mass_kg, p.inertia_kg_m2));
        *self = WreckDynamics::with_params(p, s.internal_step_s, t);
        self.state.heave_m = s.heave_start_m;
        self.state.pitch_rad = s.pitch_start_rad;
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let f = values.real(vr::FORCE);
        let m = values.real(vr::MOMENT);
        if !(f.is_finite() && m.is_finite()) {
            return Err(ModelError::Error(format!(
                "force/moment at t = {t}: expected finite inputs, found {f}, {m}"
            )));
        }
        self.advance(t + h, f, m);
        let s = self.state;
        if ![s.heave_m, s.pitch_rad, s.heave_rate_m_s, s.pitch_rate_rad_s]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(ModelError::Error(format!(
                "state became non-finite in [{t}, {}]: {s:?}",
                t + h
            )));
        }
        self.write_outputs(values);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn initialise(set: impl Fn(&mut Values)) -> Result<WreckDynamics, ModelError> {
        let mut values = Values::from_description(&WreckDynamics::description());
        set(&mut values);
        let mut w = WreckDynamics::with_params(Params::default(), 1e-3, 0.0);
        w.exit_initialization(&mut values, 0.0, &mut fmi2_export::NoLog)?;
        Ok(w)
    }

    #[test]
    fn mass_variant_picks_mass_and_inertia() {
        let w = initialise(|v| {
            v.set_integer(vr::MASS_VARIANT, 2);
            v.set_real(vr::MASS, 3e6);
        })
        .unwrap();
        assert_eq!(w.params.mass_kg, 3e6);
        let w = initialise(|v| v.set_integer(vr::MASS_VARIANT, 0)).unwrap();
        assert_eq!((w.params.mass_kg, w.params.inertia_kg_m2), (2.5e6, 1.7e9));
    }

    #[test]
    fn parameters_outside_their_range_are_refused() {
        let e = initialise(|v| v.set_integer(vr::MASS_VARIANT, 3)).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error("mass_variant: expected 0 <= mass_variant <= 2, found 3".into())
        );
        let e = initialise(|v| v.set_real(vr::INTERNAL_STEP, 0.1)).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error(
                "internal_step: expected 0 < internal_step <= 0.05 s, found 0.1".into()
            )
        );
        let e = initialise(|v| v.set_real(vr::CD, -1.0)).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error("cd: expected cd >= 0, found -1".into())
        );
    }
}
