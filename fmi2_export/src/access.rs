//! The per-call checks of `fmi2Set*` / `fmi2Get*` as a table: for each value reference of a
//! type, whether a variable has it, whether it may be set before and after initialization,
//! and its declared range, computed once per model type. A call whose values all pass these
//! O(1) checks needs nothing else; any other call takes the full path of [`crate::abi`], which
//! names the variable and the rule (so the table decides only that nothing is wrong).

use modeldesc::{Causality, ModelDescription, VarKind, Variability};

/// What the set and get path needs to know of one value reference of one type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Access {
    /// A variable of this type has this value reference.
    pub known: bool,
    /// It may be set outside StepComplete: an input or parameter, not a constant.
    pub settable: bool,
    /// It may be set in StepComplete as well: an input or a tunable parameter.
    pub settable_after_init: bool,
    /// It is a parameter (a value out of range is an error, for an input a warning).
    pub parameter: bool,
    /// Declared minimum (Real, or Integer as f64); −∞ when there is none.
    pub min: f64,
    /// Declared maximum; +∞ when there is none.
    pub max: f64,
}

impl Access {
    /// No variable at this value reference.
    pub const UNKNOWN: Access = Access {
        known: false,
        settable: false,
        settable_after_init: false,
        parameter: false,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };

    /// The entry of variable `v`.
    pub fn of(v: &modeldesc::ScalarVariable) -> Access {
        let settable = matches!(v.causality, Causality::Input | Causality::Parameter)
            && v.variability != Variability::Constant;
        let parameter = v.causality == Causality::Parameter;
        let (min, max) = match &v.kind {
            VarKind::Real { min, max, .. } => (*min, *max),
            VarKind::Integer { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
            _ => (None, None),
        };
        Access {
            known: true,
            settable,
            settable_after_init: settable && !(parameter && v.variability != Variability::Tunable),
            parameter,
            min: min.unwrap_or(f64::NEG_INFINITY),
            max: max.unwrap_or(f64::INFINITY),
        }
    }

    /// May this value reference take `x` now (`after_init`: the instance is in
    /// StepComplete) with no error and no warning? `x` as f64 (Integer values convert
    /// exactly); a NaN compares as the full path's range check does (never out of range).
    #[inline]
    pub fn takes(&self, x: f64, after_init: bool) -> bool {
        let may = if after_init {
            self.settable_after_init
        } else {
            self.settable
        };
        may && !(x < self.min) && !(x > self.max)
    }
}

/// The table of one type: entry `vr` for each value reference up to the largest declared.
pub fn table(md: &ModelDescription, index: &[Option<usize>]) -> Vec<Access> {
    index
        .iter()
        .map(|i| {
            i.and_then(|i| md.variables.get(i))
                .map(Access::of)
                .unwrap_or(Access::UNKNOWN)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use modeldesc::builder::Builder;
    use modeldesc::{Causality as C, VarType, Variability as V};

    fn described() -> crate::describe::Described {
        let mut b = Builder::new("access_test", "access table test");
        b.real(0, "u", C::Input, V::Continuous).min(-1.0).max(2.0);
        b.real(1, "k", C::Parameter, V::Fixed).min(0.0);
        b.real(2, "g", C::Parameter, V::Tunable);
        b.real(3, "y", C::Output, V::Continuous);
        b.real(5, "c", C::Parameter, V::Constant);
        b.integer(0, "n", C::Input, V::Discrete).min(1.0).max(3.0);
        crate::describe::Described::new(b.finish())
    }

    fn takes(t: VarType, vr: u32, x: f64, after_init: bool) -> bool {
        let d = described();
        d.access(t)
            .get(vr as usize)
            .is_some_and(|a| a.takes(x, after_init))
    }

    #[test]
    fn values_inside_the_declared_range_of_an_input_are_taken() {
        assert!(takes(VarType::Real, 0, -1.0, true));
        assert!(takes(VarType::Real, 0, 2.0, true));
        assert!(takes(VarType::Integer, 0, 3.0, false));
    }

    #[test]
    fn values_outside_the_declared_range_go_to_the_full_check() {
        assert!(!takes(VarType::Real, 0, 2.5, true));
        assert!(!takes(VarType::Real, 1, -0.1, false));
        assert!(!takes(VarType::Integer, 0, 0.0, false));
    }

    #[test]
    fn a_fixed_parameter_is_taken_only_before_initialization_ends() {
        assert!(takes(VarType::Real, 1, 1.0, false));
        assert!(!takes(VarType::Real, 1, 1.0, true));
        assert!(takes(VarType::Real, 2, 1.0, true));
    }

    #[test]
    fn outputs_constants_and_unknown_references_are_never_taken() {
        assert!(!takes(VarType::Real, 3, 0.0, false));
        assert!(!takes(VarType::Real, 5, 0.0, false));
        assert!(!takes(VarType::Real, 4, 0.0, false));
        assert!(!takes(VarType::Real, 99, 0.0, false));
        assert!(!takes(VarType::Boolean, 0, 0.0, false));
        let d = described();
        assert!(d.access(VarType::Real).get(3).is_some_and(|a| a.known));
        assert!(d.access(VarType::Real).get(4).is_some_and(|a| !a.known));
    }
}
