//! `<TypeDefinitions>`: the attributes a variable inherits through its `declaredType`.

use super::attrs::Cx;
use super::tree::Elem;
use super::ParseError;
use std::collections::BTreeMap;

/// Attributes of a `<SimpleType>`'s type element that a variable inherits.
#[derive(Default, Clone)]
pub(super) struct TypeDef {
    pub(super) kind: String,
    pub(super) unit: Option<String>,
    pub(super) display_unit: Option<String>,
    pub(super) min: Option<String>,
    pub(super) max: Option<String>,
    pub(super) nominal: Option<String>,
}

impl Cx<'_> {
    /// The `<SimpleType>`s of every `<TypeDefinitions>` under `root`, by name.
    pub(super) fn type_definitions(
        &self,
        root: &Elem,
    ) -> Result<BTreeMap<String, TypeDef>, ParseError> {
        let mut types: BTreeMap<String, TypeDef> = BTreeMap::new();
        for td in root.children_named("TypeDefinitions") {
            for st in td.children_named("SimpleType") {
                let name = self.req(st, "name")?.to_string();
                let Some(t) = st.children.first() else {
                    return Err(self.err(st, format!("<SimpleType name=\"{name}\">: expected a Real, Integer, Boolean, String or Enumeration child")));
                };
                let a = |k: &str| t.attr(k).map(str::to_string);
                types.insert(
                    name,
                    TypeDef {
                        kind: t.name.clone(),
                        unit: a("unit"),
                        display_unit: a("displayUnit"),
                        min: a("min"),
                        max: a("max"),
                        nominal: a("nominal"),
                    },
                );
            }
        }
        Ok(types)
    }
}
