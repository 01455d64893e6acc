//! SAHC plant physics (Zhang et al. 2023, Sect. 2.2.4, Eqs. 15–19), FMI-free.
//!
//! One semi-active heave compensator = two integrated cylinders (hence the factors 2) with a
//! passive chamber on gas accumulators (Eq. 15) and two active chambers on a 3-position 4-way
//! proportional valve (Eqs. 17–18), driving a piston of mass `m_c` (Eq. 19):
//!
//! ```text
//! P_p  = P0 · (V0 / (V0 + 2·A_p·x_c))^n                                   (15)
//! P0   = F_top,0 / (2·A_p)          (Eq. 16 corrected: it is a force balance, README)
//! q1   = 2·(A_a·ẋ_c + V1/β·Ṗ1),  q2 = 2·(A_a·ẋ_c − V2/β·Ṗ2)                 (17)
//! V1   = V10 + A_a·x_c,  V2 = V20 − A_a·x_c
//! q1   = C_d·ω·x_v·√(2(P_s−P1)/ρ),  q2 = C_d·ω·x_v·√(2·P2/ρ)    for x_v ≥ 0 (18)
//! q1   = C_d·ω·x_v·√(2·P1/ρ),       q2 = C_d·ω·x_v·√(2(P_s−P2)/ρ) for x_v < 0 (ports swapped)
//! m_c·ẍ_c + b_c·ẋ_c = 2·A_a·(P1 − P2) + 2·A_p·P_p − F_s + F_stop            (19)
//! ```
//!
//! `F_s` is the *total* top tension of the sling (static preload included, see the README), so the
//! piston is in equilibrium at `x_c = 0`, `P1 = P2` when `F_s = F_top,0`. The signed square root
//! is regularised by a C¹ cubic laminar zone below `dp_laminar` ([`orifice`]). `F_stop` is a
//! one-sided stiff spring-damper beyond `±stroke` ([`end_stop_force`]).
//!
//! Sign conventions: `x_c > 0` is extension; it raises the sling top, lengthens the sling
//! (Eq. 4: Δl = ΔB_z − ΔW_z + x_c) and expands the gas (lower P_p). Flow is positive into
//! chamber 1 / out of chamber 2 (the extension direction, as the paper defines).
//!
//! Units: SI throughout (m, s, kg, N, Pa, m³, m³/s).

use fmi2_export::stepping::StateVector;

pub use crate::rhs::{rk4_step, rk4_step_gas, HeldRhs};
use serde::{Deserialize, Serialize};

/// Standard gravity used to turn the paper's tonnes into newtons [m/s²].
pub const G: f64 = 9.81;
/// Static top load per lifter in the paper (Sect. 2.1): 572 t.
pub const STATIC_TOP_LOAD_T: f64 = 572.0;

/// Operating mode of the compensator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// No compensation: the piston is locked at `x_c = 0`; the tension passes to the deck.
    Locked,
    /// Passive heave compensation (PHC): valve closed, active chambers bypassed (P1 = P2), the
    /// piston rides on the gas spring and `b_c`.
    Passive,
    /// Semi-active: gas spring carries the load, the valve-controlled active chambers track the
    /// reference through the PID position loop.
    Active,
}

impl Mode {
    /// From the FMI `mode` Integer (0 = locked, 1 = PHC, 2 = SAHC); `None` for anything else.
    pub fn from_int(i: i32) -> Option<Mode> {
        match i {
            0 => Some(Mode::Locked),
            1 => Some(Mode::Passive),
            2 => Some(Mode::Active),
            _ => None,
        }
    }
}

/// Plant parameters. Defaults ([`Params::table3`]) are Table 3 plus the values the paper does
/// not state; see the crate README for sources and reasons.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Operating mode.
    pub mode: Mode,
    /// A_p, effective area of the passive chamber of ONE cylinder [m²] (Table 3: 0.25).
    pub area_passive_m2: f64,
    /// A_a, effective area of each active chamber of ONE cylinder [m²] (Table 3: 0.25).
    pub area_active_m2: f64,
    /// V0, total accumulator gas volume [m³] (Table 3: 1500 L).
    pub gas_volume_m3: f64,
    /// n, polytropic (adiabatic) index [-] (Table 3: 1.4).
    pub gas_exponent: f64,
    /// P_s, supply pressure [Pa] (Table 3: 20 MPa). Tank pressure is 0.
    pub supply_pressure_pa: f64,
    /// C_d, orifice flow coefficient [-] (Table 3: 0.6).
    pub cd: f64,
    /// ω, throttle area gradient [m] (Table 3: 0.0628).
    pub throttle_gradient_m: f64,
    /// ρ_oil [kg/m³] (Table 3: 860).
    pub oil_density_kg_m3: f64,
    /// β_e, oil bulk modulus [Pa] (Table 3: 1000 MPa).
    pub bulk_modulus_pa: f64,
    /// m_c, piston and attachments [kg] (Table 3: 5000).
    pub piston_mass_kg: f64,
    /// b_c, compensator damping [N·s/m] (Table 3: 1e4).
    pub damping_n_s_m: f64,
    /// F_top,0, static top tension carried by the gas spring [N] (572 t·g).
    pub static_load_n: f64,
    /// V10 = V20, initial oil volume of each active chamber [m³] (not in the paper: 0.6875).
    pub chamber_volume_m3: f64,
    /// Half stroke: the end stops sit at x_c = ±stroke [m] (not in the paper: 2.5).
    pub stroke_m: f64,
    /// |x_v| limit of the valve opening [m] (not in the paper: 0.10).
    pub valve_limit_m: f64,
    /// Width of the laminar (regularised) zone of the orifice law [Pa] (0.5 MPa).
    pub dp_laminar_pa: f64,
    /// Lower clamp of the active chamber pressures (cavitation) [Pa] (0.1 MPa).
    pub p_min_pa: f64,
    /// Stiffness of each end stop [N/m] (2e8, choice: ≈ 200 rad/s on the 5 t piston).
    pub end_stop_stiffness_n_m: f64,
    /// Damping of each end stop [N·s/m] (1.4e6, ζ ≈ 0.7 on the piston).
    pub end_stop_damping_n_s_m: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self::table3()
    }
}

impl Params {
    /// Table 3 values plus the README's choices for the unstated ones, mode = SAHC.
    pub fn table3() -> Params {
        Params {
            mode: Mode::Active,
            area_passive_m2: 0.25,
            area_active_m2: 0.25,
            gas_volume_m3: 1.5,
            gas_exponent: 1.4,
            supply_pressure_pa: 20e6,
            cd: 0.6,
            throttle_gradient_m: 0.0628,
            oil_density_kg_m3: 860.0,
            bulk_modulus_pa: 1e9,
            piston_mass_kg: 5000.0,
            damping_n_s_m: 1e4,
            static_load_n: STATIC_TOP_LOAD_T * 1000.0 * G,
            chamber_volume_m3: 0.6875,
            stroke_m: 2.5,
            valve_limit_m: 0.10,
            dp_laminar_pa: 0.5e6,
            p_min_pa: 0.1e6,
            end_stop_stiffness_n_m: 2e8,
            end_stop_damping_n_s_m: 1.4e6,
        }
    }

    /// P0 = F_top,0 / (2·A_p): accumulator pre-charge that balances the static load (corrected
    /// Eq. 16) [Pa]. 11.22 MPa with the defaults.
    pub fn p0(&self) -> f64 {
        self.static_load_n / (2.0 * self.area_passive_m2)
    }

    /// Linearised gas-spring stiffness at x_c = 0: k = n·P0·(2A_p)²/V0 [N/m] (derivative of
    /// 2A_p·P_p, Eq. 15). 2.62 MN/m with the defaults.
    pub fn gas_stiffness(&self) -> f64 {
        let a2 = 2.0 * self.area_passive_m2;
        self.gas_exponent * self.p0() * a2 * a2 / self.gas_volume_m3
    }

    /// Initial active-chamber pressure P1 = P2 = P_s/2 [Pa] (symmetric; not in the paper).
    pub fn initial_chamber_pressure(&self) -> f64 {
        0.5 * self.supply_pressure_pa
    }

    /// Check the rules between parameters (each parameter's own range is declared in the FMU's
    /// variable table, [`crate::fmu::table`]); the message names the parameter (by its FMI name)
    /// and what was expected.
    pub fn validate(&self) -> Result<(), String> {
        // Chambers must keep a positive volume over the whole stroke (plus 5 % overtravel).
        let vmin = self.chamber_volume_m3 - self.area_active_m2 * self.stroke_m * 1.05;
        if vmin <= 0.0 {
            return Err(format!(
                "chamber_volume: expected > area_active*stroke*1.05 = {} m3 so the active chambers keep a positive volume, found {}",
                self.area_active_m2 * self.stroke_m * 1.05,
                self.chamber_volume_m3
            ));
        }
        let vg = self.gas_volume_m3 - 2.0 * self.area_passive_m2 * self.stroke_m * 1.05;
        if vg <= 0.0 {
            return Err(format!(
                "gas_volume: expected > 2*area_passive*stroke*1.05 = {} m3 so the gas volume stays positive, found {}",
                2.0 * self.area_passive_m2 * self.stroke_m * 1.05,
                self.gas_volume_m3
            ));
        }
        if self.p_min_pa >= self.supply_pressure_pa {
            return Err(format!(
                "p_min: expected < supply_pressure = {} Pa, found {}",
                self.supply_pressure_pa, self.p_min_pa
            ));
        }
        Ok(())
    }
}

/// The four continuous states of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct State {
    /// x_c, piston displacement (extension positive) [m].
    pub x_m: f64,
    /// ẋ_c [m/s].
    pub v_m_s: f64,
    /// P1, pressure of the (extension-side) inlet chambers [Pa].
    pub p1_pa: f64,
    /// P2, pressure of the outlet chambers [Pa].
    pub p2_pa: f64,
}

impl State {
    /// Static equilibrium: x_c = 0, at rest, P1 = P2 = P_s/2.
    pub fn initial(p: &Params) -> State {
        let p12 = p.initial_chamber_pressure();
        State {
            x_m: 0.0,
            v_m_s: 0.0,
            p1_pa: p12,
            p2_pa: p12,
        }
    }
}

impl StateVector for State {
    #[inline(always)]
    fn zip_map<const K: usize>(&self, o: [&Self; K], f: impl Fn(f64, [f64; K]) -> f64) -> Self {
        State {
            x_m: f(self.x_m, o.map(|s| s.x_m)),
            v_m_s: f(self.v_m_s, o.map(|s| s.v_m_s)),
            p1_pa: f(self.p1_pa, o.map(|s| s.p1_pa)),
            p2_pa: f(self.p2_pa, o.map(|s| s.p2_pa)),
        }
    }
}

/// Passive (accumulator) pressure P_p at displacement x_c, Eq. 15 [Pa].
pub fn gas_pressure(p: &Params, x_m: f64) -> f64 {
    let v = p.gas_volume_m3 + 2.0 * p.area_passive_m2 * x_m;
    // Guarded for robustness only: validate() keeps v > 0 inside the stroke, the end stop
    // keeps x_c near it.
    let v = v.max(1e-3 * p.gas_volume_m3);
    p.p0() * (p.gas_volume_m3 / v).powf(p.gas_exponent)
}

/// Eq. 15 expanded about a displacement `x0`: with δ = 2A_p·(x − x0)/V(x0),
/// `P_p(x) = P_p(x0)·(1 + δ)^−n`, and `(1 + δ)^−n` is evaluated by its Taylor series to δ⁵
/// (Horner). One `powf` at `x0` then serves every evaluation near it: the RK4 stages of a
/// communication step move the piston by millimetres (|δ| ~ 1e-3), where the remainder
/// |c₆|·δ⁶ ≈ 2.4·δ⁶ is below 1e-17 relative. Beyond |δ| > [`GasExpansion::MAX_DELTA`] (a
/// remainder of 2.4e-12 relative) and when `x0` is in the guarded region of
/// [`gas_pressure`], [`GasExpansion::pressure`] evaluates Eq. 15 directly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GasExpansion {
    x0_m: f64,
    /// P_p(x0) [Pa].
    p_at_x0_pa: f64,
    /// 2A_p / V(x0) [1/m].
    k_per_m: f64,
    /// Taylor coefficients c1..c5 of (1 + δ)^−n.
    c: [f64; 5],
    /// Evaluate Eq. 15 directly (x0 outside the region where the series is used).
    direct: bool,
}

impl GasExpansion {
    /// Largest |δ| for which the series is used.
    pub const MAX_DELTA: f64 = 0.01;

    /// The expansion about `x0_m`.
    pub fn at(p: &Params, x0_m: f64) -> GasExpansion {
        let v = p.gas_volume_m3 + 2.0 * p.area_passive_m2 * x0_m;
        let direct = !(v > 1e-3 * p.gas_volume_m3) || !x0_m.is_finite();
        let n = p.gas_exponent;
        let mut c = [0.0; 5];
        let mut ck = 1.0;
        for (k, ci) in c.iter_mut().enumerate() {
            // c_k = c_{k-1}·(−(n + k − 1)/k)
            ck *= -(n + k as f64) / (k as f64 + 1.0);
            *ci = ck;
        }
        GasExpansion {
            x0_m,
            p_at_x0_pa: gas_pressure(p, x0_m),
            k_per_m: if direct {
                0.0
            } else {
                2.0 * p.area_passive_m2 / v
            },
            c,
            direct,
        }
    }

    /// True when `x_m` is within a fifth of the series' range of x0: an integrator re-anchors
    /// the expansion when this becomes false, so that its stages stay on the series.
    #[inline]
    pub fn covers(&self, x_m: f64) -> bool {
        !self.direct && ((x_m - self.x0_m) * self.k_per_m).abs() <= 0.2 * Self::MAX_DELTA
    }

    /// P_p at `x_m` [Pa], Eq. 15 (series about x0, or direct, see the type).
    #[inline]
    pub fn pressure(&self, p: &Params, x_m: f64) -> f64 {
        let d = (x_m - self.x0_m) * self.k_per_m;
        if self.direct || !(d.abs() <= Self::MAX_DELTA) {
            return gas_pressure(p, x_m);
        }
        let c = &self.c;
        self.p_at_x0_pa * (1.0 + d * (c[0] + d * (c[1] + d * (c[2] + d * (c[3] + d * c[4])))))
    }
}

/// Regularised `sgn(Δp)·√(2|Δp|/ρ)` [m/s]: exact for |Δp| ≥ Δp_lam, a C¹ odd cubic
/// `√(2Δp_lam/ρ)·(1.25u − 0.25u³)`, u = Δp/Δp_lam, inside the laminar zone (matches value and
/// slope at |u| = 1, finite slope 1.25·√(2/(ρΔp_lam)) at 0).
pub fn orifice(p: &Params, dp_pa: f64) -> f64 {
    let lam = p.dp_laminar_pa;
    if dp_pa.abs() >= lam {
        dp_pa.signum() * (2.0 * dp_pa.abs() / p.oil_density_kg_m3).sqrt()
    } else {
        let u = dp_pa / lam;
        (2.0 * lam / p.oil_density_kg_m3).sqrt() * (1.25 * u - 0.25 * u * u * u)
    }
}

/// Flows through the 4-way valve for opening `x_v` (Eq. 18 and its port swap for x_v < 0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ValveFlows {
    /// q1, flow into the inlet chambers [m³/s] (positive = extension direction).
    pub q1_m3_s: f64,
    /// q2, flow out of the outlet chambers [m³/s] (positive = extension direction).
    pub q2_m3_s: f64,
    /// Flow drawn from the supply port P [m³/s] (negative if oil is pushed back into it).
    pub q_supply_m3_s: f64,
}

/// Eq. 18 (x_v ≥ 0: P→1, 2→T) and the standard swap for x_v < 0 (P→2, 1→T); tank at 0 Pa.
pub fn valve_flows(p: &Params, x_v_m: f64, p1_pa: f64, p2_pa: f64) -> ValveFlows {
    let k = p.cd * p.throttle_gradient_m * x_v_m;
    let ps = p.supply_pressure_pa;
    if x_v_m >= 0.0 {
        let q1 = k * orifice(p, ps - p1_pa);
        let q2 = k * orifice(p, p2_pa);
        ValveFlows {
            q1_m3_s: q1,
            q2_m3_s: q2,
            q_supply_m3_s: q1,
        }
    } else {
        // k < 0: q1 = k·√(2P1/ρ) < 0 (chamber 1 drains to tank), q2 = k·√(2(Ps−P2)/ρ) < 0
        // (supply fills chamber 2; flow out of chamber 2 is negative).
        let q1 = k * orifice(p, p1_pa);
        let q2 = k * orifice(p, ps - p2_pa);
        ValveFlows {
            q1_m3_s: q1,
            q2_m3_s: q2,
            q_supply_m3_s: -q2,
        }
    }
}

/// One-sided spring-damper beyond ±stroke [N]; it only pushes back (never pulls).
pub fn end_stop_force(p: &Params, x_m: f64, v_m_s: f64) -> f64 {
    if x_m > p.stroke_m {
        let f = p.end_stop_stiffness_n_m * (x_m - p.stroke_m) + p.end_stop_damping_n_s_m * v_m_s;
        -f.max(0.0)
    } else if x_m < -p.stroke_m {
        let f = p.end_stop_stiffness_n_m * (-p.stroke_m - x_m) - p.end_stop_damping_n_s_m * v_m_s;
        f.max(0.0)
    } else {
        0.0
    }
}

/// Active force 2·A_a·(P1 − P2) [N] (zero unless in active mode).
pub fn active_force(p: &Params, s: &State) -> f64 {
    match p.mode {
        Mode::Active => 2.0 * p.area_active_m2 * (s.p1_pa - s.p2_pa),
        _ => 0.0,
    }
}

/// Time derivatives of the plant state for a given total top tension `tension_n` and valve
/// opening `x_v_m` (held constant over the sub-step). Eqs. 15–19.
///
/// * `Locked`: all derivatives zero (x_c ≡ 0).
/// * `Passive`: piston on gas spring + b_c (+ end stop), pressures constant (bypassed).
/// * `Active`: full 4-state system; `x_v_m` is clamped to ±valve_limit here as well.
pub fn derivatives(p: &Params, s: &State, tension_n: f64, x_v_m: f64) -> State {
    derivatives_gas(p, s, tension_n, x_v_m, gas_pressure(p, s.x_m))
}

/// [`derivatives`] with the passive pressure P_p(x_c) given (Eq. 15 evaluated by the caller,
/// e.g. through a [`GasExpansion`]).
#[inline]
pub fn derivatives_gas(p: &Params, s: &State, tension_n: f64, x_v_m: f64, p_gas_pa: f64) -> State {
    match p.mode {
        Mode::Locked => State::default(),
        Mode::Passive => {
            let f = 2.0 * p.area_passive_m2 * p_gas_pa - tension_n - p.damping_n_s_m * s.v_m_s
                + end_stop_force(p, s.x_m, s.v_m_s);
            State {
                x_m: s.v_m_s,
                v_m_s: f / p.piston_mass_kg,
                p1_pa: 0.0,
                p2_pa: 0.0,
            }
        }
        Mode::Active => {
            let xv = x_v_m.clamp(-p.valve_limit_m, p.valve_limit_m);
            let p1 = s.p1_pa.max(p.p_min_pa);
            let p2 = s.p2_pa.max(p.p_min_pa);
            let q = valve_flows(p, xv, p1, p2);
            let aa = p.area_active_m2;
            let v1 = p.chamber_volume_m3 + aa * s.x_m;
            let v2 = p.chamber_volume_m3 - aa * s.x_m;
            // Guard only (validate() keeps the volumes positive within the stroke).
            let vmin = 1e-3 * p.chamber_volume_m3;
            let (v1, v2) = (v1.max(vmin), v2.max(vmin));
            // Eq. 17 solved for the pressure rates.
            let dp1 = p.bulk_modulus_pa / v1 * (0.5 * q.q1_m3_s - aa * s.v_m_s);
            let dp2 = p.bulk_modulus_pa / v2 * (aa * s.v_m_s - 0.5 * q.q2_m3_s);
            let f = 2.0 * aa * (p1 - p2) + 2.0 * p.area_passive_m2 * p_gas_pa
                - tension_n
                - p.damping_n_s_m * s.v_m_s
                + end_stop_force(p, s.x_m, s.v_m_s);
            State {
                x_m: s.v_m_s,
                v_m_s: f / p.piston_mass_kg,
                p1_pa: dp1,
                p2_pa: dp2,
            }
        }
    }
}

/// Hydraulic power drawn from the supply, P_s·q_supply [W] (0 unless active).
pub fn supply_power(p: &Params, s: &State, x_v_m: f64) -> f64 {
    if p.mode != Mode::Active {
        return 0.0;
    }
    let xv = x_v_m.clamp(-p.valve_limit_m, p.valve_limit_m);
    // the supply port's one flow of [`valve_flows`] (P→1 for x_v ≥ 0, P→2 otherwise)
    let k = p.cd * p.throttle_gradient_m * xv;
    let ps = p.supply_pressure_pa;
    let q_supply = if xv >= 0.0 {
        k * orifice(p, ps - s.p1_pa.max(p.p_min_pa))
    } else {
        -(k * orifice(p, ps - s.p2_pa.max(p.p_min_pa)))
    };
    ps * q_supply
}

/// Vertical displacement of a body point at (x, z) in the body frame after heave z_b and pitch θ
/// (paper convention, +x end up), exact transform of Eqs. 2–3 and 5:
/// Δz = x·sinθ + z·(cosθ − 1) + z_b [m].
pub fn point_vertical_displacement(heave_m: f64, pitch_rad: f64, x_m: f64, z_m: f64) -> f64 {
    x_m * pitch_rad.sin() + z_m * (pitch_rad.cos() - 1.0) + heave_m
}

/// Compensation reference of a lifter at x on the deck (z = 0): x_c,ref = −Δz_lifter =
/// −(x·sinθ + z_b) [m] ([`point_vertical_displacement`] at z = 0, where its cos term vanishes
/// and is not evaluated).
pub fn compensation_reference(heave_m: f64, pitch_rad: f64, x_m: f64) -> f64 {
    -(x_m * pitch_rad.sin() + heave_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_balance_and_p0() {
        let p = Params::table3();
        // Corrected Eq. 16: 2·A_p·P0 = F_top,0.
        assert!((2.0 * p.area_passive_m2 * p.p0() - p.static_load_n).abs() < 1e-6);
        assert!((p.p0() - 11.22e6).abs() < 0.01e6, "P0 = {}", p.p0());
        // Passive and active piston at rest in equilibrium under the static load.
        for mode in [Mode::Passive, Mode::Active] {
            let p = Params { mode, ..p };
            let d = derivatives(&p, &State::initial(&p), p.static_load_n, 0.0);
            assert!(
                d.v_m_s.abs() < 1e-9 && d.p1_pa.abs() < 1e-9 && d.p2_pa.abs() < 1e-9,
                "{mode:?} {d:?}"
            );
        }
    }

    #[test]
    fn gas_expansion_agrees_with_eq15_near_and_far_from_its_point() {
        let p = Params::table3();
        for &x0 in &[-2.6, -1.0, 0.0, 0.7, 2.5] {
            let g = GasExpansion::at(&p, x0);
            // near: the series; far: the direct law
            for &dx in &[0.0, 1e-4, -1e-3, 5e-3, -0.02, 0.029, 0.2, -0.5] {
                let x: f64 = x0 + dx;
                let v = p.gas_volume_m3 + 2.0 * p.area_passive_m2 * x;
                if v < 0.05 {
                    continue; // the guarded region of gas_pressure
                }
                let exact = p.p0() * (p.gas_volume_m3 / v).powf(p.gas_exponent);
                let rel = (g.pressure(&p, x) - exact).abs() / exact;
                assert!(rel < 1e-11, "x0 {x0} dx {dx}: rel {rel}");
            }
        }
    }

    #[test]
    fn gas_stiffness_matches_finite_difference_of_eq15() {
        let p = Params::table3();
        let h = 1e-6;
        let f = |x: f64| 2.0 * p.area_passive_m2 * gas_pressure(&p, x);
        let k_fd = -(f(h) - f(-h)) / (2.0 * h);
        let k = p.gas_stiffness();
        assert!((k_fd - k).abs() / k < 1e-6, "fd {k_fd} closed {k}");
        assert!((k - 2.618e6).abs() < 0.01e6, "k = {k}");
    }

    #[test]
    fn valve_flow_matches_eq18_both_directions() {
        let p = Params {
            dp_laminar_pa: 0.5e6,
            ..Params::table3()
        };
        let (p1, p2) = (8e6, 12e6);
        let r = p.oil_density_kg_m3;
        let kq = p.cd * p.throttle_gradient_m;
        // x_v > 0: P→1 with Ps−P1, 2→T with P2 (Eq. 18 literally).
        let xv = 0.05;
        let q = valve_flows(&p, xv, p1, p2);
        let q1 = kq * xv * (2.0 * (p.supply_pressure_pa - p1) / r).sqrt();
        let q2 = kq * xv * (2.0 * p2 / r).sqrt();
        assert!((q.q1_m3_s - q1).abs() < 1e-12 && (q.q2_m3_s - q2).abs() < 1e-12);
        assert_eq!(q.q_supply_m3_s, q.q1_m3_s);
        // x_v < 0: 1→T with P1, P→2 with Ps−P2; both flows negative (retraction direction).
        let xv = -0.03;
        let q = valve_flows(&p, xv, p1, p2);
        let q1 = kq * xv * (2.0 * p1 / r).sqrt();
        let q2 = kq * xv * (2.0 * (p.supply_pressure_pa - p2) / r).sqrt();
        assert!((q.q1_m3_s - q1).abs() < 1e-12 && (q.q2_m3_s - q2).abs() < 1e-12);
        assert!(q.q1_m3_s < 0.0 && q.q2_m3_s < 0.0 && q.q_supply_m3_s > 0.0);
        // Reverse pressure (P1 > Ps) flows back into the supply (sgn term of Eq. 18).
        let q = valve_flows(&p, 0.05, 21e6, p2);
        assert!(q.q1_m3_s < 0.0);
    }

    #[test]
    fn supply_power_is_supply_pressure_times_the_supply_port_flow() {
        let p = Params::table3();
        for &(xv, p1, p2) in &[
            (0.05, 8e6, 12e6),
            (-0.03, 8e6, 12e6),
            (0.2, 21e6, 0.05e6),
            (-0.2, 0.05e6, 19.9e6),
        ] {
            let s = State {
                x_m: 0.3,
                v_m_s: 0.1,
                p1_pa: p1,
                p2_pa: p2,
            };
            let xc = f64::clamp(xv, -p.valve_limit_m, p.valve_limit_m);
            let q = valve_flows(&p, xc, p1.max(p.p_min_pa), p2.max(p.p_min_pa));
            assert_eq!(
                supply_power(&p, &s, xv),
                p.supply_pressure_pa * q.q_supply_m3_s,
                "x_v {xv}"
            );
            let passive = Params {
                mode: Mode::Passive,
                ..p
            };
            assert_eq!(supply_power(&passive, &s, xv), 0.0);
        }
    }

    #[test]
    fn orifice_regularisation_is_continuous_and_monotone() {
        let p = Params::table3();
        let lam = p.dp_laminar_pa;
        let below = orifice(&p, lam * (1.0 - 1e-9));
        let above = orifice(&p, lam * (1.0 + 1e-9));
        assert!((below - above).abs() < 1e-6 * above);
        // slope match at the boundary
        let d = 1.0;
        let s_in = (orifice(&p, lam - d) - orifice(&p, lam - 2.0 * d)) / d;
        let s_out = (orifice(&p, lam + 2.0 * d) - orifice(&p, lam + d)) / d;
        assert!((s_in - s_out).abs() < 1e-3 * s_out);
        let mut last = f64::NEG_INFINITY;
        for i in -100..=100 {
            let v = orifice(&p, i as f64 * 0.02 * lam);
            assert!(v > last);
            last = v;
        }
        assert_eq!(orifice(&p, 0.0), 0.0);
    }

    #[test]
    fn transform_exact_and_small_angle() {
        let th: f64 = 0.02;
        let dz = point_vertical_displacement(0.3, th, 40.0, 0.0);
        assert!((dz - (0.3 + 40.0 * th.sin())).abs() < 1e-15);
        assert!((compensation_reference(0.3, th, -40.0) - (-0.3 + 40.0 * th.sin())).abs() < 1e-15);
        for (zb, th, x) in [(0.3, 0.02, -40.0), (-1.2, -0.013, 30.0), (0.7, 0.0, 10.0)] {
            assert_eq!(
                compensation_reference(zb, th, x),
                -point_vertical_displacement(zb, th, x, 0.0)
            );
        }
        // +x end goes up for positive pitch (paper Eq. 3)
        assert!(point_vertical_displacement(0.0, 0.01, 10.0, 0.0) > 0.0);
    }

    #[test]
    fn end_stop_pushes_back_only() {
        let p = Params::table3();
        assert!(end_stop_force(&p, 2.6, 0.0) < 0.0);
        assert!(end_stop_force(&p, -2.6, 0.0) > 0.0);
        assert_eq!(end_stop_force(&p, 2.4, 1.0), 0.0);
        // leaving the stop fast: no pull
        assert_eq!(end_stop_force(&p, 2.5001, -10.0), 0.0);
    }

    #[test]
    fn oil_column_frequency_near_271_rad_s() {
        // Locked valve (x_v = 0), no gas / sling change: hydraulic stiffness of both chambers,
        // k_h = 2·A_a²·β·(1/V1 + 1/V2)·... compare with a finite-difference of derivatives().
        let p = Params::table3();
        let s0 = State::initial(&p);
        let k_h = 2.0
            * p.area_active_m2
            * p.area_active_m2
            * p.bulk_modulus_pa
            * (2.0 / p.chamber_volume_m3);
        let w = (k_h / p.piston_mass_kg).sqrt();
        assert!((w - 269.7).abs() < 2.0, "w = {w}");
        // pressure rate per unit velocity matches Eq. 17
        let s = State { v_m_s: 0.1, ..s0 };
        let d = derivatives(&p, &s, p.static_load_n, 0.0);
        let expect = -p.bulk_modulus_pa / p.chamber_volume_m3 * p.area_active_m2 * 0.1;
        assert!((d.p1_pa - expect).abs() < 1e-6 * expect.abs());
        assert!((d.p2_pa + expect).abs() < 1e-6 * expect.abs());
    }
}
