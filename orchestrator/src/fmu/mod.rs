//! FMU import: unpack a `.fmu` archive to a temporary directory, parse its
//! `modelDescription.xml` with [`modeldesc::from_xml`], load `binaries/linux64/<id>.so` once,
//! and create any number of Co-Simulation instances ([`FmuSlave`]) from the one loaded library
//! (the salvage system has 9 SAHC cylinders of one FMU).
//!
//! All `unsafe` of the master is in this module and [`ffi`]. Log messages from the FMU's
//! logger callback are formatted by a C shim (csrc/fmi2_logger.c, `vsnprintf`) and collected
//! per instance; the last ones are attached to the error of a failing call.

pub mod ffi;
mod once;

pub use crate::slave::LogCounts;
use crate::slave::{check_len, LogMessage, Slave, SlaveError, StateHandle, StepOutcome};
use ffi::*;
use modeldesc::ModelDescription;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Why an FMU could not be loaded or instantiated. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("{file}: cannot read FMU archive: {message}")]
    Archive { file: PathBuf, message: String },
    #[error("{file}: no modelDescription.xml in the archive (an FMU is a zip with modelDescription.xml at its root)")]
    MissingModelDescription { file: PathBuf },
    #[error("{file}: modelDescription.xml: {message}")]
    ModelDescription { file: PathBuf, message: String },
    #[error("{file}: not an FMI 2.0 Co-Simulation FMU: {message}")]
    NotCoSimulation { file: PathBuf, message: String },
    #[error("{file}: shared library {library} expected in the archive: {message}")]
    Library {
        file: PathBuf,
        library: String,
        message: String,
    },
    #[error("{file}: shared library lacks FMI function {symbol}")]
    MissingSymbol { file: PathBuf, symbol: String },
    #[error("{file}: fmi2Instantiate returned NULL for instance {instance}{}", fmt_msgs(.messages))]
    Instantiate {
        file: PathBuf,
        instance: String,
        messages: Vec<String>,
    },
    #[error("{file}: invalid instance name {instance:?} (contains a NUL byte)")]
    InstanceName { file: PathBuf, instance: String },
}

fn fmt_msgs(m: &[String]) -> String {
    if m.is_empty() {
        String::new()
    } else {
        format!(": {}", m.join(" | "))
    }
}

/// One loaded FMU: unpacked directory, parsed description, loaded shared library.
/// Shared (`Arc`) by all its instances; the library is unloaded after the last one is freed.
pub struct FmuLibrary {
    /// The `.fmu` file (or directory) it came from, for messages.
    pub source: PathBuf,
    /// Unpack directory in the private scratch directory (removed on drop) — `None` when
    /// loaded from an unpacked directory.
    _dir: Option<crate::archive::Extracted>,
    root: PathBuf,
    md: Arc<ModelDescription>,
    api: Fmi2Api,
    _lib: libloading::Library,
}

// The function table is plain code pointers; the library handle is thread-safe (dlopen).
unsafe impl Send for FmuLibrary {}
unsafe impl Sync for FmuLibrary {}

/// Unpack a zip archive into a private directory, within the archive limits
/// ([`crate::archive`]), refusing entries that escape it.
fn unpack(file: &Path) -> Result<crate::archive::Extracted, FmuError> {
    let err = |m: String| FmuError::Archive {
        file: file.to_path_buf(),
        message: m,
    };
    let meta = std::fs::metadata(file).map_err(|e| err(e.to_string()))?;
    if !meta.is_file() {
        return Err(err("not a regular file".into()));
    }
    let f = std::fs::File::open(file).map_err(|e| err(e.to_string()))?;
    let mut zip =
        zip::ZipArchive::new(std::io::BufReader::new(f)).map_err(|e| err(e.to_string()))?;
    let limits = crate::archive::policy().limits;
    crate::archive::extract(&mut zip, "fmu-", &limits).map_err(err)
}

/// `file:///...` URI of a directory, percent-encoding what is not unreserved.
pub fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                s.push(b as char)
            }
            _ => s.push_str(&format!("%{b:02X}")),
        }
    }
    s
}

impl FmuLibrary {
    /// Load a `.fmu` archive (or an already unpacked FMU directory), parsing its description.
    pub fn load(path: &Path) -> Result<Arc<FmuLibrary>, FmuError> {
        Self::load_impl(path, None)
    }

    /// Load with a model description given by the caller instead of parsing the archive's
    /// (used by tests and for FMUs whose XML the parser cannot yet read).
    pub fn load_with_description(
        path: &Path,
        md: ModelDescription,
    ) -> Result<Arc<FmuLibrary>, FmuError> {
        Self::load_impl(path, Some(md))
    }

    fn load_impl(path: &Path, md: Option<ModelDescription>) -> Result<Arc<FmuLibrary>, FmuError> {
        let (dir, root) = if path.is_dir() {
            (None, path.to_path_buf())
        } else {
            let dir = unpack(path)?;
            let root = dir.path().to_path_buf();
            (Some(dir), root)
        };
        let md = match md {
            Some(m) => m,
            None => {
                let mdp = root.join("modelDescription.xml");
                let xml = match crate::input::read_text(&mdp, crate::input::MAX_TEXT_BYTES) {
                    Ok(x) => x,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                        return Err(FmuError::MissingModelDescription {
                            file: path.to_path_buf(),
                        })
                    }
                    Err(e) => {
                        return Err(FmuError::ModelDescription {
                            file: path.to_path_buf(),
                            message: e.to_string(),
                        })
                    }
                };
                modeldesc::from_xml(&path.display().to_string(), &xml).map_err(|e| {
                    FmuError::ModelDescription {
                        file: path.to_path_buf(),
                        message: e.to_string(),
                    }
                })?
            }
        };
        if !md.fmi_version.starts_with("2.") {
            return Err(FmuError::NotCoSimulation {
                file: path.to_path_buf(),
                message: format!("fmiVersion {:?}, 2.0 expected", md.fmi_version),
            });
        }
        let id = md.model_identifier().to_string();
        if id.is_empty() || id.contains('/') || id.contains("..") {
            return Err(FmuError::NotCoSimulation {
                file: path.to_path_buf(),
                message: format!("invalid modelIdentifier {id:?}"),
            });
        }
        let libpath = root
            .join("binaries")
            .join("linux64")
            .join(format!("{id}.so"));
        let libname = format!("binaries/linux64/{id}.so");
        if !libpath.is_file() {
            return Err(FmuError::Library {
                file: path.to_path_buf(),
                library: libname,
                message: "not found".into(),
            });
        }
        // SAFETY: loading a shared library runs its initialisers; an FMU is trusted code.
        let lib = unsafe { libloading::Library::new(&libpath) }.map_err(|e| FmuError::Library {
            file: path.to_path_buf(),
            library: libname.clone(),
            message: e.to_string(),
        })?;
        let api = resolve(&lib, path)?;
        Ok(Arc::new(FmuLibrary {
            source: path.to_path_buf(),
            _dir: dir,
            root,
            md: Arc::new(md),
            api,
            _lib: lib,
        }))
    }

    /// The parsed model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.md
    }

    /// Directory the FMU was unpacked to.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Raw function table (for the FFI-overhead benchmark).
    pub fn api(&self) -> &Fmi2Api {
        &self.api
    }

    /// Create a Co-Simulation instance named `instance`, logging off (`loggingOn = fmi2False`).
    pub fn instantiate(self: &Arc<Self>, instance: &str) -> Result<FmuSlave, FmuError> {
        FmuSlave::new(self.clone(), instance, &LogSettings::default())
    }

    /// Create an instance with the given log settings.
    pub fn instantiate_logged(
        self: &Arc<Self>,
        instance: &str,
        log: &LogSettings,
    ) -> Result<FmuSlave, FmuError> {
        FmuSlave::new(self.clone(), instance, log)
    }
}

fn resolve(lib: &libloading::Library, file: &Path) -> Result<Fmi2Api, FmuError> {
    fn req<T: Copy>(lib: &libloading::Library, file: &Path, name: &str) -> Result<T, FmuError> {
        // SAFETY: the symbol type is the FMI 2.0 signature of that name.
        unsafe { lib.get::<T>(name.as_bytes()) }
            .map(|s| *s)
            .map_err(|_| FmuError::MissingSymbol {
                file: file.to_path_buf(),
                symbol: name.into(),
            })
    }
    fn opt<T: Copy>(lib: &libloading::Library, name: &str) -> Option<T> {
        // SAFETY: as above.
        unsafe { lib.get::<T>(name.as_bytes()) }.ok().map(|s| *s)
    }
    Ok(Fmi2Api {
        instantiate: req(lib, file, "fmi2Instantiate")?,
        free_instance: req(lib, file, "fmi2FreeInstance")?,
        set_debug_logging: req(lib, file, "fmi2SetDebugLogging")?,
        setup_experiment: req(lib, file, "fmi2SetupExperiment")?,
        enter_initialization_mode: req(lib, file, "fmi2EnterInitializationMode")?,
        exit_initialization_mode: req(lib, file, "fmi2ExitInitializationMode")?,
        terminate: req(lib, file, "fmi2Terminate")?,
        get_real: req(lib, file, "fmi2GetReal")?,
        get_integer: req(lib, file, "fmi2GetInteger")?,
        get_boolean: req(lib, file, "fmi2GetBoolean")?,
        get_string: req(lib, file, "fmi2GetString")?,
        set_real: req(lib, file, "fmi2SetReal")?,
        set_integer: req(lib, file, "fmi2SetInteger")?,
        set_boolean: req(lib, file, "fmi2SetBoolean")?,
        set_string: req(lib, file, "fmi2SetString")?,
        do_step: req(lib, file, "fmi2DoStep")?,
        get_fmu_state: opt(lib, "fmi2GetFMUstate"),
        set_fmu_state: opt(lib, "fmi2SetFMUstate"),
        free_fmu_state: opt(lib, "fmi2FreeFMUstate"),
        serialized_fmu_state_size: opt(lib, "fmi2SerializedFMUstateSize"),
        serialize_fmu_state: opt(lib, "fmi2SerializeFMUstate"),
        deserialize_fmu_state: opt(lib, "fmi2DeSerializeFMUstate"),
        get_boolean_status: opt(lib, "fmi2GetBooleanStatus"),
        get_real_status: opt(lib, "fmi2GetRealStatus"),
    })
}

/// A writer shared by the instances that echo their log messages (stderr or a log file).
pub type LogWriter = Arc<Mutex<dyn std::io::Write + Send>>;

/// What the FMUs are asked to log and where their messages go.
///
/// Off by default: instances are created with `loggingOn = fmi2False` (as fmpy and libcosim
/// do), so an FMU forwards only Discard/Error/Fatal messages, which are counted and attached
/// to the error of the failing call. With `enabled`, the FMU is created with
/// `loggingOn = fmi2True`, or, when `categories` are given, its listed categories are
/// switched on with `fmi2SetDebugLogging`; every message is then written to `writer` as it
/// arrives, one line `instance [status] category: message`.
#[derive(Clone, Default)]
pub struct LogSettings {
    pub enabled: bool,
    /// Categories to switch on (empty: all of them).
    pub categories: Vec<String>,
    /// Where messages are written as they arrive (`None`: counted and kept for error reports).
    pub writer: Option<LogWriter>,
}

/// Per-instance log sink; its address is the FMI `componentEnvironment`. Bounded and O(1) per
/// message: counters, the last [`LOG_KEEP`] messages in a ring (for error reports), and the
/// optional echo to a writer.
struct LogSink {
    instance: String,
    recent: Mutex<std::collections::VecDeque<LogMessage>>,
    counts: [std::sync::atomic::AtomicU64; 4],
    writer: Option<LogWriter>,
}

/// Most messages kept per instance for error reports (older ones are dropped).
const LOG_KEEP: usize = 16;

fn status_word(status: i32) -> &'static str {
    match status {
        FMI2_OK => "ok",
        FMI2_WARNING => "warning",
        FMI2_DISCARD => "discard",
        FMI2_ERROR => "error",
        FMI2_FATAL => "fatal",
        _ => "pending",
    }
}

impl LogSink {
    fn new(instance: &str, writer: Option<LogWriter>) -> LogSink {
        LogSink {
            instance: instance.to_string(),
            recent: Mutex::new(std::collections::VecDeque::with_capacity(LOG_KEEP)),
            counts: Default::default(),
            writer,
        }
    }

    fn receive(&self, status: i32, category: &str, message: &str) {
        use std::sync::atomic::Ordering::Relaxed;
        let k = match status {
            FMI2_WARNING => 1,
            FMI2_DISCARD => 2,
            FMI2_ERROR | FMI2_FATAL => 3,
            _ => 0,
        };
        self.counts[k].fetch_add(1, Relaxed);
        if let Some(w) = &self.writer {
            if let Ok(mut w) = w.lock() {
                // a closed stderr or a full disk must not stop the run
                let _ = writeln!(
                    w,
                    "{} [{}] {}: {}",
                    self.instance,
                    status_word(status),
                    category,
                    message
                );
            }
        }
        if let Ok(mut v) = self.recent.lock() {
            if v.len() >= LOG_KEEP {
                v.pop_front();
            }
            v.push_back(LogMessage {
                status,
                category: category.to_string(),
                message: message.to_string(),
            });
        }
    }

    fn counts(&self) -> LogCounts {
        use std::sync::atomic::Ordering::Relaxed;
        LogCounts {
            info: self.counts[0].load(Relaxed),
            warnings: self.counts[1].load(Relaxed),
            discards: self.counts[2].load(Relaxed),
            errors: self.counts[3].load(Relaxed),
            warning_returns: 0,
        }
    }
}

/// Called by the C shim with a formatted message. Never unwinds into C.
#[no_mangle]
pub extern "C" fn sahc_master_log_sink(
    env: *mut std::os::raw::c_void,
    _instance: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: env is the address of a LogSink boxed by FmuSlave, alive while the instance is.
        let sink = unsafe { &*(env as *const LogSink) };
        let cstr = |p: *const c_char| -> std::borrow::Cow<'_, str> {
            if p.is_null() {
                std::borrow::Cow::Borrowed("")
            } else {
                // SAFETY: FMI strings are NUL-terminated and live for the callback.
                unsafe { CStr::from_ptr(p) }.to_string_lossy()
            }
        };
        sink.receive(status, &cstr(category), &cstr(message));
    });
}

/// One FMI 2.0 Co-Simulation instance, implementing [`Slave`].
pub struct FmuSlave {
    lib: Arc<FmuLibrary>,
    name: String,
    c: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
    sink: Box<LogSink>,
    states: Vec<fmi2FMUstate>,
    /// Set after an fmi2Fatal: only fmi2FreeInstance is allowed then.
    poisoned: bool,
    bool_buf: Vec<fmi2Boolean>,
    /// Held while the instance lives when the FMU is `canBeInstantiatedOnlyOncePerProcess`.
    _once: Option<once::OnlyOnce>,
    /// Calls that returned fmi2Warning.
    warning_returns: u64,
}

// An FMI instance may be moved between threads as long as calls do not overlap (FMI 2.0
// sect. 2.1.2 for FMUs not flagged canBeInstantiatedOnlyOncePerProcess); &mut self ensures it.
unsafe impl Send for FmuSlave {}

impl FmuSlave {
    fn new(lib: Arc<FmuLibrary>, instance: &str, log: &LogSettings) -> Result<FmuSlave, FmuError> {
        let name_c = CString::new(instance).map_err(|_| FmuError::InstanceName {
            file: lib.source.clone(),
            instance: instance.into(),
        })?;
        let only_once = if lib
            .md
            .co_simulation
            .can_be_instantiated_only_once_per_process
        {
            Some(
                once::OnlyOnce::acquire(&lib.md.guid, instance).map_err(|other| {
                    FmuError::Instantiate {
                        file: lib.source.clone(),
                        instance: instance.into(),
                        messages: vec![format!(
                            "the FMU is canBeInstantiatedOnlyOncePerProcess and instance {other} of it exists in this process"
                        )],
                    }
                })?,
            )
        } else {
            None
        };
        let guid = CString::new(lib.md.guid.clone()).unwrap_or_default();
        let res = CString::new(file_uri(&lib.root.join("resources"))).unwrap_or_default();
        let sink = Box::new(LogSink::new(instance, log.writer.clone()));
        let mut cats = Vec::with_capacity(log.categories.len());
        for c in &log.categories {
            cats.push(CString::new(c.as_str()).map_err(|_| FmuError::Instantiate {
                file: lib.source.clone(),
                instance: instance.into(),
                messages: vec![format!("log category {c:?} contains a NUL byte")],
            })?);
        }
        let logging_on = log.enabled && cats.is_empty();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(sahc_master_fmi2_logger),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut _,
        });
        // SAFETY: all strings are NUL-terminated and live across the call; callbacks is boxed
        // and kept in the FmuSlave for the instance's lifetime, as FMI 2.0 requires.
        let c = unsafe {
            (lib.api.instantiate)(
                name_c.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                0,
                logging_on as fmi2Boolean,
            )
        };
        if c.is_null() {
            let messages = sink
                .recent
                .lock()
                .map(|v| v.iter().map(|m| m.message.clone()).collect())
                .unwrap_or_default();
            return Err(FmuError::Instantiate {
                file: lib.source.clone(),
                instance: instance.into(),
                messages,
            });
        }
        let slave = FmuSlave {
            lib,
            name: instance.into(),
            c,
            _callbacks: callbacks,
            sink,
            states: Vec::new(),
            poisoned: false,
            bool_buf: Vec::new(),
            _once: only_once,
            warning_returns: 0,
        };
        if log.enabled && !cats.is_empty() {
            let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
            // SAFETY: live instance; `ptrs` holds cats.len() NUL-terminated strings alive
            // across the call.
            let s =
                unsafe { (slave.lib.api.set_debug_logging)(slave.c, 1, ptrs.len(), ptrs.as_ptr()) };
            if s != FMI2_OK && s != FMI2_WARNING {
                let messages = slave.recent_messages();
                return Err(FmuError::Instantiate {
                    file: slave.lib.source.clone(),
                    instance: instance.into(),
                    messages: std::iter::once(format!(
                        "fmi2SetDebugLogging({}) returned {}",
                        log.categories.join(", "),
                        status_name(s)
                    ))
                    .chain(messages)
                    .collect(),
                });
            }
        }
        Ok(slave)
    }

    /// Log messages and warning returns of this instance so far.
    pub fn log_counts(&self) -> LogCounts {
        LogCounts {
            warning_returns: self.warning_returns,
            ..self.sink.counts()
        }
    }

    /// The library this instance came from.
    pub fn library(&self) -> &Arc<FmuLibrary> {
        &self.lib
    }

    /// Raw component pointer (for the FFI-overhead benchmark).
    pub fn raw_component(&self) -> fmi2Component {
        self.c
    }

    fn recent_messages(&self) -> Vec<String> {
        self.sink
            .recent
            .lock()
            .map(|v| {
                v.iter()
                    .rev()
                    .take(5)
                    .rev()
                    .map(|m| format!("[{}] {}", m.category, m.message))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Map a returned status to a result (the OK path inline, the rest out of line).
    #[inline]
    fn check(&mut self, call: &'static str, s: fmi2Status) -> Result<(), SlaveError> {
        if s == FMI2_OK {
            return Ok(());
        }
        self.check_status(call, s)
    }

    #[cold]
    #[inline(never)]
    fn check_status(&mut self, call: &'static str, s: fmi2Status) -> Result<(), SlaveError> {
        match s {
            FMI2_OK => Ok(()),
            FMI2_WARNING => {
                self.warning_returns += 1;
                Ok(())
            }
            other => {
                if other == FMI2_FATAL {
                    self.poisoned = true;
                }
                Err(SlaveError::Failed {
                    instance: self.name.clone(),
                    call,
                    status: status_name(other),
                    messages: self.recent_messages(),
                })
            }
        }
    }

    /// After `fmi2Discard`: does the slave ask to end the simulation
    /// (`fmi2GetBooleanStatus(fmi2Terminated)`), and until when did it step
    /// (`fmi2GetRealStatus(fmi2LastSuccessfulTime)`)? A missing function or a status other
    /// than OK counts as "no" / "unknown".
    fn discard_outcome(&mut self) -> StepOutcome {
        let mut terminated: fmi2Boolean = 0;
        let asked = match self.lib.api.get_boolean_status {
            // SAFETY: live instance in the stepFailed state, where status queries are allowed.
            Some(f) => (unsafe { f(self.c, FMI2_TERMINATED, &mut terminated) }) == FMI2_OK,
            None => false,
        };
        if !(asked && terminated != 0) {
            return StepOutcome::Discard;
        }
        let mut t: fmi2Real = f64::NAN;
        let known = match self.lib.api.get_real_status {
            // SAFETY: as above.
            Some(f) => (unsafe { f(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }) == FMI2_OK,
            None => false,
        };
        StepOutcome::Terminated {
            last_successful_time: if known && t.is_finite() {
                Some(t)
            } else {
                None
            },
        }
    }

    #[inline]
    fn guard(&self, call: &'static str) -> Result<(), SlaveError> {
        if self.poisoned {
            Err(Self::poisoned_error(&self.name, call))
        } else {
            Ok(())
        }
    }

    #[cold]
    #[inline(never)]
    fn poisoned_error(name: &str, call: &'static str) -> SlaveError {
        SlaveError::Failed {
            instance: name.to_string(),
            call,
            status: "instance is poisoned by an earlier fmi2Fatal".into(),
            messages: Vec::new(),
        }
    }

    fn unsupported(&self, call: &'static str, what: &str) -> SlaveError {
        SlaveError::Unsupported {
            instance: self.name.clone(),
            call,
            reason: format!("{} does not export {what}", self.lib.source.display()),
        }
    }

    fn state(&self, call: &'static str, h: StateHandle) -> Result<fmi2FMUstate, SlaveError> {
        match self.states.get(h.0) {
            Some(s) if !s.is_null() => Ok(*s),
            _ => Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call,
                reason: format!("no saved state {}", h.0),
            }),
        }
    }

    fn store_state(&mut self, s: fmi2FMUstate) -> StateHandle {
        if let Some(i) = self.states.iter().position(|x| x.is_null()) {
            self.states[i] = s;
            StateHandle(i)
        } else {
            self.states.push(s);
            StateHandle(self.states.len() - 1)
        }
    }
}

impl Drop for FmuSlave {
    fn drop(&mut self) {
        // SAFETY: c is a live instance; after fmi2Fatal only FreeInstance is allowed.
        unsafe {
            if !self.poisoned {
                if let Some(f) = self.lib.api.free_fmu_state {
                    for s in self.states.iter_mut().filter(|s| !s.is_null()) {
                        f(self.c, s);
                    }
                }
            }
            (self.lib.api.free_instance)(self.c);
        }
    }
}

impl Slave for FmuSlave {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn model_description(&self) -> &ModelDescription {
        &self.lib.md
    }
    fn setup(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError> {
        self.guard("fmi2SetupExperiment")?;
        // SAFETY: live instance, plain values.
        let s = unsafe {
            (self.lib.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }
    fn enter_initialization(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2EnterInitializationMode")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.enter_initialization_mode)(self.c) };
        self.check("fmi2EnterInitializationMode", s)
    }
    fn exit_initialization(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2ExitInitializationMode")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.exit_initialization_mode)(self.c) };
        self.check("fmi2ExitInitializationMode", s)
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2SetReal", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2SetReal")?;
        // SAFETY: slices of equal length nvr.
        let s = unsafe { (self.lib.api.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2GetReal", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2GetReal")?;
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2SetInteger", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2SetInteger")?;
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.set_integer)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }
    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2GetInteger", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2GetInteger")?;
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.get_integer)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2SetBoolean", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2SetBoolean")?;
        self.bool_buf.clear();
        self.bool_buf
            .extend(values.iter().map(|&b| b as fmi2Boolean));
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.set_boolean)(self.c, vr.as_ptr(), vr.len(), self.bool_buf.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2GetBoolean", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2GetBoolean")?;
        self.bool_buf.clear();
        self.bool_buf.resize(vr.len(), 0);
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), self.bool_buf.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)?;
        for (o, b) in values.iter_mut().zip(&self.bool_buf) {
            *o = *b != 0;
        }
        Ok(())
    }
    fn set_string(&mut self, vr: &[u32], values: &[String]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2SetString", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2SetString")?;
        let mut owned = Vec::with_capacity(values.len());
        for v in values {
            owned.push(CString::new(v.as_str()).map_err(|_| SlaveError::Failed {
                instance: self.name.clone(),
                call: "fmi2SetString",
                status: format!("value {v:?} contains a NUL byte"),
                messages: Vec::new(),
            })?);
        }
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: slices of equal length nvr; strings live across the call.
        let s = unsafe { (self.lib.api.set_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.check("fmi2SetString", s)
    }
    fn get_string(&mut self, vr: &[u32], values: &mut [String]) -> Result<(), SlaveError> {
        check_len(&self.name, "fmi2GetString", vr.len(), values.len())?;
        if vr.is_empty() {
            return Ok(());
        }
        self.guard("fmi2GetString")?;
        let mut ptrs: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.get_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        for (o, p) in values.iter_mut().zip(&ptrs) {
            *o = if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU returns NUL-terminated strings valid until the next call.
                unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned()
            };
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, SlaveError> {
        self.guard("fmi2DoStep")?;
        // SAFETY: live instance, plain values.
        let s = unsafe { (self.lib.api.do_step)(self.c, t, h, 1) };
        if s == FMI2_DISCARD {
            return Ok(self.discard_outcome());
        }
        self.check("fmi2DoStep", s)?;
        Ok(StepOutcome::Complete)
    }
    fn save_state(&mut self) -> Result<StateHandle, SlaveError> {
        self.guard("fmi2GetFMUstate")?;
        let f = self
            .lib
            .api
            .get_fmu_state
            .ok_or_else(|| self.unsupported("fmi2GetFMUstate", "fmi2GetFMUstate"))?;
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: st is a null state, so the FMU allocates a new one.
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        if st.is_null() {
            return Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "fmi2GetFMUstate",
                reason: "FMU returned a NULL state".into(),
            });
        }
        Ok(self.store_state(st))
    }
    fn update_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2GetFMUstate")?;
        let f = self
            .lib
            .api
            .get_fmu_state
            .ok_or_else(|| self.unsupported("fmi2GetFMUstate", "fmi2GetFMUstate"))?;
        let mut st = self.state("fmi2GetFMUstate", h)?;
        // SAFETY: st is a state of this instance; the FMU overwrites it in place.
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        if let Some(slot) = self.states.get_mut(h.0) {
            *slot = st;
        }
        Ok(())
    }
    fn restore_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2SetFMUstate")?;
        let f = self
            .lib
            .api
            .set_fmu_state
            .ok_or_else(|| self.unsupported("fmi2SetFMUstate", "fmi2SetFMUstate"))?;
        let st = self.state("fmi2SetFMUstate", h)?;
        // SAFETY: st is a state of this instance.
        let s = unsafe { f(self.c, st) };
        self.check("fmi2SetFMUstate", s)
    }
    fn release_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2FreeFMUstate")?;
        let f = self
            .lib
            .api
            .free_fmu_state
            .ok_or_else(|| self.unsupported("fmi2FreeFMUstate", "fmi2FreeFMUstate"))?;
        let mut st = self.state("fmi2FreeFMUstate", h)?;
        // SAFETY: st is a state of this instance; freed once (slot is nulled).
        let s = unsafe { f(self.c, &mut st) };
        if let Some(slot) = self.states.get_mut(h.0) {
            *slot = std::ptr::null_mut();
        }
        self.check("fmi2FreeFMUstate", s)
    }
    fn serialize_state(&mut self, h: StateHandle) -> Result<Vec<u8>, SlaveError> {
        self.guard("fmi2SerializeFMUstate")?;
        let (Some(size_f), Some(ser_f)) = (
            self.lib.api.serialized_fmu_state_size,
            self.lib.api.serialize_fmu_state,
        ) else {
            return Err(self.unsupported(
                "fmi2SerializeFMUstate",
                "fmi2SerializedFMUstateSize/fmi2SerializeFMUstate",
            ));
        };
        let st = self.state("fmi2SerializeFMUstate", h)?;
        let mut n = 0usize;
        // SAFETY: st is a state of this instance.
        let s = unsafe { size_f(self.c, st, &mut n) };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf has n bytes.
        let s = unsafe { ser_f(self.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(buf)
    }
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle, SlaveError> {
        self.guard("fmi2DeSerializeFMUstate")?;
        let f = self.lib.api.deserialize_fmu_state.ok_or_else(|| {
            self.unsupported("fmi2DeSerializeFMUstate", "fmi2DeSerializeFMUstate")
        })?;
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes is a valid buffer of its length; the FMU allocates the state.
        let s = unsafe {
            f(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        self.check("fmi2DeSerializeFMUstate", s)?;
        if st.is_null() {
            return Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "fmi2DeSerializeFMUstate",
                reason: "FMU returned a NULL state".into(),
            });
        }
        Ok(self.store_state(st))
    }
    fn time(&mut self) -> Option<f64> {
        let f = self.lib.api.get_real_status?;
        if self.poisoned {
            return None;
        }
        let mut t = f64::NAN;
        // SAFETY: live instance; t is a valid out-pointer.
        let s = unsafe { f(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        // A slave that does not know its time (some report OK with NaN) is not checked.
        (s == FMI2_OK && t.is_finite()).then_some(t)
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2Terminate")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.terminate)(self.c) };
        self.check("fmi2Terminate", s)
    }
    fn take_log(&mut self) -> Vec<LogMessage> {
        self.sink
            .recent
            .lock()
            .map(|mut v| v.drain(..).collect())
            .unwrap_or_default()
    }
    fn log_counts(&self) -> LogCounts {
        FmuSlave::log_counts(self)
    }
}
