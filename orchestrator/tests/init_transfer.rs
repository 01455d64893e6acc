//! `--init-transfer`: when connected inputs get their initial values. A value other than
//! after-initialization / initialization-mode is bad input (exit 2, naming the option); both
//! modes run the C test FMU chain (its outputs are states, so the first step is the same).

mod common;

use std::process::Command;

fn master() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sahc-master"))
}

#[test]
fn unknown_init_transfer_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    common::build_ctest_fmu(dir.path());
    let sys = common::write_chain_osp(dir.path(), 2, 0.01);
    let o = master()
        .arg("run")
        .arg(&sys)
        .args([
            "--stop",
            "0.1",
            "--quiet",
            "--init-transfer",
            "early",
            "--output",
        ])
        .arg(dir.path().join("r.csv"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--init-transfer") && e.contains("\"early\""),
        "{e}"
    );
    assert!(!dir.path().join("r.csv").exists());
}

#[test]
fn both_init_transfers_run_a_chain_without_feedthrough_alike() {
    let dir = tempfile::tempdir().unwrap();
    common::build_ctest_fmu(dir.path());
    let sys = common::write_chain_osp(dir.path(), 3, 0.01);
    let mut out = Vec::new();
    for mode in ["after-initialization", "initialization-mode"] {
        let f = dir.path().join(format!("{mode}.csv"));
        let o = master()
            .arg("run")
            .arg(&sys)
            .args(["--stop", "0.5", "--quiet", "--set", "c1.u=0.25"])
            .args(["--algorithm", "jacobi", "--init-transfer", mode, "--output"])
            .arg(&f)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        out.push(std::fs::read_to_string(&f).unwrap());
    }
    assert_eq!(out[0], out[1]);
    // c1 integrates u = 0.25 with k = 1: y(0.5) = 0.125, and it reaches c2 one step later
    let last: Vec<f64> = out[0]
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((last[1] - 0.125).abs() < 1e-12, "{last:?}");
    assert!(last[2] > 0.0 && last[2] < last[1], "{last:?}");
}
