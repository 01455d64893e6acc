//! FMU logging as the master asks for it: off unless requested (`loggingOn = fmi2False`),
//! messages echoed as they arrive with the instance name, a bounded sink, warning and error
//! counts per instance in the run statistics, and the same results with logging on or off.
//! The tests on the packaged project FMUs are skipped (with a note) when they have not been
//! packaged.

mod common;

use orchestrator::fmu::{FmuLibrary, LogSettings, LogWriter};
use orchestrator::run::{instantiate_logged, run_system, LogOptions, RunOptions};
use orchestrator::slave::Slave;
use orchestrator::system::SystemStructure;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// A writer whose bytes the test can read back.
#[derive(Clone, Default)]
struct Captured(Arc<Mutex<Vec<u8>>>);

impl Write for Captured {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Captured {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.0.lock().unwrap()).into_owned()
    }
    fn writer(&self) -> LogWriter {
        Arc::new(Mutex::new(self.clone()))
    }
}

fn step_cylinder(s: &mut dyn Slave, steps: usize) {
    s.setup(0.0, None).unwrap();
    s.enter_initialization().unwrap();
    s.exit_initialization().unwrap();
    for n in 0..steps {
        s.do_step(n as f64 * 0.005, 0.005).unwrap();
    }
}

#[test]
fn instances_are_created_with_logging_off_unless_asked() {
    let Some(d) = common::packaged_fmus() else {
        return;
    };
    let lib = FmuLibrary::load(&d.join("sahc_cylinder.fmu")).unwrap();
    // off: the FMU forwards no OK-status message (its instantiation and step events)
    let mut quiet = lib.instantiate("quiet").unwrap();
    step_cylinder(&mut quiet, 10);
    assert!(quiet.take_log().is_empty());
    assert_eq!(quiet.log_counts().info, 0);
    // on: every step's event arrives, echoed as it arrives with the instance name
    let out = Captured::default();
    let on = LogSettings {
        enabled: true,
        categories: Vec::new(),
        writer: Some(out.writer()),
    };
    let mut loud = lib.instantiate_logged("loud", &on).unwrap();
    step_cylinder(&mut loud, 10);
    let text = out.text();
    let steps = text
        .lines()
        .filter(|l| l.starts_with("loud [ok] logEvents: fmi2DoStep: t = "))
        .count();
    assert_eq!(steps, 10, "{text}");
    assert!(loud.log_counts().info >= 10);
}

#[test]
fn logging_only_the_listed_categories() {
    let Some(d) = common::packaged_fmus() else {
        return;
    };
    let lib = FmuLibrary::load(&d.join("sahc_cylinder.fmu")).unwrap();
    let out = Captured::default();
    let physics_only = LogSettings {
        enabled: true,
        categories: vec!["logPhysics".into()],
        writer: Some(out.writer()),
    };
    let mut s = lib.instantiate_logged("cyl", &physics_only).unwrap();
    step_cylinder(&mut s, 10);
    assert!(
        !out.text().contains("logEvents"),
        "logEvents was not asked for: {}",
        out.text()
    );
    // a category the FMU does not declare is refused at instantiation, naming it
    let bad = LogSettings {
        enabled: true,
        categories: vec!["logNoSuchThing".into()],
        writer: None,
    };
    let e = lib.instantiate_logged("cyl2", &bad).err().expect("refused");
    assert!(e.to_string().contains("logNoSuchThing"), "{e}");
}

#[test]
fn the_sink_keeps_a_bounded_number_of_messages() {
    let Some(d) = common::packaged_fmus() else {
        return;
    };
    let lib = FmuLibrary::load(&d.join("sahc_cylinder.fmu")).unwrap();
    let on = LogSettings {
        enabled: true,
        ..LogSettings::default()
    };
    let mut s = lib.instantiate_logged("cyl", &on).unwrap();
    step_cylinder(&mut s, 5000);
    let kept = s.take_log();
    assert!(s.log_counts().info >= 5000);
    assert!(!kept.is_empty() && kept.len() <= 64, "{} kept", kept.len());
    // the newest are kept
    assert!(
        kept.last().unwrap().message.contains("-> 25"),
        "{:?}",
        kept.last()
    );
}

#[test]
fn error_messages_are_counted_and_attached_to_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::build_ctest_fmu(dir.path());
    let lib = FmuLibrary::load(&fmu).unwrap();
    let mut s = lib.instantiate("wreck").unwrap();
    s.setup(0.0, None).unwrap();
    s.enter_initialization().unwrap();
    s.exit_initialization().unwrap();
    s.set_real(&[0], &[-1.0]).unwrap();
    let e = s.do_step(0.0, 0.1).expect_err("negative input fails");
    assert!(e.to_string().contains("negative input u = -1"), "{e}");
    assert_eq!(s.log_counts().errors, 1);
}

fn run_oracle(sys: &SystemStructure, out: &Path, log: LogOptions) -> String {
    let mut o = RunOptions::new("oracle.ssd", out);
    o.stop = Some(20.0);
    o.log = log;
    let settings = o.log.settings().unwrap();
    let slaves = instantiate_logged(sys, &mut BTreeMap::new(), &settings).unwrap();
    let stats = run_system(sys, slaves, &o, &mut |_, _| {}).unwrap();
    // every instance appears in the statistics with its log counts
    assert_eq!(stats.instances.len(), sys.components.len());
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn results_are_bit_identical_with_logging_on_and_off() {
    let Some(sys) = common::oracle_system() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let off = run_oracle(&sys, &dir.path().join("off.csv"), LogOptions::default());
    let log_file = dir.path().join("run.log");
    let on = run_oracle(
        &sys,
        &dir.path().join("on.csv"),
        LogOptions {
            enabled: true,
            categories: Vec::new(),
            file: Some(log_file.clone()),
        },
    );
    assert!(off == on, "logging changed the results");
    let log = std::fs::read_to_string(&log_file).unwrap();
    // 20 s of 5 ms steps of the nine cylinders, each logged with its instance name
    for k in 1..=9 {
        let n = log
            .lines()
            .filter(|l| l.starts_with(&format!("sahc_{k} [ok] logEvents: fmi2DoStep")))
            .count();
        assert_eq!(n, 4000, "sahc_{k}");
    }
    // the statistics file carries the counts per instance
    let stats = std::fs::read_to_string(dir.path().join("on.csv.stats.json")).unwrap();
    let j: serde_json::Value = serde_json::from_str(&stats).unwrap();
    let inst = j["instances"].as_array().unwrap();
    for i in inst {
        assert!(
            i["log"]["warnings"].is_u64() && i["log"]["errors"].is_u64(),
            "{i}"
        );
    }
    let cyl = inst.iter().find(|i| i["instance"] == "sahc_1").unwrap();
    assert!(cyl["log"]["info"].as_u64().unwrap() >= 4000, "{cyl}");
}
