//! `predictor_kalman`: barge heave and pitch predicted by a Kalman filter on a state-space model
//! of the motion spectrum, with the declared input chain (measurement noise, Eq. 21 low-pass)
//! in the model. One Kalman update per sample (steady-state gain); the prediction is the
//! posterior state propagated by `horizon` in closed form, C e^{A·horizon} ŝ. Equations,
//! parameters and accuracy in README.md; the model in [`model`].
#![deny(unsafe_code)]

pub mod model;

use fmi2_export::{InstantiateContext, ModelError};
use model::{discretise, fit_resonators, Filter, Resonators};
use predictor_common::shaping::Notch;
use predictor_common::{Config, InputChain, ParamSpec, Predictor, PredictorFmu};
use predictor_wiener::{estimate::estimate_spectrum, ResponseSpectrum};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use serde::{Deserialize, Serialize};

/// Default number of resonators.
pub const DEFAULT_RESONATORS: f64 = 32.0;
/// Default half-power bandwidth of a resonator, in units of its band's width.
pub const DEFAULT_BANDWIDTH: f64 = 1.2;
/// Default settling time before `ready` [s] (the filter starts from a zero state).
pub const DEFAULT_SETTLE_S: f64 = 30.0;
/// Samples the filter re-runs over after a refit of the estimated spectrum.
pub const RERUN_S: f64 = 300.0;

/// Where the model's spectrum comes from (parameter `spectrum`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum SpectrumSource {
    /// JONSWAP(`hs`, `tp`, `gamma`) × the barge RAOs.
    #[default]
    Preset,
    /// Estimated from the input (Welch, `predictor_wiener::estimate`), refitted periodically.
    Estimated,
}

/// The FMU's predictor.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Kalman {
    /// The filter, once a model exists.
    pub filter: Option<Filter>,
    /// The fitted resonators.
    pub resonators: Option<Resonators>,
    source: SpectrumSource,
    chain: InputChain,
    dt_s: f64,
    horizon_s: f64,
    m: usize,
    bandwidth: f64,
    stages: usize,
    settle: usize,
    est_len: usize,
    refit_every: usize,
    since_fit: usize,
    last: [f64; 2],
    /// Loop-aware shaping of the output (`notch_omega` > 0).
    notch: Option<Notch>,
}

impl Kalman {
    fn build(&mut self, rs: &ResponseSpectrum) -> Result<(), ModelError> {
        let res = fit_resonators(rs, self.m, self.bandwidth, self.stages).ok_or_else(|| {
            ModelError::Error("predictor_kalman: the motion spectrum has no energy to fit".into())
        })?;
        let d = discretise(&res, &self.chain, self.dt_s);
        let f = Filter::new(&d, self.horizon_s).ok_or_else(|| {
            ModelError::Error(format!(
                "predictor_kalman: Riccati equation did not converge ({} input, {} resonators)",
                self.chain.tag(),
                self.m
            ))
        })?;
        self.filter = Some(f);
        self.resonators = Some(res);
        self.since_fit = 0;
        Ok(())
    }
}

impl Predictor for Kalman {
    const MODEL_IDENTIFIER: &'static str = "predictor_kalman";
    const DESCRIPTION: &'static str =
        "Barge heave/pitch predictor: Kalman filter on a resonator-sum model of the motion spectrum with the declared input chain (noise, Eq. 21), prediction in closed form";

    fn extra_parameters() -> Vec<ParamSpec> {
        let mut v = predictor_common::assumed_sea_parameters().to_vec();
        v.extend([
            ParamSpec {
                name: "spectrum",
                unit: "",
                start: 0.0,
                min: 0.0,
                max: 1.0,
                description: "0: JONSWAP(hs, tp, gamma) x RAOs; 1: estimated from the input (Welch over estimate_length, refitted every refit_period; not ready before)",
            },
            ParamSpec {
                name: "estimate_length",
                unit: "s",
                start: 900.0,
                min: 60.0,
                max: 3600.0,
                description: "Input length the estimated spectrum uses (spectrum = 1)",
            },
            ParamSpec {
                name: "refit_period",
                unit: "s",
                start: 120.0,
                min: 1.0,
                max: 3600.0,
                description: "Interval between refits of the estimated spectrum (spectrum = 1)",
            },
            ParamSpec {
                name: "resonators",
                unit: "",
                start: DEFAULT_RESONATORS,
                min: 1.0,
                max: 64.0,
                description: "Number of frequency bands of the motion model, each one resonator or two-stage model (integer)",
            },
            ParamSpec {
                name: "bandwidth",
                unit: "",
                start: DEFAULT_BANDWIDTH,
                min: 0.05,
                max: 10.0,
                description: "Half-power bandwidth of each resonator, in units of its frequency band's width",
            },
            ParamSpec {
                name: "settle",
                unit: "s",
                start: DEFAULT_SETTLE_S,
                min: 0.1,
                max: 600.0,
                description: "Input held before ready (the filter starts from a zero state; spectrum = 1 waits for estimate_length)",
            },
            ParamSpec {
                name: "stages",
                unit: "",
                start: 2.0,
                min: 1.0,
                max: 2.0,
                description: "Second-order stages per band: 1 = one damped resonator, 2 = a resonator driven by a second one (spectrum falls off twice as fast)",
            },
        ]);
        v.extend(predictor_common::shaping::notch_parameters());
        v
    }

    fn load(_ctx: &InstantiateContext) -> Result<Self, ModelError> {
        Ok(Kalman::default())
    }

    fn configure(&mut self, cfg: &Config) -> Result<(), ModelError> {
        let e: [f64; 12] = cfg.extra.as_slice().try_into().map_err(|_| {
            ModelError::Error(format!(
                "predictor_kalman: expected 12 predictor parameters (extra_parameters), found {}",
                cfg.extra.len()
            ))
        })?;
        let (hs_m, tp_s, gamma) = (e[0], e[1], e[2]);
        self.source = match e[3] {
            x if x == 0.0 => SpectrumSource::Preset,
            x if x == 1.0 => SpectrumSource::Estimated,
            x => {
                return Err(ModelError::Error(format!(
                "spectrum: expected 0 (JONSWAP preset) or 1 (estimated from the input), found {x}"
            )))
            }
        };
        if e[6].fract() != 0.0 {
            return Err(ModelError::Error(format!(
                "resonators: expected an integer 1..=64, found {}",
                e[6]
            )));
        }
        self.chain = cfg.chain;
        self.dt_s = cfg.sample_period_s;
        self.horizon_s = cfg.horizon_s;
        self.est_len = ((e[4] / cfg.sample_period_s).round() as usize).max(256);
        self.refit_every = ((e[5] / cfg.sample_period_s).round() as usize).max(1);
        self.m = e[6] as usize;
        self.bandwidth = e[7];
        self.stages = match e[9] {
            x if x == 1.0 || x == 2.0 => x as usize,
            x => {
                return Err(ModelError::Error(format!(
                    "stages: expected 1 (resonators) or 2 (two-stage band models), found {x}"
                )))
            }
        };
        self.settle = ((e[8] / cfg.sample_period_s).round() as usize).max(1);
        self.filter = None;
        self.resonators = None;
        self.since_fit = 0;
        self.notch = Notch::new(e[10], e[11], cfg.sample_period_s);
        match self.source {
            SpectrumSource::Preset => self.build(&ResponseSpectrum::new(
                &SeaState { hs_m, tp_s, gamma },
                &RaoTable::embedded_default(),
            )),
            SpectrumSource::Estimated => Ok(()),
        }
    }

    fn history_len(&self) -> usize {
        match self.source {
            SpectrumSource::Preset => self.settle,
            SpectrumSource::Estimated => self.est_len.max(self.settle),
        }
    }

    fn on_sample(&mut self, sample: [f64; 2]) {
        self.since_fit = self.since_fit.saturating_add(1);
        if let Some(f) = self.filter.as_mut() {
            self.last = f.update(sample);
        }
    }

    fn predict(&mut self, window: &[[f64; 2]], _horizon_s: f64) -> Result<[f64; 2], ModelError> {
        if self.source == SpectrumSource::Estimated
            && (self.filter.is_none() || self.since_fit >= self.refit_every)
        {
            let rs = estimate_spectrum(window, self.dt_s, &self.chain).ok_or_else(|| {
                ModelError::Error(format!(
                    "predictor_kalman: spectrum estimate needs at least 256 samples, has {}",
                    window.len()
                ))
            })?;
            self.build(&rs)?;
            // The new model's state: re-run the filter over the recent input.
            let rerun = ((RERUN_S / self.dt_s).round() as usize).min(window.len());
            if let Some(f) = self.filter.as_mut() {
                for s in &window[window.len() - rerun..] {
                    self.last = f.update(*s);
                }
            }
        }
        if self.filter.is_none() {
            return Err(ModelError::Error("predictor_kalman: not configured".into()));
        }
        Ok(match self.notch.as_mut() {
            Some(n) => n.apply(self.last),
            None => self.last,
        })
    }
}

/// The FMU model type.
pub type KalmanFmu = PredictorFmu<Kalman>;

#[cfg(test)]
fmi2_conformance::conformance_tests!(KalmanFmu);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn satisfies_the_predictor_contract() {
        predictor_common::testing::check_contract::<Kalman>(None, &[]);
    }
}

#[cfg(feature = "export")]
fmi2_export::export_fmu!(KalmanFmu);
