//! The `barge_motion` FMU: salvage barge heave and pitch in head seas, synthesised from a
//! JONSWAP sea and the barge's RAOs ([`seakeeping`]) or replayed from a CSV.
//!
//! * [`fmu`]: the variable table and stepping;
//! * [`replay`]: a recorded series, interpolated C1 ([`interp`]);
//! * [`restore`]: checks on a restored FMU state.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod fmu;
pub mod interp;
pub mod replay;
pub mod restore;

pub use fmu::BargeMotion;

#[cfg(test)]
fmi2_conformance::conformance_tests!(BargeMotion);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(BargeMotion);
