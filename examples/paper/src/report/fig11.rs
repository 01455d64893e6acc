//! Fig. 11 (Sect. 3.2): rolling predictions of the barge heave and pitch, plotted at the
//! predicted time, from the prediction-only LSTM runs at 0.5, 2 and 5 s (the Wiener runs stand
//! in when the LSTM failed). Files `fig11_rolling_predictions.svg/.csv`; the report speaks of
//! it in the predictions section of [`super::fig9`].

use super::format::{f, write_csv};
use super::index::{window, Index, SERIES_DT};
use crate::cases::Variant;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use std::path::Path;

/// Degrees per radian.
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The prediction-only runs of the figure that ran, LSTM first.
fn runs<'a>(idx: &Index<'a>) -> Vec<&'a CaseResult> {
    let of = |key: &str| -> Vec<&'a CaseResult> {
        ["p0_5", "p2_0", "p5_0"]
            .iter()
            .filter_map(|h| idx.ran(&format!("fig9_{key}_{h}")))
            .collect()
    };
    let lstm = of(Variant::PredLstm.key());
    if lstm.is_empty() {
        of(Variant::PredWiener.key())
    } else {
        lstm
    }
}

/// `fig11_rolling_predictions.svg` and `.csv`, if any of the runs ran.
pub fn write_files(out: &Path, idx: &Index) -> Result<()> {
    let f11 = runs(idx);
    let Some(r0) = f11.first() else {
        return Ok(());
    };
    write_svg(out, r0, &f11)?;
    write_table(out, r0, &f11)
}

fn write_svg(out: &Path, r0: &CaseResult, f11: &[&CaseResult]) -> Result<()> {
    let name = r0.spec.variant.predictor().unwrap_or("LSTM");
    let (a, b) = (r0.spec.warmup_s + 50.0, r0.spec.warmup_s + 150.0);
    let mut ph = Panel {
        title: format!("Fig. 11: rolling {name} predictions of the barge heave (test sea), plotted at the predicted time"),
        x_label: "t (s)".into(),
        y_label: "heave (m)".into(),
        series: vec![Series::line("true", window(r0, "barge.heave", a, b, 1.0))],
    };
    let mut pp = Panel {
        title: format!("Fig. 11: rolling {name} predictions of the barge pitch"),
        x_label: "t (s)".into(),
        y_label: "pitch (deg)".into(),
        series: vec![Series::line("true", window(r0, "barge.pitch", a, b, DEG))],
    };
    for r in f11 {
        let h = r.spec.x.unwrap_or(0.0);
        let shift = |v: Vec<(f64, f64)>| {
            v.into_iter()
                .map(|(t, x)| (t + h, x))
                .filter(|(t, _)| *t <= b)
                .collect::<Vec<_>>()
        };
        ph.series.push(Series::line(
            format!("{h} s ahead"),
            shift(window(r, "predictor.heave_pred", a - h, b, 1.0)),
        ));
        pp.series.push(Series::line(
            format!("{h} s ahead"),
            shift(window(r, "predictor.pitch_pred", a - h, b, DEG)),
        ));
    }
    let svg = out.join("fig11_rolling_predictions.svg");
    panels(&svg, 1100, 380, &[ph, pp])
}

/// CSV: time, true heave / pitch, and each horizon's prediction at the predicted time.
fn write_table(out: &Path, r0: &CaseResult, f11: &[&CaseResult]) -> Result<()> {
    let mut header = vec![
        "time_s".to_string(),
        "heave_true_m".into(),
        "pitch_true_rad".into(),
    ];
    for r in f11 {
        let h = r.spec.x.unwrap_or(0.0);
        header.push(format!("heave_pred_{h}s_m"));
        header.push(format!("pitch_pred_{h}s_rad"));
    }
    let hdr: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let cell = |r: &CaseResult, c: &str, i: usize| {
        r.series
            .get(c)
            .and_then(|v| v.get(i))
            .map(|x| f(*x))
            .unwrap_or_default()
    };
    let mut rows = Vec::new();
    for (i, t) in r0.series_t.iter().enumerate() {
        let mut row = vec![
            f(*t),
            cell(r0, "barge.heave", i),
            cell(r0, "barge.pitch", i),
        ];
        for r in f11 {
            let k = (r.spec.x.unwrap_or(0.0) / SERIES_DT).round() as usize;
            for c in ["predictor.heave_pred", "predictor.pitch_pred"] {
                row.push(if i >= k {
                    cell(r, c, i - k)
                } else {
                    String::new()
                });
            }
        }
        rows.push(row);
    }
    write_csv(&out.join("fig11_rolling_predictions.csv"), &hdr, &rows)
}
