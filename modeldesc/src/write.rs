//! `modelDescription.xml` writer (schema element order of FMI 2.0 fmiModelDescription.xsd).
use crate::types::ModelDescription;

/// Serialise a description to FMI 2.0 XML.
pub fn to_xml(_md: &ModelDescription) -> String {
    String::new()
}
