//! The outcome of one case ([`CaseResult`]) and how it is made: the variables a case records,
//! the metrics observer of a case ([`observer_for`]), and the result from that observer or
//! from the reason the case could not run. The local runner ([`crate::runner`]) and the
//! cluster replay ([`crate::cluster`]) both build their results here.

use crate::cases::CaseSpec;
use crate::observer::{CaseMetrics, CaseObserver};
use crate::runner::Systems;
use orchestrator::slave::Slave;
use orchestrator::system::SystemStructure;
use std::collections::BTreeMap;

/// Columns every case keeps at 0.1 s (the rest only for `keep_series` cases).
pub const LIGHT_COLUMNS: [&str; 12] = [
    "wreck.heave",
    "wreck.pitch",
    "barge.heave",
    "barge.pitch",
    "barge.heave_oracle",
    "barge.pitch_oracle",
    "sensor.heave_filtered",
    "sensor.pitch_filtered",
    "sensor.heave_noisy",
    "sensor.pitch_noisy",
    "predictor.heave_pred",
    "predictor.pitch_pred",
];

/// Sampling of the kept series [s].
const SERIES_DT_S: f64 = 0.1;

/// The outcome of one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseResult {
    pub spec: CaseSpec,
    pub metrics: Option<CaseMetrics>,
    pub error: Option<String>,
    pub wall_s: f64,
    /// "terminated by the model": a slave asked to end the simulation
    /// (`fmi2Discard` with `fmi2Terminated`) at this instance and time; the case is kept
    /// (metrics over the time simulated), not failed.
    pub terminated_by_model: Option<String>,
    /// Decimated series (0.1 s): time and named columns (all for `keep_series`, else
    /// [`LIGHT_COLUMNS`]).
    #[serde(skip)]
    pub series_t: Vec<f64>,
    #[serde(skip)]
    pub series: BTreeMap<String, Vec<f64>>,
}

impl CaseResult {
    /// Whether the case failed: an error, other than a refusal the case expects.
    pub fn failed_unexpectedly(&self) -> bool {
        self.error.is_some() && !self.spec.refusal_expected
    }

    /// Whether the predictor refused the case's chain, as the case expects.
    pub fn refused_as_expected(&self) -> bool {
        self.error.is_some() && self.spec.refusal_expected
    }

    /// The result of a case that ran: the observer's metrics and kept series.
    pub fn ran(
        spec: &CaseSpec,
        obs: &CaseObserver,
        wall_s: f64,
        terminated_by_model: Option<String>,
    ) -> CaseResult {
        let mut series = BTreeMap::new();
        for c in obs.kept_columns() {
            if let Some(v) = obs.column(&c) {
                series.insert(c, v);
            }
        }
        CaseResult {
            spec: spec.clone(),
            metrics: Some(obs.metrics()),
            error: None,
            wall_s,
            terminated_by_model,
            series_t: obs.series_t.clone(),
            series,
        }
    }

    /// The result of a case that failed with `error`.
    pub fn failed(spec: &CaseSpec, error: String, wall_s: f64) -> CaseResult {
        CaseResult {
            spec: spec.clone(),
            metrics: None,
            error: Some(error),
            wall_s,
            terminated_by_model: None,
            series_t: Vec::new(),
            series: BTreeMap::new(),
        }
    }

    /// The result of a case whose system is not available: why it is missing.
    pub fn system_missing(spec: &CaseSpec, systems: &Systems) -> CaseResult {
        let why = systems
            .missing
            .get(&spec.variant)
            .cloned()
            .unwrap_or_else(|| "system not available".into());
        CaseResult::failed(spec, why, 0.0)
    }
}

/// The metrics observer of `spec` at base step `h_s` [s]: statistics after the warm-up, series
/// kept every 0.1 s (all columns for `keep_series`, else [`LIGHT_COLUMNS`]), DAF against
/// `static_tension_n`.
pub fn observer_for(spec: &CaseSpec, h_s: f64, static_tension_n: f64) -> CaseObserver {
    let every = ((SERIES_DT_S / h_s).round() as u64).max(1);
    let keep = if spec.keep_series {
        None
    } else {
        Some(LIGHT_COLUMNS.iter().map(|s| s.to_string()).collect())
    };
    CaseObserver::new(spec.warmup_s, every, static_tension_n, keep)
}

/// Does `sys` have the instance of the `instance.variable` key `k`?
pub fn has_instance(sys: &SystemStructure, k: &str) -> bool {
    k.split_once('.')
        .is_some_and(|(i, _)| sys.components.iter().any(|c| c.name == i))
}

/// The variables of one instance that [`CaseObserver`] reads.
fn wanted(inst: &str) -> Vec<String> {
    match inst {
        "wreck" => vec!["heave".into(), "pitch".into()],
        "barge" => vec![
            "heave".into(),
            "pitch".into(),
            "heave_oracle".into(),
            "pitch_oracle".into(),
        ],
        "slings" => (1..=9)
            .flat_map(|i| [format!("sling[{i}].tension"), format!("sling[{i}].slack")])
            .collect(),
        "sensor" => vec![
            "heave_filtered".into(),
            "pitch_filtered".into(),
            "heave_noisy".into(),
            "pitch_noisy".into(),
        ],
        "predictor" => vec!["heave_pred".into(), "pitch_pred".into()],
        i if i.starts_with("sahc_") => vec![
            "x_c".into(),
            "x_ref".into(),
            "power".into(),
            "stroke_saturated".into(),
            "valve_saturated".into(),
        ],
        _ => vec![],
    }
}

/// The variables a case records for [`CaseObserver`] (those of its system's instances).
pub fn variables_to_record(slaves: &[Box<dyn Slave>]) -> Vec<(String, String)> {
    let mut rec = Vec::new();
    for s in slaves {
        let inst = s.instance_name().to_string();
        let md = s.model_description();
        for v in wanted(&inst) {
            if md
                .variable(&v)
                .is_some_and(|sv| sv.kind.var_type() != modeldesc::VarType::String)
            {
                rec.push((inst.clone(), v));
            }
        }
    }
    rec
}
