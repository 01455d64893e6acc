//! `<ScalarVariable>`: name, value reference, causality, variability, initial, and the typed
//! child with the attributes inherited from its `declaredType`.

use super::attrs::Cx;
use super::tree::Elem;
use super::typedefs::TypeDef;
use super::ParseError;
use crate::types::*;
use std::collections::BTreeMap;

impl Cx<'_> {
    pub(super) fn variable(
        &self,
        sv: &Elem,
        types: &BTreeMap<String, TypeDef>,
    ) -> Result<ScalarVariable, ParseError> {
        let name = self.req(sv, "name")?.to_string();
        let value_reference: u32 = self.parse_val(
            sv,
            "valueReference",
            self.req(sv, "valueReference")?,
            "an unsigned 32-bit integer",
        )?;
        let causality = self.causality(sv, &name)?;
        let variability = self.variability(sv, &name)?;
        let initial = self.initial(sv, &name)?;
        let t = sv
            .children
            .iter()
            .find(|c| matches!(c.name.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration"))
            .ok_or_else(|| self.err(sv, format!("variable '{name}': expected a <Real>, <Integer>, <Boolean>, <String> or <Enumeration> child")))?;
        let declared = match t.attr("declaredType") {
            None => None,
            Some(dt) => Some(types.get(dt).ok_or_else(|| {
                self.err(t, format!("variable '{name}': declaredType=\"{dt}\" is not a <SimpleType> of <TypeDefinitions>"))
            })?),
        };
        if let Some(d) = declared {
            if d.kind != t.name {
                return Err(self.err(
                    t,
                    format!(
                        "variable '{name}': <{}> with a declaredType of kind <{}>",
                        t.name, d.kind
                    ),
                ));
            }
        }
        let kind = self.kind(t, declared)?;
        Ok(ScalarVariable {
            name,
            value_reference,
            description: sv.attr("description").map(str::to_string),
            causality,
            variability,
            initial,
            kind,
            dependencies: None,
        })
    }

    /// `causality` (default local).
    fn causality(&self, sv: &Elem, name: &str) -> Result<Causality, ParseError> {
        Ok(match sv.attr("causality").unwrap_or("local") {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            c => return Err(self.err(sv, format!("variable '{name}': causality=\"{c}\", expected parameter, calculatedParameter, input, output, local or independent"))),
        })
    }

    /// `variability` (default continuous).
    fn variability(&self, sv: &Elem, name: &str) -> Result<Variability, ParseError> {
        Ok(match sv.attr("variability").unwrap_or("continuous") {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            "continuous" => Variability::Continuous,
            c => return Err(self.err(sv, format!("variable '{name}': variability=\"{c}\", expected constant, fixed, tunable, discrete or continuous"))),
        })
    }

    /// `initial`, if stated.
    fn initial(&self, sv: &Elem, name: &str) -> Result<Option<Initial>, ParseError> {
        Ok(match sv.attr("initial") {
            None => None,
            Some("exact") => Some(Initial::Exact),
            Some("approx") => Some(Initial::Approx),
            Some("calculated") => Some(Initial::Calculated),
            Some(c) => {
                return Err(self.err(
                    sv,
                    format!(
                        "variable '{name}': initial=\"{c}\", expected exact, approx or calculated"
                    ),
                ))
            }
        })
    }

    /// The value kind of the typed child `t`, its attributes falling back on `declared`.
    fn kind(&self, t: &Elem, declared: Option<&TypeDef>) -> Result<VarKind, ParseError> {
        // Attribute on the variable, else inherited from its declared type.
        let get = |k: &str| -> Option<String> {
            t.attr(k).map(str::to_string).or_else(|| {
                declared.and_then(|d| match k {
                    "unit" => d.unit.clone(),
                    "displayUnit" => d.display_unit.clone(),
                    "min" => d.min.clone(),
                    "max" => d.max.clone(),
                    "nominal" => d.nominal.clone(),
                    _ => None,
                })
            })
        };
        let f = |k: &str| get(k).map(|v| self.f64_of(t, k, &v)).transpose();
        let int = |k: &str| {
            get(k)
                .map(|v| self.parse_val::<i32>(t, k, &v, "a 32-bit integer"))
                .transpose()
        };
        Ok(match t.name.as_str() {
            "Real" => VarKind::Real {
                unit: get("unit"),
                display_unit: get("displayUnit"),
                start: f("start")?,
                min: f("min")?,
                max: f("max")?,
                nominal: f("nominal")?,
            },
            "Integer" | "Enumeration" => VarKind::Integer {
                start: int("start")?,
                min: int("min")?,
                max: int("max")?,
            },
            "Boolean" => VarKind::Boolean {
                start: self.opt_bool(t, "start")?,
            },
            _ => VarKind::String {
                start: t.attr("start").map(str::to_string),
            },
        })
    }
}
