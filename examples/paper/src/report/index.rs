//! The results by case name, and the look-ups the figures share: a case's metrics, the change of
//! one case against another, the cases of a swept group, a window of a kept series.

use crate::cases::{CaseSpec, Variant};
use crate::metrics::reduction_pct;
use crate::observer::CaseMetrics;
use crate::runner::CaseResult;
use std::collections::BTreeMap;

/// Sampling of the kept series [s].
pub const SERIES_DT: f64 = 0.1;

/// The name of the case every reduction is measured against (no compensation, test sea).
pub const REFERENCE: &str = "fig13_none";

/// The results by case name.
pub struct Index<'a> {
    by_name: BTreeMap<&'a str, &'a CaseResult>,
}

impl<'a> Index<'a> {
    /// Index `r` by case name.
    pub fn new(r: &'a [CaseResult]) -> Index<'a> {
        Index {
            by_name: r.iter().map(|c| (c.spec.name.as_str(), c)).collect(),
        }
    }
    /// The result of case `name`.
    pub fn get(&self, name: &str) -> Option<&'a CaseResult> {
        self.by_name.get(name).copied()
    }
    /// The metrics of case `name`, if it ran.
    pub fn m(&self, name: &str) -> Option<&'a CaseMetrics> {
        self.get(name).and_then(|c| c.metrics.as_ref())
    }
    /// The result of case `name`, if it ran.
    pub fn ran(&self, name: &str) -> Option<&'a CaseResult> {
        self.get(name).filter(|r| r.metrics.is_some())
    }
    /// The metrics of [`REFERENCE`].
    pub fn reference(&self) -> Option<&'a CaseMetrics> {
        self.m(REFERENCE)
    }
    /// The "no compensation" case of a result: the same sea state and seed for a sea-state
    /// case, else [`REFERENCE`].
    pub fn none_for(&self, r: &CaseResult) -> Option<&'a CaseMetrics> {
        if r.spec.group == "seas" {
            let stem = r.spec.name.rsplit_once('_').map(|(a, _)| a)?;
            return self.m(&format!("{stem}_none"));
        }
        self.reference()
    }
    /// (heave %, pitch %) STD change of case `a` against case `b`.
    pub fn change(&self, a: &str, b: &str) -> (Option<f64>, Option<f64>) {
        match (self.m(a), self.m(b)) {
            (Some(x), Some(y)) => (
                Some(reduction_pct(x.wreck_heave_std_m, y.wreck_heave_std_m)),
                Some(reduction_pct(x.wreck_pitch_std_rad, y.wreck_pitch_std_rad)),
            ),
            _ => (None, None),
        }
    }
}

/// (heave %, pitch %) STD change of `m` against `none` (NaN without a reference).
pub fn change_vs(m: &CaseMetrics, none: Option<&CaseMetrics>) -> (f64, f64) {
    none.map_or((f64::NAN, f64::NAN), |n| {
        (
            reduction_pct(m.wreck_heave_std_m, n.wreck_heave_std_m),
            reduction_pct(m.wreck_pitch_std_rad, n.wreck_pitch_std_rad),
        )
    })
}

/// The cases of `group` (of `variant`, if given, and passing `pred`) that ran, as (swept
/// coordinate, metrics) in increasing coordinate.
pub fn sweep(
    results: &[CaseResult],
    group: &str,
    variant: Option<Variant>,
    pred: impl Fn(&CaseSpec) -> bool,
) -> Vec<(f64, CaseMetrics)> {
    let mut v: Vec<(f64, CaseMetrics)> = results
        .iter()
        .filter(|r| {
            r.spec.group == group && variant.is_none_or(|x| r.spec.variant == x) && pred(&r.spec)
        })
        .filter_map(|r| Some((r.spec.x?, r.metrics.clone()?)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The kept series `col` of `r` between `t0` and `t1` [s], times `scale`, as (t, value).
pub fn window(r: &CaseResult, col: &str, t0: f64, t1: f64, scale: f64) -> Vec<(f64, f64)> {
    match r.series.get(col) {
        Some(v) => r
            .series_t
            .iter()
            .zip(v)
            .filter(|(t, _)| **t >= t0 && **t <= t1)
            .map(|(t, x)| (*t, x * scale))
            .collect(),
        None => Vec::new(),
    }
}

/// Does the case read the sensor's Kalman estimator (`sensor.estimator` = 1)?
pub fn kalman(s: &CaseSpec) -> bool {
    s.sets
        .iter()
        .any(|(k, v)| k == "sensor.estimator" && v == "1")
}
