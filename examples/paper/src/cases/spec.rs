//! One case ([`CaseSpec`]: variant, mode, sea, overrides, duration, warm-up), the durations
//! and the plan (what to sweep) the case list is made from, and the helpers that build a case.

use super::variant::{Mode, Sea, Variant};
use serde::Serialize;

/// One simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseSpec {
    /// Unique, file-safe name.
    pub name: String,
    /// Group (figure) it belongs to.
    pub group: &'static str,
    /// Label in plots and tables.
    pub label: String,
    pub variant: Variant,
    pub mode: Mode,
    pub sea: Sea,
    /// Swept coordinate (lead [s], prediction horizon [s]) if any.
    pub x: Option<f64>,
    /// Extra `instance.variable = value` overrides.
    pub sets: Vec<(String, String)>,
    /// Stop time [s] (start 0).
    pub stop_s: f64,
    /// Statistics from this time on [s].
    pub warmup_s: f64,
    /// Keep the 0.1 s series (time-series plots, prediction errors).
    pub keep_series: bool,
    /// The predictor declares no model for the case's input chain, so its refusal at
    /// initialization is the expected outcome (reported as refused, not as failed).
    pub refusal_expected: bool,
}

impl CaseSpec {
    pub(super) fn new(
        name: impl Into<String>,
        group: &'static str,
        label: impl Into<String>,
        variant: Variant,
        mode: Mode,
        d: &Durations,
        long: bool,
    ) -> CaseSpec {
        CaseSpec {
            name: name.into(),
            group,
            label: label.into(),
            variant,
            mode,
            sea: Sea::TEST,
            x: None,
            sets: Vec::new(),
            stop_s: if long { d.headline_s } else { d.sweep_s } + d.warmup_s,
            warmup_s: d.warmup_s,
            keep_series: long,
            refusal_expected: variant.refuses_noisy_chain(),
        }
    }
    pub(super) fn set(mut self, k: &str, v: impl ToString) -> CaseSpec {
        self.sets.push((k.to_string(), v.to_string()));
        self
    }
    pub(super) fn at(mut self, x: f64) -> CaseSpec {
        self.x = Some(x);
        self
    }
    /// Relative cost, in full-system simulated seconds (progress and scheduling): a
    /// prediction-only system steps two FMUs at 0.1 s instead of fourteen at 0.005 s.
    pub fn cost(&self) -> f64 {
        // measured at 2000 s: a case with the windowed LSTM in the loop takes ≈ 8 times an
        // oracle case (10 predictions per simulated s), an LSTM prediction-only case ≈ 6 times
        let f = match self.variant {
            Variant::PredAr | Variant::PredWiener => 0.02,
            Variant::PredLstm => 6.0,
            Variant::Noisy | Variant::NoiseFree => 8.0,
            _ => 1.0,
        };
        self.stop_s * f
    }
    /// Every override of this case, in the order applied: sea state, mode, then `sets`.
    pub fn all_sets(&self) -> Vec<(String, String)> {
        let mut v = vec![
            ("barge.preset".to_string(), self.sea.preset.to_string()),
            ("barge.seed".to_string(), self.sea.seed.to_string()),
        ];
        for i in 1..=9 {
            v.push((format!("sahc_{i}.mode"), (self.mode as i32).to_string()));
        }
        v.extend(self.sets.iter().cloned());
        v
    }
}

/// Durations of the cases.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Durations {
    /// Analysed length of the headline cases (Figs. 13, 15) [s] (the paper's: 2000 s).
    pub headline_s: f64,
    /// Analysed length of the sweep cases [s].
    pub sweep_s: f64,
    /// Warm-up discarded before the statistics [s] (predictor history, filter transient).
    pub warmup_s: f64,
}

/// What to run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    pub durations: Durations,
    /// Oracle leads of Fig. 12 [s].
    pub leads_s: Vec<f64>,
    /// Prediction horizons of the noisy LSTM sweep [s].
    pub horizons_s: Vec<f64>,
    /// Prediction horizons of the AR / Wiener sweeps [s].
    pub swap_horizons_s: Vec<f64>,
    /// Prediction horizons with the Kalman estimator (little delay to undo), AR / Wiener [s].
    pub kalman_horizons_s: Vec<f64>,
    /// The same for the LSTM (fewer: an LSTM case costs about 3.5 others) [s].
    pub lstm_kalman_horizons_s: Vec<f64>,
    /// Sensor `estimator` values to compare (the first is the paper's Eq. 21 filter).
    pub estimators: Vec<i32>,
    /// Horizons of the prediction-only runs (Figs. 9 and 11), AR / Wiener [s].
    pub prediction_horizons_s: Vec<f64>,
    /// The same for the LSTM [s].
    pub lstm_prediction_horizons_s: Vec<f64>,
    /// Wiener history windows of the prediction-only runs (the Fig. 9 input-size analogue) [s].
    pub wiener_windows_s: Vec<f64>,
    /// Beyond the paper: sensor noise scale factors (× the sensor FMU's default noise).
    pub noise_scales: Vec<f64>,
    /// Horizons of the Kalman predictor without noise (group `own`) [s].
    pub own_horizons_s: Vec<f64>,
    /// Horizons of the shaped noise-aware predictors (group `shaping`) [s].
    pub shaping_horizons_s: Vec<f64>,
    /// All nine sea states × these seeds (empty = the test sea only).
    pub seas_seeds: Vec<i64>,
}

impl Plan {
    /// The default plan: leads −2 … 2 s by 0.1 s; horizons as listed (fewer for the LSTM,
    /// whose windowed forward pass makes a case about 8 times as costly).
    pub fn default_with(durations: Durations) -> Plan {
        Plan {
            durations,
            leads_s: (-20..=20).map(|i| i as f64 / 10.0).collect(),
            horizons_s: vec![1.0, 2.0, 2.5, 3.0, 3.5, 5.0],
            swap_horizons_s: vec![1.0, 2.0, 3.0, 4.0, 5.0],
            kalman_horizons_s: vec![0.1, 0.2, 0.3, 0.4, 0.6, 0.9, 1.2],
            lstm_kalman_horizons_s: vec![0.2, 0.4, 0.6, 0.9],
            estimators: vec![0, 1],
            prediction_horizons_s: (1..=10).map(|i| i as f64 / 2.0).collect(),
            lstm_prediction_horizons_s: vec![0.5, 1.0, 2.0, 3.0, 4.0, 5.0],
            wiener_windows_s: vec![10.0, 15.0, 20.0, 25.0, 30.0],
            noise_scales: vec![0.0, 0.5, 1.0, 2.0],
            own_horizons_s: vec![0.4, 0.5, 0.6, 0.7, 0.8],
            shaping_horizons_s: vec![0.9, 1.2, 1.4, 1.6],
            seas_seeds: Vec::new(),
        }
    }
}

/// A case whose predictor reads the sensor's Kalman estimator (`sensor.estimator` = 1): the
/// estimator's output is a motion estimate, neither noisy samples nor the Eq. 21 low-pass, so
/// the predictor's chain is declared clean (the contract has no term for an estimator's
/// residual error; what it leaves shows in the case's result).
pub(super) fn estimator_chain(mut c: CaseSpec) -> CaseSpec {
    c.refusal_expected = false;
    c.set("predictor.noise_heave", 0.0)
        .set("predictor.noise_pitch", 0.0)
        .set("predictor.input_filter", 0)
}

/// `c` with the predictor predicting the true motion (`target` = 0) although its system's
/// parameter set (`predictor_noisy.ssv`) declares the paper's target, the filtered motion: the
/// noise-aware predictors' cases at the loop's own horizons (≈ the oracle's best lead).
pub(super) fn true_motion_target(c: CaseSpec) -> CaseSpec {
    c.set("predictor.target", 0)
}

/// A swept value in a case name: sign as `p` / `m`, one decimal, `_` for the point.
pub(super) fn fmt_x(x: f64) -> String {
    let s = format!("{x:+.1}");
    s.replace('+', "p").replace('-', "m").replace('.', "_")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lead_names() {
        assert_eq!(fmt_x(-0.6), "m0_6");
        assert_eq!(fmt_x(2.0), "p2_0");
    }
}
