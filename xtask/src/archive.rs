//! The `.fmu` archive (FMI 2.0 sect. 2.3): a deterministic zip of
//!
//! ```text
//! modelDescription.xml
//! binaries/linux64/<modelIdentifier>.so
//! resources/...                 copy of fmus/<crate>/resources/, if present
//! documentation/index.html      the crate README wrapped in <pre>, plus a variable table
//! documentation/README.md
//! ```
//!
//! Entries are sorted by path, every timestamp is 1980-01-01 00:00 and permissions are fixed,
//! so the same inputs give the same bytes. The file is written next to its destination and
//! renamed into place, so a reader never sees a half-written archive.

use crate::describe::Description;
use anyhow::{bail, Context, Result};
use modeldesc::{ModelDescription, VarKind};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use xtask::workspace::FmuCrate;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// An entry's content, keyed by its path in the archive.
pub type Entries = BTreeMap<String, (Vec<u8>, u32)>;

/// Collect the entries of the FMU of crate `c`.
pub fn entries(d: &Description, so: &Path, c: &FmuCrate) -> Result<Entries> {
    let id = d.md.model_identifier();
    let mut e: Entries = BTreeMap::new();
    e.insert(
        "modelDescription.xml".into(),
        (d.xml.clone().into_bytes(), 0o644),
    );
    let bin = std::fs::read(so).with_context(|| format!("reading {}", so.display()))?;
    e.insert(format!("binaries/linux64/{id}.so"), (bin, 0o755));
    let res = c.dir.join("resources");
    if res.is_dir() {
        add_dir(&mut e, &res, "resources")?;
    }
    let readme_path = c.dir.join("README.md");
    let readme = match std::fs::read_to_string(&readme_path) {
        Ok(s) => Some(s),
        Err(err) if err.kind() == std::io::ErrorKind::NotFound => None,
        Err(err) => return Err(err).with_context(|| format!("reading {}", readme_path.display())),
    };
    e.insert(
        "documentation/index.html".into(),
        (index_html(&d.md, readme.as_deref()).into_bytes(), 0o644),
    );
    if let Some(r) = readme {
        e.insert("documentation/README.md".into(), (r.into_bytes(), 0o644));
    }
    Ok(e)
}

fn add_dir(e: &mut Entries, dir: &Path, prefix: &str) -> Result<()> {
    let mut items: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .map(|r| r.map(|x| x.path()))
        .collect::<std::io::Result<_>>()?;
    items.sort();
    for p in items {
        let Some(name) = p.file_name().and_then(|n| n.to_str()) else {
            bail!("{}: file name is not UTF-8", p.display());
        };
        let key = format!("{prefix}/{name}");
        if p.is_dir() {
            add_dir(e, &p, &key)?;
        } else {
            let data = std::fs::read(&p).with_context(|| format!("reading {}", p.display()))?;
            e.insert(key, (data, 0o644));
        }
    }
    Ok(())
}

/// Write entries as a deterministic zip to `dest` (temp file + rename).
pub fn write_zip(dest: &Path, entries: &Entries) -> Result<()> {
    let tmp = dest.with_extension(format!("fmu.tmp-{}", std::process::id()));
    let result = (|| -> Result<()> {
        let f =
            std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut z = ZipWriter::new(std::io::BufWriter::new(f));
        let base = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default());
        // Directory entries first in sorted order with their files (BTreeMap order is path order).
        let mut dirs_done = std::collections::BTreeSet::new();
        for (path, (data, mode)) in entries {
            let mut acc = String::new();
            let parts: Vec<&str> = path.split('/').collect();
            for part in &parts[..parts.len().saturating_sub(1)] {
                acc.push_str(part);
                acc.push('/');
                if dirs_done.insert(acc.clone()) {
                    z.add_directory(acc.as_str(), base.unix_permissions(0o755))?;
                }
            }
            z.start_file(path.as_str(), base.unix_permissions(*mode))?;
            z.write_all(data)?;
        }
        let mut w = z.finish()?;
        w.flush()?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e.context(format!("writing {}", dest.display())));
    }
    std::fs::rename(&tmp, dest)
        .with_context(|| format!("renaming {} to {}", tmp.display(), dest.display()))?;
    Ok(())
}

/// Build and write the `.fmu` of crate `c`.
pub fn write_fmu(dest: &Path, d: &Description, so: &Path, c: &FmuCrate) -> Result<()> {
    let e = entries(d, so, c)?;
    write_zip(dest, &e)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: title, description, variable table, README in `<pre>`.
pub fn index_html(md: &ModelDescription, readme: Option<&str>) -> String {
    let id = esc(md.model_identifier());
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>");
    h.push_str(&id);
    h.push_str("</title></head>\n<body>\n<h1>");
    h.push_str(&id);
    h.push_str("</h1>\n");
    if let Some(d) = &md.description {
        h.push_str(&format!("<p>{}</p>\n", esc(d)));
    }
    h.push_str(&format!("<p>GUID <code>{}</code></p>\n", esc(&md.guid)));
    h.push_str("<table border=\"1\">\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n");
    for v in &md.variables {
        let (ty, unit, start) = match &v.kind {
            VarKind::Real { unit, start, .. } => (
                "Real",
                unit.clone().unwrap_or_default(),
                start.map(|s| s.to_string()),
            ),
            VarKind::Integer { start, .. } => {
                ("Integer", String::new(), start.map(|s| s.to_string()))
            }
            VarKind::Boolean { start } => ("Boolean", String::new(), start.map(|s| s.to_string())),
            VarKind::String { start } => ("String", String::new(), start.clone()),
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&v.name),
            modeldesc::write::causality_str(v.causality),
            modeldesc::write::variability_str(v.variability),
            esc(&unit),
            esc(&start.unwrap_or_default()),
            esc(v.description.as_deref().unwrap_or(""))
        ));
    }
    h.push_str("</table>\n");
    if let Some(r) = readme {
        h.push_str("<h2>README.md</h2>\n<pre>\n");
        h.push_str(&esc(r));
        h.push_str("</pre>\n");
    }
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zip_is_deterministic_sorted_and_atomic() {
        let dir = std::env::temp_dir().join(format!("xtask-zip-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut e: Entries = BTreeMap::new();
        e.insert("resources/b/x.csv".into(), (b"1,2\n".to_vec(), 0o644));
        e.insert("modelDescription.xml".into(), (b"<x/>".to_vec(), 0o644));
        e.insert("binaries/linux64/a.so".into(), (vec![0u8; 1000], 0o755));
        let a = dir.join("a.fmu");
        let b = dir.join("b.fmu");
        write_zip(&a, &e).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        write_zip(&b, &e).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let mut z = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        let names: Vec<String> = (0..z.len())
            .map(|i| z.by_index(i).unwrap().name().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/a.so",
                "modelDescription.xml",
                "resources/",
                "resources/b/",
                "resources/b/x.csv"
            ]
        );
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|x| x.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 2, "temp files left behind: {left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
