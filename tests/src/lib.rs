//! Helpers of the workspace tests (tests/tests/*.rs): where the packaged FMUs are, unpacking
//! them, and a minimal FMI 2.0 Co-Simulation importer over `libloading`.
//!
//! The importer is written here independently of `fmi2_export` (own C types, own callbacks),
//! so the tests check the packaged binaries the way a third-party tool sees them.

pub mod fmi2;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace as `cargo metadata` describes it.
#[derive(Debug, Clone)]
pub struct Workspace {
    pub root: PathBuf,
    pub target_dir: PathBuf,
    /// FMU crates (packages under fmus/ with a feature `export`): (name, directory), sorted.
    pub fmu_crates: Vec<(String, PathBuf)>,
}

impl Workspace {
    /// Query `cargo metadata` (`$CARGO` when run under cargo).
    pub fn load() -> Workspace {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml");
        let out = Command::new(cargo)
            .args([
                "metadata",
                "--format-version",
                "1",
                "--no-deps",
                "--manifest-path",
            ])
            .arg(&manifest)
            .output()
            .expect("running cargo metadata");
        assert!(
            out.status.success(),
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value =
            serde_json::from_slice(&out.stdout).expect("cargo metadata JSON");
        let root = PathBuf::from(v["workspace_root"].as_str().expect("workspace_root"));
        let target_dir = PathBuf::from(v["target_directory"].as_str().expect("target_directory"));
        let fmus = root.join("fmus");
        let mut fmu_crates = Vec::new();
        for p in v["packages"].as_array().expect("packages") {
            let name = p["name"].as_str().unwrap_or_default().to_string();
            let dir = PathBuf::from(p["manifest_path"].as_str().unwrap_or_default())
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default();
            if dir.starts_with(&fmus) && p["features"].get("export").is_some() {
                fmu_crates.push((name, dir));
            }
        }
        fmu_crates.sort();
        Workspace {
            root,
            target_dir,
            fmu_crates,
        }
    }

    /// `<target-dir>/fmu`, where `cargo xtask package` writes.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target_dir.join("fmu")
    }

    /// Every `<target-dir>/fmu/*.fmu`, sorted.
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

    /// The packaged FMUs, failing the test (with the command to run) when there are none.
    pub fn require_fmus(&self) -> Vec<PathBuf> {
        let fmus = self.packaged_fmus();
        assert!(
            !fmus.is_empty(),
            "no FMU packaged in {}: run `cargo xtask package` first (scripts/test.sh does)",
            self.fmu_dir().display()
        );
        fmus
    }

    /// FMU crates that have no packaged `.fmu`.
    pub fn unpackaged_crates(&self) -> Vec<String> {
        let fmus = self.packaged_fmus();
        self.fmu_crates
            .iter()
            .filter(|(n, _)| {
                !fmus
                    .iter()
                    .any(|f| f.file_stem().is_some_and(|s| s == n.as_str()))
            })
            .map(|(n, _)| n.clone())
            .collect()
    }
}

/// An `.fmu` unpacked into a directory.
#[derive(Debug, Clone)]
pub struct Unpacked {
    pub fmu: PathBuf,
    pub dir: PathBuf,
    pub xml: String,
    pub md: modeldesc::ModelDescription,
}

impl Unpacked {
    /// `binaries/linux64/<modelIdentifier>.so`.
    pub fn so(&self) -> PathBuf {
        self.dir
            .join("binaries/linux64")
            .join(format!("{}.so", self.md.model_identifier()))
    }
    /// `file:///…/resources` (FMI 2.0 `fmuResourceLocation`), whether or not the folder exists.
    pub fn resource_uri(&self) -> String {
        format!("file://{}", self.dir.join("resources").display())
    }
    /// Archive entry names, in archive order.
    pub fn entry_names(&self) -> Vec<String> {
        let f = std::fs::File::open(&self.fmu).expect("open fmu");
        let mut z = zip::ZipArchive::new(f).expect("fmu is a zip");
        (0..z.len())
            .map(|i| z.by_index(i).expect("entry").name().to_string())
            .collect()
    }
}

/// Unpack `fmu` into `<dest_root>/<file stem>/` (replacing what was there) and parse its
/// description.
pub fn unpack(fmu: &Path, dest_root: &Path) -> Unpacked {
    let stem = fmu
        .file_stem()
        .and_then(|s| s.to_str())
        .expect("fmu file name");
    let dir = dest_root.join(stem);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create unpack dir");
    let f = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut z =
        zip::ZipArchive::new(f).unwrap_or_else(|e| panic!("{}: not a zip: {e}", fmu.display()));
    z.extract(&dir)
        .unwrap_or_else(|e| panic!("{}: extract: {e}", fmu.display()));
    let xml_path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path)
        .unwrap_or_else(|e| panic!("{}: {e}", xml_path.display()));
    let md = modeldesc::from_xml(&format!("{}!modelDescription.xml", fmu.display()), &xml)
        .unwrap_or_else(|e| panic!("{e}"));
    Unpacked {
        fmu: fmu.to_path_buf(),
        dir,
        xml,
        md,
    }
}
