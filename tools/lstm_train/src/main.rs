//! `cargo run -p lstm_train --release -- <command>`; see `fmus/PREDICTORS.md`.
//!
//! Commands (each in `lstm_train::cli`):
//! * `fit-ar [--order P] [--out FILE] [--sweep]`: fit the AR coefficients.
//! * `train [--hidden H] [--epochs E] [--lr LR] [--window N] [--out FILE] [--seed S] ...`: train
//!   the windowed LSTM (options: `lstm_train::lstm::TrainConfig::from_args`).
//! * `train-stream [--epochs E] [--hidden H] [--fc F] [--lr LR] [--seed S] [--streams S]
//!   [--tbptt T] [--decay-every D] [--max-steps N] [--noisy] [--out FILE]`:
//!   train the streaming LSTM (`lstm_train::stream`).
//! * `eval --out DIR [--stride K] [--fig9-epochs E] [--fig9-stride S] [--skip-sweep]`: nRMSE tables, Fig. 9
//!   sweep, Fig. 11 rolling predictions as CSV + SVG (`lstm_train::eval`).
//! * `eval ceiling --out DIR [--stride K]`: every predictor as a ratio to the noise-aware
//!   ceiling, per input chain and evaluation sea (`lstm_train::chains`), printed and written to
//!   `DIR/ceiling.csv`.
//! * `fit-lstm [--net stream|windowed|both] [--chain clean|noisy|noisy_eq21|all] [--sweep]
//!   [--window N] [--out-dir DIR] [bank options]`: the chain-aware LSTM weight sets
//!   (`lstm_train::bank`); `--window` and `--out-dir` (windowed only) serve the input-length sweep.
//! * `bench [--train-steps K]`: inference latency and training cost (`lstm_train::bench`).

use anyhow::{bail, Result};
use lstm_train::cli;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = args.first() else {
        bail!("usage: lstm_train <fit-ar|train|train-stream|eval|fit-lstm|bench> [options]")
    };
    let (rest, root) = (&args[1..], cli::workspace_root());
    match cmd.as_str() {
        "fit-ar" => cli::fit_ar::run(rest, &root),
        "train" => cli::train::run(rest, &root),
        "train-stream" => cli::train_stream::run(rest, &root),
        "eval" if rest.first().map(|s| s.as_str()) == Some("ceiling") => {
            cli::eval::ceiling(rest, &root)
        }
        "eval" => cli::eval::run(rest, &root),
        "fit-lstm" => cli::fit_lstm::run(rest, &root),
        "bench" => cli::bench::run(rest, &root),
        other => bail!("unknown command {other}"),
    }
}
