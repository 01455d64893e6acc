//! What the accuracy examples share: the records (JONSWAP seas at 0.1 s), the noisy input
//! chains and the scoring of a predictor through its FMU code on t = 900 … 1950 s.

// Not every example uses every item.
#![allow(dead_code)]

use predictor_common::testing::{chain_settings, instantiate};
use predictor_common::{InputChain, Predictor};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::{generate, BargeSeries};
use std::time::Instant;

/// Sample period [s].
pub const DT: f64 = 0.1;
/// First sample scored (the estimated-spectrum variants hold 900 s of input before they are
/// ready).
pub const FIRST: usize = 9000;

/// 2000 s of the JONSWAP sea Hs `hs` m, Tp `tp` s, γ 3.3 through `rao`, synthesis seed `seed`.
pub fn record(rao: &RaoTable, hs: f64, tp: f64, seed: u64) -> BargeSeries {
    let sea = SeaState {
        hs_m: hs,
        tp_s: tp,
        gamma: 3.3,
    };
    generate(&sea, rao, seed, 2000.0, DT)
}

/// Root mean square of each channel of `truth` (about 0).
pub fn rms(truth: &[[f64; 2]]) -> [f64; 2] {
    [0, 1].map(|a| (truth.iter().map(|x| x[a] * x[a]).sum::<f64>() / truth.len() as f64).sqrt())
}

/// Noise `noise` per sample, raw (`eq21` false) or through Eq. 21 at ω_n = 0.8 rad/s, with
/// `target` = 0.
pub fn noisy_chain(noise: [f64; 2], eq21: bool) -> InputChain {
    InputChain {
        noise_std: noise,
        eq21,
        omega_n: 0.8,
        target_filtered: false,
    }
}

/// STD of each channel of `truth` (about its mean).
pub fn std_dev(truth: &[[f64; 2]]) -> [f64; 2] {
    [0, 1].map(|a| {
        let v: Vec<f64> = truth.iter().map(|x| x[a]).collect();
        let mu = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    })
}

/// RMSE per channel of `P` (parameters `extra` after the contract's, then `chain`'s settings)
/// predicting `h` s ahead on `inputs`, against `truth`, scored from [`FIRST`] to 5 s before the
/// end, divided by `scale` (per channel); and the µs per sample.
pub fn run<P: Predictor>(
    extra: &[(u32, f64)],
    chain: &InputChain,
    inputs: &[[f64; 2]],
    truth: &[[f64; 2]],
    h: f64,
    scale: [f64; 2],
) -> ([f64; 2], f64) {
    let mut e = extra.to_vec();
    e.extend(chain_settings(chain));
    let (mut m, _) = instantiate::<P>(None, h, &e).expect("instantiate");
    let k = (h / DT).round() as usize;
    let (mut se, mut n) = ([0.0; 2], 0.0);
    let t0 = Instant::now();
    for (t, u) in inputs.iter().enumerate() {
        let (p, _) = m.sample(*u).expect("sample");
        if t >= FIRST && t + k < truth.len() && t + 50 < truth.len() {
            for a in 0..2 {
                se[a] += (p[a] - truth[t + k][a]).powi(2);
            }
            n += 1.0;
        }
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / inputs.len() as f64;
    ([0, 1].map(|a| (se[a] / n).sqrt() / scale[a]), us)
}
