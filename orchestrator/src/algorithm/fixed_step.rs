//! [`FixedStepAlgorithm`]: the resolved connections, the stepping plan and the exchange
//! buffers, built once per system; initialization transfers and the macro step, which runs
//! the Jacobi ([`super::jacobi`]) or Gauss–Seidel ([`super::gauss_seidel`]) sweep.

use super::exchange::Port;
use super::plan::{self, PlanUnit, NO_GROUP};
use super::{
    AlgorithmConfig, AlgorithmError, AlgorithmKind, Exchange, ResolvedConnection, StepStats,
    StepTiming, Termination,
};
use crate::slave::{Slave, SlaveError, StateHandle, StepOutcome};
use modeldesc::VarType;
use std::time::Instant;

/// Fixed-step co-simulation algorithm: holds the resolved connections, the stepping plan and
/// the exchange buffers; owns no slaves (they are passed in by the execution).
pub struct FixedStepAlgorithm {
    pub(super) config: AlgorithmConfig,
    pub(super) connections: Vec<ResolvedConnection>,
    pub(super) names: Vec<String>,
    pub(super) decimation: Vec<u64>,
    pub(super) ports: Vec<Port>,
    pub(super) plan: Vec<PlanUnit>,
    pub(super) exchange: Exchange,
    pub(super) states: Vec<Option<StateHandle>>,
    pub(super) stats: Vec<StepStats>,
    /// Time every `time_every`-th `do_step` of each instance (0: none).
    pub(super) time_every: u64,
    /// Per instance: calls left until the next timed one (a count-down, no division).
    pub(super) time_countdown: Vec<u64>,
    /// Total strong-coupling iterations (for reports).
    pub coupling_iterations: u64,
    /// Set when a slave asked to end the simulation ([`StepOutcome::Terminated`]).
    pub(super) terminated: Option<Termination>,
}

impl FixedStepAlgorithm {
    /// Build the plan. `names`/`mds` per instance; `decimation` ≥ 1 per instance; extra
    /// variables to read after each step (recorded ones) are added by
    /// [`locations`](Self::locations).
    pub fn new(
        config: AlgorithmConfig,
        names: Vec<String>,
        mds: &[&modeldesc::ModelDescription],
        decimation: Vec<u32>,
        connections: Vec<ResolvedConnection>,
    ) -> Result<FixedStepAlgorithm, AlgorithmError> {
        plan::validate(&names, mds.len(), &decimation, &connections)?;
        let plan = plan::build(&config, &names, mds, &decimation, &connections)?;
        let n = names.len();
        let mut ports: Vec<Port> = (0..n).map(|_| Port::default()).collect();
        // outputs read: connection sources
        for c in &connections {
            ports[c.from].read(c.ty, c.from_vr);
        }
        let mut alg = FixedStepAlgorithm {
            config,
            connections,
            names,
            decimation: decimation.iter().map(|&d| d as u64).collect(),
            ports,
            plan: plan.units,
            exchange: Exchange::default(),
            states: vec![None; n],
            stats: vec![StepStats::default(); n],
            time_every: 16,
            time_countdown: vec![0; n],
            coupling_iterations: 0,
            terminated: None,
        };
        alg.layout();
        alg.add_inputs(&plan.in_group);
        alg.resolve_sources();
        Ok(alg)
    }

    /// Add every connection's end to the inputs of its instance, in connection order.
    fn add_inputs(&mut self, in_group: &[usize]) {
        for (ci, c) in self.connections.iter().enumerate() {
            let internal = in_group[c.from] != NO_GROUP && in_group[c.from] == in_group[c.to];
            let p = &mut self.ports[c.to];
            match c.ty {
                VarType::Real => {
                    p.real_in.vrs.push(c.to_vr);
                    p.real_in.buf.push(0.0);
                    p.real_in.conn.push(ci);
                    p.real_fo.push((c.factor, c.offset));
                    p.real_internal.push(internal);
                    p.real_start.push(0.0);
                }
                VarType::Integer => {
                    p.int_in.vrs.push(c.to_vr);
                    p.int_in.buf.push(0);
                    p.int_in.conn.push(ci);
                }
                VarType::Boolean => {
                    p.bool_in.vrs.push(c.to_vr);
                    p.bool_in.buf.push(false);
                    p.bool_in.conn.push(ci);
                }
                VarType::String => {}
            }
        }
    }

    /// The stepping order as instance names, one inner list per unit (strong groups together).
    pub fn order(&self) -> Vec<Vec<String>> {
        self.plan
            .iter()
            .map(|u| u.members.iter().map(|&m| self.names[m].clone()).collect())
            .collect()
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

    /// Is this call of instance `i` one of those timed?
    #[inline]
    pub(super) fn timed(&mut self, i: usize) -> bool {
        if self.time_every == 0 {
            return false;
        }
        match self.time_countdown.get_mut(i) {
            Some(c) => {
                if *c == 0 {
                    *c = self.time_every - 1;
                    true
                } else {
                    *c -= 1;
                    false
                }
            }
            _ => false,
        }
    }

    /// `do_step` of instance `i` from `t` by `h` (macro step `n`), timed as
    /// [`StepTiming`] says; a request to end the simulation is kept in
    /// [`terminated`](Self::terminated).
    pub(super) fn step_one(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        self.step_of(&mut *slaves[i], i, n, t, h)
    }

    /// [`step_one`](Self::step_one) on slave `s` (instance `i`), for the stepping loop to
    /// call on a concrete slave type.
    #[inline]
    pub(super) fn step_of<S: Slave + ?Sized>(
        &mut self,
        s: &mut S,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        if let Some(st) = self.stats.get_mut(i) {
            st.steps += 1;
        }
        let r = if self.timed(i) {
            self.clocked(i, || s.do_step(t, h))
        } else {
            s.do_step(t, h)
        };
        match r {
            Ok(StepOutcome::Complete) => Ok(()),
            other => self.step_outcome(other, i, n, t, h),
        }
    }

    /// Run `call` (a `do_step`) under the clock, the time added to instance `i`'s statistics.
    #[inline(never)]
    pub(super) fn clocked<R>(&mut self, i: usize, call: impl FnOnce() -> R) -> R {
        let t_start = Instant::now();
        let r = call();
        let dt = t_start.elapsed().as_nanos() as u64;
        if let Some(st) = self.stats.get_mut(i) {
            st.timed += 1;
            st.total_ns += dt;
            st.max_ns = st.max_ns.max(dt);
        }
        r
    }

    /// A step that did not simply complete: a request to end the simulation is kept in
    /// [`terminated`](Self::terminated), a discard or an error is the step's error.
    #[cold]
    #[inline(never)]
    pub(super) fn step_outcome(
        &mut self,
        r: Result<StepOutcome, SlaveError>,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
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
            Err(e) => Err(AlgorithmError::at(n, t)(e)),
        }
    }

    /// The error for a plan instance without a slave (the execution checks the count first).
    #[cold]
    pub(super) fn no_slave(i: usize) -> AlgorithmError {
        AlgorithmError::Config(format!("no slave for instance index {i} of the plan"))
    }

    fn check_slaves(&self, slaves: &[Box<dyn Slave>]) -> Result<(), AlgorithmError> {
        if slaves.len() != self.ports.len() {
            return Err(AlgorithmError::Config(
                "number of slaves differs from the plan".into(),
            ));
        }
        Ok(())
    }

    /// Initialization transfers (slaves are past `exit_initialization`): as many passes as
    /// there are instances, each setting inputs from the buffer and reading outputs in
    /// Gauss–Seidel order, so values settle through chains of feedthrough.
    pub fn initialize(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        t0: f64,
    ) -> Result<(), AlgorithmError> {
        self.check_slaves(slaves)?;
        let order: Vec<usize> = self
            .plan
            .iter()
            .flat_map(|u| u.members.iter().copied())
            .collect();
        let passes = self.ports.len().max(1);
        let err = AlgorithmError::at(0, t0);
        for &i in &order {
            self.get_outputs(slaves, i).map_err(&err)?;
        }
        for _ in 0..passes {
            for &i in &order {
                self.set_inputs(slaves, i).map_err(&err)?;
                self.get_outputs(slaves, i).map_err(&err)?;
            }
        }
        // state handles for strong coupling, allocated once
        self.prepare_states(slaves, t0)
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
        self.check_slaves(slaves)?;
        let err = AlgorithmError::at(0, t0);
        if set {
            for i in 0..slaves.len() {
                self.set_inputs(slaves, i).map_err(&err)?;
            }
        }
        for i in 0..slaves.len() {
            self.get_outputs(slaves, i).map_err(&err)?;
        }
        Ok(())
    }

    /// Save the FMU states strong coupling needs (after initialization, once).
    pub fn prepare_states(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        t0: f64,
    ) -> Result<(), AlgorithmError> {
        for u in self.plan.iter().filter(|u| u.strong) {
            for &m in &u.members {
                if self.states[m].is_none() {
                    let h = slaves[m].save_state().map_err(AlgorithmError::at(0, t0))?;
                    self.states[m] = Some(h);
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
        let r = match self.config.kind {
            AlgorithmKind::Jacobi => self.step_jacobi(slaves, n, t, h),
            AlgorithmKind::GaussSeidel => self.step_gauss_seidel(slaves, n, t, h),
        };
        r.map_err(|e| *e)
    }
}

/// `n % d == 0`, without the division for the common `d == 1`.
#[inline]
pub(super) fn due(n: u64, d: u64) -> bool {
    d == 1 || n % d == 0
}
