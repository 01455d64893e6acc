//! Short simulations (300 s: 50 s warm-up + 250 s analysed) of the salvage system through the
//! master, checking the paper's qualitative results: PHC changes the wreck heave STD
//! by < 15 %, SAHC without prediction (no noise) cuts it by > 40 %, the best oracle lead lies in
//! 0.3–1.0 s, with noise + Eq. 21 filter the LSTM at 3 s beats no prediction. Needs the packaged FMUs
//! (`cargo xtask package` → `target/fmu/`, or `$CARGO_TARGET_DIR/fmu`; `scripts/test.sh` does it).

use paper::cases::{cases, Durations, Plan};
use paper::observer::CaseMetrics;
use paper::runner::{run_specs, CaseResult};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

const LEADS: [f64; 5] = [0.0, 0.3, 0.6, 0.9, 1.2];

/// The FMUs every salvage variant needs (the predictors are checked per case).
const CORE_FMUS: [&str; 5] = [
    "barge_motion",
    "sahc_cylinder",
    "sling_set",
    "wreck_dynamics",
    "sensor_filter",
];

/// `$CARGO_TARGET_DIR/fmu`, else `<workspace>/target/fmu`; panics with what to run if the
/// packaged FMUs are not there.
fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../target")));
    let dir = target.join("fmu");
    let missing: Vec<&str> = CORE_FMUS
        .iter()
        .copied()
        .filter(|id| !dir.join(format!("{id}.fmu")).is_file())
        .collect();
    assert!(
        missing.is_empty(),
        "packaged FMUs missing in {}: {} — run `cargo xtask package` first (with the same \
         CARGO_TARGET_DIR), as scripts/test.sh does",
        dir.display(),
        missing.join(", ")
    );
    dir
}

fn results() -> &'static BTreeMap<String, CaseResult> {
    static R: OnceLock<BTreeMap<String, CaseResult>> = OnceLock::new();
    R.get_or_init(|| {
        let mut plan = Plan::default_with(Durations {
            headline_s: 250.0,
            sweep_s: 250.0,
            warmup_s: 50.0,
        });
        plan.leads_s = LEADS.to_vec();
        let wanted = [
            "fig13_none",
            "fig13_phc",
            "fig13_sahc",
            "fig15_sahc",
            "fig15_lstm_p3_0",
            "estimator1_sahc",
        ];
        let list: Vec<_> = cases(&plan)
            .into_iter()
            .filter(|c| wanted.contains(&c.name.as_str()) || c.group == "fig12")
            .collect();
        let out = std::env::temp_dir().join(format!("paper-short-runs-{}", std::process::id()));
        let salvage = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../salvage"));
        let (_, r) = run_specs(&list, &salvage, &fmu_dir(), &out, 2, true)
            .expect("preparing the salvage systems");
        let _ = std::fs::remove_dir_all(&out);
        r.into_iter().map(|c| (c.spec.name.clone(), c)).collect()
    })
}

fn m(name: &str) -> &'static CaseMetrics {
    let r = results()
        .get(name)
        .unwrap_or_else(|| panic!("case {name} not run"));
    r.metrics
        .as_ref()
        .unwrap_or_else(|| panic!("case {name} failed: {}", r.error.as_deref().unwrap_or("?")))
}

#[test]
fn phc_changes_wreck_heave_by_less_than_15_percent() {
    let (phc, none) = (
        m("fig13_phc").wreck_heave_std_m,
        m("fig13_none").wreck_heave_std_m,
    );
    let change = (phc / none - 1.0).abs();
    assert!(
        change < 0.15,
        "PHC {phc:.4} m vs none {none:.4} m: {:.1} %",
        100.0 * change
    );
}

#[test]
fn sahc_without_prediction_reduces_wreck_heave_by_more_than_40_percent() {
    let (s, none) = (
        m("fig13_sahc").wreck_heave_std_m,
        m("fig13_none").wreck_heave_std_m,
    );
    assert!(s < 0.6 * none, "SAHC {s:.4} m vs none {none:.4} m");
}

#[test]
fn best_oracle_lead_lies_between_0_3_and_1_0_s() {
    let mut best = (f64::NAN, f64::INFINITY);
    for r in results().values().filter(|r| r.spec.group == "fig12") {
        let s = m(&r.spec.name).wreck_heave_std_m;
        if s < best.1 {
            best = (r.spec.x.unwrap_or(f64::NAN), s);
        }
    }
    assert!(
        (0.3..=1.0).contains(&best.0),
        "best lead {} s (heave STD {:.4} m)",
        best.0,
        best.1
    );
}

/// The LSTM weights (`fmus/predictor_lstm/resources/lstm.safetensors`) are trained separately;
/// until they are committed the packaged LSTM FMU fails at instantiation, and only this test
/// is skipped (with a message), never the others.
fn lstm_weights_missing(name: &str) -> bool {
    let r = results().get(name);
    let e = r.and_then(|r| r.error.as_deref()).unwrap_or("");
    let missing = r.is_some_and(|r| r.metrics.is_none())
        && (e.contains("lstm.safetensors") || e.contains("predictor_lstm.fmu"))
        && (e.contains("No such file") || e.contains("not found") || e.contains("missing"));
    if missing {
        eprintln!("SKIPPED {name}: the LSTM predictor FMU cannot be instantiated: {e}");
    }
    missing
}

#[test]
fn with_noise_sahc_with_3_s_prediction_beats_sahc_without_prediction() {
    if lstm_weights_missing("fig15_lstm_p3_0") {
        return;
    }
    let (p, n) = (
        m("fig15_lstm_p3_0").wreck_heave_std_m,
        m("fig15_sahc").wreck_heave_std_m,
    );
    assert!(p < n, "LSTM 3 s {p:.4} m vs no prediction {n:.4} m");
    let (pp, np) = (
        m("fig15_lstm_p3_0").wreck_pitch_std_rad,
        m("fig15_sahc").wreck_pitch_std_rad,
    );
    assert!(
        pp < np,
        "pitch: LSTM 3 s {pp:.5} rad vs no prediction {np:.5} rad"
    );
}

#[test]
fn with_noise_the_eq21_filter_makes_sahc_without_prediction_worse_than_the_kalman_estimator() {
    // Sect. 4.3: the filter delay makes SAHC without prediction ineffective; the Kalman
    // estimator (the paper's suggested remedy) has almost no lag.
    let (lp, kal, none) = (
        m("fig15_sahc").wreck_heave_std_m,
        m("estimator1_sahc").wreck_heave_std_m,
        m("fig13_none").wreck_heave_std_m,
    );
    assert!(
        lp > 0.9 * none,
        "Eq. 21, no prediction {lp:.4} m vs none {none:.4} m"
    );
    assert!(
        kal < 0.8 * none,
        "Kalman, no prediction {kal:.4} m vs none {none:.4} m"
    );
}
