//! `train-stream [--epochs E] [--hidden H] [--fc F] [--lr LR] [--seed S] [--streams S]
//! [--tbptt T] [--decay-every D] [--max-steps N] [--noisy] [--out FILE]`: train the streaming
//! LSTM ([`crate::stream`]) and write its weights file.

use super::{flag, opt};
use crate::seas::Chain;
use crate::stream::{train, StreamConfig};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The options over [`StreamConfig::default`].
fn config(args: &[String]) -> Result<StreamConfig> {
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
    cfg.noisy = flag(args, "--noisy");
    Ok(cfg)
}

/// The `train-stream` command.
pub fn run(args: &[String], root: &Path) -> Result<()> {
    let cfg = config(args)?;
    let chain = if cfg.noisy {
        Chain::NoisyEq21
    } else {
        Chain::Clean
    };
    let out = opt(args, "--out").map(PathBuf::from).unwrap_or_else(|| {
        root.join("fmus/predictor_lstm_stream/resources")
            .join(crate::bank::set_file("lstm_stream", chain))
    });
    println!("train-stream {cfg:?}");
    println!("epoch  lr        train_mse  val_nRMSE@3s heave  pitch  seconds");
    let net = train(&cfg, |l| {
        println!(
            "{:5}  {:.2e}  {:.5}    {:.4}  {:.4}  {:.1}",
            l.epoch, l.lr, l.train_mse, l.val_nrmse_3s[0], l.val_nrmse_3s[1], l.seconds
        )
    })?;
    let bytes = crate::bank::stream_bytes(&net, chain)?;
    std::fs::write(&out, bytes).with_context(|| format!("writing {}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}
