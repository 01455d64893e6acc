//! Why stepping failed ([`AlgorithmError`]), and a slave's request to end the simulation
//! ([`Termination`]).

use crate::slave::SlaveError;
use serde::{Deserialize, Serialize};

/// Why stepping failed.
#[derive(Debug, thiserror::Error)]
pub enum AlgorithmError {
    #[error("step {step} (t = {time} s): {source}")]
    Slave {
        step: u64,
        time: f64,
        #[source]
        source: SlaveError,
    },
    #[error("step {step} (t = {time} s): {instance} discarded the step (fmi2Discard); a fixed-step master cannot retry it")]
    Discard {
        step: u64,
        time: f64,
        instance: String,
    },
    #[error("step {step} (t = {time} s): strong coupling did not converge in {iterations} iterations: connection {connection} residual {residual:e} (tolerance {tolerance:e})")]
    NotConverged {
        step: u64,
        time: f64,
        iterations: u32,
        connection: String,
        residual: f64,
        tolerance: f64,
    },
    #[error("algebraic loop {}: enable strong coupling for it (--strong-coupling) or break it", .variables.join(" -> "))]
    AlgebraicLoop { variables: Vec<String> },
    #[error("{0}")]
    Config(String),
}

impl AlgorithmError {
    /// Instance the error is about, where there is one.
    pub fn instance(&self) -> Option<&str> {
        match self {
            AlgorithmError::Slave { source, .. } => Some(source.instance()),
            AlgorithmError::Discard { instance, .. } => Some(instance),
            _ => None,
        }
    }

    /// The error of a slave call in macro step `step` at time `time` (for `map_err`).
    pub(super) fn at(step: u64, time: f64) -> impl Fn(SlaveError) -> AlgorithmError {
        move |source| AlgorithmError::Slave { step, time, source }
    }
}

/// A slave's request to end the simulation (`fmi2Discard` with `fmi2Terminated` true). The
/// macro step in which it came is completed for every other slave and recorded; then the
/// run ends normally.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Termination {
    /// The instance that asked.
    pub instance: String,
    /// Base step count where the run ends: the end of the slave's own step (`n + d` for a
    /// slave of decimation `d` that stepped from `n`), where its last outputs are published;
    /// the other slaves step up to there.
    pub step: u64,
    /// `fmi2LastSuccessfulTime` of the slave [s] (the end of its step where it does not say).
    pub time: f64,
}
