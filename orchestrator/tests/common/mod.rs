//! Test helpers: build the C test FMU (tests/fixtures/ctest_fmu.c) into a `.fmu` archive.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};

/// Compile the C test FMU and pack it as `<dir>/ctest.fmu`.
pub fn build_ctest_fmu(dir: &Path) -> PathBuf {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let md = std::fs::read_to_string(fixtures.join("ctest_modelDescription.xml")).unwrap();
    build_ctest_fmu_with(dir, "ctest.fmu", &md)
}

/// Compile the C test FMU (once per `dir`) and pack it with the model description `md` as
/// `<dir>/<file_name>` (variants with other units, types or feedthrough for the checks; the
/// binary serves Real value references 0..=2 only).
pub fn build_ctest_fmu_with(dir: &Path, file_name: &str, md: &str) -> PathBuf {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let so = dir.join("ctest.so");
    if !so.is_file() {
        let st = std::process::Command::new("cc")
            .args(["-shared", "-fPIC", "-O2", "-o"])
            .arg(&so)
            .arg(fixtures.join("ctest_fmu.c"))
            .status()
            .expect("run cc");
        assert!(st.success(), "cc failed");
    }
    let fmu = dir.join(file_name);
    let f = std::fs::File::create(&fmu).unwrap();
    let mut z = zip::ZipWriter::new(f);
    let opt = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opt).unwrap();
    z.write_all(md.as_bytes()).unwrap();
    z.start_file("binaries/linux64/ctest.so", opt).unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.add_directory("resources/", opt).unwrap();
    z.finish().unwrap();
    fmu
}

/// An OSP system: `n` ctest instances `c1..cn` in a chain c1.y -> c2.u -> ..., with k = i.
pub fn write_chain_osp(dir: &Path, n: usize, base_step: f64) -> PathBuf {
    let mut sims = String::new();
    for i in 1..=n {
        sims.push_str(&format!(
            "    <Simulator name=\"c{i}\" source=\"ctest.fmu\"><InitialValues><InitialValue variable=\"k\"><Real value=\"{i}\"/></InitialValue></InitialValues></Simulator>\n"
        ));
    }
    let mut conns = String::new();
    for i in 1..n {
        conns.push_str(&format!(
            "    <VariableConnection><Variable simulator=\"c{i}\" name=\"y\"/><Variable simulator=\"c{}\" name=\"u\"/></VariableConnection>\n",
            i + 1
        ));
    }
    let xml = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{base_step}</BaseStepSize>
  <Simulators>
{sims}  </Simulators>
  <Connections>
{conns}  </Connections>
</OspSystemStructure>
"#
    );
    let p = dir.join("OspSystemStructure.xml");
    std::fs::write(&p, xml).unwrap();
    p
}

/// The packaged FMUs of the salvage system (`$CARGO_TARGET_DIR/fmu` or `target/fmu`), or `None`
/// with a SKIPPED message when `cargo xtask package` has not run.
pub fn packaged_fmus() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let d = target.join("fmu");
    let need = [
        "barge_motion",
        "sahc_cylinder",
        "sling_set",
        "wreck_dynamics",
        "sensor_filter",
    ];
    if need.iter().all(|n| d.join(format!("{n}.fmu")).is_file()) {
        Some(d)
    } else {
        eprintln!(
            "SKIPPED: packaged FMUs not found in {} (run `cargo xtask package`)",
            d.display()
        );
        None
    }
}

/// `examples/salvage/oracle.ssd` loaded against the packaged FMUs.
pub fn oracle_system() -> Option<orchestrator::system::SystemStructure> {
    let d = packaged_fmus()?;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/salvage/oracle.ssd");
    let opts = orchestrator::system::LoadOptions {
        fmu_dirs: vec![d],
        require_fmus: true,
    };
    Some(
        orchestrator::system::load_with(&path, &opts)
            .expect("load oracle.ssd")
            .system,
    )
}
