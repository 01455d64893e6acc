//! The LSTM network's weights (safetensors) and its forward pass (Eq. 20 + three FC layers).
//!
//! Tensors (F16 or F32, PyTorch/candle-nn names and layouts, row-major `[out, in]`; the shipped
//! file stores F16 to stay under 1 MB, the FC 512 x 512 layer alone being 1 MB in F32):
//!
//! | name | shape |
//! |---|---|
//! | `lstm.weight_ih_l0` | [4H, 2] |
//! | `lstm.weight_hh_l0` | [4H, H] |
//! | `lstm.bias_ih_l0`, `lstm.bias_hh_l0` | [4H] |
//! | `fc1.weight`, `fc1.bias` | [F, H], [F] |
//! | `fc2.weight`, `fc2.bias` | [F, F], [F] |
//! | `fc3.weight`, `fc3.bias` | [2m, F], [2m] |
//! | `norm.scale` | [2] (heave [m], pitch [rad] divisors) |
//!
//! Metadata (`__metadata__`, strings): `format` = `predictor_lstm/1`, `hidden` (H), `fc` (F),
//! `window` (n), `horizon_steps` (m), `dt_s`, plus free-text `trained_by`, `training`.
//! Gate order in the 4H rows: i, f, g, o. Weights are held as f32 (F16 widened exactly).
//! The reference pass is [`predictor_common::lstm_cell`] in f64 (dot products accumulate in
//! f64); the FMU runs the f32 SIMD pass of `net/packed.rs` where the layout allows it.

mod cell_simd;
mod packed;

pub use packed::FastNet;

use packed::Packed;
use predictor_common::lstm_cell::dense;
pub use predictor_common::lstm_core::LstmCore;
use predictor_common::weights::{TrainedNet, WeightsFile};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

pub use predictor_common::weights::{WeightsError, MAX_SIZE};
pub use predictor_common::weights_writer::{f16_to_f32, f32_to_f16, serialize, NamedTensor};

/// Format tag in the metadata.
pub const FORMAT: &str = "predictor_lstm/1";

/// The network and its metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LstmNet {
    /// The LSTM layer, `fc1` and the metadata (shared with the streaming network); its fields
    /// read as the network's own through `Deref`.
    pub core: LstmCore,
    /// Input window n [samples].
    pub window: usize,
    /// Input/output divisors: heave [m], pitch [rad].
    pub scale: [f64; 2],
    pub fc2_w: Vec<f32>,
    pub fc2_b: Vec<f32>,
    pub fc3_w: Vec<f32>,
    pub fc3_b: Vec<f32>,
}

impl std::ops::Deref for LstmNet {
    type Target = LstmCore;
    fn deref(&self) -> &LstmCore {
        &self.core
    }
}

impl std::ops::DerefMut for LstmNet {
    fn deref_mut(&mut self) -> &mut LstmCore {
        &mut self.core
    }
}

impl TrainedNet for LstmNet {
    const FORMAT: &'static str = FORMAT;
    const WHAT: &'static str = "LSTM";

    fn trained_dt_s(&self) -> f64 {
        self.dt_s
    }

    fn trajectory_steps(&self) -> usize {
        self.horizon_steps
    }

    fn from_weights(w: &WeightsFile) -> Result<Self, WeightsError> {
        let window = w.size("window")?;
        let core = LstmCore::read(w)?;
        let scale = w.scale()?;
        let (f, m2) = (core.fc, 2 * core.horizon_steps);
        Ok(LstmNet {
            window,
            scale: scale.map(f64::from),
            fc2_w: w.tensor("fc2.weight", &[f, f])?,
            fc2_b: w.tensor("fc2.bias", &[f])?,
            fc3_w: w.tensor("fc3.weight", &[m2, f])?,
            fc3_b: w.tensor("fc3.bias", &[m2])?,
            core,
        })
    }
}

impl LstmNet {
    /// All tensors with their names and shapes (the file's content).
    pub fn to_tensors(&self) -> Vec<NamedTensor> {
        let (f, m2) = (self.fc, 2 * self.horizon_steps);
        let mut t = self.core.tensors();
        t.extend([
            ("fc2.weight".into(), vec![f, f], self.fc2_w.clone()),
            ("fc2.bias".into(), vec![f], self.fc2_b.clone()),
            ("fc3.weight".into(), vec![m2, f], self.fc3_w.clone()),
            ("fc3.bias".into(), vec![m2], self.fc3_b.clone()),
            (
                "norm.scale".into(),
                vec![2],
                self.scale.map(|v| v as f32).to_vec(),
            ),
        ]);
        t
    }

    /// The metadata strings.
    pub fn metadata(&self) -> HashMap<String, String> {
        let mut m = self.core.metadata(FORMAT);
        m.insert("window".into(), self.window.to_string());
        m
    }

    /// One LSTM step (Eq. 20) on normalised input `x`, updating `h`, `c` in place.
    /// `gates` is scratch of length 4H.
    pub fn step(&self, x: [f64; 2], h: &mut [f64], c: &mut [f64], gates: &mut [f64]) {
        self.layer().step(x, h, c, gates);
    }

    /// The FC head on a final hidden state: 2m normalised outputs.
    pub fn head(&self, h: &[f64]) -> Vec<f64> {
        let a1 = dense(&self.fc1_w, &self.fc1_b, h, true);
        let a2 = dense(&self.fc2_w, &self.fc2_b, &a1, true);
        dense(&self.fc3_w, &self.fc3_b, &a2, false)
    }

    /// Forward pass on a normalised window (oldest first, any length): 2m normalised outputs.
    ///
    /// The fast path, in f32 as PyTorch and candle compute it: [`Packed`] lays the recurrent
    /// weights out in blocks of 32 gate rows so that each block's 32 accumulators stay in
    /// SIMD registers across the 64 products of a step, and the gate nonlinearities run four
    /// lanes at a time ([`wide::f32x4`], branch-free polynomials). This packs the weights on
    /// every call; [`FastNet`] packs them once (the FMU's path). The f64 [`LstmNet::step`] /
    /// [`LstmNet::head`] remain the reference (test `fast_forward_agrees_with_the_f64_reference`).
    pub fn forward_normalised(&self, x: &[[f64; 2]]) -> Vec<f64> {
        match Packed::new(self) {
            Some(p) => p.forward(self, x),
            None => self.forward_reference(x),
        }
    }

    /// The f64 reference forward pass ([`LstmNet::step`] then [`LstmNet::head`]).
    pub fn forward_reference(&self, x: &[[f64; 2]]) -> Vec<f64> {
        let mut h = vec![0.0; self.hidden];
        let mut c = vec![0.0; self.hidden];
        let mut gates = vec![0.0; 4 * self.hidden];
        for s in x {
            self.step(*s, &mut h, &mut c, &mut gates);
        }
        self.head(&h)
    }

    /// Predicted trajectory in SI units from the newest `window` samples of `samples`
    /// (oldest first): heave at t+dt…t+m·dt [m] then pitch [rad].
    pub fn predict_trajectory(&self, samples: &[[f64; 2]]) -> Vec<f64> {
        let mut y = self.forward_normalised(&self.normalised_window(samples));
        self.outputs_to_si(&mut y);
        y
    }

    /// The newest `window` samples of `samples` (SI, oldest first), divided by `scale`.
    pub(crate) fn normalised_window(&self, samples: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let start = samples.len().saturating_sub(self.window);
        (samples.iter().skip(start))
            .map(|s| [s[0] / self.scale[0], s[1] / self.scale[1]])
            .collect()
    }

    /// Normalised outputs (m heave points, then pitch) to SI units, in place.
    pub(crate) fn outputs_to_si(&self, y: &mut [f64]) {
        let m = self.horizon_steps;
        for (k, v) in y.iter_mut().enumerate() {
            *v *= if k < m { self.scale[0] } else { self.scale[1] };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A safetensors file with no tensors and the given metadata (JSON object body).
    fn meta_only(meta: &str) -> Vec<u8> {
        let mut h = format!("{{\"__metadata__\":{{{meta}}}}}");
        while h.len() % 8 != 0 {
            h.push(' ');
        }
        let mut b = (h.len() as u64).to_le_bytes().to_vec();
        b.extend_from_slice(h.as_bytes());
        b
    }

    /// Fuzz regression (resource_readers target): `dt_s = "inf"` was accepted, and a huge
    /// `hidden` / `window` reached `4 * hidden` (overflow) and the FMU's history allocation.
    #[test]
    fn fuzz_infinite_dt_and_huge_sizes_are_refused() {
        let base = |dt: &str, hidden: &str, window: &str| {
            meta_only(&format!(
                "\"format\":\"{FORMAT}\",\"hidden\":\"{hidden}\",\"fc\":\"4\",\"window\":\"{window}\",\"horizon_steps\":\"50\",\"dt_s\":\"{dt}\""
            ))
        };
        let e = LstmNet::from_bytes(&base("inf", "3", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("w.safetensors") && e.contains("dt_s"), "{e}");
        let e = LstmNet::from_bytes(&base("0.1", "18446744073709551615", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("'hidden'") && e.contains("at most"), "{e}");
        let e = LstmNet::from_bytes(&base("0.1", "3", "4611686018427387904"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("'window'") && e.contains("at most"), "{e}");
        // Within the bounds the next problem is reported (no tensors here).
        let e = LstmNet::from_bytes(&base("0.1", "3", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("missing"), "{e}");
    }

    /// A network with deterministic pseudo-random weights of roughly trained magnitude.
    fn random_net(hidden: usize, fc: usize, m: usize) -> LstmNet {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut r = |scale: f32, k: usize| -> Vec<f32> {
            (0..k)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 2.0 * scale
                })
                .collect()
        };
        let h4 = 4 * hidden;
        let sh = 1.0 / (hidden as f32).sqrt();
        let sf = 1.0 / (fc as f32).sqrt();
        LstmNet {
            core: LstmCore {
                hidden,
                fc,
                horizon_steps: m,
                dt_s: 0.1,
                trained_by: String::new(),
                training: String::new(),
                w_ih: r(1.0, h4 * 2),
                w_hh: r(sh, h4 * hidden),
                b_ih: r(0.5, h4),
                b_hh: r(0.5, h4),
                fc1_w: r(sh, fc * hidden),
                fc1_b: r(0.1, fc),
            },
            window: 250,
            scale: [1.0, 0.05],
            fc2_w: r(sf, fc * fc),
            fc2_b: r(0.1, fc),
            fc3_w: r(sf, 2 * m * fc),
            fc3_b: r(0.1, 2 * m),
        }
    }

    #[test]
    fn fast_forward_agrees_with_the_f64_reference() {
        for (hidden, fc) in [(64, 512), (8, 16), (3, 4)] {
            let net = random_net(hidden, fc, 50);
            let x: Vec<[f64; 2]> = (0..250)
                .map(|k| {
                    let t = k as f64 * 0.1;
                    [1.5 * (0.52 * t).sin(), 0.8 * (0.31 * t + 1.0).cos()]
                })
                .collect();
            let fast = net.forward_normalised(&x);
            let reference = net.forward_reference(&x);
            let big = reference.iter().fold(0f64, |a, v| a.max(v.abs()));
            assert!(big > 1e-3, "degenerate test network");
            for (k, (a, b)) in fast.iter().zip(&reference).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-5 * big,
                    "H {hidden}: output {k}: fast {a} vs reference {b} (max {big})"
                );
            }
        }
    }
}
