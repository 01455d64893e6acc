//! Which model each component is: the `modelIdentifier` of its FMU's `modelDescription.xml`,
//! read through the master's FMU importer ([`orchestrator::fmu::FmuLibrary`]), not the FMU's
//! file name (an FMU may be packed under any name).

use crate::{setup_err, MonolithicError};
use orchestrator::fmu::FmuLibrary;
use orchestrator::system::SystemStructure;
use std::collections::BTreeMap;
use std::path::Path;

/// The `modelIdentifier` of each component's FMU, in component order; each distinct FMU is
/// read once. The FMUs must exist (load the structure with `require_fmus`).
pub fn model_identifiers(sys: &SystemStructure) -> Result<Vec<String>, MonolithicError> {
    let mut by_fmu: BTreeMap<&Path, String> = BTreeMap::new();
    let mut ids = Vec::with_capacity(sys.components.len());
    for c in &sys.components {
        let id = match by_fmu.get(c.fmu.as_path()) {
            Some(id) => id.clone(),
            None => {
                let lib = FmuLibrary::load(&c.fmu)
                    .map_err(|e| setup_err(format!("component {}: {e}", c.name)))?;
                let id = lib.model_description().model_identifier().to_string();
                by_fmu.insert(&c.fmu, id.clone());
                id
            }
        };
        ids.push(id);
    }
    Ok(ids)
}
