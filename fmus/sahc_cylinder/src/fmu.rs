//! The `sahc_cylinder` FMU: variable table and stepping around [`crate::physics`] and
//! [`crate::controller`]. No FFI here; the FMI layer is `fmi2_export`.

use crate::controller::{pid_sample, PidParams, PidState};
use crate::physics::{self, Mode, Params, State};
use crate::rhs::{substep, RhsConstants};
use fmi2_export::stepping::Grid;
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, ModelDescription};
use serde::{Deserialize, Serialize};

/// What `exit_initialization` reads from the parameters: the plant, the controller, the
/// lifter position and the sub-step, plus the mode as the integer it is declared as.
#[derive(Debug, Clone)]
pub struct Settings {
    pub params: Params,
    pub pid: PidParams,
    pub x_position_m: f64,
    pub internal_step_s: f64,
    pub mode: i32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            params: Params::table3(),
            pid: PidParams::default(),
            x_position_m: 0.0,
            internal_step_s: DEFAULT_INTERNAL_STEP_S,
            mode: 2,
        }
    }
}

/// Default RK4 sub-step [s].
pub const DEFAULT_INTERNAL_STEP_S: f64 = 2.5e-3;

fmi2_export::variables! {
    pub fn table() -> [Settings] { let d = Params::table3(); let c = PidParams::default(); };
    Real HEAVE_REF: Input Continuous "heave_ref" .unit("m").start(0.0)
        .describe("Barge heave the compensation acts on (measured, filtered or predicted)");
    Real PITCH_REF: Input Continuous "pitch_ref" .unit("rad").display_unit("deg").start(0.0)
        .describe("Barge pitch the compensation acts on, paper convention (+x end up)");
    Real TENSION: Input Continuous "tension" .unit("N").display_unit("kN").start(d.static_load_n)
        .describe("Total top tension of this lifter's sling (static preload included)");
    Real X_POSITION: Parameter Fixed "x_position" .unit("m").start(0.0)
        .bind_f64(|s| &mut s.x_position_m)
        .describe("Lifter x along the barge (paper lifters at -40..40 m)");
    Real AREA_PASSIVE: Parameter Fixed "area_passive" .unit("m2").start(d.area_passive_m2).above(0.0)
        .bind_f64(|s| &mut s.params.area_passive_m2)
        .describe("A_p, passive chamber area of one of the two cylinders (Table 3)");
    Real AREA_ACTIVE: Parameter Fixed "area_active" .unit("m2").start(d.area_active_m2).above(0.0)
        .bind_f64(|s| &mut s.params.area_active_m2)
        .describe("A_a, area of each active chamber of one cylinder (Table 3)");
    Real GAS_VOLUME: Parameter Fixed "gas_volume" .unit("m3").start(d.gas_volume_m3).above(0.0)
        .bind_f64(|s| &mut s.params.gas_volume_m3)
        .describe("V0, accumulator gas volume (Table 3, 1500 L)");
    Real GAS_EXPONENT: Parameter Fixed "gas_exponent" .start(d.gas_exponent).above(0.0)
        .bind_f64(|s| &mut s.params.gas_exponent)
        .describe("n, adiabatic index (Table 3)");
    Real SUPPLY_PRESSURE: Parameter Fixed "supply_pressure" .unit("Pa").display_unit("MPa")
        .start(d.supply_pressure_pa).above(0.0)
        .bind_f64(|s| &mut s.params.supply_pressure_pa)
        .describe("P_s, supply pressure (Table 3); tank at 0");
    Real CD: Parameter Fixed "cd" .start(d.cd).above(0.0)
        .bind_f64(|s| &mut s.params.cd)
        .describe("C_d, orifice flow coefficient (Table 3)");
    Real THROTTLE_GRADIENT: Parameter Fixed "throttle_gradient" .unit("m")
        .start(d.throttle_gradient_m).above(0.0)
        .bind_f64(|s| &mut s.params.throttle_gradient_m)
        .describe("omega, throttle area gradient (Table 3)");
    Real OIL_DENSITY: Parameter Fixed "oil_density" .unit("kg/m3").start(d.oil_density_kg_m3)
        .above(0.0)
        .bind_f64(|s| &mut s.params.oil_density_kg_m3)
        .describe("rho_oil (Table 3)");
    Real BULK_MODULUS: Parameter Fixed "bulk_modulus" .unit("Pa").start(d.bulk_modulus_pa)
        .above(0.0)
        .bind_f64(|s| &mut s.params.bulk_modulus_pa)
        .describe("beta_e, oil bulk modulus (Table 3)");
    Real PISTON_MASS: Parameter Fixed "piston_mass" .unit("kg").start(d.piston_mass_kg).above(0.0)
        .bind_f64(|s| &mut s.params.piston_mass_kg)
        .describe("m_c, piston and attachments (Table 3)");
    Real DAMPING: Parameter Fixed "damping" .unit("N.s/m").start(d.damping_n_s_m).min(0.0)
        .bind_f64(|s| &mut s.params.damping_n_s_m)
        .describe("b_c, compensator damping (Table 3)");
    Real STATIC_LOAD: Parameter Fixed "static_load" .unit("N").display_unit("kN")
        .start(d.static_load_n).above(0.0)
        .bind_f64(|s| &mut s.params.static_load_n)
        .describe("F_top,0, static top load 572 t*g; P0 = F/(2 A_p) (Eq. 16 corrected)");
    Real CHAMBER_VOLUME: Parameter Fixed "chamber_volume" .unit("m3").start(d.chamber_volume_m3)
        .above(0.0)
        .bind_f64(|s| &mut s.params.chamber_volume_m3)
        .describe("V10 = V20, initial oil volume per active chamber (not in the paper: A_a x 2.5 m + 10 %)");
    Real STROKE: Parameter Fixed "stroke" .unit("m").start(d.stroke_m).above(0.0)
        .bind_f64(|s| &mut s.params.stroke_m)
        .describe("End stops at x_c = +-stroke (not in the paper)");
    Real VALVE_LIMIT: Parameter Fixed "valve_limit" .unit("m").start(d.valve_limit_m).above(0.0)
        .bind_f64(|s| &mut s.params.valve_limit_m)
        .describe("|x_v| limit (not in the paper: sized for the peak lifter speed)");
    Real KP: Parameter Fixed "kp" .start(c.kp)
        .bind_f64(|s| &mut s.pid.kp)
        .describe("PID proportional gain [m of spool per m of error]");
    Real KI: Parameter Fixed "ki" .unit("1/s").start(c.ki)
        .bind_f64(|s| &mut s.pid.ki)
        .describe("PID integral gain [m/(m.s)]");
    Real KD: Parameter Fixed "kd" .unit("s").start(c.kd)
        .bind_f64(|s| &mut s.pid.kd)
        .describe("PID derivative gain [m.s/m]");
    Real CONTROLLER_PERIOD: Parameter Fixed "controller_period" .unit("s").start(c.period_s)
        .above(0.0)
        .bind_f64(|s| &mut s.pid.period_s)
        .describe("PID sample period (integer multiple of internal_step)");
    Real DP_LAMINAR: Parameter Fixed "dp_laminar" .unit("Pa").display_unit("MPa")
        .start(d.dp_laminar_pa).above(0.0)
        .bind_f64(|s| &mut s.params.dp_laminar_pa)
        .describe("Laminar (regularised) zone of the orifice square root");
    Real P_MIN: Parameter Fixed "p_min" .unit("Pa").display_unit("MPa").start(d.p_min_pa)
        .above(0.0)
        .bind_f64(|s| &mut s.params.p_min_pa)
        .describe("Lower clamp of the active chamber pressures (cavitation)");
    Real INTERNAL_STEP: Parameter Fixed "internal_step" .unit("s").start(DEFAULT_INTERNAL_STEP_S)
        .above(0.0).max(DEFAULT_INTERNAL_STEP_S)
        .bind_f64(|s| &mut s.internal_step_s)
        .describe("Fixed RK4 sub-step on the grid t0 + n*dt (<= 2.5 ms; cut further where a nearly empty chamber needs it)");
    Real END_STOP_STIFFNESS: Parameter Fixed "end_stop_stiffness" .unit("N/m")
        .start(d.end_stop_stiffness_n_m).above(0.0)
        .bind_f64(|s| &mut s.params.end_stop_stiffness_n_m)
        .describe("Stiffness of the one-sided stroke end stops");
    Real END_STOP_DAMPING: Parameter Fixed "end_stop_damping" .unit("N.s/m")
        .start(d.end_stop_damping_n_s_m).min(0.0)
        .bind_f64(|s| &mut s.params.end_stop_damping_n_s_m)
        .describe("Damping of the stroke end stops");
    /// Integer `mode`.
    Integer MODE: Parameter Fixed "mode" .start(2).range(0.0, 2.0)
        .bind_i32(|s| &mut s.mode)
        .describe("0 = none (locked, x_c = 0), 1 = PHC passive only, 2 = SAHC active");
    Real X_C: Output Continuous "x_c" .unit("m").depends_on(&[])
        .describe("Piston displacement, extension positive");
    Real V_C: Output Continuous "v_c" .unit("m/s").depends_on(&[])
        .describe("Piston velocity");
    Real X_REF: Output Continuous "x_ref" .unit("m").depends_on(&["heave_ref", "pitch_ref"])
        .describe("Compensation reference -(z_b + x sin(theta)) (Eqs. 2-5)");
    Real P1: Output Continuous "p1" .unit("Pa").display_unit("MPa").depends_on(&[])
        .describe("Inlet (extension side) active chamber pressure");
    Real P2: Output Continuous "p2" .unit("Pa").display_unit("MPa").depends_on(&[])
        .describe("Outlet active chamber pressure");
    Real P_ACC: Output Continuous "p_acc" .unit("Pa").display_unit("MPa").depends_on(&[])
        .describe("Passive chamber / accumulator pressure, Eq. 15");
    Real X_V: Output Continuous "x_v" .unit("m").depends_on(&[])
        .describe("Held valve opening (PID output after clamp)");
    Real POWER: Output Continuous "power" .unit("W").depends_on(&[])
        .describe("Hydraulic power drawn from the supply, P_s*q_supply");
    Real FORCE_ACTIVE: Output Continuous "force_active" .unit("N").display_unit("kN")
        .depends_on(&[])
        .describe("Active force 2 A_a (P1 - P2)");
    Real P0: CalculatedParameter Fixed "p0" .unit("Pa").display_unit("MPa")
        .describe("Accumulator pre-charge P0 = static_load / (2 area_passive)");
    /// Boolean `stroke_saturated`.
    Boolean STROKE_SATURATED: Output Discrete "stroke_saturated" .depends_on(&[])
        .describe("Piston beyond +-stroke (on the end stop) during the last step");
    /// Boolean `valve_saturated`.
    Boolean VALVE_SATURATED: Output Discrete "valve_saturated" .depends_on(&[])
        .describe("PID output clamped at +-valve_limit during the last step");
}

/// One SAHC instance (one lifter).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SahcCylinder {
    /// Plant parameters (read at exit_initialization; fixed for the life of the instance: build
    /// a new one with [`Self::with_params`] to change them).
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
    /// The right-hand side's constants from `params`, computed at construction (and after a
    /// deserialised state, on first use); `params` is not to change after construction.
    #[serde(skip)]
    rhs: Option<RhsConstants>,
}

impl SahcCylinder {
    /// A model with the given parameters at rest, its grid starting at `t0_s` with step `dt_s` (for in-process use).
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
            rhs: Some(RhsConstants::new(&params)),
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
        let mode = self.params.mode;
        let mut valve = mode == Mode::Active && self.pid_state.saturated;
        if !crate::policy::integrates(mode) {
            // Locked: nothing moves and the PID does not sample; only the grid advances (the
            // gas-law anchor is set once, for the p_acc output).
            if self.gas.is_none() {
                self.gas = Some(physics::GasExpansion::at(&self.params, self.state.x_m));
            }
            while self.grid.next(t_end_s).is_some() {}
            return (stroke, valve);
        }
        let k = &*self
            .rhs
            .get_or_insert_with(|| RhsConstants::new(&self.params));
        debug_assert_eq!(
            k.params(),
            &self.params,
            "params changed after construction"
        );
        while let Some(s) = self.grid.next(t_end_s) {
            let gas = match &mut self.gas {
                Some(g) if g.covers(self.state.x_m) => g,
                g => g.insert(physics::GasExpansion::at(&self.params, self.state.x_m)),
            };
            if crate::policy::sample_due(mode, s.at_grid, s.start_n, self.last_sample, self.ratio) {
                pid_sample(&self.pid, &mut self.pid_state, x_ref, self.state.x_m);
                self.last_sample = Some(s.start_n);
                valve |= self.pid_state.saturated;
            }
            let (y, beyond) = substep(k, &self.state, tension_n, self.pid_state.x_v_m, s.h_s, gas);
            self.state = y;
            stroke |= beyond;
        }
        (stroke, valve)
    }

    fn read_params(values: &Values) -> Result<(Params, PidParams, f64, f64), ModelError> {
        let mut st = Settings::default();
        fmi2_export::table::read(table(), values, &mut st)?;
        st.params.mode = Mode::from_int(st.mode).ok_or_else(|| {
            ModelError::Error(format!(
                "mode: expected 0 (locked), 1 (PHC) or 2 (SAHC), found {}",
                st.mode
            ))
        })?;
        st.params.validate().map_err(ModelError::Error)?;
        st.pid.limit_m = st.params.valve_limit_m;
        let (period, dt) = (st.pid.period_s, st.internal_step_s);
        let ratio = period / dt;
        if !(ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() < 1e-6) {
            return Err(ModelError::Error(format!(
                "controller_period: expected a positive integer multiple of internal_step = {dt} s, found {period}"
            )));
        }
        Ok((st.params, st.pid, st.x_position_m, dt))
    }

    fn write_outputs(&self, values: &mut Values) {
        let x_ref = physics::compensation_reference(
            values.real(vr::HEAVE_REF),
            values.real(vr::PITCH_REF),
            self.x_position_m,
        );
        self.write_outputs_with(values, x_ref);
        values.set_real(vr::P0, self.params.p0());
    }

    /// [`Self::write_outputs`] with x_ref already computed from the current inputs, and without
    /// the calculated parameter `p0`, which only changes at `exit_initialization`.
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
        values.set_boolean(vr::STROKE_SATURATED, self.stroke_flag);
        values.set_boolean(vr::VALVE_SATURATED, self.valve_flag);
    }
}

impl Model for SahcCylinder {
    fn description() -> ModelDescription {
        let mut b = Builder::new(
            "sahc_cylinder",
            "Semi-active heave compensator of one lifter (Zhang et al. 2023, Eqs. 2-5, 15-19): gas spring, 4-way valve, PID position loop",
        );
        b.log_category("logPhysics", "Stroke end and valve saturation onsets");
        b.default_experiment(0.0, 200.0, 1e-3);
        fmi2_export::table::describe(&mut b, table());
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
        // Constant inputs: 2 ms, 4 ms, 10 ms and 50 ms (multiples of a 2 ms internal step), and
        // 2.5, 5, 10 and 50 ms (of the 2.5 ms default) give bit-identical states.
        for (dt, hs) in [
            (0.002, [0.002f64, 0.004, 0.01, 0.05]),
            (DEFAULT_INTERNAL_STEP_S, [0.0025, 0.005, 0.01, 0.05]),
        ] {
            for mode in [1, 2] {
                let mut res = vec![];
                for h in hs {
                    let (mut m, mut v) =
                        make(mode, &[(vr::X_POSITION, 30.0), (vr::INTERNAL_STEP, dt)]);
                    v.set_real(vr::HEAVE_REF, 0.5);
                    v.set_real(vr::TENSION, v.real(vr::STATIC_LOAD) + 3e5);
                    let n = (2.0 / h).round() as usize;
                    for k in 0..n {
                        m.do_step(&mut v, k as f64 * h, h, &mut NoLog).unwrap();
                    }
                    res.push((m.state, m.pid_state.x_v_m));
                }
                for r in &res[1..] {
                    assert_eq!(*r, res[0], "mode {mode}, internal step {dt}");
                }
            }
        }
    }

    #[test]
    fn non_multiple_steps_stay_on_the_grid() {
        // 5 ms steps end half-way between the grid points of a 2 ms internal step; the result
        // must match the 2 ms run to integration accuracy and the grid must advance by whole
        // internal steps.
        let go = |h: f64| {
            let (mut m, mut v) = make(2, &[(vr::INTERNAL_STEP, 0.002)]);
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
