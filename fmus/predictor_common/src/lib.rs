//! The predictor contract shared by every `predictor_*` FMU (documented in `fmus/PREDICTORS.md`).
//!
//! Every predictor FMU has the same variable table head, so that swapping predictors is a change
//! of the system file alone:
//!
//! | vr (Real) | name | causality | unit | meaning |
//! |---|---|---|---|---|
//! | 0 | `heave` | input | m | barge heave (measured) |
//! | 1 | `pitch` | input | rad | barge pitch (measured) |
//! | 2 | `horizon` | parameter (fixed) | s | prediction horizon, 0..5 s |
//! | 3 | `sample_period` | parameter (fixed) | s | the inputs are sampled every `sample_period` |
//! | 4 | `heave_pred` | output (discrete) | m | predicted heave at t_s + horizon |
//! | 5 | `pitch_pred` | output (discrete) | rad | predicted pitch at t_s + horizon |
//! | 6 | `noise_heave` | parameter (fixed) | m | std of the measurement noise on `heave` |
//! | 7 | `noise_pitch` | parameter (fixed) | rad | std of the measurement noise on `pitch` |
//! | 8 | `omega_n` | parameter (fixed) | rad/s | natural frequency of the Eq. 21 low-pass |
//! | 9.. | predictor-specific parameters | parameter (fixed) | | |
//!
//! Integer vr 0: `input_filter` (parameter): 1 when the inputs passed the Eq. 21 low-pass.
//! Integer vr 1: `target` (parameter): 1 to predict the filtered motion without noise, 0 (the
//! default) the true motion.
//! Boolean vr 0: `ready` (output, discrete): false until the predictor holds enough history.
//! Every variable is declared once ([`variables`]).
//!
//! Sampling and feedthrough: sample instants are `t0 + n * sample_period` (integer n, never
//! accumulated). A `do_step(t, h)` takes every sample instant in `[t, t + h)` from the inputs set
//! before the step (at communication point t). The outputs after the step are the prediction
//! made from the last sample t_s for `t_s + horizon`; before `ready` they are the last sample
//! itself (pass-through), and before any sample (Initialization mode, t0) they are 0. Outputs at
//! t + h therefore never depend on inputs set for the next step: every output declares
//! `depends_on(&[])` (no direct feedthrough), and the master may step the predictor before its
//! input producers.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod contract;
pub mod history;
pub mod lstm_cell;
pub mod lstm_core;
pub mod restore;
pub mod shaping;
pub mod testing;
pub mod variables;
pub mod weights;
pub mod weights_writer;

pub use contract::*;
pub use history::History;
pub use variables::{assumed_sea_parameters, describe, numbered, parameter, read_config};

/// Linear interpolation of a predicted trajectory: `traj[k]` is the prediction at (k+1)·`dt_s`,
/// `current` the value at 0; `horizon_s` beyond the trajectory gives its last point. No
/// indexing that can panic (called on the FMU step path of the trajectory predictors).
pub fn interpolate_trajectory(current: f64, traj: &[f64], horizon_s: f64, dt_s: f64) -> f64 {
    if horizon_s <= 0.0 || traj.is_empty() {
        return current;
    }
    let x = (horizon_s / dt_s).min(traj.len() as f64);
    let k = (x.ceil().max(1.0) as usize).min(traj.len()); // 1-based index of the upper point
    let hi = traj.get(k - 1).copied().unwrap_or(current);
    let lo = if k >= 2 {
        traj.get(k - 2).copied().unwrap_or(current)
    } else {
        current
    };
    let s = x - (k - 1) as f64;
    lo + s * (hi - lo)
}
