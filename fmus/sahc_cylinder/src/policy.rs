//! The SAHC's sub-step policy: which sub-steps sample the PID, which modes integrate, and the
//! cavitation clamp after a step. One implementation, called by the FMU's stepping
//! ([`crate::SahcCylinder::advance_to_reference`], [`crate::physics::rk4_step_gas`]) and by any
//! reference that integrates the cylinders' [`crate::physics`] under its own integrator, so
//! both apply the same rules:
//!
//! * the PID runs in [`Mode::Active`] only, sampled at every grid point `n` with
//!   `n mod ratio = 0`, `ratio = round(controller_period / internal_step)` (≥ 1), once per
//!   point, its output held (ZOH) in between;
//! * [`Mode::Locked`] does not integrate: the piston stays where it is;
//! * in [`Mode::Active`] the chamber pressures are clamped to P ≥ p_min after each step
//!   (cavitation; the right-hand side reads the clamped pressures too);
//! * a sub-step is cut into equal RK4 steps where the orifice pole of the active chambers,
//!   λ = β/V·½·C_d·ω·|x_v|·max|dq̂/dΔp|, would put λ·h beyond [`RK4_REAL_LIMIT`]: this only
//!   happens with the valve wide open and one chamber nearly empty (|x_c| ≳ 2 m), where
//!   λ exceeds 1000 1/s ([`rk4_splits`]).

use crate::physics::{Mode, Params, State};

/// Controller period in grid steps: `round(period_s / dt_s)`, at least 1.
pub fn sample_ratio(period_s: f64, dt_s: f64) -> u64 {
    ((period_s / dt_s).round() as u64).max(1)
}

/// Whether the PID takes a sample at the start of a sub-step that begins at grid index `n`
/// (`at_grid`: exactly on it, not completing a partial sub-step), given the index of the last
/// sample and the [`sample_ratio`]. The modulo is only taken once the next multiple after the
/// last sample is reached.
#[inline]
pub fn sample_due(mode: Mode, at_grid: bool, n: u64, last_sample: Option<u64>, ratio: u64) -> bool {
    let due = match last_sample {
        Some(last) => n >= last + ratio && n % ratio == 0,
        None => n % ratio == 0,
    };
    mode == Mode::Active && at_grid && due
}

/// Largest λ·h an RK4 step may take on a real pole: the method's stability limit is 2.785,
/// and the bound of [`rk4_splits`] is taken at the start of the sub-step, so 10 % are kept
/// for the chamber volume changing over it.
pub const RK4_REAL_LIMIT: f64 = 2.5;

/// β·½·C_d·ω·max|dq̂/dΔp| [m²/s] in [`Mode::Active`], 0 otherwise: the orifice pole of a
/// chamber of volume V at valve opening x_v is at most this·|x_v|/V [1/s]. The largest slope
/// of the regularised orifice law ([`crate::physics::orifice`]) is its laminar slope at Δp = 0,
/// 1.25·√(2/(ρ·Δp_lam)).
pub fn orifice_pole_gain(p: &Params) -> f64 {
    if p.mode != Mode::Active {
        return 0.0;
    }
    let slope = 1.25 * (2.0 / (p.oil_density_kg_m3 * p.dp_laminar_pa)).sqrt();
    p.bulk_modulus_pa * 0.5 * p.cd * p.throttle_gradient_m * slope
}

/// The number of equal RK4 steps a sub-step of `h_s` from displacement `x_m` with valve
/// opening `x_v_m` held is cut into: the smallest n with λ·h/n ≤ [`RK4_REAL_LIMIT`], λ the
/// orifice pole bound `gain`·|x_v|/V_min ([`orifice_pole_gain`]) of the smaller active chamber
/// V_min = V10 − A_a·|x_c| (guarded as in the right-hand side). 1 almost always; at most 64.
#[inline]
pub fn rk4_splits(p: &Params, gain: f64, x_m: f64, x_v_m: f64, h_s: f64) -> u32 {
    let xv = x_v_m.abs().min(p.valve_limit_m);
    let v_min =
        (p.chamber_volume_m3 - p.area_active_m2 * x_m.abs()).max(1e-3 * p.chamber_volume_m3);
    let lam_h = gain * xv * h_s;
    let allowed = RK4_REAL_LIMIT * v_min;
    if lam_h <= allowed {
        return 1;
    }
    // NaN (a non-finite state, reported by the caller) gives 1 as well
    ((lam_h / allowed).ceil() as u32).clamp(1, 64)
}

/// Whether the plant state moves in `mode` (everything but [`Mode::Locked`]).
#[inline]
pub fn integrates(mode: Mode) -> bool {
    mode != Mode::Locked
}

/// The state after a step with the cavitation clamp P1, P2 ≥ p_min applied in
/// [`Mode::Active`] (unchanged otherwise).
#[inline]
pub fn clamp_after_step(p: &Params, mut s: State) -> State {
    if p.mode == Mode::Active {
        s.p1_pa = s.p1_pa.max(p.p_min_pa);
        s.p2_pa = s.p2_pa.max(p.p_min_pa);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_every_ratio_grid_points_once_in_active_mode_only() {
        let ratio = sample_ratio(0.01, 0.001);
        assert_eq!(ratio, 10);
        let mut last = None;
        let mut at = vec![];
        for n in 0..35 {
            if sample_due(Mode::Active, true, n, last, ratio) {
                last = Some(n);
                at.push(n);
            }
            // a second sub-step from the same point (completing a partial one) never samples
            assert!(!sample_due(Mode::Active, false, n, last, ratio));
        }
        assert_eq!(at, [0, 10, 20, 30]);
        assert!(!sample_due(Mode::Active, true, 30, Some(30), ratio));
        for mode in [Mode::Locked, Mode::Passive] {
            assert!(!sample_due(mode, true, 0, None, ratio));
        }
    }

    #[test]
    fn ratio_is_at_least_one() {
        assert_eq!(sample_ratio(0.0005, 0.001), 1);
        assert_eq!(sample_ratio(0.01, 0.002), 5);
    }

    #[test]
    fn only_locked_mode_stands_still_and_only_active_mode_clamps() {
        assert!(!integrates(Mode::Locked));
        assert!(integrates(Mode::Passive) && integrates(Mode::Active));
        let s = State {
            x_m: 0.1,
            v_m_s: 0.0,
            p1_pa: -5.0,
            p2_pa: 3e6,
        };
        for mode in [Mode::Locked, Mode::Passive, Mode::Active] {
            let p = Params {
                mode,
                ..Params::table3()
            };
            let c = clamp_after_step(&p, s);
            let expect = if mode == Mode::Active {
                p.p_min_pa
            } else {
                -5.0
            };
            assert_eq!((c.x_m, c.p1_pa, c.p2_pa), (0.1, expect, 3e6), "{mode:?}");
        }
    }
}
