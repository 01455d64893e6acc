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
//! * `eval ceiling --out DIR [--stride K]`: every predictor as a ratio to the noise-aware
//!   ceiling, per input chain and evaluation sea (`lstm_train::chains`), printed and written to
//!   `DIR/ceiling.csv`.
//! * `fit-lstm [--net stream|windowed|both] [--chain clean|noisy|noisy_eq21|all] [--sweep]
//!   [--window N] [--out-dir DIR] [bank options]`: the chain-aware LSTM weight sets
//!   (`lstm_train::bank`); `--window` and `--out-dir` (windowed only) serve the input-length sweep.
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
        "eval" if args.get(1).map(|s| s.as_str()) == Some("ceiling") => eval_ceiling(&args)?,
        "eval" => eval(&args)?,
        "fit-lstm" => fit_lstm(&args)?,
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
    let chain = if cfg.noisy {
        lstm_train::seas::Chain::NoisyEq21
    } else {
        lstm_train::seas::Chain::Clean
    };
    let out = opt(args, "--out").map(PathBuf::from).unwrap_or_else(|| {
        workspace_root()
            .join("fmus/predictor_lstm_stream/resources")
            .join(lstm_train::bank::set_file("lstm_stream", chain))
    });
    println!("train-stream {cfg:?}");
    println!("epoch  lr        train_mse  val_nRMSE@3s heave  pitch  seconds");
    let net = train(&cfg, |l| {
        println!(
            "{:5}  {:.2e}  {:.5}    {:.4}  {:.4}  {:.1}",
            l.epoch, l.lr, l.train_mse, l.val_nrmse_3s[0], l.val_nrmse_3s[1], l.seconds
        )
    })?;
    let bytes = lstm_train::bank::stream_bytes(&net, chain)?;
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

/// `eval ceiling`: see `lstm_train::chains`.
fn eval_ceiling(args: &[String]) -> Result<()> {
    let stride: usize = opt(args, "--stride")
        .map(|s| s.parse())
        .transpose()
        .context("--stride")?
        .unwrap_or(5);
    let out = opt(args, "--out")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("eval-out"));
    let seas = lstm_train::seas::evaluation_seas();
    let rows = lstm_train::chains::ceiling_table(
        &workspace_root(),
        &seas,
        &lstm_train::seas::Chain::ALL,
        stride,
        &mut |s| println!("{s}"),
    )?;
    println!("{}", lstm_train::chains::ceiling_text(&rows));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let f = out.join("ceiling.csv");
    let tmp = out.join("ceiling.csv.part");
    std::fs::write(&tmp, lstm_train::chains::ceiling_csv(&rows))
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &f).with_context(|| format!("writing {}", f.display()))?;
    println!("wrote {}", f.display());
    Ok(())
}

/// `fit-lstm`: see `lstm_train::bank`.
fn fit_lstm(args: &[String]) -> Result<()> {
    use lstm_train::bank::{self, BankConfig};
    use lstm_train::seas::{self, Chain};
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
    let chains: Vec<Chain> = match opt(args, "--chain").unwrap_or("all") {
        "all" => Chain::ALL.to_vec(),
        t => vec![Chain::from_tag(t).with_context(|| {
            format!("--chain: expected clean, noisy, noisy_eq21 or all, found {t:?}")
        })?],
    };
    let net = opt(args, "--net").unwrap_or("both");
    if !["stream", "windowed", "both"].contains(&net) {
        bail!("--net: expected stream, windowed or both, found {net:?}");
    }
    let f32_store = args.iter().any(|a| a == "--f32");
    let train = seas::training_seas();
    let val = seas::validation_sea();
    let warmup = 300;
    if args.iter().any(|a| a == "--sweep") {
        // Hyper-parameters on the validation sea only (streaming network, every 3rd training sea).
        let sub: Vec<_> = train.iter().step_by(3).cloned().collect();
        println!("sweep on {} ({} training seas)", val.label, sub.len());
        println!("chain       omega_lo omega_hi kappa  ridge   val nRMSE@3s heave pitch  ceiling heave pitch");
        for &chain in &chains {
            let data = bank::chain_data(&sub, chain, None);
            let (vi, vt) = val.series(chain);
            let ceil = lstm_train::ceiling::Ceiling::new(&val, chain, 300, &[30])?;
            let cr = [
                ceil.error_std[0][0] / ceil.signal_std[0],
                ceil.error_std[0][1] / ceil.signal_std[1],
            ];
            for (lo, hi) in [(0.2, 1.6), (0.3, 1.4)] {
                for kappa in [0.25, 0.5] {
                    for ridge in [cfg.ridge] {
                        let c = BankConfig {
                            omega_lo: lo,
                            omega_hi: hi,
                            kappa,
                            ridge,
                            stride: 4,
                            ..cfg.clone()
                        };
                        let n = bank::fit_stream(&c, &data, warmup)?;
                        let e = lstm_train::stream::nrmse_at(&n, &vi, &vt, 30);
                        println!(
                            "{:11} {lo:8} {hi:8} {kappa:5} {ridge:7.0e}   {:.4} {:.4}            {:.4} {:.4}",
                            chain.tag(), e[0], e[1], cr[0], cr[1]
                        );
                    }
                }
            }
        }
        return Ok(());
    }
    let root = workspace_root();
    for &chain in &chains {
        let t0 = std::time::Instant::now();
        let data = bank::chain_data(&train, chain, None);
        let (vi, vt) = val.series(chain);
        if net != "windowed" {
            let mut n = bank::fit_stream(&cfg, &data, warmup)?;
            n.trained_by = format!(
                "cargo run -p lstm_train --release -- fit-lstm --net stream --chain {} {}",
                chain.tag(),
                cfg.args()
            );
            n.training = bank::training_text(chain, &cfg, "streaming LSTM");
            let e = lstm_train::stream::nrmse_at(&n, &vi, &vt, 30);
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
        }
        if net != "stream" {
            let t1 = std::time::Instant::now();
            let dtype = if f32_store {
                safetensors::Dtype::F32
            } else {
                safetensors::Dtype::F16
            };
            let quantise = |n: predictor_lstm::LstmNet| -> Result<predictor_lstm::LstmNet> {
                let b = bank::windowed_bytes(&n, chain, dtype)?;
                predictor_lstm::LstmNet::from_bytes(&b, "in-memory").map_err(anyhow::Error::msg)
            };
            let window: usize = match opt(args, "--window") {
                Some(v) => v
                    .parse()
                    .with_context(|| format!("--window: cannot parse {v:?}"))?,
                None => 250,
            };
            if !(1..=3000).contains(&window) {
                bail!("--window: expected 1 ..= 3000 samples, found {window}");
            }
            let n = bank::fit_windowed(&cfg, &data, window, 512, &quantise)?;
            let mut n = quantise(n)?;
            n.trained_by = format!(
                "cargo run -p lstm_train --release -- fit-lstm --net windowed --chain {} {}{}",
                chain.tag(),
                cfg.args(),
                if f32_store { " --f32" } else { "" }
            );
            n.training = bank::training_text(
                chain,
                &cfg,
                &format!("windowed LSTM (window {window}, FC 512/512)"),
            );
            let ev = windowed_val(&n, &vi, &vt, 30, 10);
            let f = match opt(args, "--out-dir") {
                Some(d) => PathBuf::from(d).join(bank::set_file("lstm", chain)),
                None => root
                    .join("fmus/predictor_lstm/resources")
                    .join(bank::set_file("lstm", chain)),
            };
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
        }
    }
    Ok(())
}

/// nRMSE of a windowed net at `k` steps on a record, every `stride`-th window end.
fn windowed_val(
    net: &predictor_lstm::LstmNet,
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
        lstm_train::data::std(&col(0)),
        lstm_train::data::std(&col(1)),
    ];
    [
        (se[0] / n as f64).sqrt() / sd[0],
        (se[1] / n as f64).sqrt() / sd[1],
    ]
}
