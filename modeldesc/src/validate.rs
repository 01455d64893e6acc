//! Consistency checks of a [`ModelDescription`] against FMI 2.0 (sect. 2.2.7 causality /
//! variability / initial tables, sect. 2.2.8 ModelStructure) and this project's conventions
//! (SI units from [`crate::units`], value references dense from 0 per type).
//!
//! FMU crates' conformance tests call [`validate`] on `Model::description()` and require an
//! empty list.

use crate::types::*;
use crate::units::unit_def;
use std::collections::{BTreeMap, BTreeSet};

/// Every problem found, one message each, naming the variable and saying what was expected and
/// what was found. Empty = valid.
pub fn validate(md: &ModelDescription) -> Vec<String> {
    let mut p = Vec::new();
    let mid = md.model_identifier();
    if mid.is_empty()
        || !mid.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || mid.starts_with(|c: char| c.is_ascii_digit())
    {
        p.push(format!(
            "modelIdentifier '{mid}': expected a C identifier ([A-Za-z_][A-Za-z0-9_]*)"
        ));
    }
    if md.fmi_version != "2.0" {
        p.push(format!(
            "fmiVersion: expected \"2.0\", found \"{}\"",
            md.fmi_version
        ));
    }
    for (what, s) in [
        ("modelName", Some(md.model_name.as_str())),
        ("description", md.description.as_deref()),
        ("author", md.author.as_deref()),
        ("version", md.version.as_deref()),
        ("generationTool", md.generation_tool.as_deref()),
    ] {
        if let Some(s) = s {
            if has_bad_control(s) {
                p.push(format!(
                    "{what}: contains a control character not allowed in XML"
                ));
            }
        }
    }
    if let Some(de) = &md.default_experiment {
        if let (Some(a), Some(b)) = (de.start_time, de.stop_time) {
            if !(a < b) {
                p.push(format!(
                    "DefaultExperiment: startTime {a} must be < stopTime {b}"
                ));
            }
        }
        if let Some(h) = de.step_size {
            if !(h > 0.0 && h.is_finite()) {
                p.push(format!(
                    "DefaultExperiment: stepSize must be finite and > 0, found {h}"
                ));
            }
        }
    }
    let mut cats = BTreeSet::new();
    for c in &md.log_categories {
        if !cats.insert(c.name.as_str()) {
            p.push(format!("log category '{}' declared twice", c.name));
        }
    }

    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    let mut vrs: BTreeMap<(VarType, u32), &str> = BTreeMap::new();
    for v in &md.variables {
        let n = v.name.as_str();
        *names.entry(n).or_default() += 1;
        if let Some(other) = vrs.insert((v.kind.var_type(), v.value_reference), n) {
            p.push(format!(
                "variable '{n}': {:?} value reference {} already used by '{other}'",
                v.kind.var_type(),
                v.value_reference
            ));
        }
        check_variable(v, &mut p);
    }
    for (n, c) in &names {
        if *c > 1 {
            p.push(format!(
                "variable name '{n}' declared {c} times; names must be unique"
            ));
        }
    }
    // Project convention: value references dense from 0 per type (the value store is indexed by them).
    for ty in [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ] {
        let used: BTreeSet<u32> = vrs
            .keys()
            .filter(|(t, _)| *t == ty)
            .map(|(_, r)| *r)
            .collect();
        let n = used.len() as u32;
        if let Some(missing) = (0..n).find(|r| !used.contains(r)) {
            p.push(format!(
                "{ty:?} value references: expected dense 0..{n}, value reference {missing} is unused (highest is {})",
                used.iter().next_back().copied().unwrap_or(0)
            ));
        }
    }
    // Dependencies.
    for v in &md.variables {
        let Some(deps) = &v.dependencies else {
            continue;
        };
        match v.causality {
            Causality::Output => {
                for d in deps {
                    match md.variable(d) {
                        None => p.push(format!("output '{}': depends on '{d}', which is not a variable", v.name)),
                        Some(dv) if dv.causality != Causality::Input => p.push(format!(
                            "output '{}': depends on '{d}', expected an input, found causality {}",
                            v.name,
                            crate::write::causality_str(dv.causality)
                        )),
                        _ => {}
                    }
                }
            }
            Causality::CalculatedParameter => {
                for d in deps {
                    match md.variable(d) {
                        None => p.push(format!("calculated parameter '{}': depends on '{d}', which is not a variable", v.name)),
                        Some(dv)
                            if !(dv.causality == Causality::Parameter
                                || dv.causality == Causality::Input
                                || dv.variability == Variability::Constant) =>
                        {
                            p.push(format!(
                                "calculated parameter '{}': depends on '{d}', expected a parameter, input or constant, found causality {}",
                                v.name,
                                crate::write::causality_str(dv.causality)
                            ))
                        }
                        _ => {}
                    }
                }
            }
            c => p.push(format!(
                "variable '{}': dependencies declared, but causality is {} (only outputs and calculated parameters have them)",
                v.name,
                crate::write::causality_str(c)
            )),
        }
        let mut seen = BTreeSet::new();
        for d in deps {
            if !seen.insert(d) {
                p.push(format!(
                    "variable '{}': dependency '{d}' listed twice",
                    v.name
                ));
            }
        }
    }
    p
}

fn has_bad_control(s: &str) -> bool {
    s.chars()
        .any(|c| (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r'))
}

fn check_variable(v: &ScalarVariable, p: &mut Vec<String>) {
    use Causality as C;
    use Variability as V;
    let n = &v.name;
    if n.is_empty() {
        p.push("a variable has an empty name".into());
    }
    if has_bad_control(n) || n.chars().any(|c| c.is_control()) {
        p.push(format!(
            "variable '{}': name contains a control character",
            n.escape_debug()
        ));
    }
    if let Some(d) = &v.description {
        if has_bad_control(d) {
            p.push(format!(
                "variable '{n}': description contains a control character not allowed in XML"
            ));
        }
    }
    let cs = crate::write::causality_str(v.causality);
    let vs = crate::write::variability_str(v.variability);
    // FMI 2.0 sect. 2.2.7, table of causality x variability (combinations marked invalid).
    let combo_ok = match (v.causality, v.variability) {
        (C::Parameter, V::Fixed | V::Tunable) => true,
        (C::Parameter, _) => false,
        (C::CalculatedParameter, V::Fixed | V::Tunable) => true,
        (C::CalculatedParameter, _) => false,
        (C::Input, V::Discrete | V::Continuous) => true,
        (C::Input, _) => false,
        (C::Independent, V::Continuous) => true,
        (C::Independent, _) => false,
        (C::Output, V::Constant | V::Discrete | V::Continuous) => true,
        (C::Output, _) => false,
        (C::Local, _) => true,
    };
    if !combo_ok {
        p.push(format!(
            "variable '{n}': causality {cs} with variability {vs} is not allowed by FMI 2.0"
        ));
    }
    if v.variability == V::Continuous && v.kind.var_type() != VarType::Real {
        p.push(format!(
            "variable '{n}': only Real variables can be continuous, found {:?}",
            v.kind.var_type()
        ));
    }
    // initial (FMI 2.0 sect. 2.2.7, second table).
    let allowed: &[Initial] = match (v.causality, v.variability) {
        (C::Parameter, _) => &[Initial::Exact],
        (C::CalculatedParameter, _) => &[Initial::Approx, Initial::Calculated],
        (C::Input, _) | (C::Independent, _) => &[],
        (_, V::Constant) => &[Initial::Exact],
        (C::Output, _) | (C::Local, _) => &[Initial::Exact, Initial::Approx, Initial::Calculated],
    };
    let initial = v
        .initial
        .or_else(|| crate::builder::default_initial(v.causality, v.variability));
    match v.initial {
        Some(i) if !allowed.contains(&i) => p.push(format!(
            "variable '{n}': initial={} not allowed with causality {cs} / variability {vs} (allowed: {})",
            crate::write::initial_str(i),
            if allowed.is_empty() {
                "none, leave it out".to_string()
            } else {
                allowed.iter().map(|i| crate::write::initial_str(*i)).collect::<Vec<_>>().join(", ")
            }
        )),
        _ => {}
    }
    let has_start = match &v.kind {
        VarKind::Real { start, .. } => start.is_some(),
        VarKind::Integer { start, .. } => start.is_some(),
        VarKind::Boolean { start } => start.is_some(),
        VarKind::String { start } => start.is_some(),
    };
    let needs_start = matches!(v.causality, C::Input | C::Parameter)
        || v.variability == V::Constant
        || matches!(initial, Some(Initial::Exact) | Some(Initial::Approx));
    if needs_start && !has_start && v.causality != C::Independent {
        p.push(format!(
            "variable '{n}': causality {cs} (initial {}) requires a start value, none given",
            initial.map(crate::write::initial_str).unwrap_or("-")
        ));
    }
    if has_start && (initial == Some(Initial::Calculated) || v.causality == C::Independent) {
        p.push(format!(
            "variable '{n}': a start value is not allowed with initial=calculated / causality {cs}"
        ));
    }
    match &v.kind {
        VarKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
            nominal,
        } => {
            match unit.as_deref() {
                Some(u) => match unit_def(u) {
                    None => p.push(format!(
                        "variable '{n}': unit '{u}' is not one of the SI units modeldesc::units defines (use SI, display units for others)"
                    )),
                    Some(def) => {
                        if let Some(du) = display_unit.as_deref() {
                            if def.display_unit(du).is_none() {
                                p.push(format!(
                                    "variable '{n}': display unit '{du}' is not declared for unit '{u}' (declared: {})",
                                    def.display.iter().map(|d| d.name).collect::<Vec<_>>().join(", ")
                                ));
                            }
                        }
                    }
                },
                None => {
                    if let Some(du) = display_unit {
                        p.push(format!("variable '{n}': display unit '{du}' given without a unit"));
                    }
                }
            }
            for (what, x) in [
                ("start", start),
                ("min", min),
                ("max", max),
                ("nominal", nominal),
            ] {
                if let Some(x) = x {
                    if x.is_nan() {
                        p.push(format!("variable '{n}': {what} is NaN"));
                    }
                }
            }
            if let Some(s) = start {
                if !s.is_finite() {
                    p.push(format!("variable '{n}': start must be finite, found {s}"));
                }
            }
            if let Some(nom) = nominal {
                if !(*nom > 0.0 && nom.is_finite()) {
                    p.push(format!(
                        "variable '{n}': nominal must be finite and > 0, found {nom}"
                    ));
                }
            }
            range_check(n, *start, *min, *max, p);
        }
        VarKind::Integer { start, min, max } => {
            range_check(
                n,
                start.map(f64::from),
                min.map(f64::from),
                max.map(f64::from),
                p,
            );
        }
        VarKind::Boolean { .. } => {}
        VarKind::String { start } => {
            if let Some(s) = start {
                if has_bad_control(s) {
                    p.push(format!("variable '{n}': start string contains a control character not allowed in XML"));
                }
            }
        }
    }
}

fn range_check(
    n: &str,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
    p: &mut Vec<String>,
) {
    if let (Some(lo), Some(hi)) = (min, max) {
        if lo > hi {
            p.push(format!("variable '{n}': min {lo} > max {hi}"));
        }
    }
    if let Some(s) = start {
        if let Some(lo) = min {
            if s < lo {
                p.push(format!("variable '{n}': start {s} below min {lo}"));
            }
        }
        if let Some(hi) = max {
            if s > hi {
                p.push(format!("variable '{n}': start {s} above max {hi}"));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Builder;

    fn good() -> Builder {
        let mut b = Builder::new("good_model", "ok");
        b.real(0, "k", Causality::Parameter, Variability::Fixed)
            .unit("N/m")
            .display_unit("kN/m")
            .start(1e3)
            .min(0.0);
        b.real(1, "u", Causality::Input, Variability::Continuous)
            .unit("N")
            .start(0.0);
        b.real(2, "y", Causality::Output, Variability::Continuous)
            .unit("m")
            .depends_on(&["u"]);
        b.integer(0, "mode", Causality::Parameter, Variability::Fixed)
            .start_int(1)
            .min(0.0)
            .max(3.0);
        b.boolean(0, "on", Causality::Input, Variability::Discrete)
            .start_bool(true);
        b
    }

    #[test]
    fn good_description_has_no_problems() {
        assert_eq!(validate(&good().finish()), Vec::<String>::new());
    }

    fn problems_with(f: impl FnOnce(&mut Builder)) -> String {
        let mut b = good();
        f(&mut b);
        validate(&b.finish()).join("\n")
    }

    #[test]
    fn each_problem_is_reported() {
        type Case = (Box<dyn FnOnce(&mut Builder)>, &'static str);
        let cases: Vec<Case> = vec![
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Output, Variability::Continuous)
                        .unit("mm");
                }),
                "unit 'mm'",
            ),
            (
                Box::new(|b| {
                    let _ = b.real(3, "y", Causality::Local, Variability::Continuous);
                }),
                "'y' declared 2 times",
            ),
            (
                Box::new(|b| {
                    let _ = b.real(1, "w", Causality::Local, Variability::Continuous);
                }),
                "value reference 1 already used by 'u'",
            ),
            (
                Box::new(|b| {
                    let _ = b.real(5, "w", Causality::Local, Variability::Continuous);
                }),
                "expected dense 0..4",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Output, Variability::Continuous)
                        .depends_on(&["k"]);
                }),
                "expected an input, found causality parameter",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Output, Variability::Continuous)
                        .depends_on(&["nope"]);
                }),
                "'nope', which is not a variable",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Output, Variability::Continuous)
                        .unit("m")
                        .display_unit("deg");
                }),
                "display unit 'deg' is not declared for unit 'm'",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Parameter, Variability::Fixed)
                        .start(5.0)
                        .max(2.0);
                }),
                "start 5 above max 2",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Parameter, Variability::Fixed)
                        .start(-1.0)
                        .min(0.0);
                }),
                "start -1 below min 0",
            ),
            (
                Box::new(|b| {
                    let _ = b.real(3, "z", Causality::Input, Variability::Continuous);
                }),
                "'z': causality input (initial -) requires a start value",
            ),
            (
                Box::new(|b| {
                    let _ = b.real(3, "z", Causality::Parameter, Variability::Fixed);
                }),
                "'z': causality parameter (initial exact) requires a start value",
            ),
            (
                Box::new(|b| {
                    let _ = b
                        .real(3, "z", Causality::Parameter, Variability::Continuous)
                        .start(1.0);
                }),
                "not allowed by FMI 2.0",
            ),
            (
                Box::new(|b| {
                    let _ = b.integer(1, "n", Causality::Local, Variability::Continuous);
                }),
                "only Real variables can be continuous",
            ),
        ];
        for (f, expect) in cases {
            let got = problems_with(f);
            assert!(
                got.contains(expect),
                "expected a problem containing {expect:?}, got:\n{got}"
            );
        }
    }
}
