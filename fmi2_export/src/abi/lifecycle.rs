//! The life cycle after instantiation: debug logging, experiment setup, initialization mode,
//! terminate and reset.

use super::event;
use super::ptr::{slice, text};
use crate::guard::{error, from_model, guard};
use crate::instance::{Clock, Instance};
use crate::model::{InstantiateContext, Model, Values};
use crate::state::{Func, State};
use crate::types::*;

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
