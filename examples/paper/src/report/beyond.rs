//! Beyond the paper: how far the wreck motion can be pushed with the paper's noise. Every
//! estimator / predictor combination at its best horizon, the noise-level cases of the second
//! phase (`beyond_*`: the best Kalman configuration with the sensor noise scaled) and what
//! limits the reduction. Files `beyond_noise.csv/.svg`; the report's section.

use super::fig9::PredictionError;
use super::format::pct;
use super::index::{change_vs, sweep, Index};
use super::table::write_metric_csv;
use crate::metrics::reduction_pct;
use crate::observer::CaseMetrics;
use crate::paper_values as pv;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// `beyond_noise.csv` and `.svg`, if the second phase ran.
pub fn write_files(out: &Path, idx: &Index, results: &[CaseResult]) -> Result<()> {
    let bn = sweep(results, "beyond", None, |_| true);
    if bn.is_empty() {
        return Ok(());
    }
    let none = idx.reference();
    write_metric_csv(
        &out.join("beyond_noise.csv"),
        results.iter().filter(|r| r.spec.group == "beyond"),
        |_| none,
    )?;
    let mk = |pick: fn((f64, f64)) -> f64| -> Vec<(f64, f64)> {
        match none {
            Some(_) => bn
                .iter()
                .map(|(x, m)| (*x, pick(change_vs(m, none))))
                .collect(),
            None => Vec::new(),
        }
    };
    let paper = pv::NOISY_PRED_3_HEAVE_PCT;
    let ph = Panel {
        title:
            "Beyond the paper: wreck motion change vs sensor noise level (Kalman + best predictor)"
                .into(),
        x_label: "noise × default (0.2 × motion STD per sample)".into(),
        y_label: "change vs none (%)".into(),
        series: vec![
            Series::marked("heave", mk(|c| c.0)),
            Series::marked("pitch", mk(|c| c.1)),
            Series::reference(
                "paper, noise × 1 (heave)",
                vec![(1.0, paper), (1.0, paper + 0.5)],
            ),
        ],
    };
    panels(&out.join("beyond_noise.svg"), 900, 380, &[ph])
}

/// The report's section.
pub fn section(
    md: &mut String,
    idx: &Index,
    results: &[CaseResult],
    best_h: &BTreeMap<String, (f64, f64)>,
    f12: &[(f64, CaseMetrics)],
    perr: &[PredictionError],
) {
    let _ = writeln!(
        md,
        "## Beyond the paper: how far the wreck motion can be pushed with noise\n"
    );
    let Some(none) = idx.reference() else {
        let _ = writeln!(
            md,
            "- Not available: the reference case `fig13_none` failed.\n"
        );
        return;
    };
    best_table(md, idx, none, best_h);
    noise_table(md, results, none);
    limits(md, none, f12, perr);
}

/// Every configuration at its best horizon, and the best of all.
fn best_table(
    md: &mut String,
    idx: &Index,
    none: &CaseMetrics,
    best_h: &BTreeMap<String, (f64, f64)>,
) {
    let ch = |s: f64| pct(reduction_pct(s, none.wreck_heave_std_m));
    let _ = writeln!(md, "Same sea, same noise (the sensor FMU's default: 0.2 × the motion STD per 0.1 s sample), every estimator / predictor combination at its best horizon (heave STD; sweep length). The paper reaches {:.2} % with Eq. 21 + LSTM 3 s.\n", pv::NOISY_PRED_3_HEAVE_PCT);
    let _ = writeln!(md, "| estimator + predictor | best horizon (s) | wreck heave STD (m) | vs none |\n|---|---|---|---|");
    for (n, lab) in [
        (
            "fig15_sahc",
            "Eq. 21 filter, no prediction (headline length)",
        ),
        ("estimator1_sahc", "Kalman, no prediction"),
    ] {
        if let Some(m) = idx.m(n) {
            let s = m.wreck_heave_std_m;
            let _ = writeln!(md, "| {lab} | – | {s:.4} | {} |", ch(s));
        }
    }
    for (k, (h, s)) in best_h {
        let _ = writeln!(md, "| {k} | {h:.1} | {s:.4} | {} |", ch(*s));
    }
    let best = best_h
        .iter()
        .map(|(k, (h, s))| (k.clone(), *h, *s))
        .chain(idx.m("estimator1_sahc").map(|m| {
            (
                "Kalman, no prediction".to_string(),
                0.0,
                m.wreck_heave_std_m,
            )
        }))
        .filter(|x| x.2.is_finite())
        .min_by(|a, b| a.2.total_cmp(&b.2));
    let _ = writeln!(md);
    if let Some((k, h, s)) = &best {
        let _ = writeln!(md, "**Best with noise, without shaping: {k} at {h:.1} s, wreck heave STD {s:.4} m, {} against no compensation** (paper: {:.2} %; the loop-aware shaping goes further: \"Predictors in the loop\" below).\n", ch(*s), pv::NOISY_PRED_3_HEAVE_PCT);
    }
}

/// The noise-level cases of the second phase.
fn noise_table(md: &mut String, results: &[CaseResult], none: &CaseMetrics) {
    let beyond: Vec<(&CaseResult, &CaseMetrics)> = results
        .iter()
        .filter(|r| r.spec.group == "beyond")
        .filter_map(|r| Some((r, r.metrics.as_ref()?)))
        .collect();
    let Some((first, _)) = beyond.first() else {
        return;
    };
    let config = first.spec.label.split(", noise").next().unwrap_or("");
    let _ = writeln!(md, "Noise level (second phase, `beyond_noise.csv`, `beyond_noise.svg`): the best Kalman configuration of the table above, `{config}`, with the sensor noise scaled:\n");
    let _ = writeln!(md, "| noise × | wreck heave STD (m) | heave vs none | pitch vs none | tension STD max (kN) | valve sat. |\n|---|---|---|---|---|---|");
    for (r, m) in &beyond {
        let (dh, dp) = change_vs(m, Some(none));
        let _ = writeln!(
            md,
            "| {:.1} | {:.4} | {} | {} | {:.0} | {:.2} % |",
            r.spec.x.unwrap_or(f64::NAN),
            m.wreck_heave_std_m,
            pct(dh),
            pct(dp),
            m.tension_std_max_n / 1e3,
            100.0 * m.valve_saturated_frac
        );
    }
    let _ = writeln!(md);
}

/// The oracle bound, the predictors' noise amplification and what limits the reduction.
fn limits(
    md: &mut String,
    none: &CaseMetrics,
    f12: &[(f64, CaseMetrics)],
    perr: &[PredictionError],
) {
    let oracle_best = f12
        .iter()
        .map(|(_, m)| m.wreck_heave_std_m)
        .fold(f64::INFINITY, f64::min);
    if oracle_best.is_finite() {
        let ch = pct(reduction_pct(oracle_best, none.wreck_heave_std_m));
        let _ = writeln!(md, "- Bound without noise and with perfect prediction: the best oracle lead (Fig. 12) gives {oracle_best:.4} m ({ch}).");
    }
    let first_kalman = perr
        .iter()
        .filter(|p| p.predictor.contains("closed loop") && p.predictor.contains("Kalman"))
        .min_by(|a, b| a.horizon_s.total_cmp(&b.horizon_s));
    if let Some(p) = first_kalman {
        let _ = writeln!(md, "- The predictors amplify the estimator's residual noise: with Kalman input, {} at {:.1} s has nRMSE {:.2} against the true motion (clean input: the `clean input` rows of the Fig. 9 table), growing with the horizon (closed-loop rows there).", p.predictor, p.horizon_s, p.heave_nrmse);
    }
    let _ = writeln!(md, "- What limits it, from these runs: (1) **noise**: the reduction falls steadily with the noise level (table above; noise × 0 is this configuration's noise-free limit, short of the oracle bound because its horizon was chosen for the noise, not for the 0.6 s loop lag); (2) **the estimator's lag / gain**: Eq. 21 delays the motion ≈ 2.2 s and cuts it to ≈ 0.7 (Fig. 14 table), so its predictor must look ≈ 2.8 s ahead, where prediction errors are large; the Kalman wave-model observer has almost no lag and unit gain but passes more noise (3.5 × the Eq. 21 filter's residual, sensor_filter README); (3) **noise amplification by the predictor**: a linear predictor fitted to clean motion (the Wiener predictor; the AR before its ridge fit) has long-horizon weights that amplify residual noise (see the closed-loop nRMSE rows), so it only helps at short horizons after the Kalman estimator, and the best horizon trades cancelling the 0.6 s loop lag against amplifying noise; a predictor fitted to noisy, filtered inputs against clean targets (`lstm_train train --noisy`) is the remedy; (4) saturation: valve / stroke saturation (tables) when the reference is noisy.\n");
}
