//! A component's parameters applied to its crate's variable table exactly as the FMU would
//! receive them (through the crate's own [`Model`] impl: instantiate, then exit
//! initialization), so the reference and the co-simulation share every parameter.

use crate::{setup_err, MonolithicError};
use fmi2_export::{InstantiateContext, Model, NoLog, Values};
use modeldesc::VarKind;
use orchestrator::system::Value;
use std::path::Path;

/// Apply `params` to `M`'s variable table, instantiate and initialize it; the model and its
/// values. Errors name the instance and the variable.
pub fn configured<M: Model>(
    instance: &str,
    params: &[(String, Value)],
    resource_dir: Option<&Path>,
) -> Result<(M, Values), MonolithicError> {
    let md = M::description();
    let mut v = Values::from_description(&md);
    for (name, val) in params {
        let sv = md
            .variable(name)
            .ok_or_else(|| setup_err(format!("{instance}: no variable {name:?}")))?;
        let vr = sv.value_reference;
        match (&sv.kind, val) {
            (VarKind::Real { .. }, Value::Real(x)) => v.set_real(vr, *x),
            (VarKind::Real { .. }, Value::Integer(x)) => v.set_real(vr, *x as f64),
            (VarKind::Integer { .. }, Value::Integer(x)) => v.set_integer(vr, *x),
            (VarKind::Boolean { .. }, Value::Boolean(x)) => v.set_boolean(vr, *x),
            (VarKind::String { .. }, Value::String(x)) => v.set_string(vr, x),
            _ => {
                return Err(setup_err(format!(
                    "{instance}.{name}: value {val:?} does not fit the variable type"
                )))
            }
        }
    }
    let ctx = InstantiateContext {
        instance_name: instance,
        resource_dir,
    };
    let mut m = M::instantiate(&ctx, &mut v, &mut NoLog)
        .map_err(|e| setup_err(format!("{instance}: {e}")))?;
    m.exit_initialization(&mut v, 0.0, &mut NoLog)
        .map_err(|e| setup_err(format!("{instance}: {e}")))?;
    Ok((m, v))
}
