//! Connections resolved to instance indices and value references, and the variable lookups
//! used to resolve them.

use modeldesc::{Causality, VarType};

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
