//! Running the cases through the Rust master.
//!
//! 1. [`prepare_systems`] packs each `examples/salvage/<variant>.ssd` with the packaged FMUs into
//!    `<out>/systems/<key>.ssp` (`orchestrator::system::ssp::pack`) and loads it back
//!    (`orchestrator::system::load`) — every case runs from an `.ssp` archive.
//! 2. [`write_sweep`] writes the case list as a master sweep file (`<out>/sweep.toml`, format of
//!    `orchestrator::sweep`), and the run options come from `orchestrator::sweep::expand` of
//!    that file — so `sahc-master sweep <out>/sweep.toml --threads T` re-runs exactly these
//!    cases and records their CSVs.
//! 3. [`run_all`] runs the cases on `threads` threads (the pattern of `sweep::run_all`), each
//!    through `orchestrator::run::{instantiate, build}` and `Execution::run_until` with a
//!    [`CaseObserver`] that computes the metrics at every base step (the sweep's own runner
//!    only writes CSV files, and peaks and saturation times need every step).

use crate::cases::{CaseSpec, Variant};
use crate::observer::{CaseMetrics, CaseObserver};
use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use orchestrator::run::RunOptions;
use orchestrator::slave::Slave;
use orchestrator::sweep::{Case, Scalar, SweepFile};
use orchestrator::system::SystemStructure;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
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

fn scalar(v: &str) -> Scalar {
    if let Ok(i) = v.parse::<i64>() {
        Scalar::Int(i)
    } else if let Ok(x) = v.parse::<f64>() {
        Scalar::Float(x)
    } else {
        Scalar::Str(v.to_string())
    }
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
    let mut sf = SweepFile {
        system: None,
        stop: None,
        step: step_s,
        algorithm: None,
        strong_coupling: false,
        output_dir: Some(PathBuf::from("runs")),
        record: None,
        record_every: Some(20),
        seed_variables: Vec::new(),
        set: BTreeMap::new(),
        cases: Vec::new(),
    };
    for c in cases {
        let Some((ssp, _)) = systems.loaded.get(&c.variant) else {
            continue;
        };
        let rel = ssp
            .strip_prefix(out_dir)
            .map(|p| p.to_path_buf())
            .unwrap_or_else(|_| ssp.clone());
        sf.cases.push(Case {
            name: c.name.clone(),
            system: Some(rel),
            seed: None,
            set: c
                .all_sets()
                .into_iter()
                .map(|(k, v)| (k, scalar(&v)))
                .collect(),
            output: None,
            stop: Some(c.stop_s),
            step: None,
            algorithm: None,
            record: None,
        });
    }
    let path = out_dir.join(file);
    let text = toml_of(&sf)?;
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    let back = orchestrator::sweep::read(&path).map_err(|e| anyhow!("{e}"))?;
    let exp = orchestrator::sweep::expand(&path, &back).map_err(|e| anyhow!("{e}"))?;
    Ok(exp.into_iter().collect())
}

/// TOML text of a sweep file (hand-written: the workspace has no TOML serializer dependency
/// in this crate; keys and values are plain).
fn toml_of(sf: &SweepFile) -> Result<String> {
    use std::fmt::Write;
    let q = |s: &str| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""));
    let sc = |v: &Scalar| match v {
        Scalar::Bool(b) => b.to_string(),
        Scalar::Int(i) => i.to_string(),
        Scalar::Float(f) => format!("{f:?}"),
        Scalar::Str(s) => q(s),
    };
    let mut t = String::new();
    writeln!(
        t,
        "# Cases of the paper reproduction (examples/paper). Re-run and record CSVs with:"
    )?;
    writeln!(t, "#   sahc-master sweep sweep.toml --threads 2")?;
    if let Some(h) = sf.step {
        writeln!(t, "step = {h:?}")?;
    }
    if let Some(d) = &sf.output_dir {
        writeln!(t, "output_dir = {}", q(&d.display().to_string()))?;
    }
    if let Some(k) = sf.record_every {
        writeln!(t, "record_every = {k}")?;
    }
    for c in &sf.cases {
        writeln!(t, "\n[[case]]\nname = {}", q(&c.name))?;
        if let Some(s) = &c.system {
            writeln!(t, "system = {}", q(&s.display().to_string()))?;
        }
        if let Some(s) = c.stop {
            writeln!(t, "stop = {s:?}")?;
        }
        let sets: Vec<String> = c
            .set
            .iter()
            .map(|(k, v)| format!("{} = {}", q(k), sc(v)))
            .collect();
        writeln!(t, "set = {{ {} }}", sets.join(", "))?;
    }
    Ok(t)
}

/// Columns every case keeps at 0.1 s (the rest only for `keep_series` cases).
pub const LIGHT_COLUMNS: [&str; 12] = [
    "wreck.heave",
    "wreck.pitch",
    "barge.heave",
    "barge.pitch",
    "barge.heave_oracle",
    "barge.pitch_oracle",
    "sensor.heave_filtered",
    "sensor.pitch_filtered",
    "sensor.heave_noisy",
    "sensor.pitch_noisy",
    "predictor.heave_pred",
    "predictor.pitch_pred",
];

/// The outcome of one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseResult {
    pub spec: CaseSpec,
    pub metrics: Option<CaseMetrics>,
    pub error: Option<String>,
    pub wall_s: f64,
    /// "terminated by the model": a slave asked to end the simulation
    /// (`fmi2Discard` with `fmi2Terminated`) at this instance and time; the case is kept
    /// (metrics over the time simulated), not failed.
    pub terminated_by_model: Option<String>,
    /// Decimated series (0.1 s): time and named columns (all for `keep_series`, else
    /// [`LIGHT_COLUMNS`]).
    #[serde(skip)]
    pub series_t: Vec<f64>,
    #[serde(skip)]
    pub series: BTreeMap<String, Vec<f64>>,
}

/// The variables a case records for [`CaseObserver`] (those of its system's instances).
pub fn variables_to_record(slaves: &[Box<dyn Slave>]) -> Vec<(String, String)> {
    let mut rec = Vec::new();
    for s in slaves {
        let inst = s.instance_name().to_string();
        let md = s.model_description();
        let wanted: Vec<String> = match inst.as_str() {
            "wreck" => vec!["heave".into(), "pitch".into()],
            "barge" => vec![
                "heave".into(),
                "pitch".into(),
                "heave_oracle".into(),
                "pitch_oracle".into(),
            ],
            "slings" => (1..=9)
                .flat_map(|i| [format!("sling[{i}].tension"), format!("sling[{i}].slack")])
                .collect(),
            "sensor" => vec![
                "heave_filtered".into(),
                "pitch_filtered".into(),
                "heave_noisy".into(),
                "pitch_noisy".into(),
            ],
            "predictor" => vec!["heave_pred".into(), "pitch_pred".into()],
            i if i.starts_with("sahc_") => vec![
                "x_c".into(),
                "x_ref".into(),
                "power".into(),
                "stroke_saturated".into(),
                "valve_saturated".into(),
            ],
            _ => vec![],
        };
        for v in wanted {
            if md
                .variable(&v)
                .is_some_and(|sv| sv.kind.var_type() != modeldesc::VarType::String)
            {
                rec.push((inst.clone(), v));
            }
        }
    }
    rec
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
    let r = (|| -> Result<(CaseObserver, Option<String>)> {
        let present = |k: &str| {
            k.split_once('.')
                .is_some_and(|(i, _)| sys.components.iter().any(|c| c.name == i))
        };
        let mut opts = opts.clone();
        opts.sets.retain(|(i, v, _)| present(&format!("{i}.{v}")));
        let slaves = orchestrator::run::instantiate(sys).map_err(|e| anyhow!("{e}"))?;
        opts.record = Some(variables_to_record(&slaves));
        let (mut exe, stop) =
            orchestrator::run::build(sys, slaves, &opts).map_err(|e| anyhow!("{e}"))?;
        let static_n = read_real(exe.slaves_mut(), "slings", "static_tension").unwrap_or(f64::NAN);
        let h = exe.base_step();
        let every = ((0.1 / h).round() as u64).max(1);
        // every case keeps the light columns (motions, measurement, prediction); headline cases all
        let keep = if spec.keep_series {
            None
        } else {
            Some(LIGHT_COLUMNS.iter().map(|s| s.to_string()).collect())
        };
        let mut obs = CaseObserver::new(spec.warmup_s, every, static_n, keep);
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
    })();
    let wall_s = t.elapsed().as_secs_f64();
    match r {
        Ok((obs, ended)) => {
            let mut series = BTreeMap::new();
            for c in obs.kept_columns() {
                if let Some(v) = obs.column(&c) {
                    series.insert(c, v);
                }
            }
            CaseResult {
                spec: spec.clone(),
                metrics: Some(obs.metrics()),
                error: None,
                wall_s,
                terminated_by_model: ended,
                series_t: obs.series_t.clone(),
                series,
            }
        }
        Err(e) => CaseResult {
            spec: spec.clone(),
            metrics: None,
            error: Some(format!("{e:#}")),
            wall_s,
            terminated_by_model: None,
            series_t: Vec::new(),
            series: BTreeMap::new(),
        },
    }
}

/// Run every case on `threads` threads with a progress bar (simulated seconds). Cases whose
/// variant is missing come back with an error. Results in case order.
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
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total.round() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} s ({eta} left) {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let done = AtomicUsize::new(0);
    let next = AtomicUsize::new(0);
    let t_start = Instant::now();
    // longest first, so that no long case starts last (results stay in case order)
    let mut order: Vec<usize> = (0..cases.len()).collect();
    order.sort_by(|&a, &b| cases[b].cost().total_cmp(&cases[a].cost()).then(a.cmp(&b)));
    let results: Mutex<Vec<Option<CaseResult>>> =
        Mutex::new((0..cases.len()).map(|_| None).collect());
    let acc = Mutex::new(0.0f64);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1).min(cases.len().max(1)) {
            s.spawn(|| loop {
                let Some(&i) = order.get(next.fetch_add(1, Ordering::SeqCst)) else {
                    break;
                };
                let Some(spec) = cases.get(i) else { break };
                let r = match (systems.loaded.get(&spec.variant), opts.get(&spec.name)) {
                    (Some((_, sys)), Some(o)) => run_case(spec, sys, o, &mut |ds| {
                        if let Ok(mut a) = acc.lock() {
                            *a += ds * spec.cost() / spec.stop_s.max(1e-9);
                            bar.set_position(a.round() as u64);
                        }
                    }),
                    _ => CaseResult {
                        spec: spec.clone(),
                        metrics: None,
                        error: Some(
                            systems
                                .missing
                                .get(&spec.variant)
                                .cloned()
                                .unwrap_or_else(|| "system not available".into()),
                        ),
                        wall_s: 0.0,
                        terminated_by_model: None,
                        series_t: Vec::new(),
                        series: BTreeMap::new(),
                    },
                };
                let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                let status = match (&r.error, &r.terminated_by_model) {
                    (None, None) => format!("{} ({:.1} s)", spec.name, r.wall_s),
                    (None, Some(t)) => format!(
                        "{} ({:.1} s, terminated by the model: {t})",
                        spec.name, r.wall_s
                    ),
                    (Some(e), _) => format!(
                        "{} FAILED: {}",
                        spec.name,
                        e.chars().take(120).collect::<String>()
                    ),
                };
                bar.set_message(format!("{k}/{} cases; last {status}", cases.len()));
                if bar.is_hidden() && !quiet {
                    // no terminal (log file, CI): one line per case instead of the bar
                    let done_s = acc.lock().map(|a| *a).unwrap_or(0.0);
                    eprintln!(
                        "[{:>6.1} s] {k}/{} cases, {:.0}/{:.0} full-system s: {status}",
                        t_start.elapsed().as_secs_f64(),
                        cases.len(),
                        done_s,
                        total
                    );
                } else if r.error.is_some() {
                    bar.println(format!("case {status}"));
                }
                if let Ok(mut v) = results.lock() {
                    if let Some(slot) = v.get_mut(i) {
                        *slot = Some(r);
                    }
                }
            });
        }
    });
    bar.finish();
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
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
