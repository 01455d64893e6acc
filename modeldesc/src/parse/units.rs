//! `<UnitDefinitions>` as a file declares them ([`parse_units`]).

use super::attrs::Cx;
use super::tree::read_tree;
use super::ParseError;
use crate::units::BaseUnit;

#[derive(Debug, Clone, PartialEq)]
pub struct ParsedUnit {
    pub name: String,
    /// `None` when the unit has no `<BaseUnit>`.
    pub base: Option<BaseUnit>,
    /// `(name, factor, offset)` of each `<DisplayUnit>`.
    pub display: Vec<(String, f64, f64)>,
}

/// The `<UnitDefinitions>` of a model description (empty if it has none).
pub fn parse_units(file: &str, xml: &str) -> Result<Vec<ParsedUnit>, ParseError> {
    let root = read_tree(file, xml)?;
    let cx = Cx { file, xml };
    cx.expect_root(&root)?;
    let mut out = Vec::new();
    for ud in root.children_named("UnitDefinitions") {
        for u in ud.children_named("Unit") {
            let name = cx.req(u, "name")?.to_string();
            let base = match u.children_named("BaseUnit").next() {
                None => None,
                Some(b) => {
                    let i = |k: &str| cx.opt_parse::<i32>(b, k).map(|v| v.unwrap_or(0));
                    Some(BaseUnit {
                        kg: i("kg")?,
                        m: i("m")?,
                        s: i("s")?,
                        a: i("A")?,
                        k: i("K")?,
                        mol: i("mol")?,
                        cd: i("cd")?,
                        rad: i("rad")?,
                        factor: cx.opt_f64(b, "factor")?.unwrap_or(1.0),
                        offset: cx.opt_f64(b, "offset")?.unwrap_or(0.0),
                    })
                }
            };
            let mut display = Vec::new();
            for d in u.children_named("DisplayUnit") {
                display.push((
                    cx.req(d, "name")?.to_string(),
                    cx.opt_f64(d, "factor")?.unwrap_or(1.0),
                    cx.opt_f64(d, "offset")?.unwrap_or(0.0),
                ));
            }
            out.push(ParsedUnit {
                name,
                base,
                display,
            });
        }
    }
    Ok(out)
}
