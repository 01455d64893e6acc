//! Per-instance step-time statistics and which `do_step` calls are timed for them.

use serde::{Deserialize, Serialize};

/// Per-instance step-time statistics (wall clock around `do_step`, on the steps that
/// [`StepTiming`] times).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepStats {
    /// `do_step` calls.
    pub steps: u64,
    /// Of those, the ones timed.
    #[serde(default)]
    pub timed: u64,
    /// Wall time of the timed calls [ns].
    pub total_ns: u64,
    /// Longest timed call [ns].
    pub max_ns: u64,
}

impl StepStats {
    /// Mean time of one `do_step` [ns] (over the timed calls; 0 if none was timed).
    pub fn mean_ns(&self) -> f64 {
        if self.timed > 0 {
            self.total_ns as f64 / self.timed as f64
        } else {
            0.0
        }
    }

    /// Estimated total time in `do_step` over all calls [ns]: the mean times the calls.
    pub fn estimated_total_ns(&self) -> f64 {
        self.mean_ns() * self.steps as f64
    }
}

/// Which `do_step` calls are timed (two clock reads each) for the per-instance statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StepTiming {
    /// None: the statistics give call counts only.
    Off,
    /// Every k-th call of each instance (k ≥ 1); the mean and total are estimated from them,
    /// the maximum is that of the timed calls.
    Sampled(u32),
    /// Every call.
    Every,
}

impl Default for StepTiming {
    /// One call in 16: the clock costs about 1/8 of a clock read per step, and the mean over
    /// a run of thousands of steps is as good as the exact one.
    fn default() -> Self {
        StepTiming::Sampled(16)
    }
}

impl std::str::FromStr for StepTiming {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "off" => Ok(StepTiming::Off),
            "every" => Ok(StepTiming::Every),
            _ => match s.parse::<u32>() {
                Ok(0) => Ok(StepTiming::Off),
                Ok(1) => Ok(StepTiming::Every),
                Ok(k) => Ok(StepTiming::Sampled(k)),
                Err(_) => Err(format!(
                    "step timing {s:?}: expected off, every, or a number k (time every k-th step)"
                )),
            },
        }
    }
}
