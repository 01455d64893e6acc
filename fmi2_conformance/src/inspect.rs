//! What the FMI API can neither show nor reach: the state-machine state of an instance (the
//! cases assert it after driving an instance), states no call sequence enters for every model
//! (StepInProgress and StepCanceled never; StepFailed and Fatal only for a model that discards
//! or panics), and the resource directory the model was given. An `fmi2Component` of
//! `fmi2_export` points to an [`Instance`]; these functions read and write it directly.
//!
//! Safety contract of every function here: `c` is null or an `fmi2Component` returned by
//! `fmi2_export::abi::instantiate::<M>` for the same `M`, not yet freed and not in use by
//! another thread.

use fmi2_export::instance::Instance;
use fmi2_export::types::fmi2Component;
use fmi2_export::{Model, State};
use std::path::PathBuf;

/// The state of an instance (`None` for a null `c`).
pub unsafe fn state_of<M: Model>(c: fmi2Component) -> Option<State> {
    // SAFETY: null or a live Instance<M>, per the module contract.
    unsafe { (c as *const Instance<M>).as_ref() }.map(|i| i.state)
}

/// Force an instance into `state` (to reach states such as StepInProgress that no call sequence
/// enters). No effect on a null `c`.
pub unsafe fn force_state<M: Model>(c: fmi2Component, state: State) {
    // SAFETY: null or a live Instance<M> used by this thread only, per the module contract.
    if let Some(inst) = unsafe { (c as *mut Instance<M>).as_mut() } {
        inst.state = state;
    }
}

/// The resource directory an instance was given (`None` for a null `c` or no directory).
pub unsafe fn resource_dir_of<M: Model>(c: fmi2Component) -> Option<PathBuf> {
    // SAFETY: null or a live Instance<M>, per the module contract.
    unsafe { (c as *const Instance<M>).as_ref() }.and_then(|i| i.resource_dir.clone())
}
