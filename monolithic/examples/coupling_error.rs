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

use monolithic::{std_from, Plant, Series};
use orchestrator::algorithm::{AlgorithmKind, StrongCoupling};
use orchestrator::run::{instantiate, run_system, RunOptions};
use orchestrator::system::{load_with, LoadOptions, SystemStructure};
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

/// Interval of the compared series (reference and recorded co-simulation) [s].
const SAMPLE_S: f64 = 0.1;

/// The value after `name` in `args`, parsed; `default` when absent or unparsable.
fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The command-line options (see [`USAGE`]).
struct Options {
    /// Simulated time [s].
    stop: f64,
    /// STD and RMS taken after this time [s].
    transient: f64,
    /// Co-simulation runs in parallel.
    threads: usize,
    /// Communication steps [s].
    steps: Vec<f64>,
    /// Where the packaged FMUs are.
    fmu_dir: PathBuf,
    /// The system structure.
    system: PathBuf,
    /// Where to write the table as well, if anywhere.
    markdown: Option<PathBuf>,
}

impl Options {
    /// The options in `args`, defaults for those not given; default paths under the workspace
    /// `root`.
    fn from_args(args: &[String], root: &Path) -> Options {
        Options {
            stop: arg(args, "--stop", 600.0),
            transient: arg(args, "--transient", 100.0),
            threads: arg(args, "--threads", 2),
            steps: arg(args, "--steps", "0.001,0.002,0.005,0.01,0.02".to_string())
                .split(',')
                .filter_map(|s| s.parse().ok())
                .collect(),
            fmu_dir: arg(args, "--fmu-dir", root.join("target/fmu")),
            system: arg(args, "--system", root.join("examples/salvage/oracle.ssd")),
            markdown: args
                .iter()
                .position(|a| a == "--markdown")
                .and_then(|i| args.get(i + 1))
                .map(PathBuf::from),
        }
    }
}

/// The system structure with its FMUs from `fmu_dir`; exits with code 2 when it does not load.
fn load_system(system: &Path, fmu_dir: &Path) -> SystemStructure {
    match load_with(
        system,
        &LoadOptions {
            fmu_dirs: vec![fmu_dir.to_path_buf()],
            require_fmus: true,
        },
    ) {
        Ok(l) => l.system,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}

/// The monolithic reference run and its statistics.
struct Reference {
    /// The recorded series, every [`SAMPLE_S`].
    series: Series,
    /// The plant's integration step [s].
    dt_s: f64,
    /// Wall-clock time of building and running the plant [s].
    wall_s: f64,
    /// Wreck heave STD after the transient [m].
    heave_std_m: f64,
    /// Wreck pitch STD after the transient [rad].
    pitch_std_rad: f64,
}

/// Run the monolithic plant of `sys` and print its summary; exits with code 2 when the plant
/// cannot be built, 3 when its run fails.
fn monolithic_reference(sys: &SystemStructure, root: &Path, opts: &Options) -> Reference {
    let t = std::time::Instant::now();
    let mut plant = match Plant::from_system(sys, &root.join("fmus/barge_motion/resources"), None) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let dt = plant.dt_s;
    let mono = match plant.run(opts.stop, SAMPLE_S) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(3);
        }
    };
    let mono_wall = t.elapsed().as_secs_f64();
    let (mh, mp) = (
        std_from(&mono.time_s, &mono.wreck_heave_m, opts.transient),
        std_from(&mono.time_s, &mono.wreck_pitch_rad, opts.transient),
    );
    eprintln!(
        "monolithic: dt = {dt} s, {} s in {mono_wall:.1} s wall; heave std {mh:.5} m, pitch std {:.5} deg",
        opts.stop,
        mp.to_degrees()
    );
    Reference {
        series: mono,
        dt_s: dt,
        wall_s: mono_wall,
        heave_std_m: mh,
        pitch_std_rad: mp,
    }
}

/// One co-simulation run: algorithm label, algorithm, strong coupling on, communication step [s].
type Job = (&'static str, AlgorithmKind, bool, f64);

/// Every algorithm at every step in `steps`, algorithm by algorithm.
fn jobs(steps: &[f64]) -> Vec<Job> {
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
        for &h in steps {
            jobs.push((name, kind, strong, h));
        }
    }
    jobs
}

/// Run options for `job` on `sys` up to `stop`: wreck heave and pitch recorded into `out`
/// every [`SAMPLE_S`].
fn run_options(sys: &SystemStructure, out: &Path, stop: f64, job: Job) -> RunOptions {
    let (_, kind, strong, h) = job;
    let mut o = RunOptions::new(&sys.source, out);
    o.stop = Some(stop);
    o.step = Some(h);
    o.algorithm = Some(kind);
    o.strong_coupling = StrongCoupling {
        enabled: strong,
        ..StrongCoupling::default()
    };
    o.record = Some(vec![
        ("wreck".into(), "heave".into()),
        ("wreck".into(), "pitch".into()),
    ]);
    o.record_every = ((SAMPLE_S / h).round() as u64).max(1);
    o
}

/// Time, heave and pitch columns of the result CSV at `out` (rows of three numbers; none when
/// the file cannot be read).
fn read_series(out: &Path) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(out).unwrap_or_default();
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
    (tt, hv, pv)
}

/// RMS of the heave and pitch differences from `mono` on the common [`SAMPLE_S`] samples after
/// `transient`.
fn rms_difference(tt: &[f64], hv: &[f64], pv: &[f64], mono: &Series, transient: f64) -> (f64, f64) {
    let mut sh = 0.0;
    let mut sp = 0.0;
    let mut n = 0usize;
    for (k, &tk) in tt.iter().enumerate() {
        let j = (tk / SAMPLE_S).round() as usize;
        if tk >= transient && j < mono.time_s.len() && (mono.time_s[j] - tk).abs() < 1e-6 {
            sh += (hv[k] - mono.wreck_heave_m[j]).powi(2);
            sp += (pv[k] - mono.wreck_pitch_rad[j]).powi(2);
            n += 1;
        }
    }
    ((sh / n.max(1) as f64).sqrt(), (sp / n.max(1) as f64).sqrt())
}

/// The table row of `job` that ran in `wall` s at real-time factor `rtf`, its result in `out`.
fn result_row(
    job: Job,
    wall: f64,
    rtf: f64,
    out: &Path,
    reference: &Reference,
    transient: f64,
) -> String {
    let (name, _, _, h) = job;
    let (mh, mp) = (reference.heave_std_m, reference.pitch_std_rad);
    let (tt, hv, pv) = read_series(out);
    let (ch, cp) = (std_from(&tt, &hv, transient), std_from(&tt, &pv, transient));
    let (rh, rp) = rms_difference(&tt, &hv, &pv, &reference.series, transient);
    format!(
        "| {name} | {h} | {ch:.5} | {:+.3} % | {:.5} | {:+.3} % | {rh:.2e} m / {:.2e} deg | {wall:.1} (RTF {:.0}) |",
        100.0 * (ch - mh) / mh,
        cp.to_degrees(),
        100.0 * (cp - mp) / mp,
        rp.to_degrees(),
        rtf
    )
}

/// Run `jobs` on `opts.threads` worker threads; the table rows, tagged with the job's index
/// and sorted by it.
fn run_all(
    sys: &SystemStructure,
    jobs: &[Job],
    opts: &Options,
    reference: &Reference,
) -> Vec<(usize, String)> {
    let tmp = tempfile::tempdir().expect("temp dir");
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..opts.threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&job) = jobs.get(i) else { break };
                let (name, _, _, h) = job;
                let out = tmp.path().join(format!("run{i}.csv"));
                let o = run_options(sys, &out, opts.stop, job);
                let t = std::time::Instant::now();
                let r = instantiate(sys).and_then(|sl| run_system(sys, sl, &o, &mut |_, _| {}));
                let wall = t.elapsed().as_secs_f64();
                let row = match r {
                    Err(e) => format!(
                        "| {name} | {h} | failed: {} | | | | | {wall:.1} |",
                        e.to_string().chars().take(90).collect::<String>()
                    ),
                    Ok(stats) => result_row(
                        job,
                        wall,
                        stats.real_time_factor,
                        &out,
                        reference,
                        opts.transient,
                    ),
                };
                eprintln!("{row}");
                results.lock().unwrap().push((i, row));
            });
        }
    });
    let mut rows = results.into_inner().unwrap();
    rows.sort();
    rows
}

/// The markdown report: a summary line of the reference, then one table row per run.
fn table(opts: &Options, reference: &Reference, rows: Vec<(usize, String)>) -> String {
    let mut md = String::new();
    md.push_str(&format!(
        "Wreck heave/pitch STD over [{}, {}] s, {}; monolithic RK4 dt = {} s: heave {:.5} m, pitch {:.5} deg ({:.1} s wall).\n\n",
        opts.transient,
        opts.stop,
        opts.system.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        reference.dt_s,
        reference.heave_std_m,
        reference.pitch_std_rad.to_degrees(),
        reference.wall_s
    ));
    md.push_str("| algorithm | H [s] | heave std [m] | error | pitch std [deg] | error | RMS diff heave / pitch | wall [s] |\n|---|---|---|---|---|---|---|---|\n");
    for (_, r) in rows {
        md.push_str(&r);
        md.push('\n');
    }
    md
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let opts = Options::from_args(&args, &root);
    let sys = load_system(&opts.system, &opts.fmu_dir);
    let reference = monolithic_reference(&sys, &root, &opts);
    let rows = run_all(&sys, &jobs(&opts.steps), &opts, &reference);
    let md = table(&opts, &reference, rows);
    println!("{md}");
    if let Some(p) = &opts.markdown {
        let _ = std::fs::write(p, md);
    }
}
