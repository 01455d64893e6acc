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

use crate::cases::CaseSpec;
use crate::observer::CaseObserver;
use crate::runner::{variables_to_record, CaseResult, Systems, LIGHT_COLUMNS};
use anyhow::{anyhow, bail, Context, Result};
use orchestrator::observer::Observer;
use orchestrator::sweep::{Case, Scalar, SweepFile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// File name of the cluster sweep in the results folder.
pub const SWEEP_FILE: &str = "sweep_cluster.toml";
/// Its output folder (relative to the results folder): what `sweep gather` is given.
pub const RUNS_DIR: &str = "cluster-runs";
/// The static top tension, recorded as an extra column (the local run reads it once).
const STATIC_TENSION: &str = "slings.static_tension";

fn scalar(v: &str) -> Scalar {
    if let Ok(i) = v.parse::<i64>() {
        Scalar::Int(i)
    } else if let Ok(x) = v.parse::<f64>() {
        Scalar::Float(x)
    } else {
        Scalar::Str(v.to_string())
    }
}

/// Write the cases (those whose system is available) as `<out>/sweep_cluster.toml`: one case
/// per spec, the overrides the case's system has, every base step recorded (the observer's
/// columns and the static tension). Returns the file and the number of cases.
pub fn write_cluster_sweep(
    out_dir: &Path,
    systems: &Systems,
    cases: &[CaseSpec],
    step_s: Option<f64>,
) -> Result<(PathBuf, usize)> {
    let mut columns: BTreeMap<crate::cases::Variant, Vec<String>> = BTreeMap::new();
    let mut sf = SweepFile {
        system: None,
        stop: None,
        step: step_s,
        algorithm: None,
        strong_coupling: false,
        output_dir: Some(PathBuf::from(RUNS_DIR)),
        record: None,
        record_every: Some(1),
        seed_variables: Vec::new(),
        set: BTreeMap::new(),
        cases: Vec::new(),
    };
    for c in cases {
        let Some((ssp, sys)) = systems.loaded.get(&c.variant) else {
            continue;
        };
        if let std::collections::btree_map::Entry::Vacant(slot) = columns.entry(c.variant) {
            let slaves = orchestrator::run::instantiate(sys)
                .map_err(|e| anyhow!("{}: {e}", ssp.display()))?;
            let mut rec: Vec<String> = variables_to_record(&slaves)
                .into_iter()
                .map(|(i, v)| format!("{i}.{v}"))
                .collect();
            if sys.components.iter().any(|c| c.name == "slings") {
                rec.push(STATIC_TENSION.into());
            }
            slot.insert(rec);
        }
        let present = |k: &str| {
            k.split_once('.')
                .is_some_and(|(i, _)| sys.components.iter().any(|c| c.name == i))
        };
        let rel = ssp
            .strip_prefix(out_dir)
            .map(Path::to_path_buf)
            .unwrap_or_else(|_| ssp.clone());
        sf.cases.push(Case {
            name: c.name.clone(),
            system: Some(rel),
            seed: None,
            set: c
                .all_sets()
                .into_iter()
                .filter(|(k, _)| present(k))
                .map(|(k, v)| (k, scalar(&v)))
                .collect(),
            output: None,
            stop: Some(c.stop_s),
            step: None,
            algorithm: None,
            record: columns.get(&c.variant).cloned(),
        });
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
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    // read back as the master reads it: a file the master refuses is an error here
    let back = orchestrator::sweep::read(&path).map_err(|e| anyhow!("{e}"))?;
    orchestrator::sweep::expand(&path, &back).map_err(|e| anyhow!("{e}"))?;
    Ok((path, sf.cases.len()))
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
    let every = ((0.1 / h).round() as u64).max(1);
    let keep = if spec.keep_series {
        None
    } else {
        Some(LIGHT_COLUMNS.iter().map(|s| s.to_string()).collect())
    };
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
                let mut o = CaseObserver::new(spec.warmup_s, every, static_n, keep.clone());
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
        let Some((_, sys)) = systems.loaded.get(&spec.variant) else {
            out.push(CaseResult {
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
            });
            continue;
        };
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
        let csv = {
            let p = Path::new(&mc.output);
            if p.is_absolute() {
                p.to_path_buf()
            } else {
                runs.join(p)
            }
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
        let mut series = BTreeMap::new();
        for c in obs.kept_columns() {
            if let Some(v) = obs.column(&c) {
                series.insert(c, v);
            }
        }
        out.push(CaseResult {
            spec: spec.clone(),
            metrics: Some(obs.metrics()),
            error: None,
            wall_s,
            terminated_by_model,
            series_t: obs.series_t.clone(),
            series,
        });
    }
    if g.manifest.cases.len() != out.iter().filter(|r| r.error.is_none()).count() {
        bail!(
            "{}: the gathered sweep has {} cases, the case options select {} with a system; write the sweep and build the report with the same case options",
            runs.display(),
            g.manifest.cases.len(),
            out.iter().filter(|r| r.error.is_none()).count()
        );
    }
    Ok(out)
}
