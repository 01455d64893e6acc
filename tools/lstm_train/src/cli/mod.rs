//! The `lstm_train` commands, one file each; `src/main.rs` dispatches to them.
//!
//! * `fit-ar` ([`fit_ar`]), `train` ([`train`]), `train-stream` ([`train_stream`]), `eval` and
//!   `eval ceiling` ([`eval`]), `fit-lstm` ([`fit_lstm`]), `bench` ([`bench`]).
//!
//! Every command takes the options after its name and the workspace root (where the FMUs'
//! resource folders are).

pub mod bench;
pub mod eval;
pub mod fit_ar;
pub mod fit_lstm;
pub mod train;
pub mod train_stream;

use anyhow::Result;
use std::path::PathBuf;

/// The workspace root (two levels above this crate).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The value after flag `name`, if any.
pub fn opt<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|s| s.as_str())
}

/// Whether flag `name` is present.
pub fn flag(args: &[String], name: &str) -> bool {
    args.iter().any(|a| a == name)
}

/// Parse the value after flag `name` into `dst` (left as is when the flag is absent).
pub fn parse<T: std::str::FromStr>(args: &[String], name: &str, dst: &mut T) -> Result<()>
where
    T::Err: std::fmt::Display,
{
    if let Some(s) = opt(args, name) {
        *dst = s
            .parse()
            .map_err(|e| anyhow::anyhow!("{name}: cannot parse {s:?}: {e}"))?;
    }
    Ok(())
}
