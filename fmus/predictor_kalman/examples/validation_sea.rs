//! The validation sea of the estimated spectra's settings: Hs 2.5 m / Tp 11 s, γ 3.3, seeds 5151
//! and 5252 (none of `chain_accuracy`'s seas), raw noisy and noisy + Eq. 21 input as there. Per
//! seed, chain and Kalman variant the largest ratio to the noise-aware optimum over 0.5–5 s
//! and both channels, then the ratios (heave / pitch) per horizon.
//!
//! `cargo run --release -p predictor_kalman --example validation_sea -- v "true sea:0=2.5,1=11,2=3.3" "welch:3=1" "fitted:3=2"`
//! (the first argument: `v` the validation sea, `e` `chain_accuracy`'s three seas; then
//! `label:k=value,...`, k the index of the parameter after the contract's).

use predictor_common::testing::{chain_settings, instantiate};
use predictor_common::{vr, InputChain, Predictor};
use predictor_kalman::Kalman;
use predictor_wiener::{chain::apply_chain, Wiener};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::generate;
use std::time::Instant;
const DT: f64 = 0.1;
const FIRST: usize = 9000;
fn run<P: Predictor>(
    extra: &[(u32, f64)],
    chain: &InputChain,
    inputs: &[[f64; 2]],
    truth: &[[f64; 2]],
    h: f64,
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
    let sd = [0, 1].map(|a| {
        let v: Vec<f64> = truth.iter().map(|x| x[a]).collect();
        let mu = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    });
    ([0, 1].map(|a| (se[a] / n).sqrt() / sd[a]), us)
}
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seaspec = &args[0]; // e.g. "v" or "e" or "ve"
    let variants: Vec<(String, Vec<(u32, f64)>)> = args[1..]
        .iter()
        .map(|a| {
            let (l, r) = a.split_once(':').unwrap();
            (
                l.to_string(),
                r.split(',')
                    .filter(|x| !x.is_empty())
                    .map(|kv| {
                        let (k, v) = kv.split_once('=').unwrap();
                        (
                            vr::FIRST_EXTRA + k.parse::<u32>().unwrap(),
                            v.parse::<f64>().unwrap(),
                        )
                    })
                    .collect(),
            )
        })
        .collect();
    let rao = RaoTable::embedded_default();
    let mut seas = vec![];
    if seaspec.contains('v') {
        seas.push((2.5, 11.0, 5151u64));
        seas.push((2.5, 11.0, 5252u64));
    }
    if seaspec.contains('e') {
        seas.push((3.0, 12.0, 4242));
        seas.push((2.0, 10.0, 4343));
        seas.push((4.0, 14.0, 4444));
    }
    let hz = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
    let w = vr::FIRST_EXTRA;
    for (hs, tp, seed) in seas {
        let s = generate(
            &SeaState {
                hs_m: hs,
                tp_s: tp,
                gamma: 3.3,
            },
            &rao,
            seed,
            2000.0,
            DT,
        );
        let truth: Vec<[f64; 2]> = s
            .heave_m
            .iter()
            .zip(&s.pitch_rad)
            .map(|(a, b)| [*a, *b])
            .collect();
        let sd = [0, 1]
            .map(|a| (truth.iter().map(|x| x[a] * x[a]).sum::<f64>() / truth.len() as f64).sqrt());
        let noise = [0.2 * sd[0], 0.2 * sd[1]];
        for eq21 in [false, true] {
            let chain = InputChain {
                noise_std: noise,
                eq21,
                omega_n: 0.8,
                target_filtered: false,
            };
            let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, DT, seed + 7);
            let opt: Vec<[f64; 2]> = hz
                .iter()
                .map(|h| {
                    run::<Wiener>(
                        &[(w, hs), (w + 1, tp), (w + 2, 3.3)],
                        &chain,
                        &inputs,
                        &truth,
                        *h,
                    )
                    .0
                })
                .collect();
            for (label, ex) in &variants {
                let t0 = Instant::now();
                let r: Vec<([f64; 2], f64)> = hz
                    .iter()
                    .map(|h| run::<Kalman>(ex, &chain, &inputs, &truth, *h))
                    .collect();
                let el = t0.elapsed().as_secs_f64();
                let rat: Vec<[f64; 2]> = r
                    .iter()
                    .zip(&opt)
                    .map(|(x, o)| [x.0[0] / o[0], x.0[1] / o[1]])
                    .collect();
                let mx = rat.iter().fold(0.0f64, |m, x| m.max(x[0]).max(x[1]));
                println!("Hs {hs} Tp {tp} seed {seed} {} {label:>12}: max {mx:.3} | {} | {:.1} us/sample", if eq21 {"eq21 "} else {"noisy"},
                    rat.iter().map(|x| format!("{:.2}/{:.2}", x[0], x[1])).collect::<Vec<_>>().join(" "), el * 1e6 / (6.0 * inputs.len() as f64));
            }
        }
    }
}
