//! The interface between the FMI layer and a model crate.

use modeldesc::ModelDescription;
use serde::{de::DeserializeOwned, Serialize};
use std::path::Path;

/// Error a model returns; the layer maps it to an FMI status and logs the message.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum ModelError {
    /// The step cannot be completed as asked, but the instance stays usable (`fmi2Discard`).
    #[error("{0}")]
    Discard(String),
    /// Bad parameter, input, resource file etc. (`fmi2Error`); the instance goes to the Error
    /// state (only getters, FMU-state functions, `fmi2Reset` and `fmi2FreeInstance` remain).
    #[error("{0}")]
    Error(String),
    /// Internal state is corrupt (`fmi2Fatal`); the instance is poisoned.
    #[error("{0}")]
    Fatal(String),
}

/// Value store, indexed by value reference within each type.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize, Default)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    pub strings: Vec<String>,
}

/// Write `x` at slot `i`, growing `slots` with `fill` up to it first.
fn put_at<T: Clone>(slots: &mut Vec<T>, i: usize, fill: T, x: T) {
    if slots.len() <= i {
        slots.resize(i + 1, fill);
    }
    if let Some(s) = slots.get_mut(i) {
        *s = x;
    }
}

impl Values {
    /// Read a Real by value reference; NaN for an undeclared vr (never panics). [`Values::get_real`]
    /// tells the two apart.
    pub fn real(&self, vr: u32) -> f64 {
        self.reals.get(vr as usize).copied().unwrap_or(f64::NAN)
    }
    pub fn set_real(&mut self, vr: u32, v: f64) {
        if let Some(x) = self.reals.get_mut(vr as usize) {
            *x = v;
        }
    }
    pub fn integer(&self, vr: u32) -> i32 {
        self.integers.get(vr as usize).copied().unwrap_or(0)
    }
    pub fn set_integer(&mut self, vr: u32, v: i32) {
        if let Some(x) = self.integers.get_mut(vr as usize) {
            *x = v;
        }
    }
    pub fn boolean(&self, vr: u32) -> bool {
        self.booleans.get(vr as usize).copied().unwrap_or(false)
    }
    pub fn set_boolean(&mut self, vr: u32, v: bool) {
        if let Some(x) = self.booleans.get_mut(vr as usize) {
            *x = v;
        }
    }
    pub fn string(&self, vr: u32) -> &str {
        self.strings
            .get(vr as usize)
            .map(|s| s.as_str())
            .unwrap_or("")
    }
    pub fn set_string(&mut self, vr: u32, v: &str) {
        if let Some(x) = self.strings.get_mut(vr as usize) {
            *x = v.to_string();
        }
    }
    /// The Real at `vr`, `None` if the store has no such slot.
    pub fn get_real(&self, vr: u32) -> Option<f64> {
        self.reals.get(vr as usize).copied()
    }
    /// The Integer at `vr`, `None` if the store has no such slot.
    pub fn get_integer(&self, vr: u32) -> Option<i32> {
        self.integers.get(vr as usize).copied()
    }
    /// The Boolean at `vr`, `None` if the store has no such slot.
    pub fn get_boolean(&self, vr: u32) -> Option<bool> {
        self.booleans.get(vr as usize).copied()
    }
    /// The String at `vr`, `None` if the store has no such slot.
    pub fn get_string(&self, vr: u32) -> Option<&str> {
        self.strings.get(vr as usize).map(|s| s.as_str())
    }
    /// A store holding every declared start value (0 / false / "" where none is declared).
    pub fn from_description(md: &ModelDescription) -> Values {
        use modeldesc::VarKind;
        let mut v = Values::default();
        for sv in &md.variables {
            let i = sv.value_reference as usize;
            match &sv.kind {
                VarKind::Real { start, .. } => {
                    put_at(&mut v.reals, i, 0.0, start.unwrap_or(0.0));
                }
                VarKind::Integer { start, .. } => {
                    put_at(&mut v.integers, i, 0, start.unwrap_or(0));
                }
                VarKind::Boolean { start } => {
                    put_at(&mut v.booleans, i, false, start.unwrap_or(false));
                }
                VarKind::String { start } => {
                    put_at(
                        &mut v.strings,
                        i,
                        String::new(),
                        start.clone().unwrap_or_default(),
                    );
                }
            }
        }
        v
    }
}

/// Severity of a log message (maps to `fmi2Status` in the logger call).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// Where a model sends log messages; the layer forwards them to the importer's callback,
/// filtered by `fmi2SetDebugLogging` and the declared categories.
pub trait Log {
    /// `category` must be one declared in the model description (e.g. "logEvents").
    fn log(&mut self, level: LogLevel, category: &str, message: &str);

    /// As [`Log::log`], but the message is only formatted if it will be forwarded to the
    /// importer (its category is switched on, or its level is Discard or worse). Use it for
    /// messages that carry numbers: with logging off they cost nothing but the status record.
    fn log_with(&mut self, level: LogLevel, category: &str, message: &dyn Fn() -> String) {
        self.log(level, category, &message());
    }
}

/// A log sink that drops everything (for tests and for in-process use of models).
pub struct NoLog;
impl Log for NoLog {
    fn log(&mut self, _level: LogLevel, _category: &str, _message: &str) {}
    fn log_with(&mut self, _level: LogLevel, _category: &str, _message: &dyn Fn() -> String) {}
}

/// What a model sees at instantiation.
pub struct InstantiateContext<'a> {
    pub instance_name: &'a str,
    /// The unpacked FMU's `resources/` directory, from `fmuResourceLocation`; `None` if the
    /// importer gave none.
    pub resource_dir: Option<&'a Path>,
}

/// A Co-Simulation model. Implemented by each FMU crate without any FFI.
///
/// Sequence, driven by the layer: `description()` (cached) → `instantiate` →
/// (importer sets parameters/inputs into `Values`) → `exit_initialization` →
/// `do_step`* → drop. `fmi2Reset` re-runs `instantiate` with fresh start values.
/// FMU state get/set is a clone of `(Self, Values, time)`; serialisation uses serde/postcard.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The full variable table. Called once and cached by the layer; the GUID is derived from it.
    fn description() -> ModelDescription;

    /// Create a model with start values already in `values`. Load resource files here; a
    /// missing or malformed file is a `ModelError::Error` naming the file.
    fn instantiate(
        ctx: &InstantiateContext,
        values: &mut Values,
        log: &mut dyn Log,
    ) -> Result<Self, ModelError>;

    /// Called by `fmi2ExitInitializationMode`: parameters and initial inputs are set. Validate
    /// parameters (name the variable and the expected range), compute initial outputs.
    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError>;

    /// Advance from `t` to `t + h` (layer has checked t and h). Inputs are in `values`; write
    /// outputs into `values`. Internal sub-steps at fixed `t0 + n*dt`.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError>;

    /// Check a model restored by `fmi2DeSerializeFMUstate` (bytes from a file, possibly
    /// someone else's) as strictly as `instantiate` and `exit_initialization` check theirs:
    /// sizes within the same bounds, parameters in range, tables valid. `values` is the
    /// restored value store. A model whose serialised state holds sizes, tables or
    /// configuration must override this; the default accepts.
    fn validate_restored(&mut self, _values: &Values) -> Result<(), ModelError> {
        Ok(())
    }

    /// Optional hook when outputs must be refreshed after inputs change in Initialization or
    /// after `fmi2SetReal` in StepComplete (for feedthrough outputs). Default: nothing.
    fn update_outputs(&mut self, _values: &mut Values, _t: f64) -> Result<(), ModelError> {
        Ok(())
    }
}
