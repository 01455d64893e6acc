//! The Jacobi sweep of one macro step (libcosim's `fixed_step_algorithm`): every due slave
//! gets its inputs from the buffer (outputs at `t_n`), all step, then the outputs of those
//! whose step ends now are read.

use super::fixed_step::due;
use super::fmu_turn::{Failed, Turn};
use super::FixedStepAlgorithm;
use crate::slave::Slave;

/// The passes of a Jacobi macro step (the const parameter of
/// [`FixedStepAlgorithm::jacobi_pass`]).
const SET_INPUTS: u8 = 0;
const STEP: u8 = 1;
const GET_OUTPUTS: u8 = 2;

impl FixedStepAlgorithm {
    /// Macro step `n → n+1` from `t` with base step `h`, Jacobi order.
    pub(super) fn step_jacobi(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), Failed> {
        self.jacobi_pass::<SET_INPUTS>(slaves, n, t, h)?;
        // Strong groups iterate here, seeing only t_n values of the other units
        // (whose outputs are read after every unit has stepped).
        self.jacobi_pass::<STEP>(slaves, n, t, h)?;
        // A decimated slave publishes when its step has ended in time (libcosim's
        // `fixed_step_algorithm` transfers at the same point).
        self.jacobi_pass::<GET_OUTPUTS>(slaves, n, t, h)
    }

    /// One pass over the units: the due ones get their inputs, step, or publish.
    fn jacobi_pass<const PASS: u8>(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), Failed> {
        for u in 0..self.plan.len() {
            let unit = &self.plan[u];
            let (d, i, strong) = (unit.decimation, unit.lead, unit.strong);
            let due_now = if PASS == GET_OUTPUTS {
                due(n + 1, d)
            } else {
                due(n, d)
            };
            if !due_now || (strong && PASS != STEP) {
                continue;
            }
            if strong {
                self.step_group(slaves, u, n, t, h)?;
                continue;
            }
            let Some(s) = slaves.get_mut(i) else {
                return Err(Box::new(Self::no_slave(i)));
            };
            let hd = h * d as f64;
            match s.as_fmu() {
                Some(f) => match PASS {
                    SET_INPUTS => self.set_inputs_fmu(f, i, n, t)?,
                    STEP => self.step_fmu(f, i, n, t, hd)?,
                    _ => self.get_outputs_fmu(f, i, n, t)?,
                },
                None => {
                    let turn = Turn {
                        set: PASS == SET_INPUTS,
                        step: PASS == STEP,
                        get: PASS == GET_OUTPUTS,
                    };
                    self.slave_turn(&mut **s, i, n, t, hd, turn)?
                }
            }
        }
        Ok(())
    }
}
