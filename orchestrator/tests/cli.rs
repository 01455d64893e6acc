//! `sahc-master` exit codes and files, on the C test FMU in an OSP system structure.

mod common;

use std::path::Path;
use std::process::Command;

fn master() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sahc-master"))
}

/// `sahc-master run <sys> <args..> --quiet --output <out>`.
fn run_to(sys: &Path, args: &[&str], out: &Path) -> std::process::Output {
    master()
        .arg("run")
        .arg(sys)
        .args(args)
        .args(["--quiet", "--output"])
        .arg(out)
        .output()
        .unwrap()
}

fn setup() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    common::build_ctest_fmu(dir.path());
    let sys = common::write_chain_osp(dir.path(), 3, 0.01);
    (dir, sys)
}

fn lines(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

#[test]
fn run_ok_writes_results_and_stats() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    let o = run_to(
        &sys,
        &[
            "--stop",
            "1",
            "--algorithm",
            "gauss-seidel",
            "--set",
            "c1.u=1",
        ],
        &out,
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let l = lines(&out);
    assert_eq!(l[0], "\"time\",\"c1.y\",\"c2.y\",\"c3.y\"");
    assert_eq!(l.len(), 1 + 101);
    let last: Vec<f64> = l[101].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last[0], 1.0);
    assert!((last[1] - 1.0).abs() < 1e-12, "{last:?}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o644, "result file mode {mode:o}");
    }
    let stats = std::fs::read_to_string(dir.path().join("res.csv.stats.json")).unwrap();
    assert!(
        stats.contains("\"real_time_factor\"") && stats.contains("\"c3\""),
        "{stats}"
    );
    // recording a subset, decimated
    let out2 = dir.path().join("sub.csv");
    let o = run_to(
        &sys,
        &[
            "--stop",
            "1",
            "--record",
            "c3.y,c1.y",
            "--record-every",
            "10",
        ],
        &out2,
    );
    assert_eq!(o.status.code(), Some(0));
    let l = lines(&out2);
    assert_eq!(l[0], "\"time\",\"c3.y\",\"c1.y\"");
    assert_eq!(l.len(), 1 + 11);
}

#[test]
fn bad_input_exits_2() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    let cases: Vec<Vec<String>> = vec![
        vec!["--set".into(), "c1.nosuch=1".into()],
        vec!["--set".into(), "c1.k=fast".into()],
        vec!["--set".into(), "garbage".into()],
        vec!["--algorithm".into(), "newton".into()],
        vec!["--record".into(), "c9.y".into()],
    ];
    for extra in cases {
        let o = master()
            .arg("run")
            .arg(&sys)
            .args(["--stop", "1", "--quiet", "--output"])
            .arg(&out)
            .args(&extra)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(2),
            "{extra:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!out.exists(), "{extra:?}: no result file on bad input");
    }
    let o = master()
        .args([
            "run",
            "/nonexistent/OspSystemStructure.xml",
            "--stop",
            "1",
            "--output",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = master().args(["run"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    // a broken FMU
    std::fs::write(dir.path().join("ctest.fmu"), b"broken").unwrap();
    let o = master()
        .arg("run")
        .arg(&sys)
        .args(["--stop", "1", "--quiet", "--output"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn simulation_failure_exits_3_with_partial_results() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    // c1 refuses a negative input at its first step
    let o = master()
        .arg("run")
        .arg(&sys)
        .args(["--stop", "1", "--set", "c1.u=-1", "--quiet", "--output"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("c1") && err.contains("negative input u = -1"),
        "{err}"
    );
    assert_eq!(lines(&out).len(), 2, "header + the initial row");
}

#[test]
fn checkpoint_restart_via_cli_is_bit_identical() {
    let (dir, sys) = setup();
    let full = dir.path().join("full.csv");
    let part = dir.path().join("part.csv");
    let ck = dir.path().join("ck.bin");
    let o = master()
        .arg("run")
        .arg(&sys)
        .args([
            "--stop",
            "2",
            "--set",
            "c1.u=0.5",
            "--checkpoint-at",
            "1.2",
            "--quiet",
            "--checkpoint-file",
        ])
        .arg(&ck)
        .arg("--output")
        .arg(&full)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = master()
        .arg("run")
        .arg(&sys)
        .args(["--stop", "2", "--set", "c1.u=0.5", "--quiet", "--restart"])
        .arg(&ck)
        .arg("--output")
        .arg(&part)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (f, p) = (lines(&full), lines(&part));
    assert_eq!(&f[121..], &p[1..]);
}

#[test]
fn sweep_parallel_and_single_case_agree_byte_for_byte() {
    let (dir, sys) = setup();
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            r#"system = "{}"
stop = 1.0
algorithm = "jacobi"
output_dir = "out"
seed_variables = ["c1.k"]
[set]
"c1.u" = 0.25
[[case]]
name = "s1"
seed = 1
[[case]]
name = "s2"
seed = 2
[[case]]
name = "s3"
seed = 3
set = {{ "c2.k" = 0.5 }}
"#,
            sys.file_name().unwrap().to_string_lossy()
        ),
    )
    .unwrap();
    let o = master()
        .arg("sweep")
        .arg(&sweep)
        .args(["--threads", "2"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s2 = std::fs::read(dir.path().join("out/s2.csv")).unwrap();
    let s3 = std::fs::read(dir.path().join("out/s3.csv")).unwrap();
    assert!(dir.path().join("out/sweep-summary.json").exists());
    std::fs::remove_file(dir.path().join("out/s2.csv")).unwrap();
    let o = master()
        .arg("sweep")
        .arg(&sweep)
        .args(["--case-index", "1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(std::fs::read(dir.path().join("out/s2.csv")).unwrap(), s2);
    let o = master()
        .arg("sweep")
        .arg(&sweep)
        .args(["--case-index", "env"])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(std::fs::read(dir.path().join("out/s3.csv")).unwrap(), s3);
    let o = master()
        .arg("sweep")
        .arg(&sweep)
        .args(["--case-index", "7"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}
