//! The recording logger handed to every instance: it keeps each message with its status and
//! category, and whether it was passed as data (format `"%s"`).

use fmi2_export::types::*;
use std::cell::RefCell;
use std::ffi::CStr;
use std::os::raw::{c_int, c_void};

/// One message the recording logger received.
#[derive(Debug, Clone)]
pub struct Logged {
    pub status: c_int,
    pub category: String,
    pub message: String,
    /// The format string was exactly `"%s"` (message passed as data).
    pub as_data: bool,
}

/// The messages of one harness; its address is the `componentEnvironment`.
pub(crate) struct Recorder {
    pub(crate) msgs: RefCell<Vec<Logged>>,
}

/// The recording logger. C declares the logger variadic; stable Rust cannot define a variadic
/// function, so this takes the one argument this layer always passes after `"%s"` and is cast
/// to the variadic pointer type. On the platforms this project targets (x86_64 / aarch64
/// Linux, x86_64 Windows) variadic and fixed integer/pointer arguments are passed alike.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: c_int,
    category: fmi2String,
    fmt: fmi2String,
    arg: fmi2String,
) {
    let s = |p: fmi2String| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let fmt = s(fmt);
    let as_data = fmt == "%s";
    let message = if as_data { s(arg) } else { fmt };
    if let Some(r) = unsafe { (env as *const Recorder).as_ref() } {
        if let Ok(mut m) = r.msgs.try_borrow_mut() {
            m.push(Logged {
                status,
                category: s(category),
                message,
                as_data,
            });
        }
    }
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    fmi2String,
);

/// The callback struct whose logger records into `env`.
pub(crate) fn recording_callbacks(env: *const Recorder) -> fmi2CallbackFunctions {
    // SAFETY: see `record`; same size, compatible calling convention for these arguments.
    let logger = unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(record as FixedLogger)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *mut c_void,
    }
}
