//! The importer's side of the FMI 2.0 C boundary: the function table of one loaded FMU library
//! ([`Fmi2Api`]) and the C functions the master hands to an FMU as callbacks. The C types
//! themselves (`fmi2Component`, `fmi2Status`, `fmi2CallbackFunctions`, the `fmi2XxxTYPE`
//! function types) come from [`fmi2_sys`], which the FMU export layer uses too; they are
//! re-exported here under the `FMI2_*` names the importer code uses. See orchestrator/README.md
//! for why the `fmi` crate is not used.

pub use fmi2_sys::*;
pub use fmi2_sys::{
    fmi2CoSimulation as FMI2_COSIMULATION, fmi2Discard as FMI2_DISCARD, fmi2Error as FMI2_ERROR,
    fmi2Fatal as FMI2_FATAL, fmi2LastSuccessfulTime as FMI2_LAST_SUCCESSFUL_TIME,
    fmi2OK as FMI2_OK, fmi2Terminated as FMI2_TERMINATED, fmi2Warning as FMI2_WARNING,
};
use std::os::raw::c_void;

/// Name of an `fmi2Status` value without the `fmi2` prefix (`"Error"`); an unknown code is
/// named, never `unreachable!`.
pub fn status_name(s: fmi2Status) -> String {
    match status_enumerator(s) {
        Some(n) => n.strip_prefix("fmi2").unwrap_or(n).to_string(),
        None => format!("unknown status code {s}"),
    }
}

extern "C" {
    /// The logger shim in csrc/fmi2_logger.c (formats the variadic message with `vsnprintf`).
    pub fn sahc_master_fmi2_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    /// The C library's `calloc`, handed to the FMU as `allocateMemory`.
    pub fn calloc(n: usize, size: usize) -> *mut c_void;
    /// The C library's `free`, handed to the FMU as `freeMemory`.
    pub fn free(p: *mut c_void);
}

/// Function pointers resolved from one FMU shared library. The `libloading::Library` that
/// owns them is kept beside this table in [`super::FmuLibrary`] and outlives every instance.
#[derive(Clone, Copy)]
pub struct Fmi2Api {
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub do_step: fmi2DoStepTYPE,
    /// Optional (only when `canGetAndSetFMUstate`).
    pub get_fmu_state: Option<fmi2GetFMUstateTYPE>,
    pub set_fmu_state: Option<fmi2SetFMUstateTYPE>,
    pub free_fmu_state: Option<fmi2FreeFMUstateTYPE>,
    /// Optional (only when `canSerializeFMUstate`).
    pub serialized_fmu_state_size: Option<fmi2SerializedFMUstateSizeTYPE>,
    pub serialize_fmu_state: Option<fmi2SerializeFMUstateTYPE>,
    pub deserialize_fmu_state: Option<fmi2DeSerializeFMUstateTYPE>,
    /// Optional: asked after `fmi2Discard` (a slave that wants to end the simulation).
    pub get_boolean_status: Option<fmi2GetBooleanStatusTYPE>,
    /// Optional: asked after `fmi2Discard`, and to check a restored state's time.
    pub get_real_status: Option<fmi2GetRealStatusTYPE>,
}
