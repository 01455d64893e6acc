//! Value references and values: unknown references, non-finite Reals, what cannot be set
//! (causality, variability, after initialization, out of range), and start values.

use crate::ctx::Ctx;
use crate::harness::Harness;
use crate::values::{settable, start_val, type_label, Val};
use fmi2_export::types::*;
use fmi2_export::{Model, State};
use modeldesc::{Causality, Initial, VarKind, VarType, Variability};

/// A value reference one past the last declared one, and `u32::MAX`, for every type, in a
/// getter and a setter: fmi2Error naming the value reference and the type.
pub fn unknown_value_references<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for t in [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ] {
        for vr in [h.desc.slots(t) as u32, u32::MAX] {
            let vr_text = vr.to_string();
            let needles = ["unknown value reference", vr_text.as_str(), type_label(t)];
            let c = h.in_state(State::InitializationMode);
            let (s, _) = unsafe { h.get1(c, t, vr) };
            h.check(
                &format!("get {} vr {vr}", type_label(t)),
                s,
                fmi2Error,
                &needles,
            );
            h.free(c);
            let c = h.in_state(State::InitializationMode);
            let s = unsafe { h.set1(c, t, vr, Val::R(0.0)) };
            h.check(
                &format!("set {} vr {vr}", type_label(t)),
                s,
                fmi2Error,
                &needles,
            );
            h.free(c);
        }
    }
}

/// NaN, +inf and -inf into every settable Real (parameters in InitializationMode, inputs in
/// StepComplete): fmi2Error naming the variable.
pub fn non_finite_real_inputs<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for v in h
        .desc
        .md
        .variables
        .iter()
        .filter(|v| v.kind.var_type() == VarType::Real)
    {
        if !settable(v.causality, v.variability) {
            continue;
        }
        let state = if v.causality == Causality::Input {
            State::StepComplete
        } else {
            State::InitializationMode
        };
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let c = h.in_state(state);
            let s = unsafe { h.set1(c, VarType::Real, v.value_reference, Val::R(x)) };
            h.check(
                &format!("set {} = {x}", v.name),
                s,
                fmi2Error,
                &[&v.name, "not finite"],
            );
            h.free(c);
        }
    }
}

/// Outputs, locals, calculated parameters and constants cannot be set; fixed parameters not
/// after initialization; parameters not outside [min, max] (inputs: a warning).
pub fn setting_what_cannot_be_set<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for v in &h.desc.md.variables {
        let t = v.kind.var_type();
        if !settable(v.causality, v.variability) {
            let c = h.in_state(State::InitializationMode);
            let s = unsafe { h.set1(c, t, v.value_reference, Val::S(c"x")) };
            h.check(
                &format!("set {} ({:?} {:?})", v.name, v.causality, v.variability),
                s,
                fmi2Error,
                &[&v.name, "set"],
            );
            h.free(c);
            continue;
        }
        if v.causality == Causality::Parameter && v.variability != Variability::Tunable {
            let c = h.in_state(State::StepComplete);
            let s = unsafe { h.set1(c, t, v.value_reference, start_val(&v.kind)) };
            h.check(
                &format!("set fixed {} after init", v.name),
                s,
                fmi2Error,
                &[&v.name, "after initialization"],
            );
            h.free(c);
        }
        if v.causality == Causality::Parameter && v.variability == Variability::Tunable {
            let c = h.in_state(State::StepComplete);
            let s = unsafe { h.set1(c, t, v.value_reference, start_val(&v.kind)) };
            h.check_ok(&format!("set tunable {} after init", v.name), s, true);
            h.free(c);
        }
        // Out of the declared range.
        let (min, max) = match &v.kind {
            VarKind::Real { min, max, .. } => (*min, *max),
            VarKind::Integer { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
            _ => (None, None),
        };
        for bad in [
            min.map(|m| m - 1.0 - m.abs() * 0.5),
            max.map(|m| m + 1.0 + m.abs() * 0.5),
        ]
        .into_iter()
        .flatten()
        {
            let val = match t {
                VarType::Real => Val::R(bad),
                VarType::Integer if bad >= f64::from(i32::MIN) && bad <= f64::from(i32::MAX) => {
                    Val::I(bad as i32)
                }
                _ => continue,
            };
            let state = if v.causality == Causality::Input {
                State::StepComplete
            } else {
                State::InitializationMode
            };
            let c = h.in_state_with(state, true, None);
            let s = unsafe { h.set1(c, t, v.value_reference, val) };
            if v.causality == Causality::Parameter {
                h.check(
                    &format!("set {} = {bad} out of range", v.name),
                    s,
                    fmi2Error,
                    &[&v.name, "outside"],
                );
            } else {
                h.check(
                    &format!("set input {} = {bad} out of range", v.name),
                    s,
                    fmi2Warning,
                    &[&v.name, "outside"],
                );
            }
            h.free(c);
        }
    }
}

/// After instantiation, every variable with a declared start value (and `initial` not
/// `calculated`) reads back exactly that value in InitializationMode.
pub fn start_values<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::InitializationMode);
    for v in &h.desc.md.variables {
        if v.initial == Some(Initial::Calculated) {
            continue;
        }
        let want = match &v.kind {
            VarKind::Real { start: Some(s), .. } => format!("{s:e}#{:016x}", s.to_bits()),
            VarKind::Integer { start: Some(s), .. } => s.to_string(),
            VarKind::Boolean { start: Some(s) } => i32::from(*s).to_string(),
            VarKind::String { start: Some(s) } => s.clone(),
            _ => continue,
        };
        let (s, got) = unsafe { h.get1(c, v.kind.var_type(), v.value_reference) };
        h.check_ok(&format!("get start of {}", v.name), s, false);
        assert_eq!(got, want, "start value of {}", v.name);
    }
    h.free(c);
}
