//! `sahc_cylinder`: one semi-active heave compensator (SAHC) per lifter, Zhang et al. 2023
//! (J. Mar. Sci. Eng. 11, 998), Sect. 2.2.1 (Eqs. 2–5, compensation reference) and Sect. 2.2.4
//! (Eqs. 15–19, gas spring, valve, piston), with a discrete PID position loop (Sect. 4).
//!
//! * [`physics`] — plant parameters, state, Eqs. 15–19, RK4 step, the Eq. 3 transform (pure).
//! * [`rhs`] — the right-hand side with held inputs, the RK4 sub-step (pure).
//! * [`controller`] — the sampled PID with anti-windup (pure).
//! * [`policy`] — when the PID samples, which modes integrate, the clamp after a step.
//! * [`fmu`] — the FMI variable table and `fmi2_export::Model` implementation.
//!
//! The physics is public so a monolithic reference can integrate nine cylinders, the slings and
//! the wreck under one integrator without going through FMI. See README.md for every parameter,
//! its source and the choices where the paper is silent.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod analysis;
pub mod controller;
pub mod fmu;
pub mod physics;
pub mod policy;
pub mod rhs;

pub use fmu::SahcCylinder;

#[cfg(test)]
fmi2_conformance::conformance_tests!(SahcCylinder);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(SahcCylinder);
