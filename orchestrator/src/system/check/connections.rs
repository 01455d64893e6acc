//! The connection rules: both ends name known instances and variables (through the declared
//! SSD connectors where there are some); an input is the end of at most one connection; the
//! start is an output (or parameter), the end a continuous or discrete input; both ends have
//! the same type, a linear transformation only on Reals, and Real ends the same unit.

use std::collections::BTreeMap;

use modeldesc::{Causality, ScalarVariable, VarType, Variability};

use super::super::error::ProblemKind;
use super::super::Connection;
use super::names::{causality_name, type_name, unit_str, units_agree, variability_name};
use super::{at, fmt_ep, Ctx};

/// Where each connected input got its first connection: (instance, variable) → where.
type FirstInto<'a> = BTreeMap<(&'a str, &'a str), Option<(String, usize)>>;

impl<'a> Ctx<'a> {
    /// Every connection of the system.
    pub(super) fn connections(&mut self) {
        let mut first_into = FirstInto::new();
        let sys = self.sys;
        for c in &sys.connections {
            let lo = self
                .detail
                .and_then(|d| d.connection(&c.from, &c.to))
                .map(|l| (l.file.clone(), l.line));
            let what = format!("connection {} -> {}", fmt_ep(&c.from), fmt_ep(&c.to));
            let ends = self.connection_ends(c, &lo, &what);
            self.connected_twice(c, &lo, &what, &mut first_into);
            let [Some(f), Some(t)] = ends else { continue };
            self.connection_causality(c, f, t, &lo, &what);
            self.connection_types(c, f, t, &lo, &what);
        }
    }

    /// The variables at the two ends, where the instances and variables are known.
    fn connection_ends(
        &mut self,
        c: &Connection,
        lo: &Option<(String, usize)>,
        what: &str,
    ) -> [Option<&'a ScalarVariable>; 2] {
        let mut ends: [Option<&'a ScalarVariable>; 2] = [None, None];
        for (i, e) in [&c.from, &c.to].into_iter().enumerate() {
            if !self.by_name.contains_key(e.instance.as_str()) {
                self.push(
                    ProblemKind::UnknownInstance,
                    at(lo),
                    format!("{what}: no instance {} in the system", e.instance),
                );
                continue;
            }
            if let Some(d) = self.detail {
                if d.declares_connectors.contains(&e.instance)
                    && !d
                        .connectors
                        .iter()
                        .any(|k| k.instance == e.instance && k.name == e.variable)
                {
                    self.push(
                        ProblemKind::UnknownVariable,
                        at(lo),
                        format!(
                            "{what}: {} is not among the <ssd:Connectors> of component {}",
                            fmt_ep(e),
                            e.instance
                        ),
                    );
                }
            }
            let Some(md) = self.md_of.get(e.instance.as_str()).copied() else {
                continue;
            };
            match md.variable(&e.variable) {
                Some(v) => ends[i] = Some(v),
                None => self.push(
                    ProblemKind::UnknownVariable,
                    at(lo),
                    format!(
                        "{what}: {} ({}) has no variable {}",
                        e.instance,
                        md.model_identifier(),
                        e.variable
                    ),
                ),
            }
        }
        ends
    }

    /// An input connected twice (counted even if the variable could not be looked up).
    fn connected_twice(
        &mut self,
        c: &'a Connection,
        lo: &Option<(String, usize)>,
        what: &str,
        first_into: &mut FirstInto<'a>,
    ) {
        if !self.by_name.contains_key(c.to.instance.as_str()) {
            return;
        }
        let key = (c.to.instance.as_str(), c.to.variable.as_str());
        let Some(first) = first_into.get(&key) else {
            first_into.insert(key, lo.clone());
            return;
        };
        let at_first = match first {
            Some((f, n)) if f == &self.file => format!(" (line {n})"),
            Some((f, n)) => format!(" ({f}:{n})"),
            None => String::new(),
        };
        self.push(
            ProblemKind::InputConnectedTwice,
            at(lo),
            format!("{what}: input {} is already connected{at_first}: expected at most one connection into an input", fmt_ep(&c.to)),
        );
    }

    /// The start is an output (or parameter), the end a continuous or discrete input.
    fn connection_causality(
        &mut self,
        c: &Connection,
        f: &ScalarVariable,
        t: &ScalarVariable,
        lo: &Option<(String, usize)>,
        what: &str,
    ) {
        if !matches!(
            f.causality,
            Causality::Output | Causality::Parameter | Causality::CalculatedParameter
        ) {
            let hint = if f.causality == Causality::Input && t.causality == Causality::Output {
                " (listed the other way round?)"
            } else {
                ""
            };
            self.push(
                ProblemKind::CausalityMismatch,
                at(lo),
                format!(
                    "{what}: {} is {}, expected an output (or parameter) at the start{hint}",
                    fmt_ep(&c.from),
                    causality_name(f.causality)
                ),
            );
        }
        if t.causality != Causality::Input {
            self.push(
                ProblemKind::CausalityMismatch,
                at(lo),
                format!(
                    "{what}: {} is {}, expected an input at the end",
                    fmt_ep(&c.to),
                    causality_name(t.causality)
                ),
            );
        } else if !matches!(
            t.variability,
            Variability::Continuous | Variability::Discrete
        ) {
            self.push(
                ProblemKind::VariabilityMismatch,
                at(lo),
                format!(
                    "{what}: input {} is {}, expected continuous or discrete",
                    fmt_ep(&c.to),
                    variability_name(t.variability)
                ),
            );
        }
    }

    /// Both ends have the same type; a linear transformation only on Reals; Real ends the
    /// same unit.
    fn connection_types(
        &mut self,
        c: &Connection,
        f: &ScalarVariable,
        t: &ScalarVariable,
        lo: &Option<(String, usize)>,
        what: &str,
    ) {
        let (tf, tt) = (f.kind.var_type(), t.kind.var_type());
        if tf != tt {
            self.push(
                ProblemKind::TypeMismatch,
                at(lo),
                format!(
                    "{what}: type {} expected by {}, found {} ({})",
                    type_name(tt),
                    fmt_ep(&c.to),
                    type_name(tf),
                    fmt_ep(&c.from)
                ),
            );
            return;
        }
        if tf != VarType::Real && (c.factor != 1.0 || c.offset != 0.0) {
            self.push(
                ProblemKind::TypeMismatch,
                at(lo),
                format!(
                    "{what}: a linear transformation needs Real ends, found {}",
                    type_name(tf)
                ),
            );
        }
        if tf == VarType::Real && !units_agree(f.kind.unit(), t.kind.unit()) {
            self.push(
                ProblemKind::UnitMismatch,
                at(lo),
                format!(
                    "{what}: unit {} expected by {}, found {} ({})",
                    unit_str(t.kind.unit()),
                    fmt_ep(&c.to),
                    unit_str(f.kind.unit()),
                    fmt_ep(&c.from)
                ),
            );
        }
    }
}
