//! The stepping loop's calls on an FMU instance: `fmi2SetReal`, `fmi2GetReal` and
//! `fmi2DoStep` returning the `fmi2Status` as it came, so that the loop tests one integer per
//! call and builds no `Result` on the way; a status other than `fmi2OK` is then turned into
//! the very result the [`Slave`](crate::slave::Slave) call gives (warnings counted, a Fatal
//! poisoning the instance, `fmi2Discard` asked about) by [`FmuSlave::status_result`] and
//! [`FmuSlave::step_result`], out of line.

use super::ffi::*;
use super::FmuSlave;
use crate::slave::{SlaveError, StepOutcome};

/// The status the direct calls return for an instance poisoned by an earlier `fmi2Fatal`
/// (no FMI call is made then); not an `fmi2Status` value.
const POISONED: fmi2Status = -1;

impl FmuSlave {
    /// `fmi2SetReal` of `min(vr.len(), values.len())` values (the caller passes equal
    /// lengths); `nvr == 0` makes no call.
    #[inline]
    pub fn set_real_status(&mut self, vr: &[u32], values: &[f64]) -> fmi2Status {
        debug_assert_eq!(
            vr.len(),
            values.len(),
            "exchange plan: one value per reference"
        );
        let n = vr.len().min(values.len());
        if n == 0 {
            return FMI2_OK;
        }
        if self.poisoned {
            return POISONED;
        }
        // SAFETY: live instance; both arrays hold at least n elements.
        unsafe { (self.lib.api.set_real)(self.c, vr.as_ptr(), n, values.as_ptr()) }
    }

    /// `fmi2GetReal`, as [`set_real_status`](Self::set_real_status).
    #[inline]
    pub fn get_real_status(&mut self, vr: &[u32], values: &mut [f64]) -> fmi2Status {
        debug_assert_eq!(
            vr.len(),
            values.len(),
            "exchange plan: one slot per reference"
        );
        let n = vr.len().min(values.len());
        if n == 0 {
            return FMI2_OK;
        }
        if self.poisoned {
            return POISONED;
        }
        // SAFETY: live instance; both arrays hold at least n elements.
        unsafe { (self.lib.api.get_real)(self.c, vr.as_ptr(), n, values.as_mut_ptr()) }
    }

    /// `fmi2DoStep(t, h, fmi2True)`.
    #[inline]
    pub fn do_step_status(&mut self, t: f64, h: f64) -> fmi2Status {
        if self.poisoned {
            return POISONED;
        }
        // SAFETY: live instance, plain values.
        unsafe { (self.lib.api.do_step)(self.c, t, h, 1) }
    }

    /// The result of value call `call` that returned `s` (what the `Slave` call returns).
    #[cold]
    #[inline(never)]
    pub fn status_result(&mut self, call: &'static str, s: fmi2Status) -> Result<(), SlaveError> {
        if s == POISONED {
            return self.guard(call);
        }
        self.check(call, s)
    }

    /// The result of an `fmi2DoStep` that returned `s` (what [`Slave::do_step`] returns).
    ///
    /// [`Slave::do_step`]: crate::slave::Slave::do_step
    #[cold]
    #[inline(never)]
    pub fn step_result(&mut self, s: fmi2Status) -> Result<StepOutcome, SlaveError> {
        if s == POISONED {
            self.guard("fmi2DoStep")?;
        }
        if s == FMI2_DISCARD {
            return Ok(self.discard_outcome());
        }
        self.check("fmi2DoStep", s)?;
        Ok(StepOutcome::Complete)
    }
}
