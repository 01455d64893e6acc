//! The prediction-time sweeps with noise (Sect. 4.3, the horizon behind Fig. 15): every
//! predictor after the Eq. 21 filter and after the Kalman estimator, and the predictor swap at
//! 3 s (`predictor_ar.ssd`, `predictor_wiener.ssd`: the system file alone changes the
//! predictor). Files `horizon_sweep.csv/.svg`, `swap_timeseries.svg`, `swap_std.csv`; the best
//! LSTM horizon against the paper's; the report's section.

use super::comparison::{Comparison, Texts, Values};
use super::format::{f, pct, write_csv};
use super::index::{change_vs, kalman, sweep, Index};
use super::table::std_table;
use super::timeseries::Headline;
use crate::cases::{CaseSpec, Variant};
use crate::metrics::reduction_pct;
use crate::observer::CaseMetrics;
use crate::paper_values as pv;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The predictor swap's cases and files.
pub const SWAP: Headline = Headline {
    stem: "swap",
    title: "Predictor swap (noise, 3 s)",
    cases: &[
        "fig15_lstm_p3_0",
        "swap_ar_noisy_p3_0",
        "swap_wiener_noisy_p3_0",
    ],
    csv: false,
};

type Select = fn(&CaseSpec) -> bool;

/// The swept series: label, group, system variant and a filter on the case.
const SERIES: [(&str, &str, Variant, Select); 8] = [
    (
        "LSTM, Eq. 21 filter",
        "horizon_sweep",
        Variant::Noisy,
        |_| true,
    ),
    (
        "AR, Eq. 21 filter",
        "horizon_sweep",
        Variant::NoisyAr,
        |_| true,
    ),
    (
        "Wiener, Eq. 21 filter",
        "horizon_sweep",
        Variant::NoisyWiener,
        |_| true,
    ),
    (
        "LSTM (streaming), Eq. 21 filter",
        "horizon_sweep",
        Variant::NoisyLstmStream,
        |_| true,
    ),
    (
        "Kalman, Eq. 21 filter",
        "horizon_sweep",
        Variant::NoisyKalman,
        |_| true,
    ),
    (
        "LSTM, Kalman estimator",
        "estimator",
        Variant::Noisy,
        kalman,
    ),
    (
        "AR, Kalman estimator",
        "estimator",
        Variant::NoisyAr,
        kalman,
    ),
    (
        "Wiener, Kalman estimator",
        "estimator",
        Variant::NoisyWiener,
        kalman,
    ),
];

/// The reference levels drawn across the sweep panels.
const REFERENCES: [(&str, &str); 3] = [
    ("fig13_none", "no compensation"),
    ("fig15_sahc", "SAHC, no prediction, Eq. 21"),
    ("estimator1_sahc", "SAHC, no prediction, Kalman"),
];

/// The sweeps that ran and the best horizon of each.
pub struct Horizon {
    sweeps: Vec<(&'static str, Vec<(f64, CaseMetrics)>)>,
    /// Series label → (best horizon [s], wreck heave STD there [m]).
    pub best: BTreeMap<String, (f64, f64)>,
}

impl Horizon {
    /// The series of [`SERIES`] that have cases.
    pub fn new(results: &[CaseResult]) -> Horizon {
        let mut sweeps = Vec::new();
        let mut best = BTreeMap::new();
        for (label, group, var, pred) in SERIES {
            let s = sweep(results, group, Some(var), pred);
            if s.is_empty() {
                continue;
            }
            let b = s
                .iter()
                .map(|(x, m)| (*x, m.wreck_heave_std_m))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some(b) = b {
                best.insert(label.to_string(), b);
            }
            sweeps.push((label, s));
        }
        Horizon { sweeps, best }
    }

    /// `horizon_sweep.csv` and `.svg`, the reduction against `idx`'s reference.
    pub fn write_files(&self, out: &Path, idx: &Index) -> Result<()> {
        let none = idx.reference();
        let mut rows = Vec::new();
        for (label, s) in &self.sweeps {
            for (x, m) in s {
                let (dh, dp) = change_vs(m, none);
                let cell = |d: f64| none.map(|_| f(d)).unwrap_or_default();
                rows.push(vec![
                    format!("\"{label}\""),
                    f(*x),
                    f(m.wreck_heave_std_m),
                    f(m.wreck_pitch_std_deg),
                    cell(dh),
                    cell(dp),
                ]);
            }
        }
        if rows.is_empty() {
            return Ok(());
        }
        let header = [
            "series",
            "horizon_s",
            "wreck_heave_std_m",
            "wreck_pitch_std_deg",
            "heave_change_vs_none_pct",
            "pitch_change_vs_none_pct",
        ];
        write_csv(&out.join("horizon_sweep.csv"), &header, &rows)?;
        let svg = out.join("horizon_sweep.svg");
        panels(&svg, 1000, 380, &self.panels(idx))
    }

    /// Heave and pitch STD against the horizon, with the reference levels.
    fn panels(&self, idx: &Index) -> [Panel; 2] {
        let panel = |chan: &str, unit: &str, pick: fn(&CaseMetrics) -> f64| {
            let mut p = Panel {
                title: format!("Prediction-time sweep with noise: wreck {chan} STD"),
                x_label: "prediction horizon (s)".into(),
                y_label: format!("{chan} STD ({unit})"),
                series: self
                    .sweeps
                    .iter()
                    .map(|(label, s)| {
                        Series::marked(*label, s.iter().map(|(x, m)| (*x, pick(m))).collect())
                    })
                    .collect(),
            };
            let lo = self
                .sweeps
                .iter()
                .map(|(_, s)| s[0].0)
                .fold(f64::INFINITY, f64::min);
            let hi = self
                .sweeps
                .iter()
                .map(|(_, s)| s[s.len() - 1].0)
                .fold(f64::NEG_INFINITY, f64::max);
            for (n, lab) in REFERENCES {
                if let Some(m) = idx.m(n) {
                    let y = pick(m);
                    p.series
                        .push(Series::reference(lab, vec![(lo, y), (hi, y)]));
                }
            }
            p
        };
        [
            panel("heave", "m", |m| m.wreck_heave_std_m),
            panel("pitch", "deg", |m| m.wreck_pitch_std_deg),
        ]
    }

    /// The best LSTM horizon after the Eq. 21 filter against the paper's.
    pub fn comparisons(&self, texts: &Texts) -> Result<Vec<Comparison>> {
        let Some((h, _)) = self.best.get("LSTM, Eq. 21 filter") else {
            return Ok(Vec::new());
        };
        let values = Values {
            paper: format!("{:.0} s", pv::NOISY_BEST_PREDICTION_S),
            ours: format!("{h:.1} s"),
            difference: format!("{:+.1} s", h - pv::NOISY_BEST_PREDICTION_S),
            paper_value: Some(pv::NOISY_BEST_PREDICTION_S),
            our_value: Some(*h),
        };
        Ok(vec![texts.compare("noisy_best_prediction_time", values)?])
    }

    /// The report's section: the best horizon of each series, then the swap's STD table.
    pub fn section(&self, md: &mut String, idx: &Index) {
        let none = idx.reference();
        let _ = writeln!(md, "## Prediction-time sweep with noise, predictor swap, estimator (`horizon_sweep.svg`, `horizon_sweep.csv`)\n");
        let _ = writeln!(md, "The AR and Wiener rows ran from `predictor_ar.ssd` / `predictor_wiener.ssd`, which differ from `SystemStructure.ssd` only in the predictor component's `source`: the swap is done by the system file alone.\n");
        let _ = writeln!(
            md,
            "| series | best horizon (s) | heave STD there (m) | vs none |\n|---|---|---|---|"
        );
        for (k, (h, s)) in &self.best {
            let _ = writeln!(
                md,
                "| {k} | {h:.1} | {s:.4} | {} |",
                pct(none.map_or(f64::NAN, |n| reduction_pct(*s, n.wreck_heave_std_m)))
            );
        }
        let _ = writeln!(md);
        std_table(md, idx, SWAP.cases);
    }
}
