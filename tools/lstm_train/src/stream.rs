//! `train-stream`: training of the streaming LSTM (`fmus/predictor_lstm_stream`) with candle.
//!
//! Seq-to-seq on long sequences with truncated back-propagation through time (TBPTT):
//!
//! * data: the eight Fig. 4 training records ([`crate::data::training`], 2000 s at 0.1 s),
//!   normalised by the training-set std of each channel (pooled over the records, as the
//!   windowed network). Each record is exactly one period of its spectral sum, so it is read
//!   cyclically: index j mod N. Every epoch rotates each record by a seeded random offset
//!   and cuts it into `streams_per_record` parallel streams of N / streams_per_record samples;
//!   the batch is all streams (8 × 4 = 32 by default);
//! * per sample t: input x_t = [heave_t/s_h, pitch_t/s_p], target the next m = 50 normalised
//!   samples of each channel (heave t+1..t+50, then pitch), so the loss (MSE over the 2m
//!   outputs) is taken **at every step**, not only at the end of a window;
//! * the streams are processed in chunks of `tbptt` steps; (h, c) are carried from chunk to
//!   chunk (detached: gradients flow `tbptt` steps back) and start at 0 at each epoch; the
//!   first `mask_first` steps of each epoch (state still near 0) carry no loss;
//! * Adam (candle's AdamW with weight decay 0), lr decayed by `lr_decay` every `decay_every`
//!   epochs; init: PyTorch's U(−1/√fan_in, 1/√fan_in) drawn from `ChaCha8Rng(seed)` (candle's
//!   CPU randn is not seedable), forget-gate bias +1 (our choice, common practice).
//!
//! Same seed and thread count ⇒ same weights (the loss per epoch is printed so two runs can be
//! compared). The trained network is written as a [`StreamNet`] safetensors file.

use crate::data::{self, DT_S};
use anyhow::{Context, Result};
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use predictor_common::lstm_core::LstmCore;
use predictor_lstm_stream::{LstmState, StreamNet};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Training options (defaults: the shipped network).
#[derive(Debug, Clone)]
pub struct StreamConfig {
    /// LSTM cell size H.
    pub hidden: usize,
    /// Head hidden width F.
    pub fc: usize,
    /// Trajectory points m (0.1 s apart).
    pub horizon_steps: usize,
    /// Samples before the FMU reports `ready`.
    pub warmup: usize,
    /// Parallel streams cut from each record.
    pub streams_per_record: usize,
    /// TBPTT chunk length [samples].
    pub tbptt: usize,
    /// Epochs (one epoch = every sample of every record once).
    pub epochs: usize,
    /// Initial learning rate.
    pub lr: f64,
    /// Learning-rate factor every `decay_every` epochs.
    pub lr_decay: f64,
    pub decay_every: usize,
    /// Steps at the start of each epoch without loss.
    pub mask_first: usize,
    pub seed: u64,
    /// Stop after this many optimizer steps in total (benchmarks); `None` = all.
    pub max_steps: Option<usize>,
    /// Inputs noisy + low-pass filtered, targets clean (see [`normalised_training`]).
    pub noisy: bool,
}

impl Default for StreamConfig {
    fn default() -> Self {
        StreamConfig {
            hidden: 64,
            fc: 128,
            horizon_steps: 50,
            warmup: 250,
            streams_per_record: 4,
            tbptt: 100,
            epochs: 40,
            lr: 3e-3,
            lr_decay: 0.5,
            decay_every: 10,
            mask_first: 50,
            seed: 1,
            max_steps: None,
            noisy: false,
        }
    }
}

/// The candle side of the streaming network (the same tensors as [`StreamNet`]).
pub struct CandleStream {
    pub hidden: usize,
    pub horizon_steps: usize,
    pub w_ih: Var,
    pub w_hh: Var,
    pub b_ih: Var,
    pub b_hh: Var,
    pub fc1_w: Var,
    pub fc1_b: Var,
    pub fc2_w: Var,
    pub fc2_b: Var,
}

fn uniform(rng: &mut ChaCha8Rng, n: usize, bound: f32) -> Vec<f32> {
    (0..n).map(|_| rng.gen_range(-bound..bound)).collect()
}

fn var(data: Vec<f32>, shape: &[usize], dev: &Device) -> Result<Var> {
    Ok(Var::from_tensor(&Tensor::from_vec(data, shape, dev)?)?)
}

impl CandleStream {
    /// Seeded PyTorch-style initialisation.
    pub fn init(cfg: &StreamConfig, dev: &Device) -> Result<Self> {
        let (h, f, m2) = (cfg.hidden, cfg.fc, 2 * cfg.horizon_steps);
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let kh = 1.0 / (h as f32).sqrt();
        let kf = 1.0 / (f as f32).sqrt();
        let w_ih = uniform(&mut rng, 4 * h * 2, kh);
        let w_hh = uniform(&mut rng, 4 * h * h, kh);
        let mut b_ih = uniform(&mut rng, 4 * h, kh);
        let b_hh = uniform(&mut rng, 4 * h, kh);
        for b in b_ih.iter_mut().skip(h).take(h) {
            *b += 1.0; // forget gate
        }
        let fc1_w = uniform(&mut rng, f * h, kh);
        let fc1_b = uniform(&mut rng, f, kh);
        let fc2_w = uniform(&mut rng, m2 * f, kf);
        let fc2_b = uniform(&mut rng, m2, kf);
        Ok(CandleStream {
            hidden: h,
            horizon_steps: cfg.horizon_steps,
            w_ih: var(w_ih, &[4 * h, 2], dev)?,
            w_hh: var(w_hh, &[4 * h, h], dev)?,
            b_ih: var(b_ih, &[4 * h], dev)?,
            b_hh: var(b_hh, &[4 * h], dev)?,
            fc1_w: var(fc1_w, &[f, h], dev)?,
            fc1_b: var(fc1_b, &[f], dev)?,
            fc2_w: var(fc2_w, &[m2, f], dev)?,
            fc2_b: var(fc2_b, &[m2], dev)?,
        })
    }

    /// From a trained [`StreamNet`] (the pin test's direction).
    pub fn from_net(net: &StreamNet, dev: &Device) -> Result<Self> {
        let (h, f, m2) = (net.hidden, net.fc, 2 * net.horizon_steps);
        Ok(CandleStream {
            hidden: h,
            horizon_steps: net.horizon_steps,
            w_ih: var(net.w_ih.clone(), &[4 * h, 2], dev)?,
            w_hh: var(net.w_hh.clone(), &[4 * h, h], dev)?,
            b_ih: var(net.b_ih.clone(), &[4 * h], dev)?,
            b_hh: var(net.b_hh.clone(), &[4 * h], dev)?,
            fc1_w: var(net.fc1_w.clone(), &[f, h], dev)?,
            fc1_b: var(net.fc1_b.clone(), &[f], dev)?,
            fc2_w: var(net.fc2_w.clone(), &[m2, f], dev)?,
            fc2_b: var(net.fc2_b.clone(), &[m2], dev)?,
        })
    }

    /// The trainable variables.
    pub fn vars(&self) -> Vec<Var> {
        vec![
            self.w_ih.clone(),
            self.w_hh.clone(),
            self.b_ih.clone(),
            self.b_hh.clone(),
            self.fc1_w.clone(),
            self.fc1_b.clone(),
            self.fc2_w.clone(),
            self.fc2_b.clone(),
        ]
    }

    /// Forward over a chunk `x` [B, T, 2] from state (h0, c0) [B, H]: returns the head output
    /// [B, T, 2m] and the final (h, c).
    ///
    /// Per step `g = [x_t, 1]·[W_ih | b_ih + b_hh]ᵀ + h·W_hhᵀ`, then the windowed trainer's fused
    /// cell ops (`crate::lstm::cell::CellC`, `CellH`, backward written out). The inputs are
    /// constants sliced per step, so the backward pass does not scatter into a tracked
    /// [B, T, 4H] projection (that graph was ~10× slower).
    pub fn forward(
        &self,
        x: &Tensor,
        h0: &Tensor,
        c0: &Tensor,
    ) -> Result<(Tensor, Tensor, Tensor)> {
        use crate::lstm::cell::{CellC, CellH};
        let (b, t, _) = x.dims3()?;
        let hd = self.hidden;
        let bias = (self.b_ih.as_tensor() + self.b_hh.as_tensor())?.unsqueeze(1)?;
        let w_aug_t = Tensor::cat(&[self.w_ih.as_tensor(), &bias], 1)?
            .t()?
            .contiguous()?;
        let whh_t = self.w_hh.as_tensor().t()?.contiguous()?;
        let ones = Tensor::ones((b, t, 1), DType::F32, x.device())?;
        // [T, B, 3], detached: no gradient flows to the data.
        let xa = Tensor::cat(&[&x.detach(), &ones], 2)?
            .transpose(0, 1)?
            .contiguous()?;
        let (mut h, mut c) = (h0.contiguous()?, c0.contiguous()?);
        let mut hs = Vec::with_capacity(t);
        for k in 0..t {
            let g = (xa.get(k)?.matmul(&w_aug_t)? + h.matmul(&whh_t)?)?;
            c = g.apply_op2(&c, CellC)?;
            h = g.apply_op2(&c, CellH)?;
            hs.push(h.clone());
        }
        let hs = Tensor::stack(&hs, 1)?.reshape((b * t, hd))?;
        let a = hs
            .matmul(&self.fc1_w.t()?)?
            .broadcast_add(self.fc1_b.as_tensor())?
            .relu()?;
        let y = a
            .matmul(&self.fc2_w.t()?)?
            .broadcast_add(self.fc2_b.as_tensor())?
            .reshape((b, t, 2 * self.horizon_steps))?;
        Ok((y, h, c))
    }

    /// Export to the FMU's network type.
    pub fn to_net(
        &self,
        cfg: &StreamConfig,
        scale: [f32; 2],
        training: String,
    ) -> Result<StreamNet> {
        let flat =
            |v: &Var| -> Result<Vec<f32>> { Ok(v.as_tensor().flatten_all()?.to_vec1::<f32>()?) };
        Ok(StreamNet {
            core: LstmCore {
                hidden: cfg.hidden,
                fc: cfg.fc,
                horizon_steps: cfg.horizon_steps,
                dt_s: DT_S,
                trained_by: "cargo run -p lstm_train --release -- train-stream".into(),
                training,
                w_ih: flat(&self.w_ih)?,
                w_hh: flat(&self.w_hh)?,
                b_ih: flat(&self.b_ih)?,
                b_hh: flat(&self.b_hh)?,
                fc1_w: flat(&self.fc1_w)?,
                fc1_b: flat(&self.fc1_b)?,
            },
            warmup: cfg.warmup,
            scale,
            fc2_w: flat(&self.fc2_w)?,
            fc2_b: flat(&self.fc2_b)?,
        })
    }
}

/// The normalised training records, per sample `[input heave, input pitch, target heave,
/// target pitch]`, and the divisors (pooled std of the clean training records per channel).
/// With `noisy`, the inputs are noisy + Eq. 21 low-pass filtered (`crate::lstm::noisy_filtered`,
/// noise seed 1000 + record index, as the windowed network's `--noisy`), the targets clean.
pub fn normalised_training(noisy: bool) -> (Vec<Vec<[f32; 4]>>, [f32; 2]) {
    let recs = data::training();
    let pooled = |c: usize| {
        let all: Vec<f64> = recs
            .iter()
            .flat_map(|r| {
                if c == 0 {
                    r.series.heave_m.clone()
                } else {
                    r.series.pitch_rad.clone()
                }
            })
            .collect();
        seakeeping::stats::std_dev(&all)
    };
    let scale = [pooled(0), pooled(1)];
    let xs = recs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let clean: Vec<[f64; 2]> = r
                .series
                .heave_m
                .iter()
                .zip(&r.series.pitch_rad)
                .map(|(h, p)| [*h, *p])
                .collect();
            let input = if noisy {
                crate::lstm::noisy_filtered(&clean, 1000 + i as u64)
            } else {
                clean.clone()
            };
            input
                .iter()
                .zip(&clean)
                .map(|(u, y)| {
                    [
                        (u[0] / scale[0]) as f32,
                        (u[1] / scale[1]) as f32,
                        (y[0] / scale[0]) as f32,
                        (y[1] / scale[1]) as f32,
                    ]
                })
                .collect()
        })
        .collect();
    (xs, [scale[0] as f32, scale[1] as f32])
}

/// Per-epoch record of a training run.
#[derive(Debug, Clone)]
pub struct EpochLog {
    pub epoch: usize,
    pub lr: f64,
    /// Mean training MSE (normalised units) over the epoch's chunks.
    pub train_mse: f64,
    /// Wall time of the epoch [s].
    pub seconds: f64,
    /// Validation nRMSE at 3 s [heave, pitch] on [`validation_series`] (f32 FMU step).
    pub val_nrmse_3s: [f64; 2],
}

/// A held-out validation record: Hs 3 m, Tp 12 s, γ 3.3, seed 1001 (no Fig. 4 record uses it),
/// 600 s at 0.1 s. Used for monitoring only, never for selection.
pub fn validation_series() -> seakeeping::synth::BargeSeries {
    let sea = seakeeping::sea::SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: 3.3,
    };
    seakeeping::synth::generate(
        &sea,
        &seakeeping::rao::RaoTable::embedded_default(),
        1001,
        600.0,
        DT_S,
    )
}

/// nRMSE (RMSE / std of the clean `truth`) of `net` at `k` steps, fed `input`, after the
/// warm-up.
pub fn nrmse_at(net: &StreamNet, input: &[[f64; 2]], truth: &[[f64; 2]], k: usize) -> [f64; 2] {
    let mut st = LstmState::zeros(net.hidden);
    let mut se = [0.0; 2];
    let mut n = 0usize;
    for t in 0..input.len().min(truth.len()).saturating_sub(k) {
        net.step(net.normalise(input[t]), &mut st);
        if t < net.warmup {
            continue;
        }
        let (h, p) = net.trajectory(&st);
        se[0] += (h[k - 1] - truth[t + k][0]).powi(2);
        se[1] += (p[k - 1] - truth[t + k][1]).powi(2);
        n += 1;
    }
    let col = |c: usize| truth.iter().map(|v| v[c]).collect::<Vec<_>>();
    let sd = [
        seakeeping::stats::std_dev(&col(0)),
        seakeeping::stats::std_dev(&col(1)),
    ];
    [
        (se[0] / n.max(1) as f64).sqrt() / sd[0],
        (se[1] / n.max(1) as f64).sqrt() / sd[1],
    ]
}

/// Train with `cfg`; `on_epoch` sees each epoch's log (printing, benchmarks).
pub fn train(cfg: &StreamConfig, on_epoch: impl FnMut(&EpochLog)) -> Result<StreamNet> {
    let (recs, scale) = normalised_training(cfg.noisy);
    train_on(cfg, &recs, scale, on_epoch)
}

/// [`train`] on prepared records (from [`normalised_training`]; benchmarks time this part).
pub fn train_on(
    cfg: &StreamConfig,
    recs: &[Vec<[f32; 4]>],
    scale: [f32; 2],
    mut on_epoch: impl FnMut(&EpochLog),
) -> Result<StreamNet> {
    let dev = Device::Cpu;
    let model = CandleStream::init(cfg, &dev)?;
    let mut opt = AdamW::new(
        model.vars(),
        ParamsAdamW {
            lr: cfg.lr,
            weight_decay: 0.0,
            ..Default::default()
        },
    )?;
    let m = cfg.horizon_steps;
    let spr = cfg.streams_per_record.max(1);
    let b = recs.len() * spr;
    let n_rec = recs
        .iter()
        .map(|r| r.len())
        .min()
        .context("no training records")?;
    let len = n_rec / spr;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed.wrapping_add(0x5eed));
    let val = validation_series();
    let val_truth: Vec<[f64; 2]> = val
        .heave_m
        .iter()
        .zip(&val.pitch_rad)
        .map(|(h, p)| [*h, *p])
        .collect();
    let val_input = if cfg.noisy {
        crate::lstm::noisy_filtered(&val_truth, 3000)
    } else {
        val_truth.clone()
    };
    let training = format!(
        "{} (barge_motion synth, 2000 s at 0.1 s, pooled-std normalised); streams {}x{} samples, TBPTT {}, epochs {}, Adam lr {} x{} every {} epochs, seed {}{}",
        seakeeping::sea::FIG4_PRESETS
            .iter()
            .filter(|p| p.role == seakeeping::sea::Role::Train)
            .map(|p| format!("Fig.4 #{} Hs {} m Tp {} s seed {}", p.index, p.sea.hs_m, p.sea.tp_s, p.seed))
            .collect::<Vec<_>>()
            .join("; "),
        b, len, cfg.tbptt, cfg.epochs, cfg.lr, cfg.lr_decay, cfg.decay_every, cfg.seed,
        if cfg.noisy {
            "; inputs noisy + Eq. 21 low-pass filtered (sensor_filter defaults, noise seeds 1000 + record), targets clean"
        } else {
            ""
        }
    );
    let mut steps = 0usize;
    let mut net = model.to_net(cfg, scale, training.clone())?;
    'epochs: for epoch in 0..cfg.epochs {
        let t0 = Instant::now();
        let lr = cfg.lr * cfg.lr_decay.powi((epoch / cfg.decay_every.max(1)) as i32);
        opt.set_learning_rate(lr);
        let offsets: Vec<usize> = recs.iter().map(|r| rng.gen_range(0..r.len())).collect();
        let mut h = Tensor::zeros((b, cfg.hidden), DType::F32, &dev)?;
        let mut c = h.clone();
        let (mut sum, mut count) = (0.0, 0usize);
        let mut p0 = 0;
        while p0 < len {
            let t = cfg.tbptt.min(len - p0);
            let mut xin = Vec::with_capacity(b * t * 2);
            let mut yt = Vec::with_capacity(b * t * 2 * m);
            for (ri, r) in recs.iter().enumerate() {
                let n = r.len();
                for s in 0..spr {
                    let base = offsets[ri] + s * len + p0;
                    for k in 0..t {
                        let j = base + k;
                        xin.extend_from_slice(&r[j % n][..2]);
                        for ch in 0..2 {
                            for q in 1..=m {
                                yt.push(r[(j + q) % n][2 + ch]);
                            }
                        }
                    }
                }
            }
            let x = Tensor::from_vec(xin, (b, t, 2), &dev)?;
            let y = Tensor::from_vec(yt, (b, t, 2 * m), &dev)?;
            let (pred, hn, cn) = model.forward(&x, &h, &c)?;
            let skip = cfg.mask_first.saturating_sub(p0).min(t);
            if skip < t {
                let d = (pred.narrow(1, skip, t - skip)? - y.narrow(1, skip, t - skip)?)?;
                let loss = d.sqr()?.mean_all()?;
                opt.backward_step(&loss)?;
                sum += loss.to_scalar::<f32>()? as f64;
                count += 1;
                steps += 1;
            }
            h = hn.detach();
            c = cn.detach();
            p0 += t;
            if cfg.max_steps.is_some_and(|ms| steps >= ms) {
                net = model.to_net(cfg, scale, training.clone())?;
                break 'epochs;
            }
        }
        net = model.to_net(cfg, scale, training.clone())?;
        let log = EpochLog {
            epoch,
            lr,
            train_mse: sum / count.max(1) as f64,
            seconds: t0.elapsed().as_secs_f64(),
            val_nrmse_3s: nrmse_at(&net, &val_input, &val_truth, 30),
        };
        on_epoch(&log);
    }
    Ok(net)
}

#[cfg(test)]
mod tests {
    use super::*;
    use predictor_common::weights::TrainedNet as _;
    use std::path::PathBuf;

    fn shipped() -> StreamNet {
        let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fmus/predictor_lstm_stream/resources")
            .join(predictor_lstm_stream::WEIGHTS_FILE);
        StreamNet::from_file(&p).expect("shipped streaming weights")
    }

    /// Same seed ⇒ bit-identical weights; another seed ⇒ different weights (tiny network, three
    /// optimizer steps, so the test is cheap).
    #[test]
    fn training_is_deterministic_by_seed() {
        let (recs, scale) = normalised_training(false);
        let recs: Vec<Vec<[f32; 4]>> = recs.into_iter().map(|r| r[..2000].to_vec()).collect();
        let cfg = StreamConfig {
            hidden: 6,
            fc: 8,
            horizon_steps: 5,
            streams_per_record: 2,
            tbptt: 20,
            epochs: 1,
            mask_first: 5,
            max_steps: Some(3),
            ..StreamConfig::default()
        };
        let a = train_on(&cfg, &recs, scale, |_| {}).unwrap();
        let b = train_on(&cfg, &recs, scale, |_| {}).unwrap();
        assert_eq!(a, b);
        let c = train_on(&StreamConfig { seed: 2, ..cfg }, &recs, scale, |_| {}).unwrap();
        assert_ne!(a.w_hh, c.w_hh);
    }

    /// The FMU's hand-written f32 step + head gives the numbers of the candle forward pass
    /// used in training, over 600 samples of the test record (state carried across six
    /// 100-step chunks on the candle side). Tolerance: 1e-4 (normalised units) plus a
    /// rounding bound of the head's last layer, 1e-5 × Σ_j |W2_ij · a_j| (a the hidden
    /// activations): both sides sum in f32 in different orders, and a read-out fitted by least
    /// squares on strongly correlated features has terms much larger than its output.
    #[test]
    fn fmu_step_is_pinned_to_candle() {
        let net = shipped();
        let dev = Device::Cpu;
        let cm = CandleStream::from_net(&net, &dev).unwrap();
        let rec = data::test();
        let samples: Vec<[f64; 2]> = rec
            .series
            .heave_m
            .iter()
            .zip(&rec.series.pitch_rad)
            .take(600)
            .map(|(h, p)| [*h, *p])
            .collect();
        // Per step: the FMU's output and the rounding bound of its last layer.
        let mut st = LstmState::zeros(net.hidden);
        let mut bound = vec![];
        for s in &samples {
            net.step(net.normalise(*s), &mut st);
            let a: Vec<f32> = net
                .fc1_w
                .chunks_exact(net.hidden)
                .zip(&net.fc1_b)
                .map(|(r, b)| (r.iter().zip(&st.h).map(|(w, h)| w * h).sum::<f32>() + b).max(0.0))
                .collect();
            bound.push(
                net.fc2_w
                    .chunks_exact(net.fc)
                    .map(|r| {
                        1e-4 + 1e-5 * r.iter().zip(&a).map(|(w, v)| (w * v).abs()).sum::<f32>()
                    })
                    .collect::<Vec<f32>>(),
            );
        }
        let fmu = net.run_normalised(&samples);
        let mut h = Tensor::zeros((1, net.hidden), DType::F32, &dev).unwrap();
        let mut c = h.clone();
        let mut worst = 0.0f32;
        let mut worst_bound = f32::INFINITY;
        for chunk in samples.chunks(100).enumerate() {
            let (ci, ch) = chunk;
            let x: Vec<f32> = ch.iter().flat_map(|s| net.normalise(*s)).collect();
            let x = Tensor::from_vec(x, (1, ch.len(), 2), &dev).unwrap();
            let (y, hn, cn) = cm.forward(&x, &h, &c).unwrap();
            h = hn;
            c = cn;
            let y = y.squeeze(0).unwrap().to_vec2::<f32>().unwrap();
            for (k, row) in y.iter().enumerate() {
                let t = ci * 100 + k;
                for ((a, b), tol) in row.iter().zip(&fmu[t]).zip(&bound[t]) {
                    let d = (a - b).abs();
                    if d / tol > worst / worst_bound {
                        worst = d;
                        worst_bound = *tol;
                    }
                }
            }
        }
        assert!(
            worst <= worst_bound,
            "|candle − FMU| = {worst} exceeds its bound {worst_bound} (normalised units)"
        );
    }
}
