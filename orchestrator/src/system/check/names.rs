//! How the checks name types, causalities, variabilities, values and units in messages, and
//! when two units agree.

use modeldesc::{Causality, VarType, Variability};

use super::super::Value;

/// The FMI name of a type.
pub(super) fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The FMI name of a causality.
pub(super) fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The FMI name of a variability.
pub(super) fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The type of a value given.
pub(super) fn value_type(v: &Value) -> VarType {
    match v {
        Value::Real(_) => VarType::Real,
        Value::Integer(_) => VarType::Integer,
        Value::Boolean(_) => VarType::Boolean,
        Value::String(_) => VarType::String,
    }
}

/// A value given, as messages show it.
pub(super) fn value_text(v: &Value) -> String {
    match v {
        Value::Real(x) => x.to_string(),
        Value::Integer(x) => x.to_string(),
        Value::Boolean(x) => x.to_string(),
        Value::String(x) => format!("{x:?}"),
    }
}

/// A declared unit, `"1"` for none.
pub(super) fn unit_str(u: Option<&str>) -> &str {
    match u {
        None | Some("") => "1",
        Some(u) => u,
    }
}

/// Do two declared units (`None` = dimensionless) denote the same SI unit?
pub fn units_agree(a: Option<&str>, b: Option<&str>) -> bool {
    let (a, b) = (unit_str(a), unit_str(b));
    if a == b {
        return true;
    }
    match (modeldesc::unit_def(a), modeldesc::unit_def(b)) {
        (Some(x), Some(y)) => {
            x.base.same_dimension(&y.base)
                && x.base.factor == y.base.factor
                && x.base.offset == y.base.offset
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::units_agree;

    #[test]
    fn unit_agreement() {
        assert!(units_agree(Some("m"), Some("m")));
        assert!(units_agree(None, Some("1")));
        assert!(units_agree(Some("Hz"), Some("1/s")));
        assert!(!units_agree(Some("m"), Some("rad")));
        assert!(!units_agree(Some("m"), Some("deg")));
        assert!(!units_agree(Some("m"), None));
        assert!(!units_agree(Some("furlong"), Some("m")));
        assert!(units_agree(Some("furlong"), Some("furlong")));
    }
}
