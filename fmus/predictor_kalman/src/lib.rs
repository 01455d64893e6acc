//! `predictor_kalman`: barge heave and pitch predicted by a Kalman filter on a state-space model
//! of the motion spectrum, with the declared input chain (measurement noise, Eq. 21 low-pass)
//! in the model. One Kalman update per sample (steady-state gain); the prediction is the
//! posterior state propagated by `horizon` in closed form, C e^{A·horizon} ŝ (with `target` = 1,
//! the output of a noise-free copy of the Eq. 21 filter states, [`model::discretise`]). Equations,
//! parameters and accuracy in README.md; the model in [`model`].
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod model;
pub mod sea_fit;

use fmi2_export::table::Var;
use fmi2_export::{InstantiateContext, ModelError};
use model::{discretise, fit_resonators, Filter, Resonators};
use predictor_common::shaping::{notch_parameters, Notch};
use predictor_common::{
    assumed_sea_parameters, numbered, parameter, Config, InputChain, Predictor, PredictorFmu,
};
use predictor_wiener::{
    estimate::estimate_spectrum_segments, spectrum_parameters, ResponseSpectrum,
};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use serde::{Deserialize, Serialize};

/// Default number of resonators.
pub const DEFAULT_RESONATORS: f64 = 32.0;
/// Default half-power bandwidth of a resonator, in units of its band's width.
pub const DEFAULT_BANDWIDTH: f64 = 1.2;
/// Default settling time before `ready` [s] (the filter starts from a zero state).
pub const DEFAULT_SETTLE_S: f64 = 30.0;
/// Welch segment of the estimated spectrum (`spectrum` = 1) [samples], 50 % overlap: twice
/// `predictor_wiener`'s, as the narrow band models want the finer resolution (chosen on the
/// validation sea Hs 2.5 m / Tp 11 s, README.md).
pub const WELCH_SEGMENT: usize = 4096;
/// Samples the filter re-runs over after a refit of the estimated spectrum.
pub const RERUN_S: f64 = 300.0;

/// Where the model's spectrum comes from (parameter `spectrum`): 0 and 1 as in
/// `predictor_wiener`, and 2, the JONSWAP sea fitted to the input through the RAOs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SpectrumSource {
    /// JONSWAP(`hs`, `tp`, `gamma`) × the barge RAOs, fixed at initialization.
    #[default]
    Preset,
    /// Welch's estimate of the input ([`estimate_spectrum_segments`], [`WELCH_SEGMENT`]) over the
    /// last `estimate_length`, refitted every `refit_period`.
    Estimated,
    /// The JONSWAP sea whose response through the RAOs and the chain best explains the input's
    /// periodogram over the last `estimate_length` ([`sea_fit::fit_sea`]), refitted every
    /// `refit_period`.
    FittedSea,
}

impl SpectrumSource {
    /// The source the parameter `spectrum` selects.
    pub fn from_parameter(spectrum: f64) -> Result<Self, ModelError> {
        match spectrum {
            0.0 => Ok(SpectrumSource::Preset),
            1.0 => Ok(SpectrumSource::Estimated),
            2.0 => Ok(SpectrumSource::FittedSea),
            x => Err(ModelError::Error(format!(
                "spectrum: expected 0 (JONSWAP preset), 1 (estimated from the input) or 2 (JONSWAP sea fitted to the input), found {x}"
            ))),
        }
    }
}

/// The parameters `spectrum`, `estimate_length`, `refit_period` of `predictor_wiener`, with
/// `spectrum` = 2 (the fitted sea) added.
fn source_parameters() -> [Var<Parameters>; 3] {
    let [_, length, refit] = spectrum_parameters::<Parameters>(
        |p| &mut p.spectrum,
        |p| &mut p.estimate_length_s,
        |p| &mut p.refit_period_s,
    );
    [
        parameter::<Parameters>("spectrum")
            .start(0.0)
            .range(0.0, 2.0)
            .bind_f64(|p| &mut p.spectrum)
            .describe("0: JONSWAP(hs, tp, gamma) x RAOs; 1: estimated from the input (Welch over estimate_length, refitted every refit_period; not ready before); 2: the JONSWAP sea fitted to the input's periodogram through the RAOs (over estimate_length, refitted every refit_period)"),
        length,
        refit,
    ]
}

/// Values of the Kalman predictor's own parameters ([`Kalman::extra_parameters`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Parameters {
    /// Assumed JONSWAP sea: `hs` [m], `tp` [s], `gamma`.
    pub hs_m: f64,
    pub tp_s: f64,
    pub gamma: f64,
    /// `spectrum`: 0 preset, 1 estimated, 2 fitted sea ([`SpectrumSource::from_parameter`]).
    pub spectrum: f64,
    /// `estimate_length` [s].
    pub estimate_length_s: f64,
    /// `refit_period` [s].
    pub refit_period_s: f64,
    /// `resonators`: number of frequency bands (an integer).
    pub resonators: f64,
    /// `bandwidth`, in units of a band's width.
    pub bandwidth: f64,
    /// `settle` [s].
    pub settle_s: f64,
    /// `stages` per band: 1 or 2.
    pub stages: f64,
    /// `notch_omega` [rad/s] (0 = off) and `notch_q`.
    pub notch_omega: f64,
    pub notch_q: f64,
}

/// The parameters of the motion model itself (`resonators`, `bandwidth`, `settle`, `stages`).
fn model_parameters() -> [Var<Parameters>; 4] {
    let parameter = parameter::<Parameters>;
    [
        parameter("resonators")
            .start(DEFAULT_RESONATORS)
            .range(1.0, 64.0)
            .bind_f64(|p| &mut p.resonators)
            .describe("Number of frequency bands of the motion model, each one resonator or two-stage model (integer)"),
        parameter("bandwidth")
            .start(DEFAULT_BANDWIDTH)
            .range(0.05, 10.0)
            .bind_f64(|p| &mut p.bandwidth)
            .describe("Half-power bandwidth of each resonator, in units of its frequency band's width"),
        parameter("settle")
            .unit("s")
            .start(DEFAULT_SETTLE_S)
            .range(0.1, 600.0)
            .bind_f64(|p| &mut p.settle_s)
            .describe("Input held before ready (the filter starts from a zero state; spectrum = 1 waits for estimate_length)"),
        parameter("stages")
            .start(2.0)
            .range(1.0, 2.0)
            .bind_f64(|p| &mut p.stages)
            .describe("Second-order stages per band: 1 = one damped resonator, 2 = a resonator driven by a second one (spectrum falls off twice as fast)"),
    ]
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
        let d = discretise(&res, &self.chain, self.dt_s, self.horizon_s);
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

    type Extra = Parameters;

    fn extra_parameters() -> Vec<Var<Parameters>> {
        numbered(
            assumed_sea_parameters::<Parameters>(
                |p| &mut p.hs_m,
                |p| &mut p.tp_s,
                |p| &mut p.gamma,
            )
            .into_iter()
            .chain(source_parameters())
            .chain(model_parameters())
            .chain(notch_parameters::<Parameters>(
                |p| &mut p.notch_omega,
                |p| &mut p.notch_q,
            )),
        )
    }

    fn load(_ctx: &InstantiateContext) -> Result<Self, ModelError> {
        Ok(Kalman::default())
    }

    fn configure(&mut self, cfg: &Config<Parameters>) -> Result<(), ModelError> {
        let p = &cfg.extra;
        self.source = SpectrumSource::from_parameter(p.spectrum)?;
        if p.resonators.fract() != 0.0 {
            return Err(ModelError::Error(format!(
                "resonators: expected an integer 1..=64, found {}",
                p.resonators
            )));
        }
        if p.stages.fract() != 0.0 {
            return Err(ModelError::Error(format!(
                "stages: expected 1 (resonators) or 2 (two-stage band models), found {}",
                p.stages
            )));
        }
        self.chain = cfg.chain;
        self.dt_s = cfg.sample_period_s;
        self.horizon_s = cfg.horizon_s;
        self.est_len = ((p.estimate_length_s / cfg.sample_period_s).round() as usize).max(256);
        self.refit_every = ((p.refit_period_s / cfg.sample_period_s).round() as usize).max(1);
        self.m = p.resonators as usize;
        self.bandwidth = p.bandwidth;
        self.stages = p.stages as usize;
        self.settle = ((p.settle_s / cfg.sample_period_s).round() as usize).max(1);
        self.filter = None;
        self.resonators = None;
        self.since_fit = 0;
        self.notch = Notch::new(p.notch_omega, p.notch_q, cfg.sample_period_s);
        match self.source {
            SpectrumSource::Preset => self.build(&ResponseSpectrum::new(
                &SeaState {
                    hs_m: p.hs_m,
                    tp_s: p.tp_s,
                    gamma: p.gamma,
                },
                &RaoTable::embedded_default(),
            )),
            SpectrumSource::Estimated | SpectrumSource::FittedSea => Ok(()),
        }
    }

    fn history_len(&self) -> usize {
        match self.source {
            SpectrumSource::Preset => self.settle,
            SpectrumSource::Estimated | SpectrumSource::FittedSea => self.est_len.max(self.settle),
        }
    }

    fn on_sample(&mut self, sample: [f64; 2]) {
        self.since_fit = self.since_fit.saturating_add(1);
        if let Some(f) = self.filter.as_mut() {
            self.last = f.update(sample);
        }
    }

    fn predict(&mut self, window: &[[f64; 2]], _horizon_s: f64) -> Result<[f64; 2], ModelError> {
        if self.source != SpectrumSource::Preset
            && (self.filter.is_none() || self.since_fit >= self.refit_every)
        {
            let short = || {
                ModelError::Error(format!(
                    "predictor_kalman: spectrum estimate needs at least 256 samples of motion, has {}",
                    window.len()
                ))
            };
            let rs = if self.source == SpectrumSource::FittedSea {
                let rao = RaoTable::embedded_default();
                let sea =
                    sea_fit::fit_sea(window, self.dt_s, &self.chain, &rao).ok_or_else(short)?;
                ResponseSpectrum::new(&sea, &rao)
            } else {
                estimate_spectrum_segments(window, self.dt_s, &self.chain, WELCH_SEGMENT, 2)
                    .ok_or_else(short)?
            };
            self.build(&rs)?;
            // The new model's state: re-run the filter over the recent input.
            let rerun = ((RERUN_S / self.dt_s).round() as usize).min(window.len());
            if let Some(f) = self.filter.as_mut() {
                for s in window.iter().skip(window.len() - rerun) {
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
