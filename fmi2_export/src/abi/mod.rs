//! The FMI 2.0 Co-Simulation functions as generic `extern "C"` functions over a [`Model`].
//!
//! [`crate::export_fmu!`] emits one `#[no_mangle]` symbol per function, each a one-liner into
//! the function of the same name here (`fmi2DoStep` -> [`do_step::<M>`]); tests call these
//! very functions in-process. Every instance-taking function goes through [`crate::guard`]. One file per group of
//! functions: [`platform`], [`instantiate`], [`lifecycle`], [`get`], [`set`], [`fmu_state`],
//! [`step`], [`status`], [`refused`]; [`ptr`] checks the importer's pointers.
//!
//! Safety contract of every function here (the FMI 2.0 calling rules): `c` is null or an
//! `fmi2Component` returned by [`instantiate::<M>`] for the same `M` and not yet freed, never
//! used from two threads at once; a non-null array pointer points to at least the number of
//! elements its count says; a non-null string is NUL-terminated; a non-null `fmi2FMUstate`
//! was returned by this FMU and not yet freed. Null pointers and counts are checked.
// The safety contract above is the module's; `fmi2OK` etc. keep their C names as patterns.
#![allow(clippy::missing_safety_doc, non_upper_case_globals)]

mod fmu_state;
mod get;
mod instantiate;
mod lifecycle;
mod platform;
mod ptr;
mod refused;
mod set;
mod status;
mod step;

pub use fmu_state::{
    de_serialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use get::{get_boolean, get_integer, get_real, get_string};
pub use instantiate::{free_instance, instantiate};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, reset, set_debug_logging,
    setup_experiment, terminate,
};
pub use platform::{get_types_platform, get_version, model_description_xml};
pub use refused::{
    get_directional_derivative, get_real_output_derivatives, set_real_input_derivatives,
};
pub use set::{check_settable, set_boolean, set_integer, set_real, set_string};
pub use status::{
    get_boolean_status, get_integer_status, get_real_status, get_status, get_string_status,
};
pub use step::{cancel_step, do_step};

use crate::instance::Instance;
use crate::model::Model;
use crate::types::fmi2OK;

/// Log a `logEvents` message, formatting it only if it will be forwarded.
fn event<M: Model>(inst: &mut Instance<M>, msg: impl FnOnce() -> String) {
    if inst.log.would_forward(fmi2OK, "logEvents") {
        let m = msg();
        inst.log.message(fmi2OK, "logEvents", &m);
    }
}
