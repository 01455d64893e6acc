//! `fit-ar [--order P] [--out FILE] [--sweep]`: fit the AR coefficients of `predictor_ar`
//! ([`crate::fit_ar`]), or print the leave-one-out nRMSE at 3 s for a range of orders.

use super::{flag, opt};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Orders of the `--sweep` table.
const SWEEP_ORDERS: [usize; 6] = [20, 40, 80, 120, 160, 250];

/// The `fit-ar` command.
pub fn run(args: &[String], root: &Path) -> Result<()> {
    if flag(args, "--sweep") {
        println!("order  LOO nRMSE@3s heave  pitch");
        for p in SWEEP_ORDERS {
            let e = crate::fit_ar::loo_nrmse(p, 30);
            println!("{p:5}  {:.4}  {:.4}", e[0], e[1]);
        }
        return Ok(());
    }
    let p: usize = opt(args, "--order")
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(crate::fit_ar::DEFAULT_ORDER);
    let out = opt(args, "--out")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("fmus/predictor_ar/resources/ar_coefficients.json"));
    let c = crate::fit_ar::fit(p)?;
    std::fs::write(&out, c.to_json() + "\n")
        .with_context(|| format!("writing {}", out.display()))?;
    println!("wrote AR({p}) coefficients to {}", out.display());
    Ok(())
}
