//! A closure-built mock slave for tests (after libcosim's `mock_slave`).
//!
//! All state lives in [`MockValues`] (one store per value type, indexed by value reference), so
//! save/restore/serialize work for any closures. `on_update(values, t)` is called after every
//! `set_*` and after each step — use it for feedthrough outputs (`y = f(u)`); `on_step(values,
//! t, h)` advances the state and may fail (`Err(message)`) to test error paths.

use super::{check_len, LogMessage, Slave, SlaveError, StateHandle, StepOutcome};
use modeldesc::{Causality, ModelDescription, ScalarVariable, VarKind, Variability};
use serde::{Deserialize, Serialize};

/// Values of a mock slave, indexed by value reference within each type.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MockValues {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    pub strings: Vec<String>,
    /// Current time [s] (the last communication point reached).
    pub time: f64,
}

type StepFn = Box<dyn FnMut(&mut MockValues, f64, f64) -> Result<(), String> + Send>;
type UpdateFn = Box<dyn FnMut(&mut MockValues, f64) + Send>;

/// Builds a [`MockSlave`]: declare variables (value references are given in declaration order,
/// dense per type), then the closures.
pub struct MockBuilder {
    name: String,
    md: ModelDescription,
    values: MockValues,
    step: Option<StepFn>,
    update: Option<UpdateFn>,
    can_save: bool,
}

impl MockBuilder {
    fn push_real(
        mut self,
        name: &str,
        causality: Causality,
        start: f64,
        deps: Option<&[&str]>,
    ) -> Self {
        let vr = self.values.reals.len() as u32;
        self.values.reals.push(start);
        let variability = match causality {
            Causality::Parameter => Variability::Fixed,
            _ => Variability::Continuous,
        };
        self.md.variables.push(ScalarVariable {
            name: name.to_string(),
            value_reference: vr,
            description: None,
            causality,
            variability,
            initial: None,
            kind: VarKind::Real {
                unit: None,
                display_unit: None,
                start: Some(start),
                min: None,
                max: None,
                nominal: None,
            },
            dependencies: deps.map(|d| d.iter().map(|s| s.to_string()).collect()),
        });
        self
    }
    /// A Real input, value reference = number of Reals declared before it.
    pub fn real_input(self, name: &str, start: f64) -> Self {
        self.push_real(name, Causality::Input, start, None)
    }
    /// A Real output that depends directly on `depends_on` (`&[]` = no feedthrough).
    pub fn real_output(self, name: &str, start: f64, depends_on: &[&str]) -> Self {
        self.push_real(name, Causality::Output, start, Some(depends_on))
    }
    /// A Real parameter.
    pub fn real_parameter(self, name: &str, start: f64) -> Self {
        self.push_real(name, Causality::Parameter, start, None)
    }
    /// A Real local (internal state).
    pub fn real_local(self, name: &str, start: f64) -> Self {
        self.push_real(name, Causality::Local, start, None)
    }
    /// An Integer parameter.
    pub fn integer_parameter(mut self, name: &str, start: i32) -> Self {
        let vr = self.values.integers.len() as u32;
        self.values.integers.push(start);
        self.md.variables.push(ScalarVariable {
            name: name.to_string(),
            value_reference: vr,
            description: None,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            kind: VarKind::Integer {
                start: Some(start),
                min: None,
                max: None,
            },
            dependencies: None,
        });
        self
    }
    /// State advance `(values, t, h)`.
    pub fn on_step(
        mut self,
        f: impl FnMut(&mut MockValues, f64, f64) -> Result<(), String> + Send + 'static,
    ) -> Self {
        self.step = Some(Box::new(f));
        self
    }
    /// Output refresh `(values, t)` after sets and steps (feedthrough).
    pub fn on_update(mut self, f: impl FnMut(&mut MockValues, f64) + Send + 'static) -> Self {
        self.update = Some(Box::new(f));
        self
    }
    /// Declare that the mock cannot save its state (to test the error path).
    pub fn without_state(mut self) -> Self {
        self.can_save = false;
        self
    }
    pub fn build(self) -> MockSlave {
        MockSlave {
            name: self.name,
            md: self.md,
            values: self.values,
            step: self.step,
            update: self.update,
            saved: Vec::new(),
            can_save: self.can_save,
            log: Vec::new(),
        }
    }
}

/// A slave whose behaviour is given by closures. See the module documentation.
pub struct MockSlave {
    name: String,
    md: ModelDescription,
    values: MockValues,
    step: Option<StepFn>,
    update: Option<UpdateFn>,
    saved: Vec<Option<MockValues>>,
    can_save: bool,
    log: Vec<LogMessage>,
}

impl MockSlave {
    /// Start building a mock instance called `instance` (model identifier `mock`).
    pub fn builder(instance: &str) -> MockBuilder {
        let mut md = ModelDescription::new("mock", "mock", "closure-built mock slave");
        md.guid = "{mock}".into();
        MockBuilder {
            name: instance.to_string(),
            md,
            values: MockValues::default(),
            step: None,
            update: None,
            can_save: true,
        }
    }
    /// Read access to the values (for assertions).
    pub fn values(&self) -> &MockValues {
        &self.values
    }
    fn refresh(&mut self) {
        let t = self.values.time;
        if let Some(u) = self.update.as_mut() {
            u(&mut self.values, t);
        }
    }
    fn unknown(&self, call: &'static str, ty: &'static str, vr: u32) -> SlaveError {
        SlaveError::UnknownReference {
            instance: self.name.clone(),
            call,
            ty,
            vr,
        }
    }
    fn handle(&self, call: &'static str, h: StateHandle) -> Result<usize, SlaveError> {
        match self.saved.get(h.0) {
            Some(Some(_)) => Ok(h.0),
            _ => Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call,
                reason: format!("no saved state {}", h.0),
            }),
        }
    }
    fn no_state(&self, call: &'static str) -> SlaveError {
        SlaveError::Unsupported {
            instance: self.name.clone(),
            call,
            reason: "mock built without_state".into(),
        }
    }
}

macro_rules! mock_get_set {
    ($set:ident, $get:ident, $field:ident, $t:ty, $tyname:expr) => {
        fn $set(&mut self, vr: &[u32], values: &[$t]) -> Result<(), SlaveError> {
            check_len(&self.name, stringify!($set), vr.len(), values.len())?;
            for (r, v) in vr.iter().zip(values) {
                match self.values.$field.get_mut(*r as usize) {
                    Some(x) => *x = v.clone(),
                    None => return Err(self.unknown(stringify!($set), $tyname, *r)),
                }
            }
            if !vr.is_empty() {
                self.refresh();
            }
            Ok(())
        }
        fn $get(&mut self, vr: &[u32], values: &mut [$t]) -> Result<(), SlaveError> {
            check_len(&self.name, stringify!($get), vr.len(), values.len())?;
            for (r, v) in vr.iter().zip(values.iter_mut()) {
                match self.values.$field.get(*r as usize) {
                    Some(x) => *v = x.clone(),
                    None => return Err(self.unknown(stringify!($get), $tyname, *r)),
                }
            }
            Ok(())
        }
    };
}

impl Slave for MockSlave {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn model_description(&self) -> &ModelDescription {
        &self.md
    }
    fn setup(&mut self, start: f64, _stop: Option<f64>) -> Result<(), SlaveError> {
        self.values.time = start;
        Ok(())
    }
    fn enter_initialization(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), SlaveError> {
        self.refresh();
        Ok(())
    }
    mock_get_set!(set_real, get_real, reals, f64, "Real");
    mock_get_set!(set_integer, get_integer, integers, i32, "Integer");
    mock_get_set!(set_boolean, get_boolean, booleans, bool, "Boolean");
    mock_get_set!(set_string, get_string, strings, String, "String");

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, SlaveError> {
        if let Some(s) = self.step.as_mut() {
            if let Err(m) = s(&mut self.values, t, h) {
                self.log.push(LogMessage {
                    status: 3,
                    category: "logStatusError".into(),
                    message: m.clone(),
                });
                return Err(SlaveError::Failed {
                    instance: self.name.clone(),
                    call: "do_step",
                    status: "Error".into(),
                    messages: vec![m],
                });
            }
        }
        self.values.time = t + h;
        self.refresh();
        Ok(StepOutcome::Complete)
    }
    fn save_state(&mut self) -> Result<StateHandle, SlaveError> {
        if !self.can_save {
            return Err(self.no_state("save_state"));
        }
        self.saved.push(Some(self.values.clone()));
        Ok(StateHandle(self.saved.len() - 1))
    }
    fn update_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        let i = self.handle("update_state", h)?;
        if let Some(Some(s)) = self.saved.get_mut(i) {
            s.clone_from(&self.values);
        }
        Ok(())
    }
    fn restore_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        let i = self.handle("restore_state", h)?;
        if let Some(Some(s)) = self.saved.get(i) {
            self.values.clone_from(s);
        }
        Ok(())
    }
    fn release_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        let i = self.handle("release_state", h)?;
        if let Some(s) = self.saved.get_mut(i) {
            *s = None;
        }
        Ok(())
    }
    fn serialize_state(&mut self, h: StateHandle) -> Result<Vec<u8>, SlaveError> {
        let i = self.handle("serialize_state", h)?;
        match self.saved.get(i) {
            Some(Some(s)) => postcard::to_allocvec(s).map_err(|e| SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "serialize_state",
                reason: e.to_string(),
            }),
            _ => Err(self.no_state("serialize_state")),
        }
    }
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle, SlaveError> {
        if !self.can_save {
            return Err(self.no_state("deserialize_state"));
        }
        let v: MockValues = postcard::from_bytes(bytes).map_err(|e| SlaveError::InvalidState {
            instance: self.name.clone(),
            call: "deserialize_state",
            reason: e.to_string(),
        })?;
        if v.reals.len() != self.values.reals.len()
            || v.integers.len() != self.values.integers.len()
        {
            return Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "deserialize_state",
                reason: "state of a different model".into(),
            });
        }
        self.saved.push(Some(v));
        Ok(StateHandle(self.saved.len() - 1))
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn take_log(&mut self) -> Vec<LogMessage> {
        std::mem::take(&mut self.log)
    }
}
