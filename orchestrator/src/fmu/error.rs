//! Why an FMU could not be loaded or instantiated ([`FmuError`]).

use std::path::PathBuf;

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
