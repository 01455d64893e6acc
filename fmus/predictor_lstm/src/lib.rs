//! `predictor_lstm`: the paper's LSTM motion predictor (Sect. 3.1, Fig. 8, Table 2).
//!
//! Network: one LSTM layer (Eq. 20, gate order i, f, g, o as PyTorch/candle) over the last
//! n = 250 samples (25 s at 0.1 s) of x_t = [heave/s_h, pitch/s_p]; its final hidden state h_n
//! (size H) → FC 512 → ReLU → FC 512 → ReLU → FC 2m (m = 50): 50 normalised heave points then 50
//! pitch points at t + 0.1 … t + 5.0 s. The paper gives no activation between the FC layers;
//! ReLU is our choice. Normalisation: s_h, s_p are the training-set stds, stored with the
//! weights (`norm.scale`).
//!
//! The prediction at `horizon` interpolates linearly between the two output points bracketing
//! it (point 0 = the current sample). Weights: one set per input chain, chosen by the contract's
//! `noise_heave`, `noise_pitch`, `input_filter` and `omega_n` at initialization:
//! `resources/lstm.safetensors` (clean inputs, required), `lstm_noisy.safetensors` (raw noisy
//! samples), `lstm_noisy_eq21.safetensors` (noisy samples through Eq. 21), each carrying the chain
//! it was fitted for in its metadata; any other chain is refused naming the parameter
//! (`predictor_common::weights::select_set`). Made by `cargo run -p lstm_train --release --
//! fit-lstm` or `train` (see `fmus/PREDICTORS.md`); read with the `safetensors` crate, forward
//! pass in [`net`] (no ML framework in the FMU).
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod net;
pub mod restore;

pub use net::{FastNet, LstmNet, WeightsError};
pub use predictor_common::weights::TrainedNet;

use fmi2_export::{InstantiateContext, ModelError};
use predictor_common::weights::{self, SetChain, WeightSets};
use predictor_common::{Config, Predictor, PredictorFmu};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The clean-input weights file inside the FMU's `resources/`.
pub const WEIGHTS_FILE: &str = "lstm.safetensors";
/// Stem of the weight-set files (`<stem>.safetensors`, `<stem>_<chain tag>.safetensors`).
pub const WEIGHTS_STEM: &str = "lstm";

/// The windowed LSTM predictor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Lstm {
    /// Read-only weights in use, shared between FMU state copies.
    pub net: Arc<LstmNet>,
    /// The weight sets shipped, with the chain each was fitted for (clean first).
    pub sets: Vec<(SetChain, Arc<LstmNet>)>,
    /// `net` with its weights packed for the fast pass: built at the first prediction after
    /// `net` changes (and after a state restore), not per prediction.
    #[serde(skip)]
    fast: Option<FastNet>,
}

impl Lstm {
    /// Load from a weights file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ModelError> {
        let (chain, net) = read_set(path)?;
        let net = Arc::new(net);
        Ok(Self::with_sets((net.clone(), vec![(chain, net)])))
    }

    /// A predictor with `net` in use until configured.
    fn with_sets((net, sets): WeightSets<LstmNet>) -> Self {
        Lstm {
            net,
            sets,
            fast: None,
        }
    }

    /// [`Lstm::net`] packed for the fast pass, packing it if `net` changed since.
    fn fast_net(&mut self) -> &FastNet {
        let current = self.fast.as_ref().map(|f| f.net());
        if !current.is_some_and(|n| Arc::ptr_eq(n, &self.net)) {
            self.fast = Some(FastNet::new(self.net.clone()));
        }
        self.fast
            .get_or_insert_with(|| FastNet::new(self.net.clone()))
    }
}

/// Read one weight set and the chain its metadata declares.
pub fn read_set(path: &std::path::Path) -> Result<(SetChain, LstmNet), ModelError> {
    weights::read_set(path)
}

/// The trajectory interpolation shared by the trajectory predictors.
pub use predictor_common::interpolate_trajectory as interpolate;

impl Predictor for Lstm {
    const MODEL_IDENTIFIER: &'static str = "predictor_lstm";
    const DESCRIPTION: &'static str =
        "Barge heave/pitch predictor: the paper's LSTM (window 25 s, 5 s trajectory), hand-written forward pass";
    type Extra = ();

    fn load(ctx: &InstantiateContext) -> Result<Self, ModelError> {
        let sets = weights::load_sets(ctx, Self::MODEL_IDENTIFIER, WEIGHTS_STEM)?;
        Ok(Self::with_sets(sets))
    }

    fn configure(&mut self, cfg: &Config) -> Result<(), ModelError> {
        // Clean-fitted weights are never used on another chain: the chain picks the set.
        self.net = weights::configured(Self::MODEL_IDENTIFIER, &self.sets, cfg)?;
        Ok(())
    }

    fn history_len(&self) -> usize {
        self.net.window
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        let nets = std::iter::once(&self.net).chain(self.sets.iter().map(|s| &s.1));
        for n in nets {
            n.check_restored().map_err(ModelError::Error)?;
        }
        Ok(())
    }

    fn predict(&mut self, window: &[[f64; 2]], horizon_s: f64) -> Result<[f64; 2], ModelError> {
        let traj = self.fast_net().predict_trajectory(window);
        let m = self.net.horizon_steps;
        let cur = window.last().copied().unwrap_or([0.0; 2]);
        let (Some(h), Some(p)) = (traj.get(..m), traj.get(m..)) else {
            return Err(ModelError::Error(format!(
                "predictor_lstm: network gave {} outputs, expected {}",
                traj.len(),
                2 * m
            )));
        };
        Ok([
            interpolate(cur[0], h, horizon_s, self.net.dt_s),
            interpolate(cur[1], p, horizon_s, self.net.dt_s),
        ])
    }
}

/// The FMU model type.
pub type LstmFmu = PredictorFmu<Lstm>;

#[cfg(test)]
fmi2_conformance::conformance_tests!(LstmFmu);

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn resources() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
    }

    #[test]
    fn satisfies_the_predictor_contract() {
        predictor_common::testing::check_contract::<Lstm>(Some(&resources()), &[]);
    }

    #[test]
    fn interpolation_brackets() {
        let t = [1.0, 2.0, 3.0];
        assert_eq!(interpolate(0.0, &t, 0.0, 0.1), 0.0);
        assert!((interpolate(0.0, &t, 0.05, 0.1) - 0.5).abs() < 1e-12);
        assert!((interpolate(0.0, &t, 0.25, 0.1) - 2.5).abs() < 1e-12);
        assert!((interpolate(0.0, &t, 0.3, 0.1) - 3.0).abs() < 1e-12);
    }

    fn tmp(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("predictor_lstm_test_{}_{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn expect_error(dir: &std::path::Path, must_contain: &[&str]) {
        let ctx = InstantiateContext {
            instance_name: "t",
            resource_dir: Some(dir),
        };
        match Lstm::load(&ctx) {
            Err(ModelError::Error(m)) => {
                for s in must_contain {
                    assert!(m.contains(s), "message {m:?} lacks {s:?}");
                }
            }
            other => panic!("expected ModelError::Error, got {:?}", other.map(|_| ())),
        }
    }

    #[test]
    fn missing_weights_name_the_file() {
        expect_error(&tmp("missing"), &[WEIGHTS_FILE]);
    }

    #[test]
    fn truncated_weights_name_the_file() {
        let d = tmp("truncated");
        let bytes = std::fs::read(resources().join(WEIGHTS_FILE)).unwrap();
        std::fs::write(d.join(WEIGHTS_FILE), &bytes[..bytes.len() / 2]).unwrap();
        expect_error(&d, &[WEIGHTS_FILE]);
    }

    #[test]
    fn wrong_shape_names_tensor_and_expected_shape() {
        let d = tmp("shape");
        let net = LstmNet::from_file(&resources().join(WEIGHTS_FILE)).unwrap();
        let mut bytes_of = net.to_tensors();
        // Drop one row of fc2.weight.
        for (name, shape, data) in bytes_of.iter_mut() {
            if name == "fc2.weight" {
                shape[0] -= 1;
                data.truncate(shape.iter().product::<usize>());
            }
        }
        std::fs::write(
            d.join(WEIGHTS_FILE),
            net::serialize(&bytes_of, &net.metadata(), safetensors::Dtype::F32).unwrap(),
        )
        .unwrap();
        let fc = net.fc.to_string();
        expect_error(&d, &[WEIGHTS_FILE, "fc2.weight", &format!("[{fc}, {fc}]")]);
        // And a missing tensor.
        let d = tmp("missing_tensor");
        let fewer: Vec<_> = net
            .to_tensors()
            .into_iter()
            .filter(|t| t.0 != "lstm.bias_hh_l0")
            .collect();
        std::fs::write(
            d.join(WEIGHTS_FILE),
            net::serialize(&fewer, &net.metadata(), safetensors::Dtype::F16).unwrap(),
        )
        .unwrap();
        expect_error(&d, &[WEIGHTS_FILE, "lstm.bias_hh_l0", "missing"]);
    }

    #[test]
    fn serialisation_round_trip() {
        let net = LstmNet::from_file(&resources().join(WEIGHTS_FILE)).unwrap();
        // The shipped weights are F32: stored again as F32 they read back identically.
        let bytes =
            net::serialize(&net.to_tensors(), &net.metadata(), safetensors::Dtype::F32).unwrap();
        assert_eq!(net, LstmNet::from_bytes(&bytes, "round-trip").unwrap());
        // Values that F16 represents (rounded through it, read-out scaled into its range) read
        // back identically from F16 and from F32.
        let mut small = net.clone();
        for v in small.fc3_w.iter_mut() {
            *v = net::f16_to_f32(net::f32_to_f16(*v * 1e-4));
        }
        let r16 = |v: f32| net::f16_to_f32(net::f32_to_f16(v));
        let core = &mut small.core;
        for t in [
            &mut core.w_ih,
            &mut core.w_hh,
            &mut core.b_ih,
            &mut core.b_hh,
            &mut core.fc1_w,
            &mut core.fc1_b,
            &mut small.fc2_w,
            &mut small.fc2_b,
            &mut small.fc3_b,
        ] {
            for v in t.iter_mut() {
                *v = r16(*v);
            }
        }
        small.scale = small.scale.map(|v| r16(v as f32) as f64);
        for dtype in [safetensors::Dtype::F16, safetensors::Dtype::F32] {
            let bytes = net::serialize(&small.to_tensors(), &small.metadata(), dtype).unwrap();
            let again = LstmNet::from_bytes(&bytes, "round-trip").unwrap();
            assert_eq!(small, again, "{dtype:?}");
        }
    }
}

#[cfg(feature = "export")]
fmi2_export::export_fmu!(LstmFmu);
