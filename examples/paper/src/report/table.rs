//! The per-case tables: a metric row of every case (`cases.csv` and the figures' `*_std.csv`)
//! and the Markdown STD table of a list of cases.

use super::format::{f, pct, write_csv};
use super::index::{change_vs, Index};
use crate::observer::CaseMetrics;
use crate::runner::CaseResult;
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;

/// Columns of a metric row.
const METRIC_HEADER: [&str; 22] = [
    "case",
    "group",
    "label",
    "variant",
    "mode",
    "x",
    "analysed_s",
    "wreck_heave_std_m",
    "wreck_pitch_std_deg",
    "heave_change_vs_none_pct",
    "pitch_change_vs_none_pct",
    "heave_efficiency",
    "pitch_efficiency",
    "peak_tension_kN",
    "static_tension_kN",
    "daf",
    "tension_std_max_kN",
    "stroke_saturated_pct",
    "valve_saturated_pct",
    "slack_events",
    "mean_power_kW",
    "wall_s",
];

/// The metric row of `r`, its changes against `none`.
fn metric_row(r: &CaseResult, none: Option<&CaseMetrics>) -> Vec<String> {
    let s = &r.spec;
    let mut v = vec![
        s.name.clone(),
        s.group.to_string(),
        format!("\"{}\"", s.label),
        s.variant.key().to_string(),
        format!("{:?}", s.mode),
        s.x.map(f).unwrap_or_default(),
    ];
    match &r.metrics {
        Some(m) => {
            let (dh, dp) = change_vs(m, none);
            v.extend([
                f(m.analysed_s),
                f(m.wreck_heave_std_m),
                f(m.wreck_pitch_std_deg),
                f(dh),
                f(dp),
                f(m.heave_efficiency),
                f(m.pitch_efficiency),
                f(m.peak_tension_n / 1e3),
                f(m.static_tension_n / 1e3),
                f(m.daf),
                f(m.tension_std_max_n / 1e3),
                f(100.0 * m.stroke_saturated_frac),
                f(100.0 * m.valve_saturated_frac),
                m.slack_events.to_string(),
                f(m.mean_power_w / 1e3),
            ]);
        }
        None => v.extend(std::iter::repeat_n(String::new(), 15)),
    }
    v.push(f(r.wall_s));
    v
}

/// A CSV of the metric rows of `rows`, each with its changes against `none(result)`.
pub fn write_metric_csv<'a>(
    path: &Path,
    rows: impl IntoIterator<Item = &'a CaseResult>,
    none: impl Fn(&CaseResult) -> Option<&'a CaseMetrics>,
) -> Result<()> {
    let rows: Vec<Vec<String>> = rows.into_iter().map(|r| metric_row(r, none(r))).collect();
    write_csv(path, &METRIC_HEADER, &rows)
}

/// The Markdown STD table of the cases `names` (those that are in the results), then a blank
/// line.
pub fn std_table(md: &mut String, idx: &Index, names: &[&str]) {
    let _ = writeln!(md, "| case | wreck heave STD (m) | wreck pitch STD (deg) | heave vs none | pitch vs none | heave eff. | peak tension (kN) | DAF | tension STD max (kN) | stroke sat. | valve sat. | slack events | mean power (kW) |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in names.iter().filter_map(|n| idx.get(n)) {
        match &r.metrics {
            Some(m) => std_row(md, r, m, idx.none_for(r)),
            None => {
                let why: String = r
                    .error
                    .as_deref()
                    .unwrap_or("?")
                    .replace('|', "/")
                    .chars()
                    .take(200)
                    .collect();
                let word = if r.refused_as_expected() {
                    "refused as planned"
                } else {
                    "failed"
                };
                let _ = writeln!(md, "| {} | {word}: {why} |||||||||||", r.spec.label);
            }
        }
    }
    let _ = writeln!(md);
}

fn std_row(md: &mut String, r: &CaseResult, m: &CaseMetrics, none: Option<&CaseMetrics>) {
    let (dh, dp) = change_vs(m, none);
    let _ = writeln!(
        md,
        "| {} | {:.4} | {:.4} | {} | {} | {:.3} | {:.0} | {:.3} | {:.0} | {:.2} % | {:.2} % | {} | {:.0} |",
        r.spec.label,
        m.wreck_heave_std_m,
        m.wreck_pitch_std_deg,
        pct(dh),
        pct(dp),
        m.heave_efficiency,
        m.peak_tension_n / 1e3,
        m.daf,
        m.tension_std_max_n / 1e3,
        100.0 * m.stroke_saturated_frac,
        100.0 * m.valve_saturated_frac,
        m.slack_events,
        m.mean_power_w / 1e3
    );
}
