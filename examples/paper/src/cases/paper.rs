//! The cases of the paper's experiments, group by group, in the order of the case list:
//! Figs. 13 and 15 and the predictor swap (headline length), Fig. 12, the prediction-time
//! sweeps, the estimators, Figs. 9 and 11 (prediction only) and the sea states.

use super::spec::{estimator_chain, fmt_x, true_motion_target, CaseSpec, Plan};
use super::variant::{Mode, Sea, Variant};

/// Fig. 13 (Sect. 4.2), no noise: none (the reference of every reduction), PHC, SAHC without
/// prediction (oracle, lead 0) and with the LSTM at 0.6 s and 1 s.
pub(super) fn fig13(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// Fig. 15 (Sect. 4.3), noise + Eq. 21 filter: SAHC without prediction, the LSTM at 1, 3 and 4
/// s.
pub(super) fn fig15(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// The predictor swap: the noisy 3 s case with the AR, Wiener, streaming LSTM and Kalman
/// predictors, by the system file alone.
pub(super) fn swap(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// Fig. 12 (Sect. 4.1): the oracle lead sweep.
pub(super) fn fig12(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// The prediction-time sweep with noise and the Eq. 21 filter, every predictor.
pub(super) fn horizon_sweeps(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
    // Fig. 15 prediction-time sweep, every predictor; and the estimators
    for var in [
        Variant::Noisy,
        Variant::NoisyAr,
        Variant::NoisyWiener,
        Variant::NoisyKalman,
    ] {
        // The LSTM predicts the filtered signal, as the paper's network did (the system's
        // `target` = 1), so its horizon includes the filter's lag. The noise-aware predictors
        // are run predicting the true motion: they undo the Eq. 21 lag themselves, so their
        // loop optimum lies near the oracle's best lead.
        let (hs, true_motion) = match var {
            Variant::Noisy => (&plan.horizons_s, false),
            Variant::NoisyWiener | Variant::NoisyKalman => (&plan.kalman_horizons_s, true),
            _ => (&plan.swap_horizons_s, false),
        };
        for &h in hs {
            let c = CaseSpec::new(
                format!("sweep_{}_{}", var.key(), fmt_x(h)),
                "horizon_sweep",
                format!("{} {h} s", var.key()),
                var,
                Mode::Sahc,
                d,
                false,
            )
            .set("predictor.horizon", h)
            .at(h);
            v.push(if true_motion {
                true_motion_target(c)
            } else {
                c
            });
        }
    }
}

/// The sensor's other estimators (the Kalman estimator), without prediction and with each
/// predictor.
pub(super) fn estimators(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// Figs. 9 and 11: prediction only, clean input, the sweep length (series kept for Fig. 11);
/// the Wiener window sweep.
pub(super) fn predictions(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}

/// All nine sea states × seeds: none, SAHC without prediction (oracle lead 0), noisy LSTM 3 s.
pub(super) fn seas(plan: &Plan, v: &mut Vec<CaseSpec>) {
    let d = &plan.durations;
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
}
