//! The study on a cluster: the cases as a master sweep file that records, at every base step,
//! exactly the columns [`crate::observer::CaseObserver`] reads (`sahc-master slurm submit` runs
//! it as a job array, `sahc-master sweep gather` checks and merges it), and the results built
//! back from the gathered CSV files.
//!
//! A local case feeds the observer in the master's process; a cluster case writes the same rows
//! to its CSV (`{:?}` numbers: shortest round-trip form, re-read bit for bit) and
//! [`results_from_gathered`] replays them into the same observer. The metrics, and so
//! `summary.json`, are the local run's (wall times aside).
//!
//! The second phase (`beyond_*`) depends on the first phase's results, so it is not in the
//! written sweep.

use crate::case_result::{has_instance, observer_for, variables_to_record, CaseResult};
use crate::cases::{CaseSpec, Variant};
use crate::observer::CaseObserver;
use crate::runner::Systems;
use crate::sweep_file;
use anyhow::{anyhow, bail, Context, Result};
use orchestrator::gather::Gathered;
use orchestrator::observer::Observer;
use orchestrator::system::SystemStructure;
use std::collections::btree_map::Entry;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// File name of the cluster sweep in the results folder.
pub const SWEEP_FILE: &str = "sweep_cluster.toml";
/// Its output folder (relative to the results folder): what `sweep gather` is given.
pub const RUNS_DIR: &str = "cluster-runs";
/// The static top tension, recorded as an extra column (the local run reads it once).
const STATIC_TENSION: &str = "slings.static_tension";

/// Write the cases (those whose system is available) as `<out>/sweep_cluster.toml`: one case
/// per spec, the overrides the case's system has, every base step recorded (the observer's
/// columns and the static tension). Returns the file and the number of cases.
pub fn write_cluster_sweep(
    out_dir: &Path,
    systems: &Systems,
    cases: &[CaseSpec],
    step_s: Option<f64>,
) -> Result<(PathBuf, usize)> {
    let mut columns: BTreeMap<Variant, Vec<String>> = BTreeMap::new();
    let mut sf = sweep_file::empty(step_s, RUNS_DIR, 1);
    for c in cases {
        let Some((ssp, sys)) = systems.loaded.get(&c.variant) else {
            continue;
        };
        if let Entry::Vacant(slot) = columns.entry(c.variant) {
            slot.insert(recorded_columns(ssp, sys)?);
        }
        let sets = c
            .all_sets()
            .into_iter()
            .filter(|(k, _)| has_instance(sys, k))
            .collect();
        let record = columns.get(&c.variant).cloned();
        sf.cases
            .push(sweep_file::case(out_dir, ssp, c, sets, record));
    }
    if sf.cases.is_empty() {
        bail!("no case has its system available; nothing to write");
    }
    let path = out_dir.join(SWEEP_FILE);
    let text = format!(
        "# Cases of the paper reproduction (examples/paper) for a cluster: every base step of the\n\
         # columns the metrics need. Submit, wait, gather, then build the report:\n\
         #   sahc-master slurm submit {SWEEP_FILE}\n\
         #   sahc-master slurm wait <job> && sahc-master sweep gather {RUNS_DIR}\n\
         #   paper --out <this folder> --from-gathered <the same case options>\n\n{}",
        toml::to_string(&sf).context("writing the sweep as TOML")?
    );
    sweep_file::write_and_expand(&path, &text)?;
    Ok((path, sf.cases.len()))
}

/// The columns a case on `sys` records: the observer's variables, then the static tension
/// where the system has slings.
fn recorded_columns(ssp: &Path, sys: &SystemStructure) -> Result<Vec<String>> {
    let slaves =
        orchestrator::run::instantiate(sys).map_err(|e| anyhow!("{}: {e}", ssp.display()))?;
    let mut rec: Vec<String> = variables_to_record(&slaves)
        .into_iter()
        .map(|(i, v)| format!("{i}.{v}"))
        .collect();
    if sys.components.iter().any(|c| c.name == "slings") {
        rec.push(STATIC_TENSION.into());
    }
    Ok(rec)
}

/// Numbers of one CSV line (`{:?}` form, as the master's recorder writes them).
fn parse_row(line: &str, file: &Path, lineno: usize) -> Result<Vec<f64>> {
    line.split(',')
        .map(|w| {
            w.parse::<f64>()
                .map_err(|_| anyhow!("{}:{lineno}: {w:?}: a number expected", file.display()))
        })
        .collect()
}

/// Replay one case's CSV into a [`CaseObserver`], as the local run feeds it.
fn replay(spec: &CaseSpec, csv: &Path, h: f64) -> Result<CaseObserver> {
    let text =
        std::fs::read_to_string(csv).with_context(|| format!("reading {}", csv.display()))?;
    let mut lines = text.lines();
    let header = lines
        .next()
        .ok_or_else(|| anyhow!("{}: empty", csv.display()))?;
    let cols: Vec<String> = header
        .split(',')
        .map(|c| c.trim_matches('"').replace("\"\"", "\""))
        .collect();
    if cols.first().map(String::as_str) != Some("time") {
        bail!(
            "{}: header `time, ...` expected (a CSV of {SWEEP_FILE}), found {header:?}",
            csv.display()
        );
    }
    // the static tension column, when the system has slings, is last and not observed
    let st = usize::from(cols.last().map(String::as_str) == Some(STATIC_TENSION));
    let observed = &cols[1..cols.len() - st];
    let mut obs: Option<CaseObserver> = None;
    for (k, line) in lines.enumerate() {
        let row = parse_row(line, csv, k + 2)?;
        if row.len() != cols.len() {
            bail!(
                "{}:{}: {} values expected, found {}",
                csv.display(),
                k + 2,
                cols.len(),
                row.len()
            );
        }
        let o = match &mut obs {
            Some(o) => o,
            None => {
                let static_n = if st == 1 {
                    row[row.len() - 1]
                } else {
                    f64::NAN
                };
                let mut o = observer_for(spec, h, static_n);
                o.start(observed).map_err(|e| anyhow!("{e}"))?;
                obs.insert(o)
            }
        };
        o.record(k as u64, row[0], &row[1..row.len() - st])
            .map_err(|e| anyhow!("{e}"))?;
    }
    obs.ok_or_else(|| anyhow!("{}: no rows", csv.display()))
}

/// The results of `cases` from the gathered cluster output `<out>/cluster-runs`: `sweep
/// gather` is checked first (every case complete, else an error naming the cases that are not),
/// then each case's CSV is replayed. Cases whose system is missing come back with that error,
/// as in the local run. Wall times are the tasks' own.
pub fn results_from_gathered(
    out_dir: &Path,
    systems: &Systems,
    cases: &[CaseSpec],
    step_s: Option<f64>,
) -> Result<Vec<CaseResult>> {
    let runs = out_dir.join(RUNS_DIR);
    let g = orchestrator::gather::gather(&runs).map_err(|e| anyhow!("{e}"))?;
    if !g.incomplete.is_empty() {
        let names: Vec<String> = g
            .incomplete
            .iter()
            .map(|(i, n, why)| format!("{i} {n} ({})", why.kind()))
            .collect();
        bail!(
            "{}: {} of {} cases not complete: {}; `sahc-master sweep gather {}` prints the resubmit command",
            runs.display(),
            names.len(),
            g.manifest.cases.len(),
            names.join(", "),
            runs.display()
        );
    }
    let mut out = Vec::with_capacity(cases.len());
    for spec in cases {
        out.push(match systems.loaded.get(&spec.variant) {
            Some((_, sys)) => gathered_case(&runs, &g, spec, sys, step_s)?,
            None => CaseResult::system_missing(spec, systems),
        });
    }
    let ran = out.iter().filter(|r| r.error.is_none()).count();
    if g.manifest.cases.len() != ran {
        bail!(
            "{}: the gathered sweep has {} cases, the case options select {ran} with a system; write the sweep and build the report with the same case options",
            runs.display(),
            g.manifest.cases.len(),
        );
    }
    Ok(out)
}

/// The result of one gathered case: its CSV replayed, wall time and termination from its
/// record.
fn gathered_case(
    runs: &Path,
    g: &Gathered,
    spec: &CaseSpec,
    sys: &SystemStructure,
    step_s: Option<f64>,
) -> Result<CaseResult> {
    let Some(mc) = g.manifest.cases.iter().find(|c| c.name == spec.name) else {
        bail!(
            "{}: case {:?} is not in the gathered sweep ({}); write the sweep and build the report with the same case options",
            runs.display(),
            spec.name,
            g.manifest.sweep_file.display()
        );
    };
    let h = step_s
        .or(sys.base_step)
        .ok_or_else(|| anyhow!("{}: no base step", sys.source.display()))?;
    let p = Path::new(&mc.output);
    let csv = if p.is_absolute() {
        p.to_path_buf()
    } else {
        runs.join(p)
    };
    let obs = replay(spec, &csv, h)?;
    let record = std::fs::read(
        runs.join(orchestrator::gather::RECORDS)
            .join(format!("{}.json", spec.name)),
    )
    .ok()
    .and_then(|b| serde_json::from_slice::<orchestrator::gather::CaseRecord>(&b).ok());
    let wall_s = record.as_ref().map_or(0.0, |r| r.wall_s);
    let terminated_by_model = record
        .and_then(|r| r.terminated_by_model)
        .map(|t| format!("{} at t = {} s", t.instance, t.time));
    Ok(CaseResult::ran(spec, &obs, wall_s, terminated_by_model))
}
