//! The stepping loop on FMU instances (the direct calls of the sweeps): a failing
//! `fmi2DoStep` ends the run at its step with the instance, the call and the FMU's message,
//! under both algorithms; a run that does not fail steps every instance every base step.

mod common;

use orchestrator::algorithm::{AlgorithmConfig, AlgorithmKind, StrongCoupling};
use orchestrator::execution::{Execution, Recording};
use orchestrator::fmu::FmuLibrary;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint, Value};
use std::sync::Arc;

/// `a.y → b.u` with `factor`, both instances of the C test FMU (`y += k·u·h`, and
/// `fmi2DoStep` refuses a negative `u` with fmi2Error), `a.u = 1`, h = 0.1 s.
fn chain(lib: &Arc<FmuLibrary>, kind: AlgorithmKind, factor: f64) -> Execution {
    let slaves: Vec<Box<dyn Slave>> = ["a", "b"]
        .iter()
        .map(|n| Box::new(lib.instantiate(n).unwrap()) as Box<dyn Slave>)
        .collect();
    let conns = vec![Connection {
        from: Endpoint {
            instance: "a".into(),
            variable: "y".into(),
        },
        to: Endpoint {
            instance: "b".into(),
            variable: "u".into(),
        },
        factor,
        offset: 0.0,
    }];
    let cfg = AlgorithmConfig {
        kind,
        strong_coupling: StrongCoupling::default(),
    };
    let rec = Recording::Variables(vec![]);
    let mut e = Execution::new(slaves, vec![1, 1], &conns, cfg, 0.0, 0.1, &rec).unwrap();
    e.initialize(&[("a".into(), "u".into(), Value::Real(1.0))], None)
        .unwrap();
    e
}

#[test]
fn a_failing_fmu_step_names_the_instance_the_call_and_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let lib = FmuLibrary::load(&common::build_ctest_fmu(dir.path())).unwrap();
    // Gauss-Seidel: b sees a's new output in the same step and fails in step 0; Jacobi: b
    // sees it one step later and fails in step 1.
    for (kind, step) in [(AlgorithmKind::GaussSeidel, 0), (AlgorithmKind::Jacobi, 1)] {
        let mut e = chain(&lib, kind, -1.0);
        let err = e
            .run_until(5, &mut [], None, &mut |_| {})
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!("step {step} "))
                && err.contains("b: fmi2DoStep failed (Error)")
                && err.contains("negative input u = -0.1"),
            "{kind:?}: {err}"
        );
        assert_eq!(e.step_count(), step, "{kind:?}");
    }
}

#[test]
fn every_fmu_instance_steps_once_per_base_step() {
    let dir = tempfile::tempdir().unwrap();
    let lib = FmuLibrary::load(&common::build_ctest_fmu(dir.path())).unwrap();
    for kind in [AlgorithmKind::GaussSeidel, AlgorithmKind::Jacobi] {
        let mut e = chain(&lib, kind, 2.0);
        e.run_until(7, &mut [], None, &mut |_| {}).unwrap();
        let steps: Vec<u64> = e.algorithm().stats().iter().map(|s| s.steps).collect();
        assert_eq!(steps, vec![7, 7], "{kind:?}");
        // a.y = 0.7 after 7 steps of u = 1; b integrates 2·a.y, which it sees at t_{n+1}
        // (Gauss-Seidel) or t_n (Jacobi)
        let b_y: f64 = match kind {
            AlgorithmKind::GaussSeidel => (1..=7).map(|k| 2.0 * 0.1 * k as f64 * 0.1).sum(),
            AlgorithmKind::Jacobi => (0..7).map(|k| 2.0 * 0.1 * k as f64 * 0.1).sum(),
        };
        let mut y = [0.0];
        e.slaves_mut()[1].get_real(&[1], &mut y).unwrap();
        assert!((y[0] - b_y).abs() < 1e-12, "{kind:?}: {} vs {b_y}", y[0]);
    }
}
