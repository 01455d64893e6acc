//! The Jacobi sweep of one macro step (libcosim's `fixed_step_algorithm`): every due slave
//! gets its inputs from the buffer (outputs at `t_n`), all step, then the outputs of those
//! whose step ends now are read.

use super::fixed_step::due;
use super::{AlgorithmError, FixedStepAlgorithm};
use crate::slave::Slave;

impl FixedStepAlgorithm {
    /// Macro step `n → n+1` from `t` with base step `h`, Jacobi order.
    pub(super) fn step_jacobi(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        let err = AlgorithmError::at(n, t);
        for u in 0..self.plan.len() {
            if self.plan[u].strong || !due(n, self.plan[u].decimation) {
                continue;
            }
            let i = self.plan[u].members[0];
            self.set_inputs(slaves, i).map_err(&err)?;
        }
        // Strong groups iterate here, seeing only t_n values of the other units
        // (whose outputs are read after every unit has stepped).
        for u in 0..self.plan.len() {
            let d = self.plan[u].decimation;
            if !due(n, d) {
                continue;
            }
            if self.plan[u].strong {
                self.step_group(slaves, u, n, t, h)?;
            } else {
                let i = self.plan[u].members[0];
                self.step_one(slaves, i, n, t, h * d as f64)?;
            }
        }
        // A decimated slave publishes when its step has ended in time (libcosim's
        // `fixed_step_algorithm` transfers at the same point).
        for u in 0..self.plan.len() {
            if self.plan[u].strong || !due(n + 1, self.plan[u].decimation) {
                continue;
            }
            let i = self.plan[u].members[0];
            self.get_outputs(slaves, i).map_err(&err)?;
        }
        Ok(())
    }
}
