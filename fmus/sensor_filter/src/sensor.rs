//! The sampled sensor: noise, Eq. 21 low-pass and Kalman observer for the two channels (heave,
//! pitch), on the sample grid t_k = t0 + k·T whatever the communication step. Plain Rust, used by
//! the FMU ([`crate::fmu`]) and usable without FMI.
//!
//! Timing (what the FMI step sees): a step from t to t + h processes every sample instant t_k
//! with t ≤ t_k < t + h, measuring the input held over the step (the value given for time t;
//! with h ≤ T and T a multiple of h every sample instant is a step start, so the measurement is
//! the exact input at t_k). The outputs at t + h then come from the last sample t_k ≤ t + h:
//! the noisy value is held (sample-and-hold), the low-pass output is the exact continuous Eq. 21
//! response to the held measurement at τ = t + h − t_k, the Kalman output is the model prediction
//! τ ahead. Consequently the noisy and filtered outputs at a communication point never depend on
//! the input given at that same point (no direct feedthrough); a measurement taken at t_k shows
//! at t_k + h, which for h = 5 ms is negligible next to the filter delays. Before the first
//! sample is processed (at the first step) these outputs are 0.

// Indexing here is in bounds by construction: fixed two-channel arrays ([f64; 2]) and the estimator's fixed-size state indexed by constant channel numbers.
#![allow(clippy::indexing_slicing)]

use crate::kalman::{Kalman, WaveModel};
use crate::lowpass::LowPass;
use crate::noise::gaussian_pair;
use serde::{Deserialize, Serialize};

/// Which estimator `*_filtered` shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Estimator {
    /// Eq. 21 low-pass (the paper's filter).
    LowPass,
    /// Kalman filter on the wave-motion model.
    Kalman,
}

/// Sensor parameters; index 0 = heave [m], 1 = pitch [rad].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorParams {
    /// σ of the white measurement noise per sample (0 = off).
    pub noise_std: [f64; 2],
    /// Expected motion std (Kalman process-noise tuning).
    pub signal_std: [f64; 2],
    pub seed: u64,
    /// Sample period T [s].
    pub sample_period_s: f64,
    /// Eq. 21 cut-off ωn [rad/s].
    pub omega_n: f64,
    /// Kalman model peak frequency [rad/s].
    pub wave_omega: f64,
    pub estimator: Estimator,
}

impl SensorParams {
    /// Defaults: noise 0.2 × the Hs 3 / Tp 12 motion std (README), T = 0.1 s, ωn = 0.8 rad/s,
    /// ω_w = 2π/12 rad/s, low-pass selected.
    pub fn defaults() -> Self {
        SensorParams {
            noise_std: [0.063, 2.39e-3],
            signal_std: [0.314, 0.01194],
            seed: 1,
            sample_period_s: 0.1,
            omega_n: 0.8,
            wave_omega: 2.0 * std::f64::consts::PI / 12.0,
            estimator: Estimator::LowPass,
        }
    }
}

/// Estimator states of one channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Last measured (noisy) sample.
    pub held: f64,
    pub lowpass: LowPass,
    pub kalman: Kalman,
}

/// Outputs of one channel at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChannelOut {
    pub noisy: f64,
    pub lowpass: f64,
    pub kalman: f64,
    pub filtered: f64,
}

/// The two-channel sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    pub params: SensorParams,
    models: [WaveModel; 2],
    t0: f64,
    /// Index of the next sample to take.
    next_k: u64,
    channels: Option<[Channel; 2]>,
}

impl Sensor {
    /// A sensor whose sample grid starts at `t0` (parameters assumed checked).
    pub fn new(params: SensorParams, t0: f64) -> Self {
        let m = |i: usize| {
            WaveModel::new(
                params.wave_omega,
                params.signal_std[i],
                params.noise_std[i],
                params.sample_period_s,
            )
        };
        Sensor {
            models: [m(0), m(1)],
            params,
            t0,
            next_k: 0,
            channels: None,
        }
    }

    /// Time of sample k.
    pub fn sample_time(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.params.sample_period_s
    }

    /// Number of samples taken so far.
    pub fn samples_taken(&self) -> u64 {
        self.next_k
    }

    /// Take one sample of `u` = [heave, pitch] at the next sample instant.
    pub fn take_sample(&mut self, u: [f64; 2]) {
        let k = self.next_k;
        let (z0, z1) = gaussian_pair(self.params.seed, k);
        let y = [
            u[0] + self.params.noise_std[0] * z0,
            u[1] + self.params.noise_std[1] * z1,
        ];
        let ts = self.params.sample_period_s;
        let wn = self.params.omega_n;
        match &mut self.channels {
            None => {
                let ch = |i: usize| {
                    let mut kf = Kalman::new(&self.models[i]);
                    kf.sample(&self.models[i], y[i]);
                    Channel {
                        held: y[i],
                        lowpass: LowPass::steady(y[i]),
                        kalman: kf,
                    }
                };
                self.channels = Some([ch(0), ch(1)]);
            }
            Some(chs) => {
                for (i, c) in chs.iter_mut().enumerate() {
                    // the previous measurement was held over [t_{k-1}, t_k)
                    c.lowpass = c.lowpass.advanced(wn, c.held, ts);
                    c.held = y[i];
                    c.kalman.sample(&self.models[i], y[i]);
                }
            }
        }
        self.next_k = k + 1;
    }

    /// Take every sample t_k < `t_end` (less a rounding margin of 1e-7·T) with the held input
    /// `u`. Returns the number taken; `None` (nothing done) if that would exceed `max_samples`.
    pub fn advance_to(&mut self, t_end: f64, u: [f64; 2], max_samples: u64) -> Option<u64> {
        let ts = self.params.sample_period_s;
        let limit = t_end - 1e-7 * ts;
        let last = ((limit - self.t0) / ts).floor();
        let todo = if last.is_finite() && last + 1.0 > self.next_k as f64 {
            (last + 1.0) as u64 - self.next_k
        } else {
            0
        };
        if todo > max_samples {
            return None;
        }
        for _ in 0..todo {
            self.take_sample(u);
        }
        Some(todo)
    }

    /// Outputs at time `t` (≥ the last sample instant).
    pub fn outputs(&self, t: f64) -> [ChannelOut; 2] {
        let Some(chs) = &self.channels else {
            return [ChannelOut::default(); 2];
        };
        let t_last = self.sample_time(self.next_k.saturating_sub(1));
        let tau = (t - t_last).max(0.0);
        let wn = self.params.omega_n;
        let f = |i: usize| {
            let c = &chs[i];
            let lowpass = c.lowpass.advanced(wn, c.held, tau).output();
            let kalman = c.kalman.predicted(&self.models[i], tau);
            let filtered = match self.params.estimator {
                Estimator::LowPass => lowpass,
                Estimator::Kalman => kalman,
            };
            ChannelOut {
                noisy: c.held,
                lowpass,
                kalman,
                filtered,
            }
        };
        [f(0), f(1)]
    }
}
