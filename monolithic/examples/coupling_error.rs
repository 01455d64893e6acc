//! Coupling error of the co-simulation against the monolithic reference
//! ([`monolithic`]): wreck heave and pitch STD (after a transient) for each
//! algorithm and communication step, on `examples/salvage/oracle.ssd` with the packaged FMUs.
//!
//! ```text
//! cargo xtask package
//! cargo run --release -p monolithic --example coupling_error -- [--stop 600] [--transient 100]
//!     [--steps 0.001,0.002,0.005,0.01,0.02] [--threads 2] [--markdown out.md] [--help]
//! ```
//! Prints a markdown table: STD of wreck heave / pitch, their relative error against the
//! monolithic run, and the RMS of the difference of the series (0.1 s samples).

use monolithic::{std_from, Plant};
use orchestrator::algorithm::{AlgorithmKind, StrongCoupling};
use orchestrator::run::{instantiate, run_system, RunOptions};
use orchestrator::system::{load_with, LoadOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

const USAGE: &str = "\
coupling_error: co-simulation runs of a system against the monolithic reference

options (defaults in brackets):
  --stop S         simulated time [600]
  --transient S    STD and RMS taken after this time [100]
  --steps H,H,...  communication steps [0.001,0.002,0.005,0.01,0.02]
  --threads N      co-simulation runs in parallel [2]
  --fmu-dir DIR    where the packaged FMUs are [target/fmu]
  --system FILE    system structure [examples/salvage/oracle.ssd]
  --markdown FILE  also write the table there";

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let stop: f64 = arg(&args, "--stop", 600.0);
    let transient: f64 = arg(&args, "--transient", 100.0);
    let threads: usize = arg(&args, "--threads", 2);
    let steps: Vec<f64> = arg(&args, "--steps", "0.001,0.002,0.005,0.01,0.02".to_string())
        .split(',')
        .filter_map(|s| s.parse().ok())
        .collect();
    let fmu_dir: PathBuf = arg(&args, "--fmu-dir", root.join("target/fmu"));
    let system: PathBuf = arg(&args, "--system", root.join("examples/salvage/oracle.ssd"));
    let markdown: Option<PathBuf> = args
        .iter()
        .position(|a| a == "--markdown")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    let sys = match load_with(
        &system,
        &LoadOptions {
            fmu_dirs: vec![fmu_dir],
            require_fmus: true,
        },
    ) {
        Ok(l) => l.system,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let sample = 0.1;
    // monolithic reference
    let t = std::time::Instant::now();
    let mut plant = match Plant::from_system(&sys, &root.join("fmus/barge_motion/resources"), None)
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let dt = plant.dt_s;
    let mono = match plant.run(stop, sample) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(3);
        }
    };
    let mono_wall = t.elapsed().as_secs_f64();
    let (mh, mp) = (
        std_from(&mono.time_s, &mono.wreck_heave_m, transient),
        std_from(&mono.time_s, &mono.wreck_pitch_rad, transient),
    );
    eprintln!("monolithic: dt = {dt} s, {stop} s in {mono_wall:.1} s wall; heave std {mh:.5} m, pitch std {:.5} deg", mp.to_degrees());

    let algs: Vec<(&str, AlgorithmKind, bool)> = vec![
        ("Jacobi", AlgorithmKind::Jacobi, false),
        ("Gauss-Seidel", AlgorithmKind::GaussSeidel, false),
        (
            "Gauss-Seidel + strong coupling",
            AlgorithmKind::GaussSeidel,
            true,
        ),
    ];
    let mut jobs = Vec::new();
    for &(name, kind, strong) in &algs {
        for &h in &steps {
            jobs.push((name, kind, strong, h));
        }
    }
    let tmp = tempfile::tempdir().expect("temp dir");
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(name, kind, strong, h)) = jobs.get(i) else { break };
                let out = tmp.path().join(format!("run{i}.csv"));
                let mut o = RunOptions::new(&sys.source, &out);
                o.stop = Some(stop);
                o.step = Some(h);
                o.algorithm = Some(kind);
                o.strong_coupling = StrongCoupling { enabled: strong, ..StrongCoupling::default() };
                o.record = Some(vec![("wreck".into(), "heave".into()), ("wreck".into(), "pitch".into())]);
                o.record_every = ((sample / h).round() as u64).max(1);
                let t = std::time::Instant::now();
                let r = instantiate(&sys).and_then(|sl| run_system(&sys, sl, &o, &mut |_, _| {}));
                let wall = t.elapsed().as_secs_f64();
                let row = match r {
                    Err(e) => format!("| {name} | {h} | failed: {} | | | | | {wall:.1} |", e.to_string().chars().take(90).collect::<String>()),
                    Ok(stats) => {
                        let text = std::fs::read_to_string(&out).unwrap_or_default();
                        let mut tt = Vec::new();
                        let mut hv = Vec::new();
                        let mut pv = Vec::new();
                        for l in text.lines().skip(1) {
                            let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
                            if v.len() == 3 {
                                tt.push(v[0]);
                                hv.push(v[1]);
                                pv.push(v[2]);
                            }
                        }
                        let (ch, cp) = (std_from(&tt, &hv, transient), std_from(&tt, &pv, transient));
                        // RMS difference on common 0.1 s samples after the transient
                        let mut sh = 0.0;
                        let mut sp = 0.0;
                        let mut n = 0usize;
                        for (k, &tk) in tt.iter().enumerate() {
                            let j = (tk / sample).round() as usize;
                            if tk >= transient && j < mono.time_s.len() && (mono.time_s[j] - tk).abs() < 1e-6 {
                                sh += (hv[k] - mono.wreck_heave_m[j]).powi(2);
                                sp += (pv[k] - mono.wreck_pitch_rad[j]).powi(2);
                                n += 1;
                            }
                        }
                        let (rh, rp) = ((sh / n.max(1) as f64).sqrt(), (sp / n.max(1) as f64).sqrt());
                        format!(
                            "| {name} | {h} | {ch:.5} | {:+.3} % | {:.5} | {:+.3} % | {rh:.2e} m / {:.2e} deg | {wall:.1} (RTF {:.0}) |",
                            100.0 * (ch - mh) / mh,
                            cp.to_degrees(),
                            100.0 * (cp - mp) / mp,
                            rp.to_degrees(),
                            stats.real_time_factor
                        )
                    }
                };
                eprintln!("{row}");
                results.lock().unwrap().push((i, row));
            });
        }
    });
    let mut rows = results.into_inner().unwrap();
    rows.sort();
    let mut md = String::new();
    md.push_str(&format!(
        "Wreck heave/pitch STD over [{transient}, {stop}] s, {}; monolithic RK4 dt = {dt} s: heave {mh:.5} m, pitch {:.5} deg ({mono_wall:.1} s wall).\n\n",
        system.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        mp.to_degrees()
    ));
    md.push_str("| algorithm | H [s] | heave std [m] | error | pitch std [deg] | error | RMS diff heave / pitch | wall [s] |\n|---|---|---|---|---|---|---|---|\n");
    for (_, r) in rows {
        md.push_str(&r);
        md.push('\n');
    }
    println!("{md}");
    if let Some(p) = markdown {
        let _ = std::fs::write(p, md);
    }
}
