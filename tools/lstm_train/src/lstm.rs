//! `train`: the paper's windowed LSTM predictor (Sect. 3.1, Fig. 8, Table 2) trained with candle
//! on the CPU; writes the weights the `predictor_lstm` FMU reads (`fmus/predictor_lstm/src/net.rs`
//! documents the file).
//!
//! * Data ([`crate::data`]): the eight Fig. 4 training records (2000 s at 0.1 s). A sample is
//!   `x_k = [heave_k / s_h, pitch_k / s_p]`, `s_h`, `s_p` the std of the eight records pooled
//!   (stored in the file as `norm.scale`). A training pair is the window `x_{t-n+1..=t}` (n = 250,
//!   25 s) and the target `[heave_{t+1..=t+m}, pitch_{t+1..=t+m}]` (m = 50, 5 s), normalised the
//!   same way.
//! * Epoch: every `stride`-th window end t of every record, from a phase in `0..stride` drawn per
//!   record and epoch (so successive epochs see different windows), shuffled into mini-batches.
//!   With `--stride 1` an epoch is the paper's full pass (~158 000 windows).
//! * Network: LSTM(H) over the window, its last hidden state → FC 512 → ReLU → FC 512 → ReLU →
//!   FC 2m. The paper gives no activation between its FC layers: ReLU is our choice.
//! * Loss: MSE over the 2m normalised outputs. Optimiser: Adam (candle's AdamW, weight decay
//!   0), `lr_e = lr · decay^floor(e / decay_every)` (paper: lr 1e-4, decay 0.4 every 4 epochs,
//!   20 epochs).
//! * Initialisation: PyTorch's defaults (LSTM U(−1/√H, 1/√H); linear U(−1/√fan_in,
//!   1/√fan_in)) drawn from `ChaCha8Rng(seed)`: candle cannot seed its CPU generator. Same
//!   seed, options and thread count ⇒ the same weights.
//!
//! The LSTM cell is written out in candle ops (not `candle_nn::LSTM`) so that the input
//! projection of all n steps is one matmul; the pin test (`tests/lstm_pin.rs`) checks it against
//! `candle_nn::LSTM` and the FMU's forward pass.

use crate::data::{self, Record, DT_S};
use anyhow::{bail, Context, Result};
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use predictor_lstm::net::{self, LstmNet};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sensor_filter::sensor::{Sensor, SensorParams};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Training options (the `train` command's flags in brackets).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainConfig {
    /// LSTM hidden size H (`--hidden`).
    pub hidden: usize,
    /// Width of the two hidden FC layers (`--fc`, paper 512).
    pub fc: usize,
    /// Input window n [samples] (`--window`, paper 250).
    pub window: usize,
    /// Output horizon m [samples] (`--horizon-steps`, paper 50).
    pub horizon_steps: usize,
    /// Epochs (`--epochs`, paper 20).
    pub epochs: usize,
    /// Initial learning rate (`--lr`, paper 1e-4).
    pub lr: f64,
    /// Learning-rate factor (`--decay`, paper 0.4) applied every `decay_every` epochs
    /// (`--decay-every`, paper 4).
    pub decay: f64,
    pub decay_every: usize,
    /// Mini-batch size (`--batch`).
    pub batch: usize,
    /// Take every `stride`-th window end per record and epoch (`--stride`).
    pub stride: usize,
    /// Seed of initialisation, phases and shuffling (`--seed`).
    pub seed: u64,
    /// Train on noisy + low-pass filtered inputs against clean targets (`--noisy`).
    pub noisy: bool,
}

impl Default for TrainConfig {
    /// The shipped default: see `fmus/predictor_lstm/README.md` for why.
    fn default() -> Self {
        TrainConfig {
            hidden: 64,
            fc: 512,
            window: 250,
            horizon_steps: 50,
            epochs: 20,
            lr: 1e-3,
            decay: 0.4,
            decay_every: 4,
            batch: 64,
            stride: 25,
            seed: 1,
            noisy: false,
        }
    }
}

fn opt<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|s| s.as_str())
}

fn parse<T: std::str::FromStr>(args: &[String], name: &str, dst: &mut T) -> Result<()>
where
    T::Err: std::fmt::Display,
{
    if let Some(s) = opt(args, name) {
        *dst = s
            .parse()
            .map_err(|e| anyhow::anyhow!("{name}: cannot parse {s:?}: {e}"))?;
    }
    Ok(())
}

impl TrainConfig {
    /// The paper's schedule (lr 1e-4, ×0.4 every 4 epochs, 20 epochs) at the default size.
    pub fn paper_schedule() -> Self {
        TrainConfig {
            lr: 1e-4,
            ..TrainConfig::default()
        }
    }

    /// Parse `--hidden --fc --window --horizon-steps --epochs --lr --decay --decay-every
    /// --batch --stride --seed --noisy` over the defaults. (`run_cli` also reads `--out FILE`,
    /// `--threads T` (default 1), `--time-steps K` (time K steps, write nothing) and
    /// `--eval FILE` (evaluate a weights file on the test sea).)
    pub fn from_args(args: &[String]) -> Result<Self> {
        let mut c = TrainConfig::default();
        parse(args, "--hidden", &mut c.hidden)?;
        parse(args, "--fc", &mut c.fc)?;
        parse(args, "--window", &mut c.window)?;
        parse(args, "--horizon-steps", &mut c.horizon_steps)?;
        parse(args, "--epochs", &mut c.epochs)?;
        parse(args, "--lr", &mut c.lr)?;
        parse(args, "--decay", &mut c.decay)?;
        parse(args, "--decay-every", &mut c.decay_every)?;
        parse(args, "--batch", &mut c.batch)?;
        parse(args, "--stride", &mut c.stride)?;
        parse(args, "--seed", &mut c.seed)?;
        c.noisy = args.iter().any(|a| a == "--noisy");
        if c.hidden == 0 || c.fc == 0 || c.window == 0 || c.horizon_steps == 0 {
            bail!("--hidden, --fc, --window, --horizon-steps must be >= 1");
        }
        if c.batch == 0 || c.stride == 0 || c.decay_every == 0 {
            bail!("--batch, --stride, --decay-every must be >= 1");
        }
        if !(c.lr > 0.0 && c.decay > 0.0) {
            bail!("--lr and --decay must be > 0");
        }
        Ok(c)
    }

    /// Learning rate of epoch `e` (0-based).
    pub fn lr_at(&self, e: usize) -> f64 {
        self.lr * self.decay.powi((e / self.decay_every) as i32)
    }

    /// The command line that reproduces this configuration.
    pub fn command(&self) -> String {
        format!(
            "cargo run -p lstm_train --release -- train --hidden {} --fc {} --window {} --horizon-steps {} --epochs {} --lr {} --decay {} --decay-every {} --batch {} --stride {} --seed {}{}",
            self.hidden, self.fc, self.window, self.horizon_steps, self.epochs, self.lr, self.decay,
            self.decay_every, self.batch, self.stride, self.seed, if self.noisy { " --noisy" } else { "" }
        )
    }
}

/// A record as the network sees it: inputs (possibly noisy + filtered) and clean targets,
/// `[heave_m, pitch_rad]` per sample.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub input: Vec<[f64; 2]>,
    pub target: Vec<[f64; 2]>,
}

/// Noise and filter of the `--noisy` option: the sensor_filter defaults (white noise, Eq. 21
/// low-pass at 0.1 s sampling), `seed` selecting the noise stream. Output k is the filtered
/// value the sensor FMU shows at t_k, after taking sample k.
pub fn noisy_filtered(x: &[[f64; 2]], seed: u64) -> Vec<[f64; 2]> {
    let p = SensorParams {
        seed,
        ..SensorParams::defaults()
    };
    let mut s = Sensor::new(p, 0.0);
    x.iter()
        .enumerate()
        .map(|(k, u)| {
            s.take_sample(*u);
            let o = s.outputs(k as f64 * DT_S);
            [o[0].filtered, o[1].filtered]
        })
        .collect()
}

/// The records as [`Series`]; with `noisy`, inputs are noisy + filtered (noise seed = 1000 +
/// record index, so train and test streams differ).
pub fn series(records: &[Record], noisy: bool) -> Vec<Series> {
    records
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
            Series {
                label: r.label.clone(),
                input: if noisy {
                    noisy_filtered(&clean, 1000 + i as u64)
                } else {
                    clean.clone()
                },
                target: clean,
            }
        })
        .collect()
}

/// Pooled std of the clean training targets per channel: the normalisation divisors.
pub fn pooled_scale(train: &[Series]) -> [f64; 2] {
    let mut out = [0.0; 2];
    for (c, o) in out.iter_mut().enumerate() {
        let all: Vec<f64> = train
            .iter()
            .flat_map(|s| s.target.iter().map(move |v| v[c]))
            .collect();
        *o = data::std(&all);
    }
    out
}

/// Window ends t usable in a series of length `len`: `n-1 ..= len-1-m`.
pub fn window_ends(len: usize, n: usize, m: usize) -> std::ops::RangeInclusive<usize> {
    (n - 1)..=(len.saturating_sub(m + 1)).max(n - 1)
}

/// Fill `x` (n·2 values) and `y` (2m values, heave then pitch) for the window ending at `t`.
fn fill(
    s: &Series,
    t: usize,
    n: usize,
    m: usize,
    scale: [f64; 2],
    x: &mut Vec<f32>,
    y: &mut Vec<f32>,
) {
    for v in &s.input[t + 1 - n..=t] {
        x.push((v[0] / scale[0]) as f32);
        x.push((v[1] / scale[1]) as f32);
    }
    for c in 0..2 {
        for v in &s.target[t + 1..=t + m] {
            y.push((v[c] / scale[c]) as f32);
        }
    }
}

/// The candle side of the network: the same tensors as [`LstmNet`].
pub struct CandleNet {
    pub hidden: usize,
    pub w_ih: Var,
    pub w_hh: Var,
    pub b_ih: Var,
    pub b_hh: Var,
    pub fc1_w: Var,
    pub fc1_b: Var,
    pub fc2_w: Var,
    pub fc2_b: Var,
    pub fc3_w: Var,
    pub fc3_b: Var,
}

fn uniform(rng: &mut ChaCha8Rng, shape: &[usize], bound: f64, dev: &Device) -> Result<Var> {
    let n: usize = shape.iter().product();
    let v: Vec<f32> = (0..n)
        .map(|_| rng.gen_range(-bound..bound) as f32)
        .collect();
    Ok(Var::from_tensor(&Tensor::from_vec(v, shape, dev)?)?)
}

impl CandleNet {
    /// PyTorch default initialisation from `ChaCha8Rng(seed)`.
    pub fn init(cfg: &TrainConfig, dev: &Device) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let (h, f, m2) = (cfg.hidden, cfg.fc, 2 * cfg.horizon_steps);
        let kh = 1.0 / (h as f64).sqrt();
        let kf = 1.0 / (f as f64).sqrt();
        Ok(CandleNet {
            hidden: h,
            w_ih: uniform(&mut rng, &[4 * h, 2], kh, dev)?,
            w_hh: uniform(&mut rng, &[4 * h, h], kh, dev)?,
            b_ih: uniform(&mut rng, &[4 * h], kh, dev)?,
            b_hh: uniform(&mut rng, &[4 * h], kh, dev)?,
            fc1_w: uniform(&mut rng, &[f, h], kh, dev)?,
            fc1_b: uniform(&mut rng, &[f], kh, dev)?,
            fc2_w: uniform(&mut rng, &[f, f], kf, dev)?,
            fc2_b: uniform(&mut rng, &[f], kf, dev)?,
            fc3_w: uniform(&mut rng, &[m2, f], kf, dev)?,
            fc3_b: uniform(&mut rng, &[m2], kf, dev)?,
        })
    }

    /// From the FMU's weights (for the pin test and for evaluation).
    pub fn from_net(n: &LstmNet, dev: &Device) -> Result<Self> {
        let t = |v: &[f32], shape: &[usize]| -> Result<Var> {
            Ok(Var::from_tensor(&Tensor::from_vec(
                v.to_vec(),
                shape,
                dev,
            )?)?)
        };
        let (h, f, m2) = (n.hidden, n.fc, 2 * n.horizon_steps);
        Ok(CandleNet {
            hidden: h,
            w_ih: t(&n.w_ih, &[4 * h, 2])?,
            w_hh: t(&n.w_hh, &[4 * h, h])?,
            b_ih: t(&n.b_ih, &[4 * h])?,
            b_hh: t(&n.b_hh, &[4 * h])?,
            fc1_w: t(&n.fc1_w, &[f, h])?,
            fc1_b: t(&n.fc1_b, &[f])?,
            fc2_w: t(&n.fc2_w, &[f, f])?,
            fc2_b: t(&n.fc2_b, &[f])?,
            fc3_w: t(&n.fc3_w, &[m2, f])?,
            fc3_b: t(&n.fc3_b, &[m2])?,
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
            self.fc3_w.clone(),
            self.fc3_b.clone(),
        ]
    }

    /// Final hidden state of the LSTM over `x` [B, n, 2] (Eq. 20, gates i, f, g, o).
    ///
    /// Per step: `g = [x_t, 1]·[W_ih | b_ih + b_hh]ᵀ + h·W_hhᵀ`, then the fused element-wise
    /// cell ops [`cell::CellC`], [`cell::CellH`] (their backward written out). The inputs are
    /// constants, so slicing them per step costs nothing in the backward pass.
    pub fn lstm_last(&self, x: &Tensor) -> Result<Tensor> {
        let (b, n, _) = x.dims3()?;
        let h = self.hidden;
        let bias = (self.b_ih.as_tensor() + self.b_hh.as_tensor())?.unsqueeze(1)?;
        let w_aug_t = Tensor::cat(&[self.w_ih.as_tensor(), &bias], 1)?
            .t()?
            .contiguous()?;
        let whh_t = self.w_hh.as_tensor().t()?.contiguous()?;
        let ones = Tensor::ones((b, n, 1), DType::F32, x.device())?;
        // [n, B, 3], detached: no gradient flows to the data.
        let xa = Tensor::cat(&[&x.detach(), &ones], 2)?
            .transpose(0, 1)?
            .contiguous()?;
        let mut hs = Tensor::zeros((b, h), DType::F32, x.device())?;
        let mut cs = hs.clone();
        for t in 0..n {
            let xg = xa.get(t)?.matmul(&w_aug_t)?;
            let g = if t == 0 {
                xg
            } else {
                (xg + hs.matmul(&whh_t)?)?
            };
            cs = g.apply_op2(&cs, cell::CellC)?;
            hs = g.apply_op2(&cs, cell::CellH)?;
        }
        Ok(hs)
    }

    /// The FC head on the last hidden state: [B, 2m] normalised outputs.
    pub fn head(&self, h: &Tensor) -> Result<Tensor> {
        let lin = |x: &Tensor, w: &Var, b: &Var| -> Result<Tensor> {
            Ok(x.matmul(&w.as_tensor().t()?)?
                .broadcast_add(b.as_tensor())?)
        };
        let a1 = lin(h, &self.fc1_w, &self.fc1_b)?.relu()?;
        let a2 = lin(&a1, &self.fc2_w, &self.fc2_b)?.relu()?;
        lin(&a2, &self.fc3_w, &self.fc3_b)
    }

    /// Forward pass: `x` [B, n, 2] normalised → [B, 2m] normalised.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.head(&self.lstm_last(x)?)
    }

    /// The weights as the FMU's network (f32, not yet rounded to the file's F16).
    pub fn to_net(&self, cfg: &TrainConfig, scale: [f64; 2], training: String) -> Result<LstmNet> {
        let v =
            |x: &Var| -> Result<Vec<f32>> { Ok(x.as_tensor().flatten_all()?.to_vec1::<f32>()?) };
        Ok(LstmNet {
            hidden: cfg.hidden,
            fc: cfg.fc,
            window: cfg.window,
            horizon_steps: cfg.horizon_steps,
            dt_s: DT_S,
            scale,
            trained_by: cfg.command(),
            training,
            w_ih: v(&self.w_ih)?,
            w_hh: v(&self.w_hh)?,
            b_ih: v(&self.b_ih)?,
            b_hh: v(&self.b_hh)?,
            fc1_w: v(&self.fc1_w)?,
            fc1_b: v(&self.fc1_b)?,
            fc2_w: v(&self.fc2_w)?,
            fc2_b: v(&self.fc2_b)?,
            fc3_w: v(&self.fc3_w)?,
            fc3_b: v(&self.fc3_b)?,
        })
    }
}

/// One epoch's figures.
#[derive(Debug, Clone)]
pub struct EpochLog {
    pub epoch: usize,
    pub lr: f64,
    pub steps: usize,
    pub train_mse: f64,
    pub seconds: f64,
}

/// Window ends of one epoch: (series index, t), every `stride`-th from a random phase, shuffled.
fn epoch_windows(train: &[Series], cfg: &TrainConfig, rng: &mut ChaCha8Rng) -> Vec<(usize, usize)> {
    let mut w = Vec::new();
    for (i, s) in train.iter().enumerate() {
        let r = window_ends(s.input.len(), cfg.window, cfg.horizon_steps);
        let phase = rng.gen_range(0..cfg.stride);
        w.extend(r.skip(phase).step_by(cfg.stride).map(|t| (i, t)));
    }
    w.shuffle(rng);
    w
}

/// A batch as tensors.
fn batch(
    train: &[Series],
    idx: &[(usize, usize)],
    cfg: &TrainConfig,
    scale: [f64; 2],
    dev: &Device,
) -> Result<(Tensor, Tensor)> {
    let (n, m) = (cfg.window, cfg.horizon_steps);
    let mut x = Vec::with_capacity(idx.len() * n * 2);
    let mut y = Vec::with_capacity(idx.len() * 2 * m);
    for &(i, t) in idx {
        fill(&train[i], t, n, m, scale, &mut x, &mut y);
    }
    Ok((
        Tensor::from_vec(x, (idx.len(), n, 2), dev)?,
        Tensor::from_vec(y, (idx.len(), 2 * m), dev)?,
    ))
}

/// Train on `train`; `max_steps` stops early (timing runs). Returns the network and the scale.
pub fn train(
    cfg: &TrainConfig,
    train: &[Series],
    max_steps: Option<usize>,
    mut on_epoch: impl FnMut(&EpochLog),
) -> Result<(CandleNet, [f64; 2])> {
    let dev = Device::Cpu;
    let scale = pooled_scale(train);
    let net = CandleNet::init(cfg, &dev)?;
    let mut opt = AdamW::new(
        net.vars(),
        ParamsAdamW {
            lr: cfg.lr,
            weight_decay: 0.0,
            ..ParamsAdamW::default()
        },
    )?;
    // Phases and shuffles use their own stream, so they do not depend on the network size.
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x005e_ed0f_da7a);
    let mut steps = 0usize;
    for e in 0..cfg.epochs {
        let lr = cfg.lr_at(e);
        opt.set_learning_rate(lr);
        let t0 = Instant::now();
        let w = epoch_windows(train, cfg, &mut rng);
        let (mut se, mut k) = (0.0, 0usize);
        for chunk in w.chunks(cfg.batch) {
            let (x, y) = batch(train, chunk, cfg, scale, &dev)?;
            let loss = candle_nn::loss::mse(&net.forward(&x)?, &y)?;
            opt.backward_step(&loss)?;
            se += loss.to_scalar::<f32>()? as f64;
            k += 1;
            steps += 1;
            if max_steps.is_some_and(|s| steps >= s) {
                break;
            }
        }
        on_epoch(&EpochLog {
            epoch: e + 1,
            lr,
            steps: k,
            train_mse: se / k.max(1) as f64,
            seconds: t0.elapsed().as_secs_f64(),
        });
        if max_steps.is_some_and(|s| steps >= s) {
            break;
        }
    }
    Ok((net, scale))
}

/// Horizons of the evaluation [s].
pub const EVAL_HORIZONS_S: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];

/// nRMSE (RMSE / STD of the clean target record) of `net` and of persistence on `s`, at
/// [`EVAL_HORIZONS_S`], over window ends every `stride` samples: `[net, persistence]`, each
/// `[horizon][heave, pitch]`.
pub fn evaluate(net: &LstmNet, s: &Series, stride: usize) -> [[[f64; 2]; 6]; 2] {
    let (n, m) = (net.window, net.horizon_steps);
    let sd = [
        data::std(&s.target.iter().map(|v| v[0]).collect::<Vec<_>>()),
        data::std(&s.target.iter().map(|v| v[1]).collect::<Vec<_>>()),
    ];
    let ks: Vec<usize> = EVAL_HORIZONS_S
        .iter()
        .map(|h| (h / DT_S).round() as usize)
        .collect();
    let mut se = [[[0.0; 2]; 6]; 2];
    let mut cnt = 0usize;
    for t in window_ends(s.input.len(), n, m).step_by(stride.max(1)) {
        let traj = net.predict_trajectory(&s.input[t + 1 - n..=t]);
        for (j, &k) in ks.iter().enumerate() {
            if k == 0 || k > m {
                continue;
            }
            for c in 0..2 {
                let truth = s.target[t + k][c];
                let e = traj[c * m + k - 1] - truth;
                let p = s.input[t][c] - truth;
                se[0][j][c] += e * e;
                se[1][j][c] += p * p;
            }
        }
        cnt += 1;
    }
    let mut out = [[[0.0; 2]; 6]; 2];
    for a in 0..2 {
        for j in 0..6 {
            for c in 0..2 {
                out[a][j][c] = (se[a][j][c] / cnt.max(1) as f64).sqrt() / sd[c];
            }
        }
    }
    out
}

/// Round the weights to F16 as the file stores them (serialise and read back).
pub fn as_stored(net: &LstmNet) -> Result<(LstmNet, Vec<u8>)> {
    let bytes = net::serialize(&net.to_tensors(), &net.metadata(), safetensors::Dtype::F16)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let back = LstmNet::from_bytes(&bytes, "in-memory").map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok((back, bytes))
}

/// Print an evaluation table.
pub fn print_eval(name: &str, ev: &[[[f64; 2]; 6]; 2]) {
    println!("{name}: test nRMSE (RMSE / STD), heave | pitch");
    println!("horizon_s  lstm_heave  persist_heave  lstm_pitch  persist_pitch");
    for (j, h) in EVAL_HORIZONS_S.iter().enumerate() {
        println!(
            "{h:9.1}  {:10.4}  {:13.4}  {:10.4}  {:13.4}",
            ev[0][j][0], ev[1][j][0], ev[0][j][1], ev[1][j][1]
        );
    }
}

/// Evaluate `net` on `test` every 5 samples, print the inference time and the nRMSE table.
pub fn report_eval(net: &LstmNet, test: &Series) {
    let t_ev = Instant::now();
    let ev = evaluate(net, test, 5);
    let n_pred = window_ends(test.input.len(), net.window, net.horizon_steps)
        .step_by(5)
        .count();
    println!(
        "inference (FMU forward pass, 1 thread): {:.2} ms per prediction over {n_pred} windows",
        1e3 * t_ev.elapsed().as_secs_f64() / n_pred as f64
    );
    print_eval(&test.label, &ev);
}

/// The `train` command: `args` are the options after `train`.
pub fn run_cli(args: &[String], workspace_root: &Path) -> Result<()> {
    let cfg = TrainConfig::from_args(args)?;
    let threads: usize = opt(args, "--threads")
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1);
    // candle's CPU matmul uses rayon; the count is read at first use. The shipped weights were
    // trained on 1 thread (also the fastest on a loaded 2-core machine).
    std::env::set_var("RAYON_NUM_THREADS", threads.to_string());
    let time_steps: Option<usize> = opt(args, "--time-steps").map(|s| s.parse()).transpose()?;
    let chain = if cfg.noisy {
        crate::seas::Chain::NoisyEq21
    } else {
        crate::seas::Chain::Clean
    };
    let out = opt(args, "--out").map(PathBuf::from).unwrap_or_else(|| {
        workspace_root
            .join("fmus/predictor_lstm/resources")
            .join(crate::bank::set_file("lstm", chain))
    });
    if let Some(f) = opt(args, "--eval") {
        // Evaluation only: the weights in FILE on the test sea (inputs noisy with --noisy).
        let net = LstmNet::from_file(Path::new(f)).map_err(|e| anyhow::anyhow!("{e}"))?;
        let test = series(&[data::test()], cfg.noisy).remove(0);
        report_eval(&net, &test);
        return Ok(());
    }
    println!("train {cfg:?} threads {threads}");
    let t_data = Instant::now();
    let recs = data::training();
    let tr = series(&recs, cfg.noisy);
    let test = series(&[data::test()], cfg.noisy).remove(0);
    println!(
        "data: {} training records, {:.1} s",
        tr.len(),
        t_data.elapsed().as_secs_f64()
    );

    if let Some(k) = time_steps {
        // Timing only: k optimiser steps, no file written.
        let t0 = Instant::now();
        let mut first = None;
        train(&cfg, &tr, Some(k), |l| {
            first.get_or_insert(l.seconds);
        })?;
        let s = t0.elapsed().as_secs_f64();
        println!(
            "timing: H {} batch {} n {}: {k} steps in {s:.2} s = {:.3} s/step",
            cfg.hidden,
            cfg.batch,
            cfg.window,
            first.unwrap_or(s) / k as f64
        );
        return Ok(());
    }

    let t0 = Instant::now();
    println!("epoch  lr        steps  train_mse  seconds");
    let (cnet, scale) = train(&cfg, &tr, None, |l| {
        println!(
            "{:5}  {:.2e}  {:5}  {:.5}    {:.1}",
            l.epoch, l.lr, l.steps, l.train_mse, l.seconds
        )
    })?;
    let train_s = t0.elapsed().as_secs_f64();
    let training = format!(
        "{}{} (barge_motion synth, 2000 s at 0.1 s); normalised by the pooled training std; {train_s:.0} s on {threads} threads",
        tr.iter().map(|s| s.label.as_str()).collect::<Vec<_>>().join("; "),
        if cfg.noisy { "; inputs noisy + low-pass filtered, targets clean" } else { "" }
    );
    let (stored, _) = as_stored(&cnet.to_net(&cfg, scale, training)?)?;
    // The file declares the chain it was trained for (the FMU selects sets by it).
    let bytes = crate::bank::windowed_bytes(&stored, chain, safetensors::Dtype::F16)?;
    std::fs::write(&out, &bytes).with_context(|| format!("writing {}", out.display()))?;
    println!(
        "wrote {} ({} bytes, F16); training {train_s:.1} s ({:.1} s/epoch)",
        out.display(),
        bytes.len(),
        train_s / cfg.epochs.max(1) as f64
    );
    report_eval(&stored, &test);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::IndexOp;

    /// The cell in plain candle ops (as `candle_nn::LSTM` writes it), for the gradient check.
    fn reference_last(net: &CandleNet, x: &Tensor) -> Result<Tensor> {
        let (b, n, _) = x.dims3()?;
        let h = net.hidden;
        let mut hs = Tensor::zeros((b, h), DType::F32, x.device())?;
        let mut cs = hs.clone();
        for t in 0..n {
            let xt = x.i((.., t, ..))?.contiguous()?;
            let g = xt
                .matmul(&net.w_ih.as_tensor().t()?)?
                .broadcast_add(net.b_ih.as_tensor())?
                .add(
                    &hs.matmul(&net.w_hh.as_tensor().t()?)?
                        .broadcast_add(net.b_hh.as_tensor())?,
                )?;
            let ch = g.chunk(4, 1)?;
            let i = candle_nn::ops::sigmoid(&ch[0])?;
            let f = candle_nn::ops::sigmoid(&ch[1])?;
            let gg = ch[2].tanh()?;
            let o = candle_nn::ops::sigmoid(&ch[3])?;
            cs = ((f * &cs)? + (i * gg)?)?;
            hs = (o * cs.tanh()?)?;
        }
        Ok(hs)
    }

    #[test]
    fn fused_cell_gradients_match_plain_candle_ops() {
        let cfg = TrainConfig {
            hidden: 5,
            fc: 7,
            window: 6,
            horizon_steps: 3,
            seed: 9,
            ..TrainConfig::default()
        };
        let dev = Device::Cpu;
        let net = CandleNet::init(&cfg, &dev).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let xv: Vec<f32> = (0..4 * 6 * 2).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let yv: Vec<f32> = (0..4 * 6).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let x = Tensor::from_vec(xv, (4, 6, 2), &dev).unwrap();
        let y = Tensor::from_vec(yv, (4, 6), &dev).unwrap();
        let fused = net.forward(&x).unwrap();
        let plain = net.head(&reference_last(&net, &x).unwrap()).unwrap();
        let d = (&fused - &plain).unwrap().abs().unwrap().max_all().unwrap();
        assert!(d.to_scalar::<f32>().unwrap() < 1e-6);
        let g1 = candle_nn::loss::mse(&fused, &y)
            .unwrap()
            .backward()
            .unwrap();
        let g2 = candle_nn::loss::mse(&plain, &y)
            .unwrap()
            .backward()
            .unwrap();
        for (k, v) in net.vars().iter().enumerate() {
            let a = g1
                .get(v.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let b = g2
                .get(v.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let scale = b.iter().fold(1e-6f32, |m, v| m.max(v.abs()));
            for (p, q) in a.iter().zip(&b) {
                assert!(
                    (p - q).abs() <= 1e-5 * scale,
                    "var {k}: fused {p} vs plain {q}"
                );
            }
        }
    }

    #[test]
    fn schedule_and_options() {
        let c = TrainConfig::paper_schedule();
        assert_eq!(c.lr_at(0), 1e-4);
        assert!(
            (c.lr_at(4) - 4e-5).abs() < 1e-18
                && (c.lr_at(19) - 1e-4 * 0.4f64.powi(4)).abs() < 1e-18
        );
        let a: Vec<String> = "--hidden 8 --lr 0.01 --noisy"
            .split(' ')
            .map(String::from)
            .collect();
        let c = TrainConfig::from_args(&a).unwrap();
        assert_eq!((c.hidden, c.lr, c.noisy), (8, 0.01, true));
        assert!(TrainConfig::from_args(&["--stride".into(), "0".into()]).is_err());
    }

    #[test]
    fn training_is_deterministic_by_seed() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
        let recs = data::training();
        let tr = series(&recs[..2], false);
        let cfg = TrainConfig {
            hidden: 4,
            fc: 8,
            window: 20,
            horizon_steps: 5,
            epochs: 2,
            stride: 400,
            batch: 16,
            ..TrainConfig::default()
        };
        let run = |c: &TrainConfig| {
            let (net, scale) = train(c, &tr, None, |_| {}).unwrap();
            net.to_net(c, scale, String::new()).unwrap()
        };
        let a = run(&cfg);
        assert_eq!(a, run(&cfg), "same seed, same weights");
        assert_ne!(
            a.fc3_w,
            run(&TrainConfig {
                seed: 2,
                ..cfg.clone()
            })
            .fc3_w
        );
    }

    #[test]
    fn windows_are_aligned() {
        let s = Series {
            label: "ramp".into(),
            input: (0..20).map(|k| [k as f64, -(k as f64)]).collect(),
            target: (0..20).map(|k| [k as f64, -(k as f64)]).collect(),
        };
        assert_eq!(window_ends(20, 5, 3), 4..=16);
        let (mut x, mut y) = (vec![], vec![]);
        fill(&s, 4, 5, 3, [1.0, 2.0], &mut x, &mut y);
        assert_eq!(x, vec![0., -0., 1., -0.5, 2., -1., 3., -1.5, 4., -2.]);
        assert_eq!(y, vec![5., 6., 7., -2.5, -3., -3.5]);
    }
}

/// Fused element-wise LSTM cell ops for candle, with their backward passes.
///
/// `g` = pre-activation gates [B, 4H] in the order i, f, g, o (PyTorch/candle layout).
/// * [`CellC`]: `(g, c_prev) ↦ c = σ(g_f)·c_prev + σ(g_i)·tanh(g_g)`;
/// * [`CellH`]: `(g, c) ↦ h = σ(g_o)·tanh(c)`.
pub mod cell {
    use candle_core::{CpuStorage, CustomOp2, Layout, Result, Shape, Tensor};

    fn slice<'a>(s: &'a CpuStorage, l: &Layout, what: &str) -> Result<&'a [f32]> {
        let CpuStorage::F32(v) = s else {
            candle_core::bail!("lstm cell: {what}: expected f32 storage");
        };
        match l.contiguous_offsets() {
            Some((a, b)) => Ok(&v[a..b]),
            None => candle_core::bail!("lstm cell: {what}: expected a contiguous tensor"),
        }
    }

    fn dims(lg: &Layout, lc: &Layout) -> Result<(usize, usize)> {
        let (b, h4) = lg.shape().dims2()?;
        let (b2, h) = lc.shape().dims2()?;
        if b != b2 || h4 != 4 * h {
            candle_core::bail!("lstm cell: gates [{b}, {h4}] vs state [{b2}, {h}]");
        }
        Ok((b, h))
    }

    fn sig(v: f32) -> f32 {
        1.0 / (1.0 + (-v).exp())
    }

    fn data(t: &Tensor) -> Result<Vec<f32>> {
        t.flatten_all()?.to_vec1::<f32>()
    }

    /// `c = σ(g_f)·c_prev + σ(g_i)·tanh(g_g)`.
    pub struct CellC;

    impl CustomOp2 for CellC {
        fn name(&self) -> &'static str {
            "lstm-cell-c"
        }
        fn cpu_fwd(
            &self,
            s1: &CpuStorage,
            l1: &Layout,
            s2: &CpuStorage,
            l2: &Layout,
        ) -> Result<(CpuStorage, Shape)> {
            let (b, h) = dims(l1, l2)?;
            let (g, c0) = (slice(s1, l1, "gates")?, slice(s2, l2, "c_prev")?);
            let mut out = vec![0f32; b * h];
            for r in 0..b {
                let gr = &g[r * 4 * h..(r + 1) * 4 * h];
                for j in 0..h {
                    out[r * h + j] =
                        sig(gr[h + j]) * c0[r * h + j] + sig(gr[j]) * gr[2 * h + j].tanh();
                }
            }
            Ok((CpuStorage::F32(out), Shape::from((b, h))))
        }
        fn bwd(
            &self,
            g: &Tensor,
            c0: &Tensor,
            _res: &Tensor,
            dc: &Tensor,
        ) -> Result<(Option<Tensor>, Option<Tensor>)> {
            let (b, h) = c0.dims2()?;
            let (gv, cv, dv) = (data(g)?, data(c0)?, data(dc)?);
            let mut dg = vec![0f32; b * 4 * h];
            let mut dc0 = vec![0f32; b * h];
            for r in 0..b {
                let gr = &gv[r * 4 * h..(r + 1) * 4 * h];
                let dgr = &mut dg[r * 4 * h..(r + 1) * 4 * h];
                for j in 0..h {
                    let d = dv[r * h + j];
                    let (si, sf, tg) = (sig(gr[j]), sig(gr[h + j]), gr[2 * h + j].tanh());
                    dgr[j] = d * tg * si * (1.0 - si);
                    dgr[h + j] = d * cv[r * h + j] * sf * (1.0 - sf);
                    dgr[2 * h + j] = d * si * (1.0 - tg * tg);
                    dc0[r * h + j] = d * sf;
                }
            }
            Ok((
                Some(Tensor::from_vec(dg, (b, 4 * h), g.device())?),
                Some(Tensor::from_vec(dc0, (b, h), g.device())?),
            ))
        }
    }

    /// `h = σ(g_o)·tanh(c)`.
    pub struct CellH;

    impl CustomOp2 for CellH {
        fn name(&self) -> &'static str {
            "lstm-cell-h"
        }
        fn cpu_fwd(
            &self,
            s1: &CpuStorage,
            l1: &Layout,
            s2: &CpuStorage,
            l2: &Layout,
        ) -> Result<(CpuStorage, Shape)> {
            let (b, h) = dims(l1, l2)?;
            let (g, c) = (slice(s1, l1, "gates")?, slice(s2, l2, "c")?);
            let mut out = vec![0f32; b * h];
            for r in 0..b {
                for j in 0..h {
                    out[r * h + j] = sig(g[r * 4 * h + 3 * h + j]) * c[r * h + j].tanh();
                }
            }
            Ok((CpuStorage::F32(out), Shape::from((b, h))))
        }
        fn bwd(
            &self,
            g: &Tensor,
            c: &Tensor,
            _res: &Tensor,
            dh: &Tensor,
        ) -> Result<(Option<Tensor>, Option<Tensor>)> {
            let (b, h) = c.dims2()?;
            let (gv, cv, dv) = (data(g)?, data(c)?, data(dh)?);
            let mut dg = vec![0f32; b * 4 * h];
            let mut dc = vec![0f32; b * h];
            for r in 0..b {
                for j in 0..h {
                    let d = dv[r * h + j];
                    let so = sig(gv[r * 4 * h + 3 * h + j]);
                    let tc = cv[r * h + j].tanh();
                    dg[r * 4 * h + 3 * h + j] = d * tc * so * (1.0 - so);
                    dc[r * h + j] = d * so * (1.0 - tc * tc);
                }
            }
            Ok((
                Some(Tensor::from_vec(dg, (b, 4 * h), g.device())?),
                Some(Tensor::from_vec(dc, (b, h), g.device())?),
            ))
        }
    }
}
