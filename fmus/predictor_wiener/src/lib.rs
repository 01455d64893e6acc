//! `predictor_wiener`: the optimal finite-window linear predictor of barge heave and pitch for a
//! linear Gaussian sea with a known spectrum (the accuracy ceiling of any linear predictor that
//! sees the same window).
//!
//! Response spectra and cross-spectra from the JONSWAP wave spectrum S(ω) (`seakeeping::sea`)
//! and the barge RAOs H_a(ω) (`seakeeping::rao`, heave and pitch in the paper's convention):
//!
//!   C_ab(τ) = E[a(t+τ) b(t)] = ∫₀^ω_max S(ω) Re(H_a(ω) H_b*(ω) e^{−iωτ}) dω,
//!
//! (the synthesis convention of `seakeeping::synth`, z = Re Σ H A e^{−iωt}), trapezoid rule on
//! 0.0005 rad/s up to the end of the RAO table (1.571 rad/s; above it the RAOs are 0).
//!
//! Heave and pitch are predicted **jointly**: the regressor is the window of both channels,
//! u = [h(t), p(t), h(t−Δ), p(t−Δ), …] over N = round(window/Δ) samples (Δ = sample_period).
//! Each output y(t + horizon) is ŷ = wᵀu with the normal equations (block-Toeplitz)
//!
//!   (C_uu + λ diag(C_uu)) w = c_uy,   C_uu[(a,i),(b,j)] = C_ab((j−i)Δ),  c_uy[(a,i)] = C_ya(horizon + iΔ),
//!
//! solved by Cholesky. λ = 1e-6 (diagonal loading: white measurement noise at 0.1 % of the signal
//! std) keeps the system positive definite: the response spectrum is band-limited, so the exact
//! covariance matrix is numerically singular for windows of more than a few seconds.
//! The channels are scaled to unit variance before the solve (conditioning only).
//!
//! The theoretical error variance C_yy(0) − wᵀc_uy is available ([`WienerWeights::error_std`]).
//!
//! **Noise-aware** ([`wiener_weights_chain`], what the FMU uses): the inputs are u = f ∗ (x + n)
//! as the contract declares them (`noise_heave`, `noise_pitch`, `input_filter`, `omega_n`;
//! [`chain::ChainModel`]: f the Eq. 21 taps in the sensor's timing, or δ), the target is the
//! clean motion. The input covariances get |G(ω)|² on the spectrum plus the filtered noise
//! δ_ab σ_a² Σ_j f_j f_{j+|m|}; the target–input covariances get conj(G(ω)), G = Σ_j f_j e^{iωjΔ}.
//! On clean input this is the predictor above. With the paper's noise and Eq. 21 at 3 s it
//! reaches nRMSE 0.20 / 0.13 (heave / pitch) on the test sea, where the clean-input weights give
//! more than the signal's own STD.
//!
//! **Spectrum** (`spectrum`): 0 = JONSWAP(`hs`, `tp`, `gamma`) × the RAOs; 1 = estimated from the
//! input itself ([`estimate`]: Welch over the last `estimate_length`, the chain divided out),
//! refitted every `refit_period`; the FMU is not `ready` before `estimate_length` of input.
//! Measured within 1.04–1.11× of the true-spectrum optimum on noisy chains (`fmus/EVALUATION.md`).
//!
//! **Shaping** (`notch_omega` > 0, `notch_q`): a causal notch on the prediction
//! (`predictor_common::shaping`), for the salvage loop (`fmus/PREDICTORS.md`).

#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

use fmi2_export::table::Var;
use fmi2_export::{InstantiateContext, ModelError};
use nalgebra::{DMatrix, DVector};
use predictor_common::shaping::{notch_parameters, Notch};
use predictor_common::{
    assumed_sea_parameters, numbered, parameter, Config, InputChain, Predictor, PredictorFmu,
};
use seakeeping::rao::RaoTable;
use seakeeping::sea::{Jonswap, SeaState};

pub mod chain;
pub mod estimate;
pub use chain::ChainModel;
use serde::{Deserialize, Serialize};

/// Frequency step of the covariance quadrature [rad/s].
pub const D_OMEGA: f64 = 0.0005;
/// Diagonal loading of the normal equations (relative).
pub const LOADING: f64 = 1e-6;

/// Spectral products S·H_a·H_b* on the quadrature grid, for heave (0) and pitch (1).
#[derive(Debug, Clone)]
pub struct ResponseSpectrum {
    omega: Vec<f64>,
    /// Trapezoid weight × S(ω) × H_a H_b* for (a, b) in [(0,0), (0,1), (1,1)], as (re, im).
    prod: [Vec<(f64, f64)>; 3],
}

// Channel indices a, b < 2 into the three spectral products and frequency bins k below the
// grid length: in bounds by construction.
#[allow(clippy::indexing_slicing)]
impl ResponseSpectrum {
    /// The response spectra of `sea` through `rao`.
    pub fn new(sea: &SeaState, rao: &RaoTable) -> Self {
        let spec = Jonswap::new(sea);
        let (_, w_hi) = rao.omega_range();
        let n = (w_hi / D_OMEGA).ceil() as usize;
        let mut omega = Vec::with_capacity(n);
        let mut prod: [Vec<(f64, f64)>; 3] = [vec![], vec![], vec![]];
        for k in 1..=n {
            let w = (k as f64 * D_OMEGA).min(w_hi);
            let tw = if k == n { 0.5 * D_OMEGA } else { D_OMEGA };
            let s = spec.density(w) * tw;
            let h = [rao.heave(w), rao.pitch_paper(w)];
            omega.push(w);
            for (q, (a, b)) in [(0, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                let c = h[a] * h[b].conj() * s;
                prod[q].push((c.re, c.im));
            }
        }
        ResponseSpectrum { omega, prod }
    }

    /// C_ab(τ) = E[a(t+τ) b(t)] for channels a, b ∈ {0 heave, 1 pitch}.
    pub fn cov(&self, a: usize, b: usize, tau: f64) -> f64 {
        // C_ba(τ) = E[b(t+τ) a(t)] = C_ab(−τ).
        let (q, tau) = match (a, b) {
            (0, 0) => (0, tau),
            (1, 1) => (2, tau),
            (0, 1) => (1, tau),
            _ => (1, -tau),
        };
        // Re((x + iy) e^{−iωτ}) = x cos ωτ + y sin ωτ.
        self.omega
            .iter()
            .zip(&self.prod[q])
            .map(|(w, (x, y))| x * (w * tau).cos() + y * (w * tau).sin())
            .sum()
    }

    /// A response spectrum given directly (e.g. estimated from data): frequencies [rad/s]
    /// and, per frequency, the quadrature weight × S_hh, S_hp (complex, as (re, im)) and S_pp,
    /// in the convention C_ab(τ) = Σ Re(S_ab e^{−iωτ}).
    pub fn from_products(omega: Vec<f64>, prod: [Vec<(f64, f64)>; 3]) -> Self {
        ResponseSpectrum { omega, prod }
    }

    /// The quadrature frequencies [rad/s].
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Quadrature weight × S_ab at frequency index `k`, as (re, im), for a, b ∈ {0, 1}.
    pub fn product(&self, a: usize, b: usize, k: usize) -> (f64, f64) {
        let (q, conj) = match (a, b) {
            (0, 0) => (0, false),
            (1, 1) => (2, false),
            (0, 1) => (1, false),
            _ => (1, true),
        };
        let (x, y) = self.prod[q].get(k).copied().unwrap_or((0.0, 0.0));
        if conj {
            (x, -y)
        } else {
            (x, y)
        }
    }

    /// As [`Self::cov_grid`], with the products multiplied by the complex `weight` per
    /// frequency, as (re, im): Σ Re(S_ab·W e^{−iωτ}) (W = |G|² for two filtered channels,
    /// conj(G) for a clean target against a filtered input).
    pub fn cov_grid_weighted(
        &self,
        a: usize,
        b: usize,
        tau0: f64,
        dt: f64,
        count: usize,
        weight: &[(f64, f64)],
    ) -> Vec<f64> {
        let mut out = vec![0.0; count];
        for (k, (w, g)) in self.omega.iter().zip(weight).enumerate() {
            let (x0, y0) = self.product(a, b, k);
            let (x, y) = (x0 * g.0 - y0 * g.1, x0 * g.1 + y0 * g.0);
            let (mut s, mut c) = (w * tau0).sin_cos();
            let (ds, dc) = (w * dt).sin_cos();
            for o in out.iter_mut() {
                *o += x * c + y * s;
                let c2 = c * dc - s * ds;
                s = s * dc + c * ds;
                c = c2;
            }
        }
        out
    }

    /// `[C_ab(tau0 + k·dt) for k in 0..count]`, by rotating e^{−iω(τ0 + kΔ)} per frequency
    /// (same sum as [`Self::cov`], O(count) multiplications per frequency instead of sin/cos).
    pub fn cov_grid(&self, a: usize, b: usize, tau0: f64, dt: f64, count: usize) -> Vec<f64> {
        let mut out = vec![0.0; count];
        let (q, sign) = match (a, b) {
            (0, 0) => (0, 1.0),
            (1, 1) => (2, 1.0),
            (0, 1) => (1, 1.0),
            _ => (1, -1.0),
        };
        for (w, (x, y)) in self.omega.iter().zip(&self.prod[q]) {
            // Phase φ_k = sign·ω(τ0 + kΔ); Re((x+iy)e^{−iφ}) = x cos φ + y sin φ.
            let (mut s, mut c) = (sign * w * tau0).sin_cos();
            let (ds, dc) = (sign * w * dt).sin_cos();
            for o in out.iter_mut() {
                *o += x * c + y * s;
                let c2 = c * dc - s * ds;
                s = s * dc + c * ds;
                c = c2;
            }
        }
        out
    }
}

/// Predictor weights for one horizon, on the unscaled channels.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct WienerWeights {
    /// Samples per channel in the window.
    pub n: usize,
    /// `w[y][2*i + a]`: weight of channel a at lag i (i = 0 newest) for output y.
    pub w: [Vec<f64>; 2],
    /// Theoretical prediction error std of each output [m], [rad].
    pub error_std: [f64; 2],
    /// Signal std of each channel [m], [rad].
    pub signal_std: [f64; 2],
}

/// Solve the normal equations for a window of `n` samples at `dt_s`, predicting `horizon_s`
/// ahead, on clean inputs. `joint = false` uses each channel's own history only.
pub fn wiener_weights(
    rs: &ResponseSpectrum,
    n: usize,
    dt_s: f64,
    horizon_s: f64,
    joint: bool,
) -> Option<WienerWeights> {
    wiener_weights_chain(rs, &InputChain::CLEAN, n, dt_s, horizon_s, joint)
}

/// The noise-aware predictor: as [`wiener_weights`], for inputs that passed `chain`
/// (measurement noise, and the Eq. 21 low-pass when `chain.eq21`), predicting the clean motion
/// (or, with `chain.target_filtered`, the clean motion through the filter, f ∗ x).
/// With u_a = f ∗ (x_a + n_a) (f the filter's taps, [`chain::ChainModel`]):
///
///   C_{u_a u_b}(m) = Σ Re(S_ab |G|² e^{−iωmΔ}) + δ_ab σ_a² Σ_j f_j f_{j+|m|},
///   E[x_y(t+h) u_a(t)] = Σ Re(S_ya conj(G) e^{−iωh}),   G(ω) = Σ_j f_j e^{iωjΔ},
///   E[(f ∗ x_y)(t+h) u_a(t)] = Σ Re(S_ya |G|² e^{−iωh}).
// The normal equations are sized 2n from the window length n set just above; every index is
// below 2n or the filter-tap count.
#[allow(clippy::indexing_slicing)]
pub fn wiener_weights_chain(
    rs: &ResponseSpectrum,
    chain: &InputChain,
    n: usize,
    dt_s: f64,
    horizon_s: f64,
    joint: bool,
) -> Option<WienerWeights> {
    let n = n.max(1);
    let cm = ChainModel::new(chain, dt_s);
    let g = cm.transfer(rs.omega(), dt_s);
    let g2: Vec<(f64, f64)> = g.iter().map(|(x, y)| (x * x + y * y, 0.0)).collect();
    let g_conj: Vec<(f64, f64)> = g.iter().map(|(x, y)| (*x, -*y)).collect();
    // The target: x itself, or f ∗ x (`target` = 1), whose cross-covariance with u carries
    // G·conj(G) = |G|² instead of conj(G).
    let target_weight = if chain.predicts_filtered() {
        &g2
    } else {
        &g_conj
    };
    let sd = if chain.predicts_filtered() {
        [0, 1].map(|a| {
            rs.cov_grid_weighted(a, a, 0.0, dt_s, 1, &g2)
                .first()
                .copied()
                .unwrap_or(0.0)
                .sqrt()
        })
    } else {
        [rs.cov(0, 0, 0.0).sqrt(), rs.cov(1, 1, 0.0).sqrt()]
    };
    // Input covariances at lags k·dt, k = −(n−1)..(n−1), unscaled first.
    let mut lag = [
        [vec![0.0; 2 * n - 1], vec![0.0; 2 * n - 1]],
        [vec![0.0; 2 * n - 1], vec![0.0; 2 * n - 1]],
    ];
    for a in 0..2 {
        for b in 0..2 {
            let c = rs.cov_grid_weighted(a, b, -((n - 1) as f64) * dt_s, dt_s, 2 * n - 1, &g2);
            for (k, v) in c.into_iter().enumerate() {
                let m = (k as isize - (n as isize - 1)).unsigned_abs();
                let noise = if a == b {
                    chain.noise_std[a].powi(2) * cm.noise_autocov(m)
                } else {
                    0.0
                };
                lag[a][b][k] = v + noise;
            }
        }
    }
    let sd_in = [lag[0][0][n - 1].sqrt(), lag[1][1][n - 1].sqrt()];
    if !(sd_in[0] > 0.0 && sd_in[1] > 0.0 && sd[0] > 0.0 && sd[1] > 0.0) {
        return None;
    }
    for a in 0..2 {
        for b in 0..2 {
            for v in lag[a][b].iter_mut() {
                *v /= sd_in[a] * sd_in[b];
            }
        }
    }
    let mut out_w = [vec![0.0; 2 * n], vec![0.0; 2 * n]];
    let mut err = [0.0; 2];
    let mut joint_factor = None;
    for y in 0..2 {
        let used: Vec<usize> = if joint { vec![0, 1] } else { vec![y] };
        let m = used.len() * n;
        let idx = |ai: usize, i: usize| i * used.len() + ai;
        let mut r = DVector::<f64>::zeros(m);
        for (ai, &a) in used.iter().enumerate() {
            // E[y(t+h) u_a(t − iΔ)] = C_yu_a(h + iΔ).
            let c = rs.cov_grid_weighted(y, a, horizon_s, dt_s, n, target_weight);
            for (i, v) in c.into_iter().enumerate() {
                r[idx(ai, i)] = v / (sd[y] * sd_in[a]);
            }
        }
        if !joint || joint_factor.is_none() {
            let mut gm = DMatrix::<f64>::zeros(m, m);
            for (ai, &a) in used.iter().enumerate() {
                for i in 0..n {
                    for (bi, &b) in used.iter().enumerate() {
                        for j in 0..n {
                            // E[a(t − iΔ) b(t − jΔ)] = C_ab((j − i)Δ).
                            let k = (j as isize - i as isize + (n as isize - 1)) as usize;
                            gm[(idx(ai, i), idx(bi, j))] = lag[a][b][k];
                        }
                    }
                }
            }
            for d in 0..m {
                gm[(d, d)] *= 1.0 + LOADING;
            }
            joint_factor = Some(gm.cholesky()?);
        }
        let wv = joint_factor.as_ref()?.solve(&r);
        // E[(y − wᵀu)²] on the unloaded covariances: 1 − wᵀr − λ·Σw² (the scaled diagonal is 1).
        err[y] = sd[y]
            * (1.0 - wv.dot(&r) - LOADING * wv.norm_squared())
                .max(0.0)
                .sqrt();
        for (ai, &a) in used.iter().enumerate() {
            for i in 0..n {
                out_w[y][2 * i + a] = wv[idx(ai, i)] * sd[y] / sd_in[a];
            }
        }
    }
    Some(WienerWeights {
        n,
        w: out_w,
        error_std: err,
        signal_std: sd,
    })
}

// `w` holds 2n weights per output and `take(n)` keeps i below n.
#[allow(clippy::indexing_slicing)]
impl WienerWeights {
    /// Apply to a window (oldest first; only the newest `n` samples are used).
    pub fn apply(&self, window: &[[f64; 2]]) -> [f64; 2] {
        let mut out = [0.0; 2];
        for (i, s) in window.iter().rev().take(self.n).enumerate() {
            for y in 0..2 {
                out[y] += self.w[y][2 * i] * s[0] + self.w[y][2 * i + 1] * s[1];
            }
        }
        out
    }
}

/// Where the predictor's motion spectrum comes from (parameter `spectrum`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum SpectrumSource {
    /// JONSWAP(`hs`, `tp`, `gamma`) × the barge RAOs, fixed at initialization.
    #[default]
    Preset,
    /// Estimated from the predictor's own input ([`estimate::estimate_spectrum`]) over the last
    /// `estimate_length`, refitted every `refit_period`.
    Estimated,
}

impl SpectrumSource {
    /// The source the parameter `spectrum` selects (its range 0..=1 is declared; here: that it
    /// is one of the two).
    pub fn from_parameter(spectrum: f64) -> Result<Self, ModelError> {
        match spectrum {
            0.0 => Ok(SpectrumSource::Preset),
            1.0 => Ok(SpectrumSource::Estimated),
            x => Err(ModelError::Error(format!(
                "spectrum: expected 0 (JONSWAP preset) or 1 (estimated from the input), found {x}"
            ))),
        }
    }
}

/// The parameters choosing the motion spectrum of the predictors that model it (`spectrum`,
/// `estimate_length`, `refit_period`), in this order, read into the fields `spectrum`,
/// `estimate_length_s` and `refit_period_s` point at.
pub fn spectrum_parameters<S>(
    spectrum: fn(&mut S) -> &mut f64,
    estimate_length_s: fn(&mut S) -> &mut f64,
    refit_period_s: fn(&mut S) -> &mut f64,
) -> [Var<S>; 3] {
    [
        parameter("spectrum")
            .start(0.0)
            .range(0.0, 1.0)
            .bind_f64(spectrum)
            .describe("0: JONSWAP(hs, tp, gamma) x RAOs; 1: estimated from the input (Welch over estimate_length, refitted every refit_period; not ready before)"),
        parameter("estimate_length")
            .unit("s")
            .start(DEFAULT_ESTIMATE_LENGTH_S)
            .range(60.0, 3600.0)
            .bind_f64(estimate_length_s)
            .describe("Input length the estimated spectrum uses (spectrum = 1)"),
        parameter("refit_period")
            .unit("s")
            .start(DEFAULT_REFIT_PERIOD_S)
            .range(1.0, 3600.0)
            .bind_f64(refit_period_s)
            .describe("Interval between refits of the estimated spectrum (spectrum = 1)"),
    ]
}

/// Values of the Wiener predictor's own parameters ([`Wiener::extra_parameters`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Parameters {
    /// Assumed JONSWAP sea: `hs` [m], `tp` [s], `gamma`.
    pub hs_m: f64,
    pub tp_s: f64,
    pub gamma: f64,
    /// `window` [s].
    pub window_s: f64,
    /// `spectrum`: 0 preset, 1 estimated ([`SpectrumSource::from_parameter`]).
    pub spectrum: f64,
    /// `estimate_length` [s].
    pub estimate_length_s: f64,
    /// `refit_period` [s].
    pub refit_period_s: f64,
    /// `notch_omega` [rad/s] (0 = off) and `notch_q`.
    pub notch_omega: f64,
    pub notch_q: f64,
}

/// The FMU's predictor: weights computed at `exit_initialization` from the parameters (preset
/// spectrum), or from the input itself once `estimate_length` of it is held (estimated).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Wiener {
    pub weights: Option<WienerWeights>,
    n: usize,
    source: SpectrumSource,
    chain: InputChain,
    dt_s: f64,
    horizon_s: f64,
    /// Samples used by the spectrum estimate.
    est_len: usize,
    /// Samples between refits.
    refit_every: usize,
    /// Samples since the last fit.
    since_fit: usize,
    /// Loop-aware shaping of the output (`notch_omega` > 0).
    notch: Option<Notch>,
}

/// Default window [s].
pub const DEFAULT_WINDOW_S: f64 = 30.0;
/// Default length of input the spectrum is estimated from [s] (15 min).
pub const DEFAULT_ESTIMATE_LENGTH_S: f64 = 900.0;
/// Default interval between refits of the estimated spectrum [s].
pub const DEFAULT_REFIT_PERIOD_S: f64 = 120.0;

impl Wiener {
    fn fit(&mut self, rs: &ResponseSpectrum) -> Result<(), ModelError> {
        let w = wiener_weights_chain(rs, &self.chain, self.n, self.dt_s, self.horizon_s, true)
            .ok_or_else(|| {
                ModelError::Error(format!(
                    "predictor_wiener: normal equations not positive definite ({} input, window {} samples)",
                    self.chain.tag(),
                    self.n
                ))
            })?;
        self.weights = Some(w);
        self.since_fit = 0;
        Ok(())
    }
}

impl Predictor for Wiener {
    const MODEL_IDENTIFIER: &'static str = "predictor_wiener";
    const DESCRIPTION: &'static str =
        "Barge heave/pitch predictor: optimal finite-window linear (Wiener) predictor for the declared input chain (noise, Eq. 21), spectrum from JONSWAP x RAOs or estimated from the input";

    type Extra = Parameters;

    fn extra_parameters() -> Vec<Var<Parameters>> {
        let window = parameter::<Parameters>("window")
            .unit("s")
            .start(DEFAULT_WINDOW_S)
            .range(0.1, 120.0)
            .bind_f64(|p| &mut p.window_s)
            .describe("Length of the history window the predictor uses");
        numbered(
            assumed_sea_parameters::<Parameters>(
                |p| &mut p.hs_m,
                |p| &mut p.tp_s,
                |p| &mut p.gamma,
            )
            .into_iter()
            .chain([window])
            .chain(spectrum_parameters::<Parameters>(
                |p| &mut p.spectrum,
                |p| &mut p.estimate_length_s,
                |p| &mut p.refit_period_s,
            ))
            .chain(notch_parameters::<Parameters>(
                |p| &mut p.notch_omega,
                |p| &mut p.notch_q,
            )),
        )
    }

    fn load(_ctx: &InstantiateContext) -> Result<Self, ModelError> {
        Ok(Wiener::default())
    }

    fn configure(&mut self, cfg: &Config<Parameters>) -> Result<(), ModelError> {
        let p = &cfg.extra;
        let window_s = p.window_s;
        let n = ((window_s / cfg.sample_period_s).round() as usize).max(1);
        if n > 2000 {
            return Err(ModelError::Error(format!(
                "window: at most 2000 samples (window/sample_period), found {window_s} s / {} s = {n}",
                cfg.sample_period_s
            )));
        }
        self.source = SpectrumSource::from_parameter(p.spectrum)?;
        self.n = n;
        self.chain = cfg.chain;
        self.dt_s = cfg.sample_period_s;
        self.horizon_s = cfg.horizon_s;
        self.est_len = ((p.estimate_length_s / cfg.sample_period_s).round() as usize).max(n);
        self.refit_every = ((p.refit_period_s / cfg.sample_period_s).round() as usize).max(1);
        self.weights = None;
        self.notch = Notch::new(p.notch_omega, p.notch_q, cfg.sample_period_s);
        match self.source {
            SpectrumSource::Preset => {
                let rs = ResponseSpectrum::new(
                    &SeaState {
                        hs_m: p.hs_m,
                        tp_s: p.tp_s,
                        gamma: p.gamma,
                    },
                    &RaoTable::embedded_default(),
                );
                self.fit(&rs)
            }
            SpectrumSource::Estimated => Ok(()),
        }
    }

    fn history_len(&self) -> usize {
        match self.source {
            SpectrumSource::Preset => self.n.max(1),
            SpectrumSource::Estimated => self.est_len.max(self.n).max(1),
        }
    }

    fn on_sample(&mut self, _sample: [f64; 2]) {
        self.since_fit = self.since_fit.saturating_add(1);
    }

    fn predict(&mut self, window: &[[f64; 2]], _horizon_s: f64) -> Result<[f64; 2], ModelError> {
        if self.source == SpectrumSource::Estimated
            && (self.weights.is_none() || self.since_fit >= self.refit_every)
        {
            let rs =
                estimate::estimate_spectrum(window, self.dt_s, &self.chain).ok_or_else(|| {
                    ModelError::Error(format!(
                        "predictor_wiener: spectrum estimate needs at least 256 samples, has {}",
                        window.len()
                    ))
                })?;
            self.fit(&rs)?;
        }
        let w = self
            .weights
            .as_ref()
            .ok_or_else(|| ModelError::Error("predictor_wiener: not configured".into()))?;
        let y = w.apply(window);
        Ok(match self.notch.as_mut() {
            Some(n) => n.apply(y),
            None => y,
        })
    }
}

/// The FMU model type.
pub type WienerFmu = PredictorFmu<Wiener>;

#[cfg(test)]
fmi2_conformance::conformance_tests!(WienerFmu);

#[cfg(test)]
mod tests {
    use super::*;
    use predictor_common::vr;
    use seakeeping::synth::generate;

    #[test]
    fn satisfies_the_predictor_contract() {
        // A short window keeps the test fast; the contract does not depend on it.
        predictor_common::testing::check_contract::<Wiener>(None, &[(vr::FIRST_EXTRA + 3, 2.0)]);
    }

    #[test]
    fn variance_matches_the_synthesised_series() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let rs = ResponseSpectrum::new(&sea, &rao);
        let s = generate(&sea, &rao, 5, 2000.0, 0.1);
        let var = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        let cross = s
            .heave_m
            .iter()
            .zip(&s.pitch_rad)
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / s.heave_m.len() as f64;
        assert!((rs.cov(0, 0, 0.0) / var(&s.heave_m) - 1.0).abs() < 0.01);
        assert!((rs.cov(1, 1, 0.0) / var(&s.pitch_rad) - 1.0).abs() < 0.01);
        assert!(
            (rs.cov(0, 1, 0.0) - cross).abs() < 0.01 * (var(&s.heave_m) * var(&s.pitch_rad)).sqrt()
        );
        // Lagged cross-covariance, both signs of τ (C_hp(τ) = E[h(t+τ) p(t)]).
        for k in [-30isize, 17, 40] {
            let n = s.heave_m.len();
            let emp: f64 = (0..n)
                .map(|t| {
                    s.heave_m[((t as isize + k).rem_euclid(n as isize)) as usize] * s.pitch_rad[t]
                })
                .sum::<f64>()
                / n as f64;
            let th = rs.cov(0, 1, k as f64 * 0.1);
            assert!(
                (th - emp).abs() < 0.01 * (var(&s.heave_m) * var(&s.pitch_rad)).sqrt(),
                "lag {k}: {th} vs {emp}"
            );
        }
    }

    /// Brute force: least-squares weights fitted on a long synthesised series of the same sea
    /// predict as well as the Wiener weights, and the Wiener error std matches the empirical.
    #[test]
    fn agrees_with_least_squares_on_a_long_series() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let rs = ResponseSpectrum::new(&sea, &rao);
        let (n, dt, h) = (20usize, 0.1, 3.0);
        let ww = wiener_weights(&rs, n, dt, h, true).unwrap();
        let s = generate(&sea, &rao, 77, 8000.0, dt);
        let k = (h / dt).round() as usize;
        let len = s.heave_m.len();
        // Least squares on the first 3/4, compare on the last 1/4.
        let split = 3 * len / 4;
        let row = |t: usize| -> Vec<f64> {
            (0..n)
                .flat_map(|i| [s.heave_m[t - i], s.pitch_rad[t - i]])
                .collect()
        };
        let sd = ww.signal_std;
        let m = 2 * n;
        for y in 0..2 {
            let target = |t: usize| {
                if y == 0 {
                    s.heave_m[t + k]
                } else {
                    s.pitch_rad[t + k]
                }
            };
            let mut g = DMatrix::<f64>::zeros(m, m);
            let mut r = DVector::<f64>::zeros(m);
            for t in n..split - k {
                let u: Vec<f64> = row(t)
                    .iter()
                    .enumerate()
                    .map(|(j, v)| v / sd[j % 2])
                    .collect();
                let yt = target(t) / sd[y];
                for i in 0..m {
                    r[i] += u[i] * yt;
                    for j in 0..m {
                        g[(i, j)] += u[i] * u[j];
                    }
                }
            }
            for d in 0..m {
                g[(d, d)] *= 1.0 + LOADING;
            }
            let w_ls = g.cholesky().unwrap().solve(&r);
            let (mut e_ls, mut e_w, mut cnt) = (0.0, 0.0, 0.0);
            for t in split..len - k {
                let u = row(t);
                let p_ls: f64 = u
                    .iter()
                    .enumerate()
                    .map(|(j, v)| w_ls[j] * v / sd[j % 2])
                    .sum::<f64>()
                    * sd[y];
                let p_w: f64 = u.iter().enumerate().map(|(j, v)| ww.w[y][j] * v).sum();
                e_ls += (p_ls - target(t)).powi(2);
                e_w += (p_w - target(t)).powi(2);
                cnt += 1.0;
            }
            let (e_ls, e_w) = ((e_ls / cnt).sqrt(), (e_w / cnt).sqrt());
            assert!(
                (e_w / e_ls - 1.0).abs() < 0.05,
                "channel {y}: Wiener {e_w} vs LS {e_ls}"
            );
            assert!(
                (e_w / ww.error_std[y] - 1.0).abs() < 0.1,
                "channel {y}: empirical {e_w} vs theory {}",
                ww.error_std[y]
            );
        }
    }

    #[test]
    fn grid_covariance_equals_direct_sum() {
        let rs = ResponseSpectrum::new(
            &SeaState {
                hs_m: 3.0,
                tp_s: 12.0,
                gamma: 3.3,
            },
            &RaoTable::embedded_default(),
        );
        for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let g = rs.cov_grid(a, b, -3.05, 0.1, 200);
            for k in [0, 31, 199] {
                let d = rs.cov(a, b, -3.05 + k as f64 * 0.1);
                assert!(
                    (g[k] - d).abs() < 1e-9 * rs.cov(a, a, 0.0).max(rs.cov(b, b, 0.0)),
                    "{a}{b} {k}"
                );
            }
        }
    }

    #[test]
    fn joint_is_no_worse_than_separate() {
        let rs = ResponseSpectrum::new(
            &SeaState {
                hs_m: 3.0,
                tp_s: 12.0,
                gamma: 3.3,
            },
            &RaoTable::embedded_default(),
        );
        let j = wiener_weights(&rs, 50, 0.1, 3.0, true).unwrap();
        let s = wiener_weights(&rs, 50, 0.1, 3.0, false).unwrap();
        for y in 0..2 {
            assert!(
                j.error_std[y] <= s.error_std[y] * (1.0 + 1e-9),
                "{y}: {} vs {}",
                j.error_std[y],
                s.error_std[y]
            );
        }
    }
}

#[cfg(feature = "export")]
fmi2_export::export_fmu!(WienerFmu);
