//! Fig. 9 (Sect. 3.2): the prediction error against the horizon, from the predictor FMUs'
//! outputs in the master runs: clean input (prediction-only systems), the Wiener predictor by
//! history window (the input-size analogue of the paper's LSTM input length), and inside the
//! closed-loop runs. Files `fig9_prediction_nrmse.csv/.svg`,
//! `prediction_nrmse_closed_loop.svg`; the report's "Predictions (Figs. 9 and 11)" section.
//!
//! nRMSE = RMSE(pred(t) − truth(t + h)) / STD(truth) after the warm-up, on the 0.1 s series.

use super::format::{f, write_csv};
use super::index::{kalman, SERIES_DT};
use crate::cases::CaseSpec;
use crate::metrics::{rms, std};
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// A prediction error: nRMSE of heave and pitch (RMSE / STD of the truth).
#[derive(Debug, Clone, Serialize)]
pub struct PredictionError {
    pub case: String,
    pub predictor: String,
    pub horizon_s: f64,
    pub heave_nrmse: f64,
    pub pitch_nrmse: f64,
    /// RMSE [m] and [deg] (the paper's Fig. 9 axis).
    pub heave_rmse_m: f64,
    pub pitch_rmse_deg: f64,
}

/// (nRMSE, RMSE) of `pred(t)` against `truth(t + horizon)` after the warm-up.
fn nrmse(r: &CaseResult, pred: &str, truth: &str, horizon_s: f64) -> Option<(f64, f64)> {
    let p = r.series.get(pred)?;
    let z = r.series.get(truth)?;
    let k = (horizon_s / SERIES_DT).round() as usize;
    let i0 = r.series_t.iter().position(|&t| t >= r.spec.warmup_s)?;
    let n = p.len().min(z.len());
    if n <= i0 + k + 10 {
        return None;
    }
    let err: Vec<f64> = (i0..n - k).map(|i| p[i] - z[i + k]).collect();
    Some((rms(&err) / std(&z[i0..n]), rms(&err)))
}

fn prediction_error(r: &CaseResult) -> Option<PredictionError> {
    let h = r.spec.x?;
    if !r.spec.variant.has_predictor() || r.spec.group == "beyond" {
        return None;
    }
    let (heave_nrmse, heave_rmse_m) = nrmse(r, "predictor.heave_pred", "barge.heave", h)?;
    let (pitch_nrmse, pitch_rmse) = nrmse(r, "predictor.pitch_pred", "barge.pitch", h)?;
    Some(PredictionError {
        case: r.spec.name.clone(),
        predictor: predictor_name(&r.spec),
        horizon_s: h,
        heave_nrmse,
        pitch_nrmse,
        heave_rmse_m,
        pitch_rmse_deg: pitch_rmse.to_degrees(),
    })
}

/// The predictor and its input, as a series name of the prediction-error table.
fn predictor_name(s: &CaseSpec) -> String {
    let p = s.variant.predictor().unwrap_or("-");
    let window = s
        .sets
        .iter()
        .find(|(k, _)| k == "predictor.window")
        .map(|(_, v)| format!(", window {v} s"))
        .unwrap_or_default();
    let input = if s.variant.prediction_only() || !s.variant.has_sensor() {
        "clean input"
    } else if kalman(s) {
        "noisy, Kalman"
    } else {
        "noisy, Eq. 21"
    };
    let lp = if s.variant.prediction_only() {
        ""
    } else {
        " (closed loop)"
    };
    format!("{p}{window}, {input}{lp}")
}

/// Heave and pitch nRMSE-vs-horizon panels of the selected prediction-error series.
fn nrmse_panels(
    perr: &[PredictionError],
    what: &str,
    sel: &dyn Fn(&&PredictionError) -> bool,
) -> Vec<Panel> {
    let mut names: Vec<&str> = perr
        .iter()
        .filter(|p| sel(p))
        .map(|p| p.predictor.as_str())
        .collect();
    names.dedup();
    let panel = |chan: &str, pick: fn(&PredictionError) -> f64| Panel {
        title: format!("Prediction nRMSE (RMSE / STD of the true motion), {chan}: {what}"),
        x_label: "horizon (s)".into(),
        y_label: "nRMSE".into(),
        series: names
            .iter()
            .map(|n| {
                Series::marked(
                    *n,
                    perr.iter()
                        .filter(|p| sel(p) && p.predictor == *n)
                        .map(|p| (p.horizon_s, pick(p)))
                        .collect(),
                )
            })
            .collect(),
    };
    vec![
        panel("heave", |p| p.heave_nrmse),
        panel("pitch", |p| p.pitch_nrmse),
    ]
}

/// The prediction errors of every case that ran with a predictor and a horizon, by predictor
/// and horizon (one per pair).
pub struct Fig9 {
    pub errors: Vec<PredictionError>,
}

impl Fig9 {
    /// The prediction errors of `results`.
    pub fn new(results: &[CaseResult]) -> Fig9 {
        let mut errors: Vec<PredictionError> = results
            .iter()
            .filter(|r| r.metrics.is_some())
            .filter_map(prediction_error)
            .collect();
        errors.sort_by(|a, b| {
            a.predictor
                .cmp(&b.predictor)
                .then(a.horizon_s.total_cmp(&b.horizon_s))
        });
        errors.dedup_by(|a, b| {
            a.predictor == b.predictor && (a.horizon_s - b.horizon_s).abs() < 1e-9
        });
        Fig9 { errors }
    }

    /// `fig9_prediction_nrmse.csv/.svg` and `prediction_nrmse_closed_loop.svg`.
    pub fn write_files(&self, out: &Path) -> Result<()> {
        if self.errors.is_empty() {
            return Ok(());
        }
        let rows: Vec<Vec<String>> = self
            .errors
            .iter()
            .map(|p| {
                vec![
                    format!("\"{}\"", p.predictor),
                    f(p.horizon_s),
                    f(p.heave_nrmse),
                    f(p.pitch_nrmse),
                    f(p.heave_rmse_m),
                    f(p.pitch_rmse_deg),
                    p.case.clone(),
                ]
            })
            .collect();
        let header = [
            "predictor",
            "horizon_s",
            "heave_nrmse",
            "pitch_nrmse",
            "heave_rmse_m",
            "pitch_rmse_deg",
            "case",
        ];
        write_csv(&out.join("fig9_prediction_nrmse.csv"), &header, &rows)?;
        self.write_svgs(out)
    }

    fn write_svgs(&self, out: &Path) -> Result<()> {
        let clean =
            |p: &&PredictionError| p.predictor.contains("clean") && !p.predictor.contains("window");
        let by_window = |p: &&PredictionError| p.predictor.contains("window");
        let closed = |p: &&PredictionError| p.predictor.contains("closed loop");
        let mut figs = nrmse_panels(&self.errors, "clean input, prediction-only runs", &clean);
        figs.extend(nrmse_panels(
            &self.errors,
            "Wiener predictor by history window (the Fig. 9 input-size analogue)",
            &by_window,
        ));
        panels(&out.join("fig9_prediction_nrmse.svg"), 1000, 340, &figs)?;
        let cl = nrmse_panels(&self.errors, "inside the closed-loop runs", &closed);
        if cl.iter().any(|p| !p.series.is_empty()) {
            let svg = out.join("prediction_nrmse_closed_loop.svg");
            panels(&svg, 1000, 340, &cl)?;
        }
        Ok(())
    }

    /// The report's "Predictions (Figs. 9 and 11)" section.
    pub fn section(&self, md: &mut String) {
        let _ = writeln!(md, "## Predictions (Figs. 9 and 11: `fig9_prediction_nrmse.svg/.csv`, `fig11_rolling_predictions.svg/.csv`)\n");
        let _ = writeln!(md, "nRMSE = RMSE(prediction(t) − truth(t + horizon)) / STD(truth), after the warm-up, from the predictor FMUs' outputs in the master runs (noisy rows include the filter's error: they are measured against the clean motion). The paper's Fig. 9 varies the LSTM input length (10–30 s); that needs one network trained per input length, which the predictor crates do not ship, so the input-size comparison is made with the Wiener predictor's `window` parameter (10–30 s), set by the scenario (`fig9w_*`); the LSTM, AR and Wiener rows with clean input come from the prediction-only systems `prediction_{{lstm,ar,wiener}}.ssd` (barge → predictor, 0.1 s step, the sweep length). Fig. 11 (`fig11_rolling_predictions`) shows the LSTM at 0.5, 2 and 5 s (the Wiener predictor if the LSTM failed).\n");
        let _ = writeln!(
            md,
            "| predictor | horizon (s) | heave nRMSE | pitch nRMSE | heave RMSE (m) | pitch RMSE (deg) |\n|---|---|---|---|---|---|"
        );
        for p in self.errors.iter().filter(|p| shown(p)) {
            let _ = writeln!(
                md,
                "| {} | {:.1} | {:.3} | {:.3} | {:.4} | {:.4} |",
                p.predictor,
                p.horizon_s,
                p.heave_nrmse,
                p.pitch_nrmse,
                p.heave_rmse_m,
                p.pitch_rmse_deg
            );
        }
        let _ = writeln!(md, "\n(clean rows at 0.5 s and whole seconds, window rows at 1, 3, 5 s; every row in `fig9_prediction_nrmse.csv`)");
        let _ = writeln!(md);
    }
}

/// Is the row in the report's table (all rows are in the CSV)?
fn shown(p: &PredictionError) -> bool {
    let whole =
        (p.horizon_s - p.horizon_s.round()).abs() < 1e-9 || (p.horizon_s - 0.5).abs() < 1e-9;
    if p.predictor.contains("window") {
        [1.0, 3.0, 5.0]
            .iter()
            .any(|h| (p.horizon_s - h).abs() < 1e-9)
    } else {
        p.predictor.contains("closed loop") || whole
    }
}
