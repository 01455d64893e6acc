//! Checking a system structure against its FMUs' model descriptions, before anything is
//! instantiated. Every problem is collected (not just the first) and named with file, line,
//! instance, variable, what was expected and what was found.
//!
//! Rules:
//! - instance names are unique; every connection and value names a known instance;
//! - a connection's start is an `output`, or a `parameter`/`calculatedParameter` (its value is
//!   fixed after initialisation, so the master may pass it on like an output); its end is an
//!   `input` of `continuous` or `discrete` variability (FMI 2.0 allows no other for inputs;
//!   a continuous output into a discrete input is accepted: in co-simulation every input is
//!   sampled at communication points);
//! - both ends have the same FMI type; a `LinearTransformation` other than identity only on
//!   Reals;
//! - Real ends have the same unit: the same name, or both names known to
//!   [`modeldesc::unit_def`] with the same base-unit exponents and factor/offset (`Hz` = `1/s`).
//!   No unit counts as `"1"`. A unit the table does not know only matches itself. Units are
//!   compared even with a `LinearTransformation` (the project keeps SI at every boundary);
//! - an input is the end of at most one connection;
//! - a value is given only to a `parameter` (not `constant`) or an `input`, with the
//!   variable's type (no Integer for a Real), and in its unit when the `.ssv` states one;
//! - SSD connectors name variables of the FMU, with a `kind` equal to the causality and the
//!   same type and unit; a component that declares connectors is connected only through them;
//! - decimations are ≥ 1, the base step (if given) is positive and finite.

use std::collections::BTreeMap;

use modeldesc::{Causality, ModelDescription, ScalarVariable, VarType, Variability};

use super::error::{Problem, ProblemKind, SystemError};
use super::{Detail, Endpoint, SystemStructure, Value};

/// Check `sys` against the model description of each instance (`(instance name, description)`).
/// Lines come from reading `sys.source` again (see [`check_with`] to pass a [`Detail`]).
pub fn check(sys: &SystemStructure, mds: &[(String, ModelDescription)]) -> Result<(), SystemError> {
    let detail = super::ssp::detail_of(&sys.source);
    check_with(sys, detail.as_ref(), mds)
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn value_type(v: &Value) -> VarType {
    match v {
        Value::Real(_) => VarType::Real,
        Value::Integer(_) => VarType::Integer,
        Value::Boolean(_) => VarType::Boolean,
        Value::String(_) => VarType::String,
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Real(x) => x.to_string(),
        Value::Integer(x) => x.to_string(),
        Value::Boolean(x) => x.to_string(),
        Value::String(x) => format!("{x:?}"),
    }
}

fn unit_str(u: Option<&str>) -> &str {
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

struct Ctx {
    file: String,
    problems: Vec<Problem>,
}

impl Ctx {
    fn push(&mut self, kind: ProblemKind, line: Option<(&str, usize)>, message: String) {
        let (file, line) = match line {
            Some((f, l)) => (f.to_string(), Some(l)),
            None => (self.file.clone(), None),
        };
        self.problems.push(Problem {
            kind,
            file,
            line,
            message,
        });
    }
}

fn fmt_ep(e: &Endpoint) -> String {
    format!("{}.{}", e.instance, e.variable)
}

/// [`check`] with the [`Detail`] given (lines, SSD connectors), or none.
pub fn check_with(
    sys: &SystemStructure,
    detail: Option<&Detail>,
    mds: &[(String, ModelDescription)],
) -> Result<(), SystemError> {
    let file = detail
        .map(|d| d.file.clone())
        .unwrap_or_else(|| sys.source.display().to_string());
    let mut cx = Ctx {
        file: file.clone(),
        problems: Vec::new(),
    };
    let comp_line = |name: &str| {
        detail
            .and_then(|d| d.component(name))
            .map(|l| (l.file.clone(), l.line))
    };

    // Instances.
    let mut by_name: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, c) in sys.components.iter().enumerate() {
        let l = comp_line(&c.name);
        if by_name.insert(c.name.as_str(), i).is_some() {
            // The k-th declaration of this name is the k-th entry of that name in the Detail.
            let k = sys.components[..i]
                .iter()
                .filter(|o| o.name == c.name)
                .count();
            let dl = detail
                .and_then(|d| d.components.iter().filter(|(n, _)| n == &c.name).nth(k))
                .map(|(_, l)| (l.file.clone(), l.line))
                .or(l.clone());
            cx.push(
                ProblemKind::DuplicateInstance,
                dl.as_ref().map(|(f, n)| (f.as_str(), *n)),
                format!(
                    "instance {}: declared more than once (component #{} repeats the name)",
                    c.name,
                    i + 1
                ),
            );
        }
        if c.decimation == 0 {
            cx.push(
                ProblemKind::BadStep,
                l.as_ref().map(|(f, n)| (f.as_str(), *n)),
                format!(
                    "instance {}: decimation 0, expected an integer >= 1",
                    c.name
                ),
            );
        }
    }
    if let Some(h) = sys.base_step {
        if !(h.is_finite() && h > 0.0) {
            cx.push(
                ProblemKind::BadStep,
                None,
                format!("base step {h} s: expected a positive finite step"),
            );
        }
    }
    let md_of: BTreeMap<&str, &ModelDescription> =
        mds.iter().map(|(n, m)| (n.as_str(), m)).collect();
    for c in &sys.components {
        if !md_of.contains_key(c.name.as_str()) {
            let l = comp_line(&c.name);
            cx.push(
                ProblemKind::MissingModelDescription,
                l.as_ref().map(|(f, n)| (f.as_str(), *n)),
                format!(
                    "instance {}: no model description given for {}",
                    c.name,
                    c.fmu.display()
                ),
            );
        }
    }

    // Values given.
    for c in &sys.components {
        let Some(md) = md_of.get(c.name.as_str()) else {
            continue;
        };
        for (var, value) in &c.parameters {
            let l = detail
                .and_then(|d| d.parameter(&c.name, var))
                .map(|l| (l.file.clone(), l.line));
            let l = l.as_ref().map(|(f, n)| (f.as_str(), *n));
            let Some(v) = md.variable(var) else {
                cx.push(
                    ProblemKind::UnknownVariable,
                    l,
                    format!(
                        "value for {}.{var}: {} has no variable {var}",
                        c.name,
                        md.model_identifier()
                    ),
                );
                continue;
            };
            let settable = matches!(v.causality, Causality::Input)
                || (v.causality == Causality::Parameter && v.variability != Variability::Constant);
            if !settable {
                cx.push(
                    ProblemKind::NotSettable,
                    l,
                    format!(
                        "value for {}.{var}: expected a parameter or an input, found {} {}",
                        c.name,
                        variability_name(v.variability),
                        causality_name(v.causality)
                    ),
                );
            }
            let (want, got) = (v.kind.var_type(), value_type(value));
            if want != got {
                cx.push(
                    ProblemKind::ValueTypeMismatch,
                    l,
                    format!(
                        "value for {}.{var}: expected a {} value, found {} {}",
                        c.name,
                        type_name(want),
                        type_name(got),
                        value_text(value)
                    ),
                );
            }
        }
    }

    // Units given with parameter values (`<ssv:Real value unit>`).
    if let Some(d) = detail {
        for (inst, var, unit, l) in &d.parameter_units {
            let Some(v) = md_of.get(inst.as_str()).and_then(|md| md.variable(var)) else {
                continue;
            };
            if v.kind.var_type() == VarType::Real && !units_agree(Some(unit), v.kind.unit()) {
                cx.push(
                    ProblemKind::UnitMismatch,
                    Some((l.file.as_str(), l.line)),
                    format!(
                        "value for {inst}.{var}: unit {} expected, found {unit}",
                        unit_str(v.kind.unit())
                    ),
                );
            }
        }
    }

    // SSD connectors against the model descriptions.
    if let Some(d) = detail {
        for k in &d.connectors {
            let Some(md) = md_of.get(k.instance.as_str()) else {
                continue;
            };
            let l = Some((k.loc.file.as_str(), k.loc.line));
            let Some(v) = md.variable(&k.name) else {
                cx.push(
                    ProblemKind::UnknownVariable,
                    l,
                    format!(
                        "connector {}.{}: {} has no variable {}",
                        k.instance,
                        k.name,
                        md.model_identifier(),
                        k.name
                    ),
                );
                continue;
            };
            if k.kind != causality_name(v.causality) {
                cx.push(
                    ProblemKind::CausalityMismatch,
                    l,
                    format!(
                        "connector {}.{}: kind {} declared, the FMU's variable is {}",
                        k.instance,
                        k.name,
                        k.kind,
                        causality_name(v.causality)
                    ),
                );
            }
            if let Some(t) = k.ty {
                if t != v.kind.var_type() {
                    cx.push(
                        ProblemKind::TypeMismatch,
                        l,
                        format!(
                            "connector {}.{}: type {} declared, the FMU's variable is {}",
                            k.instance,
                            k.name,
                            type_name(t),
                            type_name(v.kind.var_type())
                        ),
                    );
                } else if t == VarType::Real && !units_agree(k.unit.as_deref(), v.kind.unit()) {
                    cx.push(
                        ProblemKind::UnitMismatch,
                        l,
                        format!(
                            "connector {}.{}: unit {} declared, the FMU's variable has unit {}",
                            k.instance,
                            k.name,
                            unit_str(k.unit.as_deref()),
                            unit_str(v.kind.unit())
                        ),
                    );
                }
            }
        }
    }

    // Connections.
    let mut first_into: BTreeMap<(&str, &str), Option<(String, usize)>> = BTreeMap::new();
    for c in &sys.connections {
        let lo = detail
            .and_then(|d| d.connection(&c.from, &c.to))
            .map(|l| (l.file.clone(), l.line));
        let l = lo.as_ref().map(|(f, n)| (f.as_str(), *n));
        let what = format!("connection {} -> {}", fmt_ep(&c.from), fmt_ep(&c.to));
        let mut ends: [Option<&ScalarVariable>; 2] = [None, None];
        for (i, e) in [&c.from, &c.to].into_iter().enumerate() {
            if !by_name.contains_key(e.instance.as_str()) {
                cx.push(
                    ProblemKind::UnknownInstance,
                    l,
                    format!("{what}: no instance {} in the system", e.instance),
                );
                continue;
            }
            if let Some(d) = detail {
                if d.declares_connectors.contains(&e.instance)
                    && !d
                        .connectors
                        .iter()
                        .any(|k| k.instance == e.instance && k.name == e.variable)
                {
                    cx.push(
                        ProblemKind::UnknownVariable,
                        l,
                        format!(
                            "{what}: {} is not among the <ssd:Connectors> of component {}",
                            fmt_ep(e),
                            e.instance
                        ),
                    );
                }
            }
            let Some(md) = md_of.get(e.instance.as_str()) else {
                continue;
            };
            match md.variable(&e.variable) {
                Some(v) => ends[i] = Some(v),
                None => cx.push(
                    ProblemKind::UnknownVariable,
                    l,
                    format!(
                        "{what}: {} ({}) has no variable {}",
                        e.instance,
                        md.model_identifier(),
                        e.variable
                    ),
                ),
            }
        }
        // An input connected twice (counted even if the variable could not be looked up).
        if by_name.contains_key(c.to.instance.as_str()) {
            match first_into.get(&(c.to.instance.as_str(), c.to.variable.as_str())) {
                Some(first) => {
                    let at = match first {
                        Some((f, n)) if f == &file => format!(" (line {n})"),
                        Some((f, n)) => format!(" ({f}:{n})"),
                        None => String::new(),
                    };
                    cx.push(
                        ProblemKind::InputConnectedTwice,
                        l,
                        format!("{what}: input {} is already connected{at}: expected at most one connection into an input", fmt_ep(&c.to)),
                    );
                }
                None => {
                    first_into.insert((c.to.instance.as_str(), c.to.variable.as_str()), lo.clone());
                }
            }
        }
        let [Some(f), Some(t)] = ends else { continue };
        if !matches!(
            f.causality,
            Causality::Output | Causality::Parameter | Causality::CalculatedParameter
        ) {
            let hint = if f.causality == Causality::Input && t.causality == Causality::Output {
                " (listed the other way round?)"
            } else {
                ""
            };
            cx.push(
                ProblemKind::CausalityMismatch,
                l,
                format!(
                    "{what}: {} is {}, expected an output (or parameter) at the start{hint}",
                    fmt_ep(&c.from),
                    causality_name(f.causality)
                ),
            );
        }
        if t.causality != Causality::Input {
            cx.push(
                ProblemKind::CausalityMismatch,
                l,
                format!(
                    "{what}: {} is {}, expected an input at the end",
                    fmt_ep(&c.to),
                    causality_name(t.causality)
                ),
            );
        } else if !matches!(
            t.variability,
            Variability::Continuous | Variability::Discrete
        ) {
            cx.push(
                ProblemKind::VariabilityMismatch,
                l,
                format!(
                    "{what}: input {} is {}, expected continuous or discrete",
                    fmt_ep(&c.to),
                    variability_name(t.variability)
                ),
            );
        }
        let (tf, tt) = (f.kind.var_type(), t.kind.var_type());
        if tf != tt {
            cx.push(
                ProblemKind::TypeMismatch,
                l,
                format!(
                    "{what}: type {} expected by {}, found {} ({})",
                    type_name(tt),
                    fmt_ep(&c.to),
                    type_name(tf),
                    fmt_ep(&c.from)
                ),
            );
            continue;
        }
        if tf != VarType::Real && (c.factor != 1.0 || c.offset != 0.0) {
            cx.push(
                ProblemKind::TypeMismatch,
                l,
                format!(
                    "{what}: a linear transformation needs Real ends, found {}",
                    type_name(tf)
                ),
            );
        }
        if tf == VarType::Real && !units_agree(f.kind.unit(), t.kind.unit()) {
            cx.push(
                ProblemKind::UnitMismatch,
                l,
                format!(
                    "{what}: unit {} expected by {}, found {} ({})",
                    unit_str(t.kind.unit()),
                    fmt_ep(&c.to),
                    unit_str(f.kind.unit()),
                    fmt_ep(&c.from)
                ),
            );
        }
    }

    if cx.problems.is_empty() {
        Ok(())
    } else {
        Err(SystemError::Invalid {
            file,
            problems: cx.problems,
        })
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
