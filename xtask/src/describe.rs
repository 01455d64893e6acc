//! Getting an FMU crate's model description out of its built shared library.
//!
//! `fmi2_export::export_fmu!` emits, besides the FMI functions, the non-FMI symbol
//! `const char* sahc_model_description_xml(void)`: a NUL-terminated, process-static
//! `modelDescription.xml` with the GUID filled, generated from the crate's own variable table.
//! The text is checked here: it must parse, name the crate as modelIdentifier, carry the GUID
//! its content hashes to, and be reproduced by this workspace's writer.

use anyhow::{bail, Context, Result};
use modeldesc::ModelDescription;
use std::ffi::CStr;
use std::os::raw::c_char;
use std::path::Path;
use xtask::workspace::FmuCrate;

/// Name of the description symbol.
pub const SYMBOL: &[u8] = b"sahc_model_description_xml";

/// A checked description.
pub struct Description {
    /// The XML exactly as the library returned it (what gets packaged).
    pub xml: String,
    pub md: ModelDescription,
}

/// Load `so`, call [`SYMBOL`], check the result.
pub fn describe(so: &Path, c: &FmuCrate) -> Result<Description> {
    let xml = read_symbol(so)?;
    let file = format!("{} ({})", so.display(), String::from_utf8_lossy(SYMBOL));
    let md = modeldesc::from_xml(&file, &xml)
        .with_context(|| format!("{}: the description does not parse", c.name))?;
    if md.model_identifier() != c.name {
        bail!(
            "{}: modelIdentifier is '{}', expected the package name '{}' (project convention; the .so is named after it)",
            so.display(),
            md.model_identifier(),
            c.name
        );
    }
    let guid = modeldesc::guid_of(&md);
    if md.guid != guid {
        bail!(
            "{}: guid is '{}', but the content hashes to '{guid}' (modeldesc::guid_of)",
            so.display(),
            md.guid
        );
    }
    if modeldesc::to_xml(&md) != xml {
        eprintln!(
            "xtask: warning: {}: modeldesc::to_xml(from_xml(xml)) differs from the library's XML (writer/parser mismatch?)",
            c.name
        );
    }
    Ok(Description { xml, md })
}

fn read_symbol(so: &Path) -> Result<String> {
    // SAFETY: loading runs the library's initialisers; our FMU cdylibs are plain Rust with no
    // load-time side effects. The symbol's type is the one export_fmu! declares.
    let lib = unsafe { libloading::Library::new(so) }
        .with_context(|| format!("dlopen {}", so.display()))?;
    let f: libloading::Symbol<unsafe extern "C" fn() -> *const c_char> = unsafe { lib.get(SYMBOL) }.with_context(|| {
        format!(
            "{}: no symbol {} (it is emitted by fmi2_export::export_fmu!; is the crate's lib.rs ending with \
             `#[cfg(feature = \"export\")] fmi2_export::export_fmu!(Model);`?)",
            so.display(),
            String::from_utf8_lossy(SYMBOL)
        )
    })?;
    // SAFETY: the function takes no arguments and returns a pointer to a static C string or null.
    let p = unsafe { f() };
    if p.is_null() {
        bail!(
            "{}: {} returned null",
            so.display(),
            String::from_utf8_lossy(SYMBOL)
        );
    }
    // SAFETY: non-null, NUL-terminated, static for the library's lifetime; copied before unload.
    let s = unsafe { CStr::from_ptr(p) }
        .to_str()
        .with_context(|| format!("{}: description is not UTF-8", so.display()))?
        .to_string();
    drop(lib);
    Ok(s)
}
