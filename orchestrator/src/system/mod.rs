//! System structure: which FMUs, how many instances, their connections and parameter values —
//! read from SSP 1.0 (`.ssd`, `.ssv`, `.ssp`) or OSP `OspSystemStructure.xml`, and checked on load
//! against each FMU's model description (names, types, causality/variability, units).

// `SystemError` names the file, line, element and value of what is wrong, so it is large; it is
// built at most once per load, never on a stepping path, where its size would matter.
#![allow(clippy::result_large_err)]

use std::path::PathBuf;

/// A value given to a variable of an instance (start value / parameter).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One simulator instance (SSP `<Component>`, OSP `<Simulator>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name, unique in the system.
    pub name: String,
    /// Path of the `.fmu` (absolute after loading; archives are unpacked to a temp dir).
    pub fmu: PathBuf,
    /// Step decimation: this instance steps every `decimation` base steps (multi-rate).
    pub decimation: u32,
    /// Start values / parameters, by variable name, in the order they were given.
    pub parameters: Vec<(String, Value)>,
}

/// One end of a connection.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Endpoint {
    pub instance: String,
    pub variable: String,
}

/// Output → input.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: Endpoint,
    pub to: Endpoint,
    /// Optional linear transformation (SSP `<ssc:LinearTransformation factor offset>`).
    pub factor: f64,
    pub offset: f64,
}

/// The whole system, as read from a file, before FMUs are instantiated.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    /// File the structure came from (for messages).
    pub source: PathBuf,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// Base communication step \[s\] (SSP DefaultExperiment annotation / OSP `BaseStepSize`).
    pub base_step: Option<f64>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// Algorithm name if the file states one ("jacobi", "gauss-seidel").
    pub algorithm: Option<String>,
}

mod attr;
pub mod check;
mod error;
pub mod osp;
pub mod ssp;
pub mod ssp_export;
pub mod xml;

pub use check::{check, check_with};
pub use error::{Problem, ProblemKind, SystemError};

use std::path::Path;

/// How [`load_with`] finds FMUs.
#[derive(Debug, Clone)]
pub struct LoadOptions {
    /// Directories searched, by file name, for an FMU that is not where its `source` points
    /// (an `.ssd` or `OspSystemStructure.xml` kept in the source tree names
    /// `resources/x.fmu`, while the packaged FMUs live in `target/fmu/`).
    pub fmu_dirs: Vec<PathBuf>,
    /// Fail with [`SystemError::MissingFmu`] when an FMU cannot be found (default). With
    /// `false` the structure is read alone, and [`Component::fmu`] is the path `source` names
    /// (inside an `.ssp`: `<archive>/<member>`, which is not a file on disk).
    pub require_fmus: bool,
}

impl Default for LoadOptions {
    /// FMUs must exist; searched where `source` points, then in each directory of the
    /// environment variable `SAHC_FMU_DIR` (`:`-separated), if set.
    fn default() -> Self {
        let fmu_dirs = std::env::var_os("SAHC_FMU_DIR")
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default();
        LoadOptions {
            fmu_dirs,
            require_fmus: true,
        }
    }
}

/// A place in a source file: the display name of the file (`salvage.ssp!SystemStructure.ssd`
/// for an archive member) and a 1-based line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Loc {
    pub file: String,
    pub line: usize,
}

/// A connector an SSD component declares (`<ssd:Connector name kind><ssc:Real unit/>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub instance: String,
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter`, `inout` (as written).
    pub kind: String,
    /// Declared type, `None` when the connector gives no type element.
    pub ty: Option<modeldesc::VarType>,
    /// Declared unit of a Real connector.
    pub unit: Option<String>,
    pub loc: Loc,
}

/// What a reader knows beyond [`SystemStructure`]: where each item is in the source, and the
/// connectors an SSD declares. [`check()`] re-reads this from `SystemStructure::source`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Detail {
    /// Display name of the main file.
    pub file: String,
    /// Line of each component, by instance name, in document order.
    pub components: Vec<(String, Loc)>,
    /// Location of each connection, in document order.
    pub connections: Vec<(Endpoint, Endpoint, Loc)>,
    /// Location of each value given: (instance, variable, where), in the order applied.
    pub parameters: Vec<(String, String, Loc)>,
    /// The `unit` an `.ssv` gives with a Real value: (instance, variable, unit, where).
    pub parameter_units: Vec<(String, String, String, Loc)>,
    /// SSD connectors, in document order (empty for OSP).
    pub connectors: Vec<Connector>,
    /// Instances that declare an `<ssd:Connectors>` list (their connections must use them).
    pub declares_connectors: Vec<String>,
}

impl Detail {
    /// Where instance `name` is declared.
    pub fn component(&self, name: &str) -> Option<&Loc> {
        self.components
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, l)| l)
    }
    /// Where the connection `from -> to` is declared (the first such).
    pub fn connection(&self, from: &Endpoint, to: &Endpoint) -> Option<&Loc> {
        self.connections
            .iter()
            .find(|(f, t, _)| f == from && t == to)
            .map(|(_, _, l)| l)
    }
    /// Where the value for `instance.variable` is given (the last such: it wins).
    pub fn parameter(&self, instance: &str, variable: &str) -> Option<&Loc> {
        self.parameters
            .iter()
            .rev()
            .find(|(i, v, _)| i == instance && v == variable)
            .map(|(_, _, l)| l)
    }
}

/// A structure with its [`Detail`].
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    pub system: SystemStructure,
    pub detail: Detail,
}

/// Read a system structure, choosing the reader by extension: `.ssp` (SSP archive), `.ssd`
/// (SSP description), `.xml` (OSP `OspSystemStructure.xml`), or a directory holding
/// `SystemStructure.ssd`. FMUs are found as [`LoadOptions::default`] says.
pub fn load(path: impl AsRef<Path>) -> Result<SystemStructure, SystemError> {
    Ok(load_with(path, &LoadOptions::default())?.system)
}

/// [`load`] with explicit options, returning the [`Detail`] too.
pub fn load_with(path: impl AsRef<Path>, opts: &LoadOptions) -> Result<Loaded, SystemError> {
    let path = path.as_ref();
    if path.is_dir() {
        return ssp::read_ssd(&path.join(ssp::SSD_NAME), opts);
    }
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("ssp") => ssp::read_archive(path, opts),
        Some("ssd") => ssp::read_ssd(path, opts),
        Some("xml") => osp::read(path, opts),
        _ => Err(SystemError::UnknownFormat {
            file: path.display().to_string(),
        }),
    }
}

/// Resolve a `source` attribute (a relative path, or a `file:` URI) against `base`.
pub(crate) fn resolve_source(base: &Path, source: &str) -> PathBuf {
    let s = source
        .strip_prefix("file://")
        .or_else(|| source.strip_prefix("file:"))
        .unwrap_or(source);
    let p = Path::new(s);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

/// Find the FMU `source` names: at `base/source`, else by file name in `opts.fmu_dirs`.
/// `None` when it is nowhere.
pub(crate) fn find_fmu(base: &Path, source: &str, opts: &LoadOptions) -> Option<PathBuf> {
    let direct = resolve_source(base, source);
    if direct.is_file() {
        return Some(absolute(&direct));
    }
    let name = direct.file_name()?;
    opts.fmu_dirs
        .iter()
        .map(|d| d.join(name))
        .find(|p| p.is_file())
        .map(|p| absolute(&p))
}

pub(crate) fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

#[cfg(test)]
mod tests;
