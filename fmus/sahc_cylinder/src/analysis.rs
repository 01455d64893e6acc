//! Small analysis helpers used by the tests and examples: a lifter driven through one sling to a
//! fixed (or given) wreck point, and a least-squares sine fit for lag measurement.

// Helpers for tests and examples, not called from the FMI functions; their indices run over
// the series they were given.
#![allow(clippy::indexing_slicing)]

use crate::controller::PidParams;
use crate::fmu::SahcCylinder;
use crate::physics::Params;

/// Least-squares fit y ≈ a·sin(ωt) + b·cos(ωt) + c; returns (amplitude, phase [rad]) with
/// y ≈ A·sin(ωt + φ).
#[allow(clippy::needless_range_loop)]
pub fn fit_sine(t: &[f64], y: &[f64], w: f64) -> (f64, f64) {
    // Normal equations for [sin, cos, 1].
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let f = [(w * ti).sin(), (w * ti).cos(), 1.0];
        for i in 0..3 {
            r[i] += f[i] * yi;
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
        }
    }
    let x = solve3(m, r);
    let (a, b) = (x[0], x[1]);
    ((a * a + b * b).sqrt(), b.atan2(a))
}

#[allow(clippy::needless_range_loop)]
fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for k in 0..3 {
        let piv = (k..3).fold(k, |best, i| {
            if m[i][k].abs() > m[best][k].abs() {
                i
            } else {
                best
            }
        });
        m.swap(k, piv);
        r.swap(k, piv);
        for i in (k + 1)..3 {
            let f = m[i][k] / m[k][k];
            for j in k..3 {
                m[i][j] -= f * m[k][j];
            }
            r[i] -= f * r[k];
        }
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let s: f64 = ((k + 1)..3).map(|j| m[k][j] * x[j]).sum();
        x[k] = (r[k] - s) / m[k][k];
    }
    x
}

/// Result of a sine-tracking run.
#[derive(Debug, Clone, Copy)]
pub struct Tracking {
    /// |x_c| / |x_ref| at ω.
    pub gain: f64,
    /// Phase lag of x_c behind x_ref [rad].
    pub phase_lag_rad: f64,
    /// Phase lag expressed as a time delay [s].
    pub lag_s: f64,
    /// RMS of the sling elongation at the end of the run / amplitude of the lifter motion.
    pub residual_ratio: f64,
}

/// One SAHC at x = 0 on a sling of stiffness `k_s` to a fixed wreck point, barge heaving
/// `amp·sin(ωt)`, coupled every internal step (monolithic). Fits over [t_end/2, t_end].
pub fn sine_tracking(
    params: Params,
    pid: PidParams,
    k_s: f64,
    amp_m: f64,
    w: f64,
    t_end_s: f64,
) -> Tracking {
    let dt = 1e-3;
    let mut c = SahcCylinder::with_params(params, pid, 0.0, dt, 0.0);
    let n = (t_end_s / dt).round() as u64;
    let (mut ts, mut xr, mut xc, mut dl2) = (vec![], vec![], vec![], 0.0);
    for k in 0..n {
        let t = k as f64 * dt;
        let zb = amp_m * (w * t).sin();
        let dl = zb + c.state.x_m;
        let tension = params.static_load_n + k_s * dl;
        c.advance(t + dt, zb, 0.0, tension);
        if t >= 0.5 * t_end_s {
            ts.push(t + dt);
            xr.push(-amp_m * (w * (t + dt)).sin());
            xc.push(c.state.x_m);
            let dl = amp_m * (w * (t + dt)).sin() + c.state.x_m;
            dl2 += dl * dl;
        }
    }
    let (ar, pr) = fit_sine(&ts, &xr, w);
    let (ac, pc) = fit_sine(&ts, &xc, w);
    let mut lag = pr - pc;
    while lag < -std::f64::consts::PI {
        lag += 2.0 * std::f64::consts::PI;
    }
    while lag > std::f64::consts::PI {
        lag -= 2.0 * std::f64::consts::PI;
    }
    Tracking {
        gain: ac / ar,
        phase_lag_rad: lag,
        lag_s: lag / w,
        residual_ratio: (dl2 / ts.len() as f64).sqrt() / (amp_m / 2f64.sqrt()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_fit_recovers_phase() {
        let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 0.7 * (0.52 * t - 0.3).sin() + 0.1)
            .collect();
        let (a, p) = fit_sine(&t, &y, 0.52);
        assert!((a - 0.7).abs() < 1e-9 && (p + 0.3).abs() < 1e-9);
    }

    #[test]
    fn closed_loop_lag_near_paper_0_6_s() {
        // Paper Sect. 4.1: the SAHC acts 0.6 s late. Default PID, Tp = 12 s sine, 0.5 m.
        let r = sine_tracking(
            Params::table3(),
            PidParams::default(),
            1.31e6,
            0.5,
            std::f64::consts::FRAC_PI_6,
            80.0,
        );
        assert!(r.lag_s > 0.55 && r.lag_s < 0.65, "{r:?}");
        assert!(r.gain > 0.95 && r.gain < 1.06, "{r:?}");
    }

    #[test]
    fn step_response_time_constant() {
        // Reference step of 0.2 m (barge heave −0.2 m held): first-order estimate
        // τ = 2A_a/(K_q·Kp), K_q = C_d ω √(2·10 MPa/ρ) ⇒ 0.62 s for Kp = 0.14.
        let p = Params::table3();
        let pid = PidParams::default();
        let dt = 1e-3;
        let mut c = SahcCylinder::with_params(p, pid, 0.0, dt, 0.0);
        let (zb, ks) = (-0.2, 1.31e6);
        let mut t63 = None;
        let mut peak: f64 = 0.0;
        for k in 0..10_000u64 {
            let t = k as f64 * dt;
            let tension = p.static_load_n + ks * (zb + c.state.x_m);
            c.advance(t + dt, zb, 0.0, tension);
            if t63.is_none() && c.state.x_m >= 0.632 * 0.2 {
                t63 = Some(t + dt);
            }
            peak = peak.max(c.state.x_m);
        }
        let kq = p.cd * p.throttle_gradient_m * (2.0 * 10e6 / p.oil_density_kg_m3).sqrt();
        let tau = 2.0 * p.area_active_m2 / (kq * pid.kp);
        let t63 = t63.unwrap_or(f64::NAN);
        assert!((t63 - tau).abs() < 0.15 * tau, "t63 = {t63}, tau = {tau}");
        assert!(peak < 0.2 * 1.1, "overshoot {peak}");
        assert!((c.state.x_m - 0.2).abs() < 1e-2, "final {}", c.state.x_m);
    }
}
