//! Where results may be written: never over an input (the system file, a sweep file, a
//! checkpoint being restarted from), never two results to one file, and a sweep's results
//! only inside its output directory.

use std::path::{Component, Path, PathBuf};

use crate::run::RunOptions;

/// Do `a` and `b` name the same file? Same device and inode when both exist, else the same
/// absolute path with `.` components removed.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    normal(a) == normal(b)
}

fn normal(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    abs.components()
        .filter(|c| *c != Component::CurDir)
        .collect()
}

/// A path that stays below the directory it is joined to: relative, no `..`.
pub fn stays_inside(p: &Path) -> bool {
    !p.as_os_str().is_empty()
        && p.components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
}

/// The inputs of one run that its outputs must not overwrite.
fn inputs(o: &RunOptions) -> Vec<&Path> {
    let mut v = vec![o.system.as_path()];
    if let Some(r) = &o.restart {
        v.push(r);
    }
    v
}

/// Check one run's output paths: the result CSV, its statistics file and the checkpoint
/// file are distinct and none of them is an input of the run.
pub fn check_run(o: &RunOptions) -> Result<(), String> {
    let stats = crate::observer::stats::RunStats::path_for(&o.output);
    let mut outs: Vec<(&str, &Path)> = vec![("--output", &o.output), ("statistics", &stats)];
    if let Some(c) = &o.checkpoint_file {
        outs.push(("--checkpoint-file", c));
    }
    for (what, out) in &outs {
        for input in inputs(o) {
            if same_file(out, input) {
                return Err(format!(
                    "{what} {} is an input of the run ({}): refusing to overwrite it",
                    out.display(),
                    input.display()
                ));
            }
        }
    }
    for (i, (wa, a)) in outs.iter().enumerate() {
        for (wb, b) in &outs[..i] {
            if same_file(a, b) {
                return Err(format!("{wa} and {wb} are the same file {}", a.display()));
            }
        }
    }
    Ok(())
}

/// Check the cases of a sweep read from `sweep_file`: every output inside `out_dir`, no two
/// cases writing one file, no output equal to the sweep file or to any case's input.
pub fn check_sweep(
    sweep_file: &Path,
    out_dir: &Path,
    cases: &[(String, RunOptions)],
) -> Result<(), String> {
    for (name, o) in cases {
        let rel = o
            .output
            .strip_prefix(out_dir)
            .ok()
            .filter(|r| stays_inside(r));
        if rel.is_none() {
            return Err(format!(
                "case {name}: output {} is not inside the output directory {}",
                o.output.display(),
                out_dir.display()
            ));
        }
        check_run(o).map_err(|e| format!("case {name}: {e}"))?;
        for (other, p) in cases {
            for input in inputs(p).into_iter().chain([sweep_file]) {
                if same_file(&o.output, input) {
                    return Err(format!(
                        "case {name}: output {} is an input ({}{}): refusing to overwrite it",
                        o.output.display(),
                        input.display(),
                        if other == name {
                            String::new()
                        } else {
                            format!(", of case {other}")
                        }
                    ));
                }
            }
        }
    }
    for (i, (a, oa)) in cases.iter().enumerate() {
        for (b, ob) in &cases[..i] {
            if same_file(&oa.output, &ob.output) {
                return Err(format!(
                    "cases {b} and {a} both write {}: one output per case expected",
                    oa.output.display()
                ));
            }
        }
    }
    Ok(())
}
