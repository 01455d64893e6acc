//! `sweep gather` against the local sweep, and `slurm submit|status|wait` against stand-in
//! `sbatch` / `squeue` / `scontrol` scripts on PATH (no cluster needed). The run on a real
//! single-node Slurm is `tests/shell/slurm_cluster.sh`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn master() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sahc-master"))
}

fn text(o: &Output) -> String {
    format!(
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A sweep of `n` cases over a 3-instance chain of the C test FMU, output into `<dir>/<out>`.
fn write_sweep(dir: &Path, file: &str, out: &str, n: usize, extra: &str) -> PathBuf {
    let mut s = format!(
        "system = \"OspSystemStructure.xml\"\nstop = 1.0\nalgorithm = \"jacobi\"\noutput_dir = \"{out}\"\nseed_variables = [\"c1.k\"]\n[set]\n\"c1.u\" = 0.25\n"
    );
    for i in 1..=n {
        s.push_str(&format!("[[case]]\nname = \"s{i}\"\nseed = {i}\n"));
    }
    s.push_str(extra);
    let p = dir.join(file);
    std::fs::write(&p, s).unwrap();
    p
}

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    common::build_ctest_fmu(dir.path());
    common::write_chain_osp(dir.path(), 3, 0.01);
    dir
}

fn sweep_args(o: &mut Command, file: &Path, extra: &[&str]) -> Output {
    o.arg("sweep").arg(file).args(extra).output().unwrap()
}

#[test]
fn gather_of_single_case_runs_is_the_local_summary_byte_for_byte() {
    let dir = setup();
    let d = dir.path();
    let local = write_sweep(d, "local.toml", "local-out", 5, "");
    let o = sweep_args(&mut master(), &local, &["--threads", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let want = std::fs::read(d.join("local-out/sweep-summary.json")).unwrap();
    // the same cases, one process per case (as array tasks run them), in reverse order
    let split = write_sweep(d, "split.toml", "split-out", 5, "");
    for i in (0..5).rev() {
        let o = master()
            .arg("sweep")
            .arg(&split)
            .args(["--case-index", "env"])
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    }
    assert!(!d.join("split-out/sweep-summary.json").exists());
    let o = master()
        .args(["sweep", "gather"])
        .arg(d.join("split-out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let got = std::fs::read(d.join("split-out/sweep-summary.json")).unwrap();
    assert_eq!(
        String::from_utf8_lossy(&got),
        String::from_utf8_lossy(&want)
    );
    assert_eq!(got, want);
    for i in 1..=5 {
        assert_eq!(
            std::fs::read(d.join(format!("split-out/s{i}.csv"))).unwrap(),
            std::fs::read(d.join(format!("local-out/s{i}.csv"))).unwrap()
        );
    }
    // re-running one case takes the summary away until the folder is gathered again
    let o = sweep_args(&mut master(), &local, &["--case-index", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(!d.join("local-out/sweep-summary.json").exists());
    let o = master()
        .args(["sweep", "gather"])
        .arg(d.join("local-out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(
        std::fs::read(d.join("local-out/sweep-summary.json")).unwrap(),
        want
    );
}

/// True when gather's message has the line `<kind> <index> <name>: ...`.
fn line(err: &str, kind: &str, idx: &str, name: &str) -> bool {
    err.lines().any(|l| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.len() >= 3 && w[0] == kind && w[1] == idx && w[2].trim_end_matches(':') == name
    })
}

#[test]
fn gather_refuses_missing_failed_and_torn_cases_and_names_them() {
    let dir = setup();
    let d = dir.path();
    // case 5 (index 4) sets a variable of an instance the system does not have: it fails
    let sw = write_sweep(
        d,
        "sweep.toml",
        "out",
        4,
        "[[case]]\nname = \"bad\"\nset = { \"c9.k\" = 1.0 }\n",
    );
    for i in [0usize, 1, 3, 4] {
        let o = sweep_args(&mut master(), &sw, &["--case-index", &i.to_string()]);
        assert_eq!(
            o.status.code(),
            Some(if i == 4 { 2 } else { 0 }),
            "{}",
            text(&o)
        );
    }
    // case 1: its output changed after the case finished
    std::fs::write(d.join("out/s2.csv"), "time\n0\n").unwrap();
    // a summary from before must not survive an incomplete gather
    std::fs::write(d.join("out/sweep-summary.json"), "[]").unwrap();
    let o = master()
        .args(["sweep", "gather"])
        .arg(d.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    assert!(err.contains("3 of 5 cases not complete"), "{err}");
    assert!(line(&err, "torn", "1", "s2"), "{err}");
    assert!(line(&err, "missing", "2", "s3"), "{err}");
    assert!(line(&err, "failed", "4", "bad"), "{err}");
    assert!(err.contains("c9"), "the failure's own message: {err}");
    let canon = std::fs::canonicalize(&sw).unwrap();
    assert!(
        err.contains(&format!(
            "sahc-master slurm submit {} --cases 1,2,4",
            canon.display()
        )),
        "{err}"
    );
    assert!(!d.join("out/sweep-summary.json").exists());

    // a record from another version of the sweep file is torn too
    let o = sweep_args(&mut master(), &sw, &["--case-index", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let mut t = std::fs::read_to_string(&sw).unwrap();
    t.push_str("# edited\n");
    std::fs::write(&sw, t).unwrap();
    let o = sweep_args(&mut master(), &sw, &["--case-index", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = master()
        .args(["sweep", "gather"])
        .arg(d.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    assert!(line(&err, "torn", "0", "s1"), "{err}");
    assert!(err.contains("another version"), "{err}");
    assert!(
        !line(&err, "torn", "1", "s2") && !line(&err, "missing", "1", "s2"),
        "{err}"
    );
}

#[test]
fn gather_of_a_folder_without_manifest_says_what_it_expects() {
    let dir = tempfile::tempdir().unwrap();
    let o = master()
        .args(["sweep", "gather"])
        .arg(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(err.contains("sweep-manifest.json"), "{err}");
}

/// A folder of stand-in Slurm commands (POSIX sh, builtins only: PATH holds nothing else).
fn fake_bin(dir: &Path, scripts: &[(&str, &str)]) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("fake-bin");
    std::fs::create_dir_all(&bin).unwrap();
    for (name, body) in scripts {
        let p = bin.join(name);
        std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    bin
}

#[test]
fn submit_writes_the_array_script_and_prints_the_job_id() {
    let dir = setup();
    let d = dir.path();
    let sw = write_sweep(d, "sweep.toml", "out", 6, "");
    let log = d.join("sbatch-args");
    let bin = fake_bin(
        d,
        &[(
            "sbatch",
            &format!("echo \"$@\" > '{}'\necho '4242;cluster1'", log.display()),
        )],
    );
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .args([
            "--partition",
            "short",
            "--time",
            "00:10:00",
            "--max-parallel",
            "2",
            "--sbatch-arg=--account=proj1",
        ])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "4242");
    let args = std::fs::read_to_string(&log).unwrap();
    let words: Vec<&str> = args.split_whitespace().collect();
    assert_eq!(words[0], "--parsable");
    assert_eq!(words[1], "--account=proj1");
    let script = std::fs::read_to_string(words[2]).unwrap();
    assert!(script.contains("#SBATCH --array=0-5%2\n"), "{script}");
    assert!(script.contains("#SBATCH --partition=short\n"), "{script}");
    assert!(script.contains("#SBATCH --time=00:10:00\n"), "{script}");
    let canon = std::fs::canonicalize(&sw).unwrap();
    assert!(
        script.contains(&format!(
            "exec {} sweep {} --case-index env",
            env!("CARGO_BIN_EXE_sahc-master"),
            canon.display()
        )),
        "{script}"
    );
    assert!(d.join("out/sweep-manifest.json").is_file());
    // --dry-run prints the script and does not call sbatch
    std::fs::remove_file(&log).unwrap();
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .arg("--dry-run")
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("#SBATCH --array=0-5\n"));
    assert!(!log.exists(), "sbatch was called by --dry-run");
    // a resubmission of two cases is an array over just them
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .args(["--cases", "3,5"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let args = std::fs::read_to_string(&log).unwrap();
    let script = std::fs::read_to_string(args.split_whitespace().nth(1).unwrap()).unwrap();
    assert!(script.contains("#SBATCH --array=3,5\n"), "{script}");
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .args(["--cases", "6"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has 6 cases"));
}

#[test]
fn submit_without_sbatch_on_path_says_so() {
    let dir = setup();
    let sw = write_sweep(dir.path(), "sweep.toml", "out", 2, "");
    let empty = dir.path().join("empty-bin");
    std::fs::create_dir_all(&empty).unwrap();
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .env("PATH", &empty)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(err.contains("`sbatch` not found on PATH"), "{err}");
}

#[test]
fn rejected_submission_shows_slurms_message() {
    let dir = setup();
    let sw = write_sweep(dir.path(), "sweep.toml", "out", 2, "");
    let bin = fake_bin(
        dir.path(),
        &[(
            "sbatch",
            "echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2\nexit 1",
        )],
    );
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .args(["--partition", "nosuch"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(
        err.contains("sbatch rejected the job")
            && err.contains("Batch job submission failed: Invalid partition name specified"),
        "{err}"
    );
    // an sbatch that answers without a job id
    let bin = fake_bin(dir.path(), &[("sbatch", "echo 'Submitted nothing'")]);
    let o = master()
        .args(["slurm", "submit"])
        .arg(&sw)
        .env("PATH", &bin)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(
        err.contains("a job id expected") && err.contains("Submitted nothing"),
        "{err}"
    );
}

#[test]
fn status_and_wait_of_an_unknown_job_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_bin(
        dir.path(),
        &[
            (
                "scontrol",
                "echo 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1",
            ),
            (
                "squeue",
                "echo 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1",
            ),
        ],
    );
    for cmd in [&["slurm", "status", "999"][..], &["slurm", "wait", "999"]] {
        let o = master().args(cmd).env("PATH", &bin).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(
            err.contains("job 999: unknown to Slurm") && err.contains("Invalid job id specified"),
            "{err}"
        );
    }
    let o = master()
        .args(["slurm", "status", "12;rm"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a Slurm job id"));
}

#[test]
fn wait_polls_until_the_job_left_the_queue_and_names_tasks_that_did_not_complete() {
    let dir = tempfile::tempdir().unwrap();
    let count = dir.path().join("polls");
    std::fs::write(&count, "").unwrap();
    // squeue: two tasks active on the first two polls, then none
    let bin = fake_bin(
        dir.path(),
        &[
            (
                "squeue",
                &format!(
                    "n=0\nwhile read -r l; do n=$((n+1)); done < '{c}'\necho x >> '{c}'\nif [ $n -lt 2 ]; then echo '12_1 RUNNING'; echo '12_2 PENDING'; fi",
                    c = count.display()
                ),
            ),
            (
                "scontrol",
                "echo 'JobId=13 ArrayJobId=12 ArrayTaskId=0 JobState=COMPLETED Reason=None'\necho 'JobId=14 ArrayJobId=12 ArrayTaskId=1 JobState=COMPLETED Reason=None'\necho 'JobId=12 ArrayJobId=12 ArrayTaskId=2 JobState=CANCELLED Reason=None'",
            ),
        ],
    );
    let o = master()
        .args(["slurm", "wait", "12", "--poll", "0.05"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(err.contains("2 task(s) queued or running"), "{err}");
    assert!(err.contains("12_2 CANCELLED"), "{err}");
    assert_eq!(std::fs::read_to_string(&count).unwrap().lines().count(), 3);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("3 tasks: 2 COMPLETED, 1 CANCELLED"), "{out}");
    let o = master()
        .args(["slurm", "status", "12"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("12_2\tCANCELLED"), "{out}");
    // a timeout names what is still active
    std::fs::write(&count, "").unwrap();
    let o = master()
        .args(["slurm", "wait", "12", "--poll", "0.05", "--timeout", "0"])
        .env("PATH", &bin)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("still in the queue"));
}
