//! The motion spectrum estimated from the predictor's own input (a barge does not know its sea):
//! Welch's method on the last minutes of input, corrected for the declared chain.
//!
//! Segments of `SEGMENT` samples, Hann window w, 50 % overlap. Per segment and frequency bin
//! ω_k = 2πk/(LΔ), X_a = Σ_t w_t u_a(t) e^{iω_k tΔ}; the bin's quadrature product (as in
//! [`ResponseSpectrum`], C_ab(τ) = Σ_k Re(P_ab,k e^{−iω_kτ})) is the segment average of
//! 2 X_a conj(X_b) / (L Σw²). The inputs are u = f ∗ (x + n) ([`ChainModel`]), so
//!
//!   P_x,ab = P_u,ab / |G|² − δ_ab σ_a² · 2/L,
//!
//! negative auto-spectra clipped to 0 and the cross-spectrum limited to coherence 1. Above
//! `OMEGA_MAX` (the end of the RAO table: the barge has no motion there) and below `OMEGA_MIN`
//! (no sea has energy there) the estimate is 0. The bin densities are interpolated linearly onto
//! the fine quadrature grid of [`crate::D_OMEGA`] so the covariances are smooth in the lag.

// Indexing here is in bounds by construction: Welch segments and spectral bins indexed below the segment length and bin count computed just before.
#![allow(clippy::indexing_slicing)]

use crate::{ChainModel, ResponseSpectrum, D_OMEGA};
use predictor_common::InputChain;

/// Welch segment length [samples] (204.8 s at 0.1 s).
pub const SEGMENT: usize = 2048;
/// Highest frequency estimated [rad/s].
pub const OMEGA_MAX: f64 = 1.6;
/// Lowest frequency estimated [rad/s].
pub const OMEGA_MIN: f64 = 0.15;

/// Σ_t w_t (u_a(t) − mean_a) e^{iω tΔ} for both channels a of `x` (oldest first, sampled at
/// `dt_s`), window `win` (as long as `x`), as (re, im); e^{iω tΔ} by the rotation recurrence.
/// The one-frequency DFT of the Welch segments here and of the sea fit's periodogram.
pub fn windowed_dft(
    x: &[[f64; 2]],
    win: &[f64],
    mean: [f64; 2],
    omega: f64,
    dt_s: f64,
) -> [(f64, f64); 2] {
    let (ds, dc) = (omega * dt_s).sin_cos();
    let (mut s, mut c) = (0.0f64, 1.0f64);
    let mut xs = [(0.0, 0.0); 2];
    for (u, w) in x.iter().zip(win) {
        for ((acc, u_a), m_a) in xs.iter_mut().zip(u).zip(&mean) {
            let v = w * (u_a - m_a);
            acc.0 += v * c;
            acc.1 += v * s;
        }
        let c2 = c * dc - s * ds;
        s = s * dc + c * ds;
        c = c2;
    }
    xs
}

/// The response spectrum of the clean motion estimated from `inputs` (oldest first, sampled at
/// `dt_s`, through `chain`). `None` when the record holds fewer than one segment.
pub fn estimate_spectrum(
    inputs: &[[f64; 2]],
    dt_s: f64,
    chain: &InputChain,
) -> Option<ResponseSpectrum> {
    estimate_spectrum_segments(inputs, dt_s, chain, SEGMENT, 2)
}

/// [`estimate_spectrum`] with Welch segments of `segment` samples (at most the record), each
/// `1/hop_divisor` of a segment after the last (2: 50 % overlap).
pub fn estimate_spectrum_segments(
    inputs: &[[f64; 2]],
    dt_s: f64,
    chain: &InputChain,
    segment: usize,
    hop_divisor: usize,
) -> Option<ResponseSpectrum> {
    let l = segment.min(inputs.len());
    if l < 256 {
        return None;
    }
    let hop = l / hop_divisor.max(1);
    let n_seg = (inputs.len() - l) / hop + 1;
    let d_omega_bin = 2.0 * std::f64::consts::PI / (l as f64 * dt_s);
    let k_max = ((OMEGA_MAX / d_omega_bin).ceil() as usize).max(2);
    let win: Vec<f64> = (0..l)
        .map(|t| {
            let s = (std::f64::consts::PI * t as f64 / l as f64).sin();
            s * s
        })
        .collect();
    let sw2: f64 = win.iter().map(|w| w * w).sum();
    // Remove the record mean (a sensor offset is no motion).
    let tail = &inputs[inputs.len() - (n_seg - 1) * hop - l..];
    let mean = [0, 1].map(|a| tail.iter().map(|s| s[a]).sum::<f64>() / tail.len() as f64);
    let mut acc = vec![[(0.0, 0.0); 3]; k_max + 1];
    for seg in 0..n_seg {
        let x = &tail[seg * hop..seg * hop + l];
        for (k, a) in acc.iter_mut().enumerate().skip(1) {
            let xs = windowed_dft(x, &win, mean, k as f64 * d_omega_bin, dt_s);
            // X_a conj(X_b) for (0,0), (0,1), (1,1).
            for (q, (i, j)) in [(0, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                let (ar, ai) = xs[i];
                let (br, bi) = xs[j];
                a[q].0 += ar * br + ai * bi;
                a[q].1 += ai * br - ar * bi;
            }
        }
    }
    let cm = ChainModel::new(chain, dt_s);
    let bins: Vec<f64> = (0..=k_max).map(|k| k as f64 * d_omega_bin).collect();
    let g = cm.transfer(&bins, dt_s);
    let scale = 2.0 / (l as f64 * sw2 * n_seg as f64);
    let noise = [0, 1].map(|a| chain.noise_std[a].powi(2) * 2.0 / l as f64);
    // Densities per rad/s at the bins (clean motion).
    let dens: Vec<[(f64, f64); 3]> = (0..=k_max)
        .map(|k| {
            let w = bins[k];
            if k == 0 || !(OMEGA_MIN..=OMEGA_MAX).contains(&w) {
                return [(0.0, 0.0); 3];
            }
            let g2 = (g[k].0 * g[k].0 + g[k].1 * g[k].1).max(1e-12);
            let p = acc[k].map(|(x, y)| (x * scale / g2, y * scale / g2));
            let hh = (p[0].0 - noise[0]).max(0.0);
            let pp = (p[2].0 - noise[1]).max(0.0);
            let (mut cr, mut ci) = p[1];
            let m = (cr * cr + ci * ci).sqrt();
            let lim = (hh * pp).sqrt();
            if m > lim && m > 0.0 {
                cr *= lim / m;
                ci *= lim / m;
            }
            [
                (hh / d_omega_bin, 0.0),
                (cr / d_omega_bin, ci / d_omega_bin),
                (pp / d_omega_bin, 0.0),
            ]
        })
        .collect();
    let n_fine = (OMEGA_MAX / D_OMEGA).ceil() as usize;
    let mut omega = Vec::with_capacity(n_fine);
    let mut prod: [Vec<(f64, f64)>; 3] = [vec![], vec![], vec![]];
    for i in 1..=n_fine {
        let w = i as f64 * D_OMEGA;
        let x = w / d_omega_bin;
        let k = (x.floor() as usize).min(k_max - 1);
        let s = x - k as f64;
        omega.push(w);
        for q in 0..3 {
            let (a, b) = (dens[k][q], dens[k + 1][q]);
            prod[q].push((
                (a.0 + s * (b.0 - a.0)) * D_OMEGA,
                (a.1 + s * (b.1 - a.1)) * D_OMEGA,
            ));
        }
    }
    Some(ResponseSpectrum::from_products(omega, prod))
}

#[cfg(test)]
mod tests {
    use super::*;
    use seakeeping::rao::RaoTable;
    use seakeeping::sea::SeaState;
    use seakeeping::synth::generate;

    /// On noisy, filtered input, the estimate recovers the clean motion's variances and its
    /// heave-pitch covariance within 10 %.
    #[test]
    fn recovers_the_clean_motion_variance_through_the_chain() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let s = generate(&sea, &rao, 11, 900.0, 0.1);
        let truth = ResponseSpectrum::new(&sea, &rao);
        let chain = InputChain {
            noise_std: [0.063, 0.00239],
            eq21: true,
            omega_n: 0.8,
            target_filtered: false,
        };
        let inputs = crate::chain::apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 5);
        let est = estimate_spectrum(&inputs, 0.1, &chain).unwrap();
        for (a, b) in [(0, 0), (1, 1), (0, 1)] {
            let (e, t) = (est.cov(a, b, 0.0), truth.cov(a, b, 0.0));
            let scale = (truth.cov(a, a, 0.0) * truth.cov(b, b, 0.0)).sqrt();
            assert!(
                (e - t).abs() < 0.1 * scale,
                "{a}{b}: estimate {e} vs true {t}"
            );
        }
    }
}
