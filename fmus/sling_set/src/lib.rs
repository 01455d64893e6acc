//! `sling_set`: the nine lifting slings of Zhang et al. 2023 (J. Mar. Sci. Eng. 11, 998),
//! Sect. 2.2.1–2.2.2 (Eqs. 2–6) and the sling moment of Eq. 10, as one algebraic FMU.
//!
//! * [`physics`] — [`physics::tensions`] and helpers (pure functions, usable without FMI).
//! * [`fmu`] — the FMI variable table and `fmi2_export::Model` implementation.
//!
//! Every output is direct feedthrough of the inputs (declared in `<ModelStructure>`); coupled by
//! zero-order hold this FMU needs ≈ 1 ms communication steps or strong coupling (README).
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod fmu;
pub mod physics;

pub use fmu::SlingSet;
pub use physics::{tensions, Loads, Params, Pose};

#[cfg(test)]
fmi2_conformance::conformance_tests!(SlingSet);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(SlingSet);
