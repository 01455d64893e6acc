//! `modelDescription.xml` parser, for our own FMUs and for third-party ones (Reference-FMUs,
//! pythonfmu, Modelica tools).
//!
//! quick-xml reads the file into a small element tree (names, unescaped attributes, byte
//! offsets); the tree is then interpreted per the FMI 2.0 schema. Unknown elements
//! (`ModelExchange`, `VendorAnnotations`, `Annotations`, `SourceFiles`, `Derivatives`) are
//! skipped. `declaredType` references into `<TypeDefinitions>` are resolved, so a variable's
//! `unit`/`displayUnit`/`min`/`max`/`nominal` come from its type when it does not state them.
//! `<Enumeration>` variables are read as Integer (that is how FMI 2.0 accesses them).
//!
//! `<ModelStructure><Outputs>` dependencies (1-based indices) become variable names in
//! [`ScalarVariable::dependencies`]; an absent attribute gives `None` ("depends on all"). For
//! calculated parameters the `<InitialUnknowns>` entry supplies them.
//!
//! Errors name the file, the line and what was expected.
//!
//! Bounded for files from other vendors: elements nest at most [`MAX_DEPTH`] deep (vendor
//! annotations included), and the tree is dropped without recursion.
//!
//! Files: [`tree`] (XML to element tree, line numbers), [`attrs`] (typed attribute reading
//! with messages), [`header`] (root, Co-Simulation capabilities, log categories, default
//! experiment), [`typedefs`] (`<TypeDefinitions>`), [`variables`] (`<ScalarVariable>`),
//! [`structure`] (`<ModelStructure>`), [`units`] (`<UnitDefinitions>`).

mod attrs;
mod header;
mod structure;
mod tree;
mod typedefs;
mod units;
mod variables;

pub use tree::{line_of, MAX_DEPTH};
pub use units::{parse_units, ParsedUnit};

use crate::types::ModelDescription;
use attrs::Cx;
use tree::read_tree;

/// A description that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    /// `message` starts with `line N:` where the position is known.
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

/// Parse FMI 2.0 XML. `file` only names the source in error messages.
pub fn from_xml(file: &str, xml: &str) -> Result<ModelDescription, ParseError> {
    let root = read_tree(file, xml)?;
    let cx = Cx { file, xml };
    cx.model_description(&root)
}

#[cfg(test)]
mod tests;
