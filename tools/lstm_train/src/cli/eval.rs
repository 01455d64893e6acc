//! `eval --out DIR [--stride K] [--fig9-epochs E] [--fig9-stride S] [--skip-sweep]`: nRMSE
//! tables, Fig. 9 sweep, Fig. 11 rolling predictions as CSV + SVG ([`crate::eval`]).
//! `eval ceiling --out DIR [--stride K] [--chain TAG]`: every predictor as a ratio to the noise-aware ceiling,
//! per input chain and evaluation sea ([`crate::chains`]), printed and written to
//! `DIR/ceiling.csv`.

use super::{flag, opt};
use crate::eval::EvalOptions;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The output folder (`--out`, default `eval-out`).
fn out_dir(args: &[String]) -> PathBuf {
    opt(args, "--out")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("eval-out"))
}

/// The `eval` command.
pub fn run(args: &[String], root: &Path) -> Result<()> {
    let mut o = EvalOptions::default();
    if let Some(v) = opt(args, "--stride") {
        o.stride = v.parse().context("--stride")?;
    }
    if let Some(v) = opt(args, "--fig9-epochs") {
        o.fig9_epochs = v.parse().context("--fig9-epochs")?;
    }
    if let Some(v) = opt(args, "--fig9-stride") {
        o.fig9_stride = v.parse().context("--fig9-stride")?;
    }
    o.skip_sweep = flag(args, "--skip-sweep");
    let out = out_dir(args);
    let rep = crate::eval::run(root, &out, &o, &mut |s| println!("{s}"))?;
    for n in &rep.notes {
        println!("note: {n}");
    }
    println!("wrote {}", out.display());
    Ok(())
}

/// The `eval ceiling` command.
pub fn ceiling(args: &[String], root: &Path) -> Result<()> {
    let stride: usize = opt(args, "--stride")
        .map(|s| s.parse())
        .transpose()
        .context("--stride")?
        .unwrap_or(5);
    let out = out_dir(args);
    let seas = crate::seas::evaluation_seas();
    use crate::seas::Chain;
    let chains = match opt(args, "--chain") {
        None => Chain::SETS.to_vec(),
        Some(t) => vec![Chain::from_tag(t).with_context(|| {
            format!("--chain: expected clean, noisy, noisy_eq21 or noisy_eq21_target_filtered, found {t:?}")
        })?],
    };
    let rows =
        crate::chains::ceiling_table(root, &seas, &chains, stride, &mut |s| println!("{s}"))?;
    println!("{}", crate::chains::ceiling_text(&rows));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let f = out.join("ceiling.csv");
    let tmp = out.join("ceiling.csv.part");
    std::fs::write(&tmp, crate::chains::ceiling_csv(&rows))
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &f).with_context(|| format!("writing {}", f.display()))?;
    println!("wrote {}", f.display());
    Ok(())
}
