//! FMI 2.0 C types, exactly as `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` (FMI 2.0.x,
//! standard header set) define them for the "default" platform: type aliases, the
//! enumerators as constants, the callback struct and every `fmi2XxxTYPE` function type.
//!
//! Both sides of the C boundary use these: the FMU export layer (`fmi2_export`, which checks
//! every symbol it emits against the function types) and the master's importer (which loads
//! symbols of these types with `libloading`).
//!
//! The names keep the C spelling so that a reader can hold this file next to the headers.
//! The C enumerations (`fmi2Status`, `fmi2Type`, `fmi2StatusKind`) are plain `c_int` aliases
//! with constants, not Rust enums: a value read from the other side of the boundary (a status
//! returned by a foreign FMU, a kind passed by a foreign importer) may be out of range, and
//! that must be a checked error, not undefined behaviour. [`status_enumerator`] names a status.
// No unwrap, expect or unchecked indexing outside tests (the types are used on both sides of the C ABI).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]
#![forbid(unsafe_code)]
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_double, c_int, c_uint, c_void};

/// Pointer to an FMU instance (`typedef void* fmi2Component`).
pub type fmi2Component = *mut c_void;
/// Pointer to the importer's environment (`typedef void* fmi2ComponentEnvironment`).
pub type fmi2ComponentEnvironment = *mut c_void;
/// Pointer to a saved FMU state (`typedef void* fmi2FMUstate`).
pub type fmi2FMUstate = *mut c_void;
/// `typedef unsigned int fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `typedef double fmi2Real`.
pub type fmi2Real = c_double;
/// `typedef int fmi2Integer`.
pub type fmi2Integer = c_int;
/// `typedef int fmi2Boolean`.
pub type fmi2Boolean = c_int;
/// `typedef char fmi2Char`.
pub type fmi2Char = c_char;
/// `typedef const fmi2Char* fmi2String`.
pub type fmi2String = *const fmi2Char;
/// `typedef char fmi2Byte`.
pub type fmi2Byte = c_char;

/// `#define fmi2True 1`.
pub const fmi2True: fmi2Boolean = 1;
/// `#define fmi2False 0`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2TypesPlatform` string returned by `fmi2GetTypesPlatform`.
pub const fmi2TypesPlatform: &std::ffi::CStr = c"default";
/// `fmi2Version` string returned by `fmi2GetVersion`.
pub const fmi2Version: &std::ffi::CStr = c"2.0";

/// `typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status`,
/// as the C `int` it is. The enumerators are ordered by severity (Pending aside), so `max` of
/// two statuses is the worse one.
pub type fmi2Status = c_int;
/// `fmi2OK` enumerator.
pub const fmi2OK: fmi2Status = 0;
/// `fmi2Warning` enumerator.
pub const fmi2Warning: fmi2Status = 1;
/// `fmi2Discard` enumerator.
pub const fmi2Discard: fmi2Status = 2;
/// `fmi2Error` enumerator.
pub const fmi2Error: fmi2Status = 3;
/// `fmi2Fatal` enumerator.
pub const fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending` enumerator.
pub const fmi2Pending: fmi2Status = 5;

/// The C enumerator name of a status (`"fmi2Error"`), `None` for a value outside 0..=5.
pub fn status_enumerator(s: fmi2Status) -> Option<&'static str> {
    Some(match s {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => return None,
    })
}

/// `typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type`, as the C `int` it is.
pub type fmi2Type = c_int;
/// `fmi2ModelExchange` enumerator.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation` enumerator.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind`.
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus` enumerator.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus` enumerator.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime` enumerator.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated` enumerator.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status, fmi2String category, fmi2String message, ...)` (a C variadic function).
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// `typedef void* (*fmi2CallbackAllocateMemory)(size_t nobj, size_t size)`.
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `typedef void (*fmi2CallbackFreeMemory)(void* obj)`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status)`.
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions`, field order as in `fmi2FunctionTypes.h`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// ---- Function types of fmi2FunctionTypes.h (common + Co-Simulation) -------------------------
// The export layer checks every symbol it emits against these; the importer loads symbols of
// these types.

/// `fmi2GetTypesPlatformTYPE`.
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
/// `fmi2GetVersionTYPE`.
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
/// `fmi2SetDebugLoggingTYPE`.
pub type fmi2SetDebugLoggingTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status;
/// `fmi2InstantiateTYPE`.
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component;
/// `fmi2FreeInstanceTYPE`.
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(c: fmi2Component);
/// `fmi2SetupExperimentTYPE`.
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status;
/// `fmi2EnterInitializationModeTYPE`.
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2ExitInitializationModeTYPE`.
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2TerminateTYPE`.
pub type fmi2TerminateTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2ResetTYPE`.
pub type fmi2ResetTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2GetRealTYPE`.
pub type fmi2GetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status;
/// `fmi2GetIntegerTYPE`.
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status;
/// `fmi2GetBooleanTYPE`.
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status;
/// `fmi2GetStringTYPE`.
pub type fmi2GetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status;
/// `fmi2SetRealTYPE`.
pub type fmi2SetRealTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status;
/// `fmi2SetIntegerTYPE`.
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status;
/// `fmi2SetBooleanTYPE`.
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status;
/// `fmi2SetStringTYPE`.
pub type fmi2SetStringTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status;
/// `fmi2GetFMUstateTYPE`.
pub type fmi2GetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2SetFMUstateTYPE`.
pub type fmi2SetFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
/// `fmi2FreeFMUstateTYPE`.
pub type fmi2FreeFMUstateTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2SerializedFMUstateSizeTYPE`.
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
/// `fmi2SerializeFMUstateTYPE`.
pub type fmi2SerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status;
/// `fmi2DeSerializeFMUstateTYPE`.
pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status;
/// `fmi2GetDirectionalDerivativeTYPE`.
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status;
/// `fmi2SetRealInputDerivativesTYPE`.
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status;
/// `fmi2GetRealOutputDerivativesTYPE`.
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status;
/// `fmi2DoStepTYPE`.
pub type fmi2DoStepTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status;
/// `fmi2CancelStepTYPE`.
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(c: fmi2Component) -> fmi2Status;
/// `fmi2GetStatusTYPE`.
pub type fmi2GetStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
/// `fmi2GetRealStatusTYPE`.
pub type fmi2GetRealStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
/// `fmi2GetIntegerStatusTYPE`.
pub type fmi2GetIntegerStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status;
/// `fmi2GetBooleanStatusTYPE`.
pub type fmi2GetBooleanStatusTYPE = unsafe extern "C" fn(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status;
/// `fmi2GetStringStatusTYPE`.
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
