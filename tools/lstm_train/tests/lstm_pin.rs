//! The shipped LSTM weights (`fmus/predictor_lstm/resources/lstm.safetensors`) against the
//! training framework and the test sea:
//! * the FMU's hand-written forward pass gives the numbers of candle's own `candle_nn::LSTM` +
//!   `candle_nn::Linear` (loaded from the same file by candle's safetensors reader, so the F16
//!   decoding is pinned too) and of the training graph (`lstm_train::lstm::CandleNet`);
//! * through the FMU (contract sampling at 0.1 s, 3 s horizon), the trained LSTM beats
//!   persistence by a wide margin on a short held-out stretch of the Hs 3 m / Tp 12 s test sea.

use candle_core::{DType, Device, IndexOp, Tensor};
use candle_nn::{Module, VarBuilder, RNN};
use lstm_train::lstm::{self, CandleNet};
use predictor_common::vr;
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::{Lstm, LstmNet, WEIGHTS_FILE};
use std::path::PathBuf;

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fmus/predictor_lstm/resources")
}

fn weights() -> (LstmNet, Vec<u8>) {
    let p = resources().join(WEIGHTS_FILE);
    let bytes = std::fs::read(&p).unwrap();
    (LstmNet::from_file(&p).unwrap(), bytes)
}

fn test_series() -> lstm::Series {
    lstm::series(&[lstm_train::data::test()], false).remove(0)
}

/// candle_nn's LSTM and Linear layers on `x` [B, n, 2] (normalised): [B, 2m].
fn candle_nn_forward(bytes: Vec<u8>, net: &LstmNet, x: &Tensor) -> Vec<Vec<f32>> {
    let dev = Device::Cpu;
    let vb = VarBuilder::from_buffered_safetensors(bytes, DType::F32, &dev).unwrap();
    let l = candle_nn::lstm(
        2,
        net.hidden,
        candle_nn::LSTMConfig::default(),
        vb.pp("lstm"),
    )
    .unwrap();
    let fc1 = candle_nn::linear(net.hidden, net.fc, vb.pp("fc1")).unwrap();
    let fc2 = candle_nn::linear(net.fc, net.fc, vb.pp("fc2")).unwrap();
    let fc3 = candle_nn::linear(net.fc, 2 * net.horizon_steps, vb.pp("fc3")).unwrap();
    let states = l.seq(x).unwrap();
    let h = states.last().unwrap().h();
    let a1 = fc1.forward(h).unwrap().relu().unwrap();
    let a2 = fc2.forward(&a1).unwrap().relu().unwrap();
    fc3.forward(&a2).unwrap().to_vec2::<f32>().unwrap()
}

/// Σ_j |W3_kj · a2_j| for each output k of the FMU's head on a window (SI samples).
fn last_layer_terms(net: &LstmNet, window: &[[f64; 2]]) -> Vec<f64> {
    let (mut h, mut c, mut g) = (
        vec![0.0; net.hidden],
        vec![0.0; net.hidden],
        vec![0.0; 4 * net.hidden],
    );
    for v in window {
        net.step(
            [v[0] / net.scale[0], v[1] / net.scale[1]],
            &mut h,
            &mut c,
            &mut g,
        );
    }
    let dense = |w: &[f32], b: &[f32], x: &[f64]| -> Vec<f64> {
        w.chunks_exact(x.len())
            .zip(b)
            .map(|(r, bv)| {
                (r.iter().zip(x).map(|(w, v)| *w as f64 * v).sum::<f64>() + *bv as f64).max(0.0)
            })
            .collect()
    };
    let a1 = dense(&net.fc1_w, &net.fc1_b, &h);
    let a2 = dense(&net.fc2_w, &net.fc2_b, &a1);
    net.fc3_w
        .chunks_exact(net.fc)
        .map(|r| r.iter().zip(&a2).map(|(w, v)| (*w as f64 * v).abs()).sum())
        .collect()
}

#[test]
fn fmu_forward_pass_equals_candle() {
    let (net, bytes) = weights();
    let s = test_series();
    let n = net.window;
    let ends = [n - 1, 4000, 9999, 17321];
    // Normalised windows [B, n, 2] as the training code builds them.
    let mut xv = Vec::new();
    for &t in &ends {
        for v in &s.input[t + 1 - n..=t] {
            xv.push((v[0] / net.scale[0]) as f32);
            xv.push((v[1] / net.scale[1]) as f32);
        }
    }
    let x = Tensor::from_vec(xv, (ends.len(), n, 2), &Device::Cpu).unwrap();
    let reference = candle_nn_forward(bytes, &net, &x);
    let training_graph = CandleNet::from_net(&net, &Device::Cpu)
        .unwrap()
        .forward(&x)
        .unwrap()
        .to_vec2::<f32>()
        .unwrap();
    for (b, &t) in ends.iter().enumerate() {
        // FMU: SI window in, SI trajectory out.
        let fmu = net.predict_trajectory(&s.input[t + 1 - n..=t]);
        let m = net.horizon_steps;
        let big = reference[b].iter().fold(0f32, |a, v| a.max(v.abs())) as f64;
        let terms = last_layer_terms(&net, &s.input[t + 1 - n..=t]);
        for k in 0..2 * m {
            // f32 rounding of candle's sums: relative to the output and to the magnitude of
            // the last layer's terms (a least-squares read-out of correlated features has terms
            // much larger than its output).
            let tol = 1e-5 * big + 1e-5 * terms[k];
            let sc = net.scale[k / m];
            let r = reference[b][k] as f64;
            let fmu_n = fmu[k] / sc;
            assert!(
                (fmu_n - r).abs() <= tol,
                "window ending {t}, output {k}: FMU {fmu_n} vs candle_nn {r} (tolerance {tol})"
            );
            let tg = training_graph[b][k] as f64;
            assert!(
                (tg - r).abs() <= tol,
                "window ending {t}, output {k}: training graph {tg} vs candle_nn {r}"
            );
        }
    }
    // Sanity: candle's layer sees the same first input sample.
    assert_eq!(
        x.i((0, 0, 0)).unwrap().to_scalar::<f32>().unwrap(),
        (s.input[0][0] / net.scale[0]) as f32
    );
}

/// nRMSE at 3 s of the LSTM FMU and of persistence on samples `from..to` of the test record.
fn heldout_nrmse(from: usize, to: usize) -> ([f64; 2], [f64; 2]) {
    let s = test_series();
    let x = &s.input[from..to];
    let (mut m, mut v) =
        predictor_common::testing::instantiate::<Lstm>(Some(&resources()), 3.0, &[]).unwrap();
    let k = 30; // 3 s at 0.1 s
    let mut preds: Vec<Option<[f64; 2]>> = Vec::with_capacity(x.len());
    for (i, u) in x.iter().enumerate() {
        v.set_real(vr::HEAVE, u[0]);
        v.set_real(vr::PITCH, u[1]);
        let t = i as f64 * 0.1;
        fmi2_export::Model::do_step(&mut m, &mut v, t, 0.1, &mut fmi2_export::NoLog).unwrap();
        preds.push(if v.boolean(vr::READY) {
            Some([v.real(vr::HEAVE_PRED), v.real(vr::PITCH_PRED)])
        } else {
            None
        });
    }
    let std = |c: usize| seakeeping::stats::std_dev(&x.iter().map(|u| u[c]).collect::<Vec<_>>());
    let (mut se, mut sp, mut n) = ([0.0; 2], [0.0; 2], 0usize);
    for i in 0..x.len() - k {
        if let Some(p) = preds[i] {
            for c in 0..2 {
                se[c] += (p[c] - x[i + k][c]).powi(2);
                sp[c] += (x[i][c] - x[i + k][c]).powi(2);
            }
            n += 1;
        }
    }
    let f = |a: [f64; 2]| [0, 1].map(|c| (a[c] / n as f64).sqrt() / std(c));
    (f(se), f(sp))
}

#[test]
fn beats_persistence_at_3_s_on_heldout_test_sea() {
    // 300 s of the test sea (never used in training): 250 samples of warm-up, then ~2700
    // predictions.
    let (lstm, persist) = heldout_nrmse(5000, 8000);
    eprintln!("held-out nRMSE at 3 s: LSTM {lstm:?}, persistence {persist:?}");
    for c in 0..2 {
        assert!(
            lstm[c] < 0.5 * persist[c],
            "channel {c}: LSTM nRMSE {} not well below persistence {}",
            lstm[c],
            persist[c]
        );
    }
}
