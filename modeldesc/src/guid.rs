//! GUID derived from the description's content (everything but the GUID itself).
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
    format!("{{{}-{}-{}-{}-{}}}", &s[0..8], &s[8..12], &s[12..16], &s[16..20], &s[20..32])
}
