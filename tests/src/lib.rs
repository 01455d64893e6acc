//! Helpers of the workspace tests (tests/tests/*.rs): where the packaged FMUs are, unpacking
//! them, and a minimal FMI 2.0 Co-Simulation importer over `libloading`.
//!
//! The importer is written here independently of `fmi2_export` (own C types, own callbacks),
//! so the tests check the packaged binaries the way a third-party tool sees them.

pub mod fmi2;

use std::path::{Path, PathBuf};

/// The workspace as `cargo xtask` sees it ([`xtask::workspace::Workspace`]: root, target
/// directory, FMU crates, packaged FMUs), with the checks the tests make on it.
#[derive(Debug, Clone)]
pub struct Workspace(xtask::workspace::Workspace);

impl std::ops::Deref for Workspace {
    type Target = xtask::workspace::Workspace;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl Workspace {
    /// Query `cargo metadata` (`$CARGO` when run under cargo); fails the test if it cannot.
    pub fn load() -> Workspace {
        Workspace(xtask::workspace::Workspace::load().unwrap_or_else(|e| panic!("{e:#}")))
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
            .filter(|c| {
                !fmus
                    .iter()
                    .any(|f| f.file_stem().is_some_and(|s| s == c.name.as_str()))
            })
            .map(|c| c.name.clone())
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
    let mut z = orchestrator::archive::open(fmu)
        .unwrap_or_else(|e| panic!("{}: not a readable zip: {e}", fmu.display()));
    // the master's guards: member paths inside the archive, no links, size and count limits
    orchestrator::archive::extract_to(&mut z, &dir, &orchestrator::archive::policy().limits)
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
