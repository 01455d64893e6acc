//! GUID derived from the description's content (everything but the GUID itself).
//!
//! The GUID is the first 128 bits of SHA-256 over [`crate::to_xml`] of the description with an
//! empty `guid` and no `generationDateAndTime`, formatted `{8-4-4-4-12}` in lower-case hex. Any
//! change to a variable, unit, default or capability changes it, so a binary built from another
//! table fails at `fmi2Instantiate` instead of misbehaving. The writer's output is deterministic,
//! so the GUID is stable across builds, machines and runs.
use crate::types::ModelDescription;

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from a SHA-256 of the description with an empty GUID.
pub fn guid_of(md: &ModelDescription) -> String {
    use sha2::{Digest, Sha256};
    let mut m = md.clone();
    m.guid.clear();
    m.generation_date_and_time = None;
    let xml = crate::write::to_xml(&m);
    let h = Sha256::digest(xml.as_bytes());
    let x: Vec<String> = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    let s = x.concat();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// The description with its `guid` set to [`guid_of`] (what gets packaged).
pub fn with_guid(mut md: ModelDescription) -> ModelDescription {
    md.guid = guid_of(&md);
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Builder, Causality, Variability};

    fn sample() -> ModelDescription {
        let mut b = Builder::new("g", "GUID sample");
        b.real(0, "k", Causality::Parameter, Variability::Fixed)
            .unit("N/m")
            .start(1e3);
        b.real(1, "x", Causality::Output, Variability::Continuous)
            .unit("m")
            .depends_on(&[]);
        let mut md = b.finish();
        md.version = Some("0.1.0".into()); // pin: the crate version must not move the pinned GUID
        md
    }

    #[test]
    fn format_and_independence_of_guid_and_date() {
        let md = sample();
        let g = guid_of(&md);
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let mut m2 = md.clone();
        m2.guid = "{something-else}".into();
        m2.generation_date_and_time = Some("2026-01-01T00:00:00Z".into());
        assert_eq!(guid_of(&m2), g);
        assert_eq!(with_guid(md).guid, g);
    }

    #[test]
    fn content_changes_guid() {
        let md = sample();
        let g = guid_of(&md);
        let mut m = md.clone();
        if let crate::VarKind::Real { start, .. } = &mut m.variables[0].kind {
            *start = Some(1001.0);
        }
        assert_ne!(guid_of(&m), g);
        let mut m = md.clone();
        m.variables[1].dependencies = Some(vec!["k".into()]);
        assert_ne!(guid_of(&m), g);
    }

    /// Guards the stability of the writer: if this changes, every packaged FMU's GUID changes.
    /// Update the constant only for a deliberate change of the XML format.
    #[test]
    fn pinned_guid() {
        assert_eq!(guid_of(&sample()), PINNED);
    }
    const PINNED: &str = "{51cf44ac-5e14-f9ee-0088-36dbaf4bb7ed}";
}
