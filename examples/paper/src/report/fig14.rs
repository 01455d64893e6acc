//! Fig. 14 (Sect. 4.3): the sensor's estimate of the barge heave against the true motion: the
//! Eq. 21 filter (`fig15_sahc`) and the Kalman estimator (`estimator1_sahc`). File
//! `fig14_filter.svg`; delay (cross-correlation lag) and gain (STD ratio) of each estimate; the
//! filter delay against the paper's; the estimator table of the report.

use super::comparison::{Comparison, Texts, Values};
use super::index::{window, Index, SERIES_DT};
use crate::cases::Plan;
use crate::metrics::{best_lag, std};
use crate::paper_values as pv;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Delay and gain of the sensor's estimate against the true motion.
#[derive(Debug, Clone, Serialize)]
pub struct FilterCheck {
    pub case: String,
    pub heave_delay_s: f64,
    pub pitch_delay_s: f64,
    pub heave_gain: f64,
    pub pitch_gain: f64,
}

fn filter_check(r: &CaseResult) -> Option<FilterCheck> {
    let i0 = r.series_t.iter().position(|&t| t >= r.spec.warmup_s)?;
    let g = |a: &str| r.series.get(a).map(|v| &v[i0..]);
    let (zh, fh, zp, fp) = (
        g("barge.heave")?,
        g("sensor.heave_filtered")?,
        g("barge.pitch")?,
        g("sensor.pitch_filtered")?,
    );
    Some(FilterCheck {
        case: r.spec.name.clone(),
        heave_delay_s: best_lag(zh, fh, SERIES_DT, 60),
        pitch_delay_s: best_lag(zp, fp, SERIES_DT, 60),
        heave_gain: std(fh) / std(zh),
        pitch_gain: std(fp) / std(zp),
    })
}

/// The estimates checked, Eq. 21 first.
pub struct Fig14 {
    pub checks: Vec<FilterCheck>,
}

impl Fig14 {
    /// The checks of the cases that ran.
    pub fn new(idx: &Index) -> Fig14 {
        let checks = ["fig15_sahc", "estimator1_sahc"]
            .iter()
            .filter_map(|n| idx.ran(n))
            .filter_map(filter_check)
            .collect();
        Fig14 { checks }
    }

    /// `fig14_filter.svg`: 100 s of the true, noisy, filtered and Kalman-estimated heave.
    pub fn write_files(out: &Path, idx: &Index, plan: &Plan) -> Result<()> {
        let Some(r) = idx.ran("fig15_sahc") else {
            return Ok(());
        };
        let (a, b) = (
            plan.durations.warmup_s + 100.0,
            plan.durations.warmup_s + 200.0,
        );
        let mut p = Panel {
            title: "Fig. 14: barge heave, noisy measurement, Eq. 21 filter output".into(),
            x_label: "t (s)".into(),
            y_label: "heave (m)".into(),
            series: vec![
                Series::reference(
                    "noisy measurement",
                    window(r, "sensor.heave_noisy", a, b, 1.0),
                ),
                Series::line("true", window(r, "barge.heave", a, b, 1.0)),
                Series::line(
                    "Eq. 21 filtered",
                    window(r, "sensor.heave_filtered", a, b, 1.0),
                ),
            ],
        };
        if let Some(k) = idx.ran("estimator1_sahc") {
            p.series.push(Series::line(
                "Kalman estimator",
                window(k, "sensor.heave_filtered", a, b, 1.0),
            ));
        }
        panels(&out.join("fig14_filter.svg"), 1100, 380, &[p])
    }

    /// The Eq. 21 filter delay against the paper's.
    pub fn comparisons(&self, texts: &Texts) -> Result<Vec<Comparison>> {
        let Some(fc) = self.checks.first() else {
            return Ok(Vec::new());
        };
        let values = Values {
            paper: format!("{:.1}–{:.1} s", pv::FILTER_DELAY_S.0, pv::FILTER_DELAY_S.1),
            ours: format!(
                "{:.1} / {:.1} s (gain {:.2} / {:.2})",
                fc.heave_delay_s, fc.pitch_delay_s, fc.heave_gain, fc.pitch_gain
            ),
            difference: format!(
                "{:+.1} s vs the lower bound",
                fc.heave_delay_s - pv::FILTER_DELAY_S.0
            ),
            paper_value: Some(pv::FILTER_DELAY_S.0),
            our_value: Some(fc.heave_delay_s),
        };
        Ok(vec![texts.compare("filter_delay", values)?])
    }

    /// The report's estimator table (after Fig. 15's section).
    pub fn section(&self, md: &mut String) {
        if self.checks.is_empty() {
            return;
        }
        let _ = writeln!(md, "Estimate against the true barge motion (cross-correlation lag and STD ratio, 0.1 s samples):\n");
        let _ = writeln!(md, "| case | heave delay (s) | pitch delay (s) | heave gain | pitch gain |\n|---|---|---|---|---|");
        for c in &self.checks {
            let _ = writeln!(
                md,
                "| {} | {:.1} | {:.1} | {:.3} | {:.3} |",
                c.case, c.heave_delay_s, c.pitch_delay_s, c.heave_gain, c.pitch_gain
            );
        }
        let _ = writeln!(md);
    }
}
