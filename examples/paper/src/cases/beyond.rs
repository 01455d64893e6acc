//! The cases beyond the paper: the second phase (`beyond_*`: the best Kalman configuration of
//! the first phase with the sensor noise scaled) and the closed-loop predictor study
//! (`own_*`: the Kalman predictor without noise; `shaping_*`: the noise-aware predictors with a
//! notch at the wreck's sling-suspension resonance), reported by `loop_section`.

use super::spec::{estimator_chain, fmt_x, true_motion_target, CaseSpec, Plan};
use super::variant::{Mode, Variant};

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
                v.push(true_motion_target(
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
                ));
            }
        }
    }
    v
}
