//! sahc-master against a raw FFI floor and libcosim, interleaved and repeated (prints figures;
//! not a test).
//!
//! ```text
//! cargo bench -p orchestrator --bench compare -- [--rounds 3] [--chain-steps 20000]
//!     [--salvage-stop 200] [--python .venv/bin/python] [--fmu-dir DIR]
//! ```
//!
//! * **Chain**: one Dahlquist instance and 14 Feedthrough instances (`benches/chain/`: the
//!   project's own C equivalents of the Reference FMUs, compiled here), `d0.x → f1.u → … →
//!   f14`, 1 ms, `--chain-steps` macro steps. sahc-master ([`Execution::run_until`], no
//!   observer, Gauss–Seidel and Jacobi), the raw floor (the same `fmi2SetReal` / `fmi2DoStep`
//!   / `fmi2GetReal` calls through the resolved function pointers in a plain loop), and
//!   libcosim (`tests/python/libcosim_bench.py`, timed around `step(n)`, its loop in C++).
//! * **Salvage system**: `examples/salvage/OspSystemStructure.xml` with the barge's oracle
//!   outputs in place of the sensor and predictor (the twelve instances of `oracle.ssd`:
//!   barge, nine cylinders, slings, wreck), 5 ms, `--salvage-stop` seconds, no observer, in
//!   sahc-master (Jacobi, libcosim's algorithm, and Gauss–Seidel) and in libcosim. Needs the
//!   packaged FMUs (`--fmu-dir`, default `$CARGO_TARGET_DIR/fmu`, else `target/fmu`). For
//!   sahc-master it also gives the master's part of a base step: the step less the time
//!   inside `fmi2DoStep`, from a second run with every call timed (`--step-timing every`)
//!   less half the time the timing adds to the run: the exchange with the FMUs'
//!   `fmi2SetReal` / `fmi2GetReal` and the loop itself.
//! * OMSimulator when its Python package (`OMSimPython`) imports in `--python`; otherwise a
//!   line says it was not run.
//!
//! Each round runs every measurement once, in the same order; the figure printed is the
//! median over the rounds (the minimum beside it), with the 1-minute load average read before
//! and after the rounds.

use orchestrator::algorithm::{AlgorithmConfig, AlgorithmKind, StepTiming, StrongCoupling};
use orchestrator::execution::{Execution, Recording};
use orchestrator::fmu::FmuLibrary;
use orchestrator::run::RunOptions;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(String::from))
        .unwrap_or_else(|| "?".into())
}

/// Compile one chain FMU (`-D<define>`) and pack it as `<dir>/<id>.fmu`.
fn build_chain_fmu(dir: &Path, id: &str, define: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/chain");
    let so = dir.join(format!("{id}.so"));
    let st = std::process::Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", define, "-o"])
        .arg(&so)
        .arg(src.join("chain_fmus.c"))
        .status()
        .expect("run cc");
    assert!(st.success(), "cc failed for {id}");
    let md = std::fs::read(src.join(format!("{id}.xml"))).expect("model description");
    let fmu = dir.join(format!("{id}.fmu"));
    let mut z = zip::ZipWriter::new(std::fs::File::create(&fmu).expect("create fmu"));
    let opt = zip::write::SimpleFileOptions::default();
    z.start_file("modelDescription.xml", opt).unwrap();
    z.write_all(&md).unwrap();
    z.start_file(format!("binaries/linux64/{id}.so"), opt)
        .unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.add_directory("resources/", opt).unwrap();
    z.finish().unwrap();
    fmu
}

struct Chain {
    dq: Arc<FmuLibrary>,
    ft: Arc<FmuLibrary>,
    k: usize,
    steps: u64,
    h: f64,
}

impl Chain {
    fn slaves(&self) -> Vec<Box<dyn Slave>> {
        (0..self.k)
            .map(|i| {
                let s = if i == 0 {
                    self.dq.instantiate("d0")
                } else {
                    self.ft.instantiate(&format!("f{i}"))
                };
                Box::new(s.expect("instantiate")) as Box<dyn Slave>
            })
            .collect()
    }

    /// Seconds per macro step through the master.
    fn master(&self, kind: AlgorithmKind) -> f64 {
        let conns: Vec<Connection> = (1..self.k)
            .map(|i| Connection {
                from: Endpoint {
                    instance: if i == 1 {
                        "d0".into()
                    } else {
                        format!("f{}", i - 1)
                    },
                    variable: if i == 1 { "x".into() } else { "y".into() },
                },
                to: Endpoint {
                    instance: format!("f{i}"),
                    variable: "u".into(),
                },
                factor: 1.0,
                offset: 0.0,
            })
            .collect();
        let cfg = AlgorithmConfig {
            kind,
            strong_coupling: StrongCoupling::default(),
        };
        let rec = Recording::Variables(vec![]);
        let mut e = Execution::new(
            self.slaves(),
            vec![1; self.k],
            &conns,
            cfg,
            0.0,
            self.h,
            &rec,
        )
        .expect("execution");
        e.set_step_timing(StepTiming::Off);
        e.initialize(&[], None).expect("initialize");
        e.run_until(self.steps / 10, &mut [], None, &mut |_| {})
            .expect("warm-up");
        let t0 = Instant::now();
        e.run_until(self.steps / 10 + self.steps, &mut [], None, &mut |_| {})
            .expect("run");
        let dt = t0.elapsed().as_secs_f64();
        let _ = e.terminate();
        dt / self.steps as f64
    }

    /// Seconds per macro step of the raw calls, Gauss–Seidel order.
    fn raw(&self) -> f64 {
        let mut inst = self.slaves();
        for s in inst.iter_mut() {
            s.setup(0.0, None).expect("setup");
            s.enter_initialization().expect("enter initialization");
            s.exit_initialization().expect("exit initialization");
        }
        drop(inst);
        let d = self.dq.instantiate("d0").expect("instantiate");
        let f: Vec<_> = (1..self.k)
            .map(|i| self.ft.instantiate(&format!("f{i}")).expect("instantiate"))
            .collect();
        let (da, fa) = (*self.dq.api(), *self.ft.api());
        let dc = d.raw_component();
        let fc: Vec<_> = f.iter().map(|s| s.raw_component()).collect();
        let (vx, vu, vy) = (0u32, 0u32, 1u32);
        let mut bad = 0i32;
        // SAFETY: live instances of their libraries, set up below; one value each through
        // pointers to locals.
        unsafe {
            for c in std::iter::once(dc).chain(fc.iter().copied()) {
                let api = if c == dc { da } else { fa };
                bad |= (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0);
                bad |= (api.enter_initialization_mode)(c);
                bad |= (api.exit_initialization_mode)(c);
            }
        }
        let run = |n0: u64, n1: u64, bad: &mut i32| {
            let mut y = 0.0f64;
            for n in n0..n1 {
                let t = n as f64 * self.h;
                // SAFETY: as above.
                unsafe {
                    *bad |= (da.do_step)(dc, t, self.h, 1);
                    *bad |= (da.get_real)(dc, &vx, 1, &mut y);
                    for &c in &fc {
                        *bad |= (fa.set_real)(c, &vu, 1, &y);
                        *bad |= (fa.do_step)(c, t, self.h, 1);
                        *bad |= (fa.get_real)(c, &vy, 1, &mut y);
                    }
                }
            }
            std::hint::black_box(y);
        };
        run(0, self.steps / 10, &mut bad);
        let t0 = Instant::now();
        run(self.steps / 10, self.steps / 10 + self.steps, &mut bad);
        let dt = t0.elapsed().as_secs_f64();
        assert_eq!(bad, 0, "an FMI call returned a status other than OK");
        drop(f);
        drop(d);
        dt / self.steps as f64
    }
}

/// The salvage OSP file with the barge's oracle outputs in place of sensor and predictor,
/// written into `dir` with the FMUs under `resources/`.
fn salvage_osp(dir: &Path, fmu_dir: &Path) -> Option<PathBuf> {
    let src =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/salvage/OspSystemStructure.xml");
    let text = std::fs::read_to_string(&src).ok()?;
    let res = dir.join("resources");
    std::fs::create_dir_all(&res).ok()?;
    for id in [
        "barge_motion",
        "sahc_cylinder",
        "sling_set",
        "wreck_dynamics",
    ] {
        let f = fmu_dir.join(format!("{id}.fmu"));
        if !f.is_file() {
            println!("salvage system: {} not packaged, skipped", f.display());
            return None;
        }
        std::fs::copy(&f, res.join(format!("{id}.fmu"))).ok()?;
    }
    let mut out = String::new();
    let mut skip_until: Option<&str> = None;
    let mut drop_block = false;
    let mut block = String::new();
    for line in text.lines() {
        let l = line.trim_start();
        if let Some(end) = skip_until {
            block.push_str(line);
            block.push('\n');
            if l.starts_with(end) {
                skip_until = None;
                if !drop_block && !block.contains("simulator=\"sensor\"") {
                    out.push_str(
                        &block
                            .replace(
                                "simulator=\"predictor\" name=\"heave_pred\"",
                                "simulator=\"barge\" name=\"heave_oracle\"",
                            )
                            .replace(
                                "simulator=\"predictor\" name=\"pitch_pred\"",
                                "simulator=\"barge\" name=\"pitch_oracle\"",
                            ),
                    );
                }
                block.clear();
            }
            continue;
        }
        if l.starts_with("<Simulator name=\"sensor\"")
            || l.starts_with("<Simulator name=\"predictor\"")
        {
            if !l.ends_with("/>") {
                skip_until = Some("</Simulator>");
                drop_block = true;
            }
            continue;
        }
        if l.starts_with("<VariableConnection") {
            skip_until = Some("</VariableConnection>");
            drop_block = false;
            block.push_str(line);
            block.push('\n');
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    let p = dir.join("OspSystemStructure.xml");
    std::fs::write(&p, out).ok()?;
    Some(p)
}

/// Seconds per base step of the salvage system through the master (no step timing), and
/// the master's part of it: the same run with every `fmi2DoStep` timed, less the time inside
/// those calls and less half the cost the timing adds (about one of the two clock reads
/// around a call falls inside the timed interval, the other outside).
fn salvage_master(osp: &Path, steps: u64, kind: AlgorithmKind) -> (f64, f64) {
    let (wall, _) = salvage_run(osp, steps, kind, StepTiming::Off);
    let (timed_wall, in_steps) = salvage_run(osp, steps, kind, StepTiming::Every);
    let clock = (timed_wall - wall).max(0.0);
    (wall, timed_wall - in_steps - 0.5 * clock)
}

/// One salvage run through the master: seconds per base step, and of them inside
/// `fmi2DoStep` (as the step statistics give it; 0 without timing).
fn salvage_run(osp: &Path, steps: u64, kind: AlgorithmKind, timing: StepTiming) -> (f64, f64) {
    let sys = orchestrator::system::load(osp).expect("load the salvage OSP file");
    let slaves = orchestrator::run::instantiate(&sys).expect("instantiate");
    let mut o = RunOptions::new(osp, osp.with_extension("csv"));
    o.record = Some(vec![]);
    o.algorithm = Some(kind);
    o.step_timing = timing;
    let h = sys.base_step.unwrap_or(0.005);
    o.stop = Some(h * (steps + steps / 10 + 1) as f64);
    let (mut e, _) = orchestrator::run::build(&sys, slaves, &o).expect("build");
    e.run_until(steps / 10, &mut [], None, &mut |_| {})
        .expect("warm-up");
    let before: f64 = step_ns(&e);
    let t0 = Instant::now();
    e.run_until(steps / 10 + steps, &mut [], None, &mut |_| {})
        .expect("run");
    let dt = t0.elapsed().as_secs_f64();
    let in_steps = (step_ns(&e) - before) * 1e-9;
    let _ = e.terminate();
    (dt / steps as f64, in_steps / steps as f64)
}

/// Estimated time inside `fmi2DoStep` so far, all instances [ns].
fn step_ns(e: &Execution) -> f64 {
    e.algorithm()
        .stats()
        .iter()
        .map(|s| s.estimated_total_ns())
        .sum()
}

/// Seconds per step reported by the libcosim script, `None` (with a note) if it failed.
fn libcosim(py: &str, args: &[String], steps: u64) -> Option<f64> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/python/libcosim_bench.py");
    match std::process::Command::new(py)
        .arg(&script)
        .args(args)
        .output()
    {
        Ok(o) if o.status.success() => {
            let s = String::from_utf8_lossy(&o.stdout);
            let secs: f64 = s.split_whitespace().nth(1)?.parse().ok()?;
            Some(secs / steps as f64)
        }
        Ok(o) => {
            println!(
                "  libcosim failed: {}",
                String::from_utf8_lossy(&o.stderr)
                    .trim()
                    .lines()
                    .last()
                    .unwrap_or("")
            );
            None
        }
        Err(e) => {
            println!("  libcosim: cannot run {py}: {e}");
            None
        }
    }
}

#[derive(Default)]
struct Series(Vec<f64>);

impl Series {
    fn push(&mut self, v: Option<f64>) {
        if let Some(v) = v {
            self.0.push(v);
        }
    }
    fn median(&self) -> Option<f64> {
        let mut v = self.0.clone();
        v.sort_by(|a, b| a.total_cmp(b));
        (!v.is_empty()).then(|| v[v.len() / 2])
    }
    fn min(&self) -> Option<f64> {
        self.0.iter().copied().reduce(f64::min)
    }
}

fn us(s: &Series) -> String {
    match (s.median(), s.min()) {
        (Some(m), Some(n)) => format!("{:9.3} µs  (min {:.3})", m * 1e6, n * 1e6),
        _ => "        –".into(),
    }
}

fn ratio(a: &Series, b: &Series) -> String {
    match (a.median(), b.median()) {
        (Some(x), Some(y)) => format!("{:.2}", x / y),
        _ => "–".into(),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rounds: usize = arg(&args, "--rounds")
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let chain_steps: u64 = arg(&args, "--chain-steps")
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let stop: f64 = arg(&args, "--salvage-stop")
        .and_then(|v| v.parse().ok())
        .unwrap_or(200.0);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = arg(&args, "--python").or_else(|| {
        let p = root.join(".venv/bin/python");
        p.is_file().then(|| p.display().to_string())
    });
    let fmu_dir = arg(&args, "--fmu-dir")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| root.join("target"))
                .join("fmu")
        });
    let dir = tempfile::tempdir().expect("temp dir");
    let dq_fmu = build_chain_fmu(dir.path(), "dahlquist", "-DCHAIN_DAHLQUIST");
    let ft_fmu = build_chain_fmu(dir.path(), "feedthrough", "-DCHAIN_FEEDTHROUGH");
    let chain = Chain {
        dq: FmuLibrary::load(&dq_fmu).expect("load dahlquist"),
        ft: FmuLibrary::load(&ft_fmu).expect("load feedthrough"),
        k: 15,
        steps: chain_steps,
        h: 1e-3,
    };
    let osp_dir = dir.path().join("salvage");
    let osp = salvage_osp(&osp_dir, &fmu_dir);
    let salvage_steps = (stop / 0.005).round() as u64;
    let oms = python.as_deref().map(|py| {
        let script = root.join("tests/python/libcosim_bench.py");
        std::process::Command::new(py)
            .arg(&script)
            .arg("omsimulator")
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    });
    if python.is_none() {
        println!("libcosim: no Python given (--python) and no .venv: not run");
    }

    let load_before = load_average();
    let (c_gs, c_ja, c_raw, c_lc) = (
        &mut Series::default(),
        &mut Series::default(),
        &mut Series::default(),
        &mut Series::default(),
    );
    let (s_ja, s_gs, s_lc) = (
        &mut Series::default(),
        &mut Series::default(),
        &mut Series::default(),
    );
    let (m_ja, m_gs) = (&mut Series::default(), &mut Series::default());
    for r in 0..rounds {
        eprintln!("round {}/{rounds} (load {})", r + 1, load_average());
        c_gs.push(Some(chain.master(AlgorithmKind::GaussSeidel)));
        c_raw.push(Some(chain.raw()));
        c_ja.push(Some(chain.master(AlgorithmKind::Jacobi)));
        if let Some(py) = &python {
            let a: Vec<String> = vec![
                "chain".into(),
                dq_fmu.display().to_string(),
                ft_fmu.display().to_string(),
                chain.k.to_string(),
                chain_steps.to_string(),
                chain.h.to_string(),
            ];
            c_lc.push(libcosim(py, &a, chain_steps));
        }
        if let Some(osp) = &osp {
            let (wall, master) = salvage_master(osp, salvage_steps, AlgorithmKind::Jacobi);
            s_ja.push(Some(wall));
            m_ja.push(Some(master));
            let (wall, master) = salvage_master(osp, salvage_steps, AlgorithmKind::GaussSeidel);
            s_gs.push(Some(wall));
            m_gs.push(Some(master));
            if let Some(py) = &python {
                let a: Vec<String> = vec![
                    "system".into(),
                    osp.display().to_string(),
                    salvage_steps.to_string(),
                ];
                s_lc.push(libcosim(py, &a, salvage_steps));
            }
        }
    }
    let load_after = load_average();
    println!(
        "\nsahc-master vs raw FFI vs libcosim: {rounds} interleaved rounds, median (min); load average (1 min) {load_before} before, {load_after} after; {} CPU(s)",
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
    );
    println!("\nchain: Dahlquist -> 14 Feedthrough, h = 1 ms, {chain_steps} steps, per macro step");
    println!("  raw FFI floor (same calls)       {}", us(c_raw));
    println!(
        "  sahc-master Gauss-Seidel         {}   {}x floor",
        us(c_gs),
        ratio(c_gs, c_raw)
    );
    println!(
        "  sahc-master Jacobi               {}   {}x floor",
        us(c_ja),
        ratio(c_ja, c_raw)
    );
    println!(
        "  libcosim (Jacobi, worker pool)   {}   {}x floor",
        us(c_lc),
        ratio(c_lc, c_raw)
    );
    println!(
        "  libcosim / sahc-master: {} (Jacobi), {} (Gauss-Seidel)",
        ratio(c_lc, c_ja),
        ratio(c_lc, c_gs)
    );
    if osp.is_some() {
        println!(
            "\nsalvage system (12 instances, oracle references), h = 5 ms, {stop} s, per base step"
        );
        let rtf = |s: &Series| {
            s.median()
                .map(|v| {
                    format!(
                        "real-time factor {:.0}, {:.2} s wall",
                        0.005 / v,
                        v * salvage_steps as f64
                    )
                })
                .unwrap_or_default()
        };
        println!(
            "  sahc-master Jacobi               {}   {}",
            us(s_ja),
            rtf(s_ja)
        );
        println!(
            "  sahc-master Gauss-Seidel         {}   {}",
            us(s_gs),
            rtf(s_gs)
        );
        println!(
            "  libcosim (Jacobi, worker pool)   {}   {}",
            us(s_lc),
            rtf(s_lc)
        );
        println!(
            "  sahc-master / libcosim: {} (Jacobi), {} (Gauss-Seidel)",
            ratio(s_ja, s_lc),
            ratio(s_gs, s_lc)
        );
        println!(
            "  master's part (the step less the time in fmi2DoStep, from a run with every call timed):"
        );
        println!("    Jacobi                         {}", us(m_ja));
        println!("    Gauss-Seidel                   {}", us(m_gs));
    }
    match oms {
        Some(true) => {
            println!("\nOMSimulator: importable, but its runs are not wired into this bench")
        }
        Some(false) => println!(
            "\nOMSimulator: OMSimPython not importable in {}: not run",
            python.as_deref().unwrap_or("")
        ),
        None => {}
    }
}
