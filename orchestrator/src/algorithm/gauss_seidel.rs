//! The Gauss–Seidel sweep of one macro step: units step one after another in the plan's
//! order, each getting its inputs just before its `do_step` from a buffer that already holds
//! the new outputs of the units before it.

use super::fixed_step::due;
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
    ) -> Result<(), AlgorithmError> {
        let err = AlgorithmError::at(n, t);
        for u in 0..self.plan.len() {
            let d = self.plan[u].decimation;
            if self.plan[u].strong {
                if due(n, d) {
                    self.step_group(slaves, u, n, t, h)?;
                }
                continue;
            }
            let i = self.plan[u].members[0];
            if due(n, d) {
                self.set_inputs(slaves, i).map_err(&err)?;
                self.step_one(slaves, i, n, t, h * d as f64)?;
            }
            // published in the base step that ends where its own step ends, so
            // that no one sees a value before its time
            if due(n + 1, d) {
                self.get_outputs(slaves, i).map_err(&err)?;
            }
        }
        Ok(())
    }
}
