//! The paper's measurement filter, Eq. 21: H(s) = ωn² / (s² + 2ωn s + ωn²) = ωn²/(s + ωn)²,
//! ωn = 0.8 rad/s (Sect. 4.3), discretised EXACTLY for a sampled-and-held input (zero-order-hold
//! equivalent), not by forward Euler.
//!
//! Companion form x = [y, ẏ]: ẋ = A x + B u, A = [[0, 1], [−ωn², −2ωn]], B = [0, ωn²]ᵀ.
//! The eigenvalue −ωn is double (critical damping), so with a = ωn τ
//!
//! e^{Aτ} = e^{−a} [[1 + a, τ], [−ωn² τ, 1 − a]],
//! Γ(τ) = ∫₀^τ e^{As} B ds = [1 − e^{−a}(1 + a),  ωn² τ e^{−a}]ᵀ,
//!
//! x(t_k + τ) = e^{Aτ} x(t_k) + Γ(τ) u_k for 0 ≤ τ ≤ T. With τ = T this is the sample-to-sample
//! update; with 0 < τ < T it is the exact continuous response between samples (used for the
//! FMU's outputs at communication points between samples). DC gain: (I − e^{AT})⁻¹Γ(T) = [1, 0].
//! Phase −2·atan(ω/ωn); phase delay 2·atan(ω/ωn)/ω (1.98 / 2.21 / 2.32 s at Tp 8 / 12 / 16 s),
//! tending to 2/ωn = 2.5 s as ω → 0; the hold adds about T/2.

use serde::{Deserialize, Serialize};

/// (e^{Aτ}, Γ(τ)) of Eq. 21 for cut-off `omega_n` [rad/s] and interval `tau` [s].
pub fn transition(omega_n: f64, tau: f64) -> ([[f64; 2]; 2], [f64; 2]) {
    let a = omega_n * tau;
    let e = (-a).exp();
    let phi = [
        [e * (1.0 + a), e * tau],
        [-e * omega_n * omega_n * tau, e * (1.0 - a)],
    ];
    let gamma = [1.0 - e * (1.0 + a), omega_n * omega_n * tau * e];
    (phi, gamma)
}

/// State [y, ẏ] of the Eq. 21 filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct LowPass {
    pub x: [f64; 2],
}

impl LowPass {
    /// Steady state at a constant input `u`.
    pub fn steady(u: f64) -> Self {
        LowPass { x: [u, 0.0] }
    }
    /// The state after holding `u` for `tau` seconds.
    pub fn advanced(&self, omega_n: f64, u: f64, tau: f64) -> Self {
        let (p, g) = transition(omega_n, tau);
        LowPass {
            x: [
                p[0][0] * self.x[0] + p[0][1] * self.x[1] + g[0] * u,
                p[1][0] * self.x[0] + p[1][1] * self.x[1] + g[1] * u,
            ],
        }
    }
    /// Filter output y.
    pub fn output(&self) -> f64 {
        self.x[0]
    }
}

/// Closed-form phase delay of Eq. 21 at ω [s]: 2·atan(ω/ωn)/ω (2/ωn at ω = 0).
pub fn phase_delay(omega: f64, omega_n: f64) -> f64 {
    if omega.abs() < 1e-12 {
        2.0 / omega_n
    } else {
        2.0 * (omega / omega_n).atan() / omega
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// e^{M} by scaling and squaring with a 20-term Taylor series (independent of the closed form).
    fn expm2(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        let mul = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
            let mut c = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
                }
            }
            c
        };
        let s = 10;
        let f = 0.5f64.powi(s);
        let ms = [[m[0][0] * f, m[0][1] * f], [m[1][0] * f, m[1][1] * f]];
        let mut r = [[1.0, 0.0], [0.0, 1.0]];
        let mut term = r;
        for k in 1..20 {
            term = mul(term, ms);
            term = [
                [term[0][0] / k as f64, term[0][1] / k as f64],
                [term[1][0] / k as f64, term[1][1] / k as f64],
            ];
            for i in 0..2 {
                for j in 0..2 {
                    r[i][j] += term[i][j];
                }
            }
        }
        for _ in 0..s {
            r = mul(r, r);
        }
        r
    }

    #[test]
    fn transition_matches_matrix_exponential() {
        for (wn, t) in [(0.8, 0.1), (0.8, 0.037), (2.0, 0.5), (0.3, 1.0)] {
            let (p, g) = transition(wn, t);
            let a = [[0.0, 1.0], [-wn * wn, -2.0 * wn]];
            let e = expm2([[a[0][0] * t, a[0][1] * t], [a[1][0] * t, a[1][1] * t]]);
            // augmented matrix [[A, B], [0, 0]] gives Γ in its last column (Van Loan)
            for i in 0..2 {
                for j in 0..2 {
                    assert!(
                        (p[i][j] - e[i][j]).abs() < 1e-12,
                        "{wn} {t}: {p:?} vs {e:?}"
                    );
                }
            }
            // Γ = A⁻¹(e^{AT} − I)B
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            let inv = [
                [a[1][1] / det, -a[0][1] / det],
                [-a[1][0] / det, a[0][0] / det],
            ];
            let m = [[e[0][0] - 1.0, e[0][1]], [e[1][0], e[1][1] - 1.0]];
            let bm = [m[0][1] * wn * wn, m[1][1] * wn * wn];
            let g2 = [
                inv[0][0] * bm[0] + inv[0][1] * bm[1],
                inv[1][0] * bm[0] + inv[1][1] * bm[1],
            ];
            assert!(
                (g[0] - g2[0]).abs() < 1e-12 && (g[1] - g2[1]).abs() < 1e-12,
                "{g:?} {g2:?}"
            );
        }
    }

    #[test]
    fn step_response_is_exact_at_samples_and_dc_gain_is_one() {
        let wn = 0.8;
        let mut f = LowPass::default();
        for k in 1..=400 {
            f = f.advanced(wn, 1.0, 0.1);
            let t = k as f64 * 0.1;
            let exact = 1.0 - (-wn * t).exp() * (1.0 + wn * t);
            assert!((f.output() - exact).abs() < 1e-12, "t {t}");
        }
        assert!((f.output() - 1.0).abs() < 1e-12 && f.x[1].abs() < 1e-12);
        // steady state is a fixed point
        let s = LowPass::steady(0.7).advanced(wn, 0.7, 0.1);
        assert!((s.output() - 0.7).abs() < 1e-15 && s.x[1].abs() < 1e-15);
    }

    #[test]
    fn fractional_steps_compose() {
        // advancing 0.03 + 0.07 with the same held input equals one 0.1 step
        let f = LowPass { x: [0.2, -0.1] };
        let a = f.advanced(0.8, 0.5, 0.03).advanced(0.8, 0.5, 0.07);
        let b = f.advanced(0.8, 0.5, 0.1);
        assert!((a.x[0] - b.x[0]).abs() < 1e-15 && (a.x[1] - b.x[1]).abs() < 1e-15);
    }

    #[test]
    fn phase_delay_values_of_the_notes() {
        let d: Vec<f64> = [8.0, 12.0, 16.0]
            .iter()
            .map(|tp| phase_delay(2.0 * std::f64::consts::PI / tp, 0.8))
            .collect();
        assert!(
            (d[0] - 1.98).abs() < 0.005
                && (d[1] - 2.21).abs() < 0.005
                && (d[2] - 2.32).abs() < 0.005,
            "{d:?}"
        );
        assert_eq!(phase_delay(0.0, 0.8), 2.5);
    }
}
