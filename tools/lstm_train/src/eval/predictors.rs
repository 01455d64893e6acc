//! The predictors as the evaluation runs them ([`TrajectoryPredictor`]): persistence, AR,
//! Wiener, the windowed and the streaming LSTM, each through its FMU's own prediction code, and
//! the set of shipped ones.

use super::{test_sea, TrajectoryPredictor, MAX_STEPS};
use crate::data::DT_S;
use anyhow::{Context, Result};
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::LstmNet;
use predictor_lstm_stream::{LstmStream, StreamNet};
use predictor_wiener::{wiener_weights, ResponseSpectrum, WienerWeights};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// ŷ(t + k) = x(t).
pub struct PersistenceTraj;

impl TrajectoryPredictor for PersistenceTraj {
    fn name(&self) -> String {
        "persistence".into()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        let last = *x.last()?;
        want.then(|| vec![last; ks.len()])
    }
}

/// AR(p) per channel, iterated (`predictor_ar::predict_iterated`).
pub struct ArTraj {
    pub label: String,
    pub heave: Vec<f64>,
    pub pitch: Vec<f64>,
}

impl ArTraj {
    /// The shipped coefficients of `predictor_ar`.
    pub fn shipped(root: &Path) -> Result<Self> {
        let p = root
            .join("fmus/predictor_ar/resources")
            .join(predictor_ar::COEFFICIENTS_FILE);
        let c = predictor_ar::ArCoefficients::from_file(&p).map_err(anyhow::Error::msg)?;
        Ok(ArTraj {
            label: "ar".into(),
            heave: c.heave,
            pitch: c.pitch,
        })
    }
    /// Refit with order `p` on the training records (`crate::fit_ar::fit`).
    pub fn fitted(p: usize) -> Result<Self> {
        let c = crate::fit_ar::fit(p)?;
        Ok(ArTraj {
            label: format!("ar{p}"),
            heave: c.heave,
            pitch: c.pitch,
        })
    }
}

impl TrajectoryPredictor for ArTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        let kmax = ks.iter().copied().max()?;
        let p = self.heave.len().max(self.pitch.len());
        let w = &x[x.len().saturating_sub(p)..];
        let h: Vec<f64> = w.iter().map(|s| s[0]).collect();
        let q: Vec<f64> = w.iter().map(|s| s[1]).collect();
        let th = predictor_ar::predict_iterated(&self.heave, &h, kmax);
        let tp = predictor_ar::predict_iterated(&self.pitch, &q, kmax);
        Some(ks.iter().map(|k| [th[k - 1], tp[k - 1]]).collect())
    }
}

/// The joint Wiener predictor for a given sea and window, one weight set per horizon.
pub struct WienerTraj {
    pub label: String,
    weights: Vec<(usize, WienerWeights)>,
}

impl WienerTraj {
    /// Weights for `sea`, a window of `n` samples, at the horizons `ks` [steps].
    pub fn new(sea: &SeaState, n: usize, ks: &[usize]) -> Result<Self> {
        let rs = ResponseSpectrum::new(sea, &RaoTable::embedded_default());
        let weights = ks
            .iter()
            .map(|&k| {
                wiener_weights(&rs, n, DT_S, k as f64 * DT_S, true)
                    .map(|w| (k, w))
                    .context("Wiener normal equations not positive definite")
            })
            .collect::<Result<_>>()?;
        Ok(WienerTraj {
            label: "wiener".into(),
            weights,
        })
    }
}

impl TrajectoryPredictor for WienerTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        ks.iter()
            .map(|k| {
                self.weights
                    .iter()
                    .find(|(kk, _)| kk == k)
                    .map(|(_, w)| w.apply(x))
            })
            .collect()
    }
}

/// The windowed LSTM (`predictor_lstm`'s forward pass over its window).
pub struct WindowedLstmTraj {
    pub label: String,
    pub net: LstmNet,
}

impl TrajectoryPredictor for WindowedLstmTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        if !want {
            return None;
        }
        let traj = self.net.predict_trajectory(x);
        let m = self.net.horizon_steps;
        ks.iter()
            .map(|k| Some([*traj.get(k - 1)?, *traj.get(m + k - 1)?]))
            .collect()
    }
}

/// The streaming LSTM (`predictor_lstm_stream`'s step, every sample).
pub struct StreamTraj {
    pub label: String,
    pub p: LstmStream,
}

impl TrajectoryPredictor for StreamTraj {
    fn name(&self) -> String {
        self.label.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        self.p.push(*x.last()?);
        if !want {
            return None;
        }
        let (h, q) = self.p.trajectory();
        ks.iter()
            .map(|k| Some([*h.get(k - 1)?, *q.get(k - 1)?]))
            .collect()
    }
}

/// Path of the windowed LSTM weights.
pub fn lstm_weights(root: &Path) -> PathBuf {
    root.join("fmus/predictor_lstm/resources")
        .join(predictor_lstm::WEIGHTS_FILE)
}

/// Path of the streaming LSTM weights.
pub fn stream_weights(root: &Path) -> PathBuf {
    root.join("fmus/predictor_lstm_stream/resources")
        .join(predictor_lstm_stream::WEIGHTS_FILE)
}

/// The shipped predictors (those whose resources exist; `notes` says which are missing):
/// persistence, AR (shipped coefficients), Wiener (test spectrum, 30 s window), windowed LSTM,
/// noisy-trained windowed LSTM if present, streaming LSTM, noisy-trained streaming LSTM if
/// present (`lstm_stream_noisy_eq21.safetensors`).
pub fn shipped_predictors(
    root: &Path,
    notes: &mut Vec<String>,
) -> Result<Vec<Box<dyn TrajectoryPredictor>>> {
    let ks: Vec<usize> = (1..=MAX_STEPS).collect();
    let mut v: Vec<Box<dyn TrajectoryPredictor>> =
        vec![Box::new(PersistenceTraj), Box::new(ArTraj::shipped(root)?)];
    let mut w = WienerTraj::new(&test_sea(), 300, &ks)?;
    w.label = "wiener".into();
    v.push(Box::new(w));
    for (label, file) in [
        ("lstm", predictor_lstm::WEIGHTS_FILE),
        ("lstm_noisy_eq21", "lstm_noisy_eq21.safetensors"),
    ] {
        let p = root.join("fmus/predictor_lstm/resources").join(file);
        match LstmNet::from_file(&p) {
            Ok(net) => v.push(Box::new(WindowedLstmTraj {
                label: label.into(),
                net,
            })),
            Err(e) => notes.push(format!("{label}: not evaluated ({e})")),
        }
    }
    for (label, file) in [
        ("lstm_stream", predictor_lstm_stream::WEIGHTS_FILE),
        (
            "lstm_stream_noisy_eq21",
            "lstm_stream_noisy_eq21.safetensors",
        ),
    ] {
        let p = root.join("fmus/predictor_lstm_stream/resources").join(file);
        match StreamNet::from_file(&p) {
            Ok(net) => v.push(Box::new(StreamTraj {
                label: label.into(),
                p: LstmStream::new(Arc::new(net)),
            })),
            Err(e) => notes.push(format!("{label}: not evaluated ({e})")),
        }
    }
    Ok(v)
}
