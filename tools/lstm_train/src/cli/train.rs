//! `train [--hidden H] [--epochs E] [--lr LR] [--window N] [--out FILE] [--seed S] ...`: train
//! the windowed LSTM ([`crate::lstm`]; options: [`TrainConfig::from_args`], plus `--out FILE`,
//! `--threads T` (default 1), `--time-steps K` (time K optimiser steps, write nothing) and
//! `--eval FILE` (evaluate a weights file on the test sea)).

use super::opt;
use crate::data;
use crate::lstm::{as_stored, report_eval, series, train, Series, TrainConfig};
use crate::seas::Chain;
use anyhow::{Context, Result};
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::LstmNet;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The `train` command: `args` are the options after `train`.
pub fn run(args: &[String], workspace_root: &Path) -> Result<()> {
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
        Chain::NoisyEq21
    } else {
        Chain::Clean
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
    match time_steps {
        Some(k) => time_only(&cfg, &tr, k),
        None => train_and_write(&cfg, &tr, &test, chain, threads, &out),
    }
}

/// Timing only: `k` optimiser steps, no file written.
fn time_only(cfg: &TrainConfig, tr: &[Series], k: usize) -> Result<()> {
    let t0 = Instant::now();
    let mut first = None;
    train(cfg, tr, Some(k), |l| {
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
    Ok(())
}

/// The full training: print the epochs, write the F16 file for `chain` to `out`, evaluate it.
fn train_and_write(
    cfg: &TrainConfig,
    tr: &[Series],
    test: &Series,
    chain: Chain,
    threads: usize,
    out: &Path,
) -> Result<()> {
    let t0 = Instant::now();
    println!("epoch  lr        steps  train_mse  seconds");
    let (cnet, scale) = train(cfg, tr, None, |l| {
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
    let (stored, _) = as_stored(&cnet.to_net(cfg, scale, training)?)?;
    // The file declares the chain it was trained for (the FMU selects sets by it).
    let bytes = crate::bank::windowed_bytes(&stored, chain, safetensors::Dtype::F16)?;
    std::fs::write(out, &bytes).with_context(|| format!("writing {}", out.display()))?;
    println!(
        "wrote {} ({} bytes, F16); training {train_s:.1} s ({:.1} s/epoch)",
        out.display(),
        bytes.len(),
        train_s / cfg.epochs.max(1) as f64
    );
    report_eval(&stored, test);
    Ok(())
}
