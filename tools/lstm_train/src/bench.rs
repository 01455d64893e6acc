//! `bench`: latency and training-cost figures (printed, never asserted; see
//! `fmus/EVALUATION.md` and `fmus/predictor_lstm_stream/README.md` for recorded runs).
//!
//! * Inference latency per prediction through each FMU's own code path
//!   (`PredictorFmu::sample`, horizon 3 s, one thread, the shipped resources): persistence,
//!   AR, Wiener (30 s window), Kalman, windowed LSTM, streaming LSTM. Wall time per sample of the test
//!   record after the warm-up [µs].
//! * The same networks in candle at batch 1 (windowed: one 25 s window; streaming: one step +
//!   head), for comparison with the hand-written loops.
//! * Training: ms per optimizer step and s per epoch, wall and process CPU time (utime + stime
//!   from `/proc/self/stat`, so a busy machine shows as wall ≫ CPU/threads) for the
//!   streaming LSTM (`stream::train_on`) and the windowed LSTM (`lstm::train`, default
//!   configuration).
//!
//! PyTorch anchor for the same networks: `scripts/bench_torch.py`.

use crate::data;
use anyhow::Result;
use candle_core::{DType, Device, Tensor};
use fmi2_export::ModelError;
use predictor_common::testing::instantiate;
use predictor_common::weights::TrainedNet as _;
use predictor_common::Predictor;
use std::path::Path;
use std::time::Instant;

/// Process CPU time (user + system) [s], from `/proc/self/stat` (0 where unavailable).
pub fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let Some(rest) = s.rsplit_once(')').map(|r| r.1) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// One latency figure.
#[derive(Debug, Clone)]
pub struct Latency {
    pub what: String,
    /// Wall time per prediction [µs].
    pub us_per_prediction: f64,
    pub predictions: usize,
}

fn fmu_latency<P: Predictor>(
    res: Option<&Path>,
    n: usize,
    what: &str,
) -> Result<Latency, ModelError> {
    let (mut m, _) = instantiate::<P>(res, 3.0, &[])?;
    let rec = data::test();
    let warm = m.predictor.history_len();
    let s: Vec<[f64; 2]> = rec
        .series
        .heave_m
        .iter()
        .zip(&rec.series.pitch_rad)
        .map(|(h, p)| [*h, *p])
        .collect();
    for x in s.iter().take(warm) {
        m.sample(*x)?;
    }
    let n = n.min(s.len() - warm);
    let t0 = Instant::now();
    let mut acc = 0.0;
    for x in s.iter().skip(warm).take(n) {
        acc += m.sample(*x)?.0[0];
    }
    let dt = t0.elapsed().as_secs_f64();
    std::hint::black_box(acc);
    Ok(Latency {
        what: what.into(),
        us_per_prediction: 1e6 * dt / n as f64,
        predictions: n,
    })
}

/// Latency of every shipped predictor through its FMU code (missing resources are skipped).
pub fn fmu_latencies(root: &Path) -> Vec<Latency> {
    let r = |c: &str| root.join("fmus").join(c).join("resources");
    let mut out = vec![];
    let e = |x: ModelError| x.to_string();
    let runs: Vec<Result<Latency, String>> = vec![
        fmu_latency::<predictor_common::Persistence>(None, 10000, "persistence").map_err(e),
        fmu_latency::<predictor_ar::Ar>(
            Some(&r("predictor_ar")),
            5000,
            "AR(120), iterated 30 steps",
        )
        .map_err(e),
        fmu_latency::<predictor_wiener::Wiener>(None, 5000, "Wiener, 30 s joint window").map_err(e),
        fmu_latency::<predictor_kalman::Kalman>(
            None,
            5000,
            "Kalman, 32 two-stage bands (128 states), steady-state gain",
        )
        .map_err(e),
        fmu_latency::<predictor_lstm::Lstm>(
            Some(&r("predictor_lstm")),
            500,
            "windowed LSTM (hand-written, 250 steps)",
        )
        .map_err(e),
        fmu_latency::<predictor_lstm_stream::LstmStream>(
            Some(&r("predictor_lstm_stream")),
            5000,
            "streaming LSTM (hand-written f32, 1 step + head)",
        )
        .map_err(e),
    ];
    for x in runs {
        match x {
            Ok(l) => out.push(l),
            Err(msg) => eprintln!("bench: skipped: {msg}"),
        }
    }
    out
}

/// Candle batch-1 latencies of both networks (shipped weights) [µs per prediction].
pub fn candle_latencies(root: &Path) -> Result<Vec<Latency>> {
    let dev = Device::Cpu;
    let mut out = vec![];
    let lp = root
        .join("fmus/predictor_lstm/resources")
        .join(predictor_lstm::WEIGHTS_FILE);
    if let Ok(net) = predictor_lstm::LstmNet::from_file(&lp) {
        let cn = crate::lstm::CandleNet::from_net(&net, &dev)?;
        let x = Tensor::zeros((1, net.window, 2), DType::F32, &dev)?;
        let _ = cn.forward(&x)?;
        let n = 50;
        let t0 = Instant::now();
        for _ in 0..n {
            std::hint::black_box(cn.forward(&x)?);
        }
        out.push(Latency {
            what: format!("windowed LSTM in candle, batch 1, n = {}", net.window),
            us_per_prediction: 1e6 * t0.elapsed().as_secs_f64() / n as f64,
            predictions: n,
        });
    }
    let sp = root
        .join("fmus/predictor_lstm_stream/resources")
        .join(predictor_lstm_stream::WEIGHTS_FILE);
    if let Ok(net) = predictor_lstm_stream::StreamNet::from_file(&sp) {
        let cs = crate::stream::CandleStream::from_net(&net, &dev)?;
        let mut h = Tensor::zeros((1, net.hidden), DType::F32, &dev)?;
        let mut c = h.clone();
        let x = Tensor::zeros((1, 1, 2), DType::F32, &dev)?;
        let n = 2000;
        let t0 = Instant::now();
        for _ in 0..n {
            let (y, hn, cn) = cs.forward(&x, &h, &c)?;
            std::hint::black_box(y);
            h = hn;
            c = cn;
        }
        out.push(Latency {
            what: "streaming LSTM in candle, batch 1, 1 step + head".into(),
            us_per_prediction: 1e6 * t0.elapsed().as_secs_f64() / n as f64,
            predictions: n,
        });
    }
    Ok(out)
}

/// One training-cost figure.
#[derive(Debug, Clone)]
pub struct TrainCost {
    pub what: String,
    pub steps: usize,
    /// Wall time per optimizer step [ms].
    pub ms_per_step_wall: f64,
    /// Process CPU time per optimizer step [ms] (all threads).
    pub ms_per_step_cpu: f64,
    pub steps_per_epoch: usize,
}

impl TrainCost {
    /// Wall seconds per epoch (steps_per_epoch × ms_per_step_wall).
    pub fn s_per_epoch_wall(&self) -> f64 {
        self.steps_per_epoch as f64 * self.ms_per_step_wall / 1e3
    }
}

/// Time `steps` optimizer steps of each trainer (after one untimed warm-up step).
pub fn training_costs(steps: usize) -> Result<Vec<TrainCost>> {
    let mut out = vec![];
    let scfg = crate::stream::StreamConfig::default();
    let (recs, scale) = crate::stream::normalised_training(false);
    let time = |f: &mut dyn FnMut(usize) -> Result<()>| -> Result<(f64, f64)> {
        f(1)?;
        let (w0, c0) = (Instant::now(), cpu_seconds());
        f(steps + 1)?;
        let (w1, c1) = (w0.elapsed().as_secs_f64(), cpu_seconds() - c0);
        // subtract the one-step run's fixed cost estimate: run it again
        let (w2, c2) = (Instant::now(), cpu_seconds());
        f(1)?;
        let (w3, c3) = (w2.elapsed().as_secs_f64(), cpu_seconds() - c2);
        Ok(((w1 - w3) / steps as f64, (c1 - c3) / steps as f64))
    };
    let (w, c) = time(&mut |k| {
        let cfg = crate::stream::StreamConfig {
            epochs: 1,
            max_steps: Some(k),
            ..scfg.clone()
        };
        crate::stream::train_on(&cfg, &recs, scale, |_| {}).map(|_| ())
    })?;
    let spe = (recs.first().map_or(0, |r| r.len()) / scfg.streams_per_record).div_ceil(scfg.tbptt);
    out.push(TrainCost {
        what: format!(
            "streaming LSTM H {} F {}: batch {} streams x TBPTT {} steps, loss at every step",
            scfg.hidden,
            scfg.fc,
            8 * scfg.streams_per_record,
            scfg.tbptt
        ),
        steps,
        ms_per_step_wall: 1e3 * w,
        ms_per_step_cpu: 1e3 * c,
        steps_per_epoch: spe,
    });
    let lcfg = crate::lstm::TrainConfig::default();
    let series = crate::lstm::series(&data::training(), false);
    let (w, c) = time(&mut |k| {
        let cfg = crate::lstm::TrainConfig {
            epochs: 1,
            ..lcfg.clone()
        };
        crate::lstm::train(&cfg, &series, Some(k), |_| {}).map(|_| ())
    })?;
    let windows: usize = series
        .iter()
        .map(|s| {
            crate::lstm::window_ends(s.input.len(), lcfg.window, lcfg.horizon_steps)
                .count()
                .div_ceil(lcfg.stride)
        })
        .sum();
    out.push(TrainCost {
        what: format!(
            "windowed LSTM H {} FC {}: batch {} windows of n = {}, stride {}",
            lcfg.hidden, lcfg.fc, lcfg.batch, lcfg.window, lcfg.stride
        ),
        steps,
        ms_per_step_wall: 1e3 * w,
        ms_per_step_cpu: 1e3 * c,
        steps_per_epoch: windows.div_ceil(lcfg.batch),
    });
    Ok(out)
}

/// Run everything and print a Markdown report.
pub fn run(root: &Path, train_steps: usize) -> Result<String> {
    use std::fmt::Write as _;
    let mut s = String::new();
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".into());
    let _ = writeln!(
        s,
        "### Inference latency per prediction (1 thread, test record, horizon 3 s)\n"
    );
    let _ = writeln!(
        s,
        "| predictor | µs / prediction | predictions timed |\n|---|---:|---:|"
    );
    for l in fmu_latencies(root) {
        let _ = writeln!(
            s,
            "| {} | {:.1} | {} |",
            l.what, l.us_per_prediction, l.predictions
        );
    }
    let _ = writeln!(s, "\n### candle at batch 1 (RAYON_NUM_THREADS={threads})\n");
    let _ = writeln!(s, "| network | µs / prediction |\n|---|---:|");
    for l in candle_latencies(root)? {
        let _ = writeln!(s, "| {} | {:.1} |", l.what, l.us_per_prediction);
    }
    if train_steps > 0 {
        let _ = writeln!(s, "\n### Training cost (candle, RAYON_NUM_THREADS={threads}, {train_steps} steps timed)\n");
        let _ = writeln!(s, "| trainer | ms/step wall | ms/step CPU | steps/epoch | s/epoch wall |\n|---|---:|---:|---:|---:|");
        for t in training_costs(train_steps)? {
            let _ = writeln!(
                s,
                "| {} | {:.0} | {:.0} | {} | {:.1} |",
                t.what,
                t.ms_per_step_wall,
                t.ms_per_step_cpu,
                t.steps_per_epoch,
                t.s_per_epoch_wall()
            );
        }
    }
    Ok(s)
}
