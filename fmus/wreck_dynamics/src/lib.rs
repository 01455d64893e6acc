//! `wreck_dynamics`: heave and pitch of the lifted wreck, Zhang et al. 2023 (J. Mar. Sci. Eng.
//! 11, 998), Sect. 2.2.3 (Eqs. 7–14), in deviation form about the static equilibrium.
//!
//! * [`physics`] — parameters, state, derivatives, RK4 (pure functions, usable without FMI).
//! * [`fmu`] — the FMI variable table and `fmi2_export::Model` implementation.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod fmu;
pub mod physics;

pub use fmu::WreckDynamics;

#[cfg(test)]
fmi2_conformance::conformance_tests!(WreckDynamics);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(WreckDynamics);
