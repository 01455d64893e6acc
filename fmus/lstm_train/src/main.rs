//! `cargo run -p lstm_train --release -- <command>`; see `fmus/PREDICTORS.md`.
//!
//! Commands:
//! * `fit-ar [--order P] [--out FILE] [--sweep]`: fit the AR coefficients.
//! * `train [--hidden H] [--epochs E] [--lr LR] [--window N] [--out FILE] [--seed S] ...`: train
//!   the windowed LSTM (options: `lstm_train::lstm::TrainConfig::from_args`).
//! * `train-stream [--epochs E] [--hidden H] [--fc F] [--lr LR] [--seed S] [--streams S]
//!   [--tbptt T] [--decay-every D] [--max-steps N] [--noisy] [--out FILE]`:
//!   train the streaming LSTM (`lstm_train::stream`).
//! * `eval --out DIR [--stride K] [--fig9-epochs E] [--fig9-stride S] [--skip-sweep]`: nRMSE tables, Fig. 9
//!   sweep, Fig. 11 rolling predictions as CSV + SVG (`lstm_train::eval`).
//! * `bench [--train-steps K]`: inference latency and training cost (`lstm_train::bench`).

use anyhow::{bail, Context, Result};
use std::path::PathBuf;

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn opt<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|s| s.as_str())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = args.first() else {
        bail!("usage: lstm_train <fit-ar|train|eval|bench> [options]")
    };
    match cmd.as_str() {
        "fit-ar" => {
            if args.iter().any(|a| a == "--sweep") {
                println!("order  LOO nRMSE@3s heave  pitch");
                for p in [20, 40, 80, 120, 160, 250] {
                    let e = lstm_train::fit_ar::loo_nrmse(p, 30);
                    println!("{p:5}  {:.4}  {:.4}", e[0], e[1]);
                }
                return Ok(());
            }
            let p: usize = opt(&args, "--order")
                .map(|s| s.parse())
                .transpose()?
                .unwrap_or(lstm_train::fit_ar::DEFAULT_ORDER);
            let out = opt(&args, "--out").map(PathBuf::from).unwrap_or_else(|| {
                workspace_root().join("fmus/predictor_ar/resources/ar_coefficients.json")
            });
            let c = lstm_train::fit_ar::fit(p)?;
            std::fs::write(&out, c.to_json() + "\n")
                .with_context(|| format!("writing {}", out.display()))?;
            println!("wrote AR({p}) coefficients to {}", out.display());
        }
        "train-stream" => train_stream(&args)?,
        "eval" => eval(&args)?,
        "bench" => {
            // candle's CPU thread pool reads this at first use.
            if std::env::var("RAYON_NUM_THREADS").is_err() {
                std::env::set_var("RAYON_NUM_THREADS", "2");
            }
            let k = opt(&args, "--train-steps")
                .map(|s| s.parse())
                .transpose()?
                .unwrap_or(5);
            println!("{}", lstm_train::bench::run(&workspace_root(), k)?);
        }
        "train" => lstm_train::lstm::run_cli(&args[1..], &workspace_root())?,
        other => bail!("unknown command {other}"),
    }
    Ok(())
}

/// `train-stream`: see `lstm_train::stream`.
fn train_stream(args: &[String]) -> Result<()> {
    use lstm_train::stream::{train, StreamConfig};
    let mut cfg = StreamConfig::default();
    let num = |name: &str| opt(args, name).map(|s| s.parse::<f64>()).transpose();
    if let Some(v) = num("--epochs")? {
        cfg.epochs = v as usize;
    }
    if let Some(v) = num("--hidden")? {
        cfg.hidden = v as usize;
    }
    if let Some(v) = num("--fc")? {
        cfg.fc = v as usize;
    }
    if let Some(v) = num("--lr")? {
        cfg.lr = v;
    }
    if let Some(v) = num("--seed")? {
        cfg.seed = v as u64;
    }
    if let Some(v) = num("--max-steps")? {
        cfg.max_steps = Some(v as usize);
    }
    if let Some(v) = num("--streams")? {
        cfg.streams_per_record = v as usize;
    }
    if let Some(v) = num("--tbptt")? {
        cfg.tbptt = v as usize;
    }
    if let Some(v) = num("--decay-every")? {
        cfg.decay_every = v as usize;
    }
    cfg.noisy = args.iter().any(|a| a == "--noisy");
    let out = opt(args, "--out").map(PathBuf::from).unwrap_or_else(|| {
        let f = if cfg.noisy {
            "lstm_stream_noisy.safetensors"
        } else {
            "lstm_stream.safetensors"
        };
        workspace_root()
            .join("fmus/predictor_lstm_stream/resources")
            .join(f)
    });
    println!("train-stream {cfg:?}");
    println!("epoch  lr        train_mse  val_nRMSE@3s heave  pitch  seconds");
    let net = train(&cfg, |l| {
        println!(
            "{:5}  {:.2e}  {:.5}    {:.4}  {:.4}  {:.1}",
            l.epoch, l.lr, l.train_mse, l.val_nrmse_3s[0], l.val_nrmse_3s[1], l.seconds
        )
    })?;
    let bytes = net.to_bytes().map_err(|e| anyhow::anyhow!("{e}"))?;
    std::fs::write(&out, bytes).with_context(|| format!("writing {}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}

/// `eval`: see `lstm_train::eval`.
fn eval(args: &[String]) -> Result<()> {
    let mut o = lstm_train::eval::EvalOptions::default();
    if let Some(v) = opt(args, "--stride") {
        o.stride = v.parse().context("--stride")?;
    }
    if let Some(v) = opt(args, "--fig9-epochs") {
        o.fig9_epochs = v.parse().context("--fig9-epochs")?;
    }
    if let Some(v) = opt(args, "--fig9-stride") {
        o.fig9_stride = v.parse().context("--fig9-stride")?;
    }
    o.skip_sweep = args.iter().any(|a| a == "--skip-sweep");
    let out = opt(args, "--out")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("eval-out"));
    let rep = lstm_train::eval::run(&workspace_root(), &out, &o, &mut |s| println!("{s}"))?;
    for n in &rep.notes {
        println!("note: {n}");
    }
    println!("wrote {}", out.display());
    Ok(())
}
