//! Strong coupling of one group (see the [module documentation](super)): save every member's
//! state at `t_n`, step the group in Gauss–Seidel order, compare the inputs each member got
//! from the others with what the new outputs give under the hold rule, and repeat from the
//! saved states until they agree or the iterations run out.

use super::{AlgorithmError, FixedStepAlgorithm, StrongCoupling};
use crate::slave::Slave;

/// The largest residual of an iteration: (residual, connection index, tolerance).
type Worst = (f64, usize, f64);

impl FixedStepAlgorithm {
    /// Step strongly coupled unit `u` over macro step `n` (from `t`, base step `h`).
    pub(super) fn step_group(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        u: usize,
        n: u64,
        t: f64,
        h: f64,
    ) -> Result<(), AlgorithmError> {
        let hh = h * self.plan[u].decimation as f64;
        self.save_group_start(slaves, u, n, t)?;
        let sc = self.config.strong_coupling.clone();
        let mut worst = (0.0f64, 0usize, 0.0f64);
        for iter in 0..sc.max_iterations.max(1) {
            self.iterate_group(slaves, u, n, t, hh, iter)?;
            self.coupling_iterations += 1;
            if self.terminated.is_some() {
                // a slave that ended the simulation cannot be restored and stepped again
                return Ok(());
            }
            let ok;
            (ok, worst) = self.group_residual(u, &sc);
            if ok {
                return Ok(());
            }
        }
        Err(self.not_converged(n, t, &sc, worst))
    }

    /// Save each member's state at `t_n` and the coupling values its internal inputs start
    /// from.
    fn save_group_start(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        u: usize,
        n: u64,
        t: f64,
    ) -> Result<(), AlgorithmError> {
        for k in 0..self.plan[u].members.len() {
            let m = self.plan[u].members[k];
            let hdl = self.states[m].ok_or_else(|| {
                AlgorithmError::Config(format!(
                    "{}: no saved state for strong coupling",
                    self.names[m]
                ))
            })?;
            slaves[m]
                .update_state(hdl)
                .map_err(AlgorithmError::at(n, t))?;
            let ex = &self.exchange;
            let p = &mut self.ports[m];
            for k in 0..p.real_in.vrs.len() {
                if p.real_internal[k] {
                    let (f, o) = p.real_fo[k];
                    p.real_start[k] = ex.reals[p.real_in.src[k]] * f + o;
                }
            }
        }
        Ok(())
    }

    /// One pass over the group: on a repeat restore the members to `t_n`, then set inputs,
    /// step and read outputs member by member.
    fn iterate_group(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        u: usize,
        n: u64,
        t: f64,
        hh: f64,
        iter: u32,
    ) -> Result<(), AlgorithmError> {
        let err = AlgorithmError::at(n, t);
        let nm = self.plan[u].members.len();
        if iter > 0 {
            for k in 0..nm {
                let m = self.plan[u].members[k];
                if let Some(hdl) = self.states[m] {
                    slaves[m].restore_state(hdl).map_err(&err)?;
                }
            }
        }
        for k in 0..nm {
            let m = self.plan[u].members[k];
            self.set_inputs_mode(slaves, m, true, iter > 0)
                .map_err(&err)?;
            self.step_one(slaves, m, n, t, hh)?;
            self.get_outputs(slaves, m).map_err(&err)?;
        }
        Ok(())
    }

    /// Do the inputs fed from inside the group agree with the group's outputs now? With the
    /// largest Real residual.
    fn group_residual(&self, u: usize, sc: &StrongCoupling) -> (bool, Worst) {
        let mut worst = (0.0, usize::MAX, 0.0);
        let mut ok = true;
        for &m in &self.plan[u].members {
            let p = &self.ports[m];
            for j in 0..p.real_in.vrs.len() {
                if !p.real_internal[j] {
                    continue;
                }
                let v = Self::input_value(p, &self.exchange, j, true, false, sc);
                let r = (v - p.real_in.buf[j]).abs();
                let tol = sc.abs_tol + sc.rel_tol * v.abs();
                if !(r <= tol) {
                    ok = false;
                }
                if !(r <= worst.0) || worst.1 == usize::MAX {
                    worst = (r, p.real_in.conn[j], tol);
                }
            }
            for j in 0..p.int_in.vrs.len() {
                if self.exchange.integers[p.int_in.src[j]] != p.int_in.buf[j] {
                    ok = false;
                }
            }
            for j in 0..p.bool_in.vrs.len() {
                if self.exchange.booleans[p.bool_in.src[j]] != p.bool_in.buf[j] {
                    ok = false;
                }
            }
        }
        (ok, worst)
    }

    /// The error after the last iteration, naming the connection with the largest residual.
    fn not_converged(&self, n: u64, t: f64, sc: &StrongCoupling, worst: Worst) -> AlgorithmError {
        let connection = match self.connections.get(worst.1) {
            Some(c) => format!(
                "{}.{} -> {}.{}",
                self.names[c.from], c.from_var, self.names[c.to], c.to_var
            ),
            None => "(integer/boolean connection)".into(),
        };
        AlgorithmError::NotConverged {
            step: n,
            time: t,
            iterations: sc.max_iterations,
            connection,
            residual: worst.0,
            tolerance: worst.2,
        }
    }
}
