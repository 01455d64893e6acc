//! A small builder FMU crates use to declare their variable table.
//!
//! ```
//! use modeldesc::{Builder, Causality, Variability};
//! let mut b = Builder::new("wreck_dynamics", "Wreck heave/pitch dynamics");
//! b.log_category("logPhysics", "Physics warnings");
//! b.real(0, "mass", Causality::Parameter, Variability::Fixed)
//!     .unit("kg").start(4.66e6).min(1.0).describe("Wreck mass");
//! b.real(1, "heave", Causality::Output, Variability::Continuous)
//!     .unit("m").depends_on(&[]).describe("Wreck heave about static equilibrium");
//! let md = b.finish();
//! assert_eq!(md.variables.len(), 2);
//! assert!(md.log_categories.iter().any(|c| c.name == "logStatusError"));
//! ```

use crate::types::*;

/// Log categories every FMU of this project declares.
pub const STANDARD_LOG_CATEGORIES: [(&str, &str); 6] = [
    (
        "logEvents",
        "Initialization, steps, resets and other life-cycle events",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logAll", "Everything"),
];

/// Accumulates a [`ModelDescription`].
pub struct Builder {
    md: ModelDescription,
}

/// Chained setters for the variable just added.
pub struct VarMut<'a> {
    v: &'a mut ScalarVariable,
}

impl Builder {
    /// A new table with the standard FMI log categories (`logEvents`, `logStatusWarning`,
    /// `logStatusDiscard`, `logStatusError`, `logStatusFatal`, `logAll`) already declared.
    pub fn new(model_identifier: &str, description: &str) -> Self {
        let mut md = ModelDescription::new(model_identifier, model_identifier, description);
        for (n, d) in STANDARD_LOG_CATEGORIES {
            md.log_categories.push(LogCategory {
                name: n.to_string(),
                description: Some(d.to_string()),
            });
        }
        Builder { md }
    }
    pub fn model_name(&mut self, name: &str) -> &mut Self {
        self.md.model_name = name.into();
        self
    }
    pub fn log_category(&mut self, name: &str, description: &str) -> &mut Self {
        self.md.log_categories.push(LogCategory {
            name: name.into(),
            description: Some(description.into()),
        });
        self
    }
    pub fn default_experiment(&mut self, start: f64, stop: f64, step: f64) -> &mut Self {
        self.md.default_experiment = Some(DefaultExperiment {
            start_time: Some(start),
            stop_time: Some(stop),
            tolerance: None,
            step_size: Some(step),
        });
        self
    }
    fn push(
        &mut self,
        vr: u32,
        name: &str,
        causality: Causality,
        variability: Variability,
        kind: VarKind,
    ) -> VarMut<'_> {
        let initial = default_initial(causality, variability);
        let dependencies = None;
        self.md.variables.push(ScalarVariable {
            name: name.into(),
            value_reference: vr,
            description: None,
            causality,
            variability,
            initial,
            kind,
            dependencies,
        });
        let v = self.md.variables.last_mut().expect("just pushed");
        VarMut { v }
    }
    /// Declare a Real variable.
    pub fn real(
        &mut self,
        vr: u32,
        name: &str,
        causality: Causality,
        variability: Variability,
    ) -> VarMut<'_> {
        let kind = VarKind::Real {
            unit: None,
            display_unit: None,
            start: None,
            min: None,
            max: None,
            nominal: None,
        };
        self.push(vr, name, causality, variability, kind)
    }
    /// Declare an Integer variable.
    pub fn integer(
        &mut self,
        vr: u32,
        name: &str,
        causality: Causality,
        variability: Variability,
    ) -> VarMut<'_> {
        self.push(
            vr,
            name,
            causality,
            variability,
            VarKind::Integer {
                start: None,
                min: None,
                max: None,
            },
        )
    }
    /// Declare a Boolean variable.
    pub fn boolean(
        &mut self,
        vr: u32,
        name: &str,
        causality: Causality,
        variability: Variability,
    ) -> VarMut<'_> {
        self.push(
            vr,
            name,
            causality,
            variability,
            VarKind::Boolean { start: None },
        )
    }
    /// Declare a String variable.
    pub fn string(
        &mut self,
        vr: u32,
        name: &str,
        causality: Causality,
        variability: Variability,
    ) -> VarMut<'_> {
        self.push(
            vr,
            name,
            causality,
            variability,
            VarKind::String { start: None },
        )
    }
    pub fn finish(self) -> ModelDescription {
        self.md
    }
}

/// The `initial` attribute FMI 2.0 (table in sect. 2.2.7) allows/defaults for a combination;
/// we always write it explicitly where it is allowed.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    match (causality, variability) {
        (C::Parameter, _) => Some(Initial::Exact),
        (C::CalculatedParameter, _) => Some(Initial::Calculated),
        (C::Input, _) => None,
        (C::Independent, _) => None,
        (_, Variability::Constant) => Some(Initial::Exact),
        (C::Output, _) => Some(Initial::Calculated),
        (C::Local, _) => Some(Initial::Calculated),
    }
}

impl<'a> VarMut<'a> {
    pub fn describe(self, d: &str) -> Self {
        self.v.description = Some(d.into());
        self
    }
    /// SI unit (see [`crate::units`]). Real only.
    pub fn unit(self, u: &str) -> Self {
        if let VarKind::Real { unit, .. } = &mut self.v.kind {
            *unit = Some(u.into());
        }
        self
    }
    pub fn display_unit(self, u: &str) -> Self {
        if let VarKind::Real { display_unit, .. } = &mut self.v.kind {
            *display_unit = Some(u.into());
        }
        self
    }
    /// Start value. For Real variables with `initial = calculated` a start value is not allowed by
    /// FMI 2.0; setting one on an output switches it to `initial = exact`.
    pub fn start(self, s: f64) -> Self {
        match &mut self.v.kind {
            VarKind::Real { start, .. } => *start = Some(s),
            VarKind::Integer { start, .. } => *start = Some(s as i32),
            VarKind::Boolean { start } => *start = Some(s != 0.0),
            VarKind::String { .. } => {}
        }
        if self.v.initial == Some(Initial::Calculated) {
            self.v.initial = Some(Initial::Exact);
        }
        self
    }
    pub fn start_bool(self, s: bool) -> Self {
        if let VarKind::Boolean { start } = &mut self.v.kind {
            *start = Some(s);
        }
        if self.v.initial == Some(Initial::Calculated) {
            self.v.initial = Some(Initial::Exact);
        }
        self
    }
    pub fn start_int(self, s: i32) -> Self {
        if let VarKind::Integer { start, .. } = &mut self.v.kind {
            *start = Some(s);
        }
        if self.v.initial == Some(Initial::Calculated) {
            self.v.initial = Some(Initial::Exact);
        }
        self
    }
    pub fn start_str(self, s: &str) -> Self {
        if let VarKind::String { start } = &mut self.v.kind {
            *start = Some(s.into());
        }
        if self.v.initial == Some(Initial::Calculated) {
            self.v.initial = Some(Initial::Exact);
        }
        self
    }
    pub fn min(self, m: f64) -> Self {
        match &mut self.v.kind {
            VarKind::Real { min, .. } => *min = Some(m),
            VarKind::Integer { min, .. } => *min = Some(m as i32),
            _ => {}
        }
        self
    }
    pub fn max(self, m: f64) -> Self {
        match &mut self.v.kind {
            VarKind::Real { max, .. } => *max = Some(m),
            VarKind::Integer { max, .. } => *max = Some(m as i32),
            _ => {}
        }
        self
    }
    pub fn nominal(self, n: f64) -> Self {
        if let VarKind::Real { nominal, .. } = &mut self.v.kind {
            *nominal = Some(n);
        }
        self
    }
    /// Direct (feedthrough) dependencies of an output on inputs, by variable name.
    /// `&[]` = the output depends on no input within a step (state-based output).
    pub fn depends_on(self, names: &[&str]) -> Self {
        self.v.dependencies = Some(names.iter().map(|s| s.to_string()).collect());
        self
    }
}
