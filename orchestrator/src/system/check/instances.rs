//! The instance rules: names are unique, decimations are ≥ 1, the base step is positive and
//! finite, and every instance has a model description.

use super::super::error::ProblemKind;
use super::{at, Ctx};

impl Ctx<'_> {
    /// Where instance `name` is declared (its first declaration).
    pub(super) fn comp_line(&self, name: &str) -> Option<(String, usize)> {
        self.detail
            .and_then(|d| d.component(name))
            .map(|l| (l.file.clone(), l.line))
    }

    /// The instance rules; fills [`Ctx::by_name`].
    pub(super) fn instances(&mut self) {
        let sys = self.sys;
        for (i, c) in sys.components.iter().enumerate() {
            let l = self.comp_line(&c.name);
            if self.by_name.insert(c.name.as_str(), i).is_some() {
                // The k-th declaration of this name is the k-th entry of that name in the Detail.
                let k = sys.components[..i]
                    .iter()
                    .filter(|o| o.name == c.name)
                    .count();
                let dl = self
                    .detail
                    .and_then(|d| d.components.iter().filter(|(n, _)| n == &c.name).nth(k))
                    .map(|(_, l)| (l.file.clone(), l.line))
                    .or(l.clone());
                self.push(
                    ProblemKind::DuplicateInstance,
                    at(&dl),
                    format!(
                        "instance {}: declared more than once (component #{} repeats the name)",
                        c.name,
                        i + 1
                    ),
                );
            }
            if c.decimation == 0 {
                self.push(
                    ProblemKind::BadStep,
                    at(&l),
                    format!(
                        "instance {}: decimation 0, expected an integer >= 1",
                        c.name
                    ),
                );
            }
        }
        if let Some(h) = sys.base_step {
            if !(h.is_finite() && h > 0.0) {
                self.push(
                    ProblemKind::BadStep,
                    None,
                    format!("base step {h} s: expected a positive finite step"),
                );
            }
        }
        for c in &sys.components {
            if !self.md_of.contains_key(c.name.as_str()) {
                let l = self.comp_line(&c.name);
                self.push(
                    ProblemKind::MissingModelDescription,
                    at(&l),
                    format!(
                        "instance {}: no model description given for {}",
                        c.name,
                        c.fmu.display()
                    ),
                );
            }
        }
    }
}
