//! The Rust co-simulation master: loads FMI 2.0 CS FMUs, reads SSP / OSP system structures,
//! steps them with fixed communication steps (Jacobi, Gauss–Seidel, multi-rate, strong coupling),
//! records results, checkpoints and restarts, and runs sweeps.
//!
//! Roles (after libcosim): [`slave`] (FMI-agnostic instance; [`fmu`] is the FMI 2.0 one,
//! [`slave::mock`] the closure-built test one), [`algorithm`] (connections and stepping),
//! [`execution`] (owns time, initialization, checkpoints), [`observer`] (CSV recorder, stats),
//! manipulation by start values / `--set` overrides ([`execution::Execution::initialize`]).
//! [`run`] ties a system file to a recorded run; [`sweep`] runs many; [`gather`] records and
//! gathers a sweep run case by case, [`slurm`] submits one as a Slurm job array.

pub mod algorithm;
pub mod archive;
pub mod checkpoint;
pub mod execution;
pub mod fmu;
pub mod gather;
pub mod input;
pub mod observer;
pub mod outputs;
pub mod run;
pub mod scratch;
pub mod slave;
pub mod slurm;
pub mod sweep;
pub mod system;
