//! `cargo run -p lstm_train --release -- <command>`; see `fmus/PREDICTORS.md`.
//!
//! Commands:
//! * `fit-ar [--order P] [--out FILE] [--sweep]`: fit the AR coefficients.
//! * `train [--hidden H] [--epochs E] [--lr LR] [--window N] [--out FILE] [--seed S] ...`: train
//!   the windowed LSTM (options: `lstm_train::lstm::TrainConfig::from_args`).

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
        "train" => lstm_train::lstm::run_cli(&args[1..], &workspace_root())?,
        other => bail!("unknown command {other}"),
    }
    Ok(())
}
