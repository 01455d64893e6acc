//! `predictor_lstm_stream`: a streaming LSTM predictor of barge heave and pitch.
//!
//! Same contract as every `predictor_*` FMU (`predictor_common`, `fmus/PREDICTORS.md`), but the
//! LSTM state (h, c) is carried from sample to sample: each sample costs one LSTM step (Eq. 20)
//! plus a small head that emits the whole 5 s trajectory (m = 50 points at 0.1 s), instead of
//! the windowed network's n = 250 steps from h = c = 0 per prediction. Network, tensors and
//! file format: [`net`]. Training: `cargo run -p lstm_train --release -- train-stream`
//! (seq-to-seq on long sequences, truncated BPTT, loss at every step; `tools/lstm_train/src/stream.rs`).
//!
//! The output at `horizon` interpolates linearly between the two trajectory points bracketing
//! it (point 0 = the current sample). `ready` becomes true after `warmup` samples (metadata of
//! the weights file, 25 s by default, like the windowed network's window); before that the
//! state is already being updated but the outputs pass the input through. (h, c) are part of
//! the FMU state (get/set/serialise).
//!
//! Weight sets: one per input chain, chosen by the contract's `noise_heave`, `noise_pitch`,
//! `input_filter` and `omega_n` at initialization: [`WEIGHTS_FILE`] (clean inputs),
//! `lstm_stream_noisy.safetensors` (raw noisy samples) and `lstm_stream_noisy_eq21.safetensors`
//! (noisy samples through the Eq. 21 low-pass), each fitted against the clean motion and carrying
//! the chain it was fitted for in its metadata. A chain with no set, a noise std outside a factor
//! 2 of the fitted one or another ωn is refused at `fmi2ExitInitializationMode`, naming the
//! parameter (`predictor_common::weights::select_set`). No extra parameters.
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod net;
pub mod restore;

pub use net::{LstmState, StreamNet, WeightsError};
pub use predictor_common::weights::TrainedNet;

use fmi2_export::{InstantiateContext, ModelError};
use predictor_common::weights::{self, SetChain};
use predictor_common::{Config, Predictor, PredictorFmu};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Stem of the weight-set files (`<stem>.safetensors`, `<stem>_<chain tag>.safetensors`).
pub const WEIGHTS_STEM: &str = "lstm_stream";
/// The clean-input set inside the FMU's `resources/` (required).
pub const WEIGHTS_FILE: &str = "lstm_stream.safetensors";
/// The set for noisy samples through the Eq. 21 low-pass (optional).
pub const NOISY_WEIGHTS_FILE: &str = "lstm_stream_noisy_eq21.safetensors";

/// The trajectory interpolation shared by the trajectory predictors.
pub use predictor_common::interpolate_trajectory as interpolate;

/// The streaming LSTM predictor: shared read-only weights plus the carried state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LstmStream {
    /// Read-only weights in use, shared between FMU state copies.
    pub net: Arc<StreamNet>,
    /// The weight sets shipped, with the chain each was fitted for (clean first).
    pub sets: Vec<(SetChain, Arc<StreamNet>)>,
    /// LSTM state after the last sample.
    pub state: LstmState,
}

impl LstmStream {
    /// Load from a weights file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ModelError> {
        let (chain, net) = read_set(path)?;
        let net = Arc::new(net);
        let state = LstmState::zeros(net.hidden);
        Ok(LstmStream {
            sets: vec![(chain, net.clone())],
            net,
            state,
        })
    }

    /// A predictor at h = c = 0.
    pub fn new(net: Arc<StreamNet>) -> Self {
        let state = LstmState::zeros(net.hidden);
        LstmStream {
            sets: vec![(
                SetChain {
                    file: WEIGHTS_FILE.into(),
                    chain: predictor_common::InputChain::CLEAN,
                },
                net.clone(),
            )],
            net,
            state,
        }
    }

    /// Feed one SI sample `[heave_m, pitch_rad]` (one LSTM step).
    pub fn push(&mut self, s: [f64; 2]) {
        let x = self.net.normalise(s);
        self.net.step(x, &mut self.state);
    }

    /// The current 5 s trajectory: `(heave [m] at dt..m·dt, pitch [rad])`.
    pub fn trajectory(&self) -> (Vec<f64>, Vec<f64>) {
        self.net.trajectory(&self.state)
    }
}

impl Predictor for LstmStream {
    const MODEL_IDENTIFIER: &'static str = "predictor_lstm_stream";
    const DESCRIPTION: &'static str =
        "Barge heave/pitch predictor: streaming LSTM (state carried, one step per sample, 5 s trajectory head), hand-written f32";
    type Extra = ();

    fn load(ctx: &InstantiateContext) -> Result<Self, ModelError> {
        let (net, sets): weights::WeightSets<StreamNet> =
            weights::load_sets(ctx, Self::MODEL_IDENTIFIER, WEIGHTS_STEM)?;
        let state = LstmState::zeros(net.hidden);
        Ok(LstmStream { net, sets, state })
    }

    fn configure(&mut self, cfg: &Config) -> Result<(), ModelError> {
        self.net = weights::configured(Self::MODEL_IDENTIFIER, &self.sets, cfg)?;
        self.state = LstmState::zeros(self.net.hidden);
        Ok(())
    }

    fn history_len(&self) -> usize {
        self.net.warmup
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        let nets = std::iter::once(&self.net).chain(self.sets.iter().map(|s| &s.1));
        for n in nets {
            n.check_restored().map_err(ModelError::Error)?;
        }
        self.state
            .check_restored(self.net.hidden)
            .map_err(ModelError::Error)
    }

    fn on_sample(&mut self, sample: [f64; 2]) {
        self.push(sample);
    }

    fn predict(&mut self, window: &[[f64; 2]], horizon_s: f64) -> Result<[f64; 2], ModelError> {
        let (th, tp) = self.trajectory();
        let cur = window.last().copied().unwrap_or([0.0; 2]);
        Ok([
            interpolate(cur[0], &th, horizon_s, self.net.dt_s),
            interpolate(cur[1], &tp, horizon_s, self.net.dt_s),
        ])
    }
}

/// Read one weight set and the chain its metadata declares.
pub fn read_set(path: &std::path::Path) -> Result<(SetChain, StreamNet), ModelError> {
    weights::read_set(path)
}

/// The FMU model type.
pub type LstmStreamFmu = PredictorFmu<LstmStream>;

#[cfg(test)]
fmi2_conformance::conformance_tests!(LstmStreamFmu);

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::{Model, NoLog};
    use predictor_common::vr;
    use std::path::{Path, PathBuf};

    fn resources() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
    }

    fn shipped() -> StreamNet {
        StreamNet::from_file(&resources().join(WEIGHTS_FILE)).expect("shipped weights")
    }

    #[test]
    fn satisfies_the_predictor_contract() {
        predictor_common::testing::check_contract::<LstmStream>(Some(&resources()), &[]);
    }

    /// ready = false and pass-through for `warmup` samples, then ready = true with a
    /// prediction that differs from the input; (h, c) are updated from the first sample.
    #[test]
    fn passthrough_until_warmup_then_ready() {
        let (mut m, mut v) =
            predictor_common::testing::instantiate::<LstmStream>(Some(&resources()), 3.0, &[])
                .unwrap();
        let warm = m.predictor.net.warmup;
        let mut moved = false;
        for k in 0..warm + 10 {
            let t = k as f64 * 0.1;
            let x = predictor_common::testing::test_motion(t);
            v.set_real(vr::HEAVE, x[0]);
            v.set_real(vr::PITCH, x[1]);
            m.do_step(&mut v, t, 0.1, &mut NoLog).unwrap();
            let out = [v.real(vr::HEAVE_PRED), v.real(vr::PITCH_PRED)];
            if k + 1 < warm {
                assert!(!v.boolean(vr::READY), "sample {k}");
                assert_eq!(out, x, "pass-through at sample {k}");
            } else {
                assert!(v.boolean(vr::READY), "sample {k}");
                moved |= out != x;
            }
            if k == 0 {
                assert!(m.predictor.state.h.iter().any(|h| *h != 0.0));
            }
        }
        assert!(moved, "predictions once ready");
    }

    /// The FMU state (including h, c) survives a serialise/deserialise round trip, and the
    /// copy continues bit-identically.
    #[test]
    fn fmu_state_round_trip_keeps_h_and_c() {
        let (mut m, mut v) =
            predictor_common::testing::instantiate::<LstmStream>(Some(&resources()), 2.0, &[])
                .unwrap();
        for k in 0..40 {
            let t = k as f64 * 0.1;
            let x = predictor_common::testing::test_motion(t);
            v.set_real(vr::HEAVE, x[0]);
            v.set_real(vr::PITCH, x[1]);
            m.do_step(&mut v, t, 0.1, &mut NoLog).unwrap();
        }
        // postcard: what fmi2_export's fmi2SerializeFMUstate uses.
        let bytes = postcard::to_stdvec(&m).unwrap();
        let mut back: LstmStreamFmu = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(back.predictor.state, m.predictor.state);
        let mut vb = v.clone();
        for k in 40..300 {
            let t = k as f64 * 0.1;
            let x = predictor_common::testing::test_motion(t);
            for (mm, vv) in [(&mut m, &mut v), (&mut back, &mut vb)] {
                vv.set_real(vr::HEAVE, x[0]);
                vv.set_real(vr::PITCH, x[1]);
                mm.do_step(vv, t, 0.1, &mut NoLog).unwrap();
            }
        }
        assert_eq!(v, vb);
    }

    /// On a held-out series (Hs 3 m Tp 12 s, a seed used by no Fig. 4 record) the streaming
    /// LSTM beats persistence by a wide margin at 3 s.
    #[test]
    fn beats_persistence_at_3_s_on_a_held_out_series() {
        use seakeeping::rao::RaoTable;
        use seakeeping::sea::SeaState;
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let s = seakeeping::synth::generate(&sea, &RaoTable::embedded_default(), 4242, 400.0, 0.1);
        let mut p = LstmStream::new(Arc::new(shipped()));
        let k = 30; // 3 s
        let (mut se, mut sp, mut n) = ([0.0; 2], [0.0; 2], 0usize);
        for t in 0..s.len() - k {
            p.push([s.heave_m[t], s.pitch_rad[t]]);
            if t < p.net.warmup {
                continue;
            }
            let (h, q) = p.trajectory();
            let truth = [s.heave_m[t + k], s.pitch_rad[t + k]];
            let pred = [h[k - 1], q[k - 1]];
            let pers = [s.heave_m[t], s.pitch_rad[t]];
            for c in 0..2 {
                se[c] += (pred[c] - truth[c]).powi(2);
                sp[c] += (pers[c] - truth[c]).powi(2);
            }
            n += 1;
        }
        assert!(n > 2000);
        for c in 0..2 {
            let ratio = (se[c] / sp[c]).sqrt();
            assert!(
                ratio < 0.5,
                "channel {c}: RMSE ratio to persistence {ratio}"
            );
        }
    }

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "predictor_lstm_stream_test_{}_{name}",
            std::process::id()
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn expect_error(dir: &Path, must_contain: &[&str]) {
        let ctx = InstantiateContext {
            instance_name: "t",
            resource_dir: Some(dir),
        };
        match LstmStream::load(&ctx) {
            Err(ModelError::Error(m)) => {
                for s in must_contain {
                    assert!(m.contains(s), "message {m:?} lacks {s:?}");
                }
            }
            other => panic!("expected ModelError::Error, got {:?}", other.map(|_| ())),
        }
    }

    #[test]
    fn missing_truncated_or_misshapen_weights_are_clear_errors() {
        expect_error(&tmp("missing"), &[WEIGHTS_FILE]);
        let d = tmp("truncated");
        let bytes = std::fs::read(resources().join(WEIGHTS_FILE)).unwrap();
        std::fs::write(d.join(WEIGHTS_FILE), &bytes[..bytes.len() / 2]).unwrap();
        expect_error(&d, &[WEIGHTS_FILE, "truncated"]);
        let net = shipped();
        let mut t = net.to_tensors();
        for (name, shape, data) in t.iter_mut() {
            if name == "fc2.weight" {
                shape[0] -= 1;
                data.truncate(shape.iter().product::<usize>());
            }
        }
        let d = tmp("shape");
        std::fs::write(
            d.join(WEIGHTS_FILE),
            net::serialize(&t, &net.metadata()).unwrap(),
        )
        .unwrap();
        let want = format!("[{}, {}]", 2 * net.horizon_steps, net.fc);
        expect_error(&d, &[WEIGHTS_FILE, "fc2.weight", &want]);
    }

    #[test]
    fn weights_round_trip() {
        let net = shipped();
        let again = StreamNet::from_bytes(&net.to_bytes().unwrap(), "round-trip").unwrap();
        assert_eq!(net, again);
    }

    #[test]
    fn wrong_sample_period_is_refused() {
        match predictor_common::testing::instantiate::<LstmStream>(
            Some(&resources()),
            1.0,
            &[(vr::SAMPLE_PERIOD, 0.05)],
        ) {
            Err(ModelError::Error(m)) => assert!(m.contains("sample_period"), "{m}"),
            other => panic!("accepted: {:?}", other.map(|_| ())),
        }
    }

    #[test]
    fn interpolation_brackets() {
        let t = [1.0, 2.0, 3.0];
        assert_eq!(interpolate(0.0, &t, 0.0, 0.1), 0.0);
        assert!((interpolate(0.0, &t, 0.05, 0.1) - 0.5).abs() < 1e-12);
        assert!((interpolate(0.0, &t, 0.25, 0.1) - 2.5).abs() < 1e-12);
        assert!((interpolate(0.0, &t, 0.3, 0.1) - 3.0).abs() < 1e-12);
    }
}

#[cfg(feature = "export")]
fmi2_export::export_fmu!(LstmStreamFmu);
