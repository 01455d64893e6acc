//! One recorded run of a system file: load the structure ([`crate::system::load`]), load each
//! FMU once and instantiate it per component, check the structure against the model
//! descriptions ([`crate::system::check`]), apply parameters and `--set` overrides, run with
//! the chosen algorithm, write the CSV and `<output>.stats.json` atomically, and optionally
//! write or restart from a checkpoint.

use crate::algorithm::{AlgorithmConfig, AlgorithmKind, StepTiming, StrongCoupling};
use crate::execution::{ExecError, Execution, InitTransfer, Recording};
use crate::fmu::{FmuLibrary, LogSettings, LogWriter};
use crate::observer::csv::CsvRecorder;
use crate::observer::stats::RunStats;
use crate::slave::Slave;
use crate::system::{SystemStructure, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options of one run (the CLI's `run` arguments).
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// `.ssp`, `.ssd` or `OspSystemStructure.xml`.
    pub system: PathBuf,
    /// Stop time [s] (default: the system's, else an error).
    pub stop: Option<f64>,
    /// Base communication step [s] (default: the system's, else an error).
    pub step: Option<f64>,
    /// Start time [s] (default: the system's, else 0).
    pub start: Option<f64>,
    /// Algorithm (default: the system's, else Gauss–Seidel).
    pub algorithm: Option<AlgorithmKind>,
    pub strong_coupling: StrongCoupling,
    /// `--set instance.variable=value` overrides, applied after the system's values.
    pub sets: Vec<(String, String, String)>,
    pub output: PathBuf,
    /// Variables to record (`None` = all outputs).
    pub record: Option<Vec<(String, String)>>,
    /// Record every k-th base step.
    pub record_every: u64,
    /// Write a checkpoint at this time [s] to `checkpoint_file`.
    pub checkpoint_at: Option<f64>,
    pub checkpoint_file: Option<PathBuf>,
    /// Restart from this checkpoint.
    pub restart: Option<PathBuf>,
    /// When connected inputs get their initial values (default: after initialization).
    pub init_transfer: InitTransfer,
    /// FMU logging (default off).
    pub log: LogOptions,
    /// Which `do_step` calls are timed for the statistics.
    pub step_timing: StepTiming,
}

/// FMU logging of a run (the CLI's `--log [categories]` and `--log-file`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LogOptions {
    /// Create the instances with logging on (`loggingOn = fmi2True`).
    pub enabled: bool,
    /// Switch on only these categories (`fmi2SetDebugLogging`); empty: all.
    pub categories: Vec<String>,
    /// Write the messages to this file instead of stderr.
    pub file: Option<PathBuf>,
}

impl LogOptions {
    /// The settings the instances are created with; opens (truncates) the log file.
    pub fn settings(&self) -> Result<LogSettings, ExecError> {
        if !self.enabled {
            return Ok(LogSettings::default());
        }
        let writer: LogWriter = match &self.file {
            None => std::sync::Arc::new(std::sync::Mutex::new(std::io::stderr())),
            Some(f) => {
                let w = std::fs::File::create(f).map_err(|e| {
                    ExecError::Input(format!("log file {}: cannot create: {e}", f.display()))
                })?;
                std::sync::Arc::new(std::sync::Mutex::new(std::io::LineWriter::new(w)))
            }
        };
        Ok(LogSettings {
            enabled: true,
            categories: self.categories.clone(),
            writer: Some(writer),
        })
    }
}

impl RunOptions {
    /// Defaults for `system` → `output`.
    pub fn new(system: impl Into<PathBuf>, output: impl Into<PathBuf>) -> RunOptions {
        RunOptions {
            system: system.into(),
            stop: None,
            step: None,
            start: None,
            algorithm: None,
            strong_coupling: StrongCoupling::default(),
            sets: Vec::new(),
            output: output.into(),
            record: None,
            record_every: 1,
            checkpoint_at: None,
            checkpoint_file: None,
            restart: None,
            init_transfer: InitTransfer::default(),
            log: LogOptions::default(),
            step_timing: StepTiming::default(),
        }
    }
}

/// Split `instance.variable=value` (the variable may contain dots and brackets; the
/// instance name is everything before the first dot).
pub fn parse_set(s: &str) -> Result<(String, String, String), String> {
    let (lhs, value) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {s:?}: instance.variable=value expected (no '=')"))?;
    let (inst, var) = parse_endpoint(lhs.trim()).map_err(|e| format!("--set {s:?}: {e}"))?;
    Ok((inst, var, value.trim().to_string()))
}

/// Split `instance.variable`.
pub fn parse_endpoint(s: &str) -> Result<(String, String), String> {
    match s.split_once('.') {
        Some((i, v)) if !i.is_empty() && !v.is_empty() => Ok((i.to_string(), v.to_string())),
        _ => Err(format!("{s:?}: instance.variable expected")),
    }
}

/// Load each distinct FMU once and instantiate every component from it.
pub fn instantiate(sys: &SystemStructure) -> Result<Vec<Box<dyn Slave>>, ExecError> {
    instantiate_cached(sys, &mut BTreeMap::new())
}

/// [`instantiate`] with a cache of loaded libraries (by `.fmu` path) that outlives the call:
/// later executions reuse the unpacked FMUs.
pub fn instantiate_cached(
    sys: &SystemStructure,
    libs: &mut BTreeMap<PathBuf, Arc<FmuLibrary>>,
) -> Result<Vec<Box<dyn Slave>>, ExecError> {
    instantiate_logged(sys, libs, &LogSettings::default())
}

/// [`instantiate_cached`] with the given log settings for every instance.
pub fn instantiate_logged(
    sys: &SystemStructure,
    libs: &mut BTreeMap<PathBuf, Arc<FmuLibrary>>,
    log: &LogSettings,
) -> Result<Vec<Box<dyn Slave>>, ExecError> {
    let mut slaves: Vec<Box<dyn Slave>> = Vec::with_capacity(sys.components.len());
    for c in &sys.components {
        let lib = match libs.get(&c.fmu) {
            Some(l) => l.clone(),
            None => {
                let l = FmuLibrary::load(&c.fmu)
                    .map_err(|e| ExecError::Input(format!("component {}: {e}", c.name)))?;
                libs.insert(c.fmu.clone(), l.clone());
                l
            }
        };
        let s = lib
            .instantiate_logged(&c.name, log)
            .map_err(|e| ExecError::Input(e.to_string()))?;
        slaves.push(Box::new(s));
    }
    Ok(slaves)
}

/// Build an execution for `sys` from already created slaves (FMUs or mocks), check the
/// structure, and initialize it with the system's values and `sets`.
pub fn build(
    sys: &SystemStructure,
    slaves: Vec<Box<dyn Slave>>,
    opts: &RunOptions,
) -> Result<(Execution, f64), ExecError> {
    let mds: Vec<(String, modeldesc::ModelDescription)> = slaves
        .iter()
        .map(|s| (s.instance_name().to_string(), s.model_description().clone()))
        .collect();
    crate::system::check(sys, &mds).map_err(|e| ExecError::Input(e.to_string()))?;
    let h = opts.step.or(sys.base_step).ok_or_else(|| {
        ExecError::Input(format!(
            "{}: no base step in the system file; give --step",
            sys.source.display()
        ))
    })?;
    let t0 = opts.start.or(sys.start_time).unwrap_or(0.0);
    let stop = opts.stop.or(sys.stop_time).ok_or_else(|| {
        ExecError::Input(format!(
            "{}: no stop time in the system file; give --stop",
            sys.source.display()
        ))
    })?;
    if !(stop >= t0) || !stop.is_finite() {
        return Err(ExecError::Input(format!(
            "stop time {stop} s: a finite time after the start {t0} s expected"
        )));
    }
    let kind = match opts.algorithm {
        Some(k) => k,
        None => match &sys.algorithm {
            Some(a) => a
                .parse()
                .map_err(|e: String| ExecError::Input(format!("{}: {e}", sys.source.display())))?,
            None => AlgorithmKind::GaussSeidel,
        },
    };
    let config = AlgorithmConfig {
        kind,
        strong_coupling: opts.strong_coupling.clone(),
    };
    let dec: Vec<u32> = sys.components.iter().map(|c| c.decimation.max(1)).collect();
    let recording = match &opts.record {
        None => Recording::AllOutputs,
        Some(v) => Recording::Variables(v.clone()),
    };
    // a structural error of the algorithm (an algebraic loop) is bad input: name the file
    let mut exe = Execution::new(slaves, dec, &sys.connections, config, t0, h, &recording)
        .map_err(|e| match e {
            ExecError::Algorithm(_) if e.is_input_error() => {
                ExecError::Input(format!("{}: {e}", sys.source.display()))
            }
            e => e,
        })?;
    let mut values: Vec<(String, String, Value)> = Vec::new();
    for c in &sys.components {
        for (var, v) in &c.parameters {
            values.push((c.name.clone(), var.clone(), v.clone()));
        }
    }
    for (i, v, x) in &opts.sets {
        values.push((i.clone(), v.clone(), Value::String(x.clone())));
    }
    exe.set_init_transfer(opts.init_transfer);
    exe.set_step_timing(opts.step_timing);
    exe.initialize(&values, Some(stop))?;
    Ok((exe, stop))
}

/// Run `opts` end to end: load, build, (restart), run, write results. `progress(t, stop)`
/// is called now and then.
pub fn run(opts: &RunOptions, progress: &mut dyn FnMut(f64, f64)) -> Result<RunStats, ExecError> {
    let sys = crate::system::load(&opts.system).map_err(|e| ExecError::Input(e.to_string()))?;
    let log = opts.log.settings()?;
    let slaves = instantiate_logged(&sys, &mut BTreeMap::new(), &log)?;
    run_system(&sys, slaves, opts, progress)
}

/// [`run`] for a structure already loaded and slaves already created.
pub fn run_system(
    sys: &SystemStructure,
    slaves: Vec<Box<dyn Slave>>,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<RunStats, ExecError> {
    crate::outputs::check_run(opts).map_err(ExecError::Input)?;
    let (mut exe, stop) = build(sys, slaves, opts)?;
    let n_end = exe.steps_for(stop)?;
    if let Some(r) = &opts.restart {
        exe.restore_checkpoint(r)?;
        if exe.step_count() > n_end {
            return Err(ExecError::Checkpoint {
                file: r.display().to_string(),
                message: format!(
                    "written at step {} (t = {} s), beyond the stop time {stop} s (step {n_end})",
                    exe.step_count(),
                    exe.time()
                ),
            });
        }
    }
    let ck = match (opts.checkpoint_at, &opts.checkpoint_file) {
        (Some(t), Some(f)) => {
            let nc = exe.steps_for(t)?;
            if nc > n_end || nc < exe.step_count() {
                return Err(ExecError::Input(format!(
                    "--checkpoint-at {t} s: expected a time between {} s and the stop time {stop} s",
                    exe.time()
                )));
            }
            Some((nc, f.as_path()))
        }
        (Some(_), None) => {
            return Err(ExecError::Input(
                "--checkpoint-at needs --checkpoint-file".into(),
            ))
        }
        (None, Some(f)) => Some((n_end, f.as_path())),
        (None, None) => None,
    };
    let mut rec = CsvRecorder::create(&opts.output, opts.record_every)?;
    let stats_file = RunStats::path_for(&opts.output);
    let h = exe.base_step();
    let t0 = exe.time() - exe.step_count() as f64 * h;
    let mut prog = |n: u64| progress(t0 + n as f64 * h, stop);
    let r = exe.run_recorded(n_end, &mut rec, Some(&stats_file), ck, &mut prog);
    let term = exe.terminate();
    let stats = r?;
    term?;
    Ok(stats)
}

/// Write `output` if the path's directory exists (helper for messages).
pub fn output_dir_ok(p: &Path) -> bool {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.is_dir(),
        _ => true,
    }
}
