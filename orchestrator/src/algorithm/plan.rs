//! The stepping plan: the units stepped one after another (single instances, or strongly
//! coupled groups iterated together), in the order [`graph::analyse`] derives from the
//! connections and the models' feedthrough, with the checks that the plan can be stepped
//! (decimations, one source per input, algebraic loops inside a coupled group).

use super::{graph, AlgorithmConfig, AlgorithmError, ResolvedConnection};
use modeldesc::VarType;

/// Index in [`Plan::in_group`] of an instance that is in no strongly coupled group.
pub(super) const NO_GROUP: usize = usize::MAX;

/// A stepping unit: one instance, or a strongly coupled group.
#[derive(Debug)]
pub(super) struct PlanUnit {
    pub(super) members: Vec<usize>,
    /// `members[0]`, the one instance of a unit that is not a strongly coupled group.
    pub(super) lead: usize,
    pub(super) strong: bool,
    pub(super) decimation: u64,
}

/// The units in stepping order, and the strongly coupled group of each instance.
pub(super) struct Plan {
    pub(super) units: Vec<PlanUnit>,
    /// Per instance: the index of its strongly coupled unit, or [`NO_GROUP`].
    pub(super) in_group: Vec<usize>,
}

/// Refuse inputs the plan cannot be built from: counts that differ, a decimation 0, a
/// connection to an unknown instance or of Strings, an input with two sources.
pub(super) fn validate(
    names: &[String],
    mds: usize,
    decimation: &[u32],
    connections: &[ResolvedConnection],
) -> Result<(), AlgorithmError> {
    let n = names.len();
    if mds != n || decimation.len() != n {
        return Err(AlgorithmError::Config(
            "instances, descriptions and decimations differ in number".into(),
        ));
    }
    if let Some(i) = decimation.iter().position(|&d| d == 0) {
        return Err(AlgorithmError::Config(format!(
            "{}: decimation 0, at least 1 expected",
            names[i]
        )));
    }
    for c in connections {
        if c.from >= n || c.to >= n {
            return Err(AlgorithmError::Config(
                "connection to an unknown instance index".into(),
            ));
        }
        if c.ty == VarType::String {
            return Err(AlgorithmError::Config(format!(
                "connection {}.{} -> {}.{}: String connections are not supported",
                names[c.from], c.from_var, names[c.to], c.to_var
            )));
        }
    }
    // one source per input
    for (i, a) in connections.iter().enumerate() {
        if let Some(b) = connections[..i]
            .iter()
            .find(|b| b.to == a.to && b.ty == a.ty && b.to_vr == a.to_vr)
        {
            return Err(AlgorithmError::Config(format!(
                "input {}.{} is connected twice (from {}.{} and {}.{})",
                names[a.to], a.to_var, names[b.from], b.from_var, names[a.from], a.from_var
            )));
        }
    }
    Ok(())
}

/// Build the plan from the graph analysis: coupled components the configuration selects for
/// strong coupling become one unit (equal decimations required), every other instance is a
/// unit of its own. An algebraic loop not inside one strong unit is refused.
pub(super) fn build(
    config: &AlgorithmConfig,
    names: &[String],
    mds: &[&modeldesc::ModelDescription],
    decimation: &[u32],
    connections: &[ResolvedConnection],
) -> Result<Plan, AlgorithmError> {
    let name_refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let edges: Vec<graph::Edge> = connections
        .iter()
        .map(|c| graph::Edge {
            from: c.from,
            from_var: &c.from_var,
            to: c.to,
            to_var: &c.to_var,
        })
        .collect();
    let analysis = graph::analyse(&name_refs, mds, &edges);
    let sc = &config.strong_coupling;
    let group_selected = |members: &[usize]| -> bool {
        sc.enabled
            && (sc.instances.is_empty()
                || members
                    .iter()
                    .any(|&m| sc.instances.iter().any(|s| s == &names[m])))
    };
    let mut plan = Plan {
        units: Vec::new(),
        in_group: vec![NO_GROUP; names.len()],
    };
    for (ui, u) in analysis.order.iter().enumerate() {
        if u.coupled && group_selected(&u.members) {
            let d = group_decimation(names, &u.members, decimation)?;
            for &m in &u.members {
                plan.in_group[m] = ui;
            }
            plan.units.push(PlanUnit {
                members: u.members.clone(),
                lead: u.members.first().copied().unwrap_or(0),
                strong: true,
                decimation: d,
            });
        } else {
            for &m in &u.members {
                plan.units.push(PlanUnit {
                    members: vec![m],
                    lead: m,
                    strong: false,
                    decimation: decimation[m] as u64,
                });
            }
        }
    }
    for (vars, insts) in &analysis.algebraic_loops {
        let g = &plan.in_group;
        let covered = insts
            .iter()
            .all(|&i| g[i] != NO_GROUP && g[i] == g[insts[0]]);
        if !covered {
            return Err(AlgorithmError::AlgebraicLoop {
                variables: vars.clone(),
            });
        }
    }
    Ok(plan)
}

/// The one decimation of a strongly coupled group's members.
fn group_decimation(
    names: &[String],
    members: &[usize],
    decimation: &[u32],
) -> Result<u64, AlgorithmError> {
    let decs: Vec<u64> = members.iter().map(|&m| decimation[m] as u64).collect();
    if decs.iter().any(|&d| d != decs[0]) {
        return Err(AlgorithmError::Config(format!(
            "strongly coupled group {} has different decimations; they must be equal",
            members
                .iter()
                .map(|&m| names[m].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(decs[0])
}
