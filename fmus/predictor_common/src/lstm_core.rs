//! What the two network predictors share: the LSTM layer (Eq. 20), the dense layer after it and
//! the training metadata, read from a weights file, written back and borrowed as an
//! [`LstmLayer`] in one place. Each network adds its own head and normalisation around it.

use crate::lstm_cell::LstmLayer;
use crate::weights::{WeightsError, WeightsFile};
use crate::weights_writer::{lstm_layer_tensors, NamedTensor};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The LSTM layer, the first dense layer and the metadata of a network predictor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LstmCore {
    /// LSTM cell size H.
    pub hidden: usize,
    /// Width F of the first dense layer.
    pub fc: usize,
    /// Trajectory length m (points at dt, 2dt, … m·dt).
    pub horizon_steps: usize,
    /// Sample period the network was trained at [s].
    pub dt_s: f64,
    pub trained_by: String,
    pub training: String,
    pub w_ih: Vec<f32>,
    pub w_hh: Vec<f32>,
    pub b_ih: Vec<f32>,
    pub b_hh: Vec<f32>,
    /// First dense layer, `[F, H]` and `[F]`.
    pub fc1_w: Vec<f32>,
    pub fc1_b: Vec<f32>,
}

impl LstmCore {
    /// Read and check the shared part of a weights file.
    pub fn read(w: &WeightsFile) -> Result<Self, WeightsError> {
        let dt_s = w.dt_s()?;
        let hidden = w.size("hidden")?;
        let fc = w.size("fc")?;
        let horizon_steps = w.size("horizon_steps")?;
        let [w_ih, w_hh, b_ih, b_hh] = w.lstm_layer(hidden)?;
        Ok(LstmCore {
            hidden,
            fc,
            horizon_steps,
            dt_s,
            trained_by: w.text("trained_by"),
            training: w.text("training"),
            w_ih,
            w_hh,
            b_ih,
            b_hh,
            fc1_w: w.tensor("fc1.weight", &[fc, hidden])?,
            fc1_b: w.tensor("fc1.bias", &[fc])?,
        })
    }

    /// The LSTM layer's and the first dense layer's tensors, as [`LstmCore::read`] reads them.
    pub fn tensors(&self) -> Vec<NamedTensor> {
        let (h, f) = (self.hidden, self.fc);
        let mut t = lstm_layer_tensors(h, [&self.w_ih, &self.w_hh, &self.b_ih, &self.b_hh]);
        t.push(("fc1.weight".into(), vec![f, h], self.fc1_w.clone()));
        t.push(("fc1.bias".into(), vec![f], self.fc1_b.clone()));
        t
    }

    /// The metadata strings of these fields, with `format` as the file's format tag.
    pub fn metadata(&self, format: &str) -> HashMap<String, String> {
        HashMap::from([
            ("format".into(), format.into()),
            ("hidden".into(), self.hidden.to_string()),
            ("fc".into(), self.fc.to_string()),
            ("horizon_steps".into(), self.horizon_steps.to_string()),
            ("dt_s".into(), self.dt_s.to_string()),
            ("trained_by".into(), self.trained_by.clone()),
            ("training".into(), self.training.clone()),
        ])
    }

    /// The LSTM layer's weights.
    pub fn layer(&self) -> LstmLayer<'_> {
        LstmLayer {
            hidden: self.hidden,
            w_ih: &self.w_ih,
            w_hh: &self.w_hh,
            b_ih: &self.b_ih,
            b_hh: &self.b_hh,
        }
    }
}
