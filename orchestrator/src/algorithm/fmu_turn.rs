//! An FMU instance's turn in a sweep, with the direct calls of
//! [`FmuSlave`](crate::fmu::FmuSlave) (static calls, each status tested as one integer, the
//! error built out of line and returned boxed, one pointer): the same transfers, statistics
//! and results as the [`Slave`](crate::slave::Slave) calls of [`super::exchange`] and
//! [`FixedStepAlgorithm::step_of`], which every other slave takes.

use super::{AlgorithmError, FixedStepAlgorithm};
use crate::fmu::ffi::{fmi2Status, FMI2_OK};
use crate::fmu::FmuSlave;
use crate::slave::{SlaveError, StepOutcome};

/// What a turn may do: set the inputs, step, read the outputs.
#[derive(Clone, Copy)]
pub(super) struct Turn {
    pub(super) set: bool,
    pub(super) step: bool,
    pub(super) get: bool,
}

/// A failed turn's error (built in a cold path; one pointer on the way out).
pub(super) type Failed = Box<AlgorithmError>;

/// The error of a slave call in macro step `n` at time `t`, boxed.
#[cold]
#[inline(never)]
fn failed(e: SlaveError, n: u64, t: f64) -> Failed {
    Box::new(AlgorithmError::at(n, t)(e))
}

impl FixedStepAlgorithm {
    /// FMU instance `i`'s turn from `t` by `h` (macro step `n`): what `turn` says, in the
    /// order set inputs (the plain exchange), step, read outputs.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn fmu_turn(
        &mut self,
        f: &mut FmuSlave,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
        turn: Turn,
    ) -> Result<(), Failed> {
        if turn.set {
            self.set_inputs_fmu(f, i, n, t)?;
        }
        if turn.step {
            self.step_fmu(f, i, n, t, h)?;
        }
        if turn.get {
            self.get_outputs_fmu(f, i, n, t)?;
        }
        Ok(())
    }

    /// Set the inputs of FMU instance `i` from the buffers (the plain exchange).
    #[inline(always)]
    pub(super) fn set_inputs_fmu(
        &mut self,
        f: &mut FmuSlave,
        i: usize,
        n: u64,
        t: f64,
    ) -> Result<(), Failed> {
        let ex = &self.exchange;
        let p = &mut self.ports[i];
        Self::gather(p, ex);
        let s = f.set_real_status(&p.real_in.vrs, &p.real_in.buf);
        if s != FMI2_OK {
            check(f, "fmi2SetReal", s, n, t)?;
        }
        if !(p.int_in.vrs.is_empty() && p.bool_in.vrs.is_empty()) {
            Self::set_discrete(f, p, ex).map_err(|e| failed(e, n, t))?;
        }
        Ok(())
    }

    /// Read the outputs of FMU instance `i` into the buffers.
    #[inline(always)]
    pub(super) fn get_outputs_fmu(
        &mut self,
        f: &mut FmuSlave,
        i: usize,
        n: u64,
        t: f64,
    ) -> Result<(), Failed> {
        let p = &self.ports[i];
        let ex = &mut self.exchange;
        let out = ex
            .reals
            .get_mut(p.real_at..p.real_at + p.real_out.len())
            .unwrap_or_default();
        let s = f.get_real_status(&p.real_out, out);
        if s != FMI2_OK {
            check(f, "fmi2GetReal", s, n, t)?;
        }
        if !(p.int_out.is_empty() && p.bool_out.is_empty()) {
            Self::get_discrete(f, p, ex).map_err(|e| failed(e, n, t))?;
        }
        Ok(())
    }

    /// `do_step` of FMU instance `i`, counted and timed as [`step_of`](Self::step_of).
    #[inline(always)]
    pub(super) fn step_fmu(
        &mut self,
        f: &mut FmuSlave,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), Failed> {
        if let Some(st) = self.stats.get_mut(i) {
            st.steps += 1;
        }
        let s = if self.timed(i) {
            self.clocked(i, || f.do_step_status(t, h))
        } else {
            f.do_step_status(t, h)
        };
        if s == FMI2_OK {
            return Ok(());
        }
        self.fmu_step_outcome(f, s, i, n, t, h)
    }

    /// An `fmi2DoStep` that returned `s`, not `fmi2OK`: a warning is counted, a request to
    /// end the simulation kept, anything else is the step's error.
    #[cold]
    #[inline(never)]
    fn fmu_step_outcome(
        &mut self,
        f: &mut FmuSlave,
        s: fmi2Status,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), Failed> {
        match f.step_result(s) {
            Ok(StepOutcome::Complete) => Ok(()),
            other => Ok(self.step_outcome(other, i, n, t, h)?),
        }
    }
}

/// The result of value call `call` that returned `s`, not `fmi2OK`.
#[cold]
#[inline(never)]
fn check(
    f: &mut FmuSlave,
    call: &'static str,
    s: fmi2Status,
    n: u64,
    t: f64,
) -> Result<(), Failed> {
    f.status_result(call, s).map_err(|e| failed(e, n, t))
}
