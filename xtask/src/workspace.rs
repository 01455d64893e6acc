//! Finding the workspace, its target directory and its FMU crates (`cargo metadata`), and
//! building one FMU crate's cdylib.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// An FMU crate: a workspace package under `fmus/` with a cargo feature `export`.
#[derive(Debug, Clone)]
pub struct FmuCrate {
    /// Package name (= FMI modelIdentifier by project convention).
    pub name: String,
    /// Directory holding its Cargo.toml.
    pub dir: PathBuf,
}

/// The workspace as `cargo metadata` describes it.
pub struct Workspace {
    pub root: PathBuf,
    /// `$CARGO_TARGET_DIR` or `build.target-dir` or `<root>/target`.
    pub target_dir: PathBuf,
    /// Sorted by name.
    pub fmu_crates: Vec<FmuCrate>,
}

/// The cargo that runs us (`$CARGO`), else `cargo` from PATH.
pub fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

impl Workspace {
    pub fn load() -> Result<Workspace> {
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml");
        let out = Command::new(cargo())
            .args([
                "metadata",
                "--format-version",
                "1",
                "--no-deps",
                "--manifest-path",
            ])
            .arg(&manifest)
            .stderr(Stdio::inherit())
            .output()
            .context("running cargo metadata")?;
        if !out.status.success() {
            bail!("cargo metadata failed ({})", out.status);
        }
        let v: serde_json::Value =
            serde_json::from_slice(&out.stdout).context("parsing cargo metadata output")?;
        let root = PathBuf::from(
            v["workspace_root"]
                .as_str()
                .context("cargo metadata: no workspace_root")?,
        );
        let target_dir = PathBuf::from(
            v["target_directory"]
                .as_str()
                .context("cargo metadata: no target_directory")?,
        );
        let fmus = root.join("fmus");
        let mut fmu_crates = Vec::new();
        for p in v["packages"]
            .as_array()
            .context("cargo metadata: no packages")?
        {
            let (Some(name), Some(mpath)) = (p["name"].as_str(), p["manifest_path"].as_str())
            else {
                continue;
            };
            let dir = PathBuf::from(mpath)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default();
            let has_export = p["features"].get("export").is_some();
            if dir.starts_with(&fmus) && has_export {
                fmu_crates.push(FmuCrate {
                    name: name.to_string(),
                    dir,
                });
            }
        }
        fmu_crates.sort_by(|a, b| a.name.cmp(&b.name));
        Ok(Workspace {
            root,
            target_dir,
            fmu_crates,
        })
    }

    pub fn find(&self, name: &str) -> Result<&FmuCrate> {
        self.fmu_crates.iter().find(|c| c.name == name).with_context(|| {
            format!(
                "'{name}' is not an FMU crate (expected a package under fmus/ with a feature `export`; found: {})",
                self.fmu_crates.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
            )
        })
    }

    /// `cargo build [--release] -p <crate> --features <crate>/export --lib`; the path of the
    /// built shared library, from cargo's JSON artifact messages. One crate per invocation, so
    /// that the `export` feature of one FMU crate never leaks into another one that depends on it.
    pub fn build(&self, c: &FmuCrate, debug: bool) -> Result<PathBuf> {
        let mut cmd = Command::new(cargo());
        cmd.current_dir(&self.root)
            .args(["build", "-p", &c.name, "--features"]);
        cmd.arg(format!("{}/export", c.name)).arg("--lib");
        if !debug {
            cmd.arg("--release");
        }
        cmd.args(["--message-format", "json-render-diagnostics"]);
        cmd.stdout(Stdio::piped()).stderr(Stdio::inherit());
        eprintln!(
            "xtask: building {} ({})",
            c.name,
            if debug { "dev" } else { "release" }
        );
        let out = cmd
            .output()
            .with_context(|| format!("running cargo build for {}", c.name))?;
        if !out.status.success() {
            bail!(
                "cargo build -p {} --features {}/export failed ({})",
                c.name,
                c.name,
                out.status
            );
        }
        let mut found = None;
        for line in out.stdout.split(|&b| b == b'\n') {
            let Ok(m) = serde_json::from_slice::<serde_json::Value>(line) else {
                continue;
            };
            if m["reason"] != "compiler-artifact" || m["package_id"].as_str().is_none() {
                continue;
            }
            let kinds = &m["target"]["kind"];
            let is_cdylib = kinds
                .as_array()
                .is_some_and(|k| k.iter().any(|x| x == "cdylib"));
            let manifest = m["manifest_path"].as_str().map(PathBuf::from);
            if !is_cdylib || manifest.as_deref().and_then(Path::parent) != Some(c.dir.as_path()) {
                continue;
            }
            for f in m["filenames"].as_array().into_iter().flatten() {
                if let Some(f) = f.as_str().filter(|f| f.ends_with(".so")) {
                    found = Some(PathBuf::from(f));
                }
            }
        }
        found.with_context(|| format!("cargo built {} but reported no cdylib .so (is crate-type = [\"cdylib\", \"rlib\"] set?)", c.name))
    }
}
