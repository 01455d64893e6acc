//! `fmi2DoStep` (communication point, step size and stop time checked before the model steps)
//! and `fmi2CancelStep`.

use crate::guard::{error, from_model, guard, Fail};
use crate::instance::{time_tolerance, Instance};
use crate::model::Model;
use crate::state::{Func, State};
use crate::types::*;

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
