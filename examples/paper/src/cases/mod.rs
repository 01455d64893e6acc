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
//! - `fig9`, `fig9_window`: prediction only (Figs. 9 and 11); `own`, `shaping`: the
//!   closed-loop predictor study.
//!
//! [`variant`]: the system variants, modes and seas; [`spec`]: one case, the durations and the
//! plan; `paper` and `beyond`: the groups of cases of the paper's experiments and beyond them.
mod beyond;
mod paper;
pub mod spec;
pub mod variant;

pub use beyond::{
    best_kalman, beyond_cases, loop_cases, SENSOR_NOISE, SHAPING_NOTCH_Q, SHAPING_NOTCH_Q_WIDE,
    SHAPING_NOTCH_Q_WIDEST, SHAPING_NOTCH_RAD_S,
};
pub use spec::{CaseSpec, Durations, Plan};
pub use variant::{Mode, Sea, Variant};

/// The case list of a plan (the second phase, [`beyond_cases`], comes after its results).
pub fn cases(plan: &Plan) -> Vec<CaseSpec> {
    let mut v = Vec::new();
    paper::fig13(plan, &mut v);
    paper::fig15(plan, &mut v);
    paper::swap(plan, &mut v);
    paper::fig12(plan, &mut v);
    paper::horizon_sweeps(plan, &mut v);
    paper::estimators(plan, &mut v);
    // Loop-aware shaping and the project's own predictor in the loop (`loop_section`)
    v.extend(loop_cases(plan));
    paper::predictions(plan, &mut v);
    paper::seas(plan, &mut v);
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
}
