//! `fmi2SetReal/Integer/Boolean/String`: who may be set when, finite values, declared ranges;
//! every value is checked before any is written, so a failed call changes nothing.

use super::get::{lookup, missing};
use super::ptr::{slice, text};
use crate::guard::{error, guard, Res};
use crate::instance::Instance;
use crate::model::{Model, Values};
use crate::state::{Func, State};
use crate::types::*;
use modeldesc::{Causality, ScalarVariable, VarKind, VarType, Variability};

/// May `v` be set in `state`? Only inputs and parameters, never constants; after
/// initialization only inputs and tunable parameters.
pub fn check_settable(v: &ScalarVariable, state: State) -> Res<()> {
    let who = || format!("\"{}\" (vr {})", v.name, v.value_reference);
    if !matches!(v.causality, Causality::Input | Causality::Parameter) {
        return Err(error(format!(
            "{} has causality {:?}; only inputs and parameters can be set",
            who(),
            v.causality
        )));
    }
    if v.variability == Variability::Constant {
        return Err(error(format!("{} is a constant and cannot be set", who())));
    }
    if state == State::StepComplete
        && v.causality == Causality::Parameter
        && v.variability != Variability::Tunable
    {
        return Err(error(format!(
            "{} is a {:?} parameter and cannot be set after initialization (only inputs and tunable parameters can)",
            who(),
            v.variability
        )));
    }
    Ok(())
}

/// Range check against min/max: an error for parameters, a warning (value kept) for inputs.
fn range_check(
    v: &ScalarVariable,
    x: f64,
    min: Option<f64>,
    max: Option<f64>,
) -> Res<Option<String>> {
    let below = min.is_some_and(|m| x < m);
    let above = max.is_some_and(|m| x > m);
    if !(below || above) {
        return Ok(None);
    }
    let fmt = |o: Option<f64>| o.map(|m| m.to_string()).unwrap_or_else(|| "..".into());
    let msg = format!(
        "\"{}\" (vr {}) = {x} is outside its declared range [{}, {}]",
        v.name,
        v.value_reference,
        fmt(min),
        fmt(max)
    );
    if v.causality == Causality::Parameter {
        Err(error(msg))
    } else {
        Ok(Some(msg))
    }
}

/// Do all values pass the [`Access`](crate::access::Access) checks (settable now, finite,
/// within the declared range) and have a slot in the store, which holds `slots` values of
/// this type? Then setting them is nothing but writing them: no error, no warning.
#[inline]
fn all_taken<M: Model, T: Copy>(
    inst: &Instance<M>,
    t: VarType,
    vrs: &[u32],
    vals: &[T],
    as_f64: &impl Fn(T) -> f64,
    slots: usize,
) -> bool {
    let after_init = inst.state == State::StepComplete;
    let table = inst.desc.access(t);
    vrs.iter().zip(vals.iter()).all(|(&r, &x)| {
        let v = as_f64(x);
        (r as usize) < slots
            && v.is_finite()
            && table
                .get(r as usize)
                .is_some_and(|a| a.takes(v, after_init))
    })
}

#[allow(clippy::too_many_arguments)]
/// Shared body of the three scalar setters: validate every value first, then write all (so a
/// failed call changes nothing). A call that [`all_taken`] passes is written at once; any
/// other goes through `check` per value, which names the variable and the rule.
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi2Component,
    f: Func,
    t: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    as_f64: impl Fn(T) -> f64,
    slots: impl Fn(&Values) -> usize,
    check: impl Fn(&ScalarVariable, T) -> Res<Option<String>>,
    write: impl Fn(&mut Values, u32, T) -> bool,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, f, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let vals = slice(value, nvr, "value[]")?;
            let desc = inst.desc;
            if all_taken(inst, t, vrs, vals, &as_f64, slots(&inst.values)) {
                for (&r, &x) in vrs.iter().zip(vals.iter()) {
                    write(&mut inst.values, r, x);
                }
                inst.dirty = true;
                return Ok(fmi2OK);
            }
            let mut warnings = Vec::new();
            let mut targets = Vec::with_capacity(nvr.min(1024));
            for (&r, &x) in vrs.iter().zip(vals.iter()) {
                let var = lookup(desc, t, r)?;
                check_settable(var, inst.state)?;
                if let Some(w) = check(var, x)? {
                    warnings.push(w);
                }
                targets.push((var, x));
            }
            for (var, x) in targets {
                if !write(&mut inst.values, var.value_reference, x) {
                    return Err(missing(t, var));
                }
            }
            for w in warnings {
                inst.log.message(
                    fmi2Warning,
                    "logStatusWarning",
                    &format!("{}: {w}", f.name()),
                );
            }
            inst.dirty = true;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetReal`: NaN/inf is an error naming the variable; out of [min, max] is an error for a
/// parameter and a warning for an input.
pub unsafe extern "C" fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Real>(
            c,
            Func::SetReal,
            VarType::Real,
            vr,
            nvr,
            value,
            |x| x,
            |vals| vals.reals.len(),
            |v, x| {
                if !x.is_finite() {
                    return Err(error(format!(
                        "\"{}\" (vr {}): value {x} is not finite",
                        v.name, v.value_reference
                    )));
                }
                match &v.kind {
                    VarKind::Real { min, max, .. } => range_check(v, x, *min, *max),
                    _ => Ok(None),
                }
            },
            |vals, r, x| match vals.reals.get_mut(r as usize) {
                Some(s) => {
                    *s = x;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetInteger`: range-checked like [`set_real`].
pub unsafe extern "C" fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Integer>(
            c,
            Func::SetInteger,
            VarType::Integer,
            vr,
            nvr,
            value,
            f64::from,
            |vals| vals.integers.len(),
            |v, x| match &v.kind {
                VarKind::Integer { min, max, .. } => {
                    range_check(v, f64::from(x), min.map(f64::from), max.map(f64::from))
                }
                _ => Ok(None),
            },
            |vals, r, x| match vals.integers.get_mut(r as usize) {
                Some(s) => {
                    *s = x;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetBoolean` (any non-zero value is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Boolean>(
            c,
            Func::SetBoolean,
            VarType::Boolean,
            vr,
            nvr,
            value,
            |_| 0.0,
            |vals| vals.booleans.len(),
            |_, _| Ok(None),
            |vals, r, x| match vals.booleans.get_mut(r as usize) {
                Some(s) => {
                    *s = x != fmi2False;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetString` (UTF-8 required; a null string is an error).
pub unsafe extern "C" fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // Strings are converted inside the guard so that a bad pointer message names the variable.
    unsafe {
        guard::<M>(c, Func::SetString, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let vals = slice(value, nvr, "value[]")?;
            let desc = inst.desc;
            let mut targets = Vec::with_capacity(nvr.min(1024));
            for (i, (&r, &p)) in vrs.iter().zip(vals.iter()).enumerate() {
                let var = lookup(desc, VarType::String, r)?;
                check_settable(var, inst.state)?;
                let s = text(p, &format!("value[{i}] (for \"{}\")", var.name))?;
                targets.push((var, s.to_string()));
            }
            for (var, s) in targets {
                match inst.values.strings.get_mut(var.value_reference as usize) {
                    Some(slot) => *slot = s,
                    None => return Err(missing(VarType::String, var)),
                }
            }
            inst.dirty = true;
            Ok(fmi2OK)
        })
    }
}
