//! All nine Fig. 4 sea states × seeds (`--all-seas`): no compensation, SAHC without prediction
//! and the noisy LSTM at 3 s, each against its own sea's "none". File `seas.csv`; the report's
//! section.

use super::index::Index;
use super::table::{std_table, write_metric_csv};
use crate::runner::CaseResult;
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;

fn seas(results: &[CaseResult]) -> impl Iterator<Item = &CaseResult> {
    results.iter().filter(|r| r.spec.group == "seas")
}

/// `seas.csv`, if the sea-state cases ran.
pub fn write_files(out: &Path, idx: &Index, results: &[CaseResult]) -> Result<()> {
    if seas(results).next().is_none() {
        return Ok(());
    }
    write_metric_csv(&out.join("seas.csv"), seas(results), |r| idx.none_for(r))
}

/// The report's section, if the sea-state cases ran.
pub fn section(md: &mut String, idx: &Index, results: &[CaseResult]) {
    let names: Vec<&str> = seas(results).map(|r| r.spec.name.as_str()).collect();
    if names.is_empty() {
        return;
    }
    let _ = writeln!(md, "## All nine sea states (`seas.csv`)\n");
    std_table(md, idx, &names);
    let _ = writeln!(md, "The sensor noise level and the Kalman model are the sensor FMU's defaults, set for the test sea; at other seas the noise is the same absolute level.\n");
}
