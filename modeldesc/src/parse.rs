//! `modelDescription.xml` parser, for our own FMUs and for third-party ones.
use crate::types::ModelDescription;

/// A description that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

/// Parse FMI 2.0 XML. `file` only names the source in error messages.
pub fn from_xml(file: &str, _xml: &str) -> Result<ModelDescription, ParseError> {
    Err(ParseError::Invalid {
        file: file.into(),
        message: "parser not implemented yet".into(),
    })
}
