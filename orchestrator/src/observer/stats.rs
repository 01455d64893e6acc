//! Run statistics: per-instance step time (wall clock around `do_step`, on the calls that
//! [`crate::algorithm::StepTiming`] times), log warnings and errors per instance, and the
//! real-time factor, written as JSON to `<output>.stats.json` (atomically).

use super::atomic::AtomicFile;
use super::ObserverError;
use crate::algorithm::StepStats;
use crate::slave::LogCounts;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Statistics of one instance.
#[derive(Debug, Clone, Serialize)]
pub struct InstanceStats {
    pub instance: String,
    pub steps: u64,
    /// Steps whose time was measured (`mean_us`, `max_us` and `total_s` come from them).
    pub timed_steps: u64,
    /// Time in `do_step` [s]: the mean of the timed steps times `steps`.
    pub total_s: f64,
    pub mean_us: f64,
    pub max_us: f64,
    /// Log messages by status and calls that returned fmi2Warning.
    pub log: LogCounts,
}

/// Statistics of a run.
#[derive(Debug, Clone, Serialize)]
pub struct RunStats {
    /// Simulated time covered [s].
    pub simulated_s: f64,
    /// Wall-clock time of the stepping loop [s].
    pub wall_s: f64,
    /// simulated / wall (> 1 is faster than real time).
    pub real_time_factor: f64,
    pub base_steps: u64,
    /// Wall time per base step not spent inside `do_step` (master overhead incl. get/set) [µs];
    /// 0 when the steps were not timed.
    pub master_overhead_per_step_us: f64,
    pub coupling_iterations: u64,
    pub algorithm: String,
    pub instances: Vec<InstanceStats>,
    /// Error that ended the run, if any.
    pub error: Option<String>,
    /// A slave that ended the run by asking to terminate (`fmi2Discard` with
    /// `fmi2Terminated`): instance, step and time. The run is then a success.
    pub terminated_by_model: Option<crate::algorithm::Termination>,
}

impl RunStats {
    // One argument per figure of a plain record, filled in one place (the end of a run).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        names: &[String],
        stats: &[StepStats],
        simulated_s: f64,
        wall_s: f64,
        base_steps: u64,
        coupling_iterations: u64,
        algorithm: String,
        error: Option<String>,
    ) -> RunStats {
        let instances: Vec<InstanceStats> = names
            .iter()
            .zip(stats)
            .map(|(n, s)| InstanceStats {
                instance: n.clone(),
                steps: s.steps,
                timed_steps: s.timed,
                total_s: s.estimated_total_ns() * 1e-9,
                mean_us: s.mean_ns() * 1e-3,
                max_us: s.max_ns as f64 * 1e-3,
                log: LogCounts::default(),
            })
            .collect();
        let in_steps: f64 = instances.iter().map(|i| i.total_s).sum();
        let all_timed = instances.iter().all(|i| i.steps == 0 || i.timed_steps > 0);
        RunStats {
            simulated_s,
            wall_s,
            real_time_factor: if wall_s > 0.0 {
                simulated_s / wall_s
            } else {
                f64::INFINITY
            },
            base_steps,
            master_overhead_per_step_us: if base_steps > 0 && all_timed {
                (wall_s - in_steps).max(0.0) * 1e6 / base_steps as f64
            } else {
                0.0
            },
            coupling_iterations,
            algorithm,
            instances,
            error,
            terminated_by_model: None,
        }
    }

    /// `"; terminated by the model: <instance> at t = <time> s"` for a run a slave ended,
    /// else empty (appended to the summary lines of `run` and `sweep`).
    pub fn termination_note(&self) -> String {
        match &self.terminated_by_model {
            Some(t) => format!(
                "; terminated by the model: {} at t = {} s",
                t.instance, t.time
            ),
            None => String::new(),
        }
    }

    /// Set the log counts of each instance (in the order of `instances`).
    pub fn set_log_counts(&mut self, counts: &[LogCounts]) {
        for (i, c) in self.instances.iter_mut().zip(counts) {
            i.log = *c;
        }
    }

    /// One line per instance that logged warnings or errors, or returned fmi2Warning; empty
    /// when none did.
    pub fn log_summary(&self) -> Vec<String> {
        self.instances
            .iter()
            .filter(|i| {
                i.log.warnings + i.log.discards + i.log.errors + i.log.warning_returns > 0
            })
            .map(|i| {
                format!(
                    "{}: {} warning message(s), {} discard, {} error message(s), {} call(s) returned fmi2Warning",
                    i.instance, i.log.warnings, i.log.discards, i.log.errors, i.log.warning_returns
                )
            })
            .collect()
    }

    /// `<output>.stats.json` beside the result file.
    pub fn path_for(output: &Path) -> PathBuf {
        let mut s = output.as_os_str().to_owned();
        s.push(".stats.json");
        PathBuf::from(s)
    }

    /// Write atomically as pretty JSON.
    pub fn write(&self, dest: &Path) -> Result<(), ObserverError> {
        let j = serde_json::to_vec_pretty(self).map_err(|e| ObserverError::Io {
            file: dest.display().to_string(),
            message: e.to_string(),
        })?;
        AtomicFile::write_all(dest, &j)
    }
}
