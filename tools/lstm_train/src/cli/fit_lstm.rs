//! `fit-lstm [--net stream|windowed|both] [--chain clean|noisy|noisy_eq21|noisy_eq21_target_filtered|all] [--sweep]
//! [--window N] [--out-dir DIR] [--f32] [bank options]`: the chain-aware LSTM weight sets
//! ([`crate::bank`]); `--window` and `--out-dir` (windowed only) serve the input-length sweep.
//! Bank options: `--hidden --omega-lo --omega-hi --kappa --gain --ridge --stride
//! --window-stride` ([`BankConfig`]).

use super::{flag, opt};
use crate::bank::{self, BankConfig, ChainData};
use crate::seas::{self, Chain, SeaSpec};
use anyhow::{bail, Context, Result};
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::LstmNet;
use std::path::{Path, PathBuf};

/// Samples before the streaming sets' `ready` (and before their read-out is fitted).
const WARMUP: usize = 300;
/// Horizon of the printed validation figure [samples] (3 s).
const VAL_STEPS: usize = 30;

/// The bank options over [`BankConfig::default`].
fn bank_config(args: &[String]) -> Result<BankConfig> {
    let mut cfg = BankConfig::default();
    let num = |name: &str| -> Result<Option<f64>> {
        opt(args, name)
            .map(|s| {
                s.parse::<f64>()
                    .with_context(|| format!("{name}: cannot parse {s:?}"))
            })
            .transpose()
    };
    if let Some(v) = num("--hidden")? {
        cfg.hidden = v as usize;
    }
    if let Some(v) = num("--omega-lo")? {
        cfg.omega_lo = v;
    }
    if let Some(v) = num("--omega-hi")? {
        cfg.omega_hi = v;
    }
    if let Some(v) = num("--kappa")? {
        cfg.kappa = v;
    }
    if let Some(v) = num("--gain")? {
        cfg.gain = v;
    }
    if let Some(v) = num("--ridge")? {
        cfg.ridge = v;
    }
    if let Some(v) = num("--stride")? {
        cfg.stride = (v as usize).max(1);
    }
    if let Some(v) = num("--window-stride")? {
        cfg.window_stride = (v as usize).max(1);
    }
    Ok(cfg)
}

/// The chains of `--chain` (default all).
fn chains(args: &[String]) -> Result<Vec<Chain>> {
    Ok(match opt(args, "--chain").unwrap_or("all") {
        "all" => Chain::SETS.to_vec(),
        t => vec![Chain::from_tag(t).with_context(|| {
            format!("--chain: expected clean, noisy, noisy_eq21, noisy_eq21_target_filtered or all, found {t:?}")
        })?],
    })
}

/// The windowed sets' input window (`--window`, default 250 samples).
fn window(args: &[String]) -> Result<usize> {
    let window: usize = match opt(args, "--window") {
        Some(v) => v
            .parse()
            .with_context(|| format!("--window: cannot parse {v:?}"))?,
        None => 250,
    };
    if !(1..=3000).contains(&window) {
        bail!("--window: expected 1 ..= 3000 samples, found {window}");
    }
    Ok(window)
}

/// The `fit-lstm` command.
pub fn run(args: &[String], root: &Path) -> Result<()> {
    let cfg = bank_config(args)?;
    let chains = chains(args)?;
    let net = opt(args, "--net").unwrap_or("both");
    if !["stream", "windowed", "both"].contains(&net) {
        bail!("--net: expected stream, windowed or both, found {net:?}");
    }
    let train = seas::training_seas();
    let val = seas::validation_sea();
    if flag(args, "--sweep") {
        return sweep(&cfg, &chains, &train, &val);
    }
    let window = if net != "stream" { window(args)? } else { 250 };
    let f32_store = flag(args, "--f32");
    for &chain in &chains {
        let data = bank::chain_data(&train, chain, None);
        let (vi, vt) = val.series(chain);
        if net != "windowed" {
            stream_set(&cfg, chain, &data, (&vi, &vt), root)?;
        }
        if net != "stream" {
            let dir = match opt(args, "--out-dir") {
                Some(d) => PathBuf::from(d),
                None => root.join("fmus/predictor_lstm/resources"),
            };
            let set = WindowedSet {
                window,
                f32_store,
                dir,
            };
            set.fit_and_write(&cfg, chain, &data, (&vi, &vt))?;
        }
    }
    Ok(())
}

/// Hyper-parameters on the validation sea only (streaming network, every 3rd training sea).
fn sweep(cfg: &BankConfig, chains: &[Chain], train: &[SeaSpec], val: &SeaSpec) -> Result<()> {
    let sub: Vec<_> = train.iter().step_by(3).cloned().collect();
    println!("sweep on {} ({} training seas)", val.label, sub.len());
    println!("chain       omega_lo omega_hi kappa  ridge   val nRMSE@3s heave pitch  ceiling heave pitch");
    for &chain in chains {
        let data = bank::chain_data(&sub, chain, None);
        let (vi, vt) = val.series(chain);
        let ceil = crate::ceiling::Ceiling::new(val, chain, 300, &[VAL_STEPS])?;
        let cr = [
            ceil.error_std[0][0] / ceil.signal_std[0],
            ceil.error_std[0][1] / ceil.signal_std[1],
        ];
        for (lo, hi) in [(0.2, 1.6), (0.3, 1.4)] {
            for kappa in [0.25, 0.5] {
                let ridge = cfg.ridge;
                let c = BankConfig {
                    omega_lo: lo,
                    omega_hi: hi,
                    kappa,
                    ridge,
                    stride: 4,
                    ..cfg.clone()
                };
                let n = bank::fit_stream(&c, &data, WARMUP)?;
                let e = crate::stream::nrmse_at(&n, &vi, &vt, VAL_STEPS);
                println!(
                    "{:11} {lo:8} {hi:8} {kappa:5} {ridge:7.0e}   {:.4} {:.4}            {:.4} {:.4}",
                    chain.tag(), e[0], e[1], cr[0], cr[1]
                );
            }
        }
    }
    Ok(())
}

/// Fit, validate and write the streaming set of `chain`.
fn stream_set(
    cfg: &BankConfig,
    chain: Chain,
    data: &ChainData,
    val: (&[[f64; 2]], &[[f64; 2]]),
    root: &Path,
) -> Result<()> {
    let t0 = std::time::Instant::now();
    let mut n = bank::fit_stream(cfg, data, WARMUP)?;
    n.trained_by = format!(
        "cargo run -p lstm_train --release -- fit-lstm --net stream --chain {} {}",
        chain.tag(),
        cfg.args()
    );
    n.training = bank::training_text(chain, cfg, "streaming LSTM");
    let e = crate::stream::nrmse_at(&n, val.0, val.1, VAL_STEPS);
    let f = root
        .join("fmus/predictor_lstm_stream/resources")
        .join(bank::set_file("lstm_stream", chain));
    std::fs::write(&f, bank::stream_bytes(&n, chain)?)
        .with_context(|| format!("writing {}", f.display()))?;
    println!(
        "stream {}: validation nRMSE@3s {:.4} / {:.4}; {:.0} s; wrote {}",
        chain.tag(),
        e[0],
        e[1],
        t0.elapsed().as_secs_f64(),
        f.display()
    );
    Ok(())
}

/// How the windowed sets are fitted and stored.
struct WindowedSet {
    /// Input window [samples].
    window: usize,
    /// Store F32 instead of F16 (`--f32`).
    f32_store: bool,
    /// Output folder.
    dir: PathBuf,
}

impl WindowedSet {
    fn dtype(&self) -> safetensors::Dtype {
        if self.f32_store {
            safetensors::Dtype::F32
        } else {
            safetensors::Dtype::F16
        }
    }

    /// Fit (on the weights as stored), validate and write the windowed set of `chain`.
    fn fit_and_write(
        &self,
        cfg: &BankConfig,
        chain: Chain,
        data: &ChainData,
        val: (&[[f64; 2]], &[[f64; 2]]),
    ) -> Result<()> {
        let t1 = std::time::Instant::now();
        let dtype = self.dtype();
        let quantise = |n: LstmNet| -> Result<LstmNet> {
            let b = bank::windowed_bytes(&n, chain, dtype)?;
            LstmNet::from_bytes(&b, "in-memory").map_err(anyhow::Error::msg)
        };
        let n = bank::fit_windowed(cfg, data, self.window, 512, &quantise)?;
        let mut n = quantise(n)?;
        n.trained_by = format!(
            "cargo run -p lstm_train --release -- fit-lstm --net windowed --chain {} {}{}",
            chain.tag(),
            cfg.args(),
            if self.f32_store { " --f32" } else { "" }
        );
        n.training = bank::training_text(
            chain,
            cfg,
            &format!("windowed LSTM (window {}, FC 512/512)", self.window),
        );
        let ev = windowed_val(&n, val.0, val.1, VAL_STEPS, 10);
        let f = self.dir.join(bank::set_file("lstm", chain));
        std::fs::write(&f, bank::windowed_bytes(&n, chain, dtype)?)
            .with_context(|| format!("writing {}", f.display()))?;
        println!(
            "windowed {}: validation nRMSE@3s {:.4} / {:.4}; {:.0} s; wrote {}",
            chain.tag(),
            ev[0],
            ev[1],
            t1.elapsed().as_secs_f64(),
            f.display()
        );
        Ok(())
    }
}

/// nRMSE of a windowed net at `k` steps on a record, every `stride`-th window end.
fn windowed_val(
    net: &LstmNet,
    input: &[[f64; 2]],
    truth: &[[f64; 2]],
    k: usize,
    stride: usize,
) -> [f64; 2] {
    let mut se = [0.0; 2];
    let mut n = 0usize;
    let mut t = 300;
    while t + k < input.len() {
        let y = net.predict_trajectory(&input[..=t]);
        let m = net.horizon_steps;
        se[0] += (y[k - 1] - truth[t + k][0]).powi(2);
        se[1] += (y[m + k - 1] - truth[t + k][1]).powi(2);
        n += 1;
        t += stride;
    }
    let col = |c: usize| truth.iter().map(|v| v[c]).collect::<Vec<_>>();
    let sd = [
        seakeeping::stats::std_dev(&col(0)),
        seakeeping::stats::std_dev(&col(1)),
    ];
    [
        (se[0] / n as f64).sqrt() / sd[0],
        (se[1] / n as f64).sqrt() / sd[1],
    ]
}
