//! The cases as a master sweep file (the format of `orchestrator::sweep`): one `[[case]]` per
//! case spec with its system archive (relative to the results folder) and its overrides,
//! written and then read back and expanded as the master reads it, so a file the master
//! refuses is an error here. The local run writes `sweep.toml` ([`crate::runner`]), the
//! cluster run `sweep_cluster.toml` ([`crate::cluster`]).

use crate::cases::CaseSpec;
use anyhow::{anyhow, Context, Result};
use orchestrator::run::RunOptions;
use orchestrator::sweep::{Case, Scalar, SweepFile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A sweep file without cases: base step `step_s` (default: the systems'), outputs under
/// `output_dir` (relative to the file), every `record_every`-th base step recorded.
pub fn empty(step_s: Option<f64>, output_dir: &str, record_every: u64) -> SweepFile {
    SweepFile {
        system: None,
        stop: None,
        step: step_s,
        algorithm: None,
        strong_coupling: false,
        output_dir: Some(PathBuf::from(output_dir)),
        record: None,
        record_every: Some(record_every),
        seed_variables: Vec::new(),
        set: BTreeMap::new(),
        cases: Vec::new(),
    }
}

/// A sweep value from an override's text: an integer, else a float, else a string.
fn scalar(v: &str) -> Scalar {
    if let Ok(i) = v.parse::<i64>() {
        Scalar::Int(i)
    } else if let Ok(x) = v.parse::<f64>() {
        Scalar::Float(x)
    } else {
        Scalar::Str(v.to_string())
    }
}

/// The `[[case]]` of `spec` on the archive `ssp` (relative to `out_dir` where it lies inside),
/// with the overrides `sets` and, if given, its own record list.
pub fn case(
    out_dir: &Path,
    ssp: &Path,
    spec: &CaseSpec,
    sets: Vec<(String, String)>,
    record: Option<Vec<String>>,
) -> Case {
    let rel = ssp
        .strip_prefix(out_dir)
        .map(Path::to_path_buf)
        .unwrap_or_else(|_| ssp.to_path_buf());
    Case {
        name: spec.name.clone(),
        system: Some(rel),
        seed: None,
        set: sets.into_iter().map(|(k, v)| (k, scalar(&v))).collect(),
        output: None,
        stop: Some(spec.stop_s),
        step: None,
        algorithm: None,
        record,
    }
}

/// Write `text` to `path`, read it back and expand it as the master does: the run options of
/// every case, by name.
pub fn write_and_expand(path: &Path, text: &str) -> Result<Vec<(String, RunOptions)>> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    let back = orchestrator::sweep::read(path).map_err(|e| anyhow!("{e}"))?;
    orchestrator::sweep::expand(path, &back).map_err(|e| anyhow!("{e}"))
}

/// TOML text of a local sweep file, with a comment on how to re-run it (written by hand: plain
/// keys and values, one line per case's overrides).
pub fn toml_text(sf: &SweepFile) -> Result<String> {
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
