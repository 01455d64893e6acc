//! The cylinder's right-hand side with its inputs held over a sub-step, and the sub-step itself
//! (Eqs. 15–19 as in [`crate::physics::derivatives`], arranged for speed).
//!
//! * [`RhsConstants`] — everything that depends on the parameters only (β, 2A_p, 1/m_c, the
//!   orifice's laminar-zone scale, ...), computed once per instance (the FMU keeps them).
//! * [`HeldRhs`] — the right-hand side for one sub-step: top tension and valve opening held
//!   (ZOH), the valve's port branch and gain fixed, Eq. 15 through a [`GasExpansion`]. One
//!   division per evaluation.
//! * [`rk4_step_gas`] / [`rk4_step_held`] — one classical RK4 step with it, then the cavitation
//!   clamp; [`substep`] — a sub-step cut into as many RK4 steps as the orifice pole needs
//!   ([`policy::rk4_splits`]).
//!
//! The constants only move out of the evaluation; each value is what the same operations give in
//! their plain arrangement (test `held_rhs_agrees_with_derivatives` compares with the literal
//! [`crate::physics::derivatives`]).

use crate::physics::{end_stop_force, GasExpansion, Mode, Params, State};
use crate::policy;
use fmi2_export::stepping::{rk4, Derivative, Rk4Sum};

/// `max(a, b)` for a `b` that is never NaN: the same value as `f64::max` (a NaN `a` gives `b`)
/// without its handling of a NaN `b`.
#[inline(always)]
fn max_of(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The constants of the right-hand side, from the parameters alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RhsConstants {
    p: Params,
    active: bool,
    /// 2A_p [m²].
    two_ap: f64,
    /// 2A_a [m²].
    two_aa: f64,
    /// C_d·ω [m].
    cd_omega: f64,
    /// 1e-3·V10, the guard of the chamber volumes [m³].
    vmin: f64,
    /// (V10 − guard)/2: below this |A_a·x_c| [m³] the guard cannot act.
    unguarded_aa_x: f64,
    /// 2/ρ [m³/kg].
    two_over_rho: f64,
    /// 1/Δp_lam [1/Pa].
    inv_lam: f64,
    /// √(2Δp_lam/ρ) [m/s].
    lam_scale: f64,
    /// 1/m_c [1/kg].
    inv_mass: f64,
    /// [`policy::orifice_pole_gain`] [m²/s].
    pole_gain: f64,
}

impl RhsConstants {
    /// The constants for `p`.
    pub fn new(p: &Params) -> RhsConstants {
        RhsConstants {
            p: *p,
            active: p.mode == Mode::Active,
            two_ap: 2.0 * p.area_passive_m2,
            two_aa: 2.0 * p.area_active_m2,
            cd_omega: p.cd * p.throttle_gradient_m,
            vmin: 1e-3 * p.chamber_volume_m3,
            unguarded_aa_x: 0.5 * (p.chamber_volume_m3 - 1e-3 * p.chamber_volume_m3),
            two_over_rho: 2.0 / p.oil_density_kg_m3,
            inv_lam: 1.0 / p.dp_laminar_pa,
            lam_scale: (2.0 * p.dp_laminar_pa / p.oil_density_kg_m3).sqrt(),
            inv_mass: 1.0 / p.piston_mass_kg,
            pole_gain: policy::orifice_pole_gain(p),
        }
    }

    /// The parameters these constants were computed from.
    pub fn params(&self) -> &Params {
        &self.p
    }
}

/// Eqs. 15–19 for one sub-step with its held inputs (top tension, valve opening): the valve
/// gain ½·C_d·ω·x_v and its port branch fixed, the parameter constants of [`RhsConstants`],
/// Eq. 15 through a [`GasExpansion`].
#[derive(Debug, Clone, Copy)]
pub struct HeldRhs<'a> {
    k: &'a RhsConstants,
    gas: &'a GasExpansion,
    /// ½·C_d·ω·x_v (x_v clamped to ±valve_limit) [m²].
    half_kq: f64,
    forward: bool,
    tension_n: f64,
}

impl<'a> HeldRhs<'a> {
    /// The right-hand side for `tension_n` and `x_v_m` held, Eq. 15 through `gas`.
    pub fn new(
        k: &'a RhsConstants,
        gas: &'a GasExpansion,
        tension_n: f64,
        x_v_m: f64,
    ) -> HeldRhs<'a> {
        let xv = x_v_m.clamp(-k.p.valve_limit_m, k.p.valve_limit_m);
        HeldRhs {
            k,
            gas,
            // ½·(C_d·ω·x_v)·q̂ is 0.5·(kq·q̂) exactly: halving is exact in floating point.
            half_kq: 0.5 * (k.cd_omega * xv),
            forward: xv >= 0.0,
            tension_n,
        }
    }

    /// [`crate::physics::orifice`] with the constants above; the sign by branch (the
    /// turbulent branches are `±√(|Δp|·2/ρ)`, the same values as `√(|Δp|·2/ρ)·sgn Δp`).
    #[inline(always)]
    fn orifice(&self, dp_pa: f64) -> f64 {
        let lam = self.k.p.dp_laminar_pa;
        if dp_pa >= lam {
            (dp_pa * self.k.two_over_rho).sqrt()
        } else if dp_pa <= -lam {
            -((-dp_pa) * self.k.two_over_rho).sqrt()
        } else {
            let u = dp_pa * self.k.inv_lam;
            self.k.lam_scale * (u * (1.25 - 0.25 * u * u))
        }
    }

    /// V1 = V10 + A_a·x_c and V2 = V10 − A_a·x_c from `aa_x` = A_a·x_c, each guarded at
    /// 1e-3·V10. Inside the stroke neither guard can act (|A_a·x_c| < (V10 − guard)/2 leaves
    /// both far above it), so one test replaces the two.
    #[inline(always)]
    fn volumes(&self, aa_x: f64) -> (f64, f64) {
        let cv = self.k.p.chamber_volume_m3;
        if aa_x.abs() < self.k.unguarded_aa_x {
            (cv + aa_x, cv - aa_x)
        } else {
            (
                max_of(cv + aa_x, self.k.vmin),
                max_of(cv - aa_x, self.k.vmin),
            )
        }
    }

    /// Time derivatives at `s` (the `Passive` or `Active` branch of
    /// [`crate::physics::derivatives`]; `Locked` is handled by the integrator).
    #[inline(always)]
    pub fn eval(&self, s: &State) -> State {
        let k = self.k;
        let p = &k.p;
        let mut f =
            k.two_ap * self.gas.pressure(p, s.x_m) - self.tension_n - p.damping_n_s_m * s.v_m_s;
        if s.x_m.abs() > p.stroke_m {
            f += end_stop_force(p, s.x_m, s.v_m_s);
        }
        if !k.active {
            return State {
                x_m: s.v_m_s,
                v_m_s: f * k.inv_mass,
                p1_pa: 0.0,
                p2_pa: 0.0,
            };
        }
        let p1 = max_of(s.p1_pa, p.p_min_pa);
        let p2 = max_of(s.p2_pa, p.p_min_pa);
        let ps = p.supply_pressure_pa;
        // ½·q1 and ½·q2 of Eq. 18
        let (h1, h2) = if self.forward {
            (self.orifice(ps - p1), self.orifice(p2))
        } else {
            (self.orifice(p1), self.orifice(ps - p2))
        };
        let (h1, h2) = (self.half_kq * h1, self.half_kq * h2);
        let aa = p.area_active_m2;
        let (v1, v2) = self.volumes(aa * s.x_m);
        // β/V1 and β/V2 from one division
        let b = p.bulk_modulus_pa / (v1 * v2);
        let aav = aa * s.v_m_s;
        f += k.two_aa * (p1 - p2);
        State {
            x_m: s.v_m_s,
            v_m_s: f * k.inv_mass,
            p1_pa: b * v2 * (h1 - aav),
            p2_pa: b * v1 * (aav - h2),
        }
    }
}

impl Derivative<State> for HeldRhs<'_> {
    #[inline(always)]
    fn derivative(&mut self, _t_s: f64, y: &State) -> State {
        self.eval(y)
    }
}

/// One classical RK4 step of length `h_s` with tension and valve opening held (ZOH), followed
/// by the cavitation clamp P ≥ p_min. In `Locked` mode the state is returned unchanged
/// (both rules: [`crate::policy`]).
pub fn rk4_step(p: &Params, s: &State, tension_n: f64, x_v_m: f64, h_s: f64) -> State {
    rk4_step_gas(p, s, tension_n, x_v_m, h_s, &GasExpansion::at(p, s.x_m))
}

/// [`rk4_step`] with Eq. 15 evaluated through `gas` (an expansion about a nearby displacement,
/// kept by the FMU across sub-steps).
pub fn rk4_step_gas(
    p: &Params,
    s: &State,
    tension_n: f64,
    x_v_m: f64,
    h_s: f64,
    gas: &GasExpansion,
) -> State {
    rk4_step_held(&RhsConstants::new(p), s, tension_n, x_v_m, h_s, gas)
}

/// [`rk4_step_gas`] with the parameter constants computed beforehand; the step is the shared
/// [`fmi2_export::stepping::rk4`] ([`Rk4Sum::Paired`]) over [`HeldRhs`].
#[inline]
pub fn rk4_step_held(
    k: &RhsConstants,
    s: &State,
    tension_n: f64,
    x_v_m: f64,
    h_s: f64,
    gas: &GasExpansion,
) -> State {
    if !policy::integrates(k.p.mode) {
        return *s;
    }
    let rhs = HeldRhs::new(k, gas, tension_n, x_v_m);
    let n = rk4(0.0, s, h_s, Rk4Sum::Paired, rhs);
    policy::clamp_after_step(&k.p, n)
}

/// One sub-step of `h_s`: [`policy::rk4_splits`] equal RK4 steps ([`rk4_step_held`]), one
/// unless the orifice pole of a nearly empty chamber needs more for RK4 to stay stable.
/// Returns the state and whether the piston was beyond ±stroke after any of them.
#[inline]
pub fn substep(
    k: &RhsConstants,
    s: &State,
    tension_n: f64,
    x_v_m: f64,
    h_s: f64,
    gas: &GasExpansion,
) -> (State, bool) {
    let n = policy::rk4_splits(&k.p, k.pole_gain, s.x_m, x_v_m, h_s);
    let stroke = k.p.stroke_m;
    if n == 1 {
        let y = rk4_step_held(k, s, tension_n, x_v_m, h_s, gas);
        return (y, y.x_m.abs() > stroke);
    }
    let h = h_s / n as f64;
    let (mut y, mut beyond) = (*s, false);
    for _ in 0..n {
        y = rk4_step_held(k, &y, tension_n, x_v_m, h, gas);
        beyond |= y.x_m.abs() > stroke;
    }
    (y, beyond)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::derivatives;

    #[test]
    fn held_rhs_agrees_with_derivatives() {
        // states across the stroke (end stops included), laminar and turbulent orifice, both
        // valve directions, the pressure clamp, passive and active mode
        for mode in [Mode::Passive, Mode::Active] {
            let p = Params {
                mode,
                ..Params::table3()
            };
            for &x in &[-2.7, -1.2, 0.0, 0.004, 1.9, 2.6] {
                let gas = GasExpansion::at(&p, x + 1e-3);
                for &(v, p1, p2) in &[
                    (0.0, 10e6, 10e6),
                    (0.8, 19.8e6, 0.3e6),
                    (-1.1, 0.05e6, 19.9e6),
                    (0.2, 12e6, 7e6),
                ] {
                    for &xv in &[0.0, 0.03, -0.07, 0.2] {
                        let s = State {
                            x_m: x,
                            v_m_s: v,
                            p1_pa: p1,
                            p2_pa: p2,
                        };
                        let t = 5.2e6;
                        let a = derivatives(&p, &s, t, xv);
                        let b = HeldRhs::new(&RhsConstants::new(&p), &gas, t, xv).eval(&s);
                        let close = |u: f64, w: f64, scale: f64| (u - w).abs() <= 1e-11 * scale;
                        assert!(
                            close(a.x_m, b.x_m, 1.0)
                                && close(a.v_m_s, b.v_m_s, 1e3)
                                && close(a.p1_pa, b.p1_pa, 1e9)
                                && close(a.p2_pa, b.p2_pa, 1e9),
                            "{mode:?} x {x} v {v} p1 {p1} p2 {p2} xv {xv}: {a:?} vs {b:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_nearly_empty_chamber_settles_only_because_its_sub_step_is_cut() {
        // A very heavy piston 2.4 m out, extending at the speed at which chamber 2 (V2 =
        // 0.0875 m³) drains to tank at 0.3 MPa through the laminar zone of its orifice, valve
        // fully open: a real pole of ≈ 1400 1/s, beyond RK4's limit at 2.5 ms (|λh| ≈ 3.6 >
        // 2.785). From 0.4 MPa the cut sub-steps settle on the 0.3 MPa of a fine-step
        // solution; uncut, it is held 70 kPa off by the growing mode that the pressure clamp and
        // the turbulent branch of the orifice cut short.
        let p = Params {
            piston_mass_kg: 1e15,
            ..Params::table3()
        };
        let k = RhsConstants::new(&p);
        let gas = GasExpansion::at(&p, 2.4);
        let (xv, t, h) = (0.1, p.static_load_n, 2.5e-3);
        let half_q2 = 0.5 * p.cd * p.throttle_gradient_m * xv * crate::physics::orifice(&p, 0.3e6);
        let s = State {
            x_m: 2.4,
            v_m_s: half_q2 / p.area_active_m2,
            p1_pa: 19e6,
            p2_pa: 0.4e6,
        };
        assert!(policy::rk4_splits(&p, k.pole_gain, s.x_m, xv, h) > 1);
        assert_eq!(policy::rk4_splits(&p, k.pole_gain, 0.0, xv, h), 1);
        let (mut cut, mut once) = (s, s);
        for _ in 0..20 {
            cut = substep(&k, &cut, t, xv, h, &gas).0;
            once = rk4_step_held(&k, &once, t, xv, h, &gas);
        }
        let fine = (0..200).fold(s, |y, _| rk4_step_held(&k, &y, t, xv, h / 10.0, &gas));
        let err = |y: State| (y.p2_pa - fine.p2_pa).abs();
        assert!(err(cut) < 1e-3 * fine.p2_pa, "cut {cut:?} fine {fine:?}");
        assert!(err(once) > 100.0 * err(cut), "once {once:?} fine {fine:?}");
    }
}
