//! Fixed-step integration inside a communication step, shared by the FMU crates and by any
//! in-process reference that integrates their physics: the internal time grid `t0 + n·dt`
//! ([`Grid`]) and one classical Runge–Kutta step ([`rk4`], [`try_rk4`]) generic over the state
//! ([`StateVector`]). Pure safe Rust, no allocation, no dynamic dispatch: the integrator is
//! monomorphised and inlined into each caller.
//!
//! A communication step [t, t+H] is cut at the grid points it contains; a step that does not end
//! on the grid ends with a partial sub-step, and the next call first completes the sub-step up
//! to the next grid point. So any H that is a multiple of dt reproduces exactly the same
//! sequence of sub-steps (bit-identical results), and other H stay on the same grid.
//!
//! RK4 (Butcher tableau 0; ½, ½; ½, 0, ½; 1, 0, 0, 1; weights 1/6, 1/3, 1/3, 1/6):
//!
//! ```text
//! k1 = f(t, y),  k2 = f(t + h/2, y + h/2·k1),  k3 = f(t + h/2, y + h/2·k2),  k4 = f(t + h, y + h·k3)
//! y' = y + h/6·(k1 + 2k2 + 2k3 + k4)
//! ```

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

/// One sub-step to do: from the grid's time before the call, for `h_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubStep {
    /// Length of the sub-step [s] (dt, or less for a partial one).
    pub h_s: f64,
    /// Index of the grid point at or before the start of the sub-step.
    pub start_n: u64,
    /// Whether the sub-step starts on grid point `start_n` (false when it completes a
    /// partial one).
    pub at_grid: bool,
}

impl Grid {
    /// A grid starting at `t0_s` with step `dt_s`, positioned at its start.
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
        let h_s = if t_next <= t_end_s + tol {
            let h = t_next - self.t_s;
            self.n += 1;
            self.t_s = t_next;
            h
        } else {
            let h = t_end_s - self.t_s;
            self.t_s = t_end_s;
            h
        };
        Some(SubStep {
            h_s,
            start_n,
            at_grid,
        })
    }
}

/// A state an explicit integrator can combine: a fixed set of `f64` components.
///
/// Implemented by listing the components once in [`StateVector::zip_map`]; [`Self::axpy`]
/// and the RK4 update are built on it. Arrays of states are states ([`StateVector`] for
/// `[S; M]`), so a joint state is a struct of arrays of the models' states.
pub trait StateVector: Copy {
    /// A state whose every component is `f(self_i, [others[0]_i, …, others[K-1]_i])`.
    fn zip_map<const K: usize>(&self, others: [&Self; K], f: impl Fn(f64, [f64; K]) -> f64)
        -> Self;

    /// `self + a·d`, component-wise.
    #[inline(always)]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        self.zip_map([d], |y, [x]| y + a * x)
    }
}

impl<S: StateVector, const M: usize> StateVector for [S; M] {
    // `i` runs over the positions of an `[S; M]` and every operand is an `[S; M]`: in bounds by
    // the type, and the index form is what lets the compiler unroll the loop.
    #[allow(clippy::indexing_slicing)]
    #[inline(always)]
    fn zip_map<const K: usize>(
        &self,
        others: [&Self; K],
        f: impl Fn(f64, [f64; K]) -> f64,
    ) -> Self {
        let mut r = *self;
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = self[i].zip_map(others.map(|o| &o[i]), &f);
        }
        r
    }
}

/// The order in which the RK4 update sums the four slopes. Both are the same weights; they
/// differ in floating-point rounding only, and each model keeps the order its published
/// results were computed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rk4Sum {
    /// `y + h/6·(k1 + 2·(k2 + k3) + k4)` (one multiplication less per component).
    Paired,
    /// `y + h/6·(k1 + 2·k2 + 2·k3 + k4)`, left to right.
    InOrder,
}

/// The right-hand side `dy/dt = f(t, y)` of an ODE, for [`rk4`]. Every closure
/// `FnMut(f64, &S) -> S` is one. A hot model implements it on its own type with
/// `#[inline(always)]`, so the four stage evaluations are inlined into the step as in a
/// hand-written RK4 (a closure is inlined at the compiler's discretion, and with four call
/// sites a large one is not).
pub trait Derivative<S> {
    /// dy/dt at time `t_s` [s] and state `y`.
    fn derivative(&mut self, t_s: f64, y: &S) -> S;
}

impl<S, F: FnMut(f64, &S) -> S> Derivative<S> for F {
    #[inline(always)]
    fn derivative(&mut self, t_s: f64, y: &S) -> S {
        self(t_s, y)
    }
}

/// One RK4 step of `h_s` [s] from `y` at `t_s` [s] for `dy/dt = f(t, y)`.
#[inline(always)]
pub fn rk4<S: StateVector>(t_s: f64, y: &S, h_s: f64, sum: Rk4Sum, mut f: impl Derivative<S>) -> S {
    let k1 = f.derivative(t_s, y);
    let k2 = f.derivative(t_s + 0.5 * h_s, &y.axpy(0.5 * h_s, &k1));
    let k3 = f.derivative(t_s + 0.5 * h_s, &y.axpy(0.5 * h_s, &k2));
    let k4 = f.derivative(t_s + h_s, &y.axpy(h_s, &k3));
    let h6 = h_s / 6.0;
    let k = [&k1, &k2, &k3, &k4];
    match sum {
        Rk4Sum::Paired => y.zip_map(k, |y, [a, b, c, d]| y + h6 * (a + 2.0 * (b + c) + d)),
        Rk4Sum::InOrder => y.zip_map(k, |y, [a, b, c, d]| y + h6 * (a + 2.0 * b + 2.0 * c + d)),
    }
}

/// [`rk4`] for a right-hand side that may fail: the error of the first failing stage, after
/// which `f` is not called again.
#[inline]
pub fn try_rk4<S: StateVector, E>(
    t_s: f64,
    y: &S,
    h_s: f64,
    sum: Rk4Sum,
    mut f: impl FnMut(f64, &S) -> Result<S, E>,
) -> Result<S, E> {
    let mut failed = None;
    let y1 = rk4(t_s, y, h_s, sum, |t: f64, s: &S| {
        if failed.is_none() {
            match f(t, s) {
                Ok(d) => return d,
                Err(e) => failed = Some(e),
            }
        }
        *s // a placeholder slope: the step is discarded
    });
    match failed {
        None => Ok(y1),
        Some(e) => Err(e),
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

    /// A damped oscillator with time forcing: (position, velocity).
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct Osc {
        x: f64,
        v: f64,
    }

    impl StateVector for Osc {
        fn zip_map<const K: usize>(&self, o: [&Self; K], f: impl Fn(f64, [f64; K]) -> f64) -> Self {
            Osc {
                x: f(self.x, o.map(|s| s.x)),
                v: f(self.v, o.map(|s| s.v)),
            }
        }
    }

    fn rhs(t: f64, s: &Osc) -> Osc {
        Osc {
            x: s.v,
            v: -39.0 * s.x - 0.7 * s.v + (3.0 * t).sin(),
        }
    }

    /// The RK4 step written out by hand, in both summation orders.
    fn rk4_by_hand(t: f64, s: &Osc, h: f64, paired: bool) -> Osc {
        let ax = |a: &Osc, c: f64, d: &Osc| Osc {
            x: a.x + c * d.x,
            v: a.v + c * d.v,
        };
        let k1 = rhs(t, s);
        let k2 = rhs(t + 0.5 * h, &ax(s, 0.5 * h, &k1));
        let k3 = rhs(t + 0.5 * h, &ax(s, 0.5 * h, &k2));
        let k4 = rhs(t + h, &ax(s, h, &k3));
        let h6 = h / 6.0;
        if paired {
            Osc {
                x: s.x + h6 * (k1.x + 2.0 * (k2.x + k3.x) + k4.x),
                v: s.v + h6 * (k1.v + 2.0 * (k2.v + k3.v) + k4.v),
            }
        } else {
            Osc {
                x: s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
                v: s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
            }
        }
    }

    #[test]
    fn generic_rk4_is_bit_identical_to_the_hand_written_step() {
        for (sum, paired) in [(Rk4Sum::Paired, true), (Rk4Sum::InOrder, false)] {
            let (mut a, mut b) = (Osc { x: 0.3, v: -1.1 }, Osc { x: 0.3, v: -1.1 });
            for n in 0..200 {
                let (t, h) = (n as f64 * 0.013, 0.013 - 1e-4 * (n % 3) as f64);
                a = rk4(t, &a, h, sum, rhs);
                b = rk4_by_hand(t, &b, h, paired);
                assert_eq!(
                    (a.x.to_bits(), a.v.to_bits()),
                    (b.x.to_bits(), b.v.to_bits()),
                    "{sum:?} step {n}"
                );
            }
        }
    }

    #[test]
    fn arrays_of_states_step_component_wise() {
        let y = [Osc { x: 1.0, v: 0.0 }, Osc { x: -0.5, v: 2.0 }];
        let joint = rk4(0.2, &y, 0.01, Rk4Sum::InOrder, |t, s: &[Osc; 2]| {
            [rhs(t, &s[0]), rhs(t, &s[1])]
        });
        for i in 0..2 {
            assert_eq!(joint[i], rk4(0.2, &y[i], 0.01, Rk4Sum::InOrder, rhs));
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        // y' = y: error after one step ~ h^5/120
        #[derive(Clone, Copy)]
        struct E(f64);
        impl StateVector for E {
            fn zip_map<const K: usize>(
                &self,
                o: [&Self; K],
                f: impl Fn(f64, [f64; K]) -> f64,
            ) -> Self {
                E(f(self.0, o.map(|s| s.0)))
            }
        }
        for h in [0.1, 0.05] {
            let e = rk4(0.0, &E(1.0), h, Rk4Sum::Paired, |_, s: &E| *s).0 - f64::exp(h);
            let expect = -h.powi(5) / 120.0;
            assert!(
                (e - expect).abs() < 0.1 * expect.abs(),
                "h {h}: {e} vs {expect}"
            );
        }
    }

    #[test]
    fn failing_stage_stops_the_step() {
        let mut calls = 0;
        let r: Result<Osc, &str> =
            try_rk4(0.0, &Osc { x: 0.0, v: 0.0 }, 0.1, Rk4Sum::Paired, |t, s| {
                calls += 1;
                if t > 0.0 {
                    Err("stage 2")
                } else {
                    Ok(rhs(t, s))
                }
            });
        assert_eq!((r, calls), (Err("stage 2"), 2));
    }
}
