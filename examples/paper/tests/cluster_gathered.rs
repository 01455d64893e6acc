//! The study on a cluster against the local run of the same cases: `cluster::write_cluster_sweep`
//! writes the cases as a master sweep, each case runs as one array task would
//! (`orchestrator::gather::run_recorded` of one index, what `sahc-master sweep --case-index env`
//! calls), and `cluster::results_from_gathered` builds the results back from the gathered CSVs.
//! `summary.json` must equal the local run's apart from wall times. Needs the packaged FMUs
//! (`cargo xtask package`; `scripts/test.sh` does it).

use paper::cases::{cases, CaseSpec, Durations, Plan};
use paper::cluster::{results_from_gathered, write_cluster_sweep};
use paper::runner::{prepare_systems, run_specs};
use std::path::{Path, PathBuf};

fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../target")));
    let dir = target.join("fmu");
    assert!(
        ["barge_motion", "sahc_cylinder", "sling_set", "wreck_dynamics", "sensor_filter", "predictor_ar"]
            .iter()
            .all(|id| dir.join(format!("{id}.fmu")).is_file()),
        "packaged FMUs missing in {}: run `cargo xtask package` first (with the same CARGO_TARGET_DIR), as scripts/test.sh does",
        dir.display()
    );
    dir
}

/// A JSON value without its wall-time fields (`wall_s`, `threads`) at any depth.
fn without_wall_times(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.remove("wall_s");
            m.remove("threads");
            m.values_mut().for_each(without_wall_times);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_wall_times),
        _ => {}
    }
}

fn summary(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    without_wall_times(&mut v);
    v
}

/// A few short cases: the reference, SAHC, a sea state of `--all-seas --seeds 1` and a
/// prediction-only case (a system without slings).
fn small_case_set() -> (Plan, Vec<CaseSpec>) {
    let mut plan = Plan::default_with(Durations {
        headline_s: 20.0,
        sweep_s: 20.0,
        warmup_s: 5.0,
    });
    plan.seas_seeds = vec![1];
    let all = cases(&plan);
    let mut list: Vec<CaseSpec> = all
        .iter()
        .filter(|c| c.name == "fig13_none" || c.name == "fig13_sahc")
        .cloned()
        .collect();
    list.extend(all.iter().filter(|c| c.group == "seas").take(2).cloned());
    list.extend(
        all.iter()
            .filter(|c| c.group == "fig9" && c.variant == paper::cases::Variant::PredAr)
            .take(1)
            .cloned(),
    );
    assert_eq!(
        list.len(),
        5,
        "{:?}",
        list.iter().map(|c| &c.name).collect::<Vec<_>>()
    );
    (plan, list)
}

#[test]
fn report_from_gathered_cluster_output_has_the_local_summary() {
    let fmus = fmu_dir();
    let salvage = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../salvage"));
    let tmp = tempfile::tempdir().unwrap();
    let (local, cluster) = (tmp.path().join("local"), tmp.path().join("cluster"));
    let (plan, list) = small_case_set();

    let (systems, results) = run_specs(&list, &salvage, &fmus, &local, 2, true).unwrap();
    for r in &results {
        assert!(r.error.is_none(), "{}: {:?}", r.spec.name, r.error);
    }
    paper::report::write_all(&local, &plan, &results, &systems, 1.0, 2).unwrap();

    std::fs::create_dir_all(&cluster).unwrap();
    let systems_c = prepare_systems(&salvage, &fmus, &cluster).unwrap();
    let (sweep, n) = write_cluster_sweep(&cluster, &systems_c, &list, None).unwrap();
    assert_eq!(n, list.len());
    let sf = orchestrator::sweep::read(&sweep).unwrap();
    let expanded = orchestrator::sweep::expand(&sweep, &sf).unwrap();
    // every task but the last, in reverse order: the report refuses, naming the missing case
    for i in (0..n - 1).rev() {
        let r = orchestrator::gather::run_recorded(&sweep, &expanded, &[i], 1).unwrap();
        assert!(r[0].ok, "{}: {:?}", r[0].name, r[0].error);
    }
    let e = results_from_gathered(&cluster, &systems_c, &list, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("{} {} (missing)", n - 1, list[n - 1].name)),
        "{e}"
    );
    orchestrator::gather::run_recorded(&sweep, &expanded, &[n - 1], 1).unwrap();
    let gathered = results_from_gathered(&cluster, &systems_c, &list, None).unwrap();
    paper::report::write_all(&cluster, &plan, &gathered, &systems_c, 2.0, 1).unwrap();

    let (a, b) = (summary(&local), summary(&cluster));
    let none = &a["cases"][0]["metrics"];
    assert!(
        none["wreck_heave_std_m"].as_f64().unwrap() > 0.0
            && none["peak_tension_n"].as_f64().unwrap() > 0.0
            && none["static_tension_n"].as_f64().unwrap() > 0.0,
        "{none}"
    );
    assert_eq!(
        a, b,
        "summary.json of the gathered cluster run differs from the local run's"
    );
    assert!(cluster.join("report.md").is_file());
}
