//! Options of the windowed LSTM training (`train` command flags) and the learning-rate schedule.

use crate::cli::parse;
use anyhow::{bail, Result};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
