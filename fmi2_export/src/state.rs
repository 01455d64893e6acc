//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.x sect. 4.2.4, Fig. 9) as ONE table: a
//! bit mask of allowed states per API function, checked in one place ([`crate::guard`]), in the
//! manner of Reference-FMUs `src/fmi2Functions.c`.
//!
//! Differences from Reference-FMUs (a choice where the standard leaves room):
//! * `Fatal` is a state of its own: a poisoned instance accepts only `fmi2FreeInstance`.
//! * `fmi2GetStatus`/`fmi2Get*Status` are also allowed in `StepCanceled` (the standard's
//!   state chart allows them there; Reference-FMUs omit it).
//! * Model-Exchange states (EventMode, ContinuousTimeMode) do not exist: this is a CS-only layer.

use serde::{Deserialize, Serialize};

/// A state of an FMU instance. Each is one bit, so a set of states is a `u16` mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u16)]
pub enum State {
    /// Before `fmi2Instantiate` / after `fmi2FreeInstance` (no instance exists).
    StartAndEnd = 1 << 0,
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated = 1 << 1,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 2,
    /// Ready for `fmi2DoStep`.
    StepComplete = 1 << 3,
    /// An asynchronous step is running (never entered: this layer steps synchronously).
    StepInProgress = 1 << 4,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed = 1 << 5,
    /// `fmi2CancelStep` was called during an asynchronous step (never entered in practice).
    StepCanceled = 1 << 6,
    /// After `fmi2Terminate`.
    Terminated = 1 << 7,
    /// A function returned `fmi2Error`.
    Error = 1 << 8,
    /// A function returned `fmi2Fatal` (e.g. a panic in model code): the instance is poisoned.
    Fatal = 1 << 9,
}

impl State {
    /// Every state, in the order of the enum.
    pub const ALL: [State; 10] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The state's bit in a mask.
    pub const fn bit(self) -> u16 {
        self as u16
    }

    /// Name as used in messages, e.g. `"StepComplete"`.
    pub fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "StartAndEnd",
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    /// Names of the states in `mask`, joined with `|`.
    pub fn names_in(mask: u16) -> String {
        let v: Vec<&str> = State::ALL
            .iter()
            .filter(|s| mask & s.bit() != 0)
            .map(|s| s.name())
            .collect();
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join("|")
        }
    }
}

/// Every exported FMI 2.0 function (common + Co-Simulation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const START: u16 = State::StartAndEnd.bit();
const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const COMPLETE: u16 = State::StepComplete.bit();
const IN_PROGRESS: u16 = State::StepInProgress.bit();
const FAILED: u16 = State::StepFailed.bit();
const CANCELED: u16 = State::StepCanceled.bit();
const TERMINATED: u16 = State::Terminated.bit();
const ERROR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();

/// States in which the instance can be freed or reset (everything but a running step;
/// `fmi2FreeInstance` additionally accepts `Fatal`).
const LIVE: u16 = INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// States in which variables can be read.
const READABLE: u16 = INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// States in which variables can be written (which variables: see `abi::check_settable`).
const WRITABLE: u16 = INST | INIT | COMPLETE;
/// States in which the step status can be inquired.
const STATUS: u16 = COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED;

impl Func {
    /// Every function, in the order of the enum.
    pub const ALL: [Func; 34] = [
        Func::GetTypesPlatform,
        Func::GetVersion,
        Func::SetDebugLogging,
        Func::Instantiate,
        Func::FreeInstance,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::SetReal,
        Func::SetInteger,
        Func::SetBoolean,
        Func::SetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
    ];

    /// THE allowed-state table: the states in which each function may be called.
    #[inline]
    pub const fn allowed(self) -> u16 {
        match self {
            Func::GetTypesPlatform | Func::GetVersion => START | LIVE | IN_PROGRESS | FATAL,
            Func::SetDebugLogging => LIVE | IN_PROGRESS,
            Func::Instantiate => START,
            Func::FreeInstance => LIVE | FATAL,
            Func::SetupExperiment => INST,
            Func::EnterInitializationMode => INST,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => COMPLETE | FAILED,
            Func::Reset => LIVE,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => READABLE,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => WRITABLE,
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => LIVE,
            Func::GetDirectionalDerivative => READABLE,
            Func::SetRealInputDerivatives => INST | INIT | COMPLETE,
            Func::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Func::DoStep => COMPLETE,
            Func::CancelStep => IN_PROGRESS,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => STATUS,
        }
    }

    /// May this function be called in `state`?
    #[inline]
    pub const fn allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }

    /// Does the function take an `fmi2Component` (all but the two version queries and
    /// `fmi2Instantiate`)?
    pub const fn takes_instance(self) -> bool {
        !matches!(
            self,
            Func::GetTypesPlatform | Func::GetVersion | Func::Instantiate
        )
    }

    /// The C symbol name, e.g. `"fmi2DoStep"`.
    pub fn name(self) -> &'static str {
        match self {
            Func::GetTypesPlatform => "fmi2GetTypesPlatform",
            Func::GetVersion => "fmi2GetVersion",
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::Instantiate => "fmi2Instantiate",
            Func::FreeInstance => "fmi2FreeInstance",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFMUstate => "fmi2GetFMUstate",
            Func::SetFMUstate => "fmi2SetFMUstate",
            Func::FreeFMUstate => "fmi2FreeFMUstate",
            Func::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFMUstate => "fmi2SerializeFMUstate",
            Func::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_is_listed_once_and_named_uniquely() {
        let mut names: Vec<&str> = Func::ALL.iter().map(|f| f.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Func::ALL.len());
    }

    /// Spot checks against the FMI 2.0 CS state chart, independent of the table's own masks
    /// (the generated state-table test can only check that the guard obeys the table).
    #[test]
    fn table_agrees_with_the_fmi2_cs_state_chart() {
        use State::*;
        let only = |f: Func, states: &[State]| {
            for s in State::ALL {
                assert_eq!(
                    f.allowed_in(s),
                    states.contains(&s),
                    "{} in {}",
                    f.name(),
                    s.name()
                );
            }
        };
        only(Func::Instantiate, &[StartAndEnd]);
        only(Func::SetupExperiment, &[Instantiated]);
        only(Func::EnterInitializationMode, &[Instantiated]);
        only(Func::ExitInitializationMode, &[InitializationMode]);
        only(Func::DoStep, &[StepComplete]);
        only(Func::CancelStep, &[StepInProgress]);
        only(Func::Terminate, &[StepComplete, StepFailed]);
        only(
            Func::SetReal,
            &[Instantiated, InitializationMode, StepComplete],
        );
        only(
            Func::GetReal,
            &[
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
            ],
        );
        only(
            Func::Reset,
            &[
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
            ],
        );
    }

    #[test]
    fn only_free_instance_is_allowed_on_a_poisoned_instance() {
        let in_fatal: Vec<Func> = Func::ALL
            .iter()
            .copied()
            .filter(|f| f.takes_instance() && f.allowed_in(State::Fatal))
            .collect();
        assert_eq!(in_fatal, vec![Func::FreeInstance]);
    }

    #[test]
    fn error_state_allows_only_free_reset_getters_and_fmu_state() {
        for f in Func::ALL
            .iter()
            .copied()
            .filter(|f| f.takes_instance() && f.allowed_in(State::Error))
        {
            let n = f.name();
            assert!(
                n.starts_with("fmi2Get")
                    || n.ends_with("FMUstate")
                    || n.ends_with("FMUstateSize")
                    || matches!(f, Func::FreeInstance | Func::Reset | Func::SetDebugLogging),
                "{n} allowed in Error"
            );
        }
    }
}
