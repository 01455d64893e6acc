//! SSP parameter values: `.ssv` parameter sets (`<ssv:ParameterSet>`), the
//! `<ssd:ParameterBindings>` that bind them (a `source` file or inline values, with a
//! `prefix`), and system-level sets whose names are `instance.variable`.

use std::path::Path;

use super::super::attr::{loc, req, typed_value};
use super::super::error::SystemError;
use super::super::xml::{self, Element};
use super::super::{Component, Loc, SystemStructure, Value};
use super::files::Files;
use super::{NS_SSD, NS_SSV, SSV_TYPE};

/// One value read from a parameter set: name, value, where, and the `unit` of an `ssv:Real`.
pub type Param = (String, Value, Loc, Option<String>);

/// Read the `<ssv:Parameter>`s of a `<ssv:ParameterSet>` element.
fn parameter_set(file: &str, set: &Element) -> Result<Vec<Param>, SystemError> {
    if !set.is(NS_SSV, "ParameterSet") {
        return Err(SystemError::schema(
            file,
            set,
            format!(
                "expected <ssv:ParameterSet xmlns:ssv=\"{NS_SSV}\">, found <{}> in namespace '{}'",
                set.qname, set.ns
            ),
        ));
    }
    let mut out = Vec::new();
    for params in set.children_named(NS_SSV, "Parameters") {
        for p in &params.children {
            out.push(parameter(file, p)?);
        }
    }
    Ok(out)
}

/// One `<ssv:Parameter name>` with its typed value element.
fn parameter(file: &str, p: &Element) -> Result<Param, SystemError> {
    if !p.is(NS_SSV, "Parameter") {
        return Err(SystemError::schema(file, p, "expected <ssv:Parameter>"));
    }
    let name = req(file, p, "name")?;
    let Some(v) = p.children.iter().find(|c| c.ns == NS_SSV) else {
        return Err(SystemError::schema(
            file,
            p,
            format!(
                "parameter {name}: expected a value element <ssv:Real|Integer|Boolean|String value>"
            ),
        ));
    };
    let value = typed_value(file, v, &format!("parameter {name}"))?;
    let unit = if v.name == "Real" {
        v.attr("unit").map(str::to_string)
    } else {
        None
    };
    Ok((name.to_string(), value, loc(file, p), unit))
}

/// Read one `.ssv` file's text.
pub fn parse_ssv(file: &str, text: &str) -> Result<Vec<Param>, SystemError> {
    let root = xml::parse(file, text)?;
    parameter_set(file, &root)
}

/// The parameters an `<ssd:ParameterBindings>` gives, in order; `refs` collects `.ssv` sources.
pub(super) fn bindings(
    file: &str,
    el: &Element,
    files: &Files,
    refs: &mut Vec<String>,
) -> Result<Vec<Param>, SystemError> {
    let mut out = Vec::new();
    for b in &el.children {
        check_binding(file, b)?;
        let params = binding_values(file, b, files, refs)?;
        let prefix = b.attr("prefix").unwrap_or("");
        out.extend(
            params.into_iter().filter_map(|(n, v, l, u)| {
                n.strip_prefix(prefix).map(|s| (s.to_string(), v, l, u))
            }),
        );
    }
    Ok(out)
}

/// Refuse what this reader does not support in an `<ssd:ParameterBinding>`.
fn check_binding(file: &str, b: &Element) -> Result<(), SystemError> {
    if !b.is(NS_SSD, "ParameterBinding") {
        return Err(SystemError::schema(
            file,
            b,
            "expected <ssd:ParameterBinding>",
        ));
    }
    let ty = b.attr("type").unwrap_or(SSV_TYPE);
    if ty != SSV_TYPE {
        return Err(SystemError::schema(
            file,
            b,
            format!("type=\"{ty}\" not supported: expected {SSV_TYPE}"),
        ));
    }
    if b.attr("sourceBase").is_some_and(|s| s != "SSD") {
        return Err(SystemError::schema(
            file,
            b,
            "sourceBase=\"component\" not supported: expected SSD",
        ));
    }
    if b.child(NS_SSD, "ParameterMapping").is_some() {
        return Err(SystemError::schema(
            file,
            b,
            "<ssd:ParameterMapping> not supported",
        ));
    }
    Ok(())
}

/// The parameters of one binding: from its `source` file or its inline values.
fn binding_values(
    file: &str,
    b: &Element,
    files: &Files,
    refs: &mut Vec<String>,
) -> Result<Vec<Param>, SystemError> {
    match (b.attr("source"), b.child(NS_SSD, "ParameterValues")) {
        (Some(_), Some(_)) => Err(SystemError::schema(
            file,
            b,
            "both source and <ssd:ParameterValues> given: expected one",
        )),
        (None, None) => Err(SystemError::schema(
            file,
            b,
            "expected a source attribute or <ssd:ParameterValues>",
        )),
        (Some(src), None) => {
            let text = files.read(src).map_err(|e| SystemError::MissingFile {
                file: file.to_string(),
                line: b.line,
                element: b.qname.clone(),
                path: files.path(src),
                source: e,
            })?;
            refs.push(src.to_string());
            parse_ssv(&files.label(src), &text)
        }
        (None, Some(pv)) => {
            let Some(set) = pv.children.first() else {
                return Err(SystemError::schema(
                    file,
                    pv,
                    "expected <ssv:ParameterSet> inside",
                ));
            };
            parameter_set(file, set)
        }
    }
}

/// Give `full` = `instance.variable` its value (the longest instance name that prefixes it
/// wins, since variable names contain dots too). Returns (instance, variable).
pub(super) fn assign_system_parameter(
    components: &mut [Component],
    full: &str,
    value: Value,
    l: &Loc,
) -> Result<(String, String), SystemError> {
    let target = components
        .iter_mut()
        .filter(|c| {
            full.len() > c.name.len() + 1
                && full.starts_with(&c.name)
                && full.as_bytes()[c.name.len()] == b'.'
        })
        .max_by_key(|c| c.name.len());
    let Some(c) = target else {
        return Err(SystemError::Schema {
            file: l.file.clone(),
            line: l.line,
            element: "ssv:Parameter".into(),
            message: format!(
                "parameter {full} bound on the system: expected <instance>.<variable> naming a component of the system"
            ),
        });
    };
    let var = full[c.name.len() + 1..].to_string();
    c.parameters.push((var.clone(), value));
    Ok((c.name.clone(), var))
}

/// Apply a system-level parameter set (names `instance.variable`, e.g. `sahc_3.mode`) on top of
/// a loaded structure: its values are appended to each component's parameters, so they win.
/// This is how a scenario switches e.g. the compensation mode (`mode_phc.ssv`) without another
/// `.ssd`. Returns the (instance, variable, where) of each value applied, in order; on error
/// nothing is applied.
pub fn apply_parameter_set(
    sys: &mut SystemStructure,
    ssv: &Path,
) -> Result<Vec<(String, String, Loc)>, SystemError> {
    let file = ssv.display().to_string();
    let text = crate::input::read_text(ssv, crate::input::MAX_TEXT_BYTES).map_err(|e| {
        SystemError::Io {
            file: file.clone(),
            source: e,
        }
    })?;
    let mut components = sys.components.clone();
    let mut applied = Vec::new();
    for (full, value, l, _) in parse_ssv(&file, &text)? {
        let (i, v) = assign_system_parameter(&mut components, &full, value, &l)?;
        applied.push((i, v, l));
    }
    sys.components = components;
    Ok(applied)
}
