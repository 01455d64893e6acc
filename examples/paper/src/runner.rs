//! Running the cases through the Rust master.
//!
//! 1. [`prepare_systems`] packs each `examples/salvage/<variant>.ssd` with the packaged FMUs into
//!    `<out>/systems/<key>.ssp` (`orchestrator::system::ssp::pack`) and loads it back
//!    (`orchestrator::system::load`) — every case runs from an `.ssp` archive.
//! 2. [`write_sweep`] writes the case list as a master sweep file (`<out>/sweep.toml`, format of
//!    `orchestrator::sweep`), and the run options come from `orchestrator::sweep::expand` of
//!    that file — so `sahc-master sweep <out>/sweep.toml --threads T` re-runs exactly these
//!    cases and records their CSVs.
//! 3. [`run_all`] runs the cases on `threads` threads with the master's parallel case runner
//!    (`orchestrator::sweep::run_in_order`, costliest first), each through
//!    `orchestrator::run::{instantiate, build}` and `Execution::run_until` with a
//!    [`CaseObserver`] that computes the metrics at every base step (the sweep's own case
//!    runs only write CSV files, and peaks and saturation times need every step).

pub use crate::case_result::{variables_to_record, CaseResult, LIGHT_COLUMNS};

use crate::case_result::{has_instance, observer_for};
use crate::cases::{CaseSpec, Variant};
use crate::observer::CaseObserver;
use crate::progress::Progress;
use crate::sweep_file;
use anyhow::{anyhow, Context, Result};
use orchestrator::run::RunOptions;
use orchestrator::slave::Slave;
use orchestrator::system::SystemStructure;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The packed and loaded system of each available variant, and why the others are missing.
pub struct Systems {
    pub loaded: BTreeMap<Variant, (PathBuf, SystemStructure)>,
    pub missing: BTreeMap<Variant, String>,
}

/// Pack and load every variant (one failing variant is recorded in `missing`, not fatal).
pub fn prepare_systems(salvage_dir: &Path, fmu_dir: &Path, out_dir: &Path) -> Result<Systems> {
    let sys_dir = out_dir.join("systems");
    std::fs::create_dir_all(&sys_dir).with_context(|| format!("creating {}", sys_dir.display()))?;
    let mut s = Systems {
        loaded: BTreeMap::new(),
        missing: BTreeMap::new(),
    };
    for v in Variant::ALL {
        let ssd = salvage_dir.join(v.ssd());
        let ssp = sys_dir.join(format!("{}.ssp", v.key()));
        let r = orchestrator::system::ssp::pack(&ssd, fmu_dir, &ssp)
            .map_err(|e| anyhow!("{e}"))
            .and_then(|p| {
                orchestrator::system::load(&p)
                    .map(|sys| (p, sys))
                    .map_err(|e| anyhow!("{e}"))
            });
        match r {
            Ok(x) => {
                s.loaded.insert(v, x);
            }
            Err(e) => {
                s.missing.insert(v, format!("{}: {e:#}", ssd.display()));
            }
        }
    }
    Ok(s)
}

/// Write the cases as a master sweep file `<out>/sweep.toml` and expand it with
/// `orchestrator::sweep::expand`. Returns the run options by case name.
pub fn write_sweep(
    out_dir: &Path,
    systems: &Systems,
    cases: &[CaseSpec],
    step_s: Option<f64>,
) -> Result<BTreeMap<String, RunOptions>> {
    write_sweep_named(out_dir, "sweep.toml", systems, cases, step_s)
}

/// As [`write_sweep`], into `<out>/<file>`.
pub fn write_sweep_named(
    out_dir: &Path,
    file: &str,
    systems: &Systems,
    cases: &[CaseSpec],
    step_s: Option<f64>,
) -> Result<BTreeMap<String, RunOptions>> {
    let mut sf = sweep_file::empty(step_s, "runs", 20);
    for c in cases {
        if let Some((ssp, _)) = systems.loaded.get(&c.variant) {
            sf.cases
                .push(sweep_file::case(out_dir, ssp, c, c.all_sets(), None));
        }
    }
    let path = out_dir.join(file);
    let exp = sweep_file::write_and_expand(&path, &sweep_file::toml_text(&sf)?)?;
    Ok(exp.into_iter().collect())
}

fn read_real(slaves: &mut [Box<dyn Slave>], inst: &str, var: &str) -> Option<f64> {
    let s = slaves.iter_mut().find(|s| s.instance_name() == inst)?;
    let vr = s.model_description().variable(var)?.value_reference;
    let mut v = [f64::NAN];
    s.get_real(&[vr], &mut v).ok()?;
    Some(v[0])
}

/// Run one case from its run options through the master. `progress(simulated_s)` is called
/// every 1000 base steps with the seconds simulated since the last call.
pub fn run_case(
    spec: &CaseSpec,
    sys: &SystemStructure,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> CaseResult {
    let t = Instant::now();
    let r = simulate(spec, sys, opts, progress);
    let wall_s = t.elapsed().as_secs_f64();
    match r {
        Ok((obs, ended)) => CaseResult::ran(spec, &obs, wall_s, ended),
        Err(e) => CaseResult::failed(spec, format!("{e:#}"), wall_s),
    }
}

/// The simulation of [`run_case`]: the observer at the end, and who ended the run early.
fn simulate(
    spec: &CaseSpec,
    sys: &SystemStructure,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(CaseObserver, Option<String>)> {
    let mut opts = opts.clone();
    opts.sets
        .retain(|(i, v, _)| has_instance(sys, &format!("{i}.{v}")));
    let slaves = orchestrator::run::instantiate(sys).map_err(|e| anyhow!("{e}"))?;
    opts.record = Some(variables_to_record(&slaves));
    let (mut exe, stop) =
        orchestrator::run::build(sys, slaves, &opts).map_err(|e| anyhow!("{e}"))?;
    let static_n = read_real(exe.slaves_mut(), "slings", "static_tension").unwrap_or(f64::NAN);
    let h = exe.base_step();
    let mut obs = observer_for(spec, h, static_n);
    let n_end = exe.steps_for(stop).map_err(|e| anyhow!("{e}"))?;
    exe.start_observers(&mut [&mut obs])
        .map_err(|e| anyhow!("{e}"))?;
    let mut last = 0u64;
    let r = exe.run_until(n_end, &mut [&mut obs], None, &mut |n| {
        progress((n - last) as f64 * h);
        last = n;
    });
    let ended = exe
        .terminated()
        .map(|t| format!("{} at t = {} s", t.instance, t.time));
    let term = exe.terminate();
    r.map_err(|e| anyhow!("at t = {:.3} s: {e}", exe.time()))?;
    term.map_err(|e| anyhow!("{e}"))?;
    progress((exe.step_count().max(last) - last) as f64 * h);
    Ok((obs, ended))
}

/// Run every case on `threads` threads with a progress bar (simulated seconds), costliest
/// first, on the master's parallel case runner. Cases whose variant is missing come back with
/// an error. Results in case order.
pub fn run_all(
    cases: &[CaseSpec],
    systems: &Systems,
    opts: &BTreeMap<String, RunOptions>,
    threads: usize,
    quiet: bool,
) -> Vec<CaseResult> {
    let total: f64 = cases
        .iter()
        .filter(|c| systems.loaded.contains_key(&c.variant))
        .map(|c| c.cost())
        .sum();
    let progress = Progress::new(cases.len(), total, quiet);
    // longest first, so that no long case starts last (results stay in case order)
    let mut order: Vec<usize> = (0..cases.len()).collect();
    order.sort_by(|&a, &b| cases[b].cost().total_cmp(&cases[a].cost()).then(a.cmp(&b)));
    let results = orchestrator::sweep::run_in_order(cases, &order, threads, |_, spec| {
        let r = match (systems.loaded.get(&spec.variant), opts.get(&spec.name)) {
            (Some((_, sys)), Some(o)) => {
                run_case(spec, sys, o, &mut |ds| progress.advance(spec, ds))
            }
            _ => CaseResult::system_missing(spec, systems),
        };
        progress.finished(&r);
        r
    });
    progress.finish();
    results
}

/// Prepare the systems, write the sweep file and run `cases`: the whole pipeline of `main`
/// without the report (used by the tests).
pub fn run_specs(
    cases: &[CaseSpec],
    salvage_dir: &Path,
    fmu_dir: &Path,
    out_dir: &Path,
    threads: usize,
    quiet: bool,
) -> Result<(Systems, Vec<CaseResult>)> {
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let systems = prepare_systems(salvage_dir, fmu_dir, out_dir)?;
    let opts = write_sweep(out_dir, &systems, cases, None)?;
    let results = run_all(cases, &systems, &opts, threads, quiet);
    Ok((systems, results))
}
