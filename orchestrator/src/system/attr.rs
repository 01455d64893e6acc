//! Reading attributes of system-structure elements, shared by the SSP and OSP readers:
//! required attributes, `xs:double` and `xs:boolean`, and the typed value elements both
//! formats use for start values (`<ssv:Real|Integer|Boolean|String value>` in an `.ssv`,
//! `<Real|Integer|Boolean|String value>` in an OSP `<InitialValue>`).

use super::error::SystemError;
use super::xml::Element;
use super::{Loc, Value};

/// The attribute `name` of `el`, or a schema error naming it.
pub(crate) fn req<'a>(file: &str, el: &'a Element, name: &str) -> Result<&'a str, SystemError> {
    el.attr(name)
        .ok_or_else(|| SystemError::schema(file, el, format!("missing attribute {name}")))
}

/// The optional `xs:double` attribute `name` of `el`.
pub(crate) fn opt_f64(file: &str, el: &Element, name: &str) -> Result<Option<f64>, SystemError> {
    match el.attr(name) {
        None => Ok(None),
        Some(s) => parse_double(s).map(Some).ok_or_else(|| {
            SystemError::schema(
                file,
                el,
                format!("attribute {name}: expected a number (xs:double), found '{s}'"),
            )
        }),
    }
}

/// Where `el` stands in `file`.
pub(crate) fn loc(file: &str, el: &Element) -> Loc {
    Loc {
        file: file.to_string(),
        line: el.line,
    }
}

/// The value of a typed value element `v` (`<Real|Integer|Boolean|String value>`, any
/// namespace): its name gives the type, its `value` attribute the value. `subject` names what
/// the value is for in messages (`parameter x`, `instance.variable`).
pub(crate) fn typed_value(file: &str, v: &Element, subject: &str) -> Result<Value, SystemError> {
    let raw = req(file, v, "value")?;
    let bad = |what: &str| {
        SystemError::schema(
            file,
            v,
            format!("{subject}: expected {what}, found value=\"{raw}\""),
        )
    };
    Ok(match v.name.as_str() {
        "Real" => Value::Real(parse_double(raw).ok_or_else(|| bad("a number (xs:double)"))?),
        "Integer" => Value::Integer(raw.trim().parse().map_err(|_| bad("a 32-bit integer"))?),
        "Boolean" => Value::Boolean(parse_bool(raw).ok_or_else(|| bad("true or false"))?),
        "String" => Value::String(raw.to_string()),
        other => {
            return Err(SystemError::schema(
                file,
                v,
                format!("{subject}: value type {other} not supported (expected Real, Integer, Boolean or String)"),
            ))
        }
    })
}

/// Parse a number as XML Schema `xs:double` (`INF`, `-INF`, `NaN` included).
pub(crate) fn parse_double(s: &str) -> Option<f64> {
    match s.trim() {
        "INF" | "+INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        t if t.is_empty()
            || t.eq_ignore_ascii_case("inf")
            || t.eq_ignore_ascii_case("infinity")
            || t.eq_ignore_ascii_case("nan") =>
        {
            None
        }
        t => t.parse().ok(),
    }
}

/// Parse `xs:boolean`.
pub(crate) fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}
