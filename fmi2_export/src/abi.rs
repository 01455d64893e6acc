//! The FMI 2.0 Co-Simulation functions as generic `extern "C"` functions over a [`Model`].
//!
//! [`crate::export_fmu!`] emits one `#[no_mangle]` symbol per function, each a one-liner into
//! the function of the same name here (`fmi2DoStep` -> [`do_step::<M>`]); tests call these
//! very functions in-process. Every instance-taking function goes through [`guard`].
//!
//! Safety contract of every function here (the FMI 2.0 calling rules): `c` is null or an
//! `fmi2Component` returned by [`instantiate::<M>`] for the same `M` and not yet freed, never
//! used from two threads at once; a non-null array pointer points to at least the number of
//! elements its count says; a non-null string is NUL-terminated; a non-null `fmi2FMUstate`
//! was returned by this FMU and not yet freed. Null pointers and counts are checked.
#![allow(clippy::missing_safety_doc, non_upper_case_globals)]

use crate::describe::{described, type_name, Described};
use crate::guard::{discard, error, from_model, guard, refuse, Fail, Res};
use crate::instance::{
    check_snapshot, deserialize_snapshot, serialize_snapshot, time_tolerance, Clock, FmuState,
    Instance, Snapshot,
};
use crate::log::{c_text, orphan, status_category, Logger};
use crate::model::{InstantiateContext, Model, Values};
use crate::state::{Func, State};
use crate::types::*;
use modeldesc::{Causality, ScalarVariable, VarKind, VarType, Variability};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

// ---- pointer helpers -------------------------------------------------------------------------

/// `n` elements at `p`, checked for null and alignment.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Res<&'a [T]> {
    if p.is_null() {
        return Err(error(format!(
            "{what} is null but {n} elements were announced"
        )));
    }
    #[allow(clippy::manual_is_multiple_of)] // is_multiple_of needs Rust 1.87; MSRV is 1.80
    let misaligned = (p as usize) % std::mem::align_of::<T>() != 0;
    if misaligned {
        return Err(error(format!("{what} is not aligned for its element type")));
    }
    let too_big = match n.checked_mul(std::mem::size_of::<T>()) {
        Some(b) => b > isize::MAX as usize,
        None => true,
    };
    if too_big {
        return Err(error(format!(
            "{what}: {n} elements is more than memory can hold"
        )));
    }
    // SAFETY: non-null, aligned, size in range; validity of `n` elements is the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable version of [`slice`].
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Res<&'a mut [T]> {
    unsafe { slice(p as *const T, n, what)? };
    // SAFETY: checked as above; the importer hands us exclusive use of the output array.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A non-null, UTF-8 C string.
unsafe fn text<'a>(p: *const c_char, what: &str) -> Res<&'a str> {
    if p.is_null() {
        return Err(error(format!("{what} is null")));
    }
    // SAFETY: non-null and NUL-terminated by contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| error(format!("{what} is not valid UTF-8")))
}

/// Write through an out-pointer, checked for null.
unsafe fn put<T>(p: *mut T, v: T, what: &str) -> Res<()> {
    if p.is_null() {
        return Err(error(format!("{what} is null")));
    }
    // SAFETY: non-null; points to a writable T by contract.
    unsafe { p.write(v) };
    Ok(())
}

// ---- functions without an instance ------------------------------------------------------------

/// `fmi2GetTypesPlatform`: `"default"`.
pub extern "C" fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub extern "C" fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

/// Not an FMI function: `const char* sahc_model_description_xml(void)`, the
/// `modelDescription.xml` (GUID filled) generated from [`Model::description`], process-static.
/// `cargo xtask package` reads it from the built library. Null if building it panicked.
pub extern "C" fn model_description_xml<M: Model>() -> *const c_char {
    match catch_unwind(|| described::<M>().xml().as_ptr()) {
        Ok(p) => p,
        Err(payload) => {
            let m = crate::guard::panic_message(payload.as_ref());
            std::mem::forget(payload);
            orphan(&format!(
                "sahc_model_description_xml: panic while building the description: {m}"
            ));
            std::ptr::null()
        }
    }
}

// ---- instantiation ---------------------------------------------------------------------------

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

/// Log a `logEvents` message, formatting it only if it will be forwarded.
fn event<M: Model>(inst: &mut Instance<M>, msg: impl FnOnce() -> String) {
    if inst.log.would_forward(fmi2OK, "logEvents") {
        let m = msg();
        inst.log.message(fmi2OK, "logEvents", &m);
    }
}

// ---- life cycle ------------------------------------------------------------------------------

/// `fmi2SetDebugLogging`: `nCategories == 0` switches all categories; an unknown category is
/// an error naming it (and nothing changes).
pub unsafe extern "C" fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetDebugLogging, |inst| {
            let mut names = Vec::with_capacity(n_categories.min(1024));
            if n_categories > 0 {
                let cats = slice(categories, n_categories, "categories[]")?;
                for (i, &p) in cats.iter().enumerate() {
                    names.push(text(p, &format!("categories[{i}]"))?.to_string());
                }
            }
            inst.log
                .set_debug_logging(logging_on != fmi2False, &names)
                .map_err(error)?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetupExperiment`: start time (finite), optional stop time (finite, >= start).
pub unsafe extern "C" fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetupExperiment, |inst| {
            if !start_time.is_finite() {
                return Err(error(format!("startTime = {start_time} is not finite")));
            }
            let stop = if stop_time_defined != fmi2False {
                if !stop_time.is_finite() || stop_time < start_time {
                    return Err(error(format!(
                        "stopTime = {stop_time} must be finite and >= startTime = {start_time}"
                    )));
                }
                Some(stop_time)
            } else {
                None
            };
            inst.tolerance = (tolerance_defined != fmi2False).then_some(tolerance);
            inst.start_time = start_time;
            inst.stop_time = stop;
            inst.clock = Clock::at(start_time);
            event(inst, || {
                format!("fmi2SetupExperiment: startTime = {start_time}, stopTime = {stop:?}")
            });
            Ok(fmi2OK)
        })
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe extern "C" fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::EnterInitializationMode, |inst| {
            inst.state = State::InitializationMode;
            event(inst, || "fmi2EnterInitializationMode".into());
            Ok(fmi2OK)
        })
    }
}

/// `fmi2ExitInitializationMode`: the model validates its parameters and computes initial
/// outputs ([`Model::exit_initialization`]).
pub unsafe extern "C" fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::ExitInitializationMode, |inst| {
            let t = inst.clock.now();
            let Instance {
                model, values, log, ..
            } = inst;
            model
                .exit_initialization(values, t, log)
                .map_err(|e| from_model(e, false))?;
            inst.dirty = false;
            inst.state = State::StepComplete;
            event(inst, || format!("fmi2ExitInitializationMode at t = {t}"));
            Ok(fmi2OK)
        })
    }
}

/// `fmi2Terminate`.
pub unsafe extern "C" fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::Terminate, |inst| {
            inst.state = State::Terminated;
            let t = inst.clock.now();
            event(inst, || format!("fmi2Terminate at t = {t}"));
            Ok(fmi2OK)
        })
    }
}

/// `fmi2Reset`: back to `Instantiated` with fresh start values ([`Model::instantiate`] runs
/// again with the same instance name and resource directory).
pub unsafe extern "C" fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::Reset, |inst| {
            let mut values = Values::from_description(&inst.desc.md);
            let model = {
                let ctx = InstantiateContext {
                    instance_name: &inst.instance_name,
                    resource_dir: inst.resource_dir.as_deref(),
                };
                M::instantiate(&ctx, &mut values, &mut inst.log)
                    .map_err(|e| from_model(e, false))?
            };
            inst.model = model;
            inst.values = values;
            inst.clock = Clock::at(0.0);
            inst.start_time = 0.0;
            inst.stop_time = None;
            inst.tolerance = None;
            inst.dirty = false;
            inst.state = State::Instantiated;
            event(inst, || "fmi2Reset".into());
            Ok(fmi2OK)
        })
    }
}

// ---- getters ---------------------------------------------------------------------------------

/// Refresh outputs after inputs changed (Initialization / StepComplete), via the model hook.
fn refresh<M: Model>(inst: &mut Instance<M>) -> Res<()> {
    if inst.dirty && matches!(inst.state, State::InitializationMode | State::StepComplete) {
        let t = inst.clock.now();
        inst.model
            .update_outputs(&mut inst.values, t)
            .map_err(|e| from_model(e, false))?;
        inst.dirty = false;
    }
    Ok(())
}

fn lookup(desc: &Described, t: VarType, vr: u32) -> Res<&ScalarVariable> {
    desc.var(t, vr).ok_or_else(|| {
        error(format!(
            "unknown value reference {vr} for type {} (this model has {} {} value reference slots)",
            type_name(t),
            desc.slots(t),
            type_name(t)
        ))
    })
}

fn missing(t: VarType, v: &ScalarVariable) -> Fail {
    error(format!(
        "value store has no {} slot for \"{}\" (vr {}): the model's instantiate() changed the store's size",
        type_name(t),
        v.name,
        v.value_reference
    ))
}

/// Shared body of the four getters.
unsafe fn get_values<M: Model, T>(
    c: fmi2Component,
    f: Func,
    t: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl Fn(&mut Instance<M>, &ScalarVariable) -> Res<T>,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, f, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            refresh(inst)?;
            let desc = inst.desc;
            for (&r, o) in vrs.iter().zip(out.iter_mut()) {
                let var = lookup(desc, t, r)?;
                *o = read(inst, var)?;
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetReal`.
pub unsafe extern "C" fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Real>(
            c,
            Func::GetReal,
            VarType::Real,
            vr,
            nvr,
            value,
            |inst, v| {
                inst.values
                    .get_real(v.value_reference)
                    .ok_or_else(|| missing(VarType::Real, v))
            },
        )
    }
}

/// `fmi2GetInteger`.
pub unsafe extern "C" fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Integer>(
            c,
            Func::GetInteger,
            VarType::Integer,
            vr,
            nvr,
            value,
            |inst, v| {
                inst.values
                    .get_integer(v.value_reference)
                    .ok_or_else(|| missing(VarType::Integer, v))
            },
        )
    }
}

/// `fmi2GetBoolean` (fmi2True = 1, fmi2False = 0).
pub unsafe extern "C" fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get_values::<M, fmi2Boolean>(
            c,
            Func::GetBoolean,
            VarType::Boolean,
            vr,
            nvr,
            value,
            |inst, v| {
                inst.values
                    .get_boolean(v.value_reference)
                    .map(|b| if b { fmi2True } else { fmi2False })
                    .ok_or_else(|| missing(VarType::Boolean, v))
            },
        )
    }
}

/// `fmi2GetString`. The returned strings stay valid until the next call on this instance.
pub unsafe extern "C" fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetString, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            refresh(inst)?;
            let desc = inst.desc;
            let mut keep = Vec::with_capacity(nvr.min(1024));
            for &r in vrs {
                let var = lookup(desc, VarType::String, r)?;
                let s = inst
                    .values
                    .get_string(r)
                    .ok_or_else(|| missing(VarType::String, var))?;
                keep.push(c_text(s));
            }
            for (o, s) in out.iter_mut().zip(keep.iter()) {
                *o = s.as_ptr();
            }
            // The CStrings' heap buffers do not move when the Vec is moved.
            inst.string_out = keep;
            Ok(fmi2OK)
        })
    }
}

// ---- setters ---------------------------------------------------------------------------------

/// May `v` be set in `state`? Only inputs and parameters, never constants; after
/// initialization only inputs and tunable parameters.
pub fn check_settable(v: &ScalarVariable, state: State) -> Res<()> {
    let who = || format!("\"{}\" (vr {})", v.name, v.value_reference);
    if !matches!(v.causality, Causality::Input | Causality::Parameter) {
        return Err(error(format!(
            "{} has causality {:?}; only inputs and parameters can be set",
            who(),
            v.causality
        )));
    }
    if v.variability == Variability::Constant {
        return Err(error(format!("{} is a constant and cannot be set", who())));
    }
    if state == State::StepComplete
        && v.causality == Causality::Parameter
        && v.variability != Variability::Tunable
    {
        return Err(error(format!(
            "{} is a {:?} parameter and cannot be set after initialization (only inputs and tunable parameters can)",
            who(),
            v.variability
        )));
    }
    Ok(())
}

/// Range check against min/max: an error for parameters, a warning (value kept) for inputs.
fn range_check(
    v: &ScalarVariable,
    x: f64,
    min: Option<f64>,
    max: Option<f64>,
) -> Res<Option<String>> {
    let below = min.is_some_and(|m| x < m);
    let above = max.is_some_and(|m| x > m);
    if !(below || above) {
        return Ok(None);
    }
    let fmt = |o: Option<f64>| o.map(|m| m.to_string()).unwrap_or_else(|| "..".into());
    let msg = format!(
        "\"{}\" (vr {}) = {x} is outside its declared range [{}, {}]",
        v.name,
        v.value_reference,
        fmt(min),
        fmt(max)
    );
    if v.causality == Causality::Parameter {
        Err(error(msg))
    } else {
        Ok(Some(msg))
    }
}

#[allow(clippy::too_many_arguments)]
/// Shared body of the four setters: validate every value first, then write all (so a failed
/// call changes nothing).
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi2Component,
    f: Func,
    t: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    check: impl Fn(&ScalarVariable, T) -> Res<Option<String>>,
    write: impl Fn(&mut Values, u32, T) -> bool,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, f, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let vals = slice(value, nvr, "value[]")?;
            let desc = inst.desc;
            let mut warnings = Vec::new();
            let mut targets = Vec::with_capacity(nvr.min(1024));
            for (&r, &x) in vrs.iter().zip(vals.iter()) {
                let var = lookup(desc, t, r)?;
                check_settable(var, inst.state)?;
                if let Some(w) = check(var, x)? {
                    warnings.push(w);
                }
                targets.push((var, x));
            }
            for (var, x) in targets {
                if !write(&mut inst.values, var.value_reference, x) {
                    return Err(missing(t, var));
                }
            }
            for w in warnings {
                inst.log.message(
                    fmi2Warning,
                    "logStatusWarning",
                    &format!("{}: {w}", f.name()),
                );
            }
            inst.dirty = true;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetReal`: NaN/inf is an error naming the variable; out of [min, max] is an error for a
/// parameter and a warning for an input.
pub unsafe extern "C" fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Real>(
            c,
            Func::SetReal,
            VarType::Real,
            vr,
            nvr,
            value,
            |v, x| {
                if !x.is_finite() {
                    return Err(error(format!(
                        "\"{}\" (vr {}): value {x} is not finite",
                        v.name, v.value_reference
                    )));
                }
                match &v.kind {
                    VarKind::Real { min, max, .. } => range_check(v, x, *min, *max),
                    _ => Ok(None),
                }
            },
            |vals, r, x| match vals.reals.get_mut(r as usize) {
                Some(s) => {
                    *s = x;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetInteger`: range-checked like [`set_real`].
pub unsafe extern "C" fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Integer>(
            c,
            Func::SetInteger,
            VarType::Integer,
            vr,
            nvr,
            value,
            |v, x| match &v.kind {
                VarKind::Integer { min, max, .. } => {
                    range_check(v, f64::from(x), min.map(f64::from), max.map(f64::from))
                }
                _ => Ok(None),
            },
            |vals, r, x| match vals.integers.get_mut(r as usize) {
                Some(s) => {
                    *s = x;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetBoolean` (any non-zero value is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set_values::<M, fmi2Boolean>(
            c,
            Func::SetBoolean,
            VarType::Boolean,
            vr,
            nvr,
            value,
            |_, _| Ok(None),
            |vals, r, x| match vals.booleans.get_mut(r as usize) {
                Some(s) => {
                    *s = x != fmi2False;
                    true
                }
                None => false,
            },
        )
    }
}

/// `fmi2SetString` (UTF-8 required; a null string is an error).
pub unsafe extern "C" fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // Strings are converted inside the guard so that a bad pointer message names the variable.
    unsafe {
        guard::<M>(c, Func::SetString, |inst| {
            if nvr == 0 {
                return Ok(fmi2OK);
            }
            let vrs = slice(vr, nvr, "vr[]")?;
            let vals = slice(value, nvr, "value[]")?;
            let desc = inst.desc;
            let mut targets = Vec::with_capacity(nvr.min(1024));
            for (i, (&r, &p)) in vrs.iter().zip(vals.iter()).enumerate() {
                let var = lookup(desc, VarType::String, r)?;
                check_settable(var, inst.state)?;
                let s = text(p, &format!("value[{i}] (for \"{}\")", var.name))?;
                targets.push((var, s.to_string()));
            }
            for (var, s) in targets {
                match inst.values.strings.get_mut(var.value_reference as usize) {
                    Some(slot) => *slot = s,
                    None => return Err(missing(VarType::String, var)),
                }
            }
            inst.dirty = true;
            Ok(fmi2OK)
        })
    }
}

// ---- FMU state -------------------------------------------------------------------------------

/// States a snapshot may restore into (not StartAndEnd, StepInProgress or Fatal).
fn restorable(s: State) -> bool {
    !matches!(s, State::StartAndEnd | State::StepInProgress | State::Fatal)
}

/// `fmi2GetFMUstate`: a clone of model, values, time and state. If `*FMUstate` is non-null it is
/// a state returned earlier and is overwritten in place.
pub unsafe extern "C" fn get_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetFMUstate, |inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* out-pointer) is null"));
            }
            let snapshot = inst.snapshot();
            let existing = (*fmu_state) as *mut FmuState<M>;
            match existing.as_mut() {
                Some(s) => {
                    s.snapshot = snapshot;
                    s.serialized = None;
                }
                None => {
                    *fmu_state = Box::into_raw(Box::new(FmuState {
                        snapshot,
                        serialized: None,
                    })) as fmi2FMUstate;
                }
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetFMUstate`: restore model, values, time and state-machine state.
pub unsafe extern "C" fn set_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetFMUstate, |inst| {
            let s = (fmu_state as *const FmuState<M>)
                .as_ref()
                .ok_or_else(|| error("FMUstate is null"))?;
            if !restorable(s.snapshot.state) {
                return Err(error(format!(
                    "FMUstate holds state {}, which cannot be restored",
                    s.snapshot.state.name()
                )));
            }
            inst.restore(&s.snapshot);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null; a null `*FMUstate` is ignored.
pub unsafe extern "C" fn free_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::FreeFMUstate, |_inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* argument) is null"));
            }
            let p = (*fmu_state) as *mut FmuState<M>;
            if !p.is_null() {
                drop(Box::from_raw(p));
                *fmu_state = std::ptr::null_mut();
            }
            Ok(fmi2OK)
        })
    }
}

/// The serialised bytes of a state, computed once and cached in it.
fn serialized_of<'s, M: Model>(desc: &Described, s: &'s mut FmuState<M>) -> Res<&'s [u8]> {
    if s.serialized.is_none() {
        s.serialized = Some(serialize_snapshot(&s.snapshot, &desc.guid).map_err(error)?);
    }
    Ok(s.serialized.as_deref().unwrap_or(&[]))
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe extern "C" fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SerializedFMUstateSize, |inst| {
            let s = (fmu_state as *mut FmuState<M>)
                .as_mut()
                .ok_or_else(|| error("FMUstate is null"))?;
            if size.is_null() {
                return Err(error("size (the size_t* out-pointer) is null"));
            }
            let n = serialized_of(inst.desc, s)?.len();
            put(size, n, "size")?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must equal what `fmi2SerializedFMUstateSize` returned.
pub unsafe extern "C" fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SerializeFMUstate, |inst| {
            let s = (fmu_state as *mut FmuState<M>)
                .as_mut()
                .ok_or_else(|| error("FMUstate is null"))?;
            let bytes = serialized_of(inst.desc, s)?;
            if size != bytes.len() {
                return Err(error(format!(
                    "size = {size} but the serialized state has {} bytes (ask fmi2SerializedFMUstateSize)",
                    bytes.len()
                )));
            }
            let out = slice_mut(serialized_state as *mut u8, size, "serializedState[]")?;
            out.copy_from_slice(bytes);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: the bytes must start with this layer's magic and this FMU's GUID
/// and pass the checksum; the restored model then goes through the same checks as at
/// instantiation ([`check_snapshot`], [`Model::validate_restored`]). A new state is always
/// allocated (FMI 2.0 sect. 2.1.8): whatever `*FMUstate` held on entry is not touched.
pub unsafe extern "C" fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::DeSerializeFMUstate, |inst| {
            if fmu_state.is_null() {
                return Err(error("FMUstate (the fmi2FMUstate* out-pointer) is null"));
            }
            let bytes: &[u8] = if size == 0 {
                &[]
            } else {
                slice(serialized_state as *const u8, size, "serializedState[]")?
            };
            let mut snapshot: Snapshot<M> =
                deserialize_snapshot(bytes, &inst.desc.guid).map_err(error)?;
            if !restorable(snapshot.state) {
                return Err(error(format!(
                    "serialized state holds state {}, which cannot be restored",
                    snapshot.state.name()
                )));
            }
            check_snapshot(&snapshot, &inst.desc.md).map_err(error)?;
            snapshot
                .model
                .validate_restored(&snapshot.values)
                .map_err(|e| error(format!("serialized state refused: {e}")))?;
            *fmu_state = Box::into_raw(Box::new(FmuState {
                snapshot,
                serialized: None,
            })) as fmi2FMUstate;
            Ok(fmi2OK)
        })
    }
}

// ---- refused capabilities ----------------------------------------------------------------------

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
pub unsafe extern "C" fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetDirectionalDerivative, |_| {
            Err(error(
                "not provided by this FMU (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}

/// `fmi2SetRealInputDerivatives`: refused (`canInterpolateInputs="false"`).
pub unsafe extern "C" fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::SetRealInputDerivatives, |_| {
            Err(error(
                "this FMU cannot interpolate inputs (canInterpolateInputs=\"false\")",
            ))
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: refused (`maxOutputDerivativeOrder="0"`).
pub unsafe extern "C" fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetRealOutputDerivatives, |_| {
            Err(error(
                "this FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")",
            ))
        })
    }
}

// ---- stepping --------------------------------------------------------------------------------

/// `fmi2DoStep`: checks `currentCommunicationPoint` against the FMU's time (tolerance
/// `1e-9*max(1,|t|)`), `h` finite and > 0, `t + h` within the stop time; then
/// [`Model::do_step`]. A model `Discard` moves the instance to `StepFailed` (time unchanged).
/// `noSetFMUStatePriorToCurrentPoint` is ignored.
pub unsafe extern "C" fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::DoStep, |inst| {
            let (tc, h) = (current_communication_point, communication_step_size);
            let t = inst.clock.now();
            if !(tc.is_finite() && (tc - t).abs() <= time_tolerance(t)) {
                return Err(error(format!(
                    "currentCommunicationPoint = {tc} but the FMU is at t = {t}"
                )));
            }
            if !(h.is_finite() && h > 0.0) {
                return Err(error(format!(
                    "communicationStepSize = {h}; it must be finite and > 0"
                )));
            }
            let t_next = inst.clock.after(h);
            if let Some(stop) = inst.stop_time {
                if t_next > stop + time_tolerance(stop) {
                    return Err(error(format!(
                        "a step of {h} from t = {t} ends at {t_next}, beyond stopTime = {stop} set in fmi2SetupExperiment"
                    )));
                }
            }
            let Instance {
                model, values, log, ..
            } = inst;
            match model.do_step(values, t, h, log) {
                Ok(()) => {
                    inst.clock.advance(h);
                    inst.dirty = false;
                    if inst.log.would_forward(fmi2OK, "logEvents") {
                        inst.log.message(
                            fmi2OK,
                            "logEvents",
                            &format!("fmi2DoStep: t = {t} -> {t_next}"),
                        );
                    }
                    Ok(fmi2OK)
                }
                Err(e) => {
                    let fail = from_model(e, true);
                    if fail.status == fmi2Discard {
                        inst.state = State::StepFailed;
                    }
                    Err(Fail {
                        msg: format!("step from t = {t} with h = {h}: {}", fail.msg),
                        ..fail
                    })
                }
            }
        })
    }
}

/// `fmi2CancelStep`: only meaningful while an asynchronous step runs; this layer never runs one,
/// so in practice the state table refuses it.
pub unsafe extern "C" fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::CancelStep, |inst| {
            inst.state = State::StepCanceled;
            Ok(fmi2OK)
        })
    }
}

/// Message for a status kind that has no value of the asked type.
fn no_status(kind: fmi2StatusKind) -> Fail {
    match kind {
        fmi2DoStepStatus | fmi2PendingStatus => discard(
            "only available after fmi2DoStep returned fmi2Pending, which this FMU never does",
        ),
        fmi2LastSuccessfulTime => {
            discard("fmi2LastSuccessfulTime is a Real status: use fmi2GetRealStatus")
        }
        fmi2Terminated => discard("fmi2Terminated is a Boolean status: use fmi2GetBooleanStatus"),
        k => error(format!("unknown fmi2StatusKind {k} (expected 0..3)")),
    }
}

/// `fmi2GetStatus`: no `fmi2Status`-valued status exists without asynchronous steps -> Discard.
pub unsafe extern "C" fn get_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` = the time reached by the last successful step.
pub unsafe extern "C" fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetRealStatus, |inst| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            if s == fmi2LastSuccessfulTime {
                put(value, inst.clock.now(), "value")?;
                return Ok(fmi2OK);
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetIntegerStatus`: no Integer status is defined -> Discard.
pub unsafe extern "C" fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetIntegerStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (models never ask to end early).
pub unsafe extern "C" fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetBooleanStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            if s == fmi2Terminated {
                put(value, fmi2False, "value")?;
                return Ok(fmi2OK);
            }
            Err(no_status(s))
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` only exists for asynchronous steps -> Discard.
pub unsafe extern "C" fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, Func::GetStringStatus, |_| {
            if value.is_null() {
                return Err(error("value (out-pointer) is null"));
            }
            Err(no_status(s))
        })
    }
}

// ---- test support ----------------------------------------------------------------------------

/// Force an instance into `state` (conformance tests reach states such as StepInProgress this
/// way; never used on the ABI paths). No effect on a null `c`.
#[doc(hidden)]
pub unsafe fn force_state<M: Model>(c: fmi2Component, state: State) {
    if let Some(inst) = unsafe { (c as *mut Instance<M>).as_mut() } {
        inst.state = state;
    }
}

/// The state of an instance (`None` for a null `c`).
#[doc(hidden)]
pub unsafe fn state_of<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { (c as *const Instance<M>).as_ref() }.map(|i| i.state)
}

/// The resource directory an instance was given.
#[doc(hidden)]
pub unsafe fn resource_dir_of<M: Model>(c: fmi2Component) -> Option<PathBuf> {
    unsafe { (c as *const Instance<M>).as_ref() }.and_then(|i| i.resource_dir.clone())
}
