//! Execution: checkpoint/restart bit-identity, atomic results on failure.

use orchestrator::algorithm::{AlgorithmConfig, AlgorithmKind, StrongCoupling};
use orchestrator::execution::{ExecError, Execution, Recording};
use orchestrator::observer::csv::CsvRecorder;
use orchestrator::slave::mock::MockSlave;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint, Value};

fn conn(a: &str, av: &str, b: &str, bv: &str) -> Connection {
    Connection {
        from: Endpoint {
            instance: a.into(),
            variable: av.into(),
        },
        to: Endpoint {
            instance: b.into(),
            variable: bv.into(),
        },
        factor: 1.0,
        offset: 0.0,
    }
}

/// A chaotic (logistic-map driven) pair with a parameter, so any state lost in a restart shows.
fn system(fail_at: Option<u64>) -> Vec<Box<dyn Slave>> {
    let a = MockSlave::builder("a")
        .real_input("u", 0.0)
        .real_output("x", 0.3, &[])
        .real_parameter("r", 3.9)
        .real_local("calls", 0.0)
        .on_step(move |v, t, _h| {
            v.reals[3] += 1.0;
            if Some(v.reals[3] as u64) == fail_at {
                return Err(format!("injected failure at t = {t}"));
            }
            let x = v.reals[1];
            v.reals[1] = v.reals[2] * x * (1.0 - x) * 0.999 + 0.001 * v.reals[0].sin().abs();
            Ok(())
        })
        .build();
    let b = MockSlave::builder("b")
        .real_input("u", 0.0)
        .real_output("y", 0.0, &[])
        .on_step(|v, t, h| {
            v.reals[1] = 0.9 * v.reals[1] + v.reals[0] * h + (t * 1e-3).cos() * 1e-6;
            Ok(())
        })
        .build();
    vec![Box::new(a), Box::new(b)]
}

fn build(kind: AlgorithmKind, strong: bool, fail_at: Option<u64>) -> Execution {
    let conns = vec![conn("a", "x", "b", "u"), conn("b", "y", "a", "u")];
    let cfg = AlgorithmConfig {
        kind,
        strong_coupling: StrongCoupling {
            enabled: strong,
            ..StrongCoupling::default()
        },
    };
    let mut e = Execution::new(
        system(fail_at),
        vec![1, 1],
        &conns,
        cfg,
        0.0,
        0.01,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[("a".into(), "r".into(), Value::Real(3.95))], Some(10.0))
        .unwrap();
    e
}

fn rows(p: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|s| s.to_string())
        .collect()
}

#[test]
fn restart_from_checkpoint_is_bit_identical() {
    for (kind, strong) in [
        (AlgorithmKind::Jacobi, false),
        (AlgorithmKind::GaussSeidel, false),
        (AlgorithmKind::GaussSeidel, true),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let full = dir.path().join("full.csv");
        let ck = dir.path().join("ck.bin");
        let mut e = build(kind, strong, None);
        let mut rec = CsvRecorder::create(&full, 1).unwrap();
        e.run_recorded(1000, &mut rec, None, Some((400, &ck)), &mut |_| {})
            .unwrap();
        // restart in a fresh execution (fresh slaves), same system
        let part = dir.path().join("part.csv");
        let mut e2 = build(kind, strong, None);
        e2.restore_checkpoint(&ck).unwrap();
        assert_eq!(e2.step_count(), 400);
        assert_eq!(e2.time(), 4.0);
        let mut rec2 = CsvRecorder::create(&part, 1).unwrap();
        e2.run_recorded(1000, &mut rec2, None, None, &mut |_| {})
            .unwrap();
        let (f, p) = (rows(&full), rows(&part));
        assert_eq!(f[0], p[0], "header");
        // full: header + rows for n = 0..=1000; part: header + n = 400..=1000
        assert_eq!(f.len(), 1002);
        assert_eq!(
            &f[401..],
            &p[1..],
            "{kind:?} strong={strong}: restarted rows differ"
        );
    }
}

#[test]
fn checkpoint_of_another_system_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("ck.bin");
    let mut e = build(AlgorithmKind::Jacobi, false, None);
    e.save_checkpoint(&ck).unwrap();
    let mut other = Execution::new(
        vec![system(None).remove(1)],
        vec![1],
        &[],
        AlgorithmConfig::default(),
        0.0,
        0.01,
        &Recording::AllOutputs,
    )
    .unwrap();
    other.initialize(&[], None).unwrap();
    let err = other.restore_checkpoint(&ck).unwrap_err();
    assert!(
        err.is_input_error() && err.to_string().contains("2 instances, this system has 1"),
        "{err}"
    );
    std::fs::write(&ck, b"garbage").unwrap();
    assert!(e
        .restore_checkpoint(&ck)
        .unwrap_err()
        .to_string()
        .contains("not a checkpoint file"));
}

#[test]
fn failure_at_step_k_keeps_exactly_k_rows_and_names_the_instance() {
    for kind in [AlgorithmKind::Jacobi, AlgorithmKind::GaussSeidel] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.csv");
        let stats = dir.path().join("r.csv.stats.json");
        let k = 7;
        let mut e = build(kind, false, Some(k));
        let mut rec = CsvRecorder::create(&out, 1).unwrap();
        let err = e
            .run_recorded(100, &mut rec, Some(&stats), None, &mut |_| {})
            .unwrap_err();
        assert!(!err.is_input_error());
        let msg = err.to_string();
        assert!(
            msg.contains("a: do_step failed") && msg.contains("injected failure"),
            "{msg}"
        );
        match &err {
            ExecError::Algorithm(a) => assert_eq!(a.instance(), Some("a")),
            other => panic!("{other}"),
        }
        let r = rows(&out);
        // header + initial row + (k-1) completed steps = k data rows
        assert_eq!(r.len(), 1 + k as usize, "{kind:?}: {r:?}");
        assert_eq!(r[0], "\"time\",\"a.x\",\"b.y\"");
        let s = std::fs::read_to_string(&stats).unwrap();
        assert!(s.contains("injected failure"), "{s}");
        // no temporary files left behind
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(left.len(), 2, "{left:?}");
    }
}

#[test]
fn bad_values_are_input_errors_before_any_step() {
    let mut e = Execution::new(
        system(None),
        vec![1, 1],
        &[],
        AlgorithmConfig::default(),
        0.0,
        0.01,
        &Recording::AllOutputs,
    )
    .unwrap();
    let err = e
        .initialize(
            &[("a".into(), "r".into(), Value::String("fast".into()))],
            None,
        )
        .unwrap_err();
    assert!(err.is_input_error());
    assert_eq!(err.to_string(), "a.r: Real value expected, found \"fast\"");
    let err = e
        .initialize(&[("a".into(), "x".into(), Value::Real(1.0))], None)
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("only parameters and inputs can be set"),
        "{err}"
    );
    let err = e
        .initialize(&[("zz".into(), "x".into(), Value::Real(1.0))], None)
        .unwrap_err();
    assert!(err.to_string().contains("unknown instance \"zz\""), "{err}");
}

#[test]
fn uncommitted_results_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.csv");
    {
        let _rec = CsvRecorder::create(&out, 1).unwrap();
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
