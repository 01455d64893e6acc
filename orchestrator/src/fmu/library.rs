//! Loading an FMU: unpack the `.fmu` archive into the private scratch directory, parse its
//! `modelDescription.xml`, load `binaries/linux64/<id>.so` and resolve the FMI 2.0 functions.
//! One [`FmuLibrary`] serves any number of instances.

use super::ffi::*;
use super::{FmuError, FmuSlave, LogSettings};
use modeldesc::ModelDescription;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One loaded FMU: unpacked directory, parsed description, loaded shared library.
/// Shared (`Arc`) by all its instances; the library is unloaded after the last one is freed.
pub struct FmuLibrary {
    /// The `.fmu` file (or directory) it came from, for messages.
    pub source: PathBuf,
    /// Unpack directory in the private scratch directory (removed on drop) — `None` when
    /// loaded from an unpacked directory.
    _dir: Option<crate::archive::Extracted>,
    pub(super) root: PathBuf,
    pub(super) md: Arc<ModelDescription>,
    pub(super) api: Fmi2Api,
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
    let mut zip = crate::archive::open(file).map_err(|e| err(e.to_string()))?;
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
            None => read_description(path, &root)?,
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
        let (lib, api) = load_library(path, &root, &id)?;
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

/// Parse `<root>/modelDescription.xml` of the FMU `path`.
fn read_description(path: &Path, root: &Path) -> Result<ModelDescription, FmuError> {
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
    modeldesc::from_xml(&path.display().to_string(), &xml).map_err(|e| FmuError::ModelDescription {
        file: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Load `<root>/binaries/linux64/<id>.so` of the FMU `path` and resolve its functions.
fn load_library(
    path: &Path,
    root: &Path,
    id: &str,
) -> Result<(libloading::Library, Fmi2Api), FmuError> {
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
    Ok((lib, api))
}

/// The FMI 2.0 functions of `lib`: the required ones, and the optional state and status ones.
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
