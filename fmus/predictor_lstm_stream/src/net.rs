//! The streaming LSTM's weights (safetensors) and its hand-written f32 step and head.
//!
//! Network (per sample t, x_t = [heave_t / s_h, pitch_t / s_p]):
//!
//!   (h_t, c_t) = LSTM(x_t, h_{t−1}, c_{t−1})          (paper Eq. 20, gate order i, f, g, o)
//!   y_t = W2 · ReLU(W1 · h_t + b1) + b2                 (2m values)
//!
//! y_t[k−1] ≈ heave(t + k·dt)/s_h and y_t[m + k − 1] ≈ pitch(t + k·dt)/s_p, k = 1..m: the whole
//! 5 s trajectory at every sample, from one LSTM step. Unlike the windowed network (which
//! restarts from h = c = 0 on every 25 s window: n = 250 steps per prediction) the state is
//! carried from sample to sample.
//!
//! Tensors (f32, PyTorch/candle-nn names and row-major `[out, in]` layouts):
//!
//! | name | shape |
//! |---|---|
//! | `lstm.weight_ih_l0` | [4H, 2] |
//! | `lstm.weight_hh_l0` | [4H, H] |
//! | `lstm.bias_ih_l0`, `lstm.bias_hh_l0` | [4H] |
//! | `fc1.weight`, `fc1.bias` | [F, H], [F] |
//! | `fc2.weight`, `fc2.bias` | [2m, F], [2m] |
//! | `norm.scale` | [2] (s_h [m], s_p [rad]) |
//!
//! Metadata (`__metadata__`, strings): `format` = `predictor_lstm_stream/1`, `hidden` (H), `fc`
//! (F), `horizon_steps` (m), `warmup` (samples before `ready`), `dt_s`, and free text
//! `trained_by`, `training`. Arithmetic is f32 throughout ([`predictor_common::lstm_cell`]: dot
//! products in 8 partial sums, PyTorch's grouping of the gate sums).

use predictor_common::lstm_cell::dense_into;
pub use predictor_common::lstm_core::LstmCore;
use predictor_common::weights::{TrainedNet, WeightsFile};
use serde::{Deserialize, Serialize};

pub use predictor_common::lstm_cell::dot;
pub use predictor_common::weights::WeightsError;
pub use predictor_common::weights_writer::NamedTensor;
use std::collections::HashMap;

/// Format tag in the metadata.
pub const FORMAT: &str = "predictor_lstm_stream/1";

/// The streaming network and its metadata (read-only once loaded).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StreamNet {
    /// The LSTM layer, `fc1` and the metadata (shared with the windowed network); its fields
    /// read as the network's own through `Deref`.
    pub core: LstmCore,
    /// Samples to see before the prediction is trusted (`ready`).
    pub warmup: usize,
    /// Input/output divisors: heave [m], pitch [rad].
    pub scale: [f32; 2],
    pub fc2_w: Vec<f32>,
    pub fc2_b: Vec<f32>,
}

impl std::ops::Deref for StreamNet {
    type Target = LstmCore;
    fn deref(&self) -> &LstmCore {
        &self.core
    }
}

impl std::ops::DerefMut for StreamNet {
    fn deref_mut(&mut self) -> &mut LstmCore {
        &mut self.core
    }
}

/// The recurrent state (h, c) plus scratch; part of the FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LstmState {
    /// Hidden state h (H values).
    pub h: Vec<f32>,
    /// Cell state c (H values).
    pub c: Vec<f32>,
    /// Gate pre-activations (4H scratch).
    gates: Vec<f32>,
}

impl LstmState {
    /// Length of the gate scratch (4·hidden).
    pub fn gates_len(&self) -> usize {
        self.gates.len()
    }
    /// h = c = 0 for a network with `hidden` cells.
    pub fn zeros(hidden: usize) -> Self {
        LstmState {
            h: vec![0.0; hidden],
            c: vec![0.0; hidden],
            gates: vec![0.0; 4 * hidden],
        }
    }
}

impl TrainedNet for StreamNet {
    const FORMAT: &'static str = FORMAT;
    const WHAT: &'static str = "streaming LSTM";

    fn trained_dt_s(&self) -> f64 {
        self.dt_s
    }

    fn trajectory_steps(&self) -> usize {
        self.horizon_steps
    }

    fn from_weights(w: &WeightsFile) -> Result<Self, WeightsError> {
        let warmup = w.size("warmup")?;
        let core = LstmCore::read(w)?;
        let (f, m2) = (core.fc, 2 * core.horizon_steps);
        Ok(StreamNet {
            warmup,
            scale: w.scale()?,
            fc2_w: w.tensor("fc2.weight", &[m2, f])?,
            fc2_b: w.tensor("fc2.bias", &[m2])?,
            core,
        })
    }
}

impl StreamNet {
    /// All tensors with names and shapes (the file's content).
    pub fn to_tensors(&self) -> Vec<NamedTensor> {
        let (f, m2) = (self.fc, 2 * self.horizon_steps);
        let mut t = self.core.tensors();
        t.extend([
            ("fc2.weight".into(), vec![m2, f], self.fc2_w.clone()),
            ("fc2.bias".into(), vec![m2], self.fc2_b.clone()),
            ("norm.scale".into(), vec![2], self.scale.to_vec()),
        ]);
        t
    }

    /// The metadata strings.
    pub fn metadata(&self) -> HashMap<String, String> {
        let mut m = self.core.metadata(FORMAT);
        m.insert("warmup".into(), self.warmup.to_string());
        m
    }

    /// The safetensors bytes of this network.
    pub fn to_bytes(&self) -> Result<Vec<u8>, WeightsError> {
        serialize(&self.to_tensors(), &self.metadata())
    }

    /// One LSTM step (Eq. 20) on the normalised input `x`, updating `st` in place (a state of
    /// another size starts again from h = c = 0).
    pub fn step(&self, x: [f32; 2], st: &mut LstmState) {
        let n = self.hidden;
        if st.h.len() != n || st.c.len() != n || st.gates.len() != 4 * n {
            *st = LstmState::zeros(n);
        }
        self.layer().step(x, &mut st.h, &mut st.c, &mut st.gates);
    }

    /// The head on a hidden state: 2m normalised outputs (`scratch` holds F values).
    pub fn head_into(&self, h: &[f32], scratch: &mut Vec<f32>, out: &mut Vec<f32>) {
        dense_into(&self.fc1_w, &self.fc1_b, h, true, scratch);
        dense_into(&self.fc2_w, &self.fc2_b, scratch, false, out);
    }

    /// The head on a hidden state: 2m normalised outputs.
    pub fn head(&self, h: &[f32]) -> Vec<f32> {
        let (mut a, mut y) = (Vec::with_capacity(self.fc), Vec::new());
        self.head_into(h, &mut a, &mut y);
        y
    }

    /// The trajectory in SI units from state `st`: `(heave [m] at dt..m·dt, pitch [rad])`.
    pub fn trajectory(&self, st: &LstmState) -> (Vec<f64>, Vec<f64>) {
        let y = self.head(&st.h);
        let m = self.horizon_steps;
        let heave = y.iter().take(m).map(|v| (v * self.scale[0]) as f64);
        let pitch = y.iter().skip(m).map(|v| (v * self.scale[1]) as f64);
        (heave.collect(), pitch.collect())
    }

    /// Normalise an SI sample `[heave_m, pitch_rad]` to the network's input.
    pub fn normalise(&self, s: [f64; 2]) -> [f32; 2] {
        [
            (s[0] / self.scale[0] as f64) as f32,
            (s[1] / self.scale[1] as f64) as f32,
        ]
    }

    /// Run over a whole record from h = c = 0 and return the normalised head output after
    /// every sample (`samples.len()` vectors of 2m); what the pin test compares.
    pub fn run_normalised(&self, samples: &[[f64; 2]]) -> Vec<Vec<f32>> {
        let mut st = LstmState::zeros(self.hidden);
        samples
            .iter()
            .map(|s| {
                self.step(self.normalise(*s), &mut st);
                self.head(&st.h)
            })
            .collect()
    }
}

/// Serialise tensors and metadata to safetensors bytes, every tensor F32
/// ([`predictor_common::weights_writer::serialize`]).
pub fn serialize(
    tensors: &[NamedTensor],
    metadata: &HashMap<String, String>,
) -> Result<Vec<u8>, WeightsError> {
    predictor_common::weights_writer::serialize(tensors, metadata, safetensors::Dtype::F32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_matches_naive_sum() {
        let a: Vec<f32> = (0..19).map(|i| (i as f32 * 0.37).sin()).collect();
        let b: Vec<f32> = (0..19).map(|i| (i as f32 * 0.11).cos()).collect();
        let naive: f64 = a.iter().zip(&b).map(|(x, y)| *x as f64 * *y as f64).sum();
        assert!((dot(&a, &b) as f64 - naive).abs() < 1e-5);
    }

    /// A 1-cell LSTM step against the closed form of Eq. 20.
    #[test]
    fn one_cell_step_is_eq_20() {
        let net = StreamNet {
            core: LstmCore {
                hidden: 1,
                fc: 1,
                horizon_steps: 1,
                dt_s: 0.1,
                trained_by: String::new(),
                training: String::new(),
                // rows i, f, g, o; columns heave, pitch
                w_ih: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
                w_hh: vec![0.9, -0.1, 0.2, -0.3],
                b_ih: vec![0.01, 0.02, 0.03, 0.04],
                b_hh: vec![-0.01, 0.0, 0.01, 0.0],
                fc1_w: vec![1.0],
                fc1_b: vec![0.0],
            },
            warmup: 1,
            scale: [1.0, 1.0],
            fc2_w: vec![1.0, 2.0],
            fc2_b: vec![0.0, 0.0],
        };
        let mut st = LstmState::zeros(1);
        st.h[0] = 0.5;
        st.c[0] = -0.2;
        let x = [0.3f32, -0.7f32];
        let s = |v: f64| 1.0 / (1.0 + (-v).exp());
        let pre = |r: usize| {
            net.w_ih[2 * r] as f64 * 0.3 - net.w_ih[2 * r + 1] as f64 * 0.7
                + net.w_hh[r] as f64 * 0.5
                + net.b_ih[r] as f64
                + net.b_hh[r] as f64
        };
        let c = s(pre(1)) * -0.2 + s(pre(0)) * pre(2).tanh();
        let h = s(pre(3)) * c.tanh();
        net.step(x, &mut st);
        assert!((st.c[0] as f64 - c).abs() < 1e-6 && (st.h[0] as f64 - h).abs() < 1e-6);
        let y = net.head(&st.h);
        assert!((y[1] - 2.0 * st.h[0].max(0.0)).abs() < 1e-7);
    }
}
