//! FMI 2.0 Co-Simulation export layer: the only `unsafe` / `extern "C"` code on the FMU side.
//!
//! A model crate implements [`Model`] (plain Rust, `#![forbid(unsafe_code)]`) and invokes
//! [`export_fmu!`] behind its `export` cargo feature; this crate supplies every FMI 2.0 function,
//! the state machine, argument checks, logging and the panic guard.
//!
//! Values live in a [`Values`] store indexed by value reference (dense per type, 0..n), so the
//! variable table in [`Model::description`] is the single source of truth for value references,
//! start values, units and the generated `modelDescription.xml`.

pub mod model;
pub use model::*;
