//! Driving an instance of the [`Harness`]'s model through the ABI: instantiate, bring it into
//! a given state, free it whatever its state, and the FMU-state fixture.

use crate::harness::{status_name, Harness};
use crate::inspect::{force_state, state_of};
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Func, Model, State};
use std::ptr::{null, null_mut};

impl<M: Model> Harness<M> {
    /// `fmi2Instantiate` with full control over the arguments.
    pub fn instantiate_raw(
        &self,
        name: fmi2String,
        ty: fmi2Type,
        guid: fmi2String,
        res: fmi2String,
        callbacks: *const fmi2CallbackFunctions,
        logging_on: bool,
    ) -> fmi2Component {
        let on = if logging_on { fmi2True } else { fmi2False };
        unsafe { abi::instantiate::<M>(name, ty, guid, res, callbacks, fmi2False, on) }
    }

    pub(crate) fn res_ptr(&self) -> fmi2String {
        self.resources.as_ref().map_or(null(), |r| r.as_ptr())
    }

    /// A new instance (asserted non-null), debug logging as given.
    pub fn instance(&self, logging_on: bool) -> fmi2Component {
        let c = self.instantiate_raw(
            self.name.as_ptr(),
            fmi2CoSimulation,
            self.guid.as_ptr(),
            self.res_ptr(),
            &*self.callbacks,
            logging_on,
        );
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed:\n  {}",
            Self::dump(&self.take())
        );
        c
    }

    pub(crate) fn ok(&self, what: &str, s: fmi2Status) {
        assert!(
            s == fmi2OK || s == fmi2Warning,
            "setup call {what} returned {}:\n  {}",
            status_name(s),
            Self::dump(&self.take())
        );
    }

    /// A fresh instance in `state` (StepInProgress, StepFailed, StepCanceled and Fatal are
    /// forced; Error is reached by a DoStep at a wrong time). Logging off, stop time undefined.
    pub fn in_state(&self, state: State) -> fmi2Component {
        self.in_state_with(state, false, None)
    }

    /// As [`Harness::in_state`], with debug logging and an optional stop time.
    pub fn in_state_with(
        &self,
        state: State,
        logging_on: bool,
        stop: Option<f64>,
    ) -> fmi2Component {
        let c = self.instance(logging_on);
        if state == State::Instantiated {
            self.take();
            return c;
        }
        unsafe {
            let (sd, st) = match stop {
                Some(s) => (fmi2True, s),
                None => (fmi2False, 0.0),
            };
            self.ok(
                "fmi2SetupExperiment",
                abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, sd, st),
            );
            self.ok(
                "fmi2EnterInitializationMode",
                abi::enter_initialization_mode::<M>(c),
            );
            if state != State::InitializationMode {
                self.ok(
                    "fmi2ExitInitializationMode",
                    abi::exit_initialization_mode::<M>(c),
                );
                match state {
                    State::Terminated => self.ok("fmi2Terminate", abi::terminate::<M>(c)),
                    State::Error => {
                        let s = abi::do_step::<M>(c, 1e9, self.h, fmi2True);
                        assert_eq!(s, fmi2Error, "driving into Error");
                    }
                    State::StepInProgress
                    | State::StepFailed
                    | State::StepCanceled
                    | State::Fatal => force_state::<M>(c, state),
                    _ => {}
                }
            }
            assert_eq!(
                state_of::<M>(c),
                Some(state),
                "driving into {}",
                state.name()
            );
        }
        self.take();
        c
    }

    /// Free an instance whatever its state.
    pub fn free(&self, c: fmi2Component) {
        unsafe {
            if state_of::<M>(c).is_some_and(|s| !Func::FreeInstance.allowed_in(s)) {
                force_state::<M>(c, State::Terminated);
            }
            abi::free_instance::<M>(c);
        }
        self.take();
    }

    /// An FMU state of an instance in StepComplete, and its serialised bytes.
    pub(crate) fn fixture(&self) -> (fmi2Component, fmi2FMUstate, Vec<u8>) {
        let c = self.in_state(State::StepComplete);
        let mut s: fmi2FMUstate = null_mut();
        let mut n = 0usize;
        unsafe {
            self.ok("fmi2GetFMUstate", abi::get_fmu_state::<M>(c, &mut s));
            self.ok(
                "fmi2SerializedFMUstateSize",
                abi::serialized_fmu_state_size::<M>(c, s, &mut n),
            );
            let mut buf = vec![0u8; n];
            self.ok(
                "fmi2SerializeFMUstate",
                abi::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr() as *mut fmi2Byte, n),
            );
            (c, s, buf)
        }
    }

    pub(crate) fn free_fixture(&self, (c, mut s, _): (fmi2Component, fmi2FMUstate, Vec<u8>)) {
        unsafe {
            self.ok("fmi2FreeFMUstate", abi::free_fmu_state::<M>(c, &mut s));
        }
        self.free(c);
    }
}
