//! `export_fmu!` in a crate that denies unsafe code: the symbols exist under their C names and
//! run the whole sequence.
#![deny(unsafe_code)]

mod common;

fmi2_export::export_fmu!(common::Lag);

#[allow(unsafe_code)]
mod c_side {
    use fmi2_export::types::*;
    use std::ffi::CStr;
    use std::os::raw::c_char;

    extern "C" {
        fn fmi2GetVersion() -> *const c_char;
        fn fmi2GetTypesPlatform() -> *const c_char;
    }

    #[test]
    fn version_and_platform_symbols() {
        unsafe {
            assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
            assert_eq!(
                CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
                "default"
            );
        }
    }

    #[test]
    fn exported_do_step_is_the_abi_function() {
        fmi2_export::log::capture_orphan_messages();
        use super::__fmi2_export_symbols as s;
        let f: fmi2DoStepTYPE = s::fmi2DoStep;
        // null instance through the exported symbol: an error, no crash
        assert_eq!(
            unsafe { f(std::ptr::null_mut(), 0.0, 0.1, fmi2True) },
            fmi2Error
        );
    }
}
