//! System structure: which FMUs, how many instances, their connections and parameter values —
//! read from SSP 1.0 (`.ssd`, `.ssv`, `.ssp`) or OSP `OspSystemStructure.xml`, and checked on load
//! against each FMU's model description (names, types, causality/variability, units).

use std::path::PathBuf;

/// A value given to a variable of an instance (start value / parameter).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One simulator instance (SSP `<Component>`, OSP `<Simulator>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name, unique in the system.
    pub name: String,
    /// Path of the `.fmu` (absolute after loading; archives are unpacked to a temp dir).
    pub fmu: PathBuf,
    /// Step decimation: this instance steps every `decimation` base steps (multi-rate).
    pub decimation: u32,
    /// Start values / parameters, by variable name, in the order they were given.
    pub parameters: Vec<(String, Value)>,
}

/// One end of a connection.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Endpoint {
    pub instance: String,
    pub variable: String,
}

/// Output → input.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: Endpoint,
    pub to: Endpoint,
    /// Optional linear transformation (SSP `<ssc:LinearTransformation factor offset>`).
    pub factor: f64,
    pub offset: f64,
}

/// The whole system, as read from a file, before FMUs are instantiated.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    /// File the structure came from (for messages).
    pub source: PathBuf,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// Base communication step [s] (SSP DefaultExperiment annotation / OSP `BaseStepSize`).
    pub base_step: Option<f64>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// Algorithm name if the file states one ("jacobi", "gauss-seidel").
    pub algorithm: Option<String>,
}
