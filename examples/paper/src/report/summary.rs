//! `summary.json`: the plan, the comparisons, the prediction errors, the estimator checks, the
//! best lead and horizons, and every case's spec and metrics (wall times included).

use super::comparison::Comparison;
use super::fig12::BestLead;
use super::fig14::FilterCheck;
use super::fig9::PredictionError;
use super::index::{change_vs, Index};
use crate::cases::{CaseSpec, Plan};
use crate::observer::CaseMetrics;
use crate::runner::{CaseResult, Systems};
use anyhow::{Context, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Everything `summary.json` holds.
#[derive(Serialize)]
pub struct Summary<'a> {
    pub title: &'static str,
    pub wall_s: f64,
    pub threads: usize,
    pub plan: &'a Plan,
    pub missing_systems: BTreeMap<String, String>,
    pub comparisons: &'a [Comparison],
    pub prediction_errors: &'a [PredictionError],
    pub filter_checks: &'a [FilterCheck],
    pub best_oracle_lead: Option<&'a BestLead>,
    pub best_noisy_horizon: &'a BTreeMap<String, (f64, f64)>,
    pub cases: Vec<CaseSummary<'a>>,
}

/// One case in `summary.json`.
#[derive(Serialize)]
pub struct CaseSummary<'a> {
    spec: &'a CaseSpec,
    metrics: Option<&'a CaseMetrics>,
    heave_change_vs_none_pct: Option<f64>,
    pitch_change_vs_none_pct: Option<f64>,
    error: Option<&'a str>,
    wall_s: f64,
}

/// Every case, its changes against its "none".
pub fn cases<'a>(idx: &Index, results: &'a [CaseResult]) -> Vec<CaseSummary<'a>> {
    results
        .iter()
        .map(|r| {
            let change = r
                .metrics
                .as_ref()
                .zip(idx.none_for(r))
                .map(|(m, z)| change_vs(m, Some(z)));
            CaseSummary {
                spec: &r.spec,
                metrics: r.metrics.as_ref(),
                heave_change_vs_none_pct: change.map(|c| c.0),
                pitch_change_vs_none_pct: change.map(|c| c.1),
                error: r.error.as_deref(),
                wall_s: r.wall_s,
            }
        })
        .collect()
}

/// The systems not available, by `.ssd` file.
pub fn missing(systems: &Systems) -> BTreeMap<String, String> {
    systems
        .missing
        .iter()
        .map(|(k, v)| (k.ssd().to_string(), v.clone()))
        .collect()
}

impl Summary<'_> {
    /// Write `<out>/summary.json`.
    pub fn write(&self, out: &Path) -> Result<()> {
        let j = serde_json::to_vec_pretty(self)?;
        std::fs::write(out.join("summary.json"), j).context("writing summary.json")
    }
}
