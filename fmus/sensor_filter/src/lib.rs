//! Barge motion sensor (Zhang et al. 2023, Sect. 4.3): white Gaussian measurement noise on heave
//! and pitch, sampled at `sample_period`, then
//! * [`lowpass`]: the paper's Eq. 21 second-order low-pass, discretised exactly (ZOH equivalent);
//! * [`kalman`]: a Kalman filter on a three-mode wave-motion model (much less delay);
//! * [`noise`]: counter-based seeded noise; [`sensor`]: the sampled two-channel sensor;
//! * [`fmu`]: the FMI 2.0 CS variable table (`fmi2_export::Model`).
//!
//! See README.md for the equations, parameters, choices and the measured delays.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod fmu;
pub mod kalman;
pub mod lowpass;
pub mod noise;
pub mod sensor;

pub use fmu::SensorFilter;
pub use sensor::{Estimator, Sensor, SensorParams};

#[cfg(test)]
fmi2_conformance::conformance_tests!(SensorFilter);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(SensorFilter);
