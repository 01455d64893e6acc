//! The [`Slave`] calls of an FMU instance: experiment setup, initialization mode, value
//! access by type (`fmi2Boolean` converted, strings copied), `fmi2DoStep` (with the
//! `fmi2Discard` outcome), termination and the log.

use super::ffi::*;
use super::FmuSlave;
use crate::slave::{check_len, LogCounts, LogMessage, Slave, SlaveError, StateHandle, StepOutcome};
use modeldesc::ModelDescription;
use std::ffi::{CStr, CString};

impl FmuSlave {
    /// Before a value call of `nvr` references and `nvals` values: equal lengths, the
    /// instance not poisoned; `false` when there is nothing to do (`nvr == 0`).
    #[inline]
    fn begin(&self, call: &'static str, nvr: usize, nvals: usize) -> Result<bool, SlaveError> {
        check_len(&self.name, call, nvr, nvals)?;
        if nvr == 0 {
            return Ok(false);
        }
        self.guard(call)?;
        Ok(true)
    }
}

impl Slave for FmuSlave {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn model_description(&self) -> &ModelDescription {
        &self.lib.md
    }
    fn setup(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError> {
        self.guard("fmi2SetupExperiment")?;
        // SAFETY: live instance, plain values.
        let s = unsafe {
            (self.lib.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }
    fn enter_initialization(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2EnterInitializationMode")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.enter_initialization_mode)(self.c) };
        self.check("fmi2EnterInitializationMode", s)
    }
    fn exit_initialization(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2ExitInitializationMode")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.exit_initialization_mode)(self.c) };
        self.check("fmi2ExitInitializationMode", s)
    }
    #[inline]
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        if !self.begin("fmi2SetReal", vr.len(), values.len())? {
            return Ok(());
        }
        // SAFETY: slices of equal length nvr.
        let s = unsafe { (self.lib.api.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }
    #[inline]
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        if !self.begin("fmi2GetReal", vr.len(), values.len())? {
            return Ok(());
        }
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }
    #[inline]
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        if !self.begin("fmi2SetInteger", vr.len(), values.len())? {
            return Ok(());
        }
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.set_integer)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }
    #[inline]
    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        if !self.begin("fmi2GetInteger", vr.len(), values.len())? {
            return Ok(());
        }
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.get_integer)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }
    #[inline]
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        if !self.begin("fmi2SetBoolean", vr.len(), values.len())? {
            return Ok(());
        }
        self.bool_buf.clear();
        self.bool_buf
            .extend(values.iter().map(|&b| b as fmi2Boolean));
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.set_boolean)(self.c, vr.as_ptr(), vr.len(), self.bool_buf.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }
    #[inline]
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        if !self.begin("fmi2GetBoolean", vr.len(), values.len())? {
            return Ok(());
        }
        self.bool_buf.clear();
        self.bool_buf.resize(vr.len(), 0);
        // SAFETY: slices of equal length nvr.
        let s = unsafe {
            (self.lib.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), self.bool_buf.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)?;
        for (o, b) in values.iter_mut().zip(&self.bool_buf) {
            *o = *b != 0;
        }
        Ok(())
    }
    fn set_string(&mut self, vr: &[u32], values: &[String]) -> Result<(), SlaveError> {
        if !self.begin("fmi2SetString", vr.len(), values.len())? {
            return Ok(());
        }
        let mut owned = Vec::with_capacity(values.len());
        for v in values {
            owned.push(CString::new(v.as_str()).map_err(|_| SlaveError::Failed {
                instance: self.name.clone(),
                call: "fmi2SetString",
                status: format!("value {v:?} contains a NUL byte"),
                messages: Vec::new(),
            })?);
        }
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: slices of equal length nvr; strings live across the call.
        let s = unsafe { (self.lib.api.set_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.check("fmi2SetString", s)
    }
    fn get_string(&mut self, vr: &[u32], values: &mut [String]) -> Result<(), SlaveError> {
        if !self.begin("fmi2GetString", vr.len(), values.len())? {
            return Ok(());
        }
        let mut ptrs: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        // SAFETY: slices of equal length nvr.
        let s =
            unsafe { (self.lib.api.get_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        for (o, p) in values.iter_mut().zip(&ptrs) {
            *o = if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU returns NUL-terminated strings valid until the next call.
                unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned()
            };
        }
        Ok(())
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, SlaveError> {
        self.guard("fmi2DoStep")?;
        // SAFETY: live instance, plain values.
        let s = unsafe { (self.lib.api.do_step)(self.c, t, h, 1) };
        if s == FMI2_DISCARD {
            return Ok(self.discard_outcome());
        }
        self.check("fmi2DoStep", s)?;
        Ok(StepOutcome::Complete)
    }
    fn save_state(&mut self) -> Result<StateHandle, SlaveError> {
        self.get_fmu_state()
    }
    fn update_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.update_fmu_state(h)
    }
    fn restore_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.set_fmu_state(h)
    }
    fn release_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.free_fmu_state(h)
    }
    fn serialize_state(&mut self, h: StateHandle) -> Result<Vec<u8>, SlaveError> {
        self.serialize_fmu_state(h)
    }
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle, SlaveError> {
        self.deserialize_fmu_state(bytes)
    }
    fn time(&mut self) -> Option<f64> {
        let f = self.lib.api.get_real_status?;
        if self.poisoned {
            return None;
        }
        let mut t = f64::NAN;
        // SAFETY: live instance; t is a valid out-pointer.
        let s = unsafe { f(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        // A slave that does not know its time (some report OK with NaN) is not checked.
        (s == FMI2_OK && t.is_finite()).then_some(t)
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.guard("fmi2Terminate")?;
        // SAFETY: live instance.
        let s = unsafe { (self.lib.api.terminate)(self.c) };
        self.check("fmi2Terminate", s)
    }
    fn take_log(&mut self) -> Vec<LogMessage> {
        self.sink
            .recent
            .lock()
            .map(|mut v| v.drain(..).collect())
            .unwrap_or_default()
    }
    fn log_counts(&self) -> LogCounts {
        FmuSlave::log_counts(self)
    }
    fn as_fmu(&mut self) -> Option<&mut FmuSlave> {
        Some(self)
    }
}
