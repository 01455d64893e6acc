//! The variable table itself: unique value references and names, a value store of the
//! table's size, and declared output dependencies on inputs.

use crate::ctx::{count, Ctx};
use crate::values::type_label;
use fmi2_export::Model;
use modeldesc::{Causality, VarType};

/// Value references unique per type, names unique, the value store sized to the table.
pub fn value_references_unique<M: Model>(_ctx: &Ctx) {
    let md = M::description();
    for t in [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ] {
        count();
        let mut vrs: Vec<u32> = md
            .variables
            .iter()
            .filter(|v| v.kind.var_type() == t)
            .map(|v| v.value_reference)
            .collect();
        let n = vrs.len();
        vrs.sort_unstable();
        vrs.dedup();
        assert_eq!(
            vrs.len(),
            n,
            "duplicate {} value reference in {:?}",
            type_label(t),
            vrs
        );
    }
    count();
    let mut names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), n, "duplicate variable names");
    count();
    let d = fmi2_export::describe::Described::new(md.clone());
    assert!(d.table_error.is_none(), "{:?}", d.table_error);
    let v = fmi2_export::Values::from_description(&md);
    count();
    assert_eq!(
        [
            v.reals.len(),
            v.integers.len(),
            v.booleans.len(),
            v.strings.len()
        ],
        [
            d.slots(VarType::Real),
            d.slots(VarType::Integer),
            d.slots(VarType::Boolean),
            d.slots(VarType::String)
        ]
    );
}

/// Every output declares its dependencies (the master derives the stepping order from them),
/// and each dependency names an input.
pub fn outputs_depend_on_inputs_only<M: Model>(_ctx: &Ctx) {
    let md = M::description();
    for o in md.outputs() {
        count();
        let deps = o.dependencies.as_ref().unwrap_or_else(|| {
            panic!(
                "output {} has no dependencies declared (use .depends_on(&[..]))",
                o.name
            )
        });
        for d in deps {
            let v = md
                .variable(d)
                .unwrap_or_else(|| panic!("output {} depends on unknown variable {d}", o.name));
            assert_eq!(
                v.causality,
                Causality::Input,
                "output {} depends on {d}, which is not an input",
                o.name
            );
        }
    }
}
