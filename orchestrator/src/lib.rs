//! The Rust co-simulation master: loads FMI 2.0 CS FMUs, reads SSP / OSP system structures,
//! steps them with fixed communication steps (Jacobi, Gauss–Seidel, multi-rate, strong coupling),
//! records results, checkpoints and restarts, and runs sweeps.

pub mod system;
