//! Stepping order and algebraic loops, derived from the connections and each model's
//! `<ModelStructure>` feedthrough ([`ModelDescription::output_depends_on`]).
//!
//! * **Variable graph**: a node per connected variable; an edge per connection
//!   (output → input) and, inside an instance, input → output where the output depends
//!   directly on the input. A cycle here is an **algebraic loop**: values that must be
//!   consistent at the same instant.
//! * **Instance graph**: an edge A → B per connection from A to B. Its strongly connected
//!   components (SCCs) are the coupled groups; the condensation is stepped in topological
//!   order (Gauss–Seidel). Inside an SCC, an edge A → B is *strong* when the input it feeds
//!   passes straight through B to a connected output (stepping A first removes a lag that
//!   would otherwise propagate instantly), *weak* otherwise. Members are ordered by Kahn's
//!   algorithm on strong edges, ties broken by fewest incoming weak edges from members not yet
//!   placed, then by declaration order — deterministic. For SAHC ↔ wreck (the wreck's sling
//!   tension depends directly on the sling-top displacement, the SAHC's displacement is a
//!   state) this puts the SAHC first, as the stability analysis recommends.

use modeldesc::ModelDescription;

/// A connection between two instances by index and variable name.
#[derive(Debug, Clone)]
pub struct Edge<'a> {
    pub from: usize,
    pub from_var: &'a str,
    pub to: usize,
    pub to_var: &'a str,
}

/// One unit of the stepping order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unit {
    /// Members in stepping order (one instance, or a coupled SCC).
    pub members: Vec<usize>,
    /// True when the members form a cycle of connections (SCC of size > 1 or a self-loop).
    pub coupled: bool,
}

/// Result of the analysis.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub order: Vec<Unit>,
    /// Algebraic loops: each a cycle of `instance.variable` names, and the instances involved.
    pub algebraic_loops: Vec<(Vec<String>, Vec<usize>)>,
}

/// Tarjan's SCC algorithm (iterative); components are returned in reverse topological order.
fn tarjan(n: usize, adj: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0usize; n];
    let mut on = vec![false; n];
    let mut stack = Vec::new();
    let mut comps = Vec::new();
    let mut next = 0usize;
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on[root] = true;
        while let Some(&mut (v, ref mut ei)) = call.last_mut() {
            if let Some(&w) = adj[v].get(*ei) {
                *ei += 1;
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on[w] = true;
                    call.push((w, 0));
                } else if on[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                call.pop();
                if let Some(&(p, _)) = call.last() {
                    low[p] = low[p].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut comp = Vec::new();
                    while let Some(w) = stack.pop() {
                        on[w] = false;
                        comp.push(w);
                        if w == v {
                            break;
                        }
                    }
                    comp.sort_unstable();
                    comps.push(comp);
                }
            }
        }
    }
    comps
}

/// Find one cycle through `start` inside the node set `allowed` (BFS back to start).
fn cycle_through(start: usize, adj: &[Vec<usize>], allowed: &[bool]) -> Vec<usize> {
    let n = adj.len();
    let mut prev = vec![usize::MAX; n];
    let mut queue = std::collections::VecDeque::new();
    for &w in &adj[start] {
        if allowed[w] && prev[w] == usize::MAX {
            prev[w] = start;
            queue.push_back(w);
        }
    }
    while let Some(v) = queue.pop_front() {
        if v == start {
            let mut path = vec![start];
            let mut c = prev[start];
            while c != start && c != usize::MAX {
                path.push(c);
                c = prev[c];
            }
            path.reverse();
            // path ends at start's predecessor; rotate so it starts at start
            let mut out = vec![start];
            out.extend(path.into_iter().filter(|&x| x != start));
            return out;
        }
        for &w in &adj[v] {
            if allowed[w] && prev[w] == usize::MAX {
                prev[w] = v;
                queue.push_back(w);
            }
        }
    }
    vec![start]
}

/// A variable node: the instance index and the variable name.
type VarNode = (usize, String);

/// Index of the node for `inst.var` in `vnodes`, appending it when new.
fn var_node(inst: usize, var: &str, vnodes: &mut Vec<VarNode>) -> usize {
    if let Some(p) = vnodes.iter().position(|(i, v)| *i == inst && v == var) {
        p
    } else {
        vnodes.push((inst, var.to_string()));
        vnodes.len() - 1
    }
}

/// Variable nodes for every connected variable, in first-seen order, and one edge per
/// connection (output node → input node).
fn connection_edges(edges: &[Edge]) -> (Vec<VarNode>, Vec<(usize, usize)>) {
    let mut vn: Vec<VarNode> = Vec::new();
    let mut vedges: Vec<(usize, usize)> = Vec::new();
    for e in edges {
        let a = var_node(e.from, e.from_var, &mut vn);
        let b = var_node(e.to, e.to_var, &mut vn);
        vedges.push((a, b));
    }
    (vn, vedges)
}

/// Edges inside an instance: connected input → connected output of the same instance where
/// the output depends directly on the input.
fn feedthrough_edges(
    mds: &[&ModelDescription],
    edges: &[Edge],
    vn: &[VarNode],
) -> Vec<(usize, usize)> {
    let inputs: Vec<usize> = (0..vn.len())
        .filter(|&k| edges.iter().any(|e| e.to == vn[k].0 && e.to_var == vn[k].1))
        .collect();
    let outputs: Vec<usize> = (0..vn.len())
        .filter(|&k| {
            edges
                .iter()
                .any(|e| e.from == vn[k].0 && e.from_var == vn[k].1)
        })
        .collect();
    let mut out = Vec::new();
    for &u in &inputs {
        for &y in &outputs {
            if vn[u].0 == vn[y].0 {
                if let Some(md) = mds.get(vn[u].0) {
                    if md.output_depends_on(&vn[y].1, &vn[u].1) {
                        out.push((u, y));
                    }
                }
            }
        }
    }
    out
}

/// Adjacency lists over `n` nodes from an edge list, duplicate edges dropped, first-seen order.
fn adjacency(n: usize, pairs: &[(usize, usize)]) -> Vec<Vec<usize>> {
    let mut adj = vec![Vec::new(); n];
    for &(a, b) in pairs {
        if !adj[a].contains(&b) {
            adj[a].push(b);
        }
    }
    adj
}

/// The variable graph: its nodes and adjacency (connections, then feedthrough inside instances).
fn variable_graph(mds: &[&ModelDescription], edges: &[Edge]) -> (Vec<VarNode>, Vec<Vec<usize>>) {
    let (vn, mut vedges) = connection_edges(edges);
    vedges.extend(feedthrough_edges(mds, edges, &vn));
    let vadj = adjacency(vn.len(), &vedges);
    (vn, vadj)
}

/// Algebraic loops of the variable graph: one cycle of `instance.variable` names (closed by
/// repeating its first name) per cyclic SCC, with the instances involved; sorted by the names.
fn algebraic_loops(
    names: &[&str],
    vn: &[VarNode],
    vadj: &[Vec<usize>],
) -> Vec<(Vec<String>, Vec<usize>)> {
    let mut loops = Vec::new();
    for comp in tarjan(vn.len(), vadj) {
        let self_loop = comp.len() == 1 && vadj[comp[0]].contains(&comp[0]);
        if comp.len() > 1 || self_loop {
            let mut allowed = vec![false; vn.len()];
            for &c in &comp {
                allowed[c] = true;
            }
            let cyc = cycle_through(comp[0], vadj, &allowed);
            let mut vars: Vec<String> = cyc
                .iter()
                .map(|&k| format!("{}.{}", names.get(vn[k].0).copied().unwrap_or("?"), vn[k].1))
                .collect();
            if let Some(first) = vars.first().cloned() {
                vars.push(first);
            }
            let mut insts: Vec<usize> = comp.iter().map(|&k| vn[k].0).collect();
            insts.sort_unstable();
            insts.dedup();
            loops.push((vars, insts));
        }
    }
    loops.sort_by(|a, b| a.0.cmp(&b.0));
    loops
}

/// The instance graph over `ni` instances: adjacency (an edge per connected pair) and which
/// instances connect to themselves.
fn instance_graph(ni: usize, edges: &[Edge]) -> (Vec<Vec<usize>>, Vec<bool>) {
    let mut iadj = vec![Vec::new(); ni];
    let mut self_loop = vec![false; ni];
    for e in edges {
        if e.from == e.to {
            self_loop[e.from] = true;
        }
        if e.from < ni && e.to < ni && !iadj[e.from].contains(&e.to) {
            iadj[e.from].push(e.to);
        }
    }
    (iadj, self_loop)
}

/// Topological order of the condensation of `iadj` into `comps` (Kahn's algorithm, the ready
/// component with the smallest member index first); indices into `comps`.
fn condensation_order(iadj: &[Vec<usize>], comps: &[Vec<usize>]) -> Vec<usize> {
    let ni = iadj.len();
    let mut comp_of = vec![0usize; ni];
    for (c, m) in comps.iter().enumerate() {
        for &i in m {
            comp_of[i] = c;
        }
    }
    let nc = comps.len();
    let mut indeg = vec![0usize; nc];
    let mut cadj = vec![Vec::new(); nc];
    for a in 0..ni {
        for &b in &iadj[a] {
            let (ca, cb) = (comp_of[a], comp_of[b]);
            if ca != cb && !cadj[ca].contains(&cb) {
                cadj[ca].push(cb);
                indeg[cb] += 1;
            }
        }
    }
    let mut done = vec![false; nc];
    let mut corder = Vec::with_capacity(nc);
    for _ in 0..nc {
        let next = (0..nc)
            .filter(|&c| !done[c] && indeg[c] == 0)
            .min_by_key(|&c| comps[c][0]);
        let Some(c) = next else { break };
        done[c] = true;
        corder.push(c);
        for &d in &cadj[c] {
            indeg[d] -= 1;
        }
    }
    corder
}

/// True when the edge A → B is strong: an input of B fed from A passes straight through B
/// to one of B's connected outputs.
fn is_strong(mds: &[&ModelDescription], edges: &[Edge], a: usize, b: usize) -> bool {
    edges.iter().any(|e| {
        e.from == a
            && e.to == b
            && edges.iter().any(|o| {
                o.from == b
                    && mds
                        .get(b)
                        .is_some_and(|md| md.output_depends_on(o.from_var, e.to_var))
            })
    })
}

/// Stepping order of one SCC's `members`: repeatedly place the member with the fewest strong,
/// then weak, incoming edges from members not yet placed, then the lowest index.
fn order_members(
    members: &[usize],
    iadj: &[Vec<usize>],
    strong: impl Fn(usize, usize) -> bool,
) -> Vec<usize> {
    let mut placed: Vec<usize> = Vec::new();
    let mut left: Vec<usize> = members.to_vec();
    while !left.is_empty() {
        let score = |x: usize| -> (usize, usize, usize) {
            let strong_in = left.iter().filter(|&&y| y != x && strong(y, x)).count();
            let weak_in = left
                .iter()
                .filter(|&&y| y != x && iadj[y].contains(&x))
                .count();
            (strong_in, weak_in, x)
        };
        let best = left
            .iter()
            .copied()
            .min_by_key(|&x| score(x))
            .unwrap_or(left[0]);
        placed.push(best);
        left.retain(|&x| x != best);
    }
    placed
}

/// Analyse `edges` between `mds.len()` instances called `names`.
pub fn analyse(names: &[&str], mds: &[&ModelDescription], edges: &[Edge]) -> Analysis {
    let (vn, vadj) = variable_graph(mds, edges);
    let algebraic_loops = algebraic_loops(names, &vn, &vadj);

    let (iadj, self_loop) = instance_graph(mds.len(), edges);
    let comps = tarjan(mds.len(), &iadj);
    let strong = |a: usize, b: usize| is_strong(mds, edges, a, b);
    let order = condensation_order(&iadj, &comps)
        .into_iter()
        .map(|c| {
            let members = &comps[c];
            Unit {
                members: order_members(members, &iadj, strong),
                coupled: members.len() > 1 || self_loop[members[0]],
            }
        })
        .collect();
    Analysis {
        order,
        algebraic_loops,
    }
}
