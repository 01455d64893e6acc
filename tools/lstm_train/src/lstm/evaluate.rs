//! The windowed network on the test sea: nRMSE of the FMU forward pass and of persistence, the
//! F16 rounding of the stored file, and the printed table.

use super::series::{window_ends, Series};
use crate::data::DT_S;
use anyhow::Result;
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::net::{self, LstmNet};
use std::time::Instant;

/// Horizons of the evaluation [s].
pub const EVAL_HORIZONS_S: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];

/// nRMSE (RMSE / STD of the clean target record) of `net` and of persistence on `s`, at
/// [`EVAL_HORIZONS_S`], over window ends every `stride` samples: `[net, persistence]`, each
/// `[horizon][heave, pitch]`.
pub fn evaluate(net: &LstmNet, s: &Series, stride: usize) -> [[[f64; 2]; 6]; 2] {
    let (n, m) = (net.window, net.horizon_steps);
    let sd = [
        seakeeping::stats::std_dev(&s.target.iter().map(|v| v[0]).collect::<Vec<_>>()),
        seakeeping::stats::std_dev(&s.target.iter().map(|v| v[1]).collect::<Vec<_>>()),
    ];
    let ks: Vec<usize> = EVAL_HORIZONS_S
        .iter()
        .map(|h| (h / DT_S).round() as usize)
        .collect();
    let mut se = [[[0.0; 2]; 6]; 2];
    let mut cnt = 0usize;
    for t in window_ends(s.input.len(), n, m).step_by(stride.max(1)) {
        let traj = net.predict_trajectory(&s.input[t + 1 - n..=t]);
        for (j, &k) in ks.iter().enumerate() {
            if k == 0 || k > m {
                continue;
            }
            for c in 0..2 {
                let truth = s.target[t + k][c];
                let e = traj[c * m + k - 1] - truth;
                let p = s.input[t][c] - truth;
                se[0][j][c] += e * e;
                se[1][j][c] += p * p;
            }
        }
        cnt += 1;
    }
    let mut out = [[[0.0; 2]; 6]; 2];
    for a in 0..2 {
        for j in 0..6 {
            for c in 0..2 {
                out[a][j][c] = (se[a][j][c] / cnt.max(1) as f64).sqrt() / sd[c];
            }
        }
    }
    out
}

/// Round the weights to F16 as the file stores them (serialise and read back).
pub fn as_stored(net: &LstmNet) -> Result<(LstmNet, Vec<u8>)> {
    let bytes = net::serialize(&net.to_tensors(), &net.metadata(), safetensors::Dtype::F16)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let back = LstmNet::from_bytes(&bytes, "in-memory").map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok((back, bytes))
}

/// Print an evaluation table.
pub fn print_eval(name: &str, ev: &[[[f64; 2]; 6]; 2]) {
    println!("{name}: test nRMSE (RMSE / STD), heave | pitch");
    println!("horizon_s  lstm_heave  persist_heave  lstm_pitch  persist_pitch");
    for (j, h) in EVAL_HORIZONS_S.iter().enumerate() {
        println!(
            "{h:9.1}  {:10.4}  {:13.4}  {:10.4}  {:13.4}",
            ev[0][j][0], ev[1][j][0], ev[0][j][1], ev[1][j][1]
        );
    }
}

/// Evaluate `net` on `test` every 5 samples, print the inference time and the nRMSE table.
pub fn report_eval(net: &LstmNet, test: &Series) {
    let t_ev = Instant::now();
    let ev = evaluate(net, test, 5);
    let n_pred = window_ends(test.input.len(), net.window, net.horizon_steps)
        .step_by(5)
        .count();
    println!(
        "inference (FMU forward pass, 1 thread): {:.2} ms per prediction over {n_pred} windows",
        1e3 * t_ev.elapsed().as_secs_f64() / n_pred as f64
    );
    print_eval(&test.label, &ev);
}
