//! `fit-lstm`: LSTM weights for a given input chain, as a resonator bank in the LSTM's
//! near-linear regime with a least-squares read-out (both networks, their unchanged
//! architectures and FMU forward passes).
//!
//! Why: heave, pitch, the white measurement noise and the Eq. 21 filter are jointly Gaussian
//! and linear, so the MMSE predictor of the clean motion from any of the three input chains is
//! a *linear* filter of the input (the [`crate::ceiling`]). An LSTM trained by gradient descent
//! on this CPU budget stays far from it (shipped gradient-trained networks: 13–21× the clean
//! ceiling at 3 s). Instead the recurrent part is set so that the network *is* a bank of linear
//! filters, and the output layer is fitted to the data in closed form:
//!
//! * gates: the input, forget and output gates get zero weights and zero biases, so
//!   i = f = o = σ(0) = ½ at every step; the cell becomes
//!   c_t = ½ c_{t−1} + ½ tanh(W_g x_t + U_g h_{t−1}), h_t = ½ tanh(c_t);
//! * with |c| ≲ 0.05 (tanh(z) = z (1 − z²/3 …), a relative non-linearity below 1e-3) this is the
//!   linear system c_t = A c_{t−1} + B x_t with A = ½ I + ¼ U_g, B = ½ W_g, so U_g = 4A − 2I,
//!   W_g = 2B. A is block diagonal: for each input channel (heave, pitch) H/4 damped
//!   resonators r·Rot(ω_j Δt), ω_j evenly spaced on [ω_lo, ω_hi], r = e^{−Δt/τ},
//!   τ = κ / spacing; B feeds the channel into the first state of each of its resonators with
//!   gain g(1 − r) (resonance gain ≈ g);
//! * head: a ReLU pair passes h through exactly (ReLU(h) − ReLU(−h) = h): streaming
//!   fc1 = [I; −I] (F = 2H), fc2 = [R, −R]; windowed fc1 = [I; −I; 0], fc2 = identity on the
//!   first 2H units, fc3 = [R, −R, 0]. So the output is y = R h + b exactly;
//! * read-out (R, b): ridge least squares of the clean normalised targets (50 points of each
//!   channel, 0.1 … 5 s) on the features h_t that the FMU's own forward pass computes on the
//!   training seas ([`crate::seas::training_seas`], 42 records, inputs through the chain, noise
//!   seeds of the training set), each sea weighted by 1 / its clean variance (the fit minimises
//!   Σ nRMSE² over the seas). The ridge is relative to the mean feature variance.
//!
//! The bank parameters (ω_lo, ω_hi, κ, g) and the ridge were chosen on the validation sea only
//! (`fit-lstm --sweep`). Deterministic: no random numbers are drawn except the seeded sea
//! synthesis and noise.

use crate::data::DT_S;
use crate::seas::{self, Chain, SeaSpec};
use anyhow::{bail, Context, Result};
use nalgebra::{DMatrix, DVector};
use predictor_common::lstm_core::LstmCore;
use predictor_lstm::LstmNet;
use predictor_lstm_stream::{LstmState, StreamNet};

/// Bank design parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct BankConfig {
    /// LSTM cell size H (a multiple of 4).
    pub hidden: usize,
    pub omega_lo: f64,
    pub omega_hi: f64,
    /// Decay time = kappa / frequency spacing.
    pub kappa: f64,
    /// Resonance gain of the cell state per normalised input unit.
    pub gain: f64,
    /// Relative ridge of the read-out.
    pub ridge: f64,
    /// Use every `stride`-th sample of the training records (streaming network).
    pub stride: usize,
    /// Use every `window_stride`-th window end (windowed network: 250 steps per window).
    pub window_stride: usize,
}

impl Default for BankConfig {
    fn default() -> Self {
        BankConfig {
            hidden: 64,
            omega_lo: 0.2,
            omega_hi: 1.6,
            kappa: 1.0,
            gain: 0.01,
            ridge: 1e-9,
            stride: 2,
            window_stride: 60,
        }
    }
}

impl BankConfig {
    /// The command line that reproduces this configuration.
    pub fn args(&self) -> String {
        format!(
            "--hidden {} --omega-lo {} --omega-hi {} --kappa {} --gain {} --ridge {} --stride {} --window-stride {}",
            self.hidden, self.omega_lo, self.omega_hi, self.kappa, self.gain, self.ridge,
            self.stride, self.window_stride
        )
    }

    /// LSTM tensors (w_ih [4H,2], w_hh [4H,H], b_ih, b_hh [4H]) of the bank.
    pub fn lstm_tensors(&self) -> Result<[Vec<f32>; 4]> {
        let h = self.hidden;
        if h == 0 || h % 4 != 0 {
            bail!("--hidden: the bank needs a multiple of 4 cells, found {h}");
        }
        if !(self.omega_lo > 0.0 && self.omega_hi > self.omega_lo && self.kappa > 0.0) {
            bail!("bank: need 0 < omega_lo < omega_hi and kappa > 0");
        }
        let per = h / 4; // resonators per channel
        let spacing = if per > 1 {
            (self.omega_hi - self.omega_lo) / (per - 1) as f64
        } else {
            self.omega_hi - self.omega_lo
        };
        let tau = self.kappa / spacing;
        let r = (-DT_S / tau).exp();
        let mut w_ih = vec![0f32; 4 * h * 2];
        let mut w_hh = vec![0f32; 4 * h * h];
        for ch in 0..2 {
            for j in 0..per {
                let w = self.omega_lo + j as f64 * spacing;
                let th = w * DT_S;
                let (s, c) = th.sin_cos();
                let base = ch * 2 * per + 2 * j;
                // A block r [[c, −s], [s, c]]; U_g = 4A − 2I on rows 2H + base..
                let a = [[r * c, -r * s], [r * s, r * c]];
                for p in 0..2 {
                    for q in 0..2 {
                        let eye = if p == q { 1.0 } else { 0.0 };
                        w_hh[(2 * h + base + p) * h + base + q] =
                            (4.0 * a[p][q] - 2.0 * eye) as f32;
                    }
                }
                // B = g (1 − r) into the first state; W_g = 2B.
                w_ih[(2 * h + base) * 2 + ch] = (2.0 * self.gain * (1.0 - r)) as f32;
            }
        }
        Ok([w_ih, w_hh, vec![0f32; 4 * h], vec![0f32; 4 * h]])
    }
}

/// One sea's records: (input through the chain, clean target), `[heave, pitch]` per sample.
pub type SeaRecords = (Vec<[f64; 2]>, Vec<[f64; 2]>);

/// Normalised training data of one chain: per sea (input, clean target) in units of `scale`.
pub struct ChainData {
    pub scale: [f64; 2],
    pub seas: Vec<SeaRecords>,
}

/// Pooled std of the clean records per channel.
pub fn pooled_scale(seas: &[SeaRecords]) -> [f64; 2] {
    let mut out = [0.0; 2];
    for (c, o) in out.iter_mut().enumerate() {
        let all: Vec<f64> = seas
            .iter()
            .flat_map(|s| s.1.iter().map(move |v| v[c]))
            .collect();
        *o = seakeeping::stats::std_dev(&all);
    }
    out
}

/// The chain's inputs and clean targets on `seas`, normalised by the pooled clean std of the
/// *training* seas (`scale`; `None` computes it from these seas).
pub fn chain_data(list: &[SeaSpec], chain: Chain, scale: Option<[f64; 2]>) -> ChainData {
    let raw: Vec<_> = list.iter().map(|s| s.series(chain)).collect();
    let scale = scale.unwrap_or_else(|| pooled_scale(&raw));
    let norm = |v: &[[f64; 2]]| -> Vec<[f64; 2]> {
        v.iter()
            .map(|x| [x[0] / scale[0], x[1] / scale[1]])
            .collect()
    };
    ChainData {
        scale,
        seas: raw.iter().map(|(u, y)| (norm(u), norm(y))).collect(),
    }
}

/// Accumulated ridge normal equations of the read-out: features [h, 1] → 2m targets.
struct Normal {
    xtx: DMatrix<f64>,
    xty: DMatrix<f64>,
    count: usize,
}

impl Normal {
    fn new(h: usize, m2: usize) -> Self {
        Normal {
            xtx: DMatrix::zeros(h + 1, h + 1),
            xty: DMatrix::zeros(h + 1, m2),
            count: 0,
        }
    }
    /// Add one sample with weight `wt`.
    fn add(&mut self, feat: &[f32], target: &[f64], wt: f64) {
        let h = feat.len();
        let mut f = Vec::with_capacity(h + 1);
        f.extend(feat.iter().map(|v| *v as f64));
        f.push(1.0);
        for i in 0..=h {
            let fi = f[i];
            let fw = fi * wt;
            for j in i..=h {
                self.xtx[(i, j)] += fw * f[j];
            }
            for (k, t) in target.iter().enumerate() {
                self.xty[(i, k)] += fw * t;
            }
        }
        self.count += 1;
    }
    /// (R [2m × H], b [2m]).
    fn solve(mut self, ridge: f64) -> Result<(Vec<f32>, Vec<f32>)> {
        let n = self.xtx.nrows();
        for i in 0..n {
            for j in 0..i {
                self.xtx[(i, j)] = self.xtx[(j, i)];
            }
        }
        let h = n - 1;
        let mean_var = (0..h).map(|i| self.xtx[(i, i)]).sum::<f64>() / h as f64;
        for i in 0..h {
            self.xtx[(i, i)] += ridge * mean_var;
        }
        // Feature scaling for conditioning.
        let d: Vec<f64> = (0..n)
            .map(|i| self.xtx[(i, i)].sqrt().max(1e-300))
            .collect();
        let a = DMatrix::from_fn(n, n, |i, j| self.xtx[(i, j)] / (d[i] * d[j]));
        let chol = a
            .cholesky()
            .context("read-out normal equations not positive definite (raise --ridge)")?;
        let m2 = self.xty.ncols();
        let mut r = vec![0f32; m2 * h];
        let mut b = vec![0f32; m2];
        for k in 0..m2 {
            let rhs = DVector::from_fn(n, |i, _| self.xty[(i, k)] / d[i]);
            let w = chol.solve(&rhs);
            for i in 0..h {
                r[k * h + i] = (w[i] / d[i]) as f32;
            }
            b[k] = (w[h] / d[h]) as f32;
        }
        Ok((r, b))
    }
}

/// Weight of a sea's samples in the read-out fit: 1 / (its clean variance, mean of the two
/// normalised channels), so the fit minimises the sum over seas of nRMSE², the evaluation's
/// metric, instead of favouring the high seas (whose errors are largest in absolute terms).
fn sea_weight(y: &[[f64; 2]]) -> f64 {
    let v =
        |c: usize| seakeeping::stats::std_dev(&y.iter().map(|s| s[c]).collect::<Vec<_>>()).powi(2);
    2.0 / (v(0) + v(1)).max(1e-12)
}

fn targets(y: &[[f64; 2]], t: usize, m: usize, out: &mut Vec<f64>) {
    // Records are exactly periodic (one period of their spectral sum): index mod N.
    let n = y.len();
    out.clear();
    for ch in 0..2 {
        for k in 1..=m {
            out.push(y[(t + k) % n][ch]);
        }
    }
}

/// Horizon points m of both networks.
pub const HORIZON_STEPS: usize = 50;

/// The bank as an LSTM layer, and a first FC layer of `fc` ≥ 2H units whose first 2H pass h
/// through a ReLU pair exactly (units i and H + i give ReLU(h_i) and ReLU(−h_i)).
fn bank_core(cfg: &BankConfig, fc: usize) -> Result<LstmCore> {
    let h = cfg.hidden;
    let [w_ih, w_hh, b_ih, b_hh] = cfg.lstm_tensors()?;
    let mut fc1_w = vec![0f32; fc * h];
    for i in 0..h {
        fc1_w[i * h + i] = 1.0;
        fc1_w[(h + i) * h + i] = -1.0;
    }
    Ok(LstmCore {
        hidden: h,
        fc,
        horizon_steps: HORIZON_STEPS,
        dt_s: DT_S,
        trained_by: String::new(),
        training: String::new(),
        w_ih,
        w_hh,
        b_ih,
        b_hh,
        fc1_w,
        fc1_b: vec![0.0; fc],
    })
}

/// Write the read-out `r` (2m × H, on h) into the layer `w` (2m × `stride`) that follows the
/// ReLU pair: weight r on ReLU(h_i) and −r on ReLU(−h_i), so the layer computes r·h.
fn write_pair_readout(w: &mut [f32], stride: usize, r: &[f32], h: usize) {
    for (k, rk) in r.chunks_exact(h).enumerate() {
        for (i, v) in rk.iter().enumerate() {
            w[k * stride + i] = *v;
            w[k * stride + h + i] = -*v;
        }
    }
}

/// A streaming network with the bank and a zero read-out.
pub fn stream_skeleton(cfg: &BankConfig, scale: [f64; 2], warmup: usize) -> Result<StreamNet> {
    let f = 2 * cfg.hidden;
    Ok(StreamNet {
        core: bank_core(cfg, f)?,
        warmup,
        scale: [scale[0] as f32, scale[1] as f32],
        fc2_w: vec![0.0; 2 * HORIZON_STEPS * f],
        fc2_b: vec![0.0; 2 * HORIZON_STEPS],
    })
}

/// Fit the streaming network's read-out on `data` (normalised).
pub fn fit_stream(cfg: &BankConfig, data: &ChainData, warmup: usize) -> Result<StreamNet> {
    let mut net = stream_skeleton(cfg, data.scale, warmup)?;
    let h = cfg.hidden;
    let m = HORIZON_STEPS;
    let mut ne = Normal::new(h, 2 * m);
    let mut tgt = Vec::with_capacity(2 * m);
    for (u, y) in &data.seas {
        let wt = sea_weight(y);
        let mut st = LstmState::zeros(h);
        for (t, x) in u.iter().enumerate() {
            net.step([x[0] as f32, x[1] as f32], &mut st);
            if t < warmup || (t - warmup) % cfg.stride.max(1) != 0 {
                continue;
            }
            targets(y, t, m, &mut tgt);
            ne.add(&st.h, &tgt, wt);
        }
    }
    let (r, b) = ne.solve(cfg.ridge)?;
    write_pair_readout(&mut net.fc2_w, 2 * h, &r, h);
    net.fc2_b = b;
    Ok(net)
}

/// A windowed network (the paper's layout: LSTM over `window` samples from h = c = 0, FC
/// `fc` → ReLU → FC `fc` → ReLU → FC 2m) with the bank and a zero read-out.
pub fn windowed_skeleton(
    cfg: &BankConfig,
    scale: [f64; 2],
    window: usize,
    fc: usize,
) -> Result<LstmNet> {
    let h = cfg.hidden;
    if fc < 2 * h {
        bail!(
            "--fc: the pass-through head needs at least 2H = {} units, found {fc}",
            2 * h
        );
    }
    let mut fc2_w = vec![0f32; fc * fc];
    for i in 0..2 * h {
        fc2_w[i * fc + i] = 1.0;
    }
    Ok(LstmNet {
        core: bank_core(cfg, fc)?,
        window,
        scale,
        fc2_w,
        fc2_b: vec![0.0; fc],
        fc3_w: vec![0.0; 2 * HORIZON_STEPS * fc],
        fc3_b: vec![0.0; 2 * HORIZON_STEPS],
    })
}

/// Final hidden state of the windowed network's LSTM over `x` (normalised), its own step.
pub fn windowed_features(net: &LstmNet, x: &[[f64; 2]]) -> Vec<f32> {
    let n = net.hidden;
    let (mut h, mut c, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; 4 * n]);
    for s in x {
        net.step(*s, &mut h, &mut c, &mut g);
    }
    h.iter().map(|v| *v as f32).collect()
}

/// Fit the windowed network's read-out on `data`. `quantise` maps the recurrent weights to
/// their stored precision before the features are computed (so the read-out is fitted to the
/// network as the FMU will run it).
pub fn fit_windowed(
    cfg: &BankConfig,
    data: &ChainData,
    window: usize,
    fc: usize,
    quantise: &dyn Fn(LstmNet) -> Result<LstmNet>,
) -> Result<LstmNet> {
    let mut net = quantise(windowed_skeleton(cfg, data.scale, window, fc)?)?;
    let h = cfg.hidden;
    let m = HORIZON_STEPS;
    let mut ne = Normal::new(h, 2 * m);
    let mut tgt = Vec::with_capacity(2 * m);
    let mut phase = 0usize;
    for (u, y) in &data.seas {
        let wt = sea_weight(y);
        let n = u.len();
        let mut t = window - 1 + phase % cfg.window_stride.max(1);
        while t < n {
            let feat = windowed_features(&net, &u[t + 1 - window..=t]);
            targets(y, t, m, &mut tgt);
            ne.add(&feat, &tgt, wt);
            t += cfg.window_stride.max(1);
        }
        phase += 7;
    }
    let (r, b) = ne.solve(cfg.ridge)?;
    write_pair_readout(&mut net.fc3_w, fc, &r, h);
    net.fc3_b = b;
    Ok(net)
}

/// nRMSE [heave, pitch] at `k` steps of a streaming net on a (SI) record, after `skip` samples.
pub fn stream_nrmse(net: &StreamNet, input: &[[f64; 2]], truth: &[[f64; 2]], k: usize) -> [f64; 2] {
    crate::stream::nrmse_at(net, input, truth, k)
}

/// Training description stored in a weights file.
pub fn training_text(chain: Chain, cfg: &BankConfig, what: &str) -> String {
    let seas = seas::training_seas();
    format!(
        "{what}: resonator bank in the LSTM's near-linear regime (lstm_train::bank), read-out by ridge least squares on {} synthetic seas (JONSWAP gamma 3.3, Tp 8..16 s x Hs 1..5 m less Hs 3/Tp 12, Hs 2/Tp 10, Hs 4/Tp 14; seeds 10000..{}; 2000 s at 0.1 s), inputs {} chain{}, {}; {}",
        seas.len(),
        10_000 + seas.len() - 1,
        chain.tag(),
        if chain == Chain::Clean {
            String::new()
        } else {
            format!(
                " (white noise {} m / {} rad per sample{}, noise seeds 10000 + record)",
                chain.noise_std()[0],
                chain.noise_std()[1],
                if chain.eq21() {
                    format!(", Eq. 21 low-pass omega_n {} rad/s", chain.omega_n())
                } else {
                    String::new()
                }
            )
        },
        if chain.target_filtered() {
            "targets the clean motion through the same Eq. 21 low-pass without noise"
        } else {
            "clean targets"
        },
        cfg.args()
    )
}

/// Metadata keys that declare the input chain a weight set was fitted for (read by the FMUs'
/// selection): `chain` (tag), `chain.noise_heave` [m], `chain.noise_pitch` [rad],
/// `chain.input_filter` (0/1), `chain.omega_n` [rad/s], `chain.target` (0/1).
pub fn chain_metadata(chain: Chain) -> Vec<(String, String)> {
    let n = chain.noise_std();
    vec![
        ("chain".into(), chain.tag().into()),
        ("chain.noise_heave".into(), n[0].to_string()),
        ("chain.noise_pitch".into(), n[1].to_string()),
        (
            "chain.input_filter".into(),
            u8::from(chain.eq21()).to_string(),
        ),
        ("chain.omega_n".into(), chain.omega_n().to_string()),
        (
            "chain.target".into(),
            u8::from(chain.target_filtered()).to_string(),
        ),
    ]
}

/// The safetensors bytes of a streaming set with its chain metadata.
pub fn stream_bytes(net: &StreamNet, chain: Chain) -> Result<Vec<u8>> {
    let mut meta = net.metadata();
    meta.extend(chain_metadata(chain));
    predictor_lstm_stream::net::serialize(&net.to_tensors(), &meta)
        .map_err(|e| anyhow::anyhow!("{e}"))
}

/// The safetensors bytes of a windowed set with its chain metadata, stored as `dtype`.
pub fn windowed_bytes(net: &LstmNet, chain: Chain, dtype: safetensors::Dtype) -> Result<Vec<u8>> {
    let mut meta = net.metadata();
    meta.extend(chain_metadata(chain));
    predictor_lstm::net::serialize(&net.to_tensors(), &meta, dtype)
        .map_err(|e| anyhow::anyhow!("{e}"))
}

/// File name of a set: `<stem>.safetensors` (clean) or `<stem>_<tag>.safetensors`.
pub fn set_file(stem: &str, chain: Chain) -> String {
    match chain {
        Chain::Clean => format!("{stem}.safetensors"),
        c => format!("{stem}_{}.safetensors", c.tag()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_data() -> ChainData {
        let seas: Vec<SeaSpec> = seas::training_seas().into_iter().step_by(20).collect();
        let mut d = chain_data(&seas, Chain::NoisyEq21, None);
        for s in d.seas.iter_mut() {
            s.0.truncate(3000);
            s.1.truncate(3000);
        }
        d
    }

    /// Same data ⇒ bit-identical weights (closed-form fit, fixed summation order).
    #[test]
    fn fit_is_deterministic() {
        let d = small_data();
        let cfg = BankConfig {
            hidden: 16,
            stride: 3,
            ..BankConfig::default()
        };
        let a = fit_stream(&cfg, &d, 300).unwrap();
        let b = fit_stream(&cfg, &d, 300).unwrap();
        assert_eq!(a, b);
        assert!(a.fc2_w.iter().any(|v| *v != 0.0));
    }

    /// The bank runs in the LSTM's near-linear regime: doubling the input doubles the cell
    /// state to 1 % (relative to its largest value), with the gates fixed at ½ (the cell is the designed linear
    /// resonator bank, not an accident of training).
    #[test]
    fn bank_is_near_linear_on_sea_inputs() {
        let d = small_data();
        let cfg = BankConfig::default();
        let net = stream_skeleton(&cfg, d.scale, 300).unwrap();
        let u = &d.seas[0].0;
        let (mut s1, mut s2) = (LstmState::zeros(cfg.hidden), LstmState::zeros(cfg.hidden));
        let mut worst = 0.0f64;
        for x in u {
            net.step([x[0] as f32, x[1] as f32], &mut s1);
            net.step([2.0 * x[0] as f32, 2.0 * x[1] as f32], &mut s2);
            let big = s1.c.iter().fold(0f32, |a, v| a.max(v.abs())) as f64;
            for (a, b) in s1.c.iter().zip(&s2.c) {
                worst = worst.max(((2.0 * a - b) as f64).abs() / big.max(1e-12));
            }
        }
        assert!(worst < 1e-2, "relative non-linearity {worst}");
        let big = s1.c.iter().fold(0f32, |a, v| a.max(v.abs()));
        assert!(big > 1e-4 && big < 0.1, "cell state scale {big}");
    }
}
