//! Fuzz `modeldesc::from_xml` and `modeldesc::parse_units` (the parser the master uses for
//! every FMU it loads, third-party ones included) on arbitrary UTF-8 text.
//!
//! Checked: no panic; a description that parses is written back with `modeldesc::to_xml`
//! and that text parses again (writer and parser agree on what is valid).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = modeldesc::parse::parse_units("fuzz.xml", text);
    if let Ok(md) = modeldesc::from_xml("fuzz.xml", text) {
        let back = modeldesc::to_xml(&md);
        if let Err(e) = modeldesc::from_xml("rewritten.xml", &back) {
            panic!(
                "to_xml of a parsed description does not parse again: {e}\n--- rewritten:\n{back}"
            );
        }
    }
});
