//! Faulty conditions: an FMU that returns `fmi2Discard`, `fmi2Error` or
//! `fmi2Fatal` in the middle of a run of the salvage system stops the run with an error that
//! names the instance, the status, the step and the time; the result file written so far is
//! committed, readable, finite, and equal row for row to the same rows of a run without the
//! fault; `<output>.stats.json` names the error; no temporary file is left behind.
//!
//! The failing FMU is `tests/thirdparty/cfault` (plain C, independent of the project's Rust
//! FMI layer), compiled here with `cc` and added as a 13th component to
//! examples/salvage/oracle.ssd, its input fed from `wreck.heave`. The salvage FMUs are the
//! packaged ones (`cargo xtask package`, as scripts/test.sh runs first).

use orchestrator::execution::ExecError;
use orchestrator::run::{instantiate, run_system, RunOptions};
use orchestrator::system::{load_with, Component, Connection, Endpoint, LoadOptions, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use workspace_tests::Workspace;

/// Compile tests/thirdparty/cfault into `<dir>/cfault.fmu`.
fn build_cfault(dir: &Path) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("thirdparty/cfault");
    let so = dir.join("cfault.so");
    let st = std::process::Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-Wall", "-o"])
        .arg(&so)
        .arg(src.join("cfault.c"))
        .status()
        .expect("run cc (a C compiler is needed for the fault FMU)");
    assert!(st.success(), "cc tests/thirdparty/cfault/cfault.c failed");
    let fmu = dir.join("cfault.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let opt = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opt).unwrap();
    z.write_all(&std::fs::read(src.join("modelDescription.xml")).unwrap())
        .unwrap();
    z.start_file("binaries/linux64/cfault.so", opt).unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    fmu
}

/// The oracle salvage system (Hs 5 m, Tp 12 s: preset 6) with `fault` appended.
fn system_with_fault(
    dir: &Path,
    fail_at: i32,
    status: i32,
) -> orchestrator::system::SystemStructure {
    let ws = Workspace::load();
    ws.require_fmus();
    let path = ws.root.join("examples/salvage/oracle.ssd");
    let opts = LoadOptions {
        fmu_dirs: vec![ws.fmu_dir()],
        require_fmus: true,
    };
    let mut sys = load_with(&path, &opts)
        .unwrap_or_else(|e| panic!("load {}: {e}", path.display()))
        .system;
    sys.components.push(Component {
        name: "fault".into(),
        fmu: build_cfault(dir),
        decimation: 1,
        parameters: vec![
            ("fail_at_step".into(), Value::Integer(fail_at)),
            ("fail_status".into(), Value::Integer(status)),
        ],
    });
    sys.connections.push(Connection {
        from: Endpoint {
            instance: "wreck".into(),
            variable: "heave".into(),
        },
        to: Endpoint {
            instance: "fault".into(),
            variable: "u".into(),
        },
        factor: 1.0,
        offset: 0.0,
    });
    for c in sys.components.iter_mut().filter(|c| c.name == "barge") {
        c.parameters.push(("preset".into(), Value::Integer(6)));
    }
    sys
}

fn run(
    sys: &orchestrator::system::SystemStructure,
    out: &Path,
) -> Result<orchestrator::observer::stats::RunStats, ExecError> {
    let mut o = RunOptions::new(&sys.source, out);
    o.stop = Some(2.0);
    run_system(sys, instantiate(sys)?, &o, &mut |_, _| {})
}

fn lines(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .lines()
        .map(String::from)
        .collect()
}

#[test]
fn mid_run_discard_error_fatal_stop_with_a_named_error_and_keep_the_rows() {
    const FAIL_AT: i32 = 150; // the 150th doStep: step index 149, t = 0.745 s
    let dir = tempfile::tempdir().unwrap();
    // reference: the same system, the fault never fires
    let ref_out = dir.path().join("ok.csv");
    let sys_ok = system_with_fault(dir.path(), 0, 3);
    let st = run(&sys_ok, &ref_out).expect("run without fault");
    assert_eq!(st.base_steps, 400);
    let reference = lines(&ref_out);
    assert_eq!(reference.len(), 402, "header + 401 rows");
    let columns = reference[0].split(',').count();
    assert!(
        columns > 60,
        "all outputs of 13 instances: {columns} columns"
    );

    for (status, name) in [(2, "fmi2Discard"), (3, "Error"), (4, "Fatal")] {
        let sub = dir.path().join(format!("s{status}"));
        std::fs::create_dir(&sub).unwrap();
        let out = sub.join("r.csv");
        let sys = system_with_fault(&sub, FAIL_AT, status);
        let err = run(&sys, &out).expect_err("the fault must stop the run");
        let msg = err.to_string();
        assert!(!err.is_input_error(), "{name}: a simulation failure: {msg}");
        match &err {
            ExecError::Algorithm(a) => assert_eq!(a.instance(), Some("fault"), "{msg}"),
            other => panic!("{name}: algorithm error expected, got {other}"),
        }
        assert!(
            msg.contains("step 149") && msg.contains("t = 0.745 s") && msg.contains(name),
            "{name}: the error names step, time and status: {msg}"
        );
        if status != 2 {
            // Error / Fatal: the FMU's own log message is attached
            assert!(msg.contains("cfault: injected"), "{msg}");
        }
        eprintln!("{name}: {msg}");
        // rows so far: header + t = 0 + 149 completed steps, byte-equal to the reference
        let kept = lines(&out);
        assert_eq!(kept.len(), 1 + FAIL_AT as usize, "{name}: rows kept");
        assert_eq!(&kept[..], &reference[..kept.len()], "{name}: rows differ");
        for l in &kept[1..] {
            for x in l.split(',') {
                let v: f64 = x.parse().unwrap_or_else(|_| panic!("{name}: {x:?} in {l}"));
                assert!(v.is_finite(), "{name}: non-finite {x} in {l}");
            }
        }
        let stats: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(sub.join("r.csv.stats.json")).unwrap())
                .unwrap();
        let e = stats["error"].as_str().unwrap_or_default();
        assert!(e.contains("fault") && e.contains("step 149"), "stats: {e}");
        assert_eq!(stats["base_steps"], 149, "stats: steps completed");
        let mut left: Vec<String> = std::fs::read_dir(&sub)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        left.sort();
        assert!(left.is_empty(), "{name}: temporary files left: {left:?}");
    }
}
