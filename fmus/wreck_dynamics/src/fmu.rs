//! The `wreck_dynamics` FMU: RK4 sub-steps on the grid `t0 + n·dt`, force and moment held.

use crate::physics::{self, MassVariant, Params, State};
use crate::stepper::Grid;
use fmi2_export::{InstantiateContext, Log, Model, ModelError, Values};
use modeldesc::{Builder, Causality, ModelDescription, Variability};
use serde::{Deserialize, Serialize};

/// Value references (Real unless noted).
pub mod vr {
    pub const FORCE: u32 = 0;
    pub const MOMENT: u32 = 1;
    pub const MASS: u32 = 2;
    pub const INERTIA: u32 = 3;
    pub const ADDED_MASS_FACTOR: u32 = 4;
    pub const CD: u32 = 5;
    pub const LENGTH: u32 = 6;
    pub const BREADTH: u32 = 7;
    pub const RHO_SEA: u32 = 8;
    pub const INTERNAL_STEP: u32 = 9;
    pub const HEAVE_START: u32 = 10;
    pub const PITCH_START: u32 = 11;
    pub const HEAVE: u32 = 12;
    pub const PITCH: u32 = 13;
    pub const HEAVE_RATE: u32 = 14;
    pub const PITCH_RATE: u32 = 15;
    pub const DYNAMIC_MASS: u32 = 16;
    pub const DYNAMIC_INERTIA: u32 = 17;
    /// Integer `mass_variant`.
    pub const MASS_VARIANT: u32 = 0;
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
        use Causality::{CalculatedParameter, Input, Output, Parameter};
        use Variability::{Continuous, Fixed};
        let d = Params::default();
        let mut b = Builder::new(
            "wreck_dynamics",
            "Wreck heave and pitch about static equilibrium with quadratic drag (Zhang et al. 2023, Eqs. 7-14)",
        );
        b.default_experiment(0.0, 200.0, 1e-3);
        b.real(vr::FORCE, "force", Input, Continuous)
            .unit("N")
            .display_unit("kN")
            .start(0.0)
            .describe("Deviation of the total sling force from its static value (upward)");
        b.real(vr::MOMENT, "moment", Input, Continuous)
            .unit("N.m")
            .start(0.0)
            .describe("Deviation sling moment (Eq. 10), positive raises +x");
        let params: [(u32, &str, Option<&str>, f64, &str); 10] = [
            (
                vr::MASS,
                "mass",
                Some("kg"),
                d.mass_kg,
                "Wreck mass before k_add; used when mass_variant = 2 (default = variant B, 4660 t)",
            ),
            (
                vr::INERTIA,
                "inertia",
                Some("kg.m2"),
                d.inertia_kg_m2,
                "Pitch inertia before k_add; used when mass_variant = 2 (default = variant B)",
            ),
            (
                vr::ADDED_MASS_FACTOR,
                "added_mass_factor",
                None,
                d.added_mass_factor,
                "k_add on mass and inertia (Table 3)",
            ),
            (
                vr::CD,
                "cd",
                None,
                d.cd,
                "Drag shape coefficient C_D (not in the paper; 0 = no drag)",
            ),
            (
                vr::LENGTH,
                "length",
                Some("m"),
                d.length_m,
                "L_w (Sect. 2.1)",
            ),
            (
                vr::BREADTH,
                "breadth",
                Some("m"),
                d.breadth_m,
                "B_w (Sect. 2.1)",
            ),
            (
                vr::RHO_SEA,
                "rho_sea",
                Some("kg/m3"),
                d.rho_sea_kg_m3,
                "Sea water density",
            ),
            (
                vr::INTERNAL_STEP,
                "internal_step",
                Some("s"),
                1e-3,
                "Fixed RK4 sub-step on the grid t0 + n*dt",
            ),
            (
                vr::HEAVE_START,
                "heave_start",
                Some("m"),
                0.0,
                "Initial heave deviation",
            ),
            (
                vr::PITCH_START,
                "pitch_start",
                Some("rad"),
                0.0,
                "Initial pitch deviation",
            ),
        ];
        for (r, name, unit, start, desc) in params {
            let v = b
                .real(r, name, Parameter, Fixed)
                .start(start)
                .describe(desc);
            if let Some(u) = unit {
                v.unit(u);
            }
        }
        b.integer(vr::MASS_VARIANT, "mass_variant", Parameter, Fixed)
            .start_int(1)
            .min(0.0)
            .max(2.0)
            .describe("0 = paper-literal 2500 t / 1.7e9 kg.m2, 1 = wreck + claws 4660 t / 3.14e9 (9 x 518 t per sling), 2 = mass/inertia parameters");
        let outs: [(u32, &str, &str, &str); 4] = [
            (
                vr::HEAVE,
                "heave",
                "m",
                "Wreck heave about static equilibrium, upward",
            ),
            (vr::PITCH, "pitch", "rad", "Wreck pitch, +x end up"),
            (vr::HEAVE_RATE, "heave_rate", "m/s", "Heave velocity"),
            (vr::PITCH_RATE, "pitch_rate", "rad/s", "Pitch rate"),
        ];
        for (r, name, unit, desc) in outs {
            let v = b
                .real(r, name, Output, Continuous)
                .unit(unit)
                .depends_on(&[])
                .describe(desc);
            if unit == "rad" {
                v.display_unit("deg");
            }
        }
        b.real(vr::DYNAMIC_MASS, "dynamic_mass", CalculatedParameter, Fixed)
            .unit("kg")
            .describe("k_add * mass in use");
        b.real(
            vr::DYNAMIC_INERTIA,
            "dynamic_inertia",
            CalculatedParameter,
            Fixed,
        )
        .unit("kg.m2")
        .describe("k_add * inertia in use");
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
        let vi = values.integer(vr::MASS_VARIANT);
        let variant = MassVariant::from_int(vi).ok_or_else(|| {
            ModelError::Error(format!("mass_variant: expected 0 (paper-literal), 1 (wreck + claws) or 2 (custom), found {vi}"))
        })?;
        let (m, i) = variant.mass_inertia((values.real(vr::MASS), values.real(vr::INERTIA)));
        let p = Params {
            mass_kg: m,
            inertia_kg_m2: i,
            added_mass_factor: values.real(vr::ADDED_MASS_FACTOR),
            cd: values.real(vr::CD),
            length_m: values.real(vr::LENGTH),
            breadth_m: values.real(vr::BREADTH),
            rho_sea_kg_m3: values.real(vr::RHO_SEA),
        };
        p.validate().map_err(ModelError::Error)?;
        let dt = values.real(vr::INTERNAL_STEP);
        if !(dt.is_finite() && dt > 0.0 && dt <= 0.05) {
            return Err(ModelError::Error(format!(
                "internal_step: expected 0 < internal_step <= 0.05 s, found {dt}"
            )));
        }
        let (z0, th0) = (values.real(vr::HEAVE_START), values.real(vr::PITCH_START));
        if !(z0.is_finite() && th0.is_finite()) {
            return Err(ModelError::Error(format!(
                "heave_start/pitch_start: expected finite values, found {z0}, {th0}"
            )));
        }
        *self = WreckDynamics::with_params(p, dt, t);
        self.state.heave_m = z0;
        self.state.pitch_rad = th0;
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
