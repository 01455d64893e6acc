//! FMI 2.0 C types and the function table of one loaded FMU library (FMI 2.0.4 standard,
//! `fmi2FunctionTypes.h` / `fmi2TypesPlatform.h`), declared by hand — see orchestrator/README.md
//! for why the `fmi` crate is not used.
#![allow(non_camel_case_types, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;

pub const FMI2_OK: fmi2Status = 0;
pub const FMI2_WARNING: fmi2Status = 1;
pub const FMI2_DISCARD: fmi2Status = 2;
pub const FMI2_ERROR: fmi2Status = 3;
pub const FMI2_FATAL: fmi2Status = 4;
pub const FMI2_PENDING: fmi2Status = 5;
pub const FMI2_COSIMULATION: fmi2Type = 1;

/// Name of an `fmi2Status` value (an unknown code is named, never `unreachable!`).
pub fn status_name(s: fmi2Status) -> String {
    match s {
        FMI2_OK => "OK".into(),
        FMI2_WARNING => "Warning".into(),
        FMI2_DISCARD => "Discard".into(),
        FMI2_ERROR => "Error".into(),
        FMI2_FATAL => "Fatal".into(),
        FMI2_PENDING => "Pending".into(),
        other => format!("unknown status code {other}"),
    }
}

/// The variadic logger type. Rust never defines a function of this type; the C shim does.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// `fmi2CallbackFunctions`; must stay at a fixed address while the instance lives.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

extern "C" {
    /// The logger shim in csrc/fmi2_logger.c.
    pub fn sahc_master_fmi2_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    pub fn calloc(n: usize, size: usize) -> *mut c_void;
    pub fn free(p: *mut c_void);
}

pub type FnInstantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
pub type FnFreeInstance = unsafe extern "C" fn(fmi2Component);
pub type FnSetDebugLogging =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
pub type FnSetupExperiment = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
pub type FnComponent = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type FnGetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
pub type FnGetInteger = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Integer,
) -> fmi2Status;
pub type FnGetBoolean = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Boolean,
) -> fmi2Status;
pub type FnGetString = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2String,
) -> fmi2Status;
pub type FnSetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
) -> fmi2Status;
pub type FnSetInteger = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
) -> fmi2Status;
pub type FnSetBoolean = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Boolean,
) -> fmi2Status;
pub type FnSetString = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2String,
) -> fmi2Status;
pub type FnGetFMUstate = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
pub type FnSetFMUstate = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
pub type FnFreeFMUstate = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
pub type FnSerializedFMUstateSize =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
pub type FnSerializeFMUstate =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
pub type FnDeSerializeFMUstate =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
pub type FnDoStep =
    unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
pub type fmi2StatusKind = c_int;
/// `fmi2StatusKind` values asked after `fmi2Discard` (FMI 2.0.4, 4.2.3).
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
pub const FMI2_TERMINATED: fmi2StatusKind = 3;
pub type FnGetRealStatus =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
pub type FnGetBooleanStatus =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;

/// Function pointers resolved from one FMU shared library. The `libloading::Library` that
/// owns them is kept beside this table in [`super::FmuLibrary`] and outlives every instance.
#[derive(Clone, Copy)]
pub struct Fmi2Api {
    pub instantiate: FnInstantiate,
    pub free_instance: FnFreeInstance,
    pub set_debug_logging: FnSetDebugLogging,
    pub setup_experiment: FnSetupExperiment,
    pub enter_initialization_mode: FnComponent,
    pub exit_initialization_mode: FnComponent,
    pub terminate: FnComponent,
    pub get_real: FnGetReal,
    pub get_integer: FnGetInteger,
    pub get_boolean: FnGetBoolean,
    pub get_string: FnGetString,
    pub set_real: FnSetReal,
    pub set_integer: FnSetInteger,
    pub set_boolean: FnSetBoolean,
    pub set_string: FnSetString,
    pub do_step: FnDoStep,
    /// Optional (only when `canGetAndSetFMUstate`).
    pub get_fmu_state: Option<FnGetFMUstate>,
    pub set_fmu_state: Option<FnSetFMUstate>,
    pub free_fmu_state: Option<FnFreeFMUstate>,
    /// Optional (only when `canSerializeFMUstate`).
    pub serialized_fmu_state_size: Option<FnSerializedFMUstateSize>,
    pub serialize_fmu_state: Option<FnSerializeFMUstate>,
    pub deserialize_fmu_state: Option<FnDeSerializeFMUstate>,
    /// Optional: asked after `fmi2Discard` (a slave that wants to end the simulation).
    pub get_boolean_status: Option<FnGetBooleanStatus>,
    /// Optional: asked after `fmi2Discard`, and to check a restored state's time.
    pub get_real_status: Option<FnGetRealStatus>,
}
