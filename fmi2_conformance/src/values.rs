//! Reading and setting single variables by type, every value of an instance, and a run of
//! steps at `k*h`.

use crate::harness::Harness;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::Model;
use modeldesc::{Causality, VarKind, VarType, Variability};
use std::ffi::CStr;
use std::ptr::null;

/// A fresh value for a Set of type `t` that cannot fail on range (used where the point is a
/// different check).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Val {
    R(f64),
    I(i32),
    B(bool),
    S(&'static CStr),
}

impl<M: Model> Harness<M> {
    /// Set one variable of type `t`.
    pub(crate) unsafe fn set1(&self, c: fmi2Component, t: VarType, vr: u32, v: Val) -> fmi2Status {
        let vrs = [vr];
        unsafe {
            match (t, v) {
                (VarType::Real, Val::R(x)) => abi::set_real::<M>(c, vrs.as_ptr(), 1, &x),
                (VarType::Integer, Val::I(x)) => abi::set_integer::<M>(c, vrs.as_ptr(), 1, &x),
                (VarType::Boolean, Val::B(x)) => {
                    let b = if x { fmi2True } else { fmi2False };
                    abi::set_boolean::<M>(c, vrs.as_ptr(), 1, &b)
                }
                (VarType::String, Val::S(x)) => {
                    let p = x.as_ptr();
                    abi::set_string::<M>(c, vrs.as_ptr(), 1, &p)
                }
                (VarType::Real, _) => abi::set_real::<M>(c, vrs.as_ptr(), 1, &0.0),
                (VarType::Integer, _) => abi::set_integer::<M>(c, vrs.as_ptr(), 1, &0),
                (VarType::Boolean, _) => abi::set_boolean::<M>(c, vrs.as_ptr(), 1, &fmi2False),
                (VarType::String, _) => {
                    let p = c"x".as_ptr();
                    abi::set_string::<M>(c, vrs.as_ptr(), 1, &p)
                }
            }
        }
    }

    /// Get one variable of type `t` as text (Reals as exact bit patterns).
    pub(crate) unsafe fn get1(
        &self,
        c: fmi2Component,
        t: VarType,
        vr: u32,
    ) -> (fmi2Status, String) {
        let vrs = [vr];
        unsafe {
            match t {
                VarType::Real => {
                    let mut x = 0.0;
                    let s = abi::get_real::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, format!("{x:e}#{:016x}", x.to_bits()))
                }
                VarType::Integer => {
                    let mut x = 0;
                    let s = abi::get_integer::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, x.to_string())
                }
                VarType::Boolean => {
                    let mut x = 0;
                    let s = abi::get_boolean::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, x.to_string())
                }
                VarType::String => {
                    let mut x: fmi2String = null();
                    let s = abi::get_string::<M>(c, vrs.as_ptr(), 1, &mut x);
                    let t = if x.is_null() {
                        "<null>".into()
                    } else {
                        CStr::from_ptr(x).to_string_lossy().into_owned()
                    };
                    (s, t)
                }
            }
        }
    }

    /// Every variable's value, in declaration order.
    pub(crate) fn all_values(&self, c: fmi2Component) -> Vec<(String, String)> {
        self.desc
            .md
            .variables
            .iter()
            .map(|v| {
                let (s, x) = unsafe { self.get1(c, v.kind.var_type(), v.value_reference) };
                self.ok(&format!("get {}", v.name), s);
                (v.name.clone(), x)
            })
            .collect()
    }

    /// `n` steps of `h` from time `t0 + k*h` (computed as a master with integer time would).
    pub(crate) fn steps(&self, c: fmi2Component, k0: u32, n: u32) -> Vec<Vec<(String, String)>> {
        (k0..k0 + n)
            .map(|k| {
                let s = unsafe { abi::do_step::<M>(c, f64::from(k) * self.h, self.h, fmi2True) };
                self.ok(&format!("fmi2DoStep #{k}"), s);
                self.all_values(c)
            })
            .collect()
    }
}

pub(crate) fn settable(causality: Causality, variability: Variability) -> bool {
    matches!(causality, Causality::Input | Causality::Parameter)
        && variability != Variability::Constant
}

pub(crate) fn type_label(t: VarType) -> &'static str {
    fmi2_export::describe::type_name(t)
}

pub(crate) fn start_val(k: &VarKind) -> Val {
    match k {
        VarKind::Real { start, .. } => Val::R(start.unwrap_or(0.0)),
        VarKind::Integer { start, .. } => Val::I(start.unwrap_or(0)),
        VarKind::Boolean { start } => Val::B(start.unwrap_or(false)),
        VarKind::String { .. } => Val::S(c""),
    }
}
