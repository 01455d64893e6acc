//! The functions that take no instance: `fmi2GetTypesPlatform`, `fmi2GetVersion`, and the
//! (non-FMI) generated `modelDescription.xml`.

use crate::describe::described;
use crate::log::orphan;
use crate::model::Model;
use crate::types::*;
use std::os::raw::c_char;
use std::panic::catch_unwind;

/// `fmi2GetTypesPlatform`: `"default"`.
pub extern "C" fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub extern "C" fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

/// Not an FMI function: `const char* sahc_model_description_xml(void)`, the
/// `modelDescription.xml` (GUID filled) generated from [`Model::description`], process-static.
/// `cargo xtask package` reads it from the built library. Null if building it panicked.
pub extern "C" fn model_description_xml<M: Model>() -> *const c_char {
    match catch_unwind(|| described::<M>().xml().as_ptr()) {
        Ok(p) => p,
        Err(payload) => {
            let m = crate::guard::panic_message(payload.as_ref());
            std::mem::forget(payload);
            orphan(&format!(
                "sahc_model_description_xml: panic while building the description: {m}"
            ));
            std::ptr::null()
        }
    }
}
