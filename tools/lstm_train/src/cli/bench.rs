//! `bench [--train-steps K]`: inference latency and training cost ([`crate::bench`]).

use super::opt;
use anyhow::Result;
use std::path::Path;

/// The `bench` command.
pub fn run(args: &[String], root: &Path) -> Result<()> {
    // candle's CPU thread pool reads this at first use.
    if std::env::var("RAYON_NUM_THREADS").is_err() {
        std::env::set_var("RAYON_NUM_THREADS", "2");
    }
    let k = opt(args, "--train-steps")
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(5);
    println!("{}", crate::bench::run(root, k)?);
    Ok(())
}
