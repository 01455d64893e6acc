//! Monolithic reference of the salvage plant: the same physics crates as the FMUs
//! (`sahc_cylinder`, `sling_set`, `wreck_dynamics`, `barge_motion`, linked as rlibs) under
//! **one** fixed-step RK4 integrator over the joint state — 9 × (x_c, ẋ_c, P1, P2) + wreck
//! (z, θ, ż, θ̇) — with the algebraic sling tensions evaluated at every RK4 stage from the
//! stage state and the barge motion at the stage time. No co-simulation splitting, so the
//! difference between a co-simulation and this run is the coupling error
//! (`examples/coupling_error.rs`, README.md).
//!
//! * [`identify`] — each component's model, by the `modelIdentifier` of its FMU.
//! * [`configure`] — a component's parameters applied to its crate's variable table.
//! * [`plant`] — the joint state, its right-hand side and the integration loop.
//! * [`series`] — the recorded reference series and their statistics.
//!
//! Shared with the FMUs rather than re-implemented: the grid and the RK4 step
//! (`fmi2_export::stepping`), the SAHC's sub-step policy (`sahc_cylinder::policy`: PID sampling
//! on the grid with the valve held in between, no motion in Locked mode, the cavitation clamp
//! P ≥ p_min after each step in active mode) and every right-hand side. The reference
//! `x_c,ref = −Δz_lifter` is taken from the barge's *oracle* motion at `t + lead` (the wiring
//! of `examples/salvage/oracle.ssd`; sensor/predictor instances are not modelled here).

pub mod configure;
pub mod identify;
pub mod plant;
pub mod series;

pub use identify::model_identifiers;
pub use plant::{Plant, N};
pub use series::{std_from, Series};

/// Why the reference could not be built or run.
#[derive(Debug, thiserror::Error)]
pub enum MonolithicError {
    #[error("monolithic reference: {0}")]
    Setup(String),
}

pub(crate) fn setup_err(m: impl std::fmt::Display) -> MonolithicError {
    MonolithicError::Setup(m.to_string())
}
