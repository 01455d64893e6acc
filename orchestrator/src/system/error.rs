//! Errors of reading and checking a system structure. Each names the file, the line where known,
//! the element / instance / variable, and what was expected.

use std::fmt;
use std::path::PathBuf;

/// A system file that could not be read, or a system that does not fit its FMUs.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    /// The system file itself could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// Not well-formed XML (or a namespace prefix that is not declared).
    #[error("{file}:{line}: invalid XML: {message}")]
    Xml {
        file: String,
        line: usize,
        message: String,
    },
    /// Well-formed XML that is not what the format expects (missing attribute, bad number,
    /// unknown element, unsupported feature).
    #[error("{file}:{line}: <{element}>: {message}")]
    Schema {
        file: String,
        line: usize,
        element: String,
        message: String,
    },
    /// A component's `.fmu` does not exist: not at `path` (where `source` points), nor by file
    /// name in any of `searched` ([`super::LoadOptions::fmu_dirs`]).
    #[error(
        "{file}:{line}: component {instance}: FMU source=\"{source_attr}\" not found at {}{}",
        path.display(),
        searched_text(searched)
    )]
    MissingFmu {
        file: String,
        line: usize,
        instance: String,
        source_attr: String,
        path: PathBuf,
        searched: Vec<PathBuf>,
    },
    /// A referenced file other than an FMU (an `.ssv` parameter set) could not be read.
    #[error("{file}:{line}: <{element}>: cannot read {}: {source}", path.display())]
    MissingFile {
        file: String,
        line: usize,
        element: String,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// An `.ssp` that is not a readable zip, or lacks `SystemStructure.ssd`.
    #[error("{file}: broken SSP archive: {message}")]
    Archive { file: String, message: String },
    /// OSP: a simulator's `stepSize` is not an integer multiple of `BaseStepSize`.
    #[error(
        "{file}:{line}: simulator {simulator}: stepSize {step_size} is not an integer multiple of BaseStepSize {base_step} (ratio {ratio})"
    )]
    StepRatio {
        file: String,
        line: usize,
        simulator: String,
        step_size: f64,
        base_step: f64,
        ratio: f64,
    },
    /// The path's extension is none of `.ssp`, `.ssd`, `.xml`.
    #[error("{file}: unknown system file type: expected .ssp, .ssd or .xml (OspSystemStructure)")]
    UnknownFormat { file: String },
    /// [`super::check()`] found problems; all of them are listed.
    #[error("{file}: {} problem(s):\n{}", problems.len(), ProblemList(problems))]
    Invalid {
        file: String,
        problems: Vec<Problem>,
    },
}

/// What is wrong, for tests and tools that react to the kind of problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProblemKind {
    /// Two instances with the same name.
    DuplicateInstance,
    /// A connection or parameter names an instance the system does not have.
    UnknownInstance,
    /// No model description was given for an instance.
    MissingModelDescription,
    /// A connection, connector or parameter names a variable the FMU does not have.
    UnknownVariable,
    /// Real into Integer, Boolean into Real, ...
    TypeMismatch,
    /// The connection's start is not an output (or parameter), its end not an input, or an SSD
    /// connector's `kind` disagrees with the variable's causality.
    CausalityMismatch,
    /// The two ends have different units (names differ and dimensions differ or are unknown).
    UnitMismatch,
    /// An input of fixed/tunable/constant variability used as a connection's end.
    VariabilityMismatch,
    /// An input that is the end of more than one connection.
    InputConnectedTwice,
    /// A value given to a variable that is neither a parameter nor an input.
    NotSettable,
    /// A value of the wrong type for the variable (Real value for an Integer, ...).
    ValueTypeMismatch,
    /// A bad step setting (decimation 0, base step not positive).
    BadStep,
}

/// One problem found by [`super::check()`].
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub kind: ProblemKind,
    /// File the problem is in (`salvage.ssp!SystemStructure.ssd` for archive members).
    pub file: String,
    /// 1-based line of the element, when the source could be located.
    pub line: Option<usize>,
    /// What is wrong, naming instance and variable, expected and found.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

fn searched_text(dirs: &[PathBuf]) -> String {
    if dirs.is_empty() {
        return " (no FMU directory given: set SAHC_FMU_DIR or LoadOptions::fmu_dirs)".into();
    }
    let d: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    format!(" nor in {}", d.join(", "))
}

struct ProblemList<'a>(&'a [Problem]);

impl fmt::Display for ProblemList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "  {p}")?;
        }
        Ok(())
    }
}

impl SystemError {
    /// The problems of an [`SystemError::Invalid`]; empty for other errors.
    pub fn problems(&self) -> &[Problem] {
        match self {
            SystemError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }

    pub(crate) fn schema(
        file: &str,
        el: &super::xml::Element,
        message: impl Into<String>,
    ) -> SystemError {
        SystemError::Schema {
            file: file.to_string(),
            line: el.line,
            element: el.qname.clone(),
            message: message.into(),
        }
    }
}
