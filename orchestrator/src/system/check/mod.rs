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

mod connections;
mod connectors;
mod instances;
mod names;
mod values;

pub use names::units_agree;

use std::collections::BTreeMap;

use modeldesc::ModelDescription;

use super::error::{Problem, ProblemKind, SystemError};
use super::{Detail, Endpoint, SystemStructure};

/// Check `sys` against the model description of each instance (`(instance name, description)`).
/// Lines come from reading `sys.source` again (see [`check_with`] to pass a [`Detail`]).
pub fn check(sys: &SystemStructure, mds: &[(String, ModelDescription)]) -> Result<(), SystemError> {
    let detail = super::ssp::detail_of(&sys.source);
    check_with(sys, detail.as_ref(), mds)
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
        sys,
        detail,
        md_of: mds.iter().map(|(n, m)| (n.as_str(), m)).collect(),
        by_name: BTreeMap::new(),
    };
    cx.instances();
    cx.values();
    cx.value_units();
    cx.connectors();
    cx.connections();
    if cx.problems.is_empty() {
        Ok(())
    } else {
        Err(SystemError::Invalid {
            file,
            problems: cx.problems,
        })
    }
}

/// What the rules read, and the problems they find.
struct Ctx<'a> {
    file: String,
    problems: Vec<Problem>,
    sys: &'a SystemStructure,
    detail: Option<&'a Detail>,
    /// The model description of each instance.
    md_of: BTreeMap<&'a str, &'a ModelDescription>,
    /// Index of each instance name (the first of a repeated one), filled by the instance rule.
    by_name: BTreeMap<&'a str, usize>,
}

impl Ctx<'_> {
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

/// A borrowed view of an owned `(file, line)`.
fn at(l: &Option<(String, usize)>) -> Option<(&str, usize)> {
    l.as_ref().map(|(f, n)| (f.as_str(), *n))
}
