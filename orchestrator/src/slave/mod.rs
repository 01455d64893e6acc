//! The slave role (libcosim's `slave`): one simulator instance as the master sees it —
//! independent of FMI, so algorithms can be tested with [`mock`] slaves.
//!
//! Life cycle, driven by [`crate::execution::Execution`]:
//! `setup(start, stop)` → `enter_initialization` → `set_*` (parameters, start values) →
//! `exit_initialization` → (`set_*` inputs, `do_step(t, h)`, `get_*` outputs)* → `terminate`.
//! Value references are those of the instance's model description, unique per value type.

pub mod mock;

use modeldesc::ModelDescription;

/// Result of a successful `do_step` call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// The step reached `t + h`.
    Complete,
    /// The slave could not complete the step but stays usable (`fmi2Discard`); the master
    /// treats this as a simulation failure at this step (fixed-step algorithms cannot retry).
    Discard,
    /// The slave returned `fmi2Discard` and asks to end the simulation
    /// (`fmi2GetBooleanStatus(fmi2Terminated)` true, e.g. the Reference FMUs' Stair): the
    /// master records this step and ends the run normally. `last_successful_time` is
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` where the slave reports it.
    Terminated { last_successful_time: Option<f64> },
}

/// An opaque handle to a state saved inside the slave ([`Slave::save_state`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct StateHandle(pub usize);

/// A message the slave logged (FMI logger callback), collected per instance.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    /// `fmi2Status` of the message: 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending.
    pub status: i32,
    pub category: String,
    pub message: String,
}

/// Numbers of log messages an instance sent, by status, and of calls that returned
/// `fmi2Warning`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LogCounts {
    /// Messages with status fmi2OK (or fmi2Pending).
    pub info: u64,
    /// Messages with status fmi2Warning.
    pub warnings: u64,
    /// Messages with status fmi2Discard.
    pub discards: u64,
    /// Messages with status fmi2Error or fmi2Fatal.
    pub errors: u64,
    /// Calls that returned fmi2Warning.
    pub warning_returns: u64,
}

/// Error from one slave call. Every variant names the instance and the call.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SlaveError {
    /// The slave returned an error status (`fmi2Error` / `fmi2Fatal`) or its own error.
    #[error("{instance}: {call} failed ({status}){}", fmt_msgs(.messages))]
    Failed {
        instance: String,
        call: &'static str,
        status: String,
        /// The slave's last log messages, for the report.
        messages: Vec<String>,
    },
    /// A value reference the slave does not know.
    #[error("{instance}: {call}: unknown {ty} value reference {vr}")]
    UnknownReference {
        instance: String,
        call: &'static str,
        ty: &'static str,
        vr: u32,
    },
    /// The slave does not provide this capability (e.g. FMU state get/set).
    #[error("{instance}: {call} is not supported by this slave ({reason})")]
    Unsupported {
        instance: String,
        call: &'static str,
        reason: String,
    },
    /// A saved-state handle or serialized state that does not belong to this slave.
    #[error("{instance}: {call}: invalid state: {reason}")]
    InvalidState {
        instance: String,
        call: &'static str,
        reason: String,
    },
}

fn fmt_msgs(m: &[String]) -> String {
    if m.is_empty() {
        String::new()
    } else {
        format!(": {}", m.join(" | "))
    }
}

impl SlaveError {
    /// The instance the error is about.
    pub fn instance(&self) -> &str {
        match self {
            SlaveError::Failed { instance, .. }
            | SlaveError::UnknownReference { instance, .. }
            | SlaveError::Unsupported { instance, .. }
            | SlaveError::InvalidState { instance, .. } => instance,
        }
    }
}

/// One simulator instance, FMI-agnostic.
///
/// All `get_*`/`set_*` take parallel slices of value references and values (same length;
/// a mismatch is an error, never a panic). Implementations must not allocate on the
/// `get_real`/`set_real`/`do_step` path when called repeatedly with the same lengths.
pub trait Slave: Send {
    /// Instance name (unique in the execution).
    fn instance_name(&self) -> &str;
    /// The model description the slave was built from.
    fn model_description(&self) -> &ModelDescription;

    /// `fmi2SetupExperiment`: start time and optional stop time [s].
    fn setup(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError>;
    /// `fmi2EnterInitializationMode`.
    fn enter_initialization(&mut self) -> Result<(), SlaveError>;
    /// `fmi2ExitInitializationMode`.
    fn exit_initialization(&mut self) -> Result<(), SlaveError>;

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError>;
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError>;
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError>;
    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError>;
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError>;
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError>;
    fn set_string(&mut self, vr: &[u32], values: &[String]) -> Result<(), SlaveError>;
    fn get_string(&mut self, vr: &[u32], values: &mut [String]) -> Result<(), SlaveError>;

    /// Advance from communication point `t` [s] by `h` [s].
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, SlaveError>;

    /// Save the complete internal state; returns a handle valid until
    /// [`release_state`](Slave::release_state).
    fn save_state(&mut self) -> Result<StateHandle, SlaveError>;
    /// Overwrite an existing saved state with the current state (no new allocation where the
    /// slave can avoid it — used by strong coupling every step).
    fn update_state(&mut self, handle: StateHandle) -> Result<(), SlaveError>;
    /// Return to a saved state.
    fn restore_state(&mut self, handle: StateHandle) -> Result<(), SlaveError>;
    /// Free a saved state.
    fn release_state(&mut self, handle: StateHandle) -> Result<(), SlaveError>;
    /// Serialize a saved state to bytes (checkpoint files).
    fn serialize_state(&mut self, handle: StateHandle) -> Result<Vec<u8>, SlaveError>;
    /// Make a saved state from bytes produced by [`serialize_state`](Slave::serialize_state)
    /// of an instance of the same model.
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle, SlaveError>;

    /// The slave's own idea of the current communication point [s]
    /// (`fmi2GetRealStatus(fmi2LastSuccessfulTime)`), `None` where it cannot tell. Used to
    /// check that a restored checkpoint's step count agrees with the restored states.
    fn time(&mut self) -> Option<f64> {
        None
    }

    /// `fmi2Terminate`. Called once at the end; errors are reported, not fatal.
    fn terminate(&mut self) -> Result<(), SlaveError>;

    /// Messages logged since the last call (drains the buffer).
    fn take_log(&mut self) -> Vec<LogMessage> {
        Vec::new()
    }

    /// Log messages by status and warning returns so far (for the run statistics).
    fn log_counts(&self) -> LogCounts {
        LogCounts::default()
    }

    /// This slave as an FMU instance, `None` for any other kind: the stepping loop then makes
    /// the value and step calls on the concrete [`FmuSlave`](crate::fmu::FmuSlave) (static
    /// calls, inlined), the same calls with the same checks as through this trait.
    fn as_fmu(&mut self) -> Option<&mut crate::fmu::FmuSlave> {
        None
    }
}

/// Check that a value-reference slice and a value slice have the same length.
#[inline]
pub(crate) fn check_len(
    instance: &str,
    call: &'static str,
    nvr: usize,
    nv: usize,
) -> Result<(), SlaveError> {
    if nvr == nv {
        Ok(())
    } else {
        Err(len_error(instance, call, nvr, nv))
    }
}

#[cold]
#[inline(never)]
fn len_error(instance: &str, call: &'static str, nvr: usize, nv: usize) -> SlaveError {
    SlaveError::Failed {
        instance: instance.to_string(),
        call,
        status: format!("{nvr} value references but {nv} values"),
        messages: Vec::new(),
    }
}
