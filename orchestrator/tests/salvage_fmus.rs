//! The packaged project FMUs (target/fmu/*.fmu from `cargo xtask package`) in the salvage
//! system examples/salvage/oracle.ssd: runs, restarts bit-identically, both algorithms.
//! Skipped (with a note) when the FMUs have not been packaged.

mod common;

use orchestrator::algorithm::AlgorithmKind;
use orchestrator::run::{instantiate, instantiate_cached, run_system, RunOptions};

use std::collections::BTreeMap;
use std::path::Path;

fn read(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

fn col(lines: &[String], name: &str) -> Vec<f64> {
    let k = lines[0]
        .split(',')
        .position(|c| c == format!("\"{name}\""))
        .expect("column");
    lines[1..]
        .iter()
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn salvage_system_runs_with_both_algorithms() {
    let Some(sys) = common::oracle_system() else {
        return;
    };
    assert!(
        sys.components.len() >= 12,
        "{} components",
        sys.components.len()
    );
    for kind in [AlgorithmKind::GaussSeidel, AlgorithmKind::Jacobi] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.csv");
        let mut o = RunOptions::new(&sys.source, &out);
        o.stop = Some(20.0);
        o.algorithm = Some(kind);
        o.record = Some(vec![
            ("wreck".into(), "heave".into()),
            ("wreck".into(), "pitch".into()),
            ("sahc_1".into(), "x_c".into()),
        ]);
        let stats = run_system(&sys, instantiate(&sys).unwrap(), &o, &mut |_, _| {}).unwrap();
        assert_eq!(stats.base_steps, 4000);
        let l = read(&out);
        assert_eq!(l.len(), 4002);
        for c in ["wreck.heave", "wreck.pitch", "sahc_1.x_c"] {
            let v = col(&l, c);
            assert!(
                v.iter().all(|x| x.is_finite() && x.abs() < 10.0),
                "{kind:?} {c} out of range"
            );
        }
    }
}

fn restart(same_unpack: bool) {
    let Some(sys) = common::oracle_system() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (full, part, ck) = (
        dir.path().join("full.csv"),
        dir.path().join("part.csv"),
        dir.path().join("ck.bin"),
    );
    let mut libs = BTreeMap::new();
    let mut o = RunOptions::new(&sys.source, &full);
    o.stop = Some(10.0);
    o.checkpoint_at = Some(4.0);
    o.checkpoint_file = Some(ck.clone());
    run_system(
        &sys,
        instantiate_cached(&sys, &mut libs).unwrap(),
        &o,
        &mut |_, _| {},
    )
    .unwrap();
    if !same_unpack {
        libs.clear();
    }
    let mut o2 = RunOptions::new(&sys.source, &part);
    o2.stop = Some(10.0);
    o2.restart = Some(ck);
    run_system(
        &sys,
        instantiate_cached(&sys, &mut libs).unwrap(),
        &o2,
        &mut |_, _| {},
    )
    .unwrap();
    let (f, p) = (read(&full), read(&part));
    assert_eq!(f.len(), 2002);
    assert_eq!(
        &f[801..],
        &p[1..],
        "restarted rows differ from the uninterrupted run"
    );
}

#[test]
fn salvage_restart_from_checkpoint_is_bit_identical() {
    restart(true);
}

/// A restart in a fresh unpack directory (a new process, another machine): the barge's
/// serialized state must not depend on the first run's unpack path (it once held the RAO file's
/// absolute path; fixed in barge_motion, so this guards it).
#[test]
fn salvage_restart_in_a_fresh_unpack_directory() {
    restart(false);
}

/// The salvage system as an `.ssp` (packed by the CLI from
/// `predictor_kalman.ssd` (noisy, filtered input; the Kalman predictor has a model for it), its `.ssv` files and the packaged FMUs) runs through the CLI.
#[test]
fn salvage_ssp_packed_and_run_by_the_cli() {
    let Some(fmus) = common::packaged_fmus() else {
        return;
    };
    if !fmus.join("predictor_kalman.fmu").is_file() {
        eprintln!("SKIPPED: predictor_kalman.fmu not packaged");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let ssp = dir.path().join("salvage.ssp");
    let ssd =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/salvage/predictor_kalman.ssd");
    let master = env!("CARGO_BIN_EXE_sahc-master");
    let o = std::process::Command::new(master)
        .arg("pack")
        .arg(&ssd)
        .arg("--fmu-dir")
        .arg(&fmus)
        .arg("--output")
        .arg(&ssp)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = dir.path().join("r.csv");
    let o = std::process::Command::new(master)
        .arg("run")
        .arg(&ssp)
        .args([
            "--stop",
            "2",
            "--record",
            "wreck.heave,predictor.heave_pred",
            "--quiet",
            "--output",
        ])
        .arg(&out)
        .env_remove("SAHC_FMU_DIR")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let l = read(&out);
    assert_eq!(l[0], "\"time\",\"wreck.heave\",\"predictor.heave_pred\"");
    assert_eq!(l.len(), 1 + 401, "t0 + 400 steps of 0.005 s");
}
