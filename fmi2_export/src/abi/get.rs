//! `fmi2GetReal/Integer/Boolean/String`: outputs refreshed after inputs changed, then one
//! value per value reference; an unknown reference is an error naming it and its type.

use super::ptr::{slice, slice_mut};
use crate::describe::{type_name, Described};
use crate::guard::{error, from_model, guard, Fail, Res};
use crate::instance::Instance;
use crate::log::c_text;
use crate::model::{Model, Values};
use crate::state::{Func, State};
use crate::types::*;
use modeldesc::{ScalarVariable, VarType};

/// Refresh outputs after inputs changed (Initialization / StepComplete), via the model hook.
fn refresh<M: Model>(inst: &mut Instance<M>) -> Res<()> {
    if inst.dirty && matches!(inst.state, State::InitializationMode | State::StepComplete) {
        let t = inst.clock.now();
        inst.model
            .update_outputs(&mut inst.values, t)
            .map_err(|e| from_model(e, false))?;
        inst.dirty = false;
    }
    Ok(())
}

pub(super) fn lookup(desc: &Described, t: VarType, vr: u32) -> Res<&ScalarVariable> {
    desc.var(t, vr).ok_or_else(|| {
        error(format!(
            "unknown value reference {vr} for type {} (this model has {} {} value reference slots)",
            type_name(t),
            desc.slots(t),
            type_name(t)
        ))
    })
}

pub(super) fn missing(t: VarType, v: &ScalarVariable) -> Fail {
    error(format!(
        "value store has no {} slot for \"{}\" (vr {}): the model's instantiate() changed the store's size",
        type_name(t),
        v.name,
        v.value_reference
    ))
}

/// Shared body of the three scalar getters: `fast` reads the store's slot of a known value
/// reference (`None` where the store has none); an unknown reference or a missing slot takes
/// `read` after the full [`lookup`], which names what is wrong.
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Model, T>(
    c: fmi2Component,
    f: Func,
    t: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    fast: impl Fn(&Values, u32) -> Option<T>,
    read: impl Fn(&mut Instance<M>, &ScalarVariable) -> Res<T>,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, f, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            refresh(inst)?;
            let desc = inst.desc;
            let table = desc.access(t);
            for (&r, o) in vrs.iter().zip(out.iter_mut()) {
                let quick = match table.get(r as usize) {
                    Some(a) if a.known => fast(&inst.values, r),
                    _ => None,
                };
                *o = match quick {
                    Some(x) => x,
                    None => read(inst, lookup(desc, t, r)?)?,
                };
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetReal`.
pub unsafe extern "C" fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Real>(
            c,
            Func::GetReal,
            VarType::Real,
            vr,
            nvr,
            value,
            Values::get_real,
            |inst, v| {
                inst.values
                    .get_real(v.value_reference)
                    .ok_or_else(|| missing(VarType::Real, v))
            },
        )
    }
}

/// `fmi2GetInteger`.
pub unsafe extern "C" fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Integer>(
            c,
            Func::GetInteger,
            VarType::Integer,
            vr,
            nvr,
            value,
            Values::get_integer,
            |inst, v| {
                inst.values
                    .get_integer(v.value_reference)
                    .ok_or_else(|| missing(VarType::Integer, v))
            },
        )
    }
}

/// `fmi2GetBoolean` (fmi2True = 1, fmi2False = 0).
pub unsafe extern "C" fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Boolean>(
            c,
            Func::GetBoolean,
            VarType::Boolean,
            vr,
            nvr,
            value,
            |vals, r| {
                vals.get_boolean(r)
                    .map(|b| if b { fmi2True } else { fmi2False })
            },
            |inst, v| {
                inst.values
                    .get_boolean(v.value_reference)
                    .map(|b| if b { fmi2True } else { fmi2False })
                    .ok_or_else(|| missing(VarType::Boolean, v))
            },
        )
    }
}

/// `fmi2GetString`. The returned strings stay valid until the next call on this instance.
pub unsafe extern "C" fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetString, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            refresh(inst)?;
            let desc = inst.desc;
            let mut keep = Vec::with_capacity(nvr.min(1024));
            for &r in vrs {
                let var = lookup(desc, VarType::String, r)?;
                let s = inst
                    .values
                    .get_string(r)
                    .ok_or_else(|| missing(VarType::String, var))?;
                keep.push(c_text(s));
            }
            for (o, s) in out.iter_mut().zip(keep.iter()) {
                *o = s.as_ptr();
            }
            // The CStrings' heap buffers do not move when the Vec is moved.
            inst.string_out = keep;
            Ok(fmi2OK)
        })
    }
}
