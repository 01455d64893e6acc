//! The algorithm role: connections and stepping at fixed communication steps.
//!
//! Time is the integer count `n` of base steps `h` from `t0`; the f64 time given to a slave is
//! `t0 + n·h`, computed at the call (no accumulated `t += h`).
//!
//! # When inputs are set, relative to `do_step` (the lag convention)
//!
//! Outputs are read from a slave only right after its own `do_step` (and during
//! initialization). The *exchange buffer* holds the latest outputs read.
//!
//! * **Jacobi** (libcosim's `fixed_step_algorithm`): for macro step `n → n+1`, every due slave
//!   first gets its inputs from the exchange buffer — i.e. outputs at `t_n` — then all due
//!   slaves step, then all their outputs are read into the buffer. A fed-through output
//!   therefore lags one macro step: in a chain `A → B` with `y_B = u_B + 1`, the value recorded
//!   for `y_B` at `t_{n+1}` is `y_A(t_n) + 1`.
//! * **Gauss–Seidel**: slaves step one after another in the order from [`graph`]; each one,
//!   just before its `do_step`, gets its inputs from the buffer, which already holds the
//!   `t_{n+1}` outputs of the slaves stepped before it in this macro step. In the chain above,
//!   `y_B(t_{n+1}) = y_A(t_{n+1}) + 1` (no lag); only connections against the order (cycles)
//!   lag one step.
//! * **Multi-rate**: a slave with decimation `d` steps when `n % d == 0`, from `t_n` with
//!   `h·d`, with the inputs the buffer holds at that point. Its outputs (values at `t_{n+d}`)
//!   are read into the buffer only in the base step that ends at `t_{n+d}` (`(n+1) % d == 0`:
//!   at its place in the order for Gauss–Seidel, with the others after the step for Jacobi),
//!   so no slave and no recorded row sees a value before its time; in between, the buffer
//!   holds the outputs of its previous step (zero-order hold). This is libcosim's
//!   `fixed_step_algorithm` convention (it transfers a decimated simulator's outputs when
//!   `step_counter % d == 0` after the step) where one end of a connection has `d = 1` or
//!   both have the same `d`; between two different decimations libcosim transfers only every
//!   `lcm(d_from, d_to)` steps, the master at each step of the receiver. A strongly coupled
//!   group (below) publishes
//!   when it steps; give its members decimation 1 (the mechanical loop of the salvage system).
//! * **Strong coupling** (coupled groups = strongly connected components of the connection
//!   graph, when enabled): every member's FMU state is saved at `t_n`; the group is stepped in
//!   Gauss–Seidel order, then the inputs each member received from other members are compared
//!   with what the group's outputs now give under the hold rule ([`CouplingHold`]: by default
//!   the step average `(y(t_n) + y(t_{n+1}))/2`, or `y(t_{n+1})`). If every such value agrees within
//!   `abs_tol + rel_tol·|value|` (defaults 1e-9 + 1e-9) the step is accepted; otherwise the
//!   members are restored to `t_n` and the step is repeated with the new values (optionally
//!   under-relaxed), at most `max_iterations` times (default 20), after which the error names
//!   the connection with the largest residual. The converged step is implicit in the coupling
//!   values, which is what stiff loops such as SAHC–sling–wreck need (the end-value hold
//!   alone would inject energy into them, see [`CouplingHold::End`]). All members of a group
//!   must have the same decimation.

pub mod graph;

use crate::slave::{Slave, SlaveError, StateHandle, StepOutcome};
use modeldesc::{Causality, VarType};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Jacobi or Gauss–Seidel (see the module documentation for the exact convention).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AlgorithmKind {
    Jacobi,
    GaussSeidel,
}

impl std::str::FromStr for AlgorithmKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().replace('_', "-").as_str() {
            "jacobi" => Ok(AlgorithmKind::Jacobi),
            "gauss-seidel" | "gaussseidel" | "gs" | "sequential" => Ok(AlgorithmKind::GaussSeidel),
            other => Err(format!(
                "unknown algorithm {other:?}: expected jacobi or gauss-seidel"
            )),
        }
    }
}

/// Strong-coupling options.
#[derive(Debug, Clone, PartialEq)]
pub struct StrongCoupling {
    /// Iterate coupled groups to convergence (off: plain Jacobi/Gauss–Seidel lag).
    pub enabled: bool,
    /// Restrict to groups containing one of these instances (empty = every coupled group).
    pub instances: Vec<String>,
    /// Absolute tolerance on each exchanged value (unit of the value). Default 1e-9.
    pub abs_tol: f64,
    /// Relative tolerance on each exchanged value. Default 1e-9.
    pub rel_tol: f64,
    /// Most repetitions of one step. Default 20.
    pub max_iterations: u32,
    /// Under-relaxation ω of the coupling values on repeats (1 = plain fixed point). Default 1.
    pub relaxation: f64,
    /// What value a coupled input holds over the step once converged. Default `Midpoint`.
    pub hold: CouplingHold,
}

/// The value a strongly coupled input holds over a step `t_n → t_{n+1}` (FMI 2.0 inputs are
/// piecewise constant unless the FMU can interpolate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CouplingHold {
    /// `u = (y(t_n) + y(t_{n+1}))/2`: the step average of a linearly varying coupling value;
    /// second order, adds no artificial damping to first order. For stiff dynamic loops
    /// (SAHC–sling–wreck). Algebraic loops settle to the consistent value over a few steps.
    Midpoint,
    /// `u = y(t_{n+1})`: consistent at every communication point (algebraic loops), but the
    /// step-ahead hold injects energy into stiff oscillating loops (negative damping ≈ k·h/2),
    /// like the one-step lag of plain Jacobi/Gauss–Seidel does.
    End,
}

impl Default for StrongCoupling {
    fn default() -> Self {
        StrongCoupling {
            enabled: false,
            instances: Vec::new(),
            abs_tol: 1e-9,
            rel_tol: 1e-9,
            max_iterations: 20,
            relaxation: 1.0,
            hold: CouplingHold::Midpoint,
        }
    }
}

/// Algorithm options.
#[derive(Debug, Clone, PartialEq)]
pub struct AlgorithmConfig {
    pub kind: AlgorithmKind,
    pub strong_coupling: StrongCoupling,
}

impl Default for AlgorithmConfig {
    fn default() -> Self {
        AlgorithmConfig {
            kind: AlgorithmKind::GaussSeidel,
            strong_coupling: StrongCoupling::default(),
        }
    }
}

/// A connection resolved to instance indices and value references.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedConnection {
    pub from: usize,
    pub from_var: String,
    pub to: usize,
    pub to_var: String,
    pub ty: VarType,
    pub from_vr: u32,
    pub to_vr: u32,
    /// `input = factor·output + offset` (Reals only).
    pub factor: f64,
    pub offset: f64,
}

/// A variable read into the exchange buffer after each step (connection source or recorded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    pub ty: VarType,
    /// Index into the buffer of that type.
    pub index: usize,
}

/// Why stepping failed.
#[derive(Debug, thiserror::Error)]
pub enum AlgorithmError {
    #[error("step {step} (t = {time} s): {source}")]
    Slave {
        step: u64,
        time: f64,
        #[source]
        source: SlaveError,
    },
    #[error("step {step} (t = {time} s): {instance} discarded the step (fmi2Discard); a fixed-step master cannot retry it")]
    Discard {
        step: u64,
        time: f64,
        instance: String,
    },
    #[error("step {step} (t = {time} s): strong coupling did not converge in {iterations} iterations: connection {connection} residual {residual:e} (tolerance {tolerance:e})")]
    NotConverged {
        step: u64,
        time: f64,
        iterations: u32,
        connection: String,
        residual: f64,
        tolerance: f64,
    },
    #[error("algebraic loop {}: enable strong coupling for it (--strong-coupling) or break it", .variables.join(" -> "))]
    AlgebraicLoop { variables: Vec<String> },
    #[error("{0}")]
    Config(String),
}

impl AlgorithmError {
    /// Instance the error is about, where there is one.
    pub fn instance(&self) -> Option<&str> {
        match self {
            AlgorithmError::Slave { source, .. } => Some(source.instance()),
            AlgorithmError::Discard { instance, .. } => Some(instance),
            _ => None,
        }
    }
}

/// Per-instance step-time statistics (wall clock around `do_step`, on the steps that
/// [`StepTiming`] times).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepStats {
    /// `do_step` calls.
    pub steps: u64,
    /// Of those, the ones timed.
    #[serde(default)]
    pub timed: u64,
    /// Wall time of the timed calls [ns].
    pub total_ns: u64,
    /// Longest timed call [ns].
    pub max_ns: u64,
}

impl StepStats {
    /// Mean time of one `do_step` [ns] (over the timed calls; 0 if none was timed).
    pub fn mean_ns(&self) -> f64 {
        if self.timed > 0 {
            self.total_ns as f64 / self.timed as f64
        } else {
            0.0
        }
    }

    /// Estimated total time in `do_step` over all calls [ns]: the mean times the calls.
    pub fn estimated_total_ns(&self) -> f64 {
        self.mean_ns() * self.steps as f64
    }
}

/// Which `do_step` calls are timed (two clock reads each) for the per-instance statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StepTiming {
    /// None: the statistics give call counts only.
    Off,
    /// Every k-th call of each instance (k ≥ 1); the mean and total are estimated from them,
    /// the maximum is that of the timed calls.
    Sampled(u32),
    /// Every call.
    Every,
}

impl Default for StepTiming {
    /// One call in 16: the clock costs about 1/8 of a clock read per step, and the mean over
    /// a run of thousands of steps is as good as the exact one.
    fn default() -> Self {
        StepTiming::Sampled(16)
    }
}

impl std::str::FromStr for StepTiming {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "off" => Ok(StepTiming::Off),
            "every" => Ok(StepTiming::Every),
            _ => match s.parse::<u32>() {
                Ok(0) => Ok(StepTiming::Off),
                Ok(1) => Ok(StepTiming::Every),
                Ok(k) => Ok(StepTiming::Sampled(k)),
                Err(_) => Err(format!(
                    "step timing {s:?}: expected off, every, or a number k (time every k-th step)"
                )),
            },
        }
    }
}

/// The exchange buffers: latest outputs read, by type. Part of a checkpoint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Exchange {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
}

#[derive(Debug, Default)]
struct Inputs<T> {
    vrs: Vec<u32>,
    src: Vec<usize>,
    buf: Vec<T>,
    /// Connection index (into `connections`) of each input.
    conn: Vec<usize>,
}

#[derive(Debug, Default)]
struct Port {
    real_out: Vec<u32>,
    real_at: usize,
    int_out: Vec<u32>,
    int_at: usize,
    bool_out: Vec<u32>,
    bool_at: usize,
    real_in: Inputs<f64>,
    /// (factor, offset) per Real input.
    real_fo: Vec<(f64, f64)>,
    /// Real input fed by a member of the same strongly coupled group.
    real_internal: Vec<bool>,
    /// For internal inputs: the coupling value at the start of the group step, `t_n`.
    real_start: Vec<f64>,
    int_in: Inputs<i32>,
    bool_in: Inputs<bool>,
}

/// A stepping unit: one instance, or a strongly coupled group.
#[derive(Debug)]
struct PlanUnit {
    members: Vec<usize>,
    strong: bool,
    decimation: u64,
}

/// Fixed-step co-simulation algorithm: holds the resolved connections, the stepping plan and
/// the exchange buffers; owns no slaves (they are passed in by the execution).
pub struct FixedStepAlgorithm {
    config: AlgorithmConfig,
    connections: Vec<ResolvedConnection>,
    names: Vec<String>,
    decimation: Vec<u64>,
    ports: Vec<Port>,
    plan: Vec<PlanUnit>,
    exchange: Exchange,
    states: Vec<Option<StateHandle>>,
    stats: Vec<StepStats>,
    /// Time every `time_every`-th `do_step` of each instance (0: none).
    time_every: u64,
    /// Per instance: calls left until the next timed one (a count-down, no division).
    time_countdown: Vec<u64>,
    /// Total strong-coupling iterations (for reports).
    pub coupling_iterations: u64,
    /// Set when a slave asked to end the simulation ([`StepOutcome::Terminated`]).
    terminated: Option<Termination>,
}

/// A slave's request to end the simulation (`fmi2Discard` with `fmi2Terminated` true). The
/// macro step in which it came is completed for every other slave and recorded; then the
/// run ends normally.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Termination {
    /// The instance that asked.
    pub instance: String,
    /// Base step count where the run ends: the end of the slave's own step (`n + d` for a
    /// slave of decimation `d` that stepped from `n`), where its last outputs are published;
    /// the other slaves step up to there.
    pub step: u64,
    /// `fmi2LastSuccessfulTime` of the slave [s] (the end of its step where it does not say).
    pub time: f64,
}

fn loc_in(list: &mut Vec<u32>, vr: u32) -> usize {
    match list.iter().position(|&v| v == vr) {
        Some(p) => p,
        None => {
            list.push(vr);
            list.len() - 1
        }
    }
}

impl FixedStepAlgorithm {
    /// Build the plan. `names`/`mds` per instance; `decimation` ≥ 1 per instance; `reads` are
    /// extra variables to read after each step (recorded ones) — their buffer locations are
    /// returned in the same order by [`locations`](Self::locations).
    pub fn new(
        config: AlgorithmConfig,
        names: Vec<String>,
        mds: &[&modeldesc::ModelDescription],
        decimation: Vec<u32>,
        connections: Vec<ResolvedConnection>,
    ) -> Result<FixedStepAlgorithm, AlgorithmError> {
        let n = names.len();
        if mds.len() != n || decimation.len() != n {
            return Err(AlgorithmError::Config(
                "instances, descriptions and decimations differ in number".into(),
            ));
        }
        if let Some(i) = decimation.iter().position(|&d| d == 0) {
            return Err(AlgorithmError::Config(format!(
                "{}: decimation 0, at least 1 expected",
                names[i]
            )));
        }
        for c in &connections {
            if c.from >= n || c.to >= n {
                return Err(AlgorithmError::Config(
                    "connection to an unknown instance index".into(),
                ));
            }
            if c.ty == VarType::String {
                return Err(AlgorithmError::Config(format!(
                    "connection {}.{} -> {}.{}: String connections are not supported",
                    names[c.from], c.from_var, names[c.to], c.to_var
                )));
            }
        }
        // one source per input
        for (i, a) in connections.iter().enumerate() {
            if let Some(b) = connections[..i]
                .iter()
                .find(|b| b.to == a.to && b.ty == a.ty && b.to_vr == a.to_vr)
            {
                return Err(AlgorithmError::Config(format!(
                    "input {}.{} is connected twice (from {}.{} and {}.{})",
                    names[a.to], a.to_var, names[b.from], b.from_var, names[a.from], a.from_var
                )));
            }
        }
        let name_refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
        let edges: Vec<graph::Edge> = connections
            .iter()
            .map(|c| graph::Edge {
                from: c.from,
                from_var: &c.from_var,
                to: c.to,
                to_var: &c.to_var,
            })
            .collect();
        let analysis = graph::analyse(&name_refs, mds, &edges);
        let sc = &config.strong_coupling;
        let group_selected = |members: &[usize]| -> bool {
            sc.enabled
                && (sc.instances.is_empty()
                    || members
                        .iter()
                        .any(|&m| sc.instances.iter().any(|s| s == &names[m])))
        };
        let mut plan = Vec::new();
        let mut in_group = vec![usize::MAX; n];
        for (ui, u) in analysis.order.iter().enumerate() {
            let strong = u.coupled && group_selected(&u.members);
            let decs: Vec<u64> = u.members.iter().map(|&m| decimation[m] as u64).collect();
            if strong {
                if decs.iter().any(|&d| d != decs[0]) {
                    return Err(AlgorithmError::Config(format!(
                        "strongly coupled group {} has different decimations; they must be equal",
                        u.members
                            .iter()
                            .map(|&m| names[m].as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
                for &m in &u.members {
                    in_group[m] = ui;
                }
                plan.push(PlanUnit {
                    members: u.members.clone(),
                    strong: true,
                    decimation: decs[0],
                });
            } else {
                for &m in &u.members {
                    plan.push(PlanUnit {
                        members: vec![m],
                        strong: false,
                        decimation: decimation[m] as u64,
                    });
                }
            }
        }
        for (vars, insts) in &analysis.algebraic_loops {
            let covered = insts
                .iter()
                .all(|&i| in_group[i] != usize::MAX && in_group[i] == in_group[insts[0]]);
            if !covered {
                return Err(AlgorithmError::AlgebraicLoop {
                    variables: vars.clone(),
                });
            }
        }
        let mut ports: Vec<Port> = (0..n).map(|_| Port::default()).collect();
        // outputs read: connection sources
        for c in &connections {
            let p = &mut ports[c.from];
            match c.ty {
                VarType::Real => {
                    loc_in(&mut p.real_out, c.from_vr);
                }
                VarType::Integer => {
                    loc_in(&mut p.int_out, c.from_vr);
                }
                VarType::Boolean => {
                    loc_in(&mut p.bool_out, c.from_vr);
                }
                VarType::String => {}
            }
        }
        let mut alg = FixedStepAlgorithm {
            config,
            connections,
            names,
            decimation: decimation.iter().map(|&d| d as u64).collect(),
            ports,
            plan,
            exchange: Exchange::default(),
            states: vec![None; n],
            stats: vec![StepStats::default(); n],
            time_every: 16,
            time_countdown: vec![0; n],
            coupling_iterations: 0,
            terminated: None,
        };
        alg.layout();
        // inputs
        for (ci, c) in alg.connections.iter().enumerate() {
            let src = match c.ty {
                VarType::Real => {
                    alg.ports[c.from].real_at
                        + alg.ports[c.from]
                            .real_out
                            .iter()
                            .position(|&v| v == c.from_vr)
                            .unwrap_or(0)
                }
                VarType::Integer => {
                    alg.ports[c.from].int_at
                        + alg.ports[c.from]
                            .int_out
                            .iter()
                            .position(|&v| v == c.from_vr)
                            .unwrap_or(0)
                }
                VarType::Boolean => {
                    alg.ports[c.from].bool_at
                        + alg.ports[c.from]
                            .bool_out
                            .iter()
                            .position(|&v| v == c.from_vr)
                            .unwrap_or(0)
                }
                VarType::String => 0,
            };
            let internal = in_group[c.from] != usize::MAX && in_group[c.from] == in_group[c.to];
            let p = &mut alg.ports[c.to];
            match c.ty {
                VarType::Real => {
                    p.real_in.vrs.push(c.to_vr);
                    p.real_in.src.push(src);
                    p.real_in.buf.push(0.0);
                    p.real_in.conn.push(ci);
                    p.real_fo.push((c.factor, c.offset));
                    p.real_internal.push(internal);
                    p.real_start.push(0.0);
                }
                VarType::Integer => {
                    p.int_in.vrs.push(c.to_vr);
                    p.int_in.src.push(src);
                    p.int_in.buf.push(0);
                    p.int_in.conn.push(ci);
                }
                VarType::Boolean => {
                    p.bool_in.vrs.push(c.to_vr);
                    p.bool_in.src.push(src);
                    p.bool_in.buf.push(false);
                    p.bool_in.conn.push(ci);
                }
                VarType::String => {}
            }
        }
        Ok(alg)
    }

    /// Assign buffer offsets to every port's outputs (after the output lists change).
    fn layout(&mut self) {
        let (mut r, mut i, mut b) = (0, 0, 0);
        for p in &mut self.ports {
            p.real_at = r;
            r += p.real_out.len();
            p.int_at = i;
            i += p.int_out.len();
            p.bool_at = b;
            b += p.bool_out.len();
        }
        self.exchange.reals.resize(r, 0.0);
        self.exchange.integers.resize(i, 0);
        self.exchange.booleans.resize(b, false);
    }

    /// Buffer locations of extra variables `(instance, type, vr)` to read after each step
    /// (observers' variables). Adds them to the read lists; call before `initialize`.
    pub fn locations(
        &mut self,
        reads: &[(usize, VarType, u32)],
    ) -> Result<Vec<Location>, AlgorithmError> {
        for &(i, ty, vr) in reads {
            let Some(p) = self.ports.get_mut(i) else {
                return Err(AlgorithmError::Config(format!(
                    "recorded variable of unknown instance index {i}"
                )));
            };
            match ty {
                VarType::Real => {
                    loc_in(&mut p.real_out, vr);
                }
                VarType::Integer => {
                    loc_in(&mut p.int_out, vr);
                }
                VarType::Boolean => {
                    loc_in(&mut p.bool_out, vr);
                }
                VarType::String => {
                    return Err(AlgorithmError::Config(format!(
                        "{}: String variables cannot be recorded",
                        self.names[i]
                    )))
                }
            }
        }
        // recompute layout and input sources (offsets moved)
        let old_reals = std::mem::take(&mut self.exchange.reals);
        let _ = old_reals;
        self.exchange = Exchange::default();
        self.layout();
        for c in 0..self.ports.len() {
            for k in 0..self.ports[c].real_in.src.len() {
                let ci = self.ports[c].real_in.conn[k];
                let con = &self.connections[ci];
                let p = &self.ports[con.from];
                let s = p.real_at
                    + p.real_out
                        .iter()
                        .position(|&v| v == con.from_vr)
                        .unwrap_or(0);
                self.ports[c].real_in.src[k] = s;
            }
            for k in 0..self.ports[c].int_in.src.len() {
                let ci = self.ports[c].int_in.conn[k];
                let con = &self.connections[ci];
                let p = &self.ports[con.from];
                let s = p.int_at
                    + p.int_out
                        .iter()
                        .position(|&v| v == con.from_vr)
                        .unwrap_or(0);
                self.ports[c].int_in.src[k] = s;
            }
            for k in 0..self.ports[c].bool_in.src.len() {
                let ci = self.ports[c].bool_in.conn[k];
                let con = &self.connections[ci];
                let p = &self.ports[con.from];
                let s = p.bool_at
                    + p.bool_out
                        .iter()
                        .position(|&v| v == con.from_vr)
                        .unwrap_or(0);
                self.ports[c].bool_in.src[k] = s;
            }
        }
        let mut out = Vec::with_capacity(reads.len());
        for &(i, ty, vr) in reads {
            let p = &self.ports[i];
            let index = match ty {
                VarType::Real => p.real_at + p.real_out.iter().position(|&v| v == vr).unwrap_or(0),
                VarType::Integer => p.int_at + p.int_out.iter().position(|&v| v == vr).unwrap_or(0),
                _ => p.bool_at + p.bool_out.iter().position(|&v| v == vr).unwrap_or(0),
            };
            out.push(Location { ty, index });
        }
        Ok(out)
    }

    /// The stepping order as instance names, one inner list per unit (strong groups together).
    pub fn order(&self) -> Vec<Vec<String>> {
        self.plan
            .iter()
            .map(|u| u.members.iter().map(|&m| self.names[m].clone()).collect())
            .collect()
    }

    /// Latest exchanged values.
    pub fn exchange(&self) -> &Exchange {
        &self.exchange
    }

    /// Replace the exchange buffers (checkpoint restart).
    pub fn set_exchange(&mut self, e: Exchange) -> Result<(), AlgorithmError> {
        if e.reals.len() != self.exchange.reals.len()
            || e.integers.len() != self.exchange.integers.len()
            || e.booleans.len() != self.exchange.booleans.len()
        {
            return Err(AlgorithmError::Config(
                "checkpoint exchange buffers do not match this system".into(),
            ));
        }
        self.exchange = e;
        Ok(())
    }

    /// Step-time statistics per instance.
    pub fn stats(&self) -> &[StepStats] {
        &self.stats
    }

    /// The slave's request to end the simulation, once one has asked (the caller records the
    /// step that has just been taken and stops).
    pub fn terminated(&self) -> Option<&Termination> {
        self.terminated.as_ref()
    }

    /// Which `do_step` calls are timed (default [`StepTiming::Sampled`]`(16)`).
    pub fn set_step_timing(&mut self, timing: StepTiming) {
        self.time_every = match timing {
            StepTiming::Off => 0,
            StepTiming::Sampled(k) => k.max(1) as u64,
            StepTiming::Every => 1,
        };
        self.time_countdown.iter_mut().for_each(|c| *c = 0);
    }

    /// Largest decimation (the stop time is rounded up to a multiple of it).
    pub fn max_decimation(&self) -> u64 {
        self.decimation.iter().copied().max().unwrap_or(1)
    }

    /// The value input `k` of port `p` gets now: `factor·y + offset`, and for a strongly
    /// coupled input in `group` mode the hold rule and relaxation applied.
    #[inline]
    fn input_value(
        p: &Port,
        ex: &Exchange,
        k: usize,
        group: bool,
        repeat: bool,
        sc: &StrongCoupling,
    ) -> f64 {
        let (f, o) = p.real_fo[k];
        let v = ex.reals[p.real_in.src[k]] * f + o;
        if !(group && p.real_internal[k]) {
            return v;
        }
        let target = match sc.hold {
            CouplingHold::Midpoint => 0.5 * (p.real_start[k] + v),
            CouplingHold::End => v,
        };
        if repeat && sc.relaxation != 1.0 {
            p.real_in.buf[k] + sc.relaxation * (target - p.real_in.buf[k])
        } else {
            target
        }
    }

    fn set_inputs_mode(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
        group: bool,
        repeat: bool,
    ) -> Result<(), SlaveError> {
        let sc = &self.config.strong_coupling;
        let ex = &self.exchange;
        let p = &mut self.ports[i];
        if group {
            for k in 0..p.real_in.vrs.len() {
                let v = Self::input_value(p, ex, k, group, repeat, sc);
                p.real_in.buf[k] = v;
            }
        } else {
            // the plain exchange: factor·y + offset from the precomputed source index
            for ((b, &src), &(f, o)) in p.real_in.buf.iter_mut().zip(&p.real_in.src).zip(&p.real_fo)
            {
                *b = ex.reals.get(src).copied().unwrap_or(f64::NAN) * f + o;
            }
        }
        for k in 0..p.int_in.vrs.len() {
            p.int_in.buf[k] = ex.integers[p.int_in.src[k]];
        }
        for k in 0..p.bool_in.vrs.len() {
            p.bool_in.buf[k] = ex.booleans[p.bool_in.src[k]];
        }
        let s = &mut slaves[i];
        if !p.real_in.vrs.is_empty() {
            s.set_real(&p.real_in.vrs, &p.real_in.buf)?;
        }
        if !p.int_in.vrs.is_empty() {
            s.set_integer(&p.int_in.vrs, &p.int_in.buf)?;
        }
        if !p.bool_in.vrs.is_empty() {
            s.set_boolean(&p.bool_in.vrs, &p.bool_in.buf)?;
        }
        Ok(())
    }

    fn set_inputs(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
        _unused: bool,
    ) -> Result<(), SlaveError> {
        self.set_inputs_mode(slaves, i, false, false)
    }

    fn get_outputs(&mut self, slaves: &mut [Box<dyn Slave>], i: usize) -> Result<(), SlaveError> {
        let p = &self.ports[i];
        let s = &mut slaves[i];
        let ex = &mut self.exchange;
        if !p.real_out.is_empty() {
            s.get_real(
                &p.real_out,
                &mut ex.reals[p.real_at..p.real_at + p.real_out.len()],
            )?;
        }
        if !p.int_out.is_empty() {
            s.get_integer(
                &p.int_out,
                &mut ex.integers[p.int_at..p.int_at + p.int_out.len()],
            )?;
        }
        if !p.bool_out.is_empty() {
            s.get_boolean(
                &p.bool_out,
                &mut ex.booleans[p.bool_at..p.bool_at + p.bool_out.len()],
            )?;
        }
        Ok(())
    }

    fn step_one(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        self.stats[i].steps += 1;
        let timed = match self.time_countdown.get_mut(i) {
            Some(c) if self.time_every != 0 => {
                if *c == 0 {
                    *c = self.time_every - 1;
                    true
                } else {
                    *c -= 1;
                    false
                }
            }
            _ => false,
        };
        let r = if timed {
            let t_start = Instant::now();
            let r = slaves[i].do_step(t, h);
            let dt = t_start.elapsed().as_nanos() as u64;
            let st = &mut self.stats[i];
            st.timed += 1;
            st.total_ns += dt;
            st.max_ns = st.max_ns.max(dt);
            r
        } else {
            slaves[i].do_step(t, h)
        };
        match r {
            Ok(StepOutcome::Complete) => Ok(()),
            Ok(StepOutcome::Terminated {
                last_successful_time,
            }) => {
                // the first request counts; the others of the same step are the same end
                if self.terminated.is_none() {
                    self.terminated = Some(Termination {
                        instance: self.names[i].clone(),
                        step: n + self.decimation[i],
                        time: last_successful_time.unwrap_or(t + h),
                    });
                }
                Ok(())
            }
            Ok(StepOutcome::Discard) => Err(AlgorithmError::Discard {
                step: n,
                time: t,
                instance: self.names[i].clone(),
            }),
            Err(e) => Err(AlgorithmError::Slave {
                step: n,
                time: t,
                source: e,
            }),
        }
    }

    /// Initialization transfers (slaves are past `exit_initialization`): as many passes as
    /// there are instances, each setting inputs from the buffer and reading outputs in
    /// Gauss–Seidel order, so values settle through chains of feedthrough.
    pub fn initialize(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        t0: f64,
    ) -> Result<(), AlgorithmError> {
        if slaves.len() != self.ports.len() {
            return Err(AlgorithmError::Config(
                "number of slaves differs from the plan".into(),
            ));
        }
        let order: Vec<usize> = self
            .plan
            .iter()
            .flat_map(|u| u.members.iter().copied())
            .collect();
        let passes = self.ports.len().max(1);
        let err = |e| AlgorithmError::Slave {
            step: 0,
            time: t0,
            source: e,
        };
        for &i in &order {
            self.get_outputs(slaves, i).map_err(err)?;
        }
        for _ in 0..passes {
            for &i in &order {
                self.set_inputs(slaves, i, false).map_err(err)?;
                self.get_outputs(slaves, i).map_err(err)?;
            }
        }
        // state handles for strong coupling, allocated once
        for u in 0..self.plan.len() {
            if self.plan[u].strong {
                for k in 0..self.plan[u].members.len() {
                    let m = self.plan[u].members[k];
                    if self.states[m].is_none() {
                        self.states[m] = Some(slaves[m].save_state().map_err(err)?);
                    }
                }
            }
        }
        Ok(())
    }

    /// One transfer pass over every instance, Jacobi-style: with `set`, every instance first
    /// gets its inputs from the buffer; then the outputs of all are read into it (one
    /// initialization iteration of libcosim's `fixed_step_algorithm`, see
    /// [`crate::execution::InitTransfer::InInitializationMode`]).
    pub fn transfer_pass(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        t0: f64,
        set: bool,
    ) -> Result<(), AlgorithmError> {
        if slaves.len() != self.ports.len() {
            return Err(AlgorithmError::Config(
                "number of slaves differs from the plan".into(),
            ));
        }
        let err = |e| AlgorithmError::Slave {
            step: 0,
            time: t0,
            source: e,
        };
        if set {
            for i in 0..slaves.len() {
                self.set_inputs(slaves, i, false).map_err(err)?;
            }
        }
        for i in 0..slaves.len() {
            self.get_outputs(slaves, i).map_err(err)?;
        }
        Ok(())
    }

    /// Save the FMU states strong coupling needs (after initialization, once).
    pub fn prepare_states(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        t0: f64,
    ) -> Result<(), AlgorithmError> {
        for u in 0..self.plan.len() {
            if self.plan[u].strong {
                for k in 0..self.plan[u].members.len() {
                    let m = self.plan[u].members[k];
                    if self.states[m].is_none() {
                        self.states[m] =
                            Some(slaves[m].save_state().map_err(|e| AlgorithmError::Slave {
                                step: 0,
                                time: t0,
                                source: e,
                            })?);
                    }
                }
            }
        }
        Ok(())
    }

    /// Take macro step `n → n+1` (time `t0 + n·h` to `t0 + (n+1)·h`).
    pub fn step(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        n: u64,
        t0: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        let t = t0 + n as f64 * h;
        match self.config.kind {
            AlgorithmKind::Jacobi => {
                for u in 0..self.plan.len() {
                    if self.plan[u].strong || !due(n, self.plan[u].decimation) {
                        continue;
                    }
                    let i = self.plan[u].members[0];
                    self.set_inputs(slaves, i, false)
                        .map_err(|e| AlgorithmError::Slave {
                            step: n,
                            time: t,
                            source: e,
                        })?;
                }
                // Strong groups iterate here, seeing only t_n values of the other units
                // (whose outputs are read after every unit has stepped).
                for u in 0..self.plan.len() {
                    let d = self.plan[u].decimation;
                    if !due(n, d) {
                        continue;
                    }
                    if self.plan[u].strong {
                        self.step_group(slaves, u, n, t, h)?;
                    } else {
                        let i = self.plan[u].members[0];
                        self.step_one(slaves, i, n, t, h * d as f64)?;
                    }
                }
                // A decimated slave publishes when its step has ended in time (libcosim's
                // `fixed_step_algorithm` transfers at the same point).
                for u in 0..self.plan.len() {
                    if self.plan[u].strong || !due(n + 1, self.plan[u].decimation) {
                        continue;
                    }
                    let i = self.plan[u].members[0];
                    self.get_outputs(slaves, i)
                        .map_err(|e| AlgorithmError::Slave {
                            step: n,
                            time: t,
                            source: e,
                        })?;
                }
            }
            AlgorithmKind::GaussSeidel => {
                for u in 0..self.plan.len() {
                    let d = self.plan[u].decimation;
                    if self.plan[u].strong {
                        if due(n, d) {
                            self.step_group(slaves, u, n, t, h)?;
                        }
                        continue;
                    }
                    let i = self.plan[u].members[0];
                    let err = |e| AlgorithmError::Slave {
                        step: n,
                        time: t,
                        source: e,
                    };
                    if due(n, d) {
                        self.set_inputs(slaves, i, false).map_err(err)?;
                        self.step_one(slaves, i, n, t, h * d as f64)?;
                    }
                    // published in the base step that ends where its own step ends, so
                    // that no one sees a value before its time
                    if due(n + 1, d) {
                        self.get_outputs(slaves, i).map_err(err)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Strong coupling of one group (see the module documentation).
    fn step_group(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        u: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        let d = self.plan[u].decimation;
        let hh = h * d as f64;
        let err = |e| AlgorithmError::Slave {
            step: n,
            time: t,
            source: e,
        };
        let nm = self.plan[u].members.len();
        for k in 0..nm {
            let m = self.plan[u].members[k];
            let hdl = self.states[m].ok_or_else(|| {
                AlgorithmError::Config(format!(
                    "{}: no saved state for strong coupling",
                    self.names[m]
                ))
            })?;
            slaves[m].update_state(hdl).map_err(err)?;
            let ex = &self.exchange;
            let p = &mut self.ports[m];
            for k in 0..p.real_in.vrs.len() {
                if p.real_internal[k] {
                    let (f, o) = p.real_fo[k];
                    p.real_start[k] = ex.reals[p.real_in.src[k]] * f + o;
                }
            }
        }
        let sc = self.config.strong_coupling.clone();
        let mut worst = (0.0f64, 0usize, 0.0f64);
        for iter in 0..sc.max_iterations.max(1) {
            if iter > 0 {
                for k in 0..nm {
                    let m = self.plan[u].members[k];
                    if let Some(hdl) = self.states[m] {
                        slaves[m].restore_state(hdl).map_err(err)?;
                    }
                }
            }
            for k in 0..nm {
                let m = self.plan[u].members[k];
                self.set_inputs_mode(slaves, m, true, iter > 0)
                    .map_err(err)?;
                self.step_one(slaves, m, n, t, hh)?;
                self.get_outputs(slaves, m).map_err(err)?;
            }
            self.coupling_iterations += 1;
            if self.terminated.is_some() {
                // a slave that ended the simulation cannot be restored and stepped again
                return Ok(());
            }
            // residual on inputs fed from inside the group
            worst = (0.0, usize::MAX, 0.0);
            let mut ok = true;
            for k in 0..nm {
                let m = self.plan[u].members[k];
                let p = &self.ports[m];
                for j in 0..p.real_in.vrs.len() {
                    if !p.real_internal[j] {
                        continue;
                    }
                    let v = Self::input_value(p, &self.exchange, j, true, false, &sc);
                    let r = (v - p.real_in.buf[j]).abs();
                    let tol = sc.abs_tol + sc.rel_tol * v.abs();
                    if !(r <= tol) {
                        ok = false;
                    }
                    if !(r <= worst.0) || worst.1 == usize::MAX {
                        worst = (r, p.real_in.conn[j], tol);
                    }
                }
                for j in 0..p.int_in.vrs.len() {
                    if self.exchange.integers[p.int_in.src[j]] != p.int_in.buf[j] {
                        ok = false;
                    }
                }
                for j in 0..p.bool_in.vrs.len() {
                    if self.exchange.booleans[p.bool_in.src[j]] != p.bool_in.buf[j] {
                        ok = false;
                    }
                }
            }
            if ok {
                return Ok(());
            }
        }
        let connection = match self.connections.get(worst.1) {
            Some(c) => format!(
                "{}.{} -> {}.{}",
                self.names[c.from], c.from_var, self.names[c.to], c.to_var
            ),
            None => "(integer/boolean connection)".into(),
        };
        Err(AlgorithmError::NotConverged {
            step: n,
            time: t,
            iterations: sc.max_iterations,
            connection,
            residual: worst.0,
            tolerance: worst.2,
        })
    }
}

/// `n % d == 0`, without the division for the common `d == 1`.
#[inline]
fn due(n: u64, d: u64) -> bool {
    d == 1 || n % d == 0
}

/// Resolve a variable by name for connection or recording; names the instance and model.
pub fn find_variable<'a>(
    md: &'a modeldesc::ModelDescription,
    instance: &str,
    var: &str,
) -> Result<&'a modeldesc::ScalarVariable, String> {
    md.variable(var).ok_or_else(|| {
        format!(
            "{instance}: no variable {var:?} in model {}",
            md.model_identifier()
        )
    })
}

/// True for variables a connection may read from.
pub fn is_readable_output(v: &modeldesc::ScalarVariable) -> bool {
    matches!(
        v.causality,
        Causality::Output
            | Causality::CalculatedParameter
            | Causality::Parameter
            | Causality::Local
    )
}
