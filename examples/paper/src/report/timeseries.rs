//! The headline figures' files (Figs. 13 and 15, the predictor swap): the wreck heave and pitch
//! of a list of cases over the last 300 s of the headline length (`<stem>_timeseries.svg`,
//! optionally `.csv`, with the barge motion) and their metric rows (`<stem>_std.csv`).

use super::format::{f, write_csv};
use super::index::{window, Index};
use super::table::write_metric_csv;
use crate::cases::Plan;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use std::path::Path;

/// A headline figure: its cases, its title and the stem of its files.
pub struct Headline {
    pub stem: &'static str,
    pub title: &'static str,
    pub cases: &'static [&'static str],
    /// Write `<stem>_timeseries.csv` too.
    pub csv: bool,
}

impl Headline {
    /// Write the figure's files into `out`.
    pub fn write_files(&self, out: &Path, idx: &Index, plan: &Plan) -> Result<()> {
        let t_end = plan.durations.headline_s + plan.durations.warmup_s;
        let (w0, w1) = ((t_end - 300.0).max(plan.durations.warmup_s), t_end);
        let svg = out.join(format!("{}_timeseries.svg", self.stem));
        timeseries_plot(&svg, idx, self.cases, self.title, w0, w1)?;
        if self.csv {
            let csv = out.join(format!("{}_timeseries.csv", self.stem));
            timeseries_csv(&csv, idx, self.cases)?;
        }
        let none = idx.reference();
        write_metric_csv(
            &out.join(format!("{}_std.csv", self.stem)),
            self.cases.iter().filter_map(|n| idx.get(n)),
            |_| none,
        )
    }
}

fn timeseries_plot(
    path: &Path,
    idx: &Index,
    names: &[&str],
    title: &str,
    t0: f64,
    t1: f64,
) -> Result<()> {
    let mut ph = Panel {
        title: format!("{title}: wreck heave"),
        x_label: "t (s)".into(),
        y_label: "heave (m)".into(),
        series: vec![],
    };
    let mut pp = Panel {
        title: format!("{title}: wreck pitch"),
        x_label: "t (s)".into(),
        y_label: "pitch (deg)".into(),
        series: vec![],
    };
    for r in names.iter().filter_map(|n| idx.ran(n)) {
        ph.series.push(Series::line(
            r.spec.label.clone(),
            window(r, "wreck.heave", t0, t1, 1.0),
        ));
        pp.series.push(Series::line(
            r.spec.label.clone(),
            window(r, "wreck.pitch", t0, t1, 180.0 / std::f64::consts::PI),
        ));
    }
    panels(path, 1100, 380, &[ph, pp])
}

fn timeseries_csv(path: &Path, idx: &Index, names: &[&str]) -> Result<()> {
    let rs: Vec<&CaseResult> = names
        .iter()
        .filter_map(|n| idx.get(n))
        .filter(|r| !r.series_t.is_empty())
        .collect();
    let Some(first) = rs.first() else {
        return Ok(());
    };
    let mut header = vec!["time_s".to_string()];
    let mut cols: Vec<&Vec<f64>> = Vec::new();
    for r in &rs {
        for (c, lab) in [
            ("wreck.heave", "wreck_heave_m"),
            ("wreck.pitch", "wreck_pitch_rad"),
        ] {
            if let Some(v) = r.series.get(c) {
                header.push(format!("{}:{lab}", r.spec.name));
                cols.push(v);
            }
        }
    }
    for (c, lab) in [
        ("barge.heave", "barge_heave_m"),
        ("barge.pitch", "barge_pitch_rad"),
    ] {
        if let Some(v) = first.series.get(c) {
            header.push(lab.into());
            cols.push(v);
        }
    }
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let rows: Vec<Vec<String>> = first
        .series_t
        .iter()
        .enumerate()
        .map(|(i, t)| {
            std::iter::once(f(*t))
                .chain(
                    cols.iter()
                        .map(|c| c.get(i).map(|x| f(*x)).unwrap_or_default()),
                )
                .collect()
        })
        .collect();
    write_csv(path, &h, &rows)
}
