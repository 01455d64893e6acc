//! The closed-loop predictor study in `report.md`: every predictor × input chain at its best
//! horizon, with what limits each; the project's own predictor without noise against the
//! oracle's best lead; the loop-aware shaping (a notch at the wreck's sling-suspension
//! resonance) and the wreck-heave spectrum of the best configuration beside the oracle's
//! ([`crate::spectrum`]: Welch on `wreck.heave` after the warm-up, band RMS), in
//! `loop_spectrum.csv`.

pub use crate::spectrum::{band_rms, welch, BANDS};

use crate::cases::{CaseSpec, Variant, SENSOR_NOISE, SHAPING_NOTCH_Q, SHAPING_NOTCH_RAD_S};
use crate::loop_ceiling::{CeilingChain, LoopCeiling};
use crate::metrics::reduction_pct;
use crate::runner::CaseResult;
use crate::spectrum::OMEGA_MAX;
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;

fn wreck_heave(r: &CaseResult) -> Option<Vec<f64>> {
    let i0 = r.series_t.iter().position(|&t| t >= r.spec.warmup_s)?;
    Some(r.series.get("wreck.heave")?.get(i0..)?.to_vec())
}

/// The wreck heave STD of `r` [m] (infinite if it did not run).
fn heave_std(r: &CaseResult) -> f64 {
    r.metrics
        .as_ref()
        .map(|m| m.wreck_heave_std_m)
        .unwrap_or(f64::INFINITY)
}

/// The case of `group` (and `variant`, and `pred`) with the smallest wreck heave STD.
fn best<'a>(
    results: &'a [CaseResult],
    group: &str,
    variant: Option<Variant>,
    pred: fn(&CaseSpec) -> bool,
) -> Option<&'a CaseResult> {
    results
        .iter()
        .filter(|r| r.spec.group == group && variant.is_none_or(|v| r.spec.variant == v))
        .filter(|r| pred(&r.spec))
        .filter(|r| {
            r.metrics
                .as_ref()
                .is_some_and(|m| m.wreck_heave_std_m.is_finite())
        })
        .min_by(|a, b| heave_std(a).total_cmp(&heave_std(b)))
}

/// The first error of the cases of `group` / `variant`, if none ran.
fn refusal(results: &[CaseResult], group: &str, variant: Option<Variant>) -> Option<String> {
    results
        .iter()
        .filter(|r| r.spec.group == group && variant.is_none_or(|v| r.spec.variant == v))
        .find_map(|r| r.error.clone())
}

fn estimator(s: &CaseSpec) -> bool {
    s.sets
        .iter()
        .any(|(k, v)| k == "sensor.estimator" && v == "1")
}

/// A row of the chain table.
struct Chain {
    /// The predictor, as the table names it.
    predictor: &'static str,
    /// The input chain, as the table names it.
    input: &'static str,
    /// The case group and system variant the row's cases come from, and a filter on them.
    group: &'static str,
    variant: Option<Variant>,
    cases: fn(&CaseSpec) -> bool,
    /// What limits it.
    limit: &'static str,
    /// The chain of its ceiling: none where the row predicts no true motion from a declared
    /// chain (the oracle, the filtered target, the estimator's output), and for the notch rows,
    /// whose phase lag makes the horizon no longer the lead the loop sees.
    ceiling: Option<CeilingChain>,
}

/// The rows of the chain table.
const CHAINS: [Chain; 13] = [
    Chain {
        predictor: "oracle (true motion, shifted)",
        input: "clean",
        group: "fig12",
        variant: None,
        cases: |_| true,
        limit: "the loop itself: hydraulics and sling dynamics",
        ceiling: None,
    },
    Chain {
        predictor: "windowed LSTM",
        input: "clean",
        group: "fig13",
        variant: Some(Variant::NoiseFree),
        cases: |_| true,
        limit: "its accuracy (nRMSE ≫ the ceiling's at 0.6 s)",
        ceiling: Some(CeilingChain::Clean),
    },
    Chain {
        predictor: "Kalman",
        input: "clean",
        group: "own",
        variant: Some(Variant::NoiseFreeKalman),
        cases: |_| true,
        limit: "model error only (nRMSE ≈ 0.003 at 0.6 s)",
        ceiling: Some(CeilingChain::Clean),
    },
    Chain {
        predictor: "windowed LSTM, filtered target (the paper's)",
        input: "noise + Eq. 21",
        group: "horizon_sweep",
        variant: Some(Variant::Noisy),
        cases: |_| true,
        limit:
            "it predicts the filtered signal: the filter's amplitude loss stays in the reference",
        ceiling: None,
    },
    Chain {
        predictor: "AR",
        input: "noise + Eq. 21",
        group: "horizon_sweep",
        variant: Some(Variant::NoisyAr),
        cases: |_| true,
        limit: "fitted on clean motion: refuses a noisy chain",
        ceiling: Some(CeilingChain::NoisyEq21),
    },
    Chain {
        predictor: "Wiener (noise-aware)",
        input: "noise + Eq. 21",
        group: "horizon_sweep",
        variant: Some(Variant::NoisyWiener),
        cases: |_| true,
        limit: "noise amplified by the loop near the sling resonance",
        ceiling: Some(CeilingChain::NoisyEq21),
    },
    Chain {
        predictor: "Kalman",
        input: "noise + Eq. 21",
        group: "horizon_sweep",
        variant: Some(Variant::NoisyKalman),
        cases: |_| true,
        limit: "noise amplified by the loop near the sling resonance",
        ceiling: Some(CeilingChain::NoisyEq21),
    },
    Chain {
        predictor: "Wiener (noise-aware) + notch",
        input: "noise + Eq. 21",
        group: "shaping",
        variant: Some(Variant::NoisyWiener),
        cases: |_| true,
        limit: "residual prediction error in the wave band; notch phase lag",
        ceiling: None,
    },
    Chain {
        predictor: "Kalman + notch",
        input: "noise + Eq. 21",
        group: "shaping",
        variant: Some(Variant::NoisyKalman),
        cases: |_| true,
        limit: "residual prediction error in the wave band; notch phase lag",
        ceiling: None,
    },
    Chain {
        predictor: "streaming LSTM, filtered target",
        input: "noise + Eq. 21",
        group: "swap",
        variant: Some(Variant::NoisyLstmStream),
        cases: |_| true,
        limit: "one horizon (3 s) run; as the windowed LSTM",
        ceiling: None,
    },
    Chain {
        predictor: "windowed LSTM",
        input: "Kalman estimator",
        group: "estimator",
        variant: Some(Variant::Noisy),
        cases: estimator,
        limit: "clean weights on the estimator's residual",
        ceiling: None,
    },
    Chain {
        predictor: "AR",
        input: "Kalman estimator",
        group: "estimator",
        variant: Some(Variant::NoisyAr),
        cases: estimator,
        limit: "the estimator's residual noise, iterated",
        ceiling: None,
    },
    Chain {
        predictor: "Wiener",
        input: "Kalman estimator",
        group: "estimator",
        variant: Some(Variant::NoisyWiener),
        cases: estimator,
        limit: "the estimator's residual noise (declared clean)",
        ceiling: None,
    },
];

/// The reduction of the wreck heave STD against no compensation (`fig13_none`) [%].
struct Reduction(Option<f64>);

impl Reduction {
    fn of(&self, r: &CaseResult) -> Option<f64> {
        self.of_std(r.metrics.as_ref()?.wreck_heave_std_m)
    }
    fn of_std(&self, std_m: f64) -> Option<f64> {
        Some(reduction_pct(std_m, self.0?))
    }
}

/// Natural frequency of the sensor's Eq. 21 low-pass [rad/s] (its modelDescription default).
const EQ21_OMEGA_N: f64 = 0.8;

/// The oracle's wreck heave STD at lead `h` [m] (Fig. 12's sweep, lead within 0.05 s of h).
fn oracle_at(results: &[CaseResult], h: f64) -> Option<f64> {
    results
        .iter()
        .filter(|r| r.spec.group == "fig12")
        .find(|r| r.spec.x.is_some_and(|x| (x - h).abs() < 0.05))
        .and_then(|r| r.metrics.as_ref())
        .map(|m| m.wreck_heave_std_m)
}

/// Append the section to `md`, write `loop_spectrum.csv` to `out`.
pub fn write(md: &mut String, out: &Path, results: &[CaseResult]) -> Result<()> {
    let none = results
        .iter()
        .find(|r| r.spec.name == "fig13_none")
        .and_then(|r| r.metrics.as_ref())
        .map(|m| m.wreck_heave_std_m);
    let red = Reduction(none);
    chain_table(md, results, &red);
    // The project's own predictor against the oracle, without noise.
    let oracle = best(results, "fig12", None, |_| true);
    let own = best(results, "own", Some(Variant::NoiseFreeKalman), |_| true);
    if let (Some(o), Some(k)) = (oracle, own) {
        if let (Some(ro), Some(rk)) = (red.of(o), red.of(k)) {
            let _ = writeln!(
                md,
                "\nWithout noise, the Kalman predictor's best ({:.1} s) gives {rk:+.1} %, the oracle's best lead ({:.1} s) {ro:+.1} %: {:.1} points apart (target: within 3).",
                k.spec.x.unwrap_or(0.0),
                o.spec.x.unwrap_or(0.0),
                (rk - ro).abs()
            );
        }
    }
    // Spectrum of the best noisy configuration beside the oracle's.
    let shaped = best_noisy(results);
    let unshaped = best(results, "horizon_sweep", Some(Variant::NoisyKalman), |_| {
        true
    });
    let mut spectra: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (label, r) in [
        ("oracle best lead", oracle),
        ("best with noise", shaped),
        ("Kalman, no notch", unshaped),
    ] {
        if let Some((r, x)) = r.and_then(|r| Some((r, wreck_heave(r)?))) {
            spectra.push((format!("{label}: {}", r.spec.label), welch(&x, 0.1)));
        }
    }
    if let Some(b) = shaped {
        let _ = writeln!(
            md,
            "\nBest with noise: **{}**, wreck heave STD {:.4} m, {} against no compensation (target ≤ −78 %).",
            b.spec.label,
            b.metrics.as_ref().map(|m| m.wreck_heave_std_m).unwrap_or(f64::NAN),
            red.of(b).map(|x| format!("{x:+.1} %")).unwrap_or_default()
        );
    }
    if spectra.is_empty() {
        return Ok(());
    }
    band_table(md, &spectra);
    write_spectra(out, &spectra)
}

/// The table of every predictor × input chain at its best horizon.
fn chain_table(md: &mut String, results: &[CaseResult], red: &Reduction) {
    let _ = writeln!(
        md,
        "\n## Predictors in the loop: every predictor × input chain\n"
    );
    let _ = writeln!(
        md,
        "Each row: the horizon with the smallest wreck heave STD among the row's cases, and its reduction against no compensation. Chains: *clean* = the barge motion itself; *noise + Eq. 21* = the paper's sensor (white noise 0.2 × STD per 0.1 s sample, Eq. 21 low-pass), declared to the predictor through its contract parameters (`examples/salvage/sensor_noise.ssv`); *Kalman estimator* = the sensor's wave-model observer, declared clean. The LSTM rows run the systems' declared target, the filtered signal (`target` = 1, the paper's); the Wiener and Kalman rows predict the true motion (`target` = 0). *Notch* = the loop-aware shaping, a causal notch at {SHAPING_NOTCH_RAD_S} rad/s, Q {SHAPING_NOTCH_Q} (`notch_omega`, `notch_q` of the Wiener and Kalman predictors; `fmus/PREDICTORS.md`).\n"
    );
    let _ = writeln!(md, "*Ceiling's error alone*: the reduction if the prediction error were the noise-aware ceiling's at the row's horizon and chain (nRMSE ε, `predictor_wiener`'s 30 s optimum for the test sea) and passed the loop unamplified, √(σ_oracle(h)² + (ε σ_barge)²) with σ_oracle(h) the oracle at lead h from Fig. 12 (`loop_ceiling`); the measured reduction falls short of it by what the loop adds to the error. Not given for the notch rows (the notch's phase lag makes the horizon differ from the lead the loop sees) nor where the row predicts no true motion from a declared chain.\n");
    let _ = writeln!(md, "| predictor | input chain | best horizon / lead (s) | wreck heave STD (m) | reduction | ceiling's error alone | what limits it |\n|---|---|---|---|---|---|---|");
    let ceiling = LoopCeiling::new([SENSOR_NOISE.0, SENSOR_NOISE.1], EQ21_OMEGA_N);
    for row in &CHAINS {
        let Chain {
            predictor: p,
            input: chain,
            group,
            variant: var,
            cases: pred,
            limit,
            ceiling: ceiling_chain,
        } = *row;
        let Some(r) = best(results, group, var, pred) else {
            let why = refusal(results, group, var)
                .map(|e| {
                    let e = e.replace('|', "/").replace('\n', " ");
                    format!("not run: {}", e.chars().take(160).collect::<String>())
                })
                .unwrap_or_else(|| "no case in this run".into());
            let _ = writeln!(md, "| {p} | {chain} | | | | | {why} |");
            continue;
        };
        let m = r
            .metrics
            .as_ref()
            .map(|m| m.wreck_heave_std_m)
            .unwrap_or(f64::NAN);
        let alone = ceiling_chain
            .zip(ceiling.as_ref())
            .zip(r.spec.x)
            .and_then(|((c, lc), h)| {
                let o = oracle_at(results, h)?;
                red.of_std(lc.wreck_heave_std_m(c, h, o)?)
            })
            .map(|x| format!("{x:+.1} %"))
            .unwrap_or_else(|| "–".into());
        let _ = writeln!(
            md,
            "| {p} | {chain} | {} | {m:.4} | {} | {alone} | {limit} |",
            r.spec.x.map(|x| format!("{x:.1}")).unwrap_or_default(),
            red.of(r).map(|x| format!("{x:+.1} %")).unwrap_or_default()
        );
    }
}

/// The best noise-aware configuration (Kalman or Wiener predictor, with or without the notch).
fn best_noisy(results: &[CaseResult]) -> Option<&CaseResult> {
    ["shaping", "horizon_sweep"]
        .iter()
        .filter_map(|g| {
            [Variant::NoisyKalman, Variant::NoisyWiener]
                .iter()
                .filter_map(|v| best(results, g, Some(*v), |_| true))
                .min_by(|a, b| heave_std(a).total_cmp(&heave_std(b)))
        })
        .min_by(|a, b| heave_std(a).total_cmp(&heave_std(b)))
}

/// The wreck heave RMS per band of each spectrum.
fn band_table(md: &mut String, spectra: &[(String, Vec<(f64, f64)>)]) {
    let _ = writeln!(
        md,
        "\nWreck heave, RMS per band (m), from its spectrum (`loop_spectrum.csv`):\n"
    );
    let _ = writeln!(
        md,
        "| case | {} | total 0–2 rad/s |\n|---|{}---|",
        BANDS
            .iter()
            .map(|(a, b, n)| format!("{a}–{b} rad/s ({n})"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(BANDS.len())
    );
    for (label, psd) in spectra {
        let _ = writeln!(
            md,
            "| {label} | {} | {:.4} |",
            BANDS
                .iter()
                .map(|(a, b, _)| format!("{:.4}", band_rms(psd, *a, *b)))
                .collect::<Vec<_>>()
                .join(" | "),
            band_rms(psd, 0.0, OMEGA_MAX + 1.0)
        );
    }
}

/// `loop_spectrum.csv` (written atomically): ω and each spectrum's PSD.
fn write_spectra(out: &Path, spectra: &[(String, Vec<(f64, f64)>)]) -> Result<()> {
    let mut csv = String::from("omega_rad_s");
    for (label, _) in spectra {
        let _ = write!(csv, ",\"{}\"", label.replace('"', "'"));
    }
    csv.push('\n');
    let n = spectra.iter().map(|s| s.1.len()).min().unwrap_or(0);
    for i in 0..n {
        let _ = write!(csv, "{:.5}", spectra[0].1[i].0);
        for (_, psd) in spectra {
            let _ = write!(csv, ",{:.6e}", psd[i].1);
        }
        csv.push('\n');
    }
    let tmp = out.join("loop_spectrum.csv.tmp");
    std::fs::write(&tmp, csv)?;
    std::fs::rename(&tmp, out.join("loop_spectrum.csv"))?;
    Ok(())
}
