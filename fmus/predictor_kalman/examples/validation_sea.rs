//! The validation sea of the estimated spectra's settings: Hs 2.5 m / Tp 11 s, γ 3.3, seeds 5151
//! and 5252 (none of `chain_accuracy`'s seas), raw noisy and noisy + Eq. 21 input as there. Per
//! seed, chain and Kalman variant the largest ratio to the noise-aware optimum over 0.5–5 s
//! and both channels, then the ratios (heave / pitch) per horizon.
//!
//! `cargo run --release -p predictor_kalman --example validation_sea -- v "true sea:0=2.5,1=11,2=3.3" "welch:3=1" "fitted:3=2"`
//! (the first argument: `v` the validation sea, `e` `chain_accuracy`'s three seas; then
//! `label:k=value,...`, k the index of the parameter after the contract's).

mod common;

use common::{noisy_chain, record, rms, run, std_dev, DT};
use predictor_common::vr;
use predictor_kalman::Kalman;
use predictor_wiener::{chain::apply_chain, Wiener};
use seakeeping::rao::RaoTable;
use std::time::Instant;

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
        let s = record(&rao, hs, tp, seed);
        let truth = s.motion();
        let sd = rms(&truth);
        let scale = std_dev(&truth);
        let noise = [0.2 * sd[0], 0.2 * sd[1]];
        for eq21 in [false, true] {
            let chain = noisy_chain(noise, eq21);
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
                        scale,
                    )
                    .0
                })
                .collect();
            for (label, ex) in &variants {
                let t0 = Instant::now();
                let r: Vec<([f64; 2], f64)> = hz
                    .iter()
                    .map(|h| run::<Kalman>(ex, &chain, &inputs, &truth, *h, scale))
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
