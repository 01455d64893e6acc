//! Algorithms on mock slaves with known answers.

use orchestrator::algorithm::{AlgorithmConfig, AlgorithmError, AlgorithmKind, StrongCoupling};
use orchestrator::execution::{ExecError, Execution, Recording};
use orchestrator::observer::{Observer, ObserverError};
use orchestrator::slave::mock::MockSlave;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint};
use std::sync::{Arc, Mutex};

/// Collects rows in memory.
#[derive(Default)]
struct Memory {
    columns: Vec<String>,
    rows: Vec<(u64, f64, Vec<f64>)>,
}
impl Observer for Memory {
    fn start(&mut self, c: &[String]) -> Result<(), ObserverError> {
        self.columns = c.to_vec();
        Ok(())
    }
    fn record(&mut self, n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError> {
        self.rows.push((n, t, row.to_vec()));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
}
impl Memory {
    fn col(&self, name: &str) -> Vec<f64> {
        let k = self.columns.iter().position(|c| c == name).expect("column");
        self.rows.iter().map(|r| r.2[k]).collect()
    }
}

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

fn cfg(kind: AlgorithmKind) -> AlgorithmConfig {
    AlgorithmConfig {
        kind,
        strong_coupling: StrongCoupling::default(),
    }
}

/// y = time (no feedthrough).
fn clock(name: &str) -> Box<dyn Slave> {
    Box::new(
        MockSlave::builder(name)
            .real_output("y", 0.0, &[])
            .on_update(|v, t| v.reals[0] = t)
            .build(),
    )
}
/// y = u + 1 (feedthrough).
fn adder(name: &str) -> Box<dyn Slave> {
    Box::new(
        MockSlave::builder(name)
            .real_input("u", 0.0)
            .real_output("y", 0.0, &["u"])
            .on_update(|v, _| v.reals[1] = v.reals[0] + 1.0)
            .build(),
    )
}

fn run(mut exe: Execution, n: u64) -> Result<Memory, ExecError> {
    let mut m = Memory::default();
    exe.start_observers(&mut [&mut m])?;
    exe.run_until(n, &mut [&mut m], None, &mut |_| {})?;
    Ok(m)
}

fn chain(kind: AlgorithmKind) -> Execution {
    // declared out of order on purpose: the order must come from the connections
    let slaves = vec![adder("c"), adder("b"), clock("a")];
    let conns = vec![conn("a", "y", "b", "u"), conn("b", "y", "c", "u")];
    let mut e = Execution::new(
        slaves,
        vec![1; 3],
        &conns,
        cfg(kind),
        0.0,
        0.5,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    e
}

#[test]
fn gauss_seidel_chained_adders_have_no_lag() {
    let e = chain(AlgorithmKind::GaussSeidel);
    assert_eq!(
        e.algorithm().order(),
        vec![vec!["a".to_string()], vec!["b".into()], vec!["c".into()]]
    );
    let m = run(e, 6).unwrap();
    let c = m.col("c.y");
    for (k, r) in m.rows.iter().enumerate() {
        assert_eq!(c[k], r.1 + 2.0, "t = {}", r.1);
    }
}

#[test]
fn jacobi_fed_through_output_lags_one_macro_step_per_link() {
    let m = run(chain(AlgorithmKind::Jacobi), 6).unwrap();
    let b = m.col("b.y");
    let c = m.col("c.y");
    // initialization settles the chain at t0
    assert_eq!((b[0], c[0]), (1.0, 2.0));
    for k in 1..m.rows.len() {
        let t_prev = m.rows[k - 1].1;
        assert_eq!(b[k], t_prev + 1.0, "b.y(t_{k}) = a.y(t_{}) + 1", k - 1);
        let t_prev2 = if k >= 2 { m.rows[k - 2].1 } else { 0.0 };
        assert_eq!(c[k], t_prev2 + 2.0, "c.y lags two steps through two links");
    }
}

/// One mass of a two-mass oscillator, RK4 with 10 sub-steps, input held over the step.
/// Mass 1: m1 x1'' = -k1 x1 + k12 (x2 - x1), input x2, output x1.
/// Mass 2: m2 x2'' = k12 (x1 - x2),          input x1, output x2.
fn mass(name: &str, k_wall: f64, k12: f64, x0: f64) -> Box<dyn Slave> {
    // reals: 0 input (other x), 1 output x, 2 local v
    Box::new(
        MockSlave::builder(name)
            .real_input("other", 0.0)
            .real_output("x", x0, &[])
            .real_local("v", 0.0)
            .on_step(move |v, _t, h| {
                let xo = v.reals[0];
                let f = |x: f64| -k_wall * x + k12 * (xo - x);
                let n = 10;
                let dt = h / n as f64;
                let (mut x, mut u) = (v.reals[1], v.reals[2]);
                for _ in 0..n {
                    let (k1x, k1v) = (u, f(x));
                    let (k2x, k2v) = (u + 0.5 * dt * k1v, f(x + 0.5 * dt * k1x));
                    let (k3x, k3v) = (u + 0.5 * dt * k2v, f(x + 0.5 * dt * k2x));
                    let (k4x, k4v) = (u + dt * k3v, f(x + dt * k3x));
                    x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                    u += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
                }
                v.reals[1] = x;
                v.reals[2] = u;
                Ok(())
            })
            .build(),
    )
}

/// Closed form for m1 = m2 = 1, k1 = k12 = 1, x(0) = (1, 0), v(0) = 0.
fn oscillator_exact(t: f64) -> (f64, f64) {
    // K = [[2, -1], [-1, 1]]: eigenvalues (3 ± √5)/2, eigenvectors (1, (2-λ)).
    let mut x = (0.0, 0.0);
    for s in [-1.0, 1.0] {
        let lam: f64 = (3.0 + s * 5f64.sqrt()) / 2.0;
        let (a, b) = (1.0, 2.0 - lam);
        let nrm = (a * a + b * b).sqrt();
        let (a, b) = (a / nrm, b / nrm);
        let c = a * 1.0 * (lam.sqrt() * t).cos();
        x.0 += a * c;
        x.1 += b * c;
    }
    x
}

fn oscillator_error(kind: AlgorithmKind, h: f64, t_end: f64) -> f64 {
    let slaves = vec![mass("m1", 1.0, 1.0, 1.0), mass("m2", 0.0, 1.0, 0.0)];
    let conns = vec![
        conn("m1", "x", "m2", "other"),
        conn("m2", "x", "m1", "other"),
    ];
    let mut e = Execution::new(
        slaves,
        vec![1, 1],
        &conns,
        cfg(kind),
        0.0,
        h,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    let n = (t_end / h).round() as u64;
    let m = run(e, n).unwrap();
    let (x1, x2) = (m.col("m1.x"), m.col("m2.x"));
    let mut err: f64 = 0.0;
    for (k, r) in m.rows.iter().enumerate() {
        let (e1, e2) = oscillator_exact(r.1);
        err = err.max((x1[k] - e1).abs()).max((x2[k] - e2).abs());
    }
    err
}

#[test]
fn two_mass_oscillator_split_converges_to_closed_form() {
    for kind in [AlgorithmKind::Jacobi, AlgorithmKind::GaussSeidel] {
        let e1 = oscillator_error(kind, 0.01, 10.0);
        let e2 = oscillator_error(kind, 0.005, 10.0);
        assert!(e1 < 0.05, "{kind:?}: error {e1} at h = 0.01");
        let ratio = e2 / e1;
        assert!(
            (0.4..0.6).contains(&ratio),
            "{kind:?}: first-order coupling error expected, ratio {ratio}"
        );
    }
}

fn gain(name: &str, k: f64, c: f64) -> Box<dyn Slave> {
    Box::new(
        MockSlave::builder(name)
            .real_input("u", 0.0)
            .real_output("y", 0.0, &["u"])
            .on_update(move |v, _| v.reals[1] = k * v.reals[0] + c)
            .build(),
    )
}

#[test]
fn algebraic_loop_is_named_and_rejected() {
    let conns = vec![conn("a", "y", "b", "u"), conn("b", "y", "a", "u")];
    let r = Execution::new(
        vec![gain("a", 0.5, 1.0), gain("b", 0.5, 0.0)],
        vec![1, 1],
        &conns,
        cfg(AlgorithmKind::GaussSeidel),
        0.0,
        0.1,
        &Recording::AllOutputs,
    );
    match r {
        Err(ExecError::Algorithm(AlgorithmError::AlgebraicLoop { variables })) => {
            for v in ["a.y", "b.u", "b.y", "a.u"] {
                assert!(
                    variables.iter().any(|x| x == v),
                    "{v} missing from {variables:?}"
                );
            }
            let msg = ExecError::Algorithm(AlgorithmError::AlgebraicLoop { variables }).to_string();
            assert!(msg.contains("strong coupling"), "{msg}");
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("algebraic loop accepted"),
    }
}

#[test]
fn loop_without_feedthrough_is_not_algebraic() {
    let slaves = vec![mass("m1", 1.0, 1.0, 1.0), mass("m2", 0.0, 1.0, 0.0)];
    let conns = vec![
        conn("m1", "x", "m2", "other"),
        conn("m2", "x", "m1", "other"),
    ];
    assert!(Execution::new(
        slaves,
        vec![1, 1],
        &conns,
        cfg(AlgorithmKind::Jacobi),
        0.0,
        0.1,
        &Recording::AllOutputs
    )
    .is_ok());
}

fn strong() -> AlgorithmConfig {
    AlgorithmConfig {
        kind: AlgorithmKind::GaussSeidel,
        strong_coupling: StrongCoupling {
            enabled: true,
            ..StrongCoupling::default()
        },
    }
}

#[test]
fn strong_coupling_solves_the_algebraic_loop() {
    // y_a = 0.5 u_a + 1, y_b = 0.5 u_b, u_a = y_b, u_b = y_a  =>  y_a = 4/3, y_b = 2/3
    let conns = vec![conn("a", "y", "b", "u"), conn("b", "y", "a", "u")];
    let mut e = Execution::new(
        vec![gain("a", 0.5, 1.0), gain("b", 0.5, 0.0)],
        vec![1, 1],
        &conns,
        strong(),
        0.0,
        0.1,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    // midpoint hold: the consistent value is reached geometrically over the steps
    let m = run(e, 40).unwrap();
    let (ya, yb) = (m.col("a.y"), m.col("b.y"));
    let last = ya.len() - 1;
    assert!((ya[last] - 4.0 / 3.0).abs() < 1e-8, "{}", ya[last]);
    assert!((yb[last] - 2.0 / 3.0).abs() < 1e-8, "{}", yb[last]);
}

#[test]
fn strong_coupling_non_convergence_names_the_connection() {
    let conns = vec![conn("a", "y", "b", "u"), conn("b", "y", "a", "u")];
    let mut e = Execution::new(
        vec![gain("a", 2.0, 1.0), gain("b", 1.0, 0.0)],
        vec![1, 1],
        &conns,
        strong(),
        0.0,
        0.1,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    match run(e, 3) {
        Err(ExecError::Algorithm(AlgorithmError::NotConverged {
            connection,
            iterations,
            ..
        })) => {
            assert_eq!(iterations, 20);
            assert!(
                connection.contains("->")
                    && (connection.contains("a.y") || connection.contains("b.y")),
                "{connection}"
            );
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("diverging loop converged"),
    }
}

fn stiff_max_amplitude(config: AlgorithmConfig) -> Result<f64, ExecError> {
    // k12 = 1e4 between two unit masses, h = 0.01 (ω·h ≈ 1.4): explicit coupling injects energy.
    let slaves = vec![mass("m1", 1.0, 1e4, 1e-3), mass("m2", 0.0, 1e4, 0.0)];
    let conns = vec![
        conn("m1", "x", "m2", "other"),
        conn("m2", "x", "m1", "other"),
    ];
    let mut e = Execution::new(
        slaves,
        vec![1, 1],
        &conns,
        config,
        0.0,
        0.01,
        &Recording::AllOutputs,
    )?;
    e.initialize(&[], None)?;
    let m = run(e, 500)?;
    Ok(m.col("m1.x")
        .iter()
        .chain(m.col("m2.x").iter())
        .fold(0.0f64, |a, x| a.max(x.abs())))
}

#[test]
fn strong_coupling_keeps_a_stiff_loop_stable_where_gauss_seidel_diverges() {
    let gs = stiff_max_amplitude(cfg(AlgorithmKind::GaussSeidel)).unwrap();
    let sc = stiff_max_amplitude(strong()).unwrap();
    assert!(
        !(gs < 1e-2),
        "plain Gauss-Seidel expected to grow tenfold, max |x| = {gs}"
    );
    assert!(
        sc < 2e-3,
        "strong coupling expected bounded, max |x| = {sc}"
    );
}

#[test]
fn multi_rate_decimation_steps_slow_instances_with_longer_steps() {
    let calls: Arc<Mutex<Vec<(f64, f64)>>> = Arc::new(Mutex::new(Vec::new()));
    let c2 = calls.clone();
    let slow = MockSlave::builder("slow")
        .real_input("u", 0.0)
        .real_output("seen", 0.0, &[])
        .on_step(move |v, t, h| {
            c2.lock().unwrap().push((t, h));
            v.reals[1] = v.reals[0];
            Ok(())
        })
        .build();
    let slaves: Vec<Box<dyn Slave>> = vec![clock("fast"), Box::new(slow)];
    let conns = vec![conn("fast", "y", "slow", "u")];
    let mut e = Execution::new(
        slaves,
        vec![1, 3],
        &conns,
        cfg(AlgorithmKind::GaussSeidel),
        1.0,
        0.25,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    let m = run(e, 9).unwrap();
    let calls = calls.lock().unwrap().clone();
    assert_eq!(calls, vec![(1.0, 0.75), (1.75, 0.75), (2.5, 0.75)]);
    // the slow one sees the fast output at its own step times (Gauss-Seidel: the fast one's
    // t_{n+1} value); its output for t_{n+3} is published (and recorded) at t_{n+3}, the
    // previous one held in between
    let seen = m.col("slow.seen");
    assert_eq!(
        seen,
        vec![0.0, 0.0, 0.0, 1.25, 1.25, 1.25, 2.0, 2.0, 2.0, 2.75]
    );
    assert_eq!(m.rows.last().unwrap().1, 1.0 + 9.0 * 0.25);
}

/// libcosim's `fixed_step_algorithm` timing of a decimated simulator under Jacobi: it steps
/// at `n % d == 0` with the inputs of `t_n`; its outputs are transferred after the base step
/// that ends its own step, and a fed-through receiver sees them one macro step later.
#[test]
fn multi_rate_jacobi_publishes_when_the_slow_step_ends() {
    let slow = MockSlave::builder("slow")
        .real_input("u", 0.0)
        .real_output("seen", 0.0, &[])
        .on_step(move |v, _t, _h| {
            v.reals[1] = v.reals[0];
            Ok(())
        })
        .build();
    let slaves: Vec<Box<dyn Slave>> = vec![clock("a"), Box::new(slow), adder("b")];
    let conns = vec![conn("a", "y", "slow", "u"), conn("slow", "seen", "b", "u")];
    let mut e = Execution::new(
        slaves,
        vec![1, 3, 1],
        &conns,
        cfg(AlgorithmKind::Jacobi),
        0.0,
        0.25,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    let m = run(e, 9).unwrap();
    // slow steps at t = 0, 0.75, 1.5 with u = a.y there; published at t = 0.75, 1.5, 2.25
    assert_eq!(
        m.col("slow.seen"),
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.75, 0.75, 0.75, 1.5]
    );
    assert_eq!(
        m.col("b.y")[1..],
        [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.75, 1.75, 1.75]
    );
}

#[test]
fn time_is_integer_steps_not_accumulated() {
    let mut e = Execution::new(
        vec![clock("a")],
        vec![1],
        &[],
        cfg(AlgorithmKind::Jacobi),
        0.0,
        0.1,
        &Recording::AllOutputs,
    )
    .unwrap();
    e.initialize(&[], None).unwrap();
    let m = run(e, 1000).unwrap();
    assert_eq!(m.rows.last().unwrap().1, 1000.0 * 0.1);
    assert_eq!(m.col("a.y")[1000], 0.0 + 1000.0 * 0.1);
}
