//! The SSD connector rule: each declared connector names a variable of the FMU, with a `kind`
//! equal to its causality and the same type and unit.

use modeldesc::VarType;

use super::super::error::ProblemKind;
use super::names::{causality_name, type_name, unit_str, units_agree};
use super::Ctx;

impl Ctx<'_> {
    /// SSD connectors against the model descriptions.
    pub(super) fn connectors(&mut self) {
        let Some(d) = self.detail else {
            return;
        };
        for k in &d.connectors {
            let Some(md) = self.md_of.get(k.instance.as_str()).copied() else {
                continue;
            };
            let l = Some((k.loc.file.as_str(), k.loc.line));
            let what = format!("connector {}.{}", k.instance, k.name);
            let Some(v) = md.variable(&k.name) else {
                self.push(
                    ProblemKind::UnknownVariable,
                    l,
                    format!(
                        "{what}: {} has no variable {}",
                        md.model_identifier(),
                        k.name
                    ),
                );
                continue;
            };
            if k.kind != causality_name(v.causality) {
                self.push(
                    ProblemKind::CausalityMismatch,
                    l,
                    format!(
                        "{what}: kind {} declared, the FMU's variable is {}",
                        k.kind,
                        causality_name(v.causality)
                    ),
                );
            }
            let Some(t) = k.ty else {
                continue;
            };
            if t != v.kind.var_type() {
                self.push(
                    ProblemKind::TypeMismatch,
                    l,
                    format!(
                        "{what}: type {} declared, the FMU's variable is {}",
                        type_name(t),
                        type_name(v.kind.var_type())
                    ),
                );
            } else if t == VarType::Real && !units_agree(k.unit.as_deref(), v.kind.unit()) {
                self.push(
                    ProblemKind::UnitMismatch,
                    l,
                    format!(
                        "{what}: unit {} declared, the FMU's variable has unit {}",
                        unit_str(k.unit.as_deref()),
                        unit_str(v.kind.unit())
                    ),
                );
            }
        }
    }
}
