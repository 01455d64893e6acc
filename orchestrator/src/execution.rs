//! The execution role: owns the slaves, the algorithm and the time (integer step count `n`,
//! `t = t0 + n·h`), initializes, runs to a stop step while feeding observers, and writes and
//! restores checkpoints.
//!
//! # Checkpoints
//! One file: the envelope of [`crate::checkpoint`] (magic, format, length, SHA-256) around a
//! postcard body holding: a format tag, `n`, `t0`, `h` (bit patterns), per instance its
//! name, GUID and `fmi2SerializeFMUstate` bytes, and the algorithm's exchange buffers (the
//! outputs the next step's inputs are taken from). A run restarted from it continues
//! bit-identically: the FMU states hold their inputs and internal time, the buffers hold the
//! values to be passed on, and the step count restores the time exactly.

use crate::algorithm::{
    AlgorithmConfig, AlgorithmError, Exchange, FixedStepAlgorithm, Location, ResolvedConnection,
};
use crate::observer::atomic::AtomicFile;
use crate::observer::stats::RunStats;
use crate::observer::{Observer, ObserverError};
use crate::slave::{Slave, SlaveError};
use crate::system::{Connection, Value};
use modeldesc::{Causality, VarType};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// What to record.
#[derive(Debug, Clone, PartialEq)]
pub enum Recording {
    /// Every output of every instance, in instance then declaration order.
    AllOutputs,
    /// These `(instance, variable)` pairs.
    Variables(Vec<(String, String)>),
}

/// When the connected inputs get their initial values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitTransfer {
    /// After `fmi2ExitInitializationMode` (the default): the outputs of the initialized slaves
    /// are settled through the connections ([`FixedStepAlgorithm::initialize`]: passes in
    /// stepping order), so the first step starts from consistent coupling values.
    #[default]
    AfterInitialization,
    /// As libcosim 0.11's `fixed_step_algorithm` does it, for cross-checks: in Initialization
    /// Mode, outputs read once before the start values are set, then one Jacobi pass (every
    /// input set from the buffer, then every output read) per instance; after
    /// `fmi2ExitInitializationMode` the outputs are read once more, without setting inputs
    /// again. The first step's inputs are then the outputs right after initialization, which
    /// an FMU computes from the inputs it got in Initialization Mode (where FMUs that compute
    /// their outputs only at the exit still give their start values).
    InInitializationMode,
}

impl std::str::FromStr for InitTransfer {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "after-initialization" => Ok(InitTransfer::AfterInitialization),
            "initialization-mode" => Ok(InitTransfer::InInitializationMode),
            other => Err(format!(
                "initial transfer {other:?}: expected after-initialization or initialization-mode"
            )),
        }
    }
}

/// Why an execution failed. [`is_input_error`](ExecError::is_input_error) tells bad input
/// (system, FMU, values: exit code 2) from a simulation failure (exit code 3).
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    #[error("{0}")]
    Input(String),
    #[error("initialization: {0}")]
    Init(#[source] SlaveError),
    #[error(transparent)]
    Algorithm(#[from] AlgorithmError),
    #[error("results: {0}")]
    Observer(#[from] ObserverError),
    #[error("checkpoint {file}: {message}")]
    Checkpoint { file: String, message: String },
}

impl ExecError {
    /// Bad input (system file, FMU, --set value, checkpoint file) rather than a failure of
    /// the simulation itself.
    pub fn is_input_error(&self) -> bool {
        match self {
            ExecError::Input(_) | ExecError::Checkpoint { .. } => true,
            ExecError::Algorithm(a) => matches!(
                a,
                AlgorithmError::AlgebraicLoop { .. } | AlgorithmError::Config(_)
            ),
            _ => false,
        }
    }
}

#[derive(Serialize, Deserialize)]
struct CheckpointFile {
    format: String,
    n: u64,
    t0_bits: u64,
    h_bits: u64,
    instances: Vec<(String, String, Vec<u8>)>,
    exchange: Exchange,
}

const CHECKPOINT_FORMAT: &str = "sahc-master-checkpoint/2";

/// Convert a value to the variable's type (an Integer literal is accepted for a Real, a
/// Real with an integral value for an Integer, "true"/"false"/0/1 for a Boolean, and a
/// String is parsed by the variable's type). Errors say what was expected.
pub fn coerce(instance: &str, var: &modeldesc::ScalarVariable, v: &Value) -> Result<Value, String> {
    let ty = var.kind.var_type();
    let bad = |found: &str| {
        format!(
            "{instance}.{}: {} value expected, found {found}",
            var.name,
            type_name(ty)
        )
    };
    Ok(match (ty, v) {
        (VarType::Real, Value::Real(x)) => Value::Real(*x),
        (VarType::Real, Value::Integer(i)) => Value::Real(*i as f64),
        (VarType::Real, Value::String(s)) => {
            let x = s
                .trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("{s:?}")))?;
            // "1e400" parses as inf: out of range, not a request for infinity.
            let literal = s.trim().trim_start_matches(['+', '-']).to_ascii_lowercase();
            if x.is_infinite() && !matches!(literal.as_str(), "inf" | "infinity") {
                return Err(format!(
                    "{instance}.{}: Real value expected, found {s:?}, beyond the range of a double (±1.8e308)",
                    var.name
                ));
            }
            Value::Real(x)
        }
        (VarType::Integer, Value::Integer(i)) => Value::Integer(*i),
        (VarType::Integer, Value::Real(x)) if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 => {
            Value::Integer(*x as i32)
        }
        (VarType::Integer, Value::String(s)) => Value::Integer(
            s.trim()
                .parse::<i32>()
                .map_err(|_| bad(&format!("{s:?}")))?,
        ),
        (VarType::Boolean, Value::Boolean(b)) => Value::Boolean(*b),
        (VarType::Boolean, Value::Integer(i)) if *i == 0 || *i == 1 => Value::Boolean(*i == 1),
        (VarType::Boolean, Value::String(s)) => match s.trim() {
            "true" | "1" => Value::Boolean(true),
            "false" | "0" => Value::Boolean(false),
            _ => return Err(bad(&format!("{s:?}"))),
        },
        (VarType::String, Value::String(s)) => Value::String(s.clone()),
        (_, other) => return Err(bad(&format!("{other:?}"))),
    })
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// A co-simulation run in progress.
pub struct Execution {
    slaves: Vec<Box<dyn Slave>>,
    names: Vec<String>,
    algorithm: FixedStepAlgorithm,
    algorithm_name: String,
    t0: f64,
    h: f64,
    n: u64,
    columns: Vec<String>,
    locations: Vec<Location>,
    row: Vec<f64>,
    initialized: bool,
    init_transfer: InitTransfer,
}

impl Execution {
    /// Build from slaves (names taken from them), decimations and connections by name.
    /// `h` is the base communication step [s], `t0` the start time [s].
    pub fn new(
        slaves: Vec<Box<dyn Slave>>,
        decimation: Vec<u32>,
        connections: &[Connection],
        config: AlgorithmConfig,
        t0: f64,
        h: f64,
        recording: &Recording,
    ) -> Result<Execution, ExecError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(ExecError::Input(format!(
                "base step {h} s: a positive finite step expected"
            )));
        }
        if !t0.is_finite() {
            return Err(ExecError::Input(format!(
                "start time {t0} s: a finite time expected"
            )));
        }
        let names: Vec<String> = slaves
            .iter()
            .map(|s| s.instance_name().to_string())
            .collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(ExecError::Input(format!("instance name {n:?} used twice")));
            }
        }
        let index = |name: &str, what: &str| -> Result<usize, ExecError> {
            names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| ExecError::Input(format!("{what}: unknown instance {name:?}")))
        };
        let mut resolved = Vec::with_capacity(connections.len());
        for c in connections {
            let label = format!(
                "connection {}.{} -> {}.{}",
                c.from.instance, c.from.variable, c.to.instance, c.to.variable
            );
            let a = index(&c.from.instance, &label)?;
            let b = index(&c.to.instance, &label)?;
            let va = slaves[a]
                .model_description()
                .variable(&c.from.variable)
                .ok_or_else(|| {
                    ExecError::Input(format!(
                        "{label}: {} has no variable {:?}",
                        c.from.instance, c.from.variable
                    ))
                })?;
            let vb = slaves[b]
                .model_description()
                .variable(&c.to.variable)
                .ok_or_else(|| {
                    ExecError::Input(format!(
                        "{label}: {} has no variable {:?}",
                        c.to.instance, c.to.variable
                    ))
                })?;
            if vb.causality != Causality::Input {
                return Err(ExecError::Input(format!(
                    "{label}: {}.{} is not an input (causality {:?})",
                    c.to.instance, c.to.variable, vb.causality
                )));
            }
            if va.kind.var_type() != vb.kind.var_type() {
                return Err(ExecError::Input(format!(
                    "{label}: types differ ({} -> {})",
                    type_name(va.kind.var_type()),
                    type_name(vb.kind.var_type())
                )));
            }
            resolved.push(ResolvedConnection {
                from: a,
                from_var: c.from.variable.clone(),
                to: b,
                to_var: c.to.variable.clone(),
                ty: va.kind.var_type(),
                from_vr: va.value_reference,
                to_vr: vb.value_reference,
                factor: c.factor,
                offset: c.offset,
            });
        }
        let algorithm_name = format!(
            "{:?}{}",
            config.kind,
            if config.strong_coupling.enabled {
                "+strong-coupling"
            } else {
                ""
            }
        );
        let mds: Vec<&modeldesc::ModelDescription> =
            slaves.iter().map(|s| s.model_description()).collect();
        let mut algorithm =
            FixedStepAlgorithm::new(config, names.clone(), &mds, decimation, resolved)?;
        // recorded columns
        let mut cols: Vec<(usize, VarType, u32, String)> = Vec::new();
        match recording {
            Recording::AllOutputs => {
                for (i, s) in slaves.iter().enumerate() {
                    for v in s.model_description().outputs() {
                        if v.kind.var_type() != VarType::String {
                            cols.push((
                                i,
                                v.kind.var_type(),
                                v.value_reference,
                                format!("{}.{}", names[i], v.name),
                            ));
                        }
                    }
                }
            }
            Recording::Variables(list) => {
                for (inst, var) in list {
                    let i = index(inst, "recorded variable")?;
                    let v = slaves[i].model_description().variable(var).ok_or_else(|| {
                        ExecError::Input(format!(
                            "recorded variable {inst}.{var}: {inst} has no variable {var:?}"
                        ))
                    })?;
                    if v.kind.var_type() == VarType::String {
                        return Err(ExecError::Input(format!(
                            "recorded variable {inst}.{var}: String variables cannot be recorded"
                        )));
                    }
                    cols.push((
                        i,
                        v.kind.var_type(),
                        v.value_reference,
                        format!("{inst}.{var}"),
                    ));
                }
            }
        }
        let reads: Vec<(usize, VarType, u32)> = cols.iter().map(|c| (c.0, c.1, c.2)).collect();
        let locations = algorithm.locations(&reads)?;
        let columns: Vec<String> = cols.into_iter().map(|c| c.3).collect();
        let row = vec![0.0; columns.len()];
        Ok(Execution {
            slaves,
            names,
            algorithm,
            algorithm_name,
            t0,
            h,
            n: 0,
            columns,
            locations,
            row,
            initialized: false,
            init_transfer: InitTransfer::default(),
        })
    }

    /// Instance names.
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Recorded column names (`instance.variable`).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }
    /// Current step count.
    pub fn step_count(&self) -> u64 {
        self.n
    }
    /// Current time `t0 + n·h` [s].
    pub fn time(&self) -> f64 {
        self.t0 + self.n as f64 * self.h
    }
    /// Base step [s].
    pub fn base_step(&self) -> f64 {
        self.h
    }
    /// Which `do_step` calls are timed for the statistics (default: one in 16).
    pub fn set_step_timing(&mut self, timing: crate::algorithm::StepTiming) {
        self.algorithm.set_step_timing(timing);
    }

    /// The algorithm (order, statistics, exchange buffers).
    pub fn algorithm(&self) -> &FixedStepAlgorithm {
        &self.algorithm
    }
    /// The slaves (read access, e.g. to drain logs).
    pub fn slaves_mut(&mut self) -> &mut [Box<dyn Slave>] {
        &mut self.slaves
    }
    /// The step count of time `t` [s] (rounded to the nearest step).
    pub fn steps_for(&self, t: f64) -> Result<u64, ExecError> {
        let x = ((t - self.t0) / self.h).round();
        if !(0.0..9.0e15).contains(&x) {
            return Err(ExecError::Input(format!(
                "time {t} s is before the start {} s or out of range",
                self.t0
            )));
        }
        Ok(x as u64)
    }

    /// Choose when the connected inputs get their initial values (before
    /// [`initialize`](Self::initialize)).
    pub fn set_init_transfer(&mut self, t: InitTransfer) {
        self.init_transfer = t;
    }

    /// Set up, enter initialization, apply `values` (instance index, variable, value — start
    /// values and parameters, later ones win), exit initialization, settle the connections.
    /// `stop` is passed to the slaves' `setup` (rounded up to the largest decimation).
    pub fn initialize(
        &mut self,
        values: &[(String, String, Value)],
        stop: Option<f64>,
    ) -> Result<(), ExecError> {
        // resolve and coerce every value first: bad input is reported before any FMI call
        let mut resolved: Vec<(usize, VarType, u32, Value)> = Vec::new();
        for (inst, var, v) in values {
            let i = self.names.iter().position(|n| n == inst).ok_or_else(|| {
                ExecError::Input(format!("value for {inst}.{var}: unknown instance {inst:?}"))
            })?;
            let md = self.slaves[i].model_description();
            let sv = md.variable(var).ok_or_else(|| {
                ExecError::Input(format!(
                    "value for {inst}.{var}: {inst} ({}) has no variable {var:?}",
                    md.model_identifier()
                ))
            })?;
            if !matches!(sv.causality, Causality::Parameter | Causality::Input)
                || sv.variability == modeldesc::Variability::Constant
            {
                return Err(ExecError::Input(format!(
                    "value for {inst}.{var}: only parameters and inputs can be set, {var} is {:?}/{:?}",
                    sv.causality, sv.variability
                )));
            }
            let v = coerce(inst, sv, v).map_err(ExecError::Input)?;
            resolved.push((i, sv.kind.var_type(), sv.value_reference, v));
        }
        let stop_rounded = stop.map(|s| {
            let d = self.algorithm.max_decimation() as f64;
            let steps = ((s - self.t0) / self.h / d).ceil() * d;
            self.t0 + steps * self.h
        });
        for s in &mut self.slaves {
            s.setup(self.t0, stop_rounded).map_err(ExecError::Init)?;
            s.enter_initialization().map_err(ExecError::Init)?;
        }
        let in_init_mode = self.init_transfer == InitTransfer::InInitializationMode;
        if in_init_mode {
            self.algorithm
                .transfer_pass(&mut self.slaves, self.t0, false)?;
        }
        for (i, _ty, vr, v) in &resolved {
            let s = &mut self.slaves[*i];
            let r = match v {
                Value::Real(x) => s.set_real(&[*vr], &[*x]),
                Value::Integer(x) => s.set_integer(&[*vr], &[*x]),
                Value::Boolean(x) => s.set_boolean(&[*vr], &[*x]),
                Value::String(x) => s.set_string(&[*vr], std::slice::from_ref(x)),
            };
            r.map_err(ExecError::Init)?;
        }
        if in_init_mode {
            for _ in 0..self.slaves.len() {
                self.algorithm
                    .transfer_pass(&mut self.slaves, self.t0, true)?;
            }
        }
        for s in &mut self.slaves {
            s.exit_initialization().map_err(ExecError::Init)?;
        }
        if in_init_mode {
            self.algorithm
                .transfer_pass(&mut self.slaves, self.t0, false)?;
            self.algorithm.prepare_states(&mut self.slaves, self.t0)?;
        } else {
            self.algorithm.initialize(&mut self.slaves, self.t0)?;
        }
        self.initialized = true;
        Ok(())
    }

    fn fill_row(&mut self) {
        let ex = self.algorithm.exchange();
        for (r, l) in self.row.iter_mut().zip(&self.locations) {
            *r = match l.ty {
                VarType::Real => ex.reals.get(l.index).copied().unwrap_or(f64::NAN),
                VarType::Integer => ex
                    .integers
                    .get(l.index)
                    .map(|&x| x as f64)
                    .unwrap_or(f64::NAN),
                _ => ex
                    .booleans
                    .get(l.index)
                    .map(|&x| x as u8 as f64)
                    .unwrap_or(f64::NAN),
            };
        }
    }

    /// Start the observers and record the current point (call once per output).
    pub fn start_observers(
        &mut self,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(), ExecError> {
        self.fill_row();
        let t = self.time();
        for o in observers.iter_mut() {
            o.start(&self.columns)?;
            o.record(self.n, t, &self.row)?;
        }
        Ok(())
    }

    /// The slave's request to end the simulation, if one asked (the run then ended there).
    pub fn terminated(&self) -> Option<&crate::algorithm::Termination> {
        self.algorithm.terminated()
    }

    /// Step until the step count reaches `n_end`, recording after every step, or until a
    /// slave asks to end the simulation ([`terminated`](Self::terminated)): that step is
    /// recorded (whatever the recording decimation) and the run ends without error. If
    /// `checkpoint` is `(n_ck, file)` and `n_ck` is passed, a checkpoint is written there.
    /// `progress(n)` is called every 1000 steps.
    pub fn run_until(
        &mut self,
        n_end: u64,
        observers: &mut [&mut dyn Observer],
        checkpoint: Option<(u64, &Path)>,
        progress: &mut dyn FnMut(u64),
    ) -> Result<(), ExecError> {
        if !self.initialized {
            return Err(ExecError::Input("run before initialize".into()));
        }
        if let Some((nc, f)) = checkpoint {
            if nc == self.n {
                self.save_checkpoint(f)?;
            }
        }
        while self.n < n_end {
            self.algorithm
                .step(&mut self.slaves, self.n, self.t0, self.h)?;
            self.n += 1;
            self.fill_row();
            let t = self.time();
            // a slave asked to end the simulation: this row is the last one, always recorded
            let end = self
                .algorithm
                .terminated()
                .is_some_and(|tm| self.n >= tm.step);
            for o in observers.iter_mut() {
                if end {
                    o.record_final(self.n, t, &self.row)?;
                } else {
                    o.record(self.n, t, &self.row)?;
                }
            }
            if end {
                break;
            }
            if let Some((nc, f)) = checkpoint {
                if nc == self.n {
                    self.save_checkpoint(f)?;
                }
            }
            if self.n % 1000 == 0 {
                progress(self.n);
            }
        }
        Ok(())
    }

    /// Write a checkpoint of the current point to `file` (atomically).
    pub fn save_checkpoint(&mut self, file: &Path) -> Result<(), ExecError> {
        let ck_err = |m: String| ExecError::Checkpoint {
            file: file.display().to_string(),
            message: m,
        };
        let mut instances = Vec::with_capacity(self.slaves.len());
        for s in &mut self.slaves {
            let h = s.save_state().map_err(|e| ck_err(e.to_string()))?;
            let bytes = s.serialize_state(h);
            let _ = s.release_state(h);
            let bytes = bytes.map_err(|e| ck_err(e.to_string()))?;
            instances.push((
                s.instance_name().to_string(),
                s.model_description().guid.clone(),
                bytes,
            ));
        }
        let ck = CheckpointFile {
            format: CHECKPOINT_FORMAT.into(),
            n: self.n,
            t0_bits: self.t0.to_bits(),
            h_bits: self.h.to_bits(),
            instances,
            exchange: self.algorithm.exchange().clone(),
        };
        let body = postcard::to_allocvec(&ck).map_err(|e| ck_err(e.to_string()))?;
        AtomicFile::write_all(file, &crate::checkpoint::seal(&body))
            .map_err(|e| ck_err(e.to_string()))
    }

    /// Restore a checkpoint written by the same system (after [`initialize`](Self::initialize)).
    pub fn restore_checkpoint(&mut self, file: &Path) -> Result<(), ExecError> {
        let ck_err = |m: String| ExecError::Checkpoint {
            file: file.display().to_string(),
            message: m,
        };
        let bytes = crate::input::read_bytes(file, crate::input::MAX_CHECKPOINT_BYTES)
            .map_err(|e| ck_err(format!("cannot read: {e}")))?;
        let body = crate::checkpoint::open(&bytes).map_err(ck_err)?;
        let ck: CheckpointFile = postcard::from_bytes(body)
            .map_err(|e| ck_err(format!("not a checkpoint file: {e}")))?;
        if ck.format != CHECKPOINT_FORMAT {
            return Err(ck_err(format!(
                "format {:?}, {CHECKPOINT_FORMAT:?} expected",
                ck.format
            )));
        }
        if ck.t0_bits != self.t0.to_bits() || ck.h_bits != self.h.to_bits() {
            return Err(ck_err(format!(
                "start {} s / step {} s, this run has {} s / {} s",
                f64::from_bits(ck.t0_bits),
                f64::from_bits(ck.h_bits),
                self.t0,
                self.h
            )));
        }
        if ck.instances.len() != self.slaves.len() {
            return Err(ck_err(format!(
                "{} instances, this system has {}",
                ck.instances.len(),
                self.slaves.len()
            )));
        }
        for ((name, guid, _), s) in ck.instances.iter().zip(&self.slaves) {
            if name != s.instance_name() || guid != &s.model_description().guid {
                return Err(ck_err(format!(
                    "instance {name} (GUID {guid}) does not match {} (GUID {})",
                    s.instance_name(),
                    s.model_description().guid
                )));
            }
        }
        let t = self.t0 + ck.n as f64 * self.h;
        if !t.is_finite() || ck.n > (1u64 << 53) {
            return Err(ck_err(format!(
                "step count {} (t = {t} s) is not a reachable communication point",
                ck.n
            )));
        }
        let t_ahead = self.t0 + (ck.n + self.algorithm.max_decimation()) as f64 * self.h;
        for ((name, _, state), s) in ck.instances.iter().zip(&mut self.slaves) {
            let h = s
                .deserialize_state(state)
                .map_err(|e| ck_err(format!("instance {name}: {e}")))?;
            let r = s.restore_state(h);
            let _ = s.release_state(h);
            r.map_err(|e| ck_err(format!("instance {name}: {e}")))?;
            // The restored state's own time must be the checkpoint's communication point (a
            // decimated instance may be up to its decimation ahead: it stepped to the end of
            // its macro step).
            if let Some(ts) = s.time() {
                let tol = 1e-9 * t_ahead.abs().max(1.0);
                if !(ts >= t - tol && ts <= t_ahead + tol) {
                    return Err(ck_err(format!(
                        "instance {name}: its restored state is at t = {ts} s, the checkpoint says step {} (t = {t} s)",
                        ck.n
                    )));
                }
            }
        }
        self.algorithm
            .set_exchange(ck.exchange)
            .map_err(|e| ck_err(e.to_string()))?;
        self.n = ck.n;
        Ok(())
    }

    /// Terminate every slave (errors collected into one message).
    pub fn terminate(&mut self) -> Result<(), ExecError> {
        let mut errs = Vec::new();
        for s in &mut self.slaves {
            if let Err(e) = s.terminate() {
                errs.push(e.to_string());
            }
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(ExecError::Input(format!("terminate: {}", errs.join("; "))))
        }
    }

    /// Statistics of the run so far.
    pub fn stats(
        &self,
        simulated_s: f64,
        wall_s: f64,
        steps: u64,
        error: Option<String>,
    ) -> RunStats {
        let mut st = RunStats::new(
            &self.names,
            self.algorithm.stats(),
            simulated_s,
            wall_s,
            steps,
            self.algorithm.coupling_iterations,
            self.algorithm_name.clone(),
            error,
        );
        st.terminated_by_model = self.algorithm.terminated().cloned();
        let counts: Vec<_> = self.slaves.iter().map(|s| s.log_counts()).collect();
        st.set_log_counts(&counts);
        st
    }

    /// Run to `n_end` writing into `recorder` and the stats file; on a mid-run failure, the
    /// rows recorded so far are committed and the stats file names the error, then the error
    /// is returned. Returns the stats on success.
    pub fn run_recorded(
        &mut self,
        n_end: u64,
        recorder: &mut dyn Observer,
        stats_file: Option<&Path>,
        checkpoint: Option<(u64, &Path)>,
        progress: &mut dyn FnMut(u64),
    ) -> Result<RunStats, ExecError> {
        let n_start = self.n;
        let t_start = self.time();
        let wall = Instant::now();
        let mut r = self.start_observers(&mut [recorder]);
        if r.is_ok() {
            r = self.run_until(n_end, &mut [recorder], checkpoint, progress);
        }
        let wall_s = wall.elapsed().as_secs_f64();
        let fin = recorder.finish();
        let stats = self.stats(
            self.time() - t_start,
            wall_s,
            self.n - n_start,
            r.as_ref().err().map(|e| e.to_string()),
        );
        if let Some(f) = stats_file {
            let _ = stats.write(f);
        }
        r?;
        fin?;
        Ok(stats)
    }
}

/// Kinds of values accepted for `coerce` from a `--set` string.
pub fn value_from_str(s: &str) -> Value {
    Value::String(s.to_string())
}
