//! The variable table of a model: each variable declared once, and everything else derived
//! from that one declaration.
//!
//! A model crate invokes [`variables!`](crate::variables) once. Each entry gives the
//! variable's type, Rust name, causality, variability and FMI name, then chained settings:
//! unit and display unit, start value, range, description, feedthrough dependencies, and (for
//! parameters) the field of the model's settings struct the value is read into. From that one
//! entry come
//!
//! * the value reference (`vr::NAME`, dense per type in declaration order, an array taking
//!   consecutive references),
//! * the `<ScalarVariable>` of `modelDescription.xml` ([`describe`]),
//! * parameter reading with range validation ([`read`]): a value outside the declared range is
//!   a [`ModelError::Error`] naming the variable, the range and the value found,
//! * a consistency test of the table itself ([`problems`], run as a generated `#[test]`).
//!
//! ```ignore
//! #[derive(Default)]
//! struct Settings { mass_kg: f64, mode: i32 }
//!
//! fmi2_export::variables! {
//!     fn table() -> [Settings];
//!     Real MASS: Parameter Fixed "mass" .unit("kg").start(4.66e6).above(0.0)
//!         .bind_f64(|s| &mut s.mass_kg).describe("Wreck mass");
//!     Integer MODE: Parameter Fixed "mode" .start(2).range(0.0, 2.0)
//!         .bind_i32(|s| &mut s.mode).describe("0 = locked, 1 = passive, 2 = active");
//!     Real HEAVE: Output Continuous "heave" .unit("m").depends_on(&[]).describe("Wreck heave");
//! }
//! ```
//!
//! A declarative macro rather than a derive: the table is data (a list of entries with a few
//! optional settings each), not a struct whose fields map one-to-one onto variables (arrays
//! such as `sling[i].tension`, calculated parameters and outputs computed from the state have
//! no field of their own). `macro_rules!` needs no proc-macro crate (no `syn`, no extra build
//! step for each FMU crate) and the entries stay ordinary Rust expressions that the compiler
//! checks in place, with errors pointing at the entry.

use crate::model::{ModelError, Values};
use modeldesc::{Builder, Causality, VarType, Variability};

/// Where a parameter's value goes in the model's settings struct `S`.
pub enum Bind<S> {
    Real(fn(&mut S) -> &mut f64),
    /// One element of a Real array, by 0-based index.
    RealAt(fn(&mut S, usize) -> Option<&mut f64>),
    Integer(fn(&mut S) -> &mut i32),
    Boolean(fn(&mut S) -> &mut bool),
    String(fn(&mut S) -> &mut String),
}

/// A start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(f64),
    /// One start value per array element.
    Reals(Vec<f64>),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

impl From<f64> for Start {
    fn from(v: f64) -> Self {
        Start::Real(v)
    }
}
impl From<i32> for Start {
    fn from(v: i32) -> Self {
        Start::Integer(v)
    }
}
impl From<bool> for Start {
    fn from(v: bool) -> Self {
        Start::Boolean(v)
    }
}
impl From<&'static str> for Start {
    fn from(v: &'static str) -> Self {
        Start::String(v)
    }
}
impl From<Vec<f64>> for Start {
    fn from(v: Vec<f64>) -> Self {
        Start::Reals(v)
    }
}

/// One declared variable (or array of variables).
pub struct Var<S> {
    pub ty: VarType,
    /// Number of elements: 1 for a scalar; an array's names are `name` with `{}` replaced by
    /// the 1-based element number.
    pub len: u32,
    /// Value reference of the (first) element.
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub start: Option<Start>,
    /// Inclusive bounds, written as `min` / `max` and checked by [`read`].
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Exclusive lower bound (checked by [`read`]; FMI's `min` is inclusive, so not written).
    pub above: Option<f64>,
    pub description: &'static str,
    /// Feedthrough dependencies of an output on inputs, by name (`&[]`: none). In an array's
    /// entry, `{}` in a name stands for the element's own number (`sling[{}].x_c`).
    pub depends_on: Option<&'static [&'static str]>,
    pub bind: Option<Bind<S>>,
}

impl<S> Var<S> {
    /// A variable with nothing but its identity set (the macro calls this).
    pub fn new(
        ty: VarType,
        len: u32,
        vr: u32,
        name: &'static str,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Var {
            ty,
            len,
            vr,
            name,
            causality,
            variability,
            unit: None,
            display_unit: None,
            start: None,
            min: None,
            max: None,
            above: None,
            description: "",
            depends_on: None,
            bind: None,
        }
    }
    pub fn unit(mut self, u: &'static str) -> Self {
        self.unit = Some(u);
        self
    }
    pub fn display_unit(mut self, u: &'static str) -> Self {
        self.display_unit = Some(u);
        self
    }
    pub fn start(mut self, s: impl Into<Start>) -> Self {
        self.start = Some(s.into());
        self
    }
    pub fn min(mut self, lo: f64) -> Self {
        self.min = Some(lo);
        self
    }
    pub fn max(mut self, hi: f64) -> Self {
        self.max = Some(hi);
        self
    }
    /// `lo <= value <= hi`.
    pub fn range(self, lo: f64, hi: f64) -> Self {
        self.min(lo).max(hi)
    }
    /// `value > lo`.
    pub fn above(mut self, lo: f64) -> Self {
        self.above = Some(lo);
        self
    }
    pub fn describe(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }
    pub fn depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.depends_on = Some(names);
        self
    }
    pub fn bind_f64(mut self, f: fn(&mut S) -> &mut f64) -> Self {
        self.bind = Some(Bind::Real(f));
        self
    }
    pub fn bind_f64_at(mut self, f: fn(&mut S, usize) -> Option<&mut f64>) -> Self {
        self.bind = Some(Bind::RealAt(f));
        self
    }
    pub fn bind_i32(mut self, f: fn(&mut S) -> &mut i32) -> Self {
        self.bind = Some(Bind::Integer(f));
        self
    }
    pub fn bind_bool(mut self, f: fn(&mut S) -> &mut bool) -> Self {
        self.bind = Some(Bind::Boolean(f));
        self
    }
    pub fn bind_string(mut self, f: fn(&mut S) -> &mut String) -> Self {
        self.bind = Some(Bind::String(f));
        self
    }

    /// FMI name of element `i` (0-based).
    pub fn element_name(&self, i: u32) -> String {
        if self.len == 1 && !self.name.contains("{}") {
            self.name.to_string()
        } else {
            self.name.replace("{}", &(i + 1).to_string())
        }
    }
}

/// Value reference of entry `index` of a table whose entries have these (type, length): the
/// sum of the lengths of the earlier entries of the same type. Evaluated at compile time by
/// [`variables!`](crate::variables).
// Indexing in a const fn: evaluated by the compiler for each `vr` constant, so an index out of
// bounds is a compile error, never a run-time panic; both indices are checked first anyway.
#[allow(clippy::indexing_slicing)]
pub const fn value_reference(shape: &[(VarType, u32)], index: usize) -> u32 {
    if index >= shape.len() {
        return u32::MAX;
    }
    let own = shape[index].0 as u8;
    let mut vr = 0;
    let mut i = 0;
    while i < index {
        if shape[i].0 as u8 == own {
            vr += shape[i].1;
        }
        i += 1;
    }
    vr
}

/// Declare every variable of `vars` in `b`, in table order.
pub fn describe<S>(b: &mut Builder, vars: &[Var<S>]) {
    for v in vars {
        for i in 0..v.len {
            declare(b, v, i);
        }
    }
}

fn declare<S>(b: &mut Builder, v: &Var<S>, i: u32) {
    let name = v.element_name(i);
    let vr = v.vr + i;
    let mut m = match v.ty {
        VarType::Real => b.real(vr, &name, v.causality, v.variability),
        VarType::Integer => b.integer(vr, &name, v.causality, v.variability),
        VarType::Boolean => b.boolean(vr, &name, v.causality, v.variability),
        VarType::String => b.string(vr, &name, v.causality, v.variability),
    };
    if let Some(u) = v.unit {
        m = m.unit(u);
    }
    if let Some(u) = v.display_unit {
        m = m.display_unit(u);
    }
    m = match &v.start {
        Some(Start::Real(x)) => m.start(*x),
        Some(Start::Reals(xs)) => match xs.get(i as usize) {
            Some(x) => m.start(*x),
            None => m,
        },
        Some(Start::Integer(x)) => m.start_int(*x),
        Some(Start::Boolean(x)) => m.start_bool(*x),
        Some(Start::String(x)) => m.start_str(x),
        None => m,
    };
    if let Some(lo) = v.min {
        m = m.min(lo);
    }
    if let Some(hi) = v.max {
        m = m.max(hi);
    }
    if !v.description.is_empty() {
        m = m.describe(v.description);
    }
    if let Some(d) = v.depends_on {
        let own = (i + 1).to_string();
        let d: Vec<String> = d.iter().map(|n| n.replace("{}", &own)).collect();
        let d: Vec<&str> = d.iter().map(String::as_str).collect();
        m.depends_on(&d);
    }
}

/// Read every bound variable of `vars` from `values` into `into`, checking each value against
/// its declared range (and, for Reals, that it is finite).
pub fn read<S>(vars: &[Var<S>], values: &Values, into: &mut S) -> Result<(), ModelError> {
    for v in vars {
        let Some(bind) = &v.bind else { continue };
        for i in 0..v.len {
            read_one(v, bind, i, values, into)?;
        }
    }
    Ok(())
}

fn read_one<S>(
    v: &Var<S>,
    bind: &Bind<S>,
    i: u32,
    values: &Values,
    into: &mut S,
) -> Result<(), ModelError> {
    let vr = v.vr + i;
    match bind {
        Bind::Real(f) => *f(into) = checked(v, i, values.real(vr))?,
        Bind::RealAt(f) => {
            let x = checked(v, i, values.real(vr))?;
            if let Some(slot) = f(into, i as usize) {
                *slot = x;
            }
        }
        Bind::Integer(f) => {
            let x = values.integer(vr);
            checked(v, i, f64::from(x))?;
            *f(into) = x;
        }
        Bind::Boolean(f) => *f(into) = values.boolean(vr),
        Bind::String(f) => *f(into) = values.string(vr).to_string(),
    }
    Ok(())
}

/// `x` if it is finite and within the declared bounds of `v`, else the error naming them.
pub fn checked<S>(v: &Var<S>, i: u32, x: f64) -> Result<f64, ModelError> {
    let lo_ok = v.min.is_none_or(|lo| x >= lo) && v.above.is_none_or(|lo| x > lo);
    let hi_ok = v.max.is_none_or(|hi| x <= hi);
    if x.is_finite() && lo_ok && hi_ok {
        return Ok(x);
    }
    let name = v.element_name(i);
    let unit = v.unit.map(|u| format!(" {u}")).unwrap_or_default();
    let what = match (v.min, v.above, v.max) {
        (Some(lo), _, Some(hi)) => format!("{lo} <= {name} <= {hi}{unit}"),
        (None, Some(lo), Some(hi)) => format!("{lo} < {name} <= {hi}{unit}"),
        (Some(lo), _, None) => format!("{name} >= {lo}{unit}"),
        (None, Some(lo), None) => format!("{name} > {lo}{unit}"),
        (None, None, Some(hi)) => format!("{name} <= {hi}{unit}"),
        (None, None, None) => format!("a finite value{unit}"),
    };
    Err(ModelError::Error(format!(
        "{name}: expected {what}, found {x}"
    )))
}

/// What is wrong with a table: a start value, bound or binding that does not fit the type, a
/// duplicate name, a range that excludes the start value. Empty for a consistent table.
pub fn problems<S>(vars: &[Var<S>]) -> Vec<String> {
    let mut out = Vec::new();
    let mut names = std::collections::BTreeSet::new();
    for v in vars {
        for i in 0..v.len {
            if !names.insert(v.element_name(i)) {
                out.push(format!("{}: declared twice", v.element_name(i)));
            }
        }
        out.extend(kind_problems(v).map(|p| format!("{}: {p}", v.name)));
        if let Some(p) = start_out_of_range(v) {
            out.push(format!("{}: {p}", v.name));
        }
    }
    out
}

fn kind_problems<S>(v: &Var<S>) -> impl Iterator<Item = &'static str> {
    let start_ok = match (&v.start, v.ty) {
        (None, _) => true,
        (Some(Start::Real(_)), VarType::Real) => true,
        (Some(Start::Reals(xs)), VarType::Real) => xs.len() == v.len as usize,
        (Some(Start::Integer(_)), VarType::Integer) => true,
        (Some(Start::Boolean(_)), VarType::Boolean) => true,
        (Some(Start::String(_)), VarType::String) => true,
        _ => false,
    };
    let bind_ok = match (&v.bind, v.ty) {
        (None, _) => true,
        (Some(Bind::Real(_)), VarType::Real) => v.len == 1,
        (Some(Bind::RealAt(_)), VarType::Real) => true,
        (Some(Bind::Integer(_)), VarType::Integer) => v.len == 1,
        (Some(Bind::Boolean(_)), VarType::Boolean) => v.len == 1,
        (Some(Bind::String(_)), VarType::String) => v.len == 1,
        _ => false,
    };
    let bounds_ok = matches!(v.ty, VarType::Real | VarType::Integer)
        || (v.min.is_none() && v.max.is_none() && v.above.is_none());
    let units_ok = v.ty == VarType::Real || (v.unit.is_none() && v.display_unit.is_none());
    [
        (
            start_ok,
            "start value does not fit the type or the array length",
        ),
        (bind_ok, "binding does not fit the type or the array length"),
        (
            bounds_ok,
            "bounds on a variable that is neither Real nor Integer",
        ),
        (units_ok, "unit on a variable that is not Real"),
    ]
    .into_iter()
    .filter(|(ok, _)| !ok)
    .map(|(_, p)| p)
}

fn start_out_of_range<S>(v: &Var<S>) -> Option<String> {
    let starts: Vec<f64> = match &v.start {
        Some(Start::Real(x)) => vec![*x],
        Some(Start::Reals(xs)) => xs.clone(),
        Some(Start::Integer(x)) => vec![f64::from(*x)],
        _ => return None,
    };
    starts
        .iter()
        .zip(0..)
        .find_map(|(x, i)| checked(v, i, *x).err())
        .map(|e| format!("start value out of its own range ({e})"))
}

/// Declare a model's variable table: `vr::NAME` constants, and a function returning the table
/// (built once). See [the module documentation](crate::table).
///
/// Header: `fn table() -> [Settings] { let d = Defaults::new(); };` (the `let` block is
/// optional; its bindings are in scope in every entry, e.g. defaults of the model's structs).
/// Entry: `Type NAME[len]?: Causality Variability "fmi_name" .setting(..)* ;` with `Type` one
/// of `Real`, `Integer`, `Boolean`, `String` and the settings the methods of [`Var`].
/// Also emits a `#[test]` that the table is consistent ([`problems`]).
#[macro_export]
macro_rules! variables {
    (
        $vis:vis fn $table:ident() -> [$S:ty] $( { $( let $p:pat = $e:expr ; )* } )? ;
        $(
            $(#[doc = $doc:literal])*
            $ty:ident $NAME:ident $([$len:expr])? : $caus:ident $varia:ident $name:literal
                $( . $m:ident ( $($a:expr),* ) )* ;
        )*
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[derive(Clone, Copy)]
        #[repr(usize)]
        enum __VarIndex { $( $NAME, )* }

        const __VAR_SHAPE: &[($crate::table::__VarType, u32)] = &[
            $( ($crate::table::__VarType::$ty, $crate::variables!(@len $($len)?)), )*
        ];

        /// Value references, dense per type in table order (an array: its first element).
        pub mod vr {
            $(
                $(#[doc = $doc])*
                pub const $NAME: u32 =
                    $crate::table::value_reference(super::__VAR_SHAPE, super::__VarIndex::$NAME as usize);
            )*
        }

        /// The variable table (built on first use).
        $vis fn $table() -> &'static [$crate::table::Var<$S>] {
            static TABLE: ::std::sync::OnceLock<::std::vec::Vec<$crate::table::Var<$S>>> =
                ::std::sync::OnceLock::new();
            TABLE.get_or_init(|| {
                $( $( let $p = $e; )* )?
                ::std::vec![
                    $(
                        $crate::table::Var::<$S>::new(
                            $crate::table::__VarType::$ty,
                            $crate::variables!(@len $($len)?),
                            vr::$NAME,
                            $name,
                            $crate::table::__Causality::$caus,
                            $crate::table::__Variability::$varia,
                        ) $( .$m( $($a),* ) )*,
                    )*
                ]
            })
        }

        #[cfg(test)]
        #[test]
        fn variable_table_is_consistent() {
            let p = $crate::table::problems($table());
            assert!(p.is_empty(), "{p:#?}");
        }
    };
    (@len) => { 1u32 };
    (@len $len:expr) => { ($len) as u32 };
}

#[doc(hidden)]
pub use modeldesc::{Causality as __Causality, VarType as __VarType, Variability as __Variability};

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Settings {
        mass_kg: f64,
        mode: i32,
        xs: [f64; 3],
    }

    crate::variables! {
        fn table() -> [Settings] { let m0 = 4.66e6; };
        Real MASS: Parameter Fixed "mass" .unit("kg").start(m0).above(0.0)
            .bind_f64(|s| &mut s.mass_kg).describe("Wreck mass");
        Integer MODE: Parameter Fixed "mode" .start(2).range(0.0, 2.0)
            .bind_i32(|s| &mut s.mode).describe("mode");
        Real XS[3]: Parameter Fixed "x[{}]" .unit("m").start(vec![1.0, 2.0, 3.0])
            .bind_f64_at(|s, i| s.xs.get_mut(i));
        Real HEAVE: Output Continuous "heave" .unit("m").depends_on(&[]);
        Boolean FLAG: Output Discrete "flag";
        Real YS[2]: Output Continuous "y[{}]" .depends_on(&["heave", "x[{}]"]);
    }

    fn values() -> Values {
        let mut b = Builder::new("t", "t");
        describe(&mut b, table());
        Values::from_description(&b.finish())
    }

    #[test]
    fn value_references_are_dense_per_type_in_table_order() {
        assert_eq!((vr::MASS, vr::XS, vr::HEAVE, vr::YS), (0, 1, 4, 5));
        assert_eq!((vr::MODE, vr::FLAG), (0, 0));
    }

    #[test]
    fn description_names_array_elements_from_one() {
        let mut b = Builder::new("t", "t");
        describe(&mut b, table());
        let md = b.finish();
        let names: Vec<_> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            ["mass", "mode", "x[1]", "x[2]", "x[3]", "heave", "flag", "y[1]", "y[2]"]
        );
        assert_eq!(md.variable("x[3]").map(|v| v.value_reference), Some(3));
    }

    #[test]
    fn array_dependencies_name_the_same_element() {
        let mut b = Builder::new("t", "t");
        describe(&mut b, table());
        let md = b.finish();
        let deps = |n: &str| md.variable(n).and_then(|v| v.dependencies.clone());
        assert_eq!(
            deps("y[2]"),
            Some(vec!["heave".to_string(), "x[2]".to_string()])
        );
        assert_eq!(deps("heave"), Some(vec![]));
    }

    #[test]
    fn read_fills_the_bound_fields() {
        let mut v = values();
        v.set_real(vr::XS + 2, 7.5);
        let mut s = Settings::default();
        read(table(), &v, &mut s).unwrap();
        assert_eq!((s.mass_kg, s.mode, s.xs), (4.66e6, 2, [1.0, 2.0, 7.5]));
    }

    #[test]
    fn out_of_range_values_are_errors_naming_variable_range_and_value() {
        let mut v = values();
        v.set_integer(vr::MODE, 7);
        let e = read(table(), &v, &mut Settings::default()).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error("mode: expected 0 <= mode <= 2, found 7".into())
        );
        let mut v = values();
        v.set_real(vr::MASS, 0.0);
        let e = read(table(), &v, &mut Settings::default()).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error("mass: expected mass > 0 kg, found 0".into())
        );
        let mut v = values();
        v.set_real(vr::XS + 1, f64::NAN);
        let e = read(table(), &v, &mut Settings::default()).unwrap_err();
        assert_eq!(
            e,
            ModelError::Error("x[2]: expected a finite value m, found NaN".into())
        );
    }

    #[test]
    fn problems_finds_a_start_of_the_wrong_type_and_one_out_of_range() {
        let bad: Vec<Var<Settings>> = vec![
            Var::new(
                VarType::Integer,
                1,
                0,
                "n",
                Causality::Parameter,
                Variability::Fixed,
            )
            .start(1.5),
            Var::new(
                VarType::Real,
                1,
                0,
                "r",
                Causality::Parameter,
                Variability::Fixed,
            )
            .start(3.0)
            .range(0.0, 1.0),
        ];
        let p = problems(&bad);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(p[0].starts_with("n: start value does not fit"));
        assert!(p[1].starts_with("r: start value out of its own range"));
    }
}
