//! The noise-aware ceiling: the optimal finite-window linear predictor of the *clean* heave and
//! pitch from a window of the *input chain* ([`Chain`]), from the true covariances.
//!
//! x = (heave, pitch) has the covariances C_ab(τ) = E[a(t+τ) b(t)] of its JONSWAP × RAO
//! response spectrum (`predictor_wiener::ResponseSpectrum`, the same quadrature as the Wiener
//! predictor). The measurement is y = x + n, n white with σ_a per channel per sample; the input is
//! u_t = Σ_j h_j y_{t−j}, h the chain's impulse response ([`Chain::impulse_response`]: the
//! sensor's own low-pass code, so its sample-and-hold timing is included; h = δ without the
//! filter). Then, with g(d) = Σ_j h_j h_{j+d}:
//!
//!   E[u_a(t+m) u_b(t)] = Σ_d g(d) C_ab((m + d)Δ) + σ_a² δ_ab g(m),
//!   E[x_y(t+k) u_a(t−i)] = Σ_j h_j C_ya((k + i + j)Δ),
//!
//! and for the filtered-target chain, whose target is z = h ∗ x (the contract's `target` = 1),
//! E[z_y(t+k) u_a(t−i)] = Σ_d g(d) C_ya((k + i + d)Δ), E[z_y²] = Σ_d g(d) C_yy(dΔ).
//!
//! The regressor is the window of both channels over N samples (30 s); the normal equations
//! are solved by Cholesky once per chain and sea, for every horizon k = 1..50. Clean chain:
//! σ = 0 and h = δ, i.e. `predictor_wiener`'s predictor, with the same relative diagonal
//! loading (1e-6) that keeps the band-limited clean covariance positive definite.
//!
//! The theoretical error std is returned with the weights; the evaluation also scores the
//! weights on the records themselves (the number in the tables).

use crate::data::DT_S;
use crate::eval::TrajectoryPredictor;
use crate::seas::{Chain, SeaSpec};
use anyhow::{Context, Result};
use nalgebra::{DMatrix, DVector};
use predictor_wiener::ResponseSpectrum;
use seakeeping::rao::RaoTable;

/// Window of the ceiling [samples] (30 s).
pub const CEILING_WINDOW: usize = 300;
/// Taps of the filter impulse response (40 s; the Eq. 21 response is below 1e-11 there).
pub const FILTER_TAPS: usize = 400;

/// The ceiling predictor of one chain on one sea: weights for horizons 1..=kmax steps.
#[derive(Debug, Clone)]
pub struct Ceiling {
    pub label: String,
    pub n: usize,
    /// Horizons [steps] of `w` and `error_std`.
    pub ks: Vec<usize>,
    /// `w[j][y][2*i + a]`: weight of channel a at lag i for output y at horizon `ks[j]`.
    pub w: Vec<[Vec<f64>; 2]>,
    /// Theoretical error std at each horizon [m, rad].
    pub error_std: Vec<[f64; 2]>,
    /// Clean signal std [m, rad].
    pub signal_std: [f64; 2],
}

impl Ceiling {
    /// The ceiling for `chain` on the spectrum of `sea`, window `n`, horizons `ks` [steps].
    pub fn new(sea: &SeaSpec, chain: Chain, n: usize, ks: &[usize]) -> Result<Self> {
        let kmax = ks.iter().copied().max().unwrap_or(1);
        let rs = ResponseSpectrum::new(&sea.sea, &RaoTable::embedded_default());
        let h = chain.impulse_response(FILTER_TAPS);
        let p = h.iter().rposition(|v| *v != 0.0).map_or(1, |i| i + 1);
        let h = &h[..p];
        let sigma = chain.noise_std();
        // Clean covariances C_ab(mΔ) for m in −L..=L.
        let l = n + 2 * p + kmax + 2;
        let c: Vec<Vec<Vec<f64>>> = (0..2)
            .map(|a| {
                (0..2)
                    .map(|b| rs.cov_grid(a, b, -(l as f64) * DT_S, DT_S, 2 * l + 1))
                    .collect()
            })
            .collect();
        let cx = |a: usize, b: usize, m: isize| c[a][b][(m + l as isize) as usize];
        let g = |d: isize| -> f64 {
            let d = d.unsigned_abs();
            (0..p.saturating_sub(d)).map(|j| h[j] * h[j + d]).sum()
        };
        let gs: Vec<f64> = (-(p as isize)..=p as isize).map(g).collect();
        let gd = |d: isize| gs[(d + p as isize) as usize];
        // E[u_a(t+m) u_b(t)] for |m| < n.
        let cu = |a: usize, b: usize, m: isize| -> f64 {
            let mut s: f64 = (-(p as isize)..=p as isize)
                .map(|d| gd(d) * cx(a, b, m + d))
                .sum();
            if a == b && m.unsigned_abs() < p {
                s += sigma[a] * sigma[a] * gd(m);
            }
            s
        };
        let mut lag = vec![vec![vec![0.0; 2 * n - 1]; 2]; 2];
        for a in 0..2 {
            for b in 0..2 {
                for (k, v) in lag[a][b].iter_mut().enumerate() {
                    *v = cu(a, b, k as isize - (n as isize - 1));
                }
            }
        }
        let sd_u = [lag[0][0][n - 1].sqrt(), lag[1][1][n - 1].sqrt()];
        // The target: x, or z = h ∗ x for the filtered-target chain.
        let filtered = chain.target_filtered();
        let sd_x = [0, 1].map(|y| {
            if filtered {
                (-(p as isize)..=p as isize)
                    .map(|d| gd(d) * cx(y, y, d))
                    .sum::<f64>()
                    .sqrt()
            } else {
                cx(y, y, 0).sqrt()
            }
        });
        // Scaled normal matrix, index 2 i + a.
        let m = 2 * n;
        let mut gm = DMatrix::<f64>::zeros(m, m);
        for i in 0..n {
            for a in 0..2 {
                for j in 0..n {
                    for b in 0..2 {
                        // E[u_a(t − i) u_b(t − j)] = Cu_ab((j − i)Δ)
                        let k = (j as isize - i as isize + (n as isize - 1)) as usize;
                        gm[(2 * i + a, 2 * j + b)] = lag[a][b][k] / (sd_u[a] * sd_u[b]);
                    }
                }
            }
        }
        let loading = if chain == Chain::Clean {
            predictor_wiener::LOADING
        } else {
            0.0
        };
        for d in 0..m {
            gm[(d, d)] *= 1.0 + loading;
        }
        let chol = gm.cholesky().with_context(|| {
            format!("ceiling normal equations ({}, {})", chain.tag(), sea.label)
        })?;
        let mut w = Vec::with_capacity(ks.len());
        let mut err = Vec::with_capacity(ks.len());
        for &k in ks {
            let mut wk = [vec![0.0; m], vec![0.0; m]];
            let mut ek = [0.0; 2];
            for y in 0..2 {
                let mut r = DVector::<f64>::zeros(m);
                for i in 0..n {
                    for a in 0..2 {
                        let at = (k + i) as isize;
                        let v: f64 = if filtered {
                            (-(p as isize)..=p as isize)
                                .map(|d| gd(d) * cx(y, a, at + d))
                                .sum()
                        } else {
                            (0..p).map(|j| h[j] * cx(y, a, at + j as isize)).sum()
                        };
                        r[2 * i + a] = v / (sd_x[y] * sd_u[a]);
                    }
                }
                let wv = chol.solve(&r);
                ek[y] = sd_x[y]
                    * (1.0 - wv.dot(&r) - loading * wv.norm_squared())
                        .max(0.0)
                        .sqrt();
                for i in 0..n {
                    for a in 0..2 {
                        wk[y][2 * i + a] = wv[2 * i + a] * sd_x[y] / sd_u[a];
                    }
                }
            }
            w.push(wk);
            err.push(ek);
        }
        Ok(Ceiling {
            label: "ceiling".into(),
            n,
            ks: ks.to_vec(),
            w,
            error_std: err,
            signal_std: sd_x,
        })
    }

    /// Prediction at horizon k [steps] (one of `ks`) from a window (oldest first).
    pub fn apply(&self, k: usize, window: &[[f64; 2]]) -> Option<[f64; 2]> {
        let wk = &self.w[self.ks.iter().position(|kk| *kk == k)?];
        let mut out = [0.0; 2];
        for (i, s) in window.iter().rev().take(self.n).enumerate() {
            for y in 0..2 {
                out[y] += wk[y][2 * i] * s[0] + wk[y][2 * i + 1] * s[1];
            }
        }
        Some(out)
    }
}

impl TrajectoryPredictor for Ceiling {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        ks.iter().map(|&k| self.apply(k, x)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::{evaluate, Inputs};

    /// On the clean chain the ceiling is `predictor_wiener`'s predictor (same covariances,
    /// same loading); on a noisy chain (the filtered target too) its theoretical error matches
    /// the error measured on a long record of that chain, and it is worse than clean but better
    /// than the clean-input weights fed the same noisy record.
    #[test]
    fn ceiling_matches_wiener_and_its_own_theory() {
        let sea = crate::seas::validation_sea();
        let n = 100;
        // evaluate() also asks for the rolling horizons 0.5, 2 and 5 s.
        let ks = [5, 20, 30, 50];
        let c = Ceiling::new(&sea, Chain::Clean, n, &ks).unwrap();
        let rs = ResponseSpectrum::new(&sea.sea, &RaoTable::embedded_default());
        let wz = predictor_wiener::wiener_weights(&rs, n, DT_S, 3.0, true).unwrap();
        for y in 0..2 {
            for (a, b) in c.w[2][y].iter().zip(&wz.w[y]) {
                assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-3), "{a} vs {b}");
            }
        }
        for chain in [
            Chain::Noisy,
            Chain::NoisyEq21,
            Chain::NoisyEq21TargetFiltered,
        ] {
            let cn = Ceiling::new(&sea, chain, n, &ks).unwrap();
            let (input, truth) = sea.series(chain);
            let mut clean_w = c.clone();
            clean_w.label = "clean weights".into();
            let mut preds: Vec<Box<dyn TrajectoryPredictor>> =
                vec![Box::new(cn.clone()), Box::new(clean_w)];
            let (tab, _) = evaluate(&mut preds, &input, &truth, Inputs::NoisyFiltered, &[3.0], 3);
            for y in 0..2 {
                let theory = cn.error_std[2][y] / cn.signal_std[y];
                let measured = tab.rows[0].nrmse[0][y];
                assert!(
                    (measured / theory - 1.0).abs() < 0.1,
                    "{}: channel {y}: measured {measured} vs theory {theory}",
                    chain.tag()
                );
                assert!(theory > c.error_std[2][y] / c.signal_std[y]);
                assert!(measured < tab.rows[1].nrmse[0][y]);
            }
        }
    }
}
