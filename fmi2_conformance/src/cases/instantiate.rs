//! `fmi2Instantiate` misuse (GUID, fmuType, null arguments, a non-file resource URI) and the
//! accepted `file:` URI forms.

use crate::ctx::{count, Ctx};
use crate::harness::Harness;
use crate::inspect::resource_dir_of;
use fmi2_export::types::*;
use fmi2_export::Model;
use std::ffi::CString;
use std::ptr::null;

/// `fmi2Instantiate` misuse: wrong GUID, wrong fmuType, null name/GUID/callbacks/logger, a
/// non-file resource URI; and the three accepted `file:` URI forms.
pub fn instantiate_misuse<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let cb: *const fmi2CallbackFunctions = &*h.callbacks;
    let (name, guid, res) = (h.name.as_ptr(), h.guid.as_ptr(), h.res_ptr());
    let null_c = |case: &str, c: fmi2Component| {
        assert!(c.is_null(), "{case}: an instance was returned");
    };
    let c = h.instantiate_raw(
        name,
        fmi2CoSimulation,
        c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
        res,
        cb,
        false,
    );
    null_c("wrong GUID", c);
    h.check(
        "wrong GUID",
        fmi2Error,
        fmi2Error,
        &["fmuGUID", "does not match"],
    );
    for ty in [fmi2ModelExchange, 7] {
        let c = h.instantiate_raw(name, ty, guid, res, cb, false);
        null_c("wrong fmuType", c);
        h.check(
            &format!("fmuType {ty}"),
            fmi2Error,
            fmi2Error,
            &["fmuType", "Co-Simulation"],
        );
    }
    let c = h.instantiate_raw(null(), fmi2CoSimulation, guid, res, cb, false);
    null_c("null instanceName", c);
    h.check(
        "null instanceName",
        fmi2Error,
        fmi2Error,
        &["instanceName", "null"],
    );
    let c = h.instantiate_raw(name, fmi2CoSimulation, null(), res, cb, false);
    null_c("null GUID", c);
    h.check("null GUID", fmi2Error, fmi2Error, &["fmuGUID", "null"]);
    let c = h.instantiate_raw(name, fmi2CoSimulation, guid, res, null(), false);
    null_c("null callbacks", c);
    h.check_orphan("null callbacks", &["fmi2Instantiate", "null"]);
    let mut no_logger = *h.callbacks;
    no_logger.logger = None;
    let c = h.instantiate_raw(name, fmi2CoSimulation, guid, res, &no_logger, false);
    null_c("null logger", c);
    h.check_orphan("null logger", &["fmi2Instantiate", "logger"]);

    // A non-file URI: a warning (the model gets no resource directory) or, if the model needs
    // its resources, an error; either way a message names fmuResourceLocation.
    count();
    let c = h.instantiate_raw(
        name,
        fmi2CoSimulation,
        guid,
        c"http://example.invalid/res".as_ptr(),
        cb,
        true,
    );
    let msgs = h.take();
    assert!(
        msgs.iter()
            .any(|m| m.message.contains("fmuResourceLocation") && m.status >= fmi2Warning),
        "http resource URI: no message: {msgs:?}"
    );
    if !c.is_null() {
        h.free(c);
    }

    // The accepted URI forms all give the model the same directory.
    if let Some(dir) = &ctx.resources {
        let plain = dir.to_string_lossy().into_owned();
        for uri in [
            format!("file:{plain}"),
            format!("file://{plain}"),
            format!("file://localhost{plain}"),
            fmi2_export::uri::path_to_uri(dir),
        ] {
            count();
            let u = CString::new(uri.clone()).unwrap_or_default();
            let c = h.instantiate_raw(name, fmi2CoSimulation, guid, u.as_ptr(), cb, false);
            assert!(!c.is_null(), "{uri}: {:?}", h.take());
            assert_eq!(
                unsafe { resource_dir_of::<M>(c) }.as_deref(),
                Some(dir.as_path()),
                "{uri}"
            );
            h.free(c);
        }
    }
}
