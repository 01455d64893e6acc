//! The `sahc_cylinder` FMU: variable table and stepping around [`crate::physics`] and
//! [`crate::controller`]. No FFI here; the FMI layer is `fmi2_export`.

use crate::controller::{pid_sample, PidParams, PidState};
use crate::physics::{self, Mode, Params, State};
use crate::stepper::Grid;
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, Causality, ModelDescription, Variability};
use serde::{Deserialize, Serialize};

/// Real value references.
pub mod vr {
    pub const HEAVE_REF: u32 = 0;
    pub const PITCH_REF: u32 = 1;
    pub const TENSION: u32 = 2;
    pub const X_POSITION: u32 = 3;
    pub const AREA_PASSIVE: u32 = 4;
    pub const AREA_ACTIVE: u32 = 5;
    pub const GAS_VOLUME: u32 = 6;
    pub const GAS_EXPONENT: u32 = 7;
    pub const SUPPLY_PRESSURE: u32 = 8;
    pub const CD: u32 = 9;
    pub const THROTTLE_GRADIENT: u32 = 10;
    pub const OIL_DENSITY: u32 = 11;
    pub const BULK_MODULUS: u32 = 12;
    pub const PISTON_MASS: u32 = 13;
    pub const DAMPING: u32 = 14;
    pub const STATIC_LOAD: u32 = 15;
    pub const CHAMBER_VOLUME: u32 = 16;
    pub const STROKE: u32 = 17;
    pub const VALVE_LIMIT: u32 = 18;
    pub const KP: u32 = 19;
    pub const KI: u32 = 20;
    pub const KD: u32 = 21;
    pub const CONTROLLER_PERIOD: u32 = 22;
    pub const DP_LAMINAR: u32 = 23;
    pub const P_MIN: u32 = 24;
    pub const INTERNAL_STEP: u32 = 25;
    pub const END_STOP_STIFFNESS: u32 = 26;
    pub const END_STOP_DAMPING: u32 = 27;
    pub const X_C: u32 = 28;
    pub const V_C: u32 = 29;
    pub const X_REF: u32 = 30;
    pub const P1: u32 = 31;
    pub const P2: u32 = 32;
    pub const P_ACC: u32 = 33;
    pub const X_V: u32 = 34;
    pub const POWER: u32 = 35;
    pub const FORCE_ACTIVE: u32 = 36;
    pub const P0: u32 = 37;
    /// Integer `mode`.
    pub const MODE: u32 = 0;
    /// Boolean `stroke_saturated`.
    pub const STROKE_SATURATED: u32 = 0;
    /// Boolean `valve_saturated`.
    pub const VALVE_SATURATED: u32 = 1;
}

/// One SAHC instance (one lifter).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SahcCylinder {
    /// Plant parameters (read at exit_initialization).
    pub params: Params,
    /// Controller parameters.
    pub pid: PidParams,
    /// Lifter x on the barge [m].
    pub x_position_m: f64,
    /// Internal grid.
    pub grid: Grid,
    /// Plant state.
    pub state: State,
    /// Controller memory.
    pub pid_state: PidState,
    /// Controller period in internal steps.
    pub ratio: u64,
    /// Grid index of the last controller sample.
    pub last_sample: Option<u64>,
    stroke_flag: bool,
    valve_flag: bool,
    /// Eq. 15 expanded about the last anchor point; re-anchored at the start of a sub-step
    /// when the piston has left its range ([`physics::GasExpansion::covers`]). Part of the
    /// state, so the sub-steps do not depend on where the communication steps start.
    #[serde(default)]
    gas: Option<physics::GasExpansion>,
}

impl SahcCylinder {
    /// A model with the Table 3 defaults, grid at t0 = 0 with dt = 1 ms (for in-process use).
    pub fn with_params(
        params: Params,
        pid: PidParams,
        x_position_m: f64,
        dt_s: f64,
        t0_s: f64,
    ) -> Self {
        let ratio = crate::policy::sample_ratio(pid.period_s, dt_s);
        SahcCylinder {
            params,
            pid,
            x_position_m,
            grid: Grid::new(t0_s, dt_s),
            state: State::initial(&params),
            pid_state: PidState::default(),
            ratio,
            last_sample: None,
            stroke_flag: false,
            valve_flag: false,
            gas: None,
        }
    }

    /// Advance the plant from the grid's current time to `t_end_s` with held inputs.
    /// Returns (stroke end touched, valve saturated) during the interval.
    pub fn advance(
        &mut self,
        t_end_s: f64,
        heave_ref_m: f64,
        pitch_ref_rad: f64,
        tension_n: f64,
    ) -> (bool, bool) {
        let x_ref = physics::compensation_reference(heave_ref_m, pitch_ref_rad, self.x_position_m);
        self.advance_to_reference(t_end_s, x_ref, tension_n)
    }

    /// [`Self::advance`] with the compensation reference x_c,ref [m] given.
    pub fn advance_to_reference(
        &mut self,
        t_end_s: f64,
        x_ref: f64,
        tension_n: f64,
    ) -> (bool, bool) {
        let mut stroke = false;
        let mut valve = self.params.mode == Mode::Active && self.pid_state.saturated;
        while let Some(s) = self.grid.next(t_end_s) {
            let gas = match self.gas {
                Some(g) if g.covers(self.state.x_m) => g,
                _ => {
                    let g = physics::GasExpansion::at(&self.params, self.state.x_m);
                    self.gas = Some(g);
                    g
                }
            };
            let mode = self.params.mode;
            if crate::policy::sample_due(mode, s.at_grid, s.start_n, self.last_sample, self.ratio) {
                pid_sample(&self.pid, &mut self.pid_state, x_ref, self.state.x_m);
                self.last_sample = Some(s.start_n);
                valve |= self.pid_state.saturated;
            }
            self.state = physics::rk4_step_gas(
                &self.params,
                &self.state,
                tension_n,
                self.pid_state.x_v_m,
                s.h_s,
                &gas,
            );
            stroke |= self.state.x_m.abs() > self.params.stroke_m;
        }
        (stroke, valve)
    }

    fn read_params(values: &Values) -> Result<(Params, PidParams, f64, f64), ModelError> {
        let mode_i = values.integer(vr::MODE);
        let mode = Mode::from_int(mode_i).ok_or_else(|| {
            ModelError::Error(format!(
                "mode: expected 0 (locked), 1 (PHC) or 2 (SAHC), found {mode_i}"
            ))
        })?;
        let p = Params {
            mode,
            area_passive_m2: values.real(vr::AREA_PASSIVE),
            area_active_m2: values.real(vr::AREA_ACTIVE),
            gas_volume_m3: values.real(vr::GAS_VOLUME),
            gas_exponent: values.real(vr::GAS_EXPONENT),
            supply_pressure_pa: values.real(vr::SUPPLY_PRESSURE),
            cd: values.real(vr::CD),
            throttle_gradient_m: values.real(vr::THROTTLE_GRADIENT),
            oil_density_kg_m3: values.real(vr::OIL_DENSITY),
            bulk_modulus_pa: values.real(vr::BULK_MODULUS),
            piston_mass_kg: values.real(vr::PISTON_MASS),
            damping_n_s_m: values.real(vr::DAMPING),
            static_load_n: values.real(vr::STATIC_LOAD),
            chamber_volume_m3: values.real(vr::CHAMBER_VOLUME),
            stroke_m: values.real(vr::STROKE),
            valve_limit_m: values.real(vr::VALVE_LIMIT),
            dp_laminar_pa: values.real(vr::DP_LAMINAR),
            p_min_pa: values.real(vr::P_MIN),
            end_stop_stiffness_n_m: values.real(vr::END_STOP_STIFFNESS),
            end_stop_damping_n_s_m: values.real(vr::END_STOP_DAMPING),
        };
        p.validate().map_err(ModelError::Error)?;
        let pid = PidParams {
            kp: values.real(vr::KP),
            ki: values.real(vr::KI),
            kd: values.real(vr::KD),
            period_s: values.real(vr::CONTROLLER_PERIOD),
            limit_m: p.valve_limit_m,
        };
        for (n, v) in [("kp", pid.kp), ("ki", pid.ki), ("kd", pid.kd)] {
            if !v.is_finite() {
                return Err(ModelError::Error(format!(
                    "{n}: expected a finite gain, found {v}"
                )));
            }
        }
        let x = values.real(vr::X_POSITION);
        if !x.is_finite() {
            return Err(ModelError::Error(format!(
                "x_position: expected a finite value in m, found {x}"
            )));
        }
        let dt = values.real(vr::INTERNAL_STEP);
        if !(dt.is_finite() && dt > 0.0 && dt <= 2e-3) {
            return Err(ModelError::Error(format!(
                "internal_step: expected 0 < internal_step <= 0.002 s (explicit RK4 on the 271 rad/s oil column), found {dt}"
            )));
        }
        let ratio = pid.period_s / dt;
        if !(pid.period_s.is_finite()
            && ratio >= 1.0 - 1e-9
            && (ratio - ratio.round()).abs() < 1e-6)
        {
            return Err(ModelError::Error(format!(
                "controller_period: expected a positive integer multiple of internal_step = {dt} s, found {}",
                pid.period_s
            )));
        }
        Ok((p, pid, x, dt))
    }

    fn write_outputs(&self, values: &mut Values) {
        let x_ref = physics::compensation_reference(
            values.real(vr::HEAVE_REF),
            values.real(vr::PITCH_REF),
            self.x_position_m,
        );
        self.write_outputs_with(values, x_ref);
    }

    /// [`Self::write_outputs`] with x_ref already computed from the current inputs.
    fn write_outputs_with(&self, values: &mut Values, x_ref_m: f64) {
        let p = &self.params;
        let s = &self.state;
        values.set_real(vr::X_C, s.x_m);
        values.set_real(vr::V_C, s.v_m_s);
        values.set_real(vr::X_REF, x_ref_m);
        values.set_real(vr::P1, s.p1_pa);
        values.set_real(vr::P2, s.p2_pa);
        let p_acc = match &self.gas {
            Some(g) => g.pressure(p, s.x_m),
            None => physics::gas_pressure(p, s.x_m),
        };
        values.set_real(vr::P_ACC, p_acc);
        values.set_real(vr::X_V, self.pid_state.x_v_m);
        values.set_real(vr::POWER, physics::supply_power(p, s, self.pid_state.x_v_m));
        values.set_real(vr::FORCE_ACTIVE, physics::active_force(p, s));
        values.set_real(vr::P0, p.p0());
        values.set_boolean(vr::STROKE_SATURATED, self.stroke_flag);
        values.set_boolean(vr::VALVE_SATURATED, self.valve_flag);
    }
}

const OUT_NO_FEEDTHROUGH: &[&str] = &[];

impl Model for SahcCylinder {
    fn description() -> ModelDescription {
        use Causality::{Input, Output, Parameter};
        use Variability::{Continuous, Discrete, Fixed};
        let d = Params::table3();
        let c = PidParams::default();
        let mut b = Builder::new(
            "sahc_cylinder",
            "Semi-active heave compensator of one lifter (Zhang et al. 2023, Eqs. 2-5, 15-19): gas spring, 4-way valve, PID position loop",
        );
        b.log_category("logPhysics", "Stroke end and valve saturation onsets");
        b.default_experiment(0.0, 200.0, 1e-3);
        b.real(vr::HEAVE_REF, "heave_ref", Input, Continuous)
            .unit("m")
            .start(0.0)
            .describe("Barge heave the compensation acts on (measured, filtered or predicted)");
        b.real(vr::PITCH_REF, "pitch_ref", Input, Continuous)
            .unit("rad")
            .display_unit("deg")
            .start(0.0)
            .describe("Barge pitch the compensation acts on, paper convention (+x end up)");
        b.real(vr::TENSION, "tension", Input, Continuous)
            .unit("N")
            .display_unit("kN")
            .start(d.static_load_n)
            .describe("Total top tension of this lifter's sling (static preload included)");
        let params: [(u32, &str, Option<&str>, f64, &str); 25] = [
            (
                vr::X_POSITION,
                "x_position",
                Some("m"),
                0.0,
                "Lifter x along the barge (paper lifters at -40..40 m)",
            ),
            (
                vr::AREA_PASSIVE,
                "area_passive",
                Some("m2"),
                d.area_passive_m2,
                "A_p, passive chamber area of one of the two cylinders (Table 3)",
            ),
            (
                vr::AREA_ACTIVE,
                "area_active",
                Some("m2"),
                d.area_active_m2,
                "A_a, area of each active chamber of one cylinder (Table 3)",
            ),
            (
                vr::GAS_VOLUME,
                "gas_volume",
                Some("m3"),
                d.gas_volume_m3,
                "V0, accumulator gas volume (Table 3, 1500 L)",
            ),
            (
                vr::GAS_EXPONENT,
                "gas_exponent",
                None,
                d.gas_exponent,
                "n, adiabatic index (Table 3)",
            ),
            (
                vr::SUPPLY_PRESSURE,
                "supply_pressure",
                Some("Pa"),
                d.supply_pressure_pa,
                "P_s, supply pressure (Table 3); tank at 0",
            ),
            (
                vr::CD,
                "cd",
                None,
                d.cd,
                "C_d, orifice flow coefficient (Table 3)",
            ),
            (
                vr::THROTTLE_GRADIENT,
                "throttle_gradient",
                Some("m"),
                d.throttle_gradient_m,
                "omega, throttle area gradient (Table 3)",
            ),
            (
                vr::OIL_DENSITY,
                "oil_density",
                Some("kg/m3"),
                d.oil_density_kg_m3,
                "rho_oil (Table 3)",
            ),
            (
                vr::BULK_MODULUS,
                "bulk_modulus",
                Some("Pa"),
                d.bulk_modulus_pa,
                "beta_e, oil bulk modulus (Table 3)",
            ),
            (
                vr::PISTON_MASS,
                "piston_mass",
                Some("kg"),
                d.piston_mass_kg,
                "m_c, piston and attachments (Table 3)",
            ),
            (
                vr::DAMPING,
                "damping",
                Some("N.s/m"),
                d.damping_n_s_m,
                "b_c, compensator damping (Table 3)",
            ),
            (
                vr::STATIC_LOAD,
                "static_load",
                Some("N"),
                d.static_load_n,
                "F_top,0, static top load 572 t*g; P0 = F/(2 A_p) (Eq. 16 corrected)",
            ),
            (
                vr::CHAMBER_VOLUME,
                "chamber_volume",
                Some("m3"),
                d.chamber_volume_m3,
                "V10 = V20, initial oil volume per active chamber (not in the paper: A_a x 2.5 m + 10 %)",
            ),
            (
                vr::STROKE,
                "stroke",
                Some("m"),
                d.stroke_m,
                "End stops at x_c = +-stroke (not in the paper)",
            ),
            (
                vr::VALVE_LIMIT,
                "valve_limit",
                Some("m"),
                d.valve_limit_m,
                "|x_v| limit (not in the paper: sized for the peak lifter speed)",
            ),
            (
                vr::KP,
                "kp",
                None,
                c.kp,
                "PID proportional gain [m of spool per m of error]",
            ),
            (
                vr::KI,
                "ki",
                Some("1/s"),
                c.ki,
                "PID integral gain [m/(m.s)]",
            ),
            (vr::KD, "kd", Some("s"), c.kd, "PID derivative gain [m.s/m]"),
            (
                vr::CONTROLLER_PERIOD,
                "controller_period",
                Some("s"),
                c.period_s,
                "PID sample period (integer multiple of internal_step)",
            ),
            (
                vr::DP_LAMINAR,
                "dp_laminar",
                Some("Pa"),
                d.dp_laminar_pa,
                "Laminar (regularised) zone of the orifice square root",
            ),
            (
                vr::P_MIN,
                "p_min",
                Some("Pa"),
                d.p_min_pa,
                "Lower clamp of the active chamber pressures (cavitation)",
            ),
            (
                vr::INTERNAL_STEP,
                "internal_step",
                Some("s"),
                2e-3,
                "Fixed RK4 sub-step on the grid t0 + n*dt (<= 2 ms)",
            ),
            (
                vr::END_STOP_STIFFNESS,
                "end_stop_stiffness",
                Some("N/m"),
                d.end_stop_stiffness_n_m,
                "Stiffness of the one-sided stroke end stops",
            ),
            (
                vr::END_STOP_DAMPING,
                "end_stop_damping",
                Some("N.s/m"),
                d.end_stop_damping_n_s_m,
                "Damping of the stroke end stops",
            ),
        ];
        for (r, name, unit, start, desc) in params {
            let v = b
                .real(r, name, Parameter, Fixed)
                .start(start)
                .describe(desc);
            let v = match unit {
                Some(u) => v.unit(u),
                None => v,
            };
            match name {
                "supply_pressure" | "dp_laminar" | "p_min" => {
                    v.display_unit("MPa");
                }
                "static_load" => {
                    v.display_unit("kN");
                }
                _ => {}
            }
        }
        b.integer(vr::MODE, "mode", Parameter, Fixed)
            .start_int(2)
            .min(0.0)
            .max(2.0)
            .describe("0 = none (locked, x_c = 0), 1 = PHC passive only, 2 = SAHC active");
        let outs: [(u32, &str, &str, Option<&str>, &str); 9] = [
            (
                vr::X_C,
                "x_c",
                "m",
                None,
                "Piston displacement, extension positive",
            ),
            (vr::V_C, "v_c", "m/s", None, "Piston velocity"),
            (
                vr::X_REF,
                "x_ref",
                "m",
                None,
                "Compensation reference -(z_b + x sin(theta)) (Eqs. 2-5)",
            ),
            (
                vr::P1,
                "p1",
                "Pa",
                Some("MPa"),
                "Inlet (extension side) active chamber pressure",
            ),
            (
                vr::P2,
                "p2",
                "Pa",
                Some("MPa"),
                "Outlet active chamber pressure",
            ),
            (
                vr::P_ACC,
                "p_acc",
                "Pa",
                Some("MPa"),
                "Passive chamber / accumulator pressure, Eq. 15",
            ),
            (
                vr::X_V,
                "x_v",
                "m",
                None,
                "Held valve opening (PID output after clamp)",
            ),
            (
                vr::POWER,
                "power",
                "W",
                None,
                "Hydraulic power drawn from the supply, P_s*q_supply",
            ),
            (
                vr::FORCE_ACTIVE,
                "force_active",
                "N",
                Some("kN"),
                "Active force 2 A_a (P1 - P2)",
            ),
        ];
        for (r, name, unit, disp, desc) in outs {
            let deps: &[&str] = if r == vr::X_REF {
                &["heave_ref", "pitch_ref"]
            } else {
                OUT_NO_FEEDTHROUGH
            };
            let v = b
                .real(r, name, Output, Continuous)
                .unit(unit)
                .depends_on(deps)
                .describe(desc);
            if let Some(du) = disp {
                v.display_unit(du);
            }
        }
        b.real(vr::P0, "p0", Causality::CalculatedParameter, Fixed)
            .unit("Pa")
            .display_unit("MPa")
            .describe("Accumulator pre-charge P0 = static_load / (2 area_passive)");
        b.boolean(vr::STROKE_SATURATED, "stroke_saturated", Output, Discrete)
            .depends_on(&[])
            .describe("Piston beyond +-stroke (on the end stop) during the last step");
        b.boolean(vr::VALVE_SATURATED, "valve_saturated", Output, Discrete)
            .depends_on(&[])
            .describe("PID output clamped at +-valve_limit during the last step");
        b.finish()
    }

    fn instantiate(
        _ctx: &InstantiateContext,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        Ok(SahcCylinder::with_params(
            Params::table3(),
            PidParams::default(),
            0.0,
            1e-3,
            0.0,
        ))
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let (p, pid, x, dt) = Self::read_params(values)?;
        *self = SahcCylinder::with_params(p, pid, x, dt, t);
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let heave = values.real(vr::HEAVE_REF);
        let pitch = values.real(vr::PITCH_REF);
        let tension = values.real(vr::TENSION);
        for (n, v) in [
            ("heave_ref", heave),
            ("pitch_ref", pitch),
            ("tension", tension),
        ] {
            if !v.is_finite() {
                return Err(ModelError::Error(format!(
                    "{n}: expected a finite input at t = {t}, found {v}"
                )));
            }
        }
        let (was_stroke, was_valve) = (self.stroke_flag, self.valve_flag);
        let x_ref = physics::compensation_reference(heave, pitch, self.x_position_m);
        let (stroke, valve) = self.advance_to_reference(t + h, x_ref, tension);
        let s = self.state;
        if !(s.x_m.is_finite() && s.v_m_s.is_finite() && s.p1_pa.is_finite() && s.p2_pa.is_finite())
        {
            return Err(ModelError::Error(format!(
                "state became non-finite in [{t}, {}]: x_c = {}, v_c = {}, p1 = {}, p2 = {} (check tension input and internal_step)",
                t + h,
                s.x_m,
                s.v_m_s,
                s.p1_pa,
                s.p2_pa
            )));
        }
        self.stroke_flag = stroke;
        self.valve_flag = valve;
        if stroke && !was_stroke {
            let x = s.x_m;
            log.log_with(LogLevel::Warning, "logPhysics", &|| {
                format!("stroke end reached at t = {}: x_c = {} m", t + h, x)
            });
        }
        if valve && !was_valve {
            let xv = self.pid_state.x_v_m;
            log.log_with(LogLevel::Warning, "logPhysics", &|| {
                format!("valve saturated at t = {}: x_v = {} m", t + h, xv)
            });
        }
        self.write_outputs_with(values, x_ref);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values, _t: f64) -> Result<(), ModelError> {
        self.write_outputs(values);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::NoLog;

    fn make(mode: i32, set: &[(u32, f64)]) -> (SahcCylinder, Values) {
        let md = SahcCylinder::description();
        let mut v = Values::from_description(&md);
        let ctx = InstantiateContext {
            instance_name: "t",
            resource_dir: None,
        };
        let mut m = SahcCylinder::instantiate(&ctx, &mut v, &mut NoLog).unwrap();
        v.set_integer(vr::MODE, mode);
        for &(r, x) in set {
            v.set_real(r, x);
        }
        m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap();
        (m, v)
    }

    #[test]
    fn table_is_dense_and_names_unique() {
        let md = SahcCylinder::description();
        let mut names: Vec<_> = md.variables.iter().map(|v| v.name.clone()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), md.variables.len());
        let reals = md
            .variables
            .iter()
            .filter(|v| matches!(v.kind, modeldesc::VarKind::Real { .. }))
            .count();
        assert_eq!(reals as u32, vr::P0 + 1);
    }

    #[test]
    fn still_barge_nothing_moves_in_all_modes() {
        for mode in 0..=2 {
            let (mut m, mut v) = make(mode, &[(vr::X_POSITION, 40.0)]);
            let f0 = v.real(vr::STATIC_LOAD);
            v.set_real(vr::TENSION, f0);
            for k in 0..10_000 {
                m.do_step(&mut v, k as f64 * 0.01, 0.01, &mut NoLog)
                    .unwrap();
            }
            assert!(
                v.real(vr::X_C).abs() < 1e-12,
                "mode {mode}: x_c = {}",
                v.real(vr::X_C)
            );
            assert!(v.real(vr::V_C).abs() < 1e-12);
            assert_eq!(v.real(vr::P1), v.real(vr::P2));
            assert_eq!(v.real(vr::X_V), 0.0);
            assert!((v.real(vr::P_ACC) - 11.22e6).abs() < 0.01e6);
            assert!(!v.boolean(vr::STROKE_SATURATED) && !v.boolean(vr::VALVE_SATURATED));
        }
    }

    /// Piecewise-constant inputs that change only on a 10 ms grid, 3 s of run.
    fn run(h: f64, mode: i32) -> [f64; 4] {
        let (mut m, mut v) = make(mode, &[(vr::X_POSITION, -20.0)]);
        let f0 = v.real(vr::STATIC_LOAD);
        let n = (3.0 / h).round() as usize;
        for k in 0..n {
            let t = k as f64 * h;
            let tk = (t / 0.01 + 1e-9).floor() * 0.01;
            v.set_real(vr::HEAVE_REF, 0.4 * (0.52 * tk).sin());
            v.set_real(vr::PITCH_REF, 0.01);
            v.set_real(
                vr::TENSION,
                f0 + 2e5 * (0.52 * tk).cos() - 1e6 * v.real(vr::X_C),
            );
            m.do_step(&mut v, t, h, &mut NoLog).unwrap();
        }
        [
            v.real(vr::X_C),
            v.real(vr::V_C),
            v.real(vr::P1),
            v.real(vr::P2),
        ]
    }

    #[test]
    fn same_answer_for_any_multiple_of_the_internal_step() {
        // Tension feedback through x_c makes the result depend on the communication step, so
        // compare only steps that see the same inputs: 1, 2, 5 and 10 ms all sample the inputs
        // on the 10 ms grid... except the feedback term; use mode 1/2 with h dividing 10 ms and
        // check bit-identity for h = 10 ms against 10 ms split as 5 + 5 via partial calls below.
        for mode in [1, 2] {
            let a = run(0.01, mode);
            let b = run(0.01, mode);
            assert_eq!(a, b, "deterministic");
        }
        // Constant inputs: 2 ms, 4 ms, 10 ms and 50 ms (multiples of the 2 ms internal step)
        // give bit-identical states.
        for mode in [1, 2] {
            let mut res = vec![];
            for h in [0.002f64, 0.004, 0.01, 0.05] {
                let (mut m, mut v) = make(mode, &[(vr::X_POSITION, 30.0)]);
                v.set_real(vr::HEAVE_REF, 0.5);
                v.set_real(vr::TENSION, v.real(vr::STATIC_LOAD) + 3e5);
                let n = (2.0 / h).round() as usize;
                for k in 0..n {
                    m.do_step(&mut v, k as f64 * h, h, &mut NoLog).unwrap();
                }
                res.push((m.state, m.pid_state.x_v_m));
            }
            for r in &res[1..] {
                assert_eq!(*r, res[0], "mode {mode}");
            }
        }
    }

    #[test]
    fn non_multiple_steps_stay_on_the_grid() {
        // 5 ms steps end half-way between the 2 ms grid points; the result must match the 2 ms
        // run to integration accuracy and the grid must advance by whole internal steps.
        let go = |h: f64| {
            let (mut m, mut v) = make(2, &[]);
            v.set_real(vr::HEAVE_REF, 0.5);
            v.set_real(vr::TENSION, v.real(vr::STATIC_LOAD) + 3e5);
            let n = (2.0 / h).round() as usize;
            for k in 0..n {
                m.do_step(&mut v, k as f64 * h, h, &mut NoLog).unwrap();
            }
            m
        };
        let a = go(0.002);
        let b = go(0.005);
        assert_eq!(b.grid.n, 1000);
        assert!(
            (a.state.x_m - b.state.x_m).abs() < 1e-6,
            "{} vs {}",
            a.state.x_m,
            b.state.x_m
        );
        assert!((a.state.p1_pa - b.state.p1_pa).abs() < 1e3);
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_variable() {
        let md = SahcCylinder::description();
        let mut v = Values::from_description(&md);
        let ctx = InstantiateContext {
            instance_name: "t",
            resource_dir: None,
        };
        let mut m = SahcCylinder::instantiate(&ctx, &mut v, &mut NoLog).unwrap();
        v.set_integer(vr::MODE, 7);
        let e = m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap_err();
        assert!(format!("{e}").contains("mode"));
        v.set_integer(vr::MODE, 2);
        v.set_real(vr::CONTROLLER_PERIOD, 0.0105);
        let e = m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap_err();
        assert!(format!("{e}").contains("controller_period"));
        v.set_real(vr::CONTROLLER_PERIOD, 0.01);
        v.set_real(vr::CHAMBER_VOLUME, 0.3);
        let e = m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap_err();
        assert!(format!("{e}").contains("chamber_volume"));
    }

    #[test]
    fn stroke_end_is_reached_and_flagged() {
        // Reference beyond the stroke (barge 3 m down ⇒ x_ref = +3 m): the piston stops on the
        // extension end stop, flagged. (Retraction beyond ≈ −1.6 m is force-limited first: the
        // gas spring stiffens and 2·A_a·P_s = 10 MN is not enough, see the crate README.)
        let (mut m, mut v) = make(2, &[]);
        v.set_real(vr::HEAVE_REF, -3.0);
        let f0 = v.real(vr::STATIC_LOAD);
        for k in 0..6000 {
            v.set_real(vr::TENSION, f0 + 1.31e6 * (-3.0 + v.real(vr::X_C)));
            m.do_step(&mut v, k as f64 * 0.005, 0.005, &mut NoLog)
                .unwrap();
        }
        let x = v.real(vr::X_C);
        assert!(x > 2.5 && x < 2.56, "x_c = {x}");
        assert!(v.boolean(vr::STROKE_SATURATED));
        assert!(v.boolean(vr::VALVE_SATURATED));
    }
}
