//! The sea fitted to the predictor's own input (`spectrum` = 2): the JONSWAP Hs, Tp, γ whose
//! response through the barge's RAOs and the declared chain best explains the input's
//! periodogram (Whittle likelihood). The barge does not know its sea but knows its own RAOs; a
//! sea that is no JONSWAP (two systems, swell and wind sea) is fitted by the nearest JONSWAP.
//!
//! Periodogram of the whole record (mean removed, a Tukey taper over [`TAPER`] of it), bins
//! ω_k = 2πk/(NΔ) on [`OMEGA_MIN`, `OMEGA_MAX`] within the RAO table:
//! P_a,k = |Σ w_t u_a(t) e^{iω_k tΔ}|² Δ/(π Σw²), a one-sided density per rad/s. Its expectation under the model is
//!
//!   M_a,k = |G_k|² (s · J(ω_k; Tp, γ) |H_a(ω_k)|² + σ_a² Δ/π) + floor_a,
//!
//! J the unnormalised JONSWAP shape (so s = C(γ) Hs²), G the chain's transfer, σ_a the declared
//! noise, floor_a = 1e-6 × the largest P_a,k (clean input). Minimised:
//! Σ_a Σ_k P_a,k / M_a,k + ln M_a,k, over a grid of Tp and γ with s by Newton's method in ln s,
//! then Nelder–Mead on (ln Tp, ln γ, ln s) from the best grid point.

// Indexing here is in bounds by construction: per-bin arrays all of the bin count, channel
// indices below 2, simplex indices below 4.
#![allow(clippy::indexing_slicing)]

use predictor_common::InputChain;
use predictor_wiener::estimate::{windowed_dft, OMEGA_MAX, OMEGA_MIN};
use predictor_wiener::ChainModel;
use seakeeping::rao::RaoTable;
use seakeeping::sea::{jonswap_normalisation, jonswap_shape as shape, SeaState};

/// Bounds of the fitted peak period [s] and peak enhancement.
pub const TP_RANGE: (f64, f64) = (3.0, 25.0);
pub const GAMMA_RANGE: (f64, f64) = (1.0, 10.0);

/// The periodogram and what the model needs at its bins.
struct Bins {
    omega: Vec<f64>,
    /// P_a,k per channel.
    p: [Vec<f64>; 2],
    /// |G_k|² |H_a(ω_k)|² per channel.
    a: [Vec<f64>; 2],
    /// |G_k|² σ_a² Δ/π + floor_a per channel.
    b: [Vec<f64>; 2],
}

impl Bins {
    /// Σ_a Σ_k P/M + ln M for (Tp, γ, s).
    fn objective(&self, tp: f64, gamma: f64, s: f64) -> f64 {
        let wp = 2.0 * std::f64::consts::PI / tp;
        let mut f = 0.0;
        for (k, w) in self.omega.iter().enumerate() {
            let j = shape(w / wp, gamma) / wp;
            for ch in 0..2 {
                let m = s * j * self.a[ch][k] + self.b[ch][k];
                f += self.p[ch][k] / m + m.ln();
            }
        }
        f
    }

    /// The best s for (Tp, γ) (Newton's method in ln s from `s0`) and the objective there.
    fn best_scale(&self, tp: f64, gamma: f64, s0: f64) -> (f64, f64) {
        let wp = 2.0 * std::f64::consts::PI / tp;
        let j: Vec<f64> = self
            .omega
            .iter()
            .map(|w| shape(w / wp, gamma) / wp)
            .collect();
        let mut s = s0;
        for _ in 0..NEWTON_STEPS {
            let (mut d1, mut d2) = (0.0, 0.0);
            for (k, jk) in j.iter().enumerate() {
                for ch in 0..2 {
                    let sa = s * jk * self.a[ch][k];
                    let m = sa + self.b[ch][k];
                    let (r, q) = (sa / m, self.p[ch][k] / m);
                    d1 += r * (1.0 - q);
                    d2 += r * (1.0 - q) - r * r * (1.0 - 2.0 * q);
                }
            }
            let step = if d2 > 0.0 { -d1 / d2 } else { -d1.signum() };
            s *= step.clamp(-1.0, 1.0).exp();
        }
        (s, self.objective(tp, gamma, s))
    }
}

/// Fraction of the record under the cosine taper (Tukey; 1 would be Hann): half, a quarter at
/// each end (chosen on the validation sea Hs 2.5 m / Tp 11 s, README.md).
pub const TAPER: f64 = 0.5;
/// Newton steps on ln s per grid point.
const NEWTON_STEPS: usize = 8;
/// Nelder–Mead iterations at most.
const SIMPLEX_ITER: usize = 300;

/// The JONSWAP sea that best explains `inputs` (oldest first, sampled at `dt_s`, through
/// `chain`) through the barge RAOs `rao`. `None` when the record is shorter than 256 samples or
/// holds no motion.
pub fn fit_sea(
    inputs: &[[f64; 2]],
    dt_s: f64,
    chain: &InputChain,
    rao: &RaoTable,
) -> Option<SeaState> {
    let n = inputs.len();
    if n < 256 {
        return None;
    }
    let pi = std::f64::consts::PI;
    let d_omega = 2.0 * pi / (n as f64 * dt_s);
    let (rao_lo, rao_hi) = rao.omega_range();
    let (lo, hi) = (OMEGA_MIN.max(rao_lo), OMEGA_MAX.min(rao_hi));
    let k0 = (lo / d_omega).ceil().max(1.0) as usize;
    let k1 = (hi / d_omega).floor() as usize;
    if k1 <= k0 {
        return None;
    }
    let mean = [0, 1].map(|a| inputs.iter().map(|s| s[a]).sum::<f64>() / n as f64);
    let edge = 0.5 * TAPER * n as f64;
    let win: Vec<f64> = (0..n)
        .map(|t| {
            let d = (t as f64).min((n - t) as f64);
            if d >= edge {
                1.0
            } else {
                (0.5 * pi * d / edge).sin().powi(2)
            }
        })
        .collect();
    let sw2: f64 = win.iter().map(|w| w * w).sum();
    let omega: Vec<f64> = (k0..=k1).map(|k| k as f64 * d_omega).collect();
    let mut p = [vec![], vec![]];
    for w in &omega {
        let xs = windowed_dft(inputs, &win, mean, *w, dt_s);
        for ch in 0..2 {
            p[ch].push((xs[ch].0.powi(2) + xs[ch].1.powi(2)) * dt_s / (pi * sw2));
        }
    }
    let g = ChainModel::new(chain, dt_s).transfer(&omega, dt_s);
    let g2: Vec<f64> = g.iter().map(|(r, i)| r * r + i * i).collect();
    let h2: [Vec<f64>; 2] = [
        omega.iter().map(|w| rao.heave(*w).norm_sqr()).collect(),
        omega
            .iter()
            .map(|w| rao.pitch_paper(*w).norm_sqr())
            .collect(),
    ];
    let floor = [0, 1].map(|ch| 1e-6 * p[ch].iter().fold(0.0f64, |m, v| m.max(*v)));
    if !(floor[0] > 0.0 && floor[1] > 0.0) {
        return None;
    }
    let bins = Bins {
        a: [0, 1].map(|ch| g2.iter().zip(&h2[ch]).map(|(g, h)| g * h).collect()),
        b: [0, 1].map(|ch| {
            let nd = chain.noise_std[ch].powi(2) * dt_s / pi;
            g2.iter().map(|g| g * nd + floor[ch]).collect()
        }),
        p,
        omega,
    };
    // Starting scale: the heave variance above the noise over the model's at s = 1.
    let s_start = |tp: f64, gamma: f64| {
        let wp = 2.0 * pi / tp;
        let (mut num, mut den) = (0.0, 0.0);
        for (k, w) in bins.omega.iter().enumerate() {
            num += (bins.p[0][k] - bins.b[0][k]).max(0.0);
            den += shape(w / wp, gamma) / wp * bins.a[0][k];
        }
        if den > 0.0 && num > 0.0 {
            num / den
        } else {
            1.0
        }
    };
    // Grid: Tp every 0.5 s, γ 1 … 7.
    let mut best = (f64::INFINITY, 12.0, 3.3, 1.0);
    let mut tp = TP_RANGE.0;
    while tp <= TP_RANGE.1 + 1e-9 {
        for gi in 0..7 {
            let gamma = 1.0 + gi as f64;
            let (s, f) = bins.best_scale(tp, gamma, s_start(tp, gamma));
            if f < best.0 {
                best = (f, tp, gamma, s);
            }
        }
        tp += 0.5;
    }
    if !best.0.is_finite() {
        return None;
    }
    // Nelder–Mead on (ln Tp, ln γ, ln s), the ranges enforced by an infinite objective.
    let eval = |x: &[f64; 3]| {
        let (tp, gamma, s) = (x[0].exp(), x[1].exp(), x[2].exp());
        if !(TP_RANGE.0..=TP_RANGE.1).contains(&tp)
            || !(GAMMA_RANGE.0..=GAMMA_RANGE.1).contains(&gamma)
        {
            return f64::INFINITY;
        }
        let f = bins.objective(tp, gamma, s);
        if f.is_finite() {
            f
        } else {
            f64::INFINITY
        }
    };
    let x0 = [best.1.ln(), best.2.max(1.0 + 1e-9).ln(), best.3.ln()];
    let steps = [0.04, 0.15, 0.1];
    let mut simplex: Vec<([f64; 3], f64)> = (0..4)
        .map(|i| {
            let mut x = x0;
            if i > 0 {
                x[i - 1] += steps[i - 1];
            }
            (x, eval(&x))
        })
        .collect();
    for _ in 0..SIMPLEX_ITER {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if (simplex[3].1 - simplex[0].1).abs() <= 1e-10 * simplex[0].1.abs().max(1.0) {
            break;
        }
        let mut c = [0.0; 3];
        for v in simplex.iter().take(3) {
            for d in 0..3 {
                c[d] += v.0[d] / 3.0;
            }
        }
        let worst = simplex[3];
        let along = |t: f64| -> [f64; 3] { [0, 1, 2].map(|d| c[d] + t * (worst.0[d] - c[d])) };
        let xr = along(-1.0);
        let fr = eval(&xr);
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = eval(&xe);
            simplex[3] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[2].1 {
            simplex[3] = (xr, fr);
        } else {
            let xc = if fr < worst.1 {
                along(-0.5)
            } else {
                along(0.5)
            };
            let fc = eval(&xc);
            if fc < worst.1.min(fr) {
                simplex[3] = (xc, fc);
            } else {
                let b = simplex[0].0;
                for v in simplex.iter_mut().skip(1) {
                    v.0 = [0, 1, 2].map(|d| b[d] + 0.5 * (v.0[d] - b[d]));
                    v.1 = eval(&v.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let x = simplex[0].0;
    let (tp, gamma, s) = (x[0].exp(), x[1].exp(), x[2].exp());
    let hs = (s / jonswap_normalisation(gamma)).sqrt();
    (hs.is_finite() && hs > 0.0).then_some(SeaState {
        hs_m: hs,
        tp_s: tp,
        gamma,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use seakeeping::synth::generate;

    /// On the last 900 s of 1500 s of noisy input through Eq. 21, and of raw noisy input, the
    /// fit recovers the sea: Tp within 4 %, and the fitted response's heave and pitch variances
    /// within 10 % of the clean motion's over the same 900 s under the same taper (what the
    /// periodogram sees, which varies from window to window with the wave groups more than Tp
    /// does).
    #[test]
    fn recovers_the_sea_through_the_noisy_filtered_chain() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let s = generate(&sea, &rao, 21, 1500.0, 0.1);
        let n = 9000;
        let taper: Vec<f64> = (0..n)
            .map(|t| {
                let (d, edge) = ((t as f64).min((n - t) as f64), 0.5 * TAPER * n as f64);
                (0.5 * std::f64::consts::PI * (d / edge).min(1.0))
                    .sin()
                    .powi(2)
            })
            .collect();
        let sw2: f64 = taper.iter().map(|w| w * w).sum();
        let held = [&s.heave_m, &s.pitch_rad].map(|x| {
            let w = &x[6000..];
            let mu = w.iter().sum::<f64>() / w.len() as f64;
            w.iter()
                .zip(&taper)
                .map(|(v, t)| (t * (v - mu)).powi(2))
                .sum::<f64>()
                / sw2
        });
        for eq21 in [true, false] {
            let chain = InputChain {
                noise_std: [0.063, 0.00239],
                eq21,
                omega_n: 0.8,
                target_filtered: false,
            };
            let inputs =
                predictor_wiener::chain::apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 5);
            let fit = fit_sea(&inputs[6000..], 0.1, &chain, &rao).unwrap();
            let rs = predictor_wiener::ResponseSpectrum::new(&fit, &rao);
            let ratio = [rs.cov(0, 0, 0.0) / held[0], rs.cov(1, 1, 0.0) / held[1]];
            assert!(
                (fit.tp_s / 12.0 - 1.0).abs() < 0.04 && ratio.iter().all(|r| (r - 1.0).abs() < 0.1),
                "eq21 {eq21}: {fit:?}, variances {ratio:?} of the window's"
            );
        }
    }

    /// A record without motion has nothing to fit.
    #[test]
    fn a_record_without_motion_has_no_sea() {
        let chain = InputChain::CLEAN;
        assert!(fit_sea(
            &[[0.0; 2]; 2000],
            0.1,
            &chain,
            &RaoTable::embedded_default()
        )
        .is_none());
        assert!(fit_sea(
            &[[0.1, 0.0]; 100],
            0.1,
            &chain,
            &RaoTable::embedded_default()
        )
        .is_none());
    }
}
