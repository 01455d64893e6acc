//! Master overhead per FMU-step against raw FFI calls and against libcosim on the same FMUs
//! (prints figures; not a test).
//!
//! ```text
//! cargo bench -p orchestrator --bench overhead -- [--steps 200000] [--instances 11]
//!     [--fmu-dir DIR] [--libcosim .venv/bin/python]
//! ```
//!
//! * raw FFI: for each step, for each instance: `fmi2SetReal` (1 input), `fmi2DoStep`,
//!   `fmi2GetReal` (1 output) through the resolved function pointers: the floor.
//! * master: the same instances in a chain (`c0.y → c1.u → …`) stepped by
//!   [`Execution::run_until`] (Gauss–Seidel and Jacobi, no observer; then Gauss–Seidel with
//!   the CSV recorder on every output at every step).
//! * libcosim (with `--libcosim <python>`): `tests/python/libcosim_overhead.py`, the same FMU
//!   and chain in a libcosimpy execution, timed around `step(n)` (its loop runs in C++).
//!
//! FMUs: the C test FMU (`tests/fixtures/ctest_fmu.c`, a few ns of physics per step, so the
//! difference is the importer's and the algorithm's own cost), and the packaged
//! `wreck_dynamics` and `sling_set` when `<fmu-dir>` (default `$CARGO_TARGET_DIR/fmu`, else
//! `target/fmu`) has them.

#[path = "../tests/common/mod.rs"]
mod common;

use orchestrator::algorithm::{AlgorithmConfig, AlgorithmKind, StrongCoupling};
use orchestrator::execution::{Execution, Recording};
use orchestrator::fmu::FmuLibrary;
use orchestrator::observer::csv::CsvRecorder;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

fn arg_n(args: &[String], name: &str, d: usize) -> usize {
    arg(args, name).and_then(|v| v.parse().ok()).unwrap_or(d)
}

/// Seconds per FMU-step of the raw calls.
fn raw(lib: &Arc<FmuLibrary>, k: usize, steps: usize, h: f64, input: u32, output: u32) -> f64 {
    let mut inst: Vec<_> = (0..k)
        .map(|i| lib.instantiate(&format!("r{i}")).expect("instantiate"))
        .collect();
    for s in inst.iter_mut() {
        s.setup(0.0, None).expect("setup");
        s.enter_initialization().expect("enter initialization");
        s.exit_initialization().expect("exit initialization");
    }
    let api = *lib.api();
    let comps: Vec<_> = inst.iter().map(|s| s.raw_component()).collect();
    let mut y = 0.0f64;
    let mut bad = 0i32;
    let t0 = Instant::now();
    for n in 0..steps {
        let t = n as f64 * h;
        for &c in &comps {
            let u = y * 1e-9;
            // SAFETY: live, initialized instances of `lib`; one value each through pointers
            // to locals.
            unsafe {
                bad |= (api.set_real)(c, &input, 1, &u);
                bad |= (api.do_step)(c, t, h, 1);
                bad |= (api.get_real)(c, &output, 1, &mut y);
            }
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    assert_eq!(bad, 0, "an FMI call returned a status other than OK");
    std::hint::black_box(y);
    drop(inst);
    dt / (steps * k) as f64
}

/// Seconds per FMU-step through the master.
#[allow(clippy::too_many_arguments)]
fn master(
    lib: &Arc<FmuLibrary>,
    k: usize,
    steps: usize,
    h: f64,
    kind: AlgorithmKind,
    input: &str,
    output: &str,
    csv: Option<&Path>,
) -> f64 {
    let slaves: Vec<Box<dyn Slave>> = (0..k)
        .map(|i| {
            Box::new(lib.instantiate(&format!("c{i}")).expect("instantiate")) as Box<dyn Slave>
        })
        .collect();
    let conns: Vec<Connection> = (1..k)
        .map(|i| Connection {
            from: Endpoint {
                instance: format!("c{}", i - 1),
                variable: output.into(),
            },
            to: Endpoint {
                instance: format!("c{i}"),
                variable: input.into(),
            },
            factor: 1e-9,
            offset: 0.0,
        })
        .collect();
    let rec = if csv.is_some() {
        Recording::AllOutputs
    } else {
        Recording::Variables(vec![])
    };
    let cfg = AlgorithmConfig {
        kind,
        strong_coupling: StrongCoupling::default(),
    };
    let mut e = Execution::new(slaves, vec![1; k], &conns, cfg, 0.0, h, &rec).expect("execution");
    e.initialize(&[], None).expect("initialize");
    let t0 = Instant::now();
    match csv {
        None => e
            .run_until(steps as u64, &mut [], None, &mut |_| {})
            .expect("run"),
        Some(p) => {
            let mut r = CsvRecorder::create(p, 1).expect("csv");
            e.run_recorded(steps as u64, &mut r, None, None, &mut |_| {})
                .expect("run");
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    let _ = e.terminate();
    dt / (steps * k) as f64
}

#[allow(clippy::too_many_arguments)]
fn report(
    name: &str,
    fmu: &Path,
    lib: &Arc<FmuLibrary>,
    k: usize,
    steps: usize,
    h: f64,
    input: &str,
    output: &str,
    python: Option<&str>,
) {
    let md = lib.model_description();
    let (Some(vi), Some(vo)) = (md.variable(input), md.variable(output)) else {
        println!("{name}: variables {input}/{output} not found, skipped");
        return;
    };
    let (vi, vo) = (vi.value_reference, vo.value_reference);
    let dir = tempfile::tempdir().expect("temp dir");
    raw(lib, k, steps / 10 + 1, h, vi, vo); // warm-up
    let r = raw(lib, k, steps, h, vi, vo);
    let gs = master(
        lib,
        k,
        steps,
        h,
        AlgorithmKind::GaussSeidel,
        input,
        output,
        None,
    );
    let ja = master(lib, k, steps, h, AlgorithmKind::Jacobi, input, output, None);
    let csv = master(
        lib,
        k,
        steps,
        h,
        AlgorithmKind::GaussSeidel,
        input,
        output,
        Some(&dir.path().join("o.csv")),
    );
    println!("{name}: {k} instances x {steps} steps (h = {h} s)");
    println!(
        "  raw FFI (set 1, do_step, get 1)      {:8.1} ns per FMU-step",
        r * 1e9
    );
    for (what, x) in [
        ("master Gauss-Seidel, no observer    ", gs),
        ("master Jacobi, no observer          ", ja),
        ("master Gauss-Seidel + CSV of outputs", csv),
    ] {
        println!(
            "  {what} {:8.1} ns per FMU-step  (overhead {:+.1} ns)",
            x * 1e9,
            (x - r) * 1e9
        );
    }
    if let Some(py) = python {
        let script =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/python/libcosim_overhead.py");
        match std::process::Command::new(py)
            .arg(&script)
            .arg(fmu)
            .args([
                input,
                output,
                &k.to_string(),
                &steps.to_string(),
                &h.to_string(),
            ])
            .output()
        {
            Ok(o) => {
                print!("{}", String::from_utf8_lossy(&o.stdout));
                if !o.status.success() {
                    println!(
                        "  libcosim: failed: {}",
                        String::from_utf8_lossy(&o.stderr).trim()
                    );
                }
            }
            Err(e) => println!("  libcosim: cannot run {py}: {e}"),
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps = arg_n(&args, "--steps", 200_000);
    let k = arg_n(&args, "--instances", 11);
    let python = arg(&args, "--libcosim");
    let fmu_dir = arg(&args, "--fmu-dir")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
                .join("fmu")
        });
    let dir = tempfile::tempdir().expect("temp dir");
    let fmu = common::build_ctest_fmu(dir.path());
    let lib = FmuLibrary::load(&fmu).expect("load ctest");
    report(
        "ctest (C, trivial physics)",
        &fmu,
        &lib,
        k,
        steps,
        0.005,
        "u",
        "y",
        python.as_deref(),
    );
    for (id, input, output, n) in [
        ("wreck_dynamics", "force", "heave", steps / 4),
        ("sling_set", "sling[1].x_c", "sling[1].tension", steps / 4),
    ] {
        let p = fmu_dir.join(format!("{id}.fmu"));
        if !p.is_file() {
            println!("{id}: {} not packaged, skipped", p.display());
            continue;
        }
        match FmuLibrary::load(&p) {
            Ok(l) => report(id, &p, &l, k, n, 0.005, input, output, python.as_deref()),
            Err(e) => println!("{id}: {e}"),
        }
    }
}
