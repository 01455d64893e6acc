//! Determinism: the same system, parameters and seed give bit-identical
//! result files
//! * across repeated runs (fresh FMU instances each time),
//! * across sweep thread counts 1 and 2 (`orchestrator::sweep::run_all`, what
//!   `sahc-master sweep --threads N` calls),
//! * after checkpoint-and-restart (a run restarted from a checkpoint at 10 s writes exactly the
//!   rows 10..20 s of the straight run).
//!
//! System: examples/salvage/predictor_kalman.ssd — barge (seeded JONSWAP phases), sensor (seeded
//! measurement noise), Kalman predictor, nine cylinders, slings, wreck; Fig. 4 preset 9 (Hs 5 m,
//! Tp 16 s), 20 s at 0.005 s, every output of every instance recorded at every step. Four cases:
//! seeds 1 and 2 (on `barge.seed` and `sensor.seed`) × SAHC / PHC. The SHA-256 of each result
//! file is printed (docs/HARDENING.md records them; they hold for one build of the FMUs).

use orchestrator::run::RunOptions;
use orchestrator::sweep;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use workspace_tests::Workspace;

fn sha256(p: &Path) -> String {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    Sha256::digest(&b)
        .iter()
        .map(|x| format!("{x:02x}"))
        .collect()
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn sweep_file(dir: &Path, system: &Path, out: &str) -> PathBuf {
    let phc: Vec<String> = (1..=9).map(|i| format!("\"sahc_{i}.mode\" = 1")).collect();
    let phc = phc.join(", ");
    let toml = format!(
        r#"system = "{}"
stop = 20.0
algorithm = "gauss-seidel"
output_dir = "{out}"
seed_variables = ["barge.seed", "sensor.seed"]
[set]
"barge.preset" = 9

[[case]]
name = "seed1_sahc"
seed = 1

[[case]]
name = "seed2_sahc"
seed = 2

[[case]]
name = "seed1_phc"
seed = 1
set = {{ {phc} }}

[[case]]
name = "seed2_phc"
seed = 2
set = {{ {phc} }}
"#,
        system.display()
    );
    let p = dir.join(format!("{out}.toml"));
    std::fs::write(&p, toml).unwrap();
    p
}

fn expand(file: &Path) -> Vec<(String, RunOptions)> {
    let sw = sweep::read(file).unwrap_or_else(|e| panic!("{e}"));
    sweep::expand(file, &sw).unwrap_or_else(|e| panic!("{e}"))
}

fn run_sweep(file: &Path, threads: usize) -> Vec<(String, PathBuf)> {
    let cases = expand(file);
    let results = sweep::run_all(&cases, threads);
    assert_eq!(results.len(), cases.len());
    for r in &results {
        assert!(r.ok, "{} (threads {threads}): {:?}", r.name, r.error);
    }
    cases.into_iter().map(|(n, o)| (n, o.output)).collect()
}

#[test]
fn result_files_are_bit_identical_across_runs_threads_and_restart() {
    let ws = Workspace::load();
    ws.require_fmus();
    // system::load looks the FMUs up in SAHC_FMU_DIR (the packaged ones); every test in this
    // binary sets the same value.
    std::env::set_var("SAHC_FMU_DIR", ws.fmu_dir());
    let system = ws.root.join("examples/salvage/predictor_kalman.ssd");
    let dir = tempfile::tempdir().unwrap();

    // 1. sweep, 1 thread and 2 threads
    let one = run_sweep(&sweep_file(dir.path(), &system, "threads1"), 1);
    let two = run_sweep(&sweep_file(dir.path(), &system, "threads2"), 2);
    println!("\nSHA-256 of the result CSVs (predictor_kalman.ssd, preset 9, 20 s, all outputs):");
    for ((name, a), (_, b)) in one.iter().zip(&two) {
        let (ba, bb) = (bytes(a), bytes(b));
        assert!(ba.len() > 1_000_000, "{name}: {} bytes", ba.len());
        assert!(
            ba == bb,
            "{name}: threads 1 and 2 give different files ({} / {})",
            sha256(a),
            sha256(b)
        );
        println!("  {name:<11} {}  ({} bytes)", sha256(a), ba.len());
    }
    // the seeds and modes matter (the comparison is not trivially true)
    for i in 0..one.len() {
        for j in 0..i {
            assert!(
                bytes(&one[i].1) != bytes(&one[j].1),
                "{} and {} are identical",
                one[i].0,
                one[j].0
            );
        }
    }

    // 2. repeated single runs of the first case (fresh instances, same process)
    let cases = expand(&sweep_file(dir.path(), &system, "repeat"));
    let (name, base) = cases[0].clone();
    for k in 0..2 {
        let mut o = base.clone();
        o.output = dir.path().join(format!("repeat{k}.csv"));
        orchestrator::run::run(&o, &mut |_, _| {}).unwrap();
        assert!(
            bytes(&o.output) == bytes(&one[0].1),
            "{name}: repeated run {k} differs"
        );
    }

    // 3. checkpoint at 10 s, restart to 20 s
    let ck = dir.path().join("ck.bin");
    let mut straight = base.clone();
    straight.output = dir.path().join("straight.csv");
    straight.checkpoint_at = Some(10.0);
    straight.checkpoint_file = Some(ck.clone());
    orchestrator::run::run(&straight, &mut |_, _| {}).unwrap();
    assert!(
        bytes(&straight.output) == bytes(&one[0].1),
        "writing a checkpoint changed the results"
    );
    let mut restarted = base.clone();
    restarted.output = dir.path().join("restarted.csv");
    restarted.restart = Some(ck.clone());
    orchestrator::run::run(&restarted, &mut |_, _| {}).unwrap();
    let full = std::fs::read_to_string(&straight.output).unwrap();
    let part = std::fs::read_to_string(&restarted.output).unwrap();
    let full: Vec<&str> = full.lines().collect();
    let part: Vec<&str> = part.lines().collect();
    assert_eq!(full.len(), 4002, "header + 4001 rows");
    assert_eq!(part.len(), 2002, "header + rows 10.0 ..= 20.0 s");
    assert_eq!(part[0], full[0], "same columns");
    assert!(
        part[1..] == full[2001..],
        "restarted rows differ from the straight run"
    );
    let tail: String = full[2001..].iter().map(|l| format!("{l}\n")).collect();
    let part_body: String = part[1..].iter().map(|l| format!("{l}\n")).collect();
    assert_eq!(tail, part_body);
    // (the checkpoint file itself is not compared: the FMU states in it hold the absolute
    // paths of their unpack directories, which differ between runs)
    println!(
        "  restart     {}  (rows 10..20 s, equal to the straight run's; checkpoint {} bytes)",
        Sha256::digest(part_body.as_bytes())
            .iter()
            .map(|x| format!("{x:02x}"))
            .collect::<String>(),
        bytes(&ck).len()
    );
}
