//! The experiments of the paper as a list of cases. A case = one salvage system variant
//! (`examples/salvage/*.ssd`, packed to `.ssp`), a compensation mode, `--set`-style overrides
//! (barge lead, predictor horizon, sea state, seed, estimator), a duration and a warm-up.
//!
//! Groups (paper section / figure):
//! - `fig12`: oracle lead/lag sweep (Sect. 4.1): `oracle.ssd`, `barge.lead` = −2 … +2 s.
//! - `fig13`: no noise (Sect. 4.2): none, PHC, SAHC without prediction (oracle, lead 0), SAHC
//!   with LSTM prediction 0.6 s and 1 s (`noise_free.ssd`).
//! - `fig15`: noise + Eq. 21 filter (Sect. 4.3): SAHC without prediction
//!   (`no_prediction_noisy.ssd`), LSTM prediction 1, 3, 4 s (`SystemStructure.ssd`), and a
//!   prediction-time sweep.
//! - `swap`: the same noisy cases with the AR / Wiener predictor (`predictor_ar.ssd`,
//!   `predictor_wiener.ssd`: only the predictor's `source` differs).
//! - `estimator`, `beyond`: the sensor FMU's other estimator, and the best we can do with noise.
//! - `seas`: all nine Fig. 4 sea states × seeds (option `--all-seas`).

use serde::Serialize;

/// A salvage system file of `examples/salvage/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Variant {
    /// `oracle.ssd`: `barge.*_oracle` (true motion shifted by `barge.lead`) → cylinders.
    Oracle,
    /// `noise_free.ssd`: `barge` → LSTM predictor → cylinders.
    NoiseFree,
    /// `no_prediction_noisy.ssd`: noisy, filtered measurement → cylinders.
    NoPredictionNoisy,
    /// `SystemStructure.ssd`: noisy, filtered → LSTM predictor → cylinders.
    Noisy,
    /// `predictor_ar.ssd`: as `Noisy` with the AR predictor.
    NoisyAr,
    /// `predictor_wiener.ssd`: as `Noisy` with the Wiener predictor.
    NoisyWiener,
    /// `predictor_lstm_stream.ssd`: as `Noisy` with the streaming LSTM predictor.
    NoisyLstmStream,
    /// `predictor_kalman.ssd`: as `Noisy` with the Kalman predictor.
    NoisyKalman,
    /// `noise_free_kalman.ssd`: as `NoiseFree` with the Kalman predictor.
    NoiseFreeKalman,
    /// `prediction_lstm.ssd`: barge → LSTM predictor only (clean input, 0.1 s base step).
    PredLstm,
    /// `prediction_ar.ssd`: barge → AR predictor only.
    PredAr,
    /// `prediction_wiener.ssd`: barge → Wiener predictor only.
    PredWiener,
}

impl Variant {
    /// All variants, in a fixed order.
    pub const ALL: [Variant; 12] = [
        Variant::Oracle,
        Variant::NoiseFree,
        Variant::NoPredictionNoisy,
        Variant::Noisy,
        Variant::NoisyAr,
        Variant::NoisyWiener,
        Variant::NoisyLstmStream,
        Variant::NoisyKalman,
        Variant::NoiseFreeKalman,
        Variant::PredLstm,
        Variant::PredAr,
        Variant::PredWiener,
    ];
    /// The `.ssd` file in `examples/salvage/`.
    pub fn ssd(self) -> &'static str {
        match self {
            Variant::Oracle => "oracle.ssd",
            Variant::NoiseFree => "noise_free.ssd",
            Variant::NoPredictionNoisy => "no_prediction_noisy.ssd",
            Variant::Noisy => "SystemStructure.ssd",
            Variant::NoisyAr => "predictor_ar.ssd",
            Variant::NoisyWiener => "predictor_wiener.ssd",
            Variant::NoisyLstmStream => "predictor_lstm_stream.ssd",
            Variant::NoisyKalman => "predictor_kalman.ssd",
            Variant::NoiseFreeKalman => "noise_free_kalman.ssd",
            Variant::PredLstm => "prediction_lstm.ssd",
            Variant::PredAr => "prediction_ar.ssd",
            Variant::PredWiener => "prediction_wiener.ssd",
        }
    }
    /// Short name (file stem of the packed `.ssp`).
    pub fn key(self) -> &'static str {
        match self {
            Variant::Oracle => "oracle",
            Variant::NoiseFree => "noise_free",
            Variant::NoPredictionNoisy => "no_prediction_noisy",
            Variant::Noisy => "lstm_noisy",
            Variant::NoisyAr => "ar_noisy",
            Variant::NoisyWiener => "wiener_noisy",
            Variant::NoisyLstmStream => "lstm_stream_noisy",
            Variant::NoisyKalman => "kalman_noisy",
            Variant::NoiseFreeKalman => "kalman_noise_free",
            Variant::PredLstm => "pred_lstm",
            Variant::PredAr => "pred_ar",
            Variant::PredWiener => "pred_wiener",
        }
    }
    /// Does the system have a `predictor` instance?
    pub fn has_predictor(self) -> bool {
        !matches!(self, Variant::Oracle | Variant::NoPredictionNoisy)
    }
    /// Does the system have a `sensor` instance?
    pub fn has_sensor(self) -> bool {
        matches!(
            self,
            Variant::NoPredictionNoisy
                | Variant::Noisy
                | Variant::NoisyAr
                | Variant::NoisyWiener
                | Variant::NoisyLstmStream
                | Variant::NoisyKalman
        )
    }
    /// A prediction-only system (no cylinders, slings or wreck)?
    pub fn prediction_only(self) -> bool {
        matches!(
            self,
            Variant::PredLstm | Variant::PredAr | Variant::PredWiener
        )
    }
    /// The predictor's name, if the system has one.
    pub fn predictor(self) -> Option<&'static str> {
        match self {
            Variant::NoiseFree | Variant::Noisy | Variant::PredLstm => Some("LSTM"),
            Variant::NoisyAr | Variant::PredAr => Some("AR"),
            Variant::NoisyWiener | Variant::PredWiener => Some("Wiener"),
            Variant::NoisyLstmStream => Some("LSTM (streaming)"),
            Variant::NoisyKalman | Variant::NoiseFreeKalman => Some("Kalman"),
            Variant::Oracle | Variant::NoPredictionNoisy => None,
        }
    }
}

/// Compensation mode of every cylinder (`sahc_i.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Mode {
    /// 0: cylinders locked.
    None = 0,
    /// 1: passive only.
    Phc = 1,
    /// 2: semi-active.
    Sahc = 2,
}

/// Sea state of a case: a Fig. 4 preset (1..9, 5 = the test sea Hs 3 m / Tp 12 s) and a seed
/// (0 = the preset's own seed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sea {
    pub preset: u32,
    pub seed: i64,
}

impl Sea {
    /// The paper's test sea (preset 5), its default seed.
    pub const TEST: Sea = Sea { preset: 5, seed: 0 };
    /// (Hs [m], Tp [s]) of the preset.
    pub fn hs_tp(self) -> (f64, f64) {
        let tp = [8.0, 12.0, 16.0][((self.preset.max(1) - 1) / 3) as usize % 3];
        let hs = [1.0, 3.0, 5.0][((self.preset.max(1) - 1) % 3) as usize];
        (hs, tp)
    }
}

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
}

impl CaseSpec {
    fn new(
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
        }
    }
    fn set(mut self, k: &str, v: impl ToString) -> CaseSpec {
        self.sets.push((k.to_string(), v.to_string()));
        self
    }
    fn at(mut self, x: f64) -> CaseSpec {
        self.x = Some(x);
        self
    }
    /// Relative cost, in full-system simulated seconds (progress and scheduling): a
    /// prediction-only system steps two FMUs at 0.1 s instead of fourteen at 0.005 s.
    pub fn cost(&self) -> f64 {
        // measured: the windowed LSTM costs ≈ 2.3 ms per prediction (10 per simulated s)
        let f = match self.variant {
            Variant::PredAr | Variant::PredWiener => 0.02,
            Variant::PredLstm => 2.5,
            Variant::Noisy | Variant::NoiseFree => 3.5,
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
    /// Analysed length of the headline cases (Figs. 13, 15) [s] (the paper: 2000 s).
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
    /// whose windowed forward pass makes a case about 3.5 times as costly).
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

/// Default sensor noise of the sensor FMU (`noise_heave` [m], `noise_pitch` [rad]): 0.2 × the
/// test sea's heave / pitch STD (its modelDescription; the noise-scale cases multiply these).
pub const SENSOR_NOISE: (f64, f64) = (0.063, 0.00239);

/// Beyond the paper, second phase: the noise-scale cases, run with the Kalman estimator and the
/// predictor / horizon that gave the smallest wreck heave STD among the `estimator` cases of the
/// first phase ([`best_kalman`]).
pub fn beyond_cases(plan: &Plan, var: Variant, horizon_s: f64) -> Vec<CaseSpec> {
    let d = &plan.durations;
    plan.noise_scales
        .iter()
        .map(|&k| {
            let mut c = CaseSpec::new(
                format!("beyond_noise_{}", fmt_x(k)),
                "beyond",
                format!(
                    "Kalman + {} {horizon_s} s, noise × {k}",
                    var.predictor().unwrap_or("no predictor")
                ),
                var,
                Mode::Sahc,
                d,
                false,
            )
            .set("sensor.estimator", 1)
            .set("sensor.noise_heave", SENSOR_NOISE.0 * k)
            .set("sensor.noise_pitch", SENSOR_NOISE.1 * k)
            .at(k);
            if var.has_predictor() {
                c = estimator_chain(c).set("predictor.horizon", horizon_s);
            }
            c
        })
        .collect()
}

/// The best Kalman-estimator case (smallest wreck heave STD among the `estimator` group, with
/// or without a predictor): its variant and horizon (0 without a predictor).
pub fn best_kalman(results: &[crate::runner::CaseResult]) -> Option<(Variant, f64)> {
    results
        .iter()
        .filter(|r| r.spec.group == "estimator")
        .filter_map(|r| Some((r, r.metrics.as_ref()?.wreck_heave_std_m)))
        .filter(|(_, s)| s.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(r, _)| (r.spec.variant, r.spec.x.unwrap_or(0.0)))
}

/// Notch frequency of the loop-aware shaping [rad/s]: the wreck's sling-suspension resonance,
/// the peak of the wreck-heave residual spectrum with an MSE-optimal predictor in the loop.
pub const SHAPING_NOTCH_RAD_S: f64 = 1.29;
/// Quality factor of the shaping notch.
pub const SHAPING_NOTCH_Q: f64 = 3.0;
/// Wider notches tried beside it (Kalman predictor).
pub const SHAPING_NOTCH_Q_WIDE: f64 = 1.5;
pub const SHAPING_NOTCH_Q_WIDEST: f64 = 1.0;

/// The cases of the closed-loop predictor study (`loop_section`): without noise, the Kalman
/// predictor on clean input (group `own`); with the paper's noise + Eq. 21, the noise-aware
/// Kalman and Wiener predictors with the shaping notch (group `shaping`), at the loop horizons.
pub fn loop_cases(plan: &Plan) -> Vec<CaseSpec> {
    let d = &plan.durations;
    let mut v = Vec::new();
    for &h in &plan.own_horizons_s {
        v.push(
            CaseSpec::new(
                format!("own_kalman_{}", fmt_x(h)),
                "own",
                format!("SAHC + Kalman {h} s (no noise)"),
                Variant::NoiseFreeKalman,
                Mode::Sahc,
                d,
                false,
            )
            .set("predictor.horizon", h)
            .at(h),
        );
    }
    for (var, qs) in [
        (
            Variant::NoisyKalman,
            &[
                SHAPING_NOTCH_Q,
                SHAPING_NOTCH_Q_WIDE,
                SHAPING_NOTCH_Q_WIDEST,
            ][..],
        ),
        (Variant::NoisyWiener, &[SHAPING_NOTCH_Q][..]),
    ] {
        for &q in qs {
            for &h in &plan.shaping_horizons_s {
                let tag = if q == SHAPING_NOTCH_Q {
                    String::new()
                } else {
                    format!("q{}_", fmt_x(q).trim_start_matches('p'))
                };
                v.push(
                    CaseSpec::new(
                        format!("shaping_{}_{tag}{}", var.key(), fmt_x(h)),
                        "shaping",
                        format!(
                            "SAHC + {} {h} s + notch {SHAPING_NOTCH_RAD_S} rad/s Q {q} (noise, filter)",
                            var.predictor().unwrap_or("?")
                        ),
                        var,
                        Mode::Sahc,
                        d,
                        false,
                    )
                    .set("predictor.horizon", h)
                    .set("predictor.notch_omega", SHAPING_NOTCH_RAD_S)
                    .set("predictor.notch_q", q)
                    .at(h),
                );
            }
        }
    }
    v
}

/// A case whose predictor reads the sensor's Kalman estimator (`sensor.estimator` = 1): the
/// estimator's output is a motion estimate, neither noisy samples nor the Eq. 21 low-pass, so
/// the predictor's chain is declared clean (the contract has no term for an estimator's
/// residual error; what it leaves shows in the case's result).
fn estimator_chain(c: CaseSpec) -> CaseSpec {
    c.set("predictor.noise_heave", 0.0)
        .set("predictor.noise_pitch", 0.0)
        .set("predictor.input_filter", 0)
}

fn fmt_x(x: f64) -> String {
    let s = format!("{x:+.1}");
    s.replace('+', "p").replace('-', "m").replace('.', "_")
}

/// The case list of a plan.
pub fn cases(plan: &Plan) -> Vec<CaseSpec> {
    let d = &plan.durations;
    let mut v = Vec::new();
    // Fig. 13 (and the reference of every reduction): no noise
    v.push(CaseSpec::new(
        "fig13_none",
        "fig13",
        "no compensation",
        Variant::Oracle,
        Mode::None,
        d,
        true,
    ));
    v.push(CaseSpec::new(
        "fig13_phc",
        "fig13",
        "PHC",
        Variant::Oracle,
        Mode::Phc,
        d,
        true,
    ));
    v.push(
        CaseSpec::new(
            "fig13_sahc",
            "fig13",
            "SAHC, no prediction",
            Variant::Oracle,
            Mode::Sahc,
            d,
            true,
        )
        .set("barge.lead", 0.0),
    );
    for h in [0.6, 1.0] {
        v.push(
            CaseSpec::new(
                format!("fig13_lstm_{}", fmt_x(h)),
                "fig13",
                format!("SAHC + LSTM {h} s"),
                Variant::NoiseFree,
                Mode::Sahc,
                d,
                true,
            )
            .set("predictor.horizon", h)
            .at(h),
        );
    }
    // Fig. 15: noise + Eq. 21 filter
    v.push(CaseSpec::new(
        "fig15_sahc",
        "fig15",
        "SAHC, no prediction (noise, filter)",
        Variant::NoPredictionNoisy,
        Mode::Sahc,
        d,
        true,
    ));
    for h in [1.0, 3.0, 4.0] {
        v.push(
            CaseSpec::new(
                format!("fig15_lstm_{}", fmt_x(h)),
                "fig15",
                format!("SAHC + LSTM {h} s (noise, filter)"),
                Variant::Noisy,
                Mode::Sahc,
                d,
                true,
            )
            .set("predictor.horizon", h)
            .at(h),
        );
    }
    // swap: the same noisy 3 s case with the AR / Wiener predictor, by the system file alone
    for (var, name) in [
        (Variant::NoisyAr, "AR"),
        (Variant::NoisyWiener, "Wiener"),
        (Variant::NoisyLstmStream, "streaming LSTM"),
        (Variant::NoisyKalman, "Kalman"),
    ] {
        v.push(
            CaseSpec::new(
                format!("swap_{}_{}", var.key(), fmt_x(3.0)),
                "swap",
                format!("SAHC + {name} 3 s (noise, filter)"),
                var,
                Mode::Sahc,
                d,
                true,
            )
            .set("predictor.horizon", 3.0)
            .at(3.0),
        );
    }
    // Fig. 12: oracle lead sweep
    for &lead in &plan.leads_s {
        v.push(
            CaseSpec::new(
                format!("fig12_lead_{}", fmt_x(lead)),
                "fig12",
                format!("oracle lead {lead:+.1} s"),
                Variant::Oracle,
                Mode::Sahc,
                d,
                false,
            )
            .set("barge.lead", lead)
            .at(lead),
        );
    }
    // Fig. 15 prediction-time sweep, every predictor; and the estimators
    for var in [
        Variant::Noisy,
        Variant::NoisyAr,
        Variant::NoisyWiener,
        Variant::NoisyKalman,
    ] {
        // The noise-aware predictors undo the Eq. 21 lag themselves: they predict the true
        // motion, so their loop optimum lies near the oracle's best lead.
        let hs = match var {
            Variant::Noisy => &plan.horizons_s,
            Variant::NoisyWiener | Variant::NoisyKalman => &plan.kalman_horizons_s,
            _ => &plan.swap_horizons_s,
        };
        for &h in hs {
            v.push(
                CaseSpec::new(
                    format!("sweep_{}_{}", var.key(), fmt_x(h)),
                    "horizon_sweep",
                    format!("{} {h} s", var.key()),
                    var,
                    Mode::Sahc,
                    d,
                    false,
                )
                .set("predictor.horizon", h)
                .at(h),
            );
        }
    }
    for &e in plan.estimators.iter().skip(1) {
        v.push(
            CaseSpec::new(
                format!("estimator{e}_sahc"),
                "estimator",
                format!("SAHC, no prediction, estimator {e}"),
                Variant::NoPredictionNoisy,
                Mode::Sahc,
                d,
                false,
            )
            .set("sensor.estimator", e),
        );
        for var in [Variant::Noisy, Variant::NoisyAr, Variant::NoisyWiener] {
            let hs = if var == Variant::Noisy {
                &plan.lstm_kalman_horizons_s
            } else {
                &plan.kalman_horizons_s
            };
            for &h in hs {
                v.push(
                    estimator_chain(CaseSpec::new(
                        format!("estimator{e}_{}_{}", var.key(), fmt_x(h)),
                        "estimator",
                        format!("{} {h} s, estimator {e}", var.key()),
                        var,
                        Mode::Sahc,
                        d,
                        false,
                    ))
                    .set("sensor.estimator", e)
                    .set("predictor.horizon", h)
                    .at(h),
                );
            }
        }
    }
    // Loop-aware shaping and the project's own predictor in the loop (`loop_section`)
    v.extend(loop_cases(plan));
    // Figs. 9 and 11: prediction only, clean input, the sweep length (series kept for Fig. 11)
    for var in [Variant::PredLstm, Variant::PredAr, Variant::PredWiener] {
        let hs = if var == Variant::PredLstm {
            &plan.lstm_prediction_horizons_s
        } else {
            &plan.prediction_horizons_s
        };
        for &h in hs {
            v.push(
                CaseSpec::new(
                    format!("fig9_{}_{}", var.key(), fmt_x(h)),
                    "fig9",
                    format!(
                        "{} {h} s ahead (clean input)",
                        var.predictor().unwrap_or("?")
                    ),
                    var,
                    Mode::Sahc,
                    d,
                    true,
                )
                .set("predictor.horizon", h)
                .at(h),
            );
        }
    }
    for &w in &plan.wiener_windows_s {
        for &h in &plan.prediction_horizons_s {
            v.push(
                CaseSpec::new(
                    format!("fig9w_{}_{}", fmt_x(w), fmt_x(h)),
                    "fig9_window",
                    format!("Wiener, window {w} s, {h} s ahead"),
                    Variant::PredWiener,
                    Mode::Sahc,
                    d,
                    false,
                )
                .set("predictor.window", w)
                .set("predictor.horizon", h)
                .at(h),
            );
        }
    }
    // all nine sea states × seeds: none, SAHC without prediction (oracle lead 0), noisy LSTM 3 s
    for &seed in &plan.seas_seeds {
        for preset in 1..=9u32 {
            let sea = Sea { preset, seed };
            let (hs, tp) = sea.hs_tp();
            let tag = format!("hs{hs:.0}_tp{tp:.0}_seed{seed}");
            for (var, mode, what) in [
                (Variant::Oracle, Mode::None, "none"),
                (Variant::Oracle, Mode::Sahc, "sahc"),
                (Variant::Noisy, Mode::Sahc, "lstm3"),
            ] {
                let mut c = CaseSpec::new(
                    format!("seas_{tag}_{what}"),
                    "seas",
                    format!("Hs {hs} Tp {tp} seed {seed} {what}"),
                    var,
                    mode,
                    d,
                    false,
                );
                c.sea = sea;
                if var == Variant::Noisy {
                    c = c.set("predictor.horizon", 3.0);
                } else if mode == Mode::Sahc {
                    c = c.set("barge.lead", 0.0);
                }
                v.push(c);
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_file_safe() {
        let mut p = Plan::default_with(Durations {
            headline_s: 2000.0,
            sweep_s: 300.0,
            warmup_s: 50.0,
        });
        p.seas_seeds = vec![1, 2];
        let c = cases(&p);
        for (i, a) in c.iter().enumerate() {
            assert!(
                a.name
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '_'),
                "{}",
                a.name
            );
            assert!(c[..i].iter().all(|b| b.name != a.name), "{} twice", a.name);
        }
        assert_eq!(c.iter().filter(|x| x.group == "fig12").count(), 41);
        assert_eq!(c.iter().filter(|x| x.group == "seas").count(), 54);
    }

    #[test]
    fn sea_presets_follow_fig4() {
        assert_eq!(Sea::TEST.hs_tp(), (3.0, 12.0));
        assert_eq!(Sea { preset: 1, seed: 0 }.hs_tp(), (1.0, 8.0));
        assert_eq!(Sea { preset: 9, seed: 0 }.hs_tp(), (5.0, 16.0));
    }

    #[test]
    fn lead_names() {
        assert_eq!(fmt_x(-0.6), "m0_6");
        assert_eq!(fmt_x(2.0), "p2_0");
    }
}
