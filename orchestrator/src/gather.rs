//! A sweep's results case by case, and gathering them into the sweep's summary.
//!
//! A sweep may run as one process (`sahc-master sweep file --threads T`) or as one process per
//! case on many machines (`--case-index`, one Slurm array task or Kubernetes indexed-job pod
//! each). Either way the sweep's output folder (the folder of its first case's output) holds:
//!
//! - `sweep-manifest.json`: the sweep file (absolute path), the SHA-256 of its bytes and every
//!   case (index, name, output), written before any case runs;
//! - `sweep-cases/<name>.json`: one record per finished case (ok or failed, the error, the size
//!   and SHA-256 of its output file), written atomically after the case;
//! - `sweep-summary.json`: every case in case order (name, output, ok, input_error, error),
//!   written by a run of all cases or by [`gather`] once every case has an ok record. It holds no
//!   wall times, so it depends on the sweep's inputs only: a gathered summary is byte for byte
//!   the local sweep's. Outputs inside the folder are named relative to it.
//!
//! [`gather`] checks every case of the manifest: no record (missing), a record of a failed case
//! (failed), or a record that does not fit (torn: unreadable, from another version of the sweep
//! file, its output absent or not the bytes the case wrote). Then it writes nothing.

use crate::observer::atomic::AtomicFile;
use crate::observer::ObserverError;
use crate::run::RunOptions;
use crate::sweep::CaseResult;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// File name of the manifest in the output folder.
pub const MANIFEST: &str = "sweep-manifest.json";
/// File name of the summary in the output folder.
pub const SUMMARY: &str = "sweep-summary.json";
/// Folder of the per-case records in the output folder.
pub const RECORDS: &str = "sweep-cases";

/// Why a sweep's results cannot be recorded or gathered.
#[derive(Debug, thiserror::Error)]
pub enum GatherError {
    #[error("{file}: {message}")]
    Io { file: String, message: String },
    #[error("{file}: not a sweep manifest ({message}); gather expects the output folder of a sweep run or submission")]
    BadManifest { file: String, message: String },
    #[error("{0}")]
    Write(#[from] ObserverError),
}

fn io(file: &Path, e: impl std::fmt::Display) -> GatherError {
    GatherError::Io {
        file: file.display().to_string(),
        message: e.to_string(),
    }
}

/// One case in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestCase {
    pub index: usize,
    pub name: String,
    /// Relative to the output folder when inside it, else absolute.
    pub output: String,
}

/// The cases of a sweep, as its output folder knows them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Absolute path of the sweep file.
    pub sweep_file: PathBuf,
    /// SHA-256 of the sweep file's bytes (hex).
    pub sweep_sha256: String,
    pub cases: Vec<ManifestCase>,
}

/// What a finished case leaves in `sweep-cases/<name>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    pub sweep_sha256: String,
    pub index: usize,
    pub name: String,
    pub output: String,
    pub ok: bool,
    pub input_error: bool,
    pub error: Option<String>,
    pub wall_s: f64,
    /// Size and SHA-256 of the output file as the case wrote it (ok cases).
    pub output_bytes: Option<u64>,
    pub output_sha256: Option<String>,
    /// The slave that ended the case by asking to terminate (an ok case).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terminated_by_model: Option<crate::algorithm::Termination>,
}

/// One entry of `sweep-summary.json`.
#[derive(Serialize)]
struct SummaryEntry<'a> {
    name: &'a str,
    output: &'a str,
    ok: bool,
    input_error: bool,
    error: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    terminated_by_model: Option<&'a crate::algorithm::Termination>,
}

fn hex(d: &[u8]) -> String {
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 (hex) and size of a file.
pub fn file_sha256(path: &Path) -> std::io::Result<(String, u64)> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Sha256::new();
    let n = std::io::copy(&mut f, &mut h)?;
    Ok((hex(&h.finalize()), n))
}

/// The output folder of expanded sweep cases: the folder of the first case's output.
pub fn output_dir(cases: &[(String, RunOptions)]) -> Option<PathBuf> {
    cases
        .first()
        .and_then(|(_, o)| o.output.parent().map(Path::to_path_buf))
}

/// How the summary and the manifest name an output: relative to `dir` when inside it, else
/// the absolute path.
pub fn output_label(dir: &Path, output: &Path) -> String {
    match output.strip_prefix(dir) {
        Ok(rel) => rel.display().to_string(),
        Err(_) => std::path::absolute(output)
            .unwrap_or_else(|_| output.to_path_buf())
            .display()
            .to_string(),
    }
}

fn resolve(dir: &Path, label: &str) -> PathBuf {
    let p = Path::new(label);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    }
}

fn summary_of(entries: &[SummaryEntry]) -> Vec<u8> {
    let mut j = serde_json::to_vec_pretty(entries).unwrap_or_default();
    j.push(b'\n');
    j
}

/// The bytes of `sweep-summary.json` for results of the whole sweep, in case order.
pub fn summary_bytes(dir: &Path, results: &[CaseResult]) -> Vec<u8> {
    let labels: Vec<String> = results
        .iter()
        .map(|r| output_label(dir, &r.output))
        .collect();
    let entries: Vec<SummaryEntry> = results
        .iter()
        .zip(&labels)
        .map(|(r, l)| SummaryEntry {
            name: &r.name,
            output: l,
            ok: r.ok,
            input_error: r.input_error,
            error: r.error.as_deref(),
            terminated_by_model: r.terminated_by_model.as_ref(),
        })
        .collect();
    summary_of(&entries)
}

impl Manifest {
    /// The manifest of a sweep file and its expanded cases.
    pub fn new(sweep_file: &Path, cases: &[(String, RunOptions)]) -> Result<Manifest, GatherError> {
        let abs = std::fs::canonicalize(sweep_file).map_err(|e| io(sweep_file, e))?;
        let (sha, _) = file_sha256(&abs).map_err(|e| io(&abs, e))?;
        let dir = output_dir(cases).unwrap_or_default();
        Ok(Manifest {
            sweep_file: abs,
            sweep_sha256: sha,
            cases: cases
                .iter()
                .enumerate()
                .map(|(index, (name, o))| ManifestCase {
                    index,
                    name: name.clone(),
                    output: output_label(&dir, &o.output),
                })
                .collect(),
        })
    }

    /// Read `<dir>/sweep-manifest.json`.
    pub fn read(dir: &Path) -> Result<Manifest, GatherError> {
        let p = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&p).map_err(|e| io(&p, e))?;
        serde_json::from_str(&text).map_err(|e| GatherError::BadManifest {
            file: p.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Write `<dir>/sweep-manifest.json` (atomically; left alone when it already says the same,
    /// so that concurrent tasks do not rewrite it).
    pub fn write(&self, dir: &Path) -> Result<(), GatherError> {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let p = dir.join(MANIFEST);
        if Manifest::read(dir).is_ok_and(|m| &m == self) {
            return Ok(());
        }
        let mut j = serde_json::to_vec_pretty(self).map_err(|e| io(&p, e))?;
        j.push(b'\n');
        AtomicFile::write_all(&p, &j)?;
        Ok(())
    }
}

fn record_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(RECORDS).join(format!("{name}.json"))
}

/// Before cases (re)run: remove their records and the summary, which no longer describes the
/// folder until the cases have finished.
pub fn invalidate(dir: &Path, names: &[&str]) -> Result<(), GatherError> {
    for p in names
        .iter()
        .map(|n| record_path(dir, n))
        .chain([dir.join(SUMMARY)])
    {
        match std::fs::remove_file(&p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&p, e)),
        }
    }
    Ok(())
}

/// Write the record of one finished case (atomically).
pub fn write_record(
    dir: &Path,
    manifest: &Manifest,
    index: usize,
    r: &CaseResult,
) -> Result<(), GatherError> {
    let (output_sha256, output_bytes) = if r.ok {
        let (s, n) = file_sha256(&r.output).map_err(|e| io(&r.output, e))?;
        (Some(s), Some(n))
    } else {
        (None, None)
    };
    let rec = CaseRecord {
        sweep_sha256: manifest.sweep_sha256.clone(),
        index,
        name: r.name.clone(),
        output: output_label(dir, &r.output),
        ok: r.ok,
        input_error: r.input_error,
        error: r.error.clone(),
        wall_s: r.wall_s,
        output_bytes,
        output_sha256,
        terminated_by_model: r.terminated_by_model.clone(),
    };
    let d = dir.join(RECORDS);
    std::fs::create_dir_all(&d).map_err(|e| io(&d, e))?;
    let p = record_path(dir, &r.name);
    let mut j = serde_json::to_vec_pretty(&rec).map_err(|e| io(&p, e))?;
    j.push(b'\n');
    AtomicFile::write_all(&p, &j)?;
    Ok(())
}

/// Why a case cannot be gathered.
#[derive(Debug, Clone, PartialEq)]
pub enum Incomplete {
    /// No record: not run, still running, cancelled or killed before it finished.
    Missing,
    /// The case ran and failed (the error it reported).
    Failed(String),
    /// A record that does not fit the manifest or the output file.
    Torn(String),
}

impl Incomplete {
    pub fn kind(&self) -> &'static str {
        match self {
            Incomplete::Missing => "missing",
            Incomplete::Failed(_) => "failed",
            Incomplete::Torn(_) => "torn",
        }
    }
}

/// The outcome of [`gather`].
#[derive(Debug)]
pub struct Gathered {
    pub manifest: Manifest,
    /// Cases that are not complete, in case order: (index, name, why).
    pub incomplete: Vec<(usize, String, Incomplete)>,
    /// The summary written (only when every case is complete).
    pub summary: Option<PathBuf>,
}

fn check_case(dir: &Path, m: &Manifest, c: &ManifestCase) -> Result<CaseRecord, Incomplete> {
    let p = record_path(dir, &c.name);
    let text = match std::fs::read_to_string(&p) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(Incomplete::Missing),
        Err(e) => return Err(Incomplete::Torn(format!("{}: {e}", p.display()))),
    };
    let torn = |why: String| Incomplete::Torn(format!("{}: {why}", p.display()));
    let rec: CaseRecord =
        serde_json::from_str(&text).map_err(|e| torn(format!("unreadable record ({e})")))?;
    if rec.sweep_sha256 != m.sweep_sha256 {
        return Err(torn(format!(
            "written for another version of {} (sweep SHA-256 {}, expected {})",
            m.sweep_file.display(),
            rec.sweep_sha256,
            m.sweep_sha256
        )));
    }
    if rec.index != c.index || rec.name != c.name || rec.output != c.output {
        return Err(torn(format!(
            "case {} {:?} -> {} expected, found case {} {:?} -> {}",
            c.index, c.name, c.output, rec.index, rec.name, rec.output
        )));
    }
    if !rec.ok {
        return Err(Incomplete::Failed(
            rec.error.clone().unwrap_or_else(|| "failed".into()),
        ));
    }
    let out = resolve(dir, &c.output);
    let (sha, n) = file_sha256(&out).map_err(|e| torn(format!("output {}: {e}", out.display())))?;
    if Some(&sha) != rec.output_sha256.as_ref() || Some(n) != rec.output_bytes {
        return Err(torn(format!(
            "output {} is not the file the case wrote ({n} bytes, SHA-256 {sha}; the record says {} bytes, {})",
            out.display(),
            rec.output_bytes.map_or("?".into(), |b| b.to_string()),
            rec.output_sha256.as_deref().unwrap_or("?")
        )));
    }
    Ok(rec)
}

/// Check every case of `<dir>`'s manifest; when all are complete, write `<dir>/sweep-summary.json`
/// (atomically) as the local sweep of all cases writes it. Otherwise write nothing (and
/// remove a summary left from before, which no longer describes the folder).
pub fn gather(dir: &Path) -> Result<Gathered, GatherError> {
    let manifest = Manifest::read(dir)?;
    let mut incomplete = Vec::new();
    let mut records = Vec::with_capacity(manifest.cases.len());
    for c in &manifest.cases {
        match check_case(dir, &manifest, c) {
            Ok(r) => records.push(r),
            Err(why) => incomplete.push((c.index, c.name.clone(), why)),
        }
    }
    let path = dir.join(SUMMARY);
    if !incomplete.is_empty() {
        invalidate(dir, &[])?;
        return Ok(Gathered {
            manifest,
            incomplete,
            summary: None,
        });
    }
    let entries: Vec<SummaryEntry> = records
        .iter()
        .map(|r| SummaryEntry {
            name: &r.name,
            output: &r.output,
            ok: r.ok,
            input_error: r.input_error,
            error: r.error.as_deref(),
            terminated_by_model: r.terminated_by_model.as_ref(),
        })
        .collect();
    AtomicFile::write_all(&path, &summary_of(&entries))?;
    Ok(Gathered {
        manifest,
        incomplete,
        summary: Some(path),
    })
}

/// Run the cases `indices` (0-based) of an expanded sweep on `threads` threads and record
/// them: the manifest first, the cases' old records and the summary removed, one record per
/// finished case, and the summary when `indices` are all the cases. Results in `indices` order.
pub fn run_recorded(
    sweep_file: &Path,
    cases: &[(String, RunOptions)],
    indices: &[usize],
    threads: usize,
) -> Result<Vec<CaseResult>, GatherError> {
    let dir = output_dir(cases).unwrap_or_default();
    let manifest = Manifest::new(sweep_file, cases)?;
    manifest.write(&dir)?;
    let selected: Vec<(usize, (String, RunOptions))> = indices
        .iter()
        .filter_map(|&i| cases.get(i).map(|c| (i, c.clone())))
        .collect();
    let names: Vec<&str> = selected.iter().map(|(_, (n, _))| n.as_str()).collect();
    invalidate(&dir, &names)?;
    let run: Vec<(String, RunOptions)> = selected.iter().map(|(_, c)| c.clone()).collect();
    let results = crate::sweep::run_all(&run, threads);
    for r in &results {
        if let Some((i, _)) = selected.iter().find(|(_, (n, _))| *n == r.name) {
            write_record(&dir, &manifest, *i, r)?;
        }
    }
    if results.len() == cases.len() && selected.len() == cases.len() {
        AtomicFile::write_all(&dir.join(SUMMARY), &summary_bytes(&dir, &results))?;
    }
    Ok(results)
}

/// `3,7` or `0-5` style list of case indices (ascending, ranges merged), as Slurm's `--array`
/// and `slurm submit --cases` take them.
pub fn index_list(indices: &[usize]) -> String {
    let mut v = indices.to_vec();
    v.sort_unstable();
    v.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if j > i + 1 {
            format!("{}-{}", v[i], v[j])
        } else if j == i + 1 {
            format!("{},{}", v[i], v[j])
        } else {
            v[i].to_string()
        });
        i = j + 1;
    }
    parts.join(",")
}

/// Parse `3,7` / `0-5` / `1,4-6` into indices (ascending, no repeats).
pub fn parse_index_list(s: &str) -> Result<Vec<usize>, String> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let bad = || format!("{part:?} in {s:?}: a case index or range (3, 0-5) expected");
        match part.split_once('-') {
            Some((a, b)) => {
                let a: usize = a.trim().parse().map_err(|_| bad())?;
                let b: usize = b.trim().parse().map_err(|_| bad())?;
                if b < a {
                    return Err(bad());
                }
                out.extend(a..=b);
            }
            None => out.push(part.parse().map_err(|_| bad())?),
        }
    }
    if out.is_empty() {
        return Err(format!("{s:?}: at least one case index expected"));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_lists_round_trip() {
        assert_eq!(index_list(&[0, 1, 2, 3, 4, 5]), "0-5");
        assert_eq!(index_list(&[7, 3]), "3,7");
        assert_eq!(index_list(&[1, 2, 4, 5, 6, 9]), "1,2,4-6,9");
        for s in ["0-5", "3,7", "1,2,4-6,9", "0"] {
            assert_eq!(index_list(&parse_index_list(s).unwrap()), s);
        }
        assert!(parse_index_list("5-3").is_err());
        assert!(parse_index_list("x").is_err());
        assert!(parse_index_list("").is_err());
    }

    #[test]
    fn outputs_inside_the_folder_are_named_relative_to_it() {
        assert_eq!(
            output_label(Path::new("a/out"), Path::new("a/out/s1.csv")),
            "s1.csv"
        );
        let l = output_label(Path::new("a/out"), Path::new("b/s1.csv"));
        assert!(
            Path::new(&l).is_absolute() && l.ends_with("b/s1.csv"),
            "{l}"
        );
    }
}
