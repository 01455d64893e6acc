//! FMU state: get (a clone of the instance's model, values, time and state), set, free, and
//! the checked serialised form.

use super::ptr::{put, slice, slice_mut};
use crate::describe::Described;
use crate::guard::{error, guard, Res};
use crate::instance::{
    check_snapshot, deserialize_snapshot, serialize_snapshot, FmuState, Snapshot,
};
use crate::model::Model;
use crate::state::{Func, State};
use crate::types::*;

/// States a snapshot may restore into (not StartAndEnd, StepInProgress or Fatal).
fn restorable(s: State) -> bool {
    !matches!(s, State::StartAndEnd | State::StepInProgress | State::Fatal)
}

/// `fmi2GetFMUstate`: a clone of model, values, time and state. If `*FMUstate` is non-null it is
/// a state returned earlier and is overwritten in place.
pub unsafe extern "C" fn get_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetFMUstate, |inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* out-pointer) is null"));
            }
            let snapshot = inst.snapshot();
            let existing = (*fmu_state) as *mut FmuState<M>;
            match existing.as_mut() {
                Some(s) => {
                    s.snapshot = snapshot;
                    s.serialized = None;
                }
                None => {
                    *fmu_state = Box::into_raw(Box::new(FmuState {
                        snapshot,
                        serialized: None,
                    })) as fmi2FMUstate;
                }
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetFMUstate`: restore model, values, time and state-machine state.
pub unsafe extern "C" fn set_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetFMUstate, |inst| {
            let s = (fmu_state as *const FmuState<M>)
                .as_ref()
                .ok_or_else(|| error("FMUstate is null"))?;
            if !restorable(s.snapshot.state) {
                return Err(error(format!(
                    "FMUstate holds state {}, which cannot be restored",
                    s.snapshot.state.name()
                )));
            }
            inst.restore(&s.snapshot);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null; a null `*FMUstate` is ignored.
pub unsafe extern "C" fn free_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::FreeFMUstate, |_inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* argument) is null"));
            }
            let p = (*fmu_state) as *mut FmuState<M>;
            if !p.is_null() {
                drop(Box::from_raw(p));
                *fmu_state = std::ptr::null_mut();
            }
            Ok(fmi2OK)
        })
    }
}

/// The serialised bytes of a state, computed once and cached in it.
fn serialized_of<'s, M: Model>(desc: &Described, s: &'s mut FmuState<M>) -> Res<&'s [u8]> {
    if s.serialized.is_none() {
        s.serialized = Some(serialize_snapshot(&s.snapshot, &desc.guid).map_err(error)?);
    }
    Ok(s.serialized.as_deref().unwrap_or(&[]))
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe extern "C" fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SerializedFMUstateSize, |inst| {
            let s = (fmu_state as *mut FmuState<M>)
                .as_mut()
                .ok_or_else(|| error("FMUstate is null"))?;
            if size.is_null() {
                return Err(error("size (the size_t* out-pointer) is null"));
            }
            let n = serialized_of(inst.desc, s)?.len();
            put(size, n, "size")?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must equal what `fmi2SerializedFMUstateSize` returned.
pub unsafe extern "C" fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SerializeFMUstate, |inst| {
            let s = (fmu_state as *mut FmuState<M>)
                .as_mut()
                .ok_or_else(|| error("FMUstate is null"))?;
            let bytes = serialized_of(inst.desc, s)?;
            if size != bytes.len() {
                return Err(error(format!(
                    "size = {size} but the serialized state has {} bytes (ask fmi2SerializedFMUstateSize)",
                    bytes.len()
                )));
            }
            let out = slice_mut(serialized_state as *mut u8, size, "serializedState[]")?;
            out.copy_from_slice(bytes);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: the bytes must start with this layer's magic and this FMU's GUID
/// and pass the checksum; the restored model then goes through the same checks as at
/// instantiation ([`check_snapshot`], [`Model::validate_restored`]). A new state is always
/// allocated (FMI 2.0 sect. 2.1.8): whatever `*FMUstate` held on entry is not touched.
pub unsafe extern "C" fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::DeSerializeFMUstate, |inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* out-pointer) is null"));
            }
            let bytes: &[u8] = if size == 0 {
                &[]
            } else {
                slice(serialized_state as *const u8, size, "serializedState[]")?
            };
            let mut snapshot: Snapshot<M> =
                deserialize_snapshot(bytes, &inst.desc.guid).map_err(error)?;
            if !restorable(snapshot.state) {
                return Err(error(format!(
                    "serialized state holds state {}, which cannot be restored",
                    snapshot.state.name()
                )));
            }
            check_snapshot(&snapshot, &inst.desc.md).map_err(error)?;
            snapshot
                .model
                .validate_restored(&snapshot.values)
                .map_err(|e| error(format!("serialized state refused: {e}")))?;
            *fmu_state = Box::into_raw(Box::new(FmuState {
                snapshot,
                serialized: None,
            })) as fmi2FMUstate;
            Ok(fmi2OK)
        })
    }
}
