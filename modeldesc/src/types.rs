//! Types of an FMI 2.0 Co-Simulation model description (FMI 2.0.x standard, section 2.2).

use serde::{Deserialize, Serialize};

/// `causality` attribute of a ScalarVariable (FMI 2.0 sect. 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` attribute of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` attribute of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The type-specific part of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VarKind {
    Real {
        /// SI unit name as in [`crate::units`] (e.g. "m", "rad", "Pa"); `None` for dimensionless
        /// values without a declared unit.
        unit: Option<String>,
        /// Display unit (e.g. "deg", "MPa", "L"); must be one the unit declares.
        display_unit: Option<String>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<String>,
    },
}

/// Which of the four FMI value types a variable has (value references are unique per type).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarKind {
    pub fn var_type(&self) -> VarType {
        match self {
            VarKind::Real { .. } => VarType::Real,
            VarKind::Integer { .. } => VarType::Integer,
            VarKind::Boolean { .. } => VarType::Boolean,
            VarKind::String { .. } => VarType::String,
        }
    }
    /// The declared unit of a Real, `None` otherwise.
    pub fn unit(&self) -> Option<&str> {
        match self {
            VarKind::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub kind: VarKind,
    /// For outputs (and calculated parameters used as initial unknowns): the names of the
    /// variables this one depends on *directly* (feedthrough). `None` means "depends on all
    /// inputs" in FMI terms (attribute omitted); `Some(vec![])` means no direct dependency.
    pub dependencies: Option<Vec<String>>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// `<LogCategories><Category .../>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogCategory {
    pub name: String,
    pub description: Option<String>,
}

/// Capability flags of `<CoSimulation>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoSimulationCaps {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

impl CoSimulationCaps {
    /// The capabilities every FMU of this project declares.
    pub fn project_default(model_identifier: &str) -> Self {
        CoSimulationCaps {
            model_identifier: model_identifier.to_string(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }
    }
}

/// A whole FMI 2.0 Co-Simulation model description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    /// Filled by [`crate::guid_of`] for our own FMUs; whatever the file says for parsed ones.
    pub guid: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub variable_naming_convention: Option<String>,
    pub co_simulation: CoSimulationCaps,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<ScalarVariable>,
}

impl ModelDescription {
    /// A new description with the project's default capabilities and no variables.
    pub fn new(model_identifier: &str, model_name: &str, description: &str) -> Self {
        ModelDescription {
            fmi_version: "2.0".into(),
            model_name: model_name.into(),
            guid: String::new(),
            description: Some(description.into()),
            author: None,
            version: Some(env!("CARGO_PKG_VERSION").into()),
            generation_tool: Some("sahc-cosim (Rust)".into()),
            generation_date_and_time: None,
            variable_naming_convention: Some("structured".into()),
            co_simulation: CoSimulationCaps::project_default(model_identifier),
            log_categories: Vec::new(),
            default_experiment: None,
            variables: Vec::new(),
        }
    }

    pub fn model_identifier(&self) -> &str {
        &self.co_simulation.model_identifier
    }

    /// Look a variable up by name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Look a variable up by type and value reference.
    pub fn variable_by_vr(&self, ty: VarType, vr: u32) -> Option<&ScalarVariable> {
        self.variables
            .iter()
            .find(|v| v.kind.var_type() == ty && v.value_reference == vr)
    }

    /// Outputs, in declaration order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// Does output `output` depend directly (feedthrough) on input `input`?
    /// An output without a `dependencies` attribute depends on every input (FMI 2.0 default).
    pub fn output_depends_on(&self, output: &str, input: &str) -> bool {
        match self.variable(output).and_then(|v| v.dependencies.as_ref()) {
            None => true,
            Some(deps) => deps.iter().any(|d| d == input),
        }
    }
}
