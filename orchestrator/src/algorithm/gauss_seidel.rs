//! The Gauss–Seidel sweep of one macro step: units step one after another in the plan's
//! order, each getting its inputs just before its `do_step` from a buffer that already holds
//! the new outputs of the units before it.

use super::fixed_step::due;
use super::fmu_turn::{Failed, Turn};
use super::{AlgorithmError, FixedStepAlgorithm};
use crate::slave::Slave;

impl FixedStepAlgorithm {
    /// Macro step `n → n+1` from `t` with base step `h`, Gauss–Seidel order.
    pub(super) fn step_gauss_seidel(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), Failed> {
        for u in 0..self.plan.len() {
            let unit = &self.plan[u];
            let (d, i) = (unit.decimation, unit.lead);
            if unit.strong {
                if due(n, d) {
                    self.step_group(slaves, u, n, t, h)?;
                }
                continue;
            }
            // inputs and step when the slave's step starts; outputs published in the base
            // step that ends where its own step ends, so that no one sees a value before its
            // time
            let (step, get) = (due(n, d), due(n + 1, d));
            if !(step || get) {
                continue;
            }
            let turn = Turn {
                set: step,
                step,
                get,
            };
            let Some(s) = slaves.get_mut(i) else {
                return Err(Box::new(Self::no_slave(i)));
            };
            let hd = h * d as f64;
            match s.as_fmu() {
                Some(f) => self.fmu_turn(f, i, n, t, hd, turn)?,
                None => self.slave_turn(&mut **s, i, n, t, hd, turn)?,
            }
        }
        Ok(())
    }

    /// Instance `i`'s turn through the [`Slave`] calls (as
    /// [`fmu_turn`](Self::fmu_turn) for an FMU).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn slave_turn(
        &mut self,
        s: &mut dyn Slave,
        i: usize,
        n: u64,
        t: f64,
        h: f64,
        turn: Turn,
    ) -> Result<(), AlgorithmError> {
        if turn.set {
            self.set_inputs_of(s, i, false, false)
                .map_err(AlgorithmError::at(n, t))?;
        }
        if turn.step {
            self.step_of(s, i, n, t, h)?;
        }
        if turn.get {
            self.get_outputs_of(s, i)
                .map_err(AlgorithmError::at(n, t))?;
        }
        Ok(())
    }
}
