//! Parameter sweeps: many runs of one or more systems, each case = system + `--set`
//! overrides (+ a seed given to `seed_variables`) + output path. Cases run in parallel on
//! std threads; each is deterministic by its inputs, so `--case-index I` (one case, e.g. one
//! Slurm / Kubernetes job-array task) writes exactly the file the local sweep writes.
//!
//! File format (TOML; JSON with the same keys also accepted):
//! ```toml
//! system = "examples/salvage/OspSystemStructure.xml"  # relative to this file
//! stop = 2000.0
//! step = 0.005
//! algorithm = "gauss-seidel"        # or "jacobi"
//! strong_coupling = false
//! output_dir = "sweep-out"          # default: "<sweep file stem>-out" beside the file
//! record = ["wreck.heave", "wreck.pitch"]   # default: all outputs
//! record_every = 20
//! seed_variables = ["barge.seed"]   # each case's `seed` is set on these
//! [set]                             # overrides common to all cases
//! "barge.hs" = 3.0
//!
//! [[case]]
//! name = "tp12_seed1"               # output: <output_dir>/<name>.csv unless `output` is given
//! seed = 1
//! set = { "barge.tp" = 12.0 }
//! record = ["wreck.heave"]          # optional: this case's own record list
//! ```

use crate::algorithm::{AlgorithmKind, StrongCoupling};
use crate::execution::ExecError;
use crate::observer::atomic::AtomicFile;
use crate::run::{parse_endpoint, parse_set, RunOptions};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// A scalar in a sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Scalar {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
}

impl Scalar {
    fn to_arg(&self) -> String {
        match self {
            Scalar::Bool(b) => b.to_string(),
            Scalar::Int(i) => i.to_string(),
            Scalar::Float(f) => format!("{f:?}"),
            Scalar::Str(s) => s.clone(),
        }
    }
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub name: String,
    pub system: Option<PathBuf>,
    pub seed: Option<i64>,
    #[serde(default)]
    pub set: BTreeMap<String, Scalar>,
    pub output: Option<PathBuf>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub algorithm: Option<String>,
    /// Variables this case records (default: the file's `record`).
    pub record: Option<Vec<String>>,
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    pub system: Option<PathBuf>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub algorithm: Option<String>,
    #[serde(default)]
    pub strong_coupling: bool,
    pub output_dir: Option<PathBuf>,
    pub record: Option<Vec<String>>,
    pub record_every: Option<u64>,
    #[serde(default)]
    pub seed_variables: Vec<String>,
    #[serde(default)]
    pub set: BTreeMap<String, Scalar>,
    #[serde(rename = "case", alias = "cases", default)]
    pub cases: Vec<Case>,
}

/// A sweep file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

/// Read a sweep file (`.toml`, or `.json`).
pub fn read(path: &Path) -> Result<SweepFile, SweepError> {
    let err = |m: String| SweepError::Invalid {
        file: path.display().to_string(),
        message: m,
    };
    let text = crate::input::read_text(path, crate::input::MAX_TEXT_BYTES)
        .map_err(|e| err(e.to_string()))?;
    let sweep: SweepFile = if path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        serde_json::from_str(&text).map_err(|e| err(e.to_string()))?
    } else {
        toml::from_str(&text).map_err(|e| err(e.to_string()))?
    };
    if sweep.cases.is_empty() {
        return Err(err("no [[case]] entries".into()));
    }
    for (i, c) in sweep.cases.iter().enumerate() {
        if sweep.cases[..i].iter().any(|d| d.name == c.name) {
            return Err(err(format!("case name {:?} used twice", c.name)));
        }
        if c.name.is_empty() || c.name.contains('/') || c.name.contains("..") {
            return Err(err(format!(
                "case name {:?}: a plain file name expected",
                c.name
            )));
        }
    }
    Ok(sweep)
}

/// The run options of every case, paths resolved against the sweep file's directory.
pub fn expand(path: &Path, sweep: &SweepFile) -> Result<Vec<(String, RunOptions)>, SweepError> {
    let err = |m: String| SweepError::Invalid {
        file: path.display().to_string(),
        message: m,
    };
    let base = path.parent().map(|p| p.to_path_buf()).unwrap_or_default();
    let rel = |p: &Path| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        }
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    if let Some(d) = &sweep.output_dir {
        if d.components().any(|c| c == std::path::Component::ParentDir) {
            return Err(err(format!(
                "output_dir {}: a path without .. expected",
                d.display()
            )));
        }
    }
    let out_dir = sweep
        .output_dir
        .as_deref()
        .map(rel)
        .unwrap_or_else(|| base.join(format!("{stem}-out")));
    let record = match &sweep.record {
        None => None,
        Some(list) => Some(
            list.iter()
                .map(|s| parse_endpoint(s))
                .collect::<Result<Vec<_>, _>>()
                .map_err(err)?,
        ),
    };
    let mut out = Vec::with_capacity(sweep.cases.len());
    for c in &sweep.cases {
        let system = c
            .system
            .as_deref()
            .or(sweep.system.as_deref())
            .ok_or_else(|| err(format!("case {}: no system", c.name)))?;
        // A case's own `output` is relative to the output directory and stays inside it.
        if let Some(p) = &c.output {
            if !crate::outputs::stays_inside(p) {
                return Err(err(format!(
                    "case {}: output {}: a relative path without .. expected (inside output_dir)",
                    c.name,
                    p.display()
                )));
            }
        }
        let output = c
            .output
            .as_deref()
            .map(|p| out_dir.join(p))
            .unwrap_or_else(|| out_dir.join(format!("{}.csv", c.name)));
        let mut o = RunOptions::new(rel(system), output);
        o.stop = c.stop.or(sweep.stop);
        o.step = c.step.or(sweep.step);
        let alg = c.algorithm.as_ref().or(sweep.algorithm.as_ref());
        o.algorithm = match alg {
            Some(a) => Some(
                a.parse::<AlgorithmKind>()
                    .map_err(|e| err(format!("case {}: {e}", c.name)))?,
            ),
            None => None,
        };
        o.strong_coupling = StrongCoupling {
            enabled: sweep.strong_coupling,
            ..StrongCoupling::default()
        };
        o.record = match &c.record {
            Some(list) => Some(
                list.iter()
                    .map(|s| parse_endpoint(s))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| err(format!("case {}: record: {e}", c.name)))?,
            ),
            None => record.clone(),
        };
        o.record_every = sweep.record_every.unwrap_or(1);
        let mut sets: BTreeMap<String, String> = BTreeMap::new();
        for (k, v) in &sweep.set {
            sets.insert(k.clone(), v.to_arg());
        }
        if let Some(seed) = c.seed {
            for v in &sweep.seed_variables {
                sets.insert(v.clone(), seed.to_string());
            }
        }
        for (k, v) in &c.set {
            sets.insert(k.clone(), v.to_arg());
        }
        for (k, v) in sets {
            o.sets.push(
                parse_set(&format!("{k}={v}")).map_err(|e| err(format!("case {}: {e}", c.name)))?,
            );
        }
        out.push((c.name.clone(), o));
    }
    crate::outputs::check_sweep(path, &out_dir, &out).map_err(err)?;
    Ok(out)
}

/// Outcome of one case.
#[derive(Debug, Serialize)]
pub struct CaseResult {
    pub name: String,
    pub output: PathBuf,
    pub ok: bool,
    pub input_error: bool,
    pub error: Option<String>,
    pub wall_s: f64,
    /// The case ran to where a slave asked to end the simulation: "terminated by the
    /// model", a success (`ok`), not a failure.
    pub terminated_by_model: Option<crate::algorithm::Termination>,
}

impl CaseResult {
    /// `"; terminated by the model: <instance> at t = <time> s"` or empty.
    pub fn termination_note(&self) -> String {
        match &self.terminated_by_model {
            Some(t) => format!(
                "; terminated by the model: {} at t = {} s",
                t.instance, t.time
            ),
            None => String::new(),
        }
    }
}

/// Run every case on `threads` threads (in case order per thread pick-up; results in case
/// order). Output directories are created.
pub fn run_all(cases: &[(String, RunOptions)], threads: usize) -> Vec<CaseResult> {
    let order: Vec<usize> = (0..cases.len()).collect();
    run_in_order(cases, &order, threads, |_, (name, opts)| {
        run_case(name, opts)
    })
}

/// The parallel case runner: `run(i, &items[i])` for the items `order` names (indices into
/// `items`, each once; the threads take them in that order, so the costliest can go first),
/// on `threads` threads (at least one, at most one per item). Results in item order: the
/// result of `items[i]` comes before that of `items[j]` for `i < j`; an item `order` does not
/// name has none.
pub fn run_in_order<T: Sync, R: Send>(
    items: &[T],
    order: &[usize],
    threads: usize,
    run: impl Fn(usize, &T) -> R + Sync,
) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads.max(1).min(items.len().max(1)) {
            s.spawn(|| {
                while let Some(&i) = order.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let Some(item) = items.get(i) else {
                        continue;
                    };
                    let r = run(i, item);
                    if let Ok(mut v) = results.lock() {
                        if let Some(slot) = v.get_mut(i) {
                            *slot = Some(r);
                        }
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

/// Run one case.
pub fn run_case(name: &str, opts: &RunOptions) -> CaseResult {
    let t = std::time::Instant::now();
    if let Some(d) = opts.output.parent() {
        let _ = std::fs::create_dir_all(d);
    }
    let r: Result<_, ExecError> = crate::run::run(opts, &mut |_, _| {});
    CaseResult {
        name: name.to_string(),
        output: opts.output.clone(),
        ok: r.is_ok(),
        input_error: r.as_ref().err().is_some_and(|e| e.is_input_error()),
        terminated_by_model: r.as_ref().ok().and_then(|s| s.terminated_by_model.clone()),
        error: r.err().map(|e| e.to_string()),
        wall_s: t.elapsed().as_secs_f64(),
    }
}

/// Write the JSON summary of the results (atomically), as [`crate::gather`] writes it: no wall
/// times, outputs relative to the summary's folder.
pub fn write_summary(
    path: &Path,
    results: &[CaseResult],
) -> Result<(), crate::observer::ObserverError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    AtomicFile::write_all(path, &crate::gather::summary_bytes(dir, results))
}

/// The case index from `--case-index`: a number, or `env` for `SLURM_ARRAY_TASK_ID` /
/// `JOB_COMPLETION_INDEX` (Kubernetes indexed jobs).
pub fn case_index(arg: &str) -> Result<usize, String> {
    if arg == "env" {
        for var in ["SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"] {
            if let Ok(v) = std::env::var(var) {
                return v
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| format!("{var}={v:?}: a case index (0, 1, ...) expected"));
            }
        }
        return Err(
            "--case-index env: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set".into(),
        );
    }
    arg.parse::<usize>()
        .map_err(|_| format!("--case-index {arg:?}: a number or `env` expected"))
}

/// Directory of a results summary for a sweep file.
pub fn summary_path(cases: &[(String, RunOptions)]) -> Option<PathBuf> {
    cases
        .first()
        .and_then(|(_, o)| o.output.parent().map(|d| d.join("sweep-summary.json")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_runner_returns_results_in_item_order_whatever_the_pick_up_order() {
        let items: Vec<u64> = (0..20).collect();
        let order: Vec<usize> = (0..20).rev().collect();
        for threads in [1, 3, 64] {
            let r = run_in_order(&items, &order, threads, |i, x| (i, x * x));
            assert_eq!(r, (0..20).map(|i| (i as usize, i * i)).collect::<Vec<_>>());
        }
    }

    #[test]
    fn sweep_runner_on_one_thread_takes_the_items_in_the_given_order() {
        let items = ["a", "b", "c", "d"];
        let seen = Mutex::new(Vec::new());
        run_in_order(&items, &[2, 0, 3, 1], 1, |i, _| {
            if let Ok(mut s) = seen.lock() {
                s.push(i);
            }
        });
        assert_eq!(seen.into_inner().unwrap(), vec![2, 0, 3, 1]);
    }

    #[test]
    fn sweep_runner_skips_items_the_order_does_not_name_and_indices_out_of_range() {
        let items = [10, 20, 30];
        assert_eq!(run_in_order(&items, &[2, 7, 0], 2, |_, x| *x), vec![10, 30]);
        assert!(run_in_order(&items, &[], 2, |_, x| *x).is_empty());
    }
}
