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
}

impl Variant {
    /// All variants, in a fixed order.
    pub const ALL: [Variant; 6] = [
        Variant::Oracle,
        Variant::NoiseFree,
        Variant::NoPredictionNoisy,
        Variant::Noisy,
        Variant::NoisyAr,
        Variant::NoisyWiener,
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
        }
    }
    /// Does the system have a `predictor` instance?
    pub fn has_predictor(self) -> bool {
        matches!(
            self,
            Variant::NoiseFree | Variant::Noisy | Variant::NoisyAr | Variant::NoisyWiener
        )
    }
    /// Does the system have a `sensor` instance?
    pub fn has_sensor(self) -> bool {
        matches!(
            self,
            Variant::NoPredictionNoisy | Variant::Noisy | Variant::NoisyAr | Variant::NoisyWiener
        )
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
    /// Prediction horizons with the Kalman estimator (little delay to undo) [s].
    pub kalman_horizons_s: Vec<f64>,
    /// Sensor `estimator` values to compare (the first is the paper's Eq. 21 filter).
    pub estimators: Vec<i32>,
    /// All nine sea states × these seeds (empty = the test sea only).
    pub seas_seeds: Vec<i64>,
}

impl Plan {
    /// The default plan: leads −2 … 2 s by 0.1 s, horizons 0.5 … 5 s by 0.5 s.
    pub fn default_with(durations: Durations) -> Plan {
        Plan {
            durations,
            leads_s: (-20..=20).map(|i| i as f64 / 10.0).collect(),
            horizons_s: (1..=10).map(|i| i as f64 / 2.0).collect(),
            swap_horizons_s: vec![1.0, 2.0, 3.0, 4.0, 5.0],
            kalman_horizons_s: vec![0.3, 0.6, 0.9, 1.2, 1.5, 2.0],
            estimators: vec![0, 1],
            seas_seeds: Vec::new(),
        }
    }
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
    // Fig. 11: rolling predictions of the LSTM at 0.5, 2 and 5 s (no noise; sweep length)
    for h in [0.5, 2.0, 5.0] {
        v.push(
            CaseSpec::new(
                format!("fig11_lstm_{}", fmt_x(h)),
                "fig11",
                format!("LSTM {h} s ahead (clean input)"),
                Variant::NoiseFree,
                Mode::Sahc,
                d,
                false,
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
    for (var, name) in [(Variant::NoisyAr, "AR"), (Variant::NoisyWiener, "Wiener")] {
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
    for var in [Variant::Noisy, Variant::NoisyAr, Variant::NoisyWiener] {
        let hs = if var == Variant::Noisy {
            &plan.horizons_s
        } else {
            &plan.swap_horizons_s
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
        for &h in &plan.horizons_s {
            v.push(
                CaseSpec::new(
                    format!("estimator{e}_lstm_{}", fmt_x(h)),
                    "estimator",
                    format!("LSTM {h} s, estimator {e}"),
                    Variant::Noisy,
                    Mode::Sahc,
                    d,
                    false,
                )
                .set("sensor.estimator", e)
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
            sweep_s: 600.0,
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
