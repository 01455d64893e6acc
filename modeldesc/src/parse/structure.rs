//! `<ModelStructure>`: output dependencies (and those of calculated parameters from
//! `<InitialUnknowns>`), 1-based indices turned into variable names.

use super::attrs::Cx;
use super::tree::Elem;
use super::ParseError;
use crate::types::{Causality, ScalarVariable};

impl Cx<'_> {
    /// Set [`ScalarVariable::dependencies`] from the `<ModelStructure>` under `root`, if any.
    pub(super) fn model_structure(
        &self,
        root: &Elem,
        variables: &mut [ScalarVariable],
    ) -> Result<(), ParseError> {
        let Some(ms) = root.children_named("ModelStructure").next() else {
            return Ok(());
        };
        for outs in ms.children_named("Outputs") {
            for u in outs.children_named("Unknown") {
                let (i, deps) = self.unknown(u, variables)?;
                variables[i].dependencies = deps;
            }
        }
        for iu in ms.children_named("InitialUnknowns") {
            for u in iu.children_named("Unknown") {
                let (i, deps) = self.unknown(u, variables)?;
                if variables[i].causality == Causality::CalculatedParameter {
                    variables[i].dependencies = deps;
                }
            }
        }
        Ok(())
    }

    /// `(0-based variable index, dependency names)` of an `<Unknown>`.
    fn unknown(
        &self,
        u: &Elem,
        vars: &[ScalarVariable],
    ) -> Result<(usize, Option<Vec<String>>), ParseError> {
        let n = vars.len();
        let index_of = |k: &str, s: &str| -> Result<usize, ParseError> {
            let i: usize = self.parse_val(u, k, s, "a 1-based ScalarVariable index")?;
            if i == 0 || i > n {
                return Err(self.err(
                    u,
                    format!("<Unknown {k}=...>: index {i} out of range, expected 1..={n}"),
                ));
            }
            Ok(i - 1)
        };
        let i = index_of("index", self.req(u, "index")?)?;
        let deps = match u.attr("dependencies") {
            None => None,
            Some(d) => Some(
                d.split_ascii_whitespace()
                    .map(|s| index_of("dependencies", s).map(|j| vars[j].name.clone()))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        Ok((i, deps))
    }
}
