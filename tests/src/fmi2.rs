//! A minimal FMI 2.0 Co-Simulation importer for tests: loads every function of the CS API
//! from a shared library and wraps the calls a test needs. Written from the FMI 2.0.x headers
//! (`fmi2FunctionTypes.h`), independently of `fmi2_export`.
#![allow(non_camel_case_types, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_double, c_int, c_uint, c_void};
use std::path::Path;
use std::sync::Mutex;

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// `fmi2CallbackLogger` is variadic; the FMUs of this project always pass the message as
/// `"%s", msg`, so on x86-64 System V (variadic and fixed arguments share registers) the sixth
/// parameter below is that message. Other formats are recorded as given.
type Logger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Messages every loaded FMU logged: (instance, status, category, message).
pub static LOG: Mutex<Vec<(String, Status, String, String)>> = Mutex::new(Vec::new());

unsafe fn cstr(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

unsafe extern "C" fn logger(
    _env: *mut c_void,
    inst: *const c_char,
    st: Status,
    cat: *const c_char,
    fmt: *const c_char,
    arg: *const c_char,
) {
    let f = unsafe { cstr(fmt) };
    let msg = if f == "%s" { unsafe { cstr(arg) } } else { f };
    let entry = (unsafe { cstr(inst) }, st, unsafe { cstr(cat) }, msg);
    if std::env::var_os("FMI_TEST_VERBOSE").is_some() {
        eprintln!("[fmu log] {entry:?}");
    }
    LOG.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
}

unsafe extern "C" fn alloc(n: usize, size: usize) -> *mut c_void {
    unsafe { calloc(n, size) }
}
unsafe extern "C" fn dealloc(p: *mut c_void) {
    unsafe { free(p) }
}

/// The callback table passed to `fmi2Instantiate` (static: the FMU may keep the pointer).
pub static CALLBACKS: CallbackFunctions = CallbackFunctions {
    logger: Some(logger),
    allocate_memory: Some(alloc),
    free_memory: Some(dealloc),
    step_finished: None,
    component_environment: std::ptr::null_mut(),
};
// SAFETY: the table is immutable and holds only function pointers and a null pointer.
unsafe impl Sync for CallbackFunctions {}

/// Every function of the FMI 2.0 common + Co-Simulation API (as `fmi2Functions.h` names them).
pub const CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

type Vr = c_uint;

/// A loaded FMU binary.
pub struct Fmi2 {
    _lib: libloading::Library,
    get_version: unsafe extern "C" fn() -> *const c_char,
    get_types_platform: unsafe extern "C" fn() -> *const c_char,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    setup_experiment:
        unsafe extern "C" fn(Component, c_int, c_double, c_double, c_int, c_double) -> Status,
    enter_init: unsafe extern "C" fn(Component) -> Status,
    exit_init: unsafe extern "C" fn(Component) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    get_real: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_double) -> Status,
    set_real: unsafe extern "C" fn(Component, *const Vr, usize, *const c_double) -> Status,
    get_integer: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    get_boolean: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    do_step: unsafe extern "C" fn(Component, c_double, c_double, c_int) -> Status,
}

impl Fmi2 {
    /// Load `so`; every FMI 2.0 CS symbol must be present.
    pub fn load(so: &Path) -> Result<Fmi2, String> {
        // SAFETY: loading a test FMU; its initialisers are plain Rust.
        let lib = unsafe { libloading::Library::new(so) }
            .map_err(|e| format!("dlopen {}: {e}", so.display()))?;
        let missing: Vec<&str> = CS_FUNCTIONS
            .iter()
            .filter(|n| unsafe { lib.get::<*const c_void>(n.as_bytes()) }.is_err())
            .copied()
            .collect();
        if !missing.is_empty() {
            return Err(format!(
                "{}: missing FMI 2.0 CS symbols {missing:?}",
                so.display()
            ));
        }
        macro_rules! sym {
            ($n:literal) => {
                // SAFETY: the symbol exists (checked above) and has the fmi2Functions.h type.
                *unsafe { lib.get($n) }.map_err(|e| {
                    format!("{}: {}: {e}", so.display(), String::from_utf8_lossy($n))
                })?
            };
        }
        Ok(Fmi2 {
            get_version: sym!(b"fmi2GetVersion"),
            get_types_platform: sym!(b"fmi2GetTypesPlatform"),
            instantiate: sym!(b"fmi2Instantiate"),
            free_instance: sym!(b"fmi2FreeInstance"),
            setup_experiment: sym!(b"fmi2SetupExperiment"),
            enter_init: sym!(b"fmi2EnterInitializationMode"),
            exit_init: sym!(b"fmi2ExitInitializationMode"),
            terminate: sym!(b"fmi2Terminate"),
            get_real: sym!(b"fmi2GetReal"),
            set_real: sym!(b"fmi2SetReal"),
            get_integer: sym!(b"fmi2GetInteger"),
            get_boolean: sym!(b"fmi2GetBoolean"),
            do_step: sym!(b"fmi2DoStep"),
            _lib: lib,
        })
    }

    pub fn version(&self) -> String {
        unsafe { cstr((self.get_version)()) }
    }
    pub fn types_platform(&self) -> String {
        unsafe { cstr((self.get_types_platform)()) }
    }

    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, resource_uri, callbacks, visible=false,
    /// loggingOn=true)`; `None` when the FMU returns null.
    pub fn instantiate(&self, name: &str, guid: &str, resource_uri: &str) -> Option<Instance<'_>> {
        let (n, g, r) = (
            CString::new(name).ok()?,
            CString::new(guid).ok()?,
            CString::new(resource_uri).ok()?,
        );
        // SAFETY: valid C strings and a static callback table.
        let c =
            unsafe { (self.instantiate)(n.as_ptr(), 1, g.as_ptr(), r.as_ptr(), &CALLBACKS, 0, 1) };
        if c.is_null() {
            None
        } else {
            Some(Instance { f: self, c })
        }
    }
}

/// An instance; freed on drop.
pub struct Instance<'a> {
    f: &'a Fmi2,
    c: Component,
}

impl Instance<'_> {
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        unsafe {
            (self.f.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_initialization_mode(&mut self) -> Status {
        unsafe { (self.f.enter_init)(self.c) }
    }
    pub fn exit_initialization_mode(&mut self) -> Status {
        unsafe { (self.f.exit_init)(self.c) }
    }
    pub fn terminate(&mut self) -> Status {
        unsafe { (self.f.terminate)(self.c) }
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        unsafe { (self.f.do_step)(self.c, t, h, 1) }
    }
    pub fn get_real(&mut self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe { (self.f.get_real)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.f.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn get_integer(&mut self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        let s = unsafe { (self.f.get_integer)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }
    pub fn get_boolean(&mut self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        let s = unsafe { (self.f.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: c came from fmi2Instantiate of this library and is freed once.
        unsafe { (self.f.free_instance)(self.c) }
    }
}

/// Log messages recorded so far for instance `name`, as "status category: message" lines.
pub fn log_of(name: &str) -> String {
    LOG.lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .filter(|(i, ..)| i == name)
        .map(|(_, s, c, m)| format!("  [{s}] {c}: {m}"))
        .collect::<Vec<_>>()
        .join("\n")
}
