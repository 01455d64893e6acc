//! FMI 2.0 Co-Simulation export layer: the only `unsafe` / `extern "C"` code on the FMU side.
//!
//! A model crate implements [`Model`] (plain Rust, `#![deny(unsafe_code)]`) and invokes
//! [`export_fmu!`] behind its `export` cargo feature; this crate supplies every FMI 2.0 function
//! ([`abi`]), the state machine ([`state`]), the guard ([`guard`]: null/state/argument checks,
//! `catch_unwind`), logging ([`log`]) and FMU state get/set/serialise ([`instance`]).
//! The in-process misuse tests that drive these [`abi`] functions are the `fmi2_conformance`
//! crate's `conformance_tests!`.
//!
//! Values live in a [`Values`] store indexed by value reference (dense per type, 0..n), so the
//! variable table in [`Model::description`] is the single source of truth for value references,
//! start values, units and the generated `modelDescription.xml`.

// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod abi;
pub mod access;
pub mod describe;
pub mod guard;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
pub mod stepping;
pub mod table;
pub mod uri;

/// The FMI 2.0 C types ([`fmi2_sys`]), under the name the export macro and models use.
pub use fmi2_sys as types;
pub use model::*;
pub use state::{Func, State};

/// Emit the FMI 2.0 Co-Simulation C symbols for a model type.
///
/// ```ignore
/// #![deny(unsafe_code)]
/// // ... struct MyModel; impl fmi2_export::Model for MyModel { ... }
/// #[cfg(feature = "export")]
/// fmi2_export::export_fmu!(MyModel);
/// ```
///
/// Expands to a hidden module with one `#[no_mangle] pub unsafe extern "C" fn fmi2Xxx` per
/// function of the FMI 2.0 common + Co-Simulation API (Model-Exchange functions are not
/// exported), plus `const char* sahc_model_description_xml(void)` (the generated
/// `modelDescription.xml` with its GUID, which `cargo xtask package` reads), each a one-line call into [`abi`]; every symbol's type is checked at compile time
/// against the `fmi2XxxTYPE` typedefs of [`types`]. The module carries
/// `#[allow(unsafe_code)]`, so the invoking crate may `#![deny(unsafe_code)]` (but not
/// `#![forbid(..)]`, which no inner `allow` can lift). Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        // Named at the call site, so the type resolves there (no glob import into the module).
        #[doc(hidden)]
        type __Fmi2ExportModel = $model;

        #[doc(hidden)]
        #[allow(unsafe_code, non_snake_case, unused_unsafe, clippy::missing_safety_doc)]
        pub mod __fmi2_export_symbols {
            use $crate::abi as a;
            use $crate::types::*;
            type M = super::__Fmi2ExportModel;

            /// Not FMI: the generated modelDescription.xml (read by `cargo xtask package`).
            #[no_mangle]
            pub unsafe extern "C" fn sahc_model_description_xml() -> *const ::std::os::raw::c_char {
                a::model_description_xml::<M>()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char {
                a::get_types_platform()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char {
                a::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                unsafe { a::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                on: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { a::instantiate::<M>(name, ty, guid, res, f, visible, on) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { a::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_def: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_def: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { a::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { a::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { a::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { a::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { a::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { a::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { a::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { a::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { a::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { a::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { a::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { a::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { a::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { a::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { a::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { a::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { a::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                buf: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { a::serialize_fmu_state::<M>(c, s, buf, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                buf: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { a::de_serialize_fmu_state::<M>(c, buf, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vu: *const fmi2ValueReference,
                nu: usize,
                vk: *const fmi2ValueReference,
                nk: usize,
                dvk: *const fmi2Real,
                dvu: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { a::get_directional_derivative::<M>(c, vu, nu, vk, nk, dvk, dvu) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { a::set_real_input_derivatives::<M>(c, vr, n, o, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { a::get_real_output_derivatives::<M>(c, vr, n, o, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { a::do_step::<M>(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { a::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { a::get_status::<M>(c, s, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { a::get_real_status::<M>(c, s, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { a::get_integer_status::<M>(c, s, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { a::get_boolean_status::<M>(c, s, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { a::get_string_status::<M>(c, s, v) }
            }

            // Every symbol has exactly the type fmi2FunctionTypes.h gives it.
            const _: () = {
                let _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
                let _: fmi2GetVersionTYPE = fmi2GetVersion;
                let _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
                let _: fmi2InstantiateTYPE = fmi2Instantiate;
                let _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
                let _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
                let _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
                let _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
                let _: fmi2TerminateTYPE = fmi2Terminate;
                let _: fmi2ResetTYPE = fmi2Reset;
                let _: fmi2GetRealTYPE = fmi2GetReal;
                let _: fmi2GetIntegerTYPE = fmi2GetInteger;
                let _: fmi2GetBooleanTYPE = fmi2GetBoolean;
                let _: fmi2GetStringTYPE = fmi2GetString;
                let _: fmi2SetRealTYPE = fmi2SetReal;
                let _: fmi2SetIntegerTYPE = fmi2SetInteger;
                let _: fmi2SetBooleanTYPE = fmi2SetBoolean;
                let _: fmi2SetStringTYPE = fmi2SetString;
                let _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
                let _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
                let _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
                let _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
                let _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
                let _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
                let _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
                let _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
                let _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
                let _: fmi2DoStepTYPE = fmi2DoStep;
                let _: fmi2CancelStepTYPE = fmi2CancelStep;
                let _: fmi2GetStatusTYPE = fmi2GetStatus;
                let _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
                let _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
                let _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
                let _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
            };
        }
    };
}
