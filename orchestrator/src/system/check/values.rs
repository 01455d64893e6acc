//! The value rules: a value is given only to a variable the FMU has, which is a parameter
//! (not constant) or an input, with the variable's type, and in its unit when the `.ssv`
//! states one.

use modeldesc::{Causality, VarType, Variability};

use super::super::error::ProblemKind;
use super::names::{
    causality_name, type_name, unit_str, units_agree, value_text, value_type, variability_name,
};
use super::Ctx;

impl Ctx<'_> {
    /// Every value given names a settable variable of its type.
    pub(super) fn values(&mut self) {
        let sys = self.sys;
        for c in &sys.components {
            let Some(md) = self.md_of.get(c.name.as_str()).copied() else {
                continue;
            };
            for (var, value) in &c.parameters {
                let lo = self
                    .detail
                    .and_then(|d| d.parameter(&c.name, var))
                    .map(|l| (l.file.clone(), l.line));
                let l = lo.as_ref().map(|(f, n)| (f.as_str(), *n));
                let Some(v) = md.variable(var) else {
                    self.push(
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
                    || (v.causality == Causality::Parameter
                        && v.variability != Variability::Constant);
                if !settable {
                    self.push(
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
                    self.push(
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
    }

    /// Units given with parameter values (`<ssv:Real value unit>`) agree with the variable's.
    pub(super) fn value_units(&mut self) {
        let Some(d) = self.detail else {
            return;
        };
        for (inst, var, unit, l) in &d.parameter_units {
            let Some(v) = self
                .md_of
                .get(inst.as_str())
                .and_then(|md| md.variable(var))
            else {
                continue;
            };
            if v.kind.var_type() == VarType::Real && !units_agree(Some(unit), v.kind.unit()) {
                self.push(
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
}
