//! `fmi2Instantiate` (callbacks, GUID, fmuType and resource URI checked before the model is
//! built) and `fmi2FreeInstance`.

use super::event;
use super::ptr::text;
use crate::describe::{described, Described};
use crate::guard::{error, from_model, refuse, Res};
use crate::instance::{Clock, Instance};
use crate::log::{orphan, status_category, Logger};
use crate::model::{InstantiateContext, Model, Values};
use crate::state::{Func, State};
use crate::types::*;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi2Instantiate`. Returns null, after logging through the callback (or to the orphan
/// channel when there is no callback), on any failure.
pub unsafe extern "C" fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let f = Func::Instantiate;
    // SAFETY: null or a valid callback struct, by contract; copied (FMI 2.0.1+ allows the
    // importer to free it after the call).
    let callbacks = match unsafe { functions.as_ref() } {
        Some(cb) => *cb,
        None => {
            orphan("fmi2Instantiate: functions (the callback struct) is null");
            return std::ptr::null_mut();
        }
    };
    if callbacks.logger.is_none() {
        orphan("fmi2Instantiate: functions->logger is null; a logger is required");
        return std::ptr::null_mut();
    }
    // A name for messages before the instance exists.
    let name_for_log = if instance_name.is_null() {
        String::new()
    } else {
        // SAFETY: non-null, NUL-terminated by contract.
        unsafe { CStr::from_ptr(instance_name) }
            .to_string_lossy()
            .into_owned()
    };
    let mut log = Logger::new(
        callbacks,
        &name_for_log,
        Vec::new(),
        logging_on != fmi2False,
    );
    let outcome = catch_unwind(AssertUnwindSafe(|| unsafe {
        instantiate_body::<M>(
            instance_name,
            fmu_type,
            fmu_guid,
            fmu_resource_location,
            callbacks,
            logging_on,
            &mut log,
        )
    }));
    match outcome {
        Ok(Ok(inst)) => Box::into_raw(inst) as fmi2Component,
        Ok(Err(e)) => {
            let msg = format!("{}: {}", f.name(), e.msg);
            log.message(
                e.status.max(fmi2Error),
                status_category(e.status.max(fmi2Error)),
                &msg,
            );
            std::ptr::null_mut()
        }
        Err(payload) => {
            let m = crate::guard::panic_message(payload.as_ref());
            std::mem::forget(payload);
            log.message(
                fmi2Fatal,
                "logStatusFatal",
                &format!("{}: panic in model code: {m}", f.name()),
            );
            std::ptr::null_mut()
        }
    }
}

unsafe fn instantiate_body<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    callbacks: fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
    early_log: &mut Logger,
) -> Res<Box<Instance<M>>> {
    if fmu_type != fmi2CoSimulation {
        let what = if fmu_type == fmi2ModelExchange {
            "fmi2ModelExchange"
        } else {
            "not an fmi2Type"
        };
        return Err(error(format!(
            "fmuType = {fmu_type} ({what}); this FMU implements Co-Simulation only (fmi2CoSimulation = 1)"
        )));
    }
    let name = unsafe { text(instance_name, "instanceName")? }.to_string();
    let desc: &'static Described = described::<M>();
    if let Some(e) = &desc.table_error {
        return Err(error(format!(
            "model description of {}: {e}",
            desc.md.model_identifier()
        )));
    }
    let guid = unsafe { text(fmu_guid, "fmuGUID")? };
    if guid != desc.guid {
        return Err(error(format!(
            "fmuGUID {guid} does not match this binary's GUID {} (modelDescription.xml and binary are from different builds)",
            desc.guid
        )));
    }
    let resource_dir = if fmu_resource_location.is_null() {
        None
    } else {
        let loc = unsafe { text(fmu_resource_location, "fmuResourceLocation")? };
        if loc.is_empty() {
            None
        } else {
            match crate::uri::resource_path(loc) {
                Ok(p) => Some(p),
                Err(m) => {
                    early_log.message(
                        fmi2Warning,
                        "logStatusWarning",
                        &format!(
                            "fmi2Instantiate: {m}; no resource directory is given to the model"
                        ),
                    );
                    None
                }
            }
        }
    };
    let mut log = Logger::new(
        callbacks,
        &name,
        desc.category_names(),
        logging_on != fmi2False,
    );
    let mut values = Values::from_description(&desc.md);
    let model = {
        let ctx = InstantiateContext {
            instance_name: &name,
            resource_dir: resource_dir.as_deref(),
        };
        M::instantiate(&ctx, &mut values, &mut log).map_err(|e| from_model(e, false))?
    };
    if log.would_forward(fmi2OK, "logEvents") {
        let msg = format!(
            "fmi2Instantiate: instance \"{name}\" of {} (GUID {}), resources: {}",
            desc.md.model_identifier(),
            desc.guid,
            resource_dir
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "none".into())
        );
        log.message(fmi2OK, "logEvents", &msg);
    }
    Ok(Box::new(Instance {
        state: State::Instantiated,
        model,
        values,
        clock: Clock::at(0.0),
        start_time: 0.0,
        stop_time: None,
        tolerance: None,
        dirty: false,
        log,
        desc,
        instance_name: name,
        resource_dir,
        string_out: Vec::new(),
    }))
}

/// `fmi2FreeInstance`. A null `c` is ignored (FMI 2.0). Refused (and logged) while a step is
/// in progress.
pub unsafe extern "C" fn free_instance<M: Model>(c: fmi2Component) {
    let p = c as *mut Instance<M>;
    // SAFETY: null or a live instance, by contract.
    let Some(inst) = (unsafe { p.as_mut() }) else {
        return;
    };
    inst.log.begin_call();
    if !Func::FreeInstance.allowed_in(inst.state) {
        refuse(inst, Func::FreeInstance);
        return;
    }
    event(inst, || "fmi2FreeInstance".to_string());
    // SAFETY: `p` came from Box::into_raw in `instantiate`; the importer gives it up now.
    let b = unsafe { Box::from_raw(p) };
    if catch_unwind(AssertUnwindSafe(move || drop(b))).is_err() {
        orphan("fmi2FreeInstance: panic while dropping the model (memory may have leaked)");
    }
}
