//! A slave that ends the simulation the standard way (`fmi2DoStep` returns `fmi2Discard` and
//! `fmi2GetBooleanStatus(fmi2Terminated)` is true), on a C FMU that behaves like the FMI
//! Reference FMUs' Stair (tests/fixtures/stair_fmu.c): the run ends at that step with its row
//! recorded, exit code 0, the instance and time in the summary line and the stats; sweeps keep
//! the case as terminated by the model. A discard without termination stays an error.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn master() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sahc-master"))
}

/// Compile the Stair-like FMU and pack it as `<dir>/stair.fmu`.
fn build_stair_fmu(dir: &Path) -> PathBuf {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let so = dir.join("stair.so");
    let st = Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-o"])
        .arg(&so)
        .arg(fixtures.join("stair_fmu.c"))
        .arg("-lm")
        .status()
        .expect("run cc");
    assert!(st.success(), "cc failed on stair_fmu.c");
    let md = std::fs::read_to_string(fixtures.join("stair_modelDescription.xml")).unwrap();
    let fmu = dir.join("stair.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let opt = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opt).unwrap();
    z.write_all(md.as_bytes()).unwrap();
    z.start_file("binaries/linux64/stair.so", opt).unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    fmu
}

/// The Stair FMU beside a ctest instance `c1` (y' = k·u with u = 1, so y = t) at 0.2 s:
/// the other slave must step through the terminating step too.
fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    build_stair_fmu(dir.path());
    common::build_ctest_fmu(dir.path());
    let osp = dir.path().join("OspSystemStructure.xml");
    std::fs::write(
        &osp,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.2</BaseStepSize>
  <Simulators>
    <Simulator name="m" source="stair.fmu"/>
    <Simulator name="c1" source="ctest.fmu"><InitialValues><InitialValue variable="u"><Real value="1"/></InitialValue></InitialValues></Simulator>
  </Simulators>
  <Connections/>
</OspSystemStructure>
"#,
    )
    .unwrap();
    (dir, osp)
}

fn run(sys: &Path, out: &Path, extra: &[&str]) -> Output {
    master()
        .arg("run")
        .arg(sys)
        .args(["--stop", "10", "--quiet", "--output"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn rows(p: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn terminate_request_ends_the_run_at_that_step_with_exit_0() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    let o = run(&sys, &out, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("terminated by the model: m at t = 9 s"),
        "summary line names instance and time: {stderr}"
    );
    let (header, rows) = rows(&out);
    let counter = header.iter().position(|h| h == "m.counter").unwrap();
    let y = header.iter().position(|h| h == "c1.y").unwrap();
    // rows at 0, 0.2, ..., 9.0 (as the Reference FMUs' own Stair output and fmpy keep them)
    assert_eq!(rows.len(), 46, "rows 0 .. 9 s every 0.2 s");
    let last = rows.last().unwrap();
    assert!((last[0] - 9.0).abs() < 1e-9, "last row at t = {}", last[0]);
    assert_eq!(
        last[counter], 10.0,
        "the final row holds the counter after the event"
    );
    assert!(
        (last[y] - 9.0).abs() < 1e-9,
        "the other slave stepped through the final step: c1.y = {}",
        last[y]
    );
    // the counter is the time's integer part + 1 before, as the FMU's events say
    for r in &rows[..rows.len() - 1] {
        assert_eq!(r[counter], (r[0] + 1e-9).floor() + 1.0, "row {r:?}");
    }
    let stats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("res.csv.stats.json")).unwrap())
            .unwrap();
    let t = &stats["terminated_by_model"];
    assert_eq!(t["instance"], "m", "{stats}");
    assert_eq!(t["time"].as_f64(), Some(9.0), "{stats}");
    assert_eq!(t["step"].as_u64(), Some(45), "{stats}");
    assert!(stats["error"].is_null(), "{stats}");
}

#[test]
fn terminate_request_records_the_final_row_off_the_recording_grid() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    // every 4th step: 0, 0.8, ..., 8.8 and then the final row at 9.0 (step 45 is no multiple)
    let o = run(&sys, &out, &["--record-every", "4"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (_, rows) = rows(&out);
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert!((times[times.len() - 2] - 8.8).abs() < 1e-9, "{times:?}");
    assert!((times[times.len() - 1] - 9.0).abs() < 1e-9, "{times:?}");
}

#[test]
fn discard_without_terminate_request_stays_an_error() {
    let (dir, sys) = setup();
    let out = dir.path().join("res.csv");
    let o = run(&sys, &out, &["--set", "m.announce_terminate=false"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("m discarded the step (fmi2Discard)"),
        "{stderr}"
    );
    assert!(!stderr.contains("terminated by the model"), "{stderr}");
}

#[test]
fn sweep_keeps_a_terminated_case_as_terminated_not_failed() {
    let (dir, sys) = setup();
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            r#"system = "{}"
stop = 10.0
output_dir = "out"
[[case]]
name = "ends"
[[case]]
name = "discards"
set = {{ "m.announce_terminate" = false }}
"#,
            sys.file_name().unwrap().to_string_lossy()
        ),
    )
    .unwrap();
    let o = master().arg("sweep").arg(&sweep).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    // one real failure among two: exit 3, and only that case counts as failed
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("1 of 2 cases failed"), "{stderr}");
    assert!(
        stderr.contains("ok    ends") && stderr.contains("terminated by the model: m at t = 9 s"),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("out/sweep-summary.json")).unwrap())
            .unwrap();
    let ends = &summary[0];
    assert_eq!(ends["name"], "ends");
    assert_eq!(ends["ok"], true, "{summary}");
    assert_eq!(ends["terminated_by_model"]["instance"], "m", "{summary}");
    assert_eq!(summary[1]["ok"], false, "{summary}");
    assert!(summary[1]["terminated_by_model"].is_null(), "{summary}");
}
