//! `eval`: accuracy of every barge-motion predictor on the test sea (Fig. 4 #5, Hs 3 m, Tp 12 s,
//! 2000 s at 0.1 s), written as CSV and SVG (paper Sect. 3.2, Figs. 9 and 11).
//!
//! Metric: normalised RMSE, nRMSE(k) = RMSE(ŷ(t + k·dt) − y(t + k·dt)) / std(y), y the *clean*
//! test signal (heave [m], pitch [rad]), at the horizons [`HORIZONS_S`] = 0.5, 1, 2, 3, 4, 5 s.
//! Every predictor is scored on the same prediction instants t = 300, 300 + stride, … (30 s of
//! history: the longest window used) up to N − 51, so the figures are comparable.
//!
//! Predictors ([`TrajectoryPredictor`]): persistence (ŷ = last sample), AR(p) per channel
//! (`predictor_ar`, iterated), the joint finite-window Wiener predictor (`predictor_wiener`,
//! computed for the *true* test spectrum, hence the linear ceiling), the windowed LSTM
//! (`predictor_lstm`, its FMU forward pass) and the streaming LSTM (`predictor_lstm_stream`,
//! its FMU step, fed every sample). All use exactly the FMUs' prediction code.
//!
//! Inputs: clean, or noisy + filtered ([`Inputs::NoisyFiltered`]: the `sensor_filter` defaults,
//! white noise 0.2 × the test-sea std and the Eq. 21 low-pass, noise seed 2000 — a stream used by
//! no training record), always scored against the clean signal. The predictors were trained /
//! fitted on clean data unless a noisy-trained LSTM file is present
//! (`fmus/predictor_lstm/resources/lstm_noisy_eq21.safetensors`, then listed as `lstm_noisy_eq21`).
//!
//! Outputs of [`run`] in the output folder:
//! * `nrmse_clean.csv`, `nrmse_noisy.csv` (+ `.svg`): predictor × horizon;
//! * `nrmse_vs_input_length.csv` (+ `.svg`): Fig. 9, input length 10, 15, 20, 25, 30 s for the
//!   windowed LSTM (short retrainings, see [`EvalOptions::fig9_epochs`]), AR (order = length/dt,
//!   refitted) and Wiener (window = length);
//! * `rolling_<input>.csv` (+ `rolling_<predictor>_<input>.svg`): Fig. 11, the rolling
//!   predictions at 0.5, 2 and 5 s against the truth over [`ROLLING_SPAN_S`].
//!
//! The `pub fn`s return plain data ([`HorizonTable`], [`LengthSweep`], [`Rolling`]) so other
//! crates (examples/paper) can reuse them without the files.

use crate::data::{self, DT_S};
use anyhow::{Context, Result};
use predictor_lstm::LstmNet;
use predictor_lstm_stream::{LstmStream, StreamNet};
use predictor_wiener::{wiener_weights, ResponseSpectrum, WienerWeights};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Evaluation horizons [s].
pub const HORIZONS_S: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
/// Horizons of the rolling predictions (Fig. 11) [s].
pub const ROLLING_HORIZONS_S: [f64; 3] = [0.5, 2.0, 5.0];
/// Time span of the rolling-prediction output [s] (of the test record).
pub const ROLLING_SPAN_S: (f64, f64) = (200.0, 400.0);
/// Input lengths of the Fig. 9 sweep [s].
pub const INPUT_LENGTHS_S: [f64; 5] = [10.0, 15.0, 20.0, 25.0, 30.0];
/// First prediction instant [samples] (30 s of history).
pub const FIRST_INSTANT: usize = 300;
/// Longest horizon [samples].
pub const MAX_STEPS: usize = 50;

/// Horizon in grid steps.
pub fn steps_of(h_s: f64) -> usize {
    (h_s / DT_S).round() as usize
}

/// A predictor as the evaluation sees it.
pub trait TrajectoryPredictor {
    /// Short name used in files (`persistence`, `ar`, `wiener`, `lstm`, `lstm_stream`).
    fn name(&self) -> String;
    /// Called once per sample t, in order, with the input history `x[..=t]` (newest last).
    /// When `want`, returns the predictions `[heave_m, pitch_rad]` at t + k·dt for each k in
    /// `ks` (1..=50). Streaming predictors update their state on every call.
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>>;
}

/// ŷ(t + k) = x(t).
pub struct PersistenceTraj;

impl TrajectoryPredictor for PersistenceTraj {
    fn name(&self) -> String {
        "persistence".into()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        let last = *x.last()?;
        want.then(|| vec![last; ks.len()])
    }
}

/// AR(p) per channel, iterated (`predictor_ar::predict_iterated`).
pub struct ArTraj {
    pub label: String,
    pub heave: Vec<f64>,
    pub pitch: Vec<f64>,
}

impl ArTraj {
    /// The shipped coefficients of `predictor_ar`.
    pub fn shipped(root: &Path) -> Result<Self> {
        let p = root
            .join("fmus/predictor_ar/resources")
            .join(predictor_ar::COEFFICIENTS_FILE);
        let c = predictor_ar::ArCoefficients::from_file(&p).map_err(anyhow::Error::msg)?;
        Ok(ArTraj {
            label: "ar".into(),
            heave: c.heave,
            pitch: c.pitch,
        })
    }
    /// Refit with order `p` on the training records (`crate::fit_ar::fit`).
    pub fn fitted(p: usize) -> Result<Self> {
        let c = crate::fit_ar::fit(p)?;
        Ok(ArTraj {
            label: format!("ar{p}"),
            heave: c.heave,
            pitch: c.pitch,
        })
    }
}

impl TrajectoryPredictor for ArTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        let kmax = ks.iter().copied().max()?;
        let p = self.heave.len().max(self.pitch.len());
        let w = &x[x.len().saturating_sub(p)..];
        let h: Vec<f64> = w.iter().map(|s| s[0]).collect();
        let q: Vec<f64> = w.iter().map(|s| s[1]).collect();
        let th = predictor_ar::predict_iterated(&self.heave, &h, kmax);
        let tp = predictor_ar::predict_iterated(&self.pitch, &q, kmax);
        Some(ks.iter().map(|k| [th[k - 1], tp[k - 1]]).collect())
    }
}

/// The joint Wiener predictor for a given sea and window, one weight set per horizon.
pub struct WienerTraj {
    pub label: String,
    weights: Vec<(usize, WienerWeights)>,
}

impl WienerTraj {
    /// Weights for `sea`, a window of `n` samples, at the horizons `ks` [steps].
    pub fn new(sea: &SeaState, n: usize, ks: &[usize]) -> Result<Self> {
        let rs = ResponseSpectrum::new(sea, &RaoTable::embedded_default());
        let weights = ks
            .iter()
            .map(|&k| {
                wiener_weights(&rs, n, DT_S, k as f64 * DT_S, true)
                    .map(|w| (k, w))
                    .context("Wiener normal equations not positive definite")
            })
            .collect::<Result<_>>()?;
        Ok(WienerTraj {
            label: "wiener".into(),
            weights,
        })
    }
}

impl TrajectoryPredictor for WienerTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        ks.iter()
            .map(|k| {
                self.weights
                    .iter()
                    .find(|(kk, _)| kk == k)
                    .map(|(_, w)| w.apply(x))
            })
            .collect()
    }
}

/// The windowed LSTM (`predictor_lstm`'s forward pass over its window).
pub struct WindowedLstmTraj {
    pub label: String,
    pub net: LstmNet,
}

impl TrajectoryPredictor for WindowedLstmTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        let traj = self.net.predict_trajectory(x);
        let m = self.net.horizon_steps;
        ks.iter()
            .map(|k| Some([*traj.get(k - 1)?, *traj.get(m + k - 1)?]))
            .collect()
    }
}

/// The streaming LSTM (`predictor_lstm_stream`'s step, every sample).
pub struct StreamTraj {
    pub label: String,
    pub p: LstmStream,
}

impl TrajectoryPredictor for StreamTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        self.p.push(*x.last()?);
        if !want {
            return None;
        }
        let (h, q) = self.p.trajectory();
        ks.iter()
            .map(|k| Some([*h.get(k - 1)?, *q.get(k - 1)?]))
            .collect()
    }
}

/// Input variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inputs {
    Clean,
    NoisyFiltered,
}

impl Inputs {
    /// File-name tag.
    pub fn tag(self) -> &'static str {
        match self {
            Inputs::Clean => "clean",
            Inputs::NoisyFiltered => "noisy",
        }
    }
}

/// Noise seed of the noisy test inputs (the training records use 1000 + index).
pub const TEST_NOISE_SEED: u64 = 2000;

/// The test record as (inputs, clean truth), `[heave_m, pitch_rad]` per 0.1 s sample.
pub fn test_series(inputs: Inputs) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let r = data::test();
    let clean: Vec<[f64; 2]> = r
        .series
        .heave_m
        .iter()
        .zip(&r.series.pitch_rad)
        .map(|(h, p)| [*h, *p])
        .collect();
    let input = match inputs {
        Inputs::Clean => clean.clone(),
        Inputs::NoisyFiltered => crate::lstm::noisy_filtered(&clean, TEST_NOISE_SEED),
    };
    (input, clean)
}

/// The test sea state (Fig. 4 #5).
pub fn test_sea() -> SeaState {
    SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: seakeeping::sea::FIG4_GAMMA,
    }
}

/// nRMSE of one predictor: `nrmse[j] = [heave, pitch]` at `horizons_s[j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictorErrors {
    pub name: String,
    pub nrmse: Vec<[f64; 2]>,
    /// Number of prediction instants scored.
    pub count: usize,
}

/// The nRMSE of several predictors on one input variant.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonTable {
    pub inputs: Inputs,
    pub horizons_s: Vec<f64>,
    pub rows: Vec<PredictorErrors>,
}

/// Rolling predictions (Fig. 11): predictions made at t for t + h, plotted at t + h.
#[derive(Debug, Clone, PartialEq)]
pub struct Rolling {
    pub inputs: Inputs,
    /// Target times t + h are `t_s[i] + horizon`; t_s are the prediction instants [s].
    pub t_s: Vec<f64>,
    /// Clean truth at each t_s[i] + h, per horizon: `truth[hi][i]`.
    pub truth: Vec<Vec<[f64; 2]>>,
    /// `(predictor, pred[hi][i])`.
    pub preds: Vec<(String, Vec<Vec<[f64; 2]>>)>,
    pub horizons_s: Vec<f64>,
}

/// Score `preds` on `(input, truth)` at `horizons_s`, every `stride`-th instant from
/// [`FIRST_INSTANT`]; also collect the rolling predictions at [`ROLLING_HORIZONS_S`] within
/// [`ROLLING_SPAN_S`].
pub fn evaluate(
    preds: &mut [Box<dyn TrajectoryPredictor>],
    input: &[[f64; 2]],
    truth: &[[f64; 2]],
    inputs: Inputs,
    horizons_s: &[f64],
    stride: usize,
) -> (HorizonTable, Rolling) {
    let mut ks: Vec<usize> = horizons_s.iter().map(|h| steps_of(*h)).collect();
    let roll_k: Vec<usize> = ROLLING_HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    for k in &roll_k {
        if !ks.contains(k) {
            ks.push(*k);
        }
    }
    let kmax = ks.iter().copied().max().unwrap_or(1);
    let sd = [
        data::std(&truth.iter().map(|v| v[0]).collect::<Vec<_>>()),
        data::std(&truth.iter().map(|v| v[1]).collect::<Vec<_>>()),
    ];
    let n = input.len().min(truth.len());
    let mut se = vec![vec![[0.0f64; 2]; ks.len()]; preds.len()];
    let mut count = 0usize;
    let nh = ROLLING_HORIZONS_S.len();
    let mut roll = Rolling {
        inputs,
        t_s: vec![],
        truth: vec![vec![]; nh],
        preds: preds.iter().map(|p| (p.name(), vec![vec![]; nh])).collect(),
        horizons_s: ROLLING_HORIZONS_S.to_vec(),
    };
    for t in 0..n.saturating_sub(kmax) {
        let want = t >= FIRST_INSTANT && (t - FIRST_INSTANT) % stride.max(1) == 0;
        let ts = t as f64 * DT_S;
        let in_roll = want && ts >= ROLLING_SPAN_S.0 && ts < ROLLING_SPAN_S.1;
        if in_roll {
            roll.t_s.push(ts);
            for (hi, k) in roll_k.iter().enumerate() {
                roll.truth[hi].push(truth[t + k]);
            }
        }
        for (pi, p) in preds.iter_mut().enumerate() {
            let Some(y) = p.feed(&input[..=t], want, &ks) else {
                continue;
            };
            for (j, (k, yv)) in ks.iter().zip(&y).enumerate() {
                for c in 0..2 {
                    se[pi][j][c] += (yv[c] - truth[t + k][c]).powi(2);
                }
            }
            if in_roll {
                for (hi, k) in roll_k.iter().enumerate() {
                    if let Some(j) = ks.iter().position(|kk| kk == k) {
                        roll.preds[pi].1[hi].push(y[j]);
                    }
                }
            }
        }
        if want {
            count += 1;
        }
    }
    let rows = preds
        .iter()
        .zip(&se)
        .map(|(p, e)| PredictorErrors {
            name: p.name(),
            nrmse: (0..horizons_s.len())
                .map(|j| {
                    let m = count.max(1) as f64;
                    [(e[j][0] / m).sqrt() / sd[0], (e[j][1] / m).sqrt() / sd[1]]
                })
                .collect(),
            count,
        })
        .collect();
    (
        HorizonTable {
            inputs,
            horizons_s: horizons_s.to_vec(),
            rows,
        },
        roll,
    )
}

/// Path of the windowed LSTM weights.
pub fn lstm_weights(root: &Path) -> PathBuf {
    root.join("fmus/predictor_lstm/resources")
        .join(predictor_lstm::WEIGHTS_FILE)
}

/// Path of the streaming LSTM weights.
pub fn stream_weights(root: &Path) -> PathBuf {
    root.join("fmus/predictor_lstm_stream/resources")
        .join(predictor_lstm_stream::WEIGHTS_FILE)
}

/// The shipped predictors (those whose resources exist; `notes` says which are missing):
/// persistence, AR (shipped coefficients), Wiener (test spectrum, 30 s window), windowed LSTM,
/// noisy-trained windowed LSTM if present, streaming LSTM, noisy-trained streaming LSTM if
/// present (`lstm_stream_noisy_eq21.safetensors`).
pub fn shipped_predictors(
    root: &Path,
    notes: &mut Vec<String>,
) -> Result<Vec<Box<dyn TrajectoryPredictor>>> {
    let ks: Vec<usize> = (1..=MAX_STEPS).collect();
    let mut v: Vec<Box<dyn TrajectoryPredictor>> =
        vec![Box::new(PersistenceTraj), Box::new(ArTraj::shipped(root)?)];
    let mut w = WienerTraj::new(&test_sea(), 300, &ks)?;
    w.label = "wiener".into();
    v.push(Box::new(w));
    for (label, file) in [
        ("lstm", predictor_lstm::WEIGHTS_FILE),
        ("lstm_noisy_eq21", "lstm_noisy_eq21.safetensors"),
    ] {
        let p = root.join("fmus/predictor_lstm/resources").join(file);
        match LstmNet::from_file(&p) {
            Ok(net) => v.push(Box::new(WindowedLstmTraj {
                label: label.into(),
                net,
            })),
            Err(e) => notes.push(format!("{label}: not evaluated ({e})")),
        }
    }
    for (label, file) in [
        ("lstm_stream", predictor_lstm_stream::WEIGHTS_FILE),
        (
            "lstm_stream_noisy_eq21",
            "lstm_stream_noisy_eq21.safetensors",
        ),
    ] {
        let p = root.join("fmus/predictor_lstm_stream/resources").join(file);
        match StreamNet::from_file(&p) {
            Ok(net) => v.push(Box::new(StreamTraj {
                label: label.into(),
                p: LstmStream::new(Arc::new(net)),
            })),
            Err(e) => notes.push(format!("{label}: not evaluated ({e})")),
        }
    }
    Ok(v)
}

/// One row of the input-length sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthRow {
    pub predictor: String,
    pub input_length_s: f64,
    /// `[heave, pitch]` at [`HORIZONS_S`].
    pub nrmse: Vec<[f64; 2]>,
    /// How the point was obtained (e.g. training epochs).
    pub note: String,
}

/// Fig. 9: nRMSE vs input length.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthSweep {
    pub rows: Vec<LengthRow>,
}

/// Fig. 9 sweep on the clean test inputs. AR: order = length/dt refitted; Wiener: window =
/// length; windowed LSTM: `crate::lstm::train` with its default configuration except
/// `window` = length/dt, `epochs` = `lstm_epochs` and `stride` = `lstm_stride` (window ends
/// per record and epoch; 0 epochs skips the LSTM: the retraining is the expensive part, and
/// such short trainings rank the lengths, they do not reach the shipped network's accuracy).
pub fn length_sweep(
    lstm_epochs: usize,
    lstm_stride: usize,
    stride: usize,
    log: &mut dyn FnMut(&str),
) -> Result<LengthSweep> {
    let (input, truth) = test_series(Inputs::Clean);
    let ks: Vec<usize> = HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    let mut rows = vec![];
    let train_series = if lstm_epochs > 0 {
        crate::lstm::series(&data::training(), false)
    } else {
        vec![]
    };
    for &len_s in &INPUT_LENGTHS_S {
        let n = steps_of(len_s);
        let mut preds: Vec<(Box<dyn TrajectoryPredictor>, String)> = vec![
            (
                Box::new(ArTraj::fitted(n)?),
                format!("AR({n}) least squares on the 8 training records"),
            ),
            (
                Box::new(WienerTraj::new(&test_sea(), n, &ks)?),
                format!("Wiener window {n} samples, test spectrum"),
            ),
        ];
        if lstm_epochs > 0 {
            let cfg = crate::lstm::TrainConfig {
                window: n,
                epochs: lstm_epochs,
                stride: lstm_stride,
                ..Default::default()
            };
            let t0 = std::time::Instant::now();
            let (cn, scale) = crate::lstm::train(&cfg, &train_series, None, |_| {})?;
            let net = cn.to_net(&cfg, scale, format!("eval Fig. 9 sweep: {}", cfg.command()))?;
            let secs = t0.elapsed().as_secs_f64();
            log(&format!(
                "  lstm window {n}: trained {lstm_epochs} epochs in {secs:.0} s"
            ));
            preds.push((
                Box::new(WindowedLstmTraj {
                    label: "lstm".into(),
                    net,
                }),
                format!("windowed LSTM retrained: {} ({secs:.0} s)", cfg.command()),
            ));
        }
        let notes: Vec<String> = preds.iter().map(|p| p.1.clone()).collect();
        let mut boxes: Vec<Box<dyn TrajectoryPredictor>> = preds.into_iter().map(|p| p.0).collect();
        let (tab, _) = evaluate(
            &mut boxes,
            &input,
            &truth,
            Inputs::Clean,
            &HORIZONS_S,
            stride,
        );
        for (r, note) in tab.rows.into_iter().zip(notes) {
            let name = if r.name.starts_with("ar") {
                "ar".to_string()
            } else {
                r.name
            };
            log(&format!(
                "  {name} {len_s} s: nRMSE@3s {:.4} {:.4}",
                r.nrmse[3][0], r.nrmse[3][1]
            ));
            rows.push(LengthRow {
                predictor: name,
                input_length_s: len_s,
                nrmse: r.nrmse,
                note,
            });
        }
    }
    Ok(LengthSweep { rows })
}

/// CSV of a horizon table: `predictor,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_wiener,pitch_vs_wiener,count`.
/// `*_vs_wiener` is nRMSE / nRMSE(wiener) (1 = the linear ceiling; empty without a Wiener row).
pub fn horizon_csv(t: &HorizonTable) -> String {
    let wiener = t.rows.iter().find(|r| r.name == "wiener");
    let mut s = String::from("predictor,inputs,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_wiener,pitch_vs_wiener,count\n");
    for r in &t.rows {
        for (j, h) in t.horizons_s.iter().enumerate() {
            let (a, b) = match wiener {
                Some(w) => (
                    format!("{:.4}", r.nrmse[j][0] / w.nrmse[j][0]),
                    format!("{:.4}", r.nrmse[j][1] / w.nrmse[j][1]),
                ),
                None => (String::new(), String::new()),
            };
            let _ = writeln!(
                s,
                "{},{},{h},{:.6},{:.6},{a},{b},{}",
                r.name,
                t.inputs.tag(),
                r.nrmse[j][0],
                r.nrmse[j][1],
                r.count
            );
        }
    }
    s
}

/// CSV of the length sweep: `predictor,input_length_s,horizon_s,heave_nrmse,pitch_nrmse,note`.
pub fn length_csv(l: &LengthSweep) -> String {
    let mut s = String::from("predictor,input_length_s,horizon_s,heave_nrmse,pitch_nrmse,note\n");
    for r in &l.rows {
        for (j, h) in HORIZONS_S.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{},{h},{:.6},{:.6},\"{}\"",
                r.predictor,
                r.input_length_s,
                r.nrmse[j][0],
                r.nrmse[j][1],
                r.note.replace('"', "'")
            );
        }
    }
    s
}

/// CSV of rolling predictions: `time_s` (= t + h), `horizon_s`, truth and each predictor's
/// heave [m] and pitch [rad].
pub fn rolling_csv(r: &Rolling) -> String {
    let mut s = String::from("time_s,horizon_s,truth_heave_m,truth_pitch_rad");
    for (name, _) in &r.preds {
        let _ = write!(s, ",{name}_heave_m,{name}_pitch_rad");
    }
    s.push('\n');
    for (hi, h) in r.horizons_s.iter().enumerate() {
        for (i, t) in r.t_s.iter().enumerate() {
            let tr = r.truth[hi][i];
            let _ = write!(s, "{:.1},{h},{:.6},{:.7}", t + h, tr[0], tr[1]);
            for (_, p) in &r.preds {
                match p[hi].get(i) {
                    Some(v) => {
                        let _ = write!(s, ",{:.6},{:.7}", v[0], v[1]);
                    }
                    None => s.push_str(",,"),
                }
            }
            s.push('\n');
        }
    }
    s
}

/// Options of [`run`].
#[derive(Debug, Clone)]
pub struct EvalOptions {
    /// Score every `stride`-th instant (1 = every 0.1 s).
    pub stride: usize,
    /// Epochs of each Fig. 9 LSTM retraining (0 = skip the LSTM in the sweep).
    pub fig9_epochs: usize,
    /// Window-end stride of those retrainings (larger = fewer steps per epoch).
    pub fig9_stride: usize,
    /// Skip the whole length sweep.
    pub skip_sweep: bool,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            stride: 2,
            fig9_epochs: 3,
            fig9_stride: 100,
            skip_sweep: false,
        }
    }
}

/// Everything [`run`] computed.
#[derive(Debug, Clone)]
pub struct EvalReport {
    pub tables: Vec<HorizonTable>,
    pub rolling: Vec<Rolling>,
    pub sweep: Option<LengthSweep>,
    /// Predictors not evaluated and why.
    pub notes: Vec<String>,
}

fn write(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))
}

/// Run the whole evaluation and write the CSV and SVG files into `out`.
pub fn run(
    root: &Path,
    out: &Path,
    opts: &EvalOptions,
    log: &mut dyn FnMut(&str),
) -> Result<EvalReport> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut notes = vec![];
    let mut tables = vec![];
    let mut rolling = vec![];
    for inputs in [Inputs::Clean, Inputs::NoisyFiltered] {
        let (input, truth) = test_series(inputs);
        let mut preds = shipped_predictors(root, &mut notes)?;
        let t0 = std::time::Instant::now();
        let (tab, roll) = evaluate(&mut preds, &input, &truth, inputs, &HORIZONS_S, opts.stride);
        log(&format!(
            "{} inputs: {} instants in {:.1} s",
            inputs.tag(),
            tab.rows.first().map_or(0, |r| r.count),
            t0.elapsed().as_secs_f64()
        ));
        log(&table_text(&tab));
        write(
            &out.join(format!("nrmse_{}.csv", inputs.tag())),
            &horizon_csv(&tab),
        )?;
        write(
            &out.join(format!("rolling_{}.csv", inputs.tag())),
            &rolling_csv(&roll),
        )?;
        svg::horizon_plot(&out.join(format!("nrmse_{}.svg", inputs.tag())), &tab)?;
        for (name, _) in &roll.preds {
            if name != "persistence" {
                svg::rolling_plot(
                    &out.join(format!("rolling_{name}_{}.svg", inputs.tag())),
                    &roll,
                    name,
                )?;
            }
        }
        tables.push(tab);
        rolling.push(roll);
    }
    notes.sort();
    notes.dedup();
    let sweep = if opts.skip_sweep {
        None
    } else {
        log("input-length sweep (Fig. 9)");
        let s = length_sweep(opts.fig9_epochs, opts.fig9_stride, opts.stride.max(4), log)?;
        write(&out.join("nrmse_vs_input_length.csv"), &length_csv(&s))?;
        svg::length_plot(&out.join("nrmse_vs_input_length.svg"), &s)?;
        Some(s)
    };
    Ok(EvalReport {
        tables,
        rolling,
        sweep,
        notes,
    })
}

/// A fixed-width text table (heave | pitch per horizon, and the ratio to Wiener at 3 s).
pub fn table_text(t: &HorizonTable) -> String {
    let mut s = format!(
        "nRMSE, {} inputs (heave | pitch)\npredictor    ",
        t.inputs.tag()
    );
    for h in &t.horizons_s {
        let _ = write!(s, "{:>13}", format!("{h} s"));
    }
    s.push('\n');
    for r in &t.rows {
        let _ = write!(s, "{:12} ", r.name);
        for v in &r.nrmse {
            let _ = write!(s, " {:.3}|{:.3}", v[0], v[1]);
        }
        s.push('\n');
    }
    s
}

/// SVG figures (plotters, SVG backend).
pub mod svg {
    use super::*;
    use plotters::prelude::*;

    struct Curve {
        label: String,
        pts: Vec<(f64, f64)>,
        thin: bool,
    }

    fn panels(
        path: &Path,
        title: &[String],
        xl: &str,
        yl: &[String],
        curves: &[Vec<Curve>],
    ) -> Result<()> {
        let n = curves.len().max(1);
        let root = SVGBackend::new(path, (900, 320 * n as u32)).into_drawing_area();
        let e = |x: &dyn std::fmt::Display| anyhow::anyhow!("{}: {x}", path.display());
        root.fill(&WHITE).map_err(|x| e(&x))?;
        for (i, (area, cs)) in root.split_evenly((n, 1)).iter().zip(curves).enumerate() {
            let all = cs
                .iter()
                .flat_map(|c| c.pts.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            let (mut x0, mut x1, mut y0, mut y1) = (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            );
            for p in all {
                x0 = x0.min(p.0);
                x1 = x1.max(p.0);
                y0 = y0.min(p.1);
                y1 = y1.max(p.1);
            }
            if !(x0.is_finite() && y0.is_finite()) {
                (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
            }
            let pad = 0.06 * (y1 - y0).max(1e-9);
            let mut chart = ChartBuilder::on(area)
                .caption(
                    title.get(i).map(|s| s.as_str()).unwrap_or(""),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))
                .map_err(|x| e(&x))?;
            chart
                .configure_mesh()
                .x_desc(xl)
                .y_desc(yl.get(i).map(|s| s.as_str()).unwrap_or(""))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(|x| e(&x))?;
            for (k, c) in cs.iter().enumerate() {
                let color = if c.thin {
                    BLACK.to_rgba()
                } else {
                    Palette99::pick(k).to_rgba()
                };
                let style = color.stroke_width(if c.thin { 1 } else { 2 });
                chart
                    .draw_series(LineSeries::new(c.pts.clone(), style))
                    .map_err(|x| e(&x))?
                    .label(c.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(|x| e(&x))?;
        }
        root.present().map_err(|x| e(&x))?;
        Ok(())
    }

    /// nRMSE vs horizon, heave and pitch panels, one curve per predictor.
    pub fn horizon_plot(path: &Path, t: &HorizonTable) -> Result<()> {
        let curves = (0..2)
            .map(|c| {
                t.rows
                    .iter()
                    .map(|r| Curve {
                        label: r.name.clone(),
                        pts: t
                            .horizons_s
                            .iter()
                            .zip(&r.nrmse)
                            .map(|(h, v)| (*h, v[c]))
                            .collect(),
                        thin: false,
                    })
                    .collect()
            })
            .collect::<Vec<_>>();
        let tag = t.inputs.tag();
        panels(
            path,
            &[
                format!("Heave nRMSE, test sea Hs 3 m Tp 12 s, {tag} inputs"),
                format!("Pitch nRMSE, {tag} inputs"),
            ],
            "prediction horizon (s)",
            &["RMSE / STD (heave)".into(), "RMSE / STD (pitch)".into()],
            &curves,
        )
    }

    /// Fig. 9: nRMSE vs horizon, one curve per (predictor, input length); heave and pitch.
    pub fn length_plot(path: &Path, s: &LengthSweep) -> Result<()> {
        let curves = (0..2)
            .map(|c| {
                s.rows
                    .iter()
                    .map(|r| Curve {
                        label: format!("{} {} s", r.predictor, r.input_length_s),
                        pts: HORIZONS_S
                            .iter()
                            .zip(&r.nrmse)
                            .map(|(h, v)| (*h, v[c]))
                            .collect(),
                        thin: r.predictor == "wiener",
                    })
                    .collect()
            })
            .collect::<Vec<_>>();
        panels(
            path,
            &[
                "Heave nRMSE vs input length (Fig. 9a)".into(),
                "Pitch nRMSE vs input length (Fig. 9b)".into(),
            ],
            "prediction horizon (s)",
            &["RMSE / STD (heave)".into(), "RMSE / STD (pitch)".into()],
            &curves,
        )
    }

    /// Fig. 11: rolling predictions of `name` at each horizon against the truth; heave and pitch.
    pub fn rolling_plot(path: &Path, r: &Rolling, name: &str) -> Result<()> {
        let Some((_, p)) = r.preds.iter().find(|(n, _)| n == name) else {
            return Ok(());
        };
        let mut curves = vec![];
        for c in 0..2 {
            let mut cs = vec![Curve {
                label: "truth".into(),
                pts: r
                    .t_s
                    .iter()
                    .zip(&r.truth[0])
                    .map(|(t, v)| (t + r.horizons_s[0], v[c]))
                    .collect(),
                thin: true,
            }];
            for (hi, h) in r.horizons_s.iter().enumerate() {
                cs.push(Curve {
                    label: format!("{name} {h} s ahead"),
                    pts: r
                        .t_s
                        .iter()
                        .zip(&p[hi])
                        .map(|(t, v)| (t + h, v[c]))
                        .collect(),
                    thin: false,
                });
            }
            curves.push(cs);
        }
        let tag = r.inputs.tag();
        panels(
            path,
            &[
                format!("Rolling heave predictions, {name}, {tag} inputs (Fig. 11)"),
                format!("Rolling pitch predictions, {name}, {tag} inputs"),
            ],
            "time (s)",
            &["heave (m)".into(), "pitch (rad)".into()],
            &curves,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A predictor that knows the future scores 0; persistence at k steps on a sine of period
    /// P scores the closed form √(2(1 − cos(2πk·dt/P))) (RMSE/STD of x(t+k) − x(t)).
    #[test]
    fn evaluate_scores_closed_forms() {
        struct Oracle(Vec<[f64; 2]>);
        impl TrajectoryPredictor for Oracle {
            fn name(&self) -> String {
                "oracle".into()
            }
            fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
                let t = x.len() - 1;
                want.then(|| ks.iter().map(|k| self.0[t + k]).collect())
            }
        }
        let period = 10.0;
        let x: Vec<[f64; 2]> = (0..4000)
            .map(|i| {
                let w = 2.0 * std::f64::consts::PI * i as f64 * DT_S / period;
                [w.sin(), 0.5 * w.cos()]
            })
            .collect();
        let mut preds: Vec<Box<dyn TrajectoryPredictor>> =
            vec![Box::new(PersistenceTraj), Box::new(Oracle(x.clone()))];
        let (tab, roll) = evaluate(&mut preds, &x, &x, Inputs::Clean, &HORIZONS_S, 1);
        for (j, h) in HORIZONS_S.iter().enumerate() {
            let want = (2.0 * (1.0 - (2.0 * std::f64::consts::PI * h / period).cos())).sqrt();
            for c in 0..2 {
                assert!(
                    (tab.rows[0].nrmse[j][c] - want).abs() < 0.01,
                    "{h} s: {} vs {want}",
                    tab.rows[0].nrmse[j][c]
                );
                assert!(tab.rows[1].nrmse[j][c] < 1e-12);
            }
        }
        assert_eq!(roll.preds[1].1[0].len(), roll.t_s.len());
        assert!(rolling_csv(&roll).lines().count() > 3 * 1000);
        assert!(horizon_csv(&tab).contains("persistence,clean,0.5,"));
    }
}
