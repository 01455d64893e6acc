//! Finding the workspace, its target directory and its FMU crates (`cargo metadata`), where
//! their packaged `.fmu` files are, and building one FMU crate's cdylib.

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
    /// Names of its normal (non-dev) dependencies.
    pub deps: Vec<String>,
}

/// The workspace as `cargo metadata` describes it.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// The directory of the workspace's Cargo.toml.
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
    /// Query `cargo metadata` (`$CARGO` when run under cargo) for the workspace this crate is
    /// part of.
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
                let deps = p["dependencies"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter(|d| d["kind"].is_null() || d["kind"] == "build")
                    .filter_map(|d| d["name"].as_str().map(str::to_string))
                    .collect();
                fmu_crates.push(FmuCrate {
                    name: name.to_string(),
                    dir,
                    deps,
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

    /// `<target-dir>/fmu`, where `cargo xtask package` writes.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target_dir.join("fmu")
    }

    /// Every `<target-dir>/fmu/*.fmu`, sorted (none when the folder does not exist).
    pub fn packaged_fmus(&self) -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(self.fmu_dir())
            .map(|rd| {
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "fmu"))
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    /// The FMU crate called `name`, or an error listing those there are.
    pub fn find(&self, name: &str) -> Result<&FmuCrate> {
        self.fmu_crates.iter().find(|c| c.name == name).with_context(|| {
            format!(
                "'{name}' is not an FMU crate (expected a package under fmus/ with a feature `export`; found: {})",
                self.fmu_crates.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
            )
        })
    }

    /// Build one crate's cdylib; the path of the shared library.
    pub fn build(&self, c: &FmuCrate, debug: bool) -> Result<PathBuf> {
        let mut m = self.build_many(&[c], debug)?;
        m.pop().map(|(_, p)| p).context("no library built")
    }

    /// Build the cdylibs of `crates` with `cargo build --profile fmu-release -p <c> --features <c>/export
    /// --lib`: in one cargo invocation when no crate in the set depends on another one (so no
    /// `export` feature can leak into a dependent's library), else one invocation per crate.
    /// Returns (crate name, path of the `.so`) in the order given, from cargo's JSON artifact
    /// messages (so a custom target dir or lib name is followed).
    pub fn build_many(&self, crates: &[&FmuCrate], debug: bool) -> Result<Vec<(String, PathBuf)>> {
        let coupled = crates
            .iter()
            .any(|c| crates.iter().any(|o| c.deps.contains(&o.name)));
        let groups: Vec<Vec<&FmuCrate>> = if coupled {
            crates.iter().map(|c| vec![*c]).collect()
        } else {
            vec![crates.to_vec()]
        };
        let mut out = Vec::new();
        for g in groups {
            let built = self.cargo_build(&g, debug)?;
            for c in &g {
                let so = built
                    .iter()
                    .find(|(dir, _)| dir == &c.dir)
                    .map(|(_, so)| so.clone())
                    .with_context(|| format!("cargo built {} but reported no cdylib .so (is crate-type = [\"cdylib\", \"rlib\"] set?)", c.name))?;
                out.push((c.name.clone(), so));
            }
        }
        Ok(out)
    }

    fn cargo_build(&self, g: &[&FmuCrate], debug: bool) -> Result<Vec<(PathBuf, PathBuf)>> {
        let mut cmd = Command::new(cargo());
        cmd.current_dir(&self.root).arg("build");
        for c in g {
            cmd.args(["-p", &c.name]);
        }
        let features: Vec<String> = g.iter().map(|c| format!("{}/export", c.name)).collect();
        cmd.args(["--features", &features.join(","), "--lib"]);
        cmd.args(["--profile", if debug { "fmu-debug" } else { "fmu-release" }]);
        cmd.args(["--message-format", "json-render-diagnostics"]);
        cmd.stdout(Stdio::piped()).stderr(Stdio::inherit());
        let names: Vec<&str> = g.iter().map(|c| c.name.as_str()).collect();
        eprintln!(
            "xtask: building {} ({})",
            names.join(", "),
            if debug {
                "profile fmu-debug"
            } else {
                "profile fmu-release"
            }
        );
        let out = cmd
            .output()
            .with_context(|| format!("running cargo build for {}", names.join(", ")))?;
        if !out.status.success() {
            bail!(
                "cargo build --features {} failed ({})",
                features.join(","),
                out.status
            );
        }
        let mut found = Vec::new();
        for line in out.stdout.split(|&b| b == b'\n') {
            let Ok(m) = serde_json::from_slice::<serde_json::Value>(line) else {
                continue;
            };
            if m["reason"] != "compiler-artifact" {
                continue;
            }
            let kinds = &m["target"]["kind"];
            if !kinds
                .as_array()
                .is_some_and(|k| k.iter().any(|x| x == "cdylib"))
            {
                continue;
            }
            let Some(dir) = m["manifest_path"]
                .as_str()
                .and_then(|p| Path::new(p).parent())
                .map(Path::to_path_buf)
            else {
                continue;
            };
            for f in m["filenames"].as_array().into_iter().flatten() {
                if let Some(f) = f.as_str().filter(|f| f.ends_with(".so")) {
                    found.push((dir.clone(), PathBuf::from(f)));
                }
            }
        }
        Ok(found)
    }
}
