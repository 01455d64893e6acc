//! Sling tensions, Zhang et al. 2023 Sect. 2.2.1–2.2.2 (Eqs. 2–6) and the sling moment on the
//! wreck (Eq. 10). Algebraic, FMI-free.
//!
//! ```text
//! ΔB_z,i = z_b + b_x,i·sinθ_b          ΔW_z,i = z_w + w_x,i·sinθ_w        (Eqs. 2, 3, 5, points at z = 0)
//! Δl_i   = ΔB_z,i − ΔW_z,i + x_c,i                                         (4)
//! f_i    = k_s·Δl_i                    dynamic part of the tension         (6)
//! T_w,i  = max(0, F_w0 + f_i)          wreck-end tension (a rope cannot push)
//! T_i    = T_w,i + (F_top0 − F_w0)     top tension (adds the hanging sling weight)
//! F      = Σ (T_w,i − F_w0)            deviation force on the wreck
//! M      = Σ w_x,i·cosθ_w·T_w,i − Σ w_x,i·F_w0   deviation moment (Eq. 10, arm = rotated x)
//! ```
//!
//! Without slack, T_i = F_top0 + k_s·Δl_i, F = Σ k_s·Δl_i and (for Σ w_x,i = 0)
//! M = Σ w_x,i·cosθ_w·k_s·Δl_i — exactly Eqs. 6 and 10 in deviation form (wreck_dynamics README).
//! The paper's pitch convention applies: positive θ raises the +x end (Eq. 3).

use serde::{Deserialize, Serialize};

/// Number of slings (nine claws at 10 m spacing, Sect. 2.1).
pub const N: usize = 9;
/// Standard gravity [m/s²].
pub const G: f64 = 9.81;

/// Sling set parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// k_s, equivalent axial stiffness of one sling [N/m] (Table 3: 1.31e3 kN/m).
    pub stiffness_n_m: f64,
    /// F_top0, static top tension per sling [N] (572 t·g, Sect. 2.1).
    pub static_tension_top_n: f64,
    /// F_w0, static tension at the wreck end [N] (518 t·g = 2500/9 + 240 t, Sect. 2.1).
    pub static_tension_wreck_n: f64,
    /// Lifter x on the barge [m] (−40…40 by 10).
    pub barge_x_m: [f64; N],
    /// Lifted-point x on the wreck [m] (−40…40 by 10).
    pub wreck_x_m: [f64; N],
    /// Top tension above which a sling is flagged overloaded [N] (default (500 + 240 + 53.98) t·g:
    /// the claw carries its rated 500 t).
    pub overload_tension_n: f64,
}

/// −40, −30, …, 40 m.
pub const DEFAULT_X: [f64; N] = [-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0];

impl Default for Params {
    fn default() -> Self {
        Params {
            stiffness_n_m: 1.31e6,
            static_tension_top_n: 572.0e3 * G,
            static_tension_wreck_n: 518.0e3 * G,
            barge_x_m: DEFAULT_X,
            wreck_x_m: DEFAULT_X,
            overload_tension_n: (500.0 + 240.0 + 53.98) * 1e3 * G,
        }
    }
}

/// Heave [m] and pitch [rad] of a rigid body (paper convention: +x end up for θ > 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    pub heave_m: f64,
    pub pitch_rad: f64,
}

/// One sling's result.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Sling {
    /// Δl, elongation from the static state (Eq. 4) [m].
    pub elongation_m: f64,
    /// Top tension (static incl.) [N].
    pub tension_top_n: f64,
    /// Wreck-end tension (static incl.) [N].
    pub tension_wreck_n: f64,
    /// The wreck end went slack (F_w0 + k_s·Δl ≤ 0), tension clamped.
    pub slack: bool,
    /// Top tension above the overload threshold.
    pub overload: bool,
}

/// Result for the whole set.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Loads {
    pub slings: [Sling; N],
    /// Deviation force on the wreck, upward positive [N].
    pub force_n: f64,
    /// Deviation moment on the wreck about +y in the paper's sense (raises +x) [N·m].
    pub moment_n_m: f64,
    /// Largest top tension [N].
    pub max_tension_n: f64,
}

/// Vertical displacement of a point at x (z = 0) of a body after heave and pitch, exact Eq. 3.
pub fn point_dz(pose: &Pose, x_m: f64) -> f64 {
    pose.heave_m + x_m * pose.pitch_rad.sin()
}

/// Elongation of one sling (Eq. 4) with its lifter at `barge_x_m` and lifted point at
/// `wreck_x_m` [m].
pub fn elongation(barge: &Pose, wreck: &Pose, barge_x_m: f64, wreck_x_m: f64, x_c_m: f64) -> f64 {
    point_dz(barge, barge_x_m) - point_dz(wreck, wreck_x_m) + x_c_m
}

/// All tensions, flags and the wreck loads (Eqs. 4–6, 10), see the module header.
pub fn tensions(p: &Params, barge: &Pose, wreck: &Pose, x_c_m: &[f64; N]) -> Loads {
    let mut out = Loads {
        max_tension_n: f64::NEG_INFINITY,
        ..Loads::default()
    };
    let arm_scale = wreck.pitch_rad.cos();
    let hang = p.static_tension_top_n - p.static_tension_wreck_n;
    let slings = out
        .slings
        .iter_mut()
        .zip(p.barge_x_m.iter().zip(p.wreck_x_m.iter()).zip(x_c_m.iter()));
    for (sl, ((&bx, &wx), &xc)) in slings {
        let dl = elongation(barge, wreck, bx, wx, xc);
        let raw = p.static_tension_wreck_n + p.stiffness_n_m * dl;
        let slack = raw <= 0.0;
        let tw = raw.max(0.0);
        let tt = tw + hang;
        *sl = Sling {
            elongation_m: dl,
            tension_top_n: tt,
            tension_wreck_n: tw,
            slack,
            overload: tt > p.overload_tension_n,
        };
        out.force_n += tw - p.static_tension_wreck_n;
        out.moment_n_m += wx * arm_scale * tw - wx * p.static_tension_wreck_n;
        out.max_tension_n = out.max_tension_n.max(tt);
    }
    out
}

/// Linearised heave and pitch stiffness of the set about the static state with locked SAHCs:
/// (N·k_s [N/m], k_s·Σ w_x² [N·m/rad]).
pub fn linear_stiffness(p: &Params) -> (f64, f64) {
    let sx2: f64 = p.wreck_x_m.iter().map(|x| x * x).sum();
    (N as f64 * p.stiffness_n_m, p.stiffness_n_m * sx2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_state_gives_static_tensions_and_no_load() {
        let p = Params::default();
        let l = tensions(&p, &Pose::default(), &Pose::default(), &[0.0; N]);
        for s in &l.slings {
            assert_eq!(s.tension_top_n, p.static_tension_top_n);
            assert!(!s.slack && !s.overload);
        }
        assert_eq!(l.force_n, 0.0);
        assert_eq!(l.moment_n_m, 0.0);
    }

    #[test]
    fn compensation_cancels_barge_motion() {
        // x_c = −ΔB_z (the SAHC reference) gives zero elongation whatever the barge does.
        let p = Params::default();
        let barge = Pose {
            heave_m: 0.7,
            pitch_rad: -0.02,
        };
        let mut xc = [0.0; N];
        for i in 0..N {
            xc[i] = -point_dz(&barge, p.barge_x_m[i]);
        }
        let l = tensions(&p, &barge, &Pose::default(), &xc);
        assert!(l.force_n.abs() < 1e-6 && l.moment_n_m.abs() < 1e-3);
    }

    #[test]
    fn heave_and_pitch_stiffness_match_closed_form() {
        let p = Params::default();
        let (kz, kt) = linear_stiffness(&p);
        assert!((kz - 1.179e7).abs() < 1e3 && (kt - 7.86e9).abs() < 1e6);
        let h = 1e-4;
        let l = tensions(
            &p,
            &Pose::default(),
            &Pose {
                heave_m: h,
                pitch_rad: 0.0,
            },
            &[0.0; N],
        );
        assert!((l.force_n / -h - kz).abs() < 1e-6 * kz);
        let l = tensions(
            &p,
            &Pose::default(),
            &Pose {
                heave_m: 0.0,
                pitch_rad: h,
            },
            &[0.0; N],
        );
        assert!((l.moment_n_m / -h - kt).abs() < 1e-6 * kt);
        // Barge heave up raises the top: tension up (Eq. 4 sign).
        let l = tensions(
            &p,
            &Pose {
                heave_m: 0.1,
                pitch_rad: 0.0,
            },
            &Pose::default(),
            &[0.0; N],
        );
        assert!(
            (l.slings[0].tension_top_n - p.static_tension_top_n - 0.1 * p.stiffness_n_m).abs()
                < 1e-6
        );
        assert!((l.max_tension_n - l.slings[4].tension_top_n).abs() < 1e-6);
    }

    #[test]
    fn slack_clamps_and_flags() {
        let p = Params::default();
        // Wreck 5 m above its static position: every wreck end goes slack.
        let l = tensions(
            &p,
            &Pose::default(),
            &Pose {
                heave_m: 5.0,
                pitch_rad: 0.0,
            },
            &[0.0; N],
        );
        for s in &l.slings {
            assert!(s.slack && s.tension_wreck_n == 0.0);
            assert!(
                (s.tension_top_n - (p.static_tension_top_n - p.static_tension_wreck_n)).abs()
                    < 1e-6
            );
        }
        assert!((l.force_n + N as f64 * p.static_tension_wreck_n).abs() < 1e-3);
        // Overload flag
        let l = tensions(
            &p,
            &Pose {
                heave_m: 2.0,
                pitch_rad: 0.0,
            },
            &Pose::default(),
            &[0.0; N],
        );
        assert!(l.slings.iter().all(|s| s.overload));
    }

    #[test]
    fn moment_is_derivative_of_spring_energy() {
        // Conservative: M = −∂U/∂θ_w with U = Σ ½ k_s Δl² (no slack).
        let p = Params::default();
        let barge = Pose {
            heave_m: 0.2,
            pitch_rad: 0.01,
        };
        let u = |th: f64| -> f64 {
            let w = Pose {
                heave_m: -0.1,
                pitch_rad: th,
            };
            (0..N)
                .map(|i| {
                    let dl =
                        elongation(&barge, &w, p.barge_x_m[i], p.wreck_x_m[i], 0.05 * i as f64);
                    0.5 * p.stiffness_n_m * dl * dl + p.static_tension_wreck_n * dl
                })
                .sum()
        };
        let th = 0.015;
        let h = 1e-6;
        let m_fd = -(u(th + h) - u(th - h)) / (2.0 * h);
        let mut xc = [0.0; N];
        for (i, x) in xc.iter_mut().enumerate() {
            *x = 0.05 * i as f64;
        }
        let l = tensions(
            &p,
            &barge,
            &Pose {
                heave_m: -0.1,
                pitch_rad: th,
            },
            &xc,
        );
        assert!(
            (l.moment_n_m - m_fd).abs() < 1e-5 * m_fd.abs().max(1e6),
            "{} vs {}",
            l.moment_n_m,
            m_fd
        );
    }
}
