//! Fixed internal time grid `t0 + n·dt` for sub-stepping inside a communication step.
//!
//! A communication step [t, t+H] is cut at the grid points it contains; a step that does not end
//! on the grid ends with a partial sub-step, and the next call first completes the sub-step up
//! to the next grid point. So any H that is a multiple of dt reproduces exactly the same
//! sequence of sub-steps (bit-identical results), and other H stay on the same grid.

use serde::{Deserialize, Serialize};

/// Position on the internal grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// t0 [s], start of the grid.
    pub t0_s: f64,
    /// dt [s], internal step.
    pub dt_s: f64,
    /// Number of grid points passed.
    pub n: u64,
    /// Current time [s] (= t0 + n·dt unless the last sub-step was partial).
    pub t_s: f64,
}

/// One sub-step to do: from `t_s` for `h_s`; `at_grid` = it starts on grid point `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubStep {
    pub h_s: f64,
    pub start_n: u64,
    pub at_grid: bool,
}

impl Grid {
    pub fn new(t0_s: f64, dt_s: f64) -> Grid {
        Grid {
            t0_s,
            dt_s,
            n: 0,
            t_s: t0_s,
        }
    }
    /// Time of grid point `n`.
    pub fn point(&self, n: u64) -> f64 {
        self.t0_s + n as f64 * self.dt_s
    }
    fn on_grid(&self) -> bool {
        self.t_s == self.point(self.n)
    }
    /// Next sub-step towards `t_end_s`, or `None` when `t_end_s` is reached; advances the grid.
    /// Times within 1e-9·dt of a grid point count as on it.
    pub fn next(&mut self, t_end_s: f64) -> Option<SubStep> {
        let tol = 1e-9 * self.dt_s;
        if t_end_s - self.t_s <= tol {
            return None;
        }
        let at_grid = self.on_grid();
        let start_n = self.n;
        let t_next = self.point(self.n + 1);
        if t_next <= t_end_s + tol {
            let h = t_next - self.t_s;
            self.n += 1;
            self.t_s = t_next;
            Some(SubStep {
                h_s: h,
                start_n,
                at_grid,
            })
        } else {
            let h = t_end_s - self.t_s;
            self.t_s = t_end_s;
            Some(SubStep {
                h_s: h,
                start_n,
                at_grid,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multiples_and_partial_steps() {
        let mut g = Grid::new(0.0, 0.001);
        let mut hs = vec![];
        while let Some(s) = g.next(0.0025) {
            hs.push((s.h_s, s.at_grid));
        }
        assert_eq!(hs.len(), 3);
        assert!(!hs[0].0.is_nan() && hs[2].1);
        assert!((hs[2].0 - 0.0005).abs() < 1e-15);
        // completes the partial step, then full steps on grid
        let s = g.next(0.004).unwrap();
        assert!(!s.at_grid && (s.h_s - 0.0005).abs() < 1e-12);
        assert_eq!(g.n, 3);
        assert_eq!(g.t_s, g.point(3));
    }
}
