//! Accuracy of the noise-aware predictors on every input chain, as a ratio to the noise-aware
//! optimum (the 30 s finite-window linear predictor for that chain, from the true spectrum).
//!
//! `cargo run --release -p predictor_kalman --example chain_accuracy [-- --quick]`
//!
//! Seas: the test sea (Hs 3 m, Tp 12 s) with a seed no predictor was fitted on, Hs 2 m / Tp 10 s
//! (off the Fig. 4 grid) and Hs 4 m / Tp 14 s. Records of 2000 s at 0.1 s; chains: clean, raw
//! noisy samples and noisy + Eq. 21, noise 0.2 × the record's std per sample, and noisy + Eq. 21
//! with `target` = 1 (scored against the motion through Eq. 21 without the noise). Scored on
//! t = 900 … 1950 s (the estimated-spectrum variants hold 900 s of input before they are ready),
//! nRMSE = RMSE / STD of the clean signal (of the filtered one with `target` = 1), heave and pitch.
//! The Kalman predictor with the preset (`spectrum` = 0), the Welch-estimated (1) and the
//! fitted-sea (2) spectrum. The predictors run through their
//! FMU code (`PredictorFmu::sample`), one instance per horizon.

mod common;

use common::{noisy_chain, record, rms, run, std_dev, DT};
use predictor_common::{vr, InputChain, Persistence};
use predictor_kalman::Kalman;
use predictor_wiener::{chain::apply_chain, Wiener};
use seakeeping::rao::RaoTable;

const HORIZONS: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let rao = RaoTable::embedded_default();
    let seas: &[(f64, f64, u64, &str)] = if quick {
        &[(3.0, 12.0, 4242, "Hs 3 Tp 12 (test sea, new seed)")]
    } else {
        &[
            (3.0, 12.0, 4242, "Hs 3 Tp 12 (test sea, new seed)"),
            (2.0, 10.0, 4343, "Hs 2 Tp 10 (off the Fig. 4 grid)"),
            (4.0, 14.0, 4444, "Hs 4 Tp 14 (between grid states)"),
        ]
    };
    let horizons: &[f64] = if quick { &[0.5, 3.0] } else { &HORIZONS };
    let w = vr::FIRST_EXTRA;
    for &(hs, tp, seed, label) in seas {
        let s = record(&rao, hs, tp, seed);
        let truth = s.motion();
        let sd = rms(&truth);
        let noise = [0.2 * sd[0], 0.2 * sd[1]];
        let chains = [
            ("clean", InputChain::CLEAN),
            ("noisy", noisy_chain(noise, false)),
            ("noisy_eq21", noisy_chain(noise, true)),
            (
                "noisy_eq21, target 1",
                InputChain {
                    target_filtered: true,
                    ..noisy_chain(noise, true)
                },
            ),
        ];
        // The target 1 truth: the motion through the Eq. 21 filter without the noise.
        let filtered_truth = apply_chain(
            &s.heave_m,
            &s.pitch_rad,
            &noisy_chain([0.0; 2], true),
            DT,
            0,
        );
        println!(
            "\n## {label}: noise {:.4} m / {:.5} rad\n",
            noise[0], noise[1]
        );
        println!(
            "| chain | predictor | {} | µs/sample |",
            horizons
                .iter()
                .map(|h| format!("{h} s"))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        println!("|---|---|{}---|", "---|".repeat(horizons.len()));
        for (name, chain) in chains {
            let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, DT, seed + 7);
            let truth = if chain.predicts_filtered() {
                &filtered_truth
            } else {
                &truth
            };
            let scale = std_dev(truth);
            let preset_w = [(w, hs), (w + 1, tp), (w + 2, 3.3)];
            let est_w = [(w + 4, 1.0)];
            let preset_k = [(w, hs), (w + 1, tp), (w + 2, 3.3)];
            let est_k = [(w + 3, 1.0)];
            let sea_k = [(w + 3, 2.0)];
            let mut rows: Vec<(String, Vec<[f64; 2]>, f64)> = vec![];
            let mut add = |label: &str, f: &dyn Fn(f64) -> ([f64; 2], f64)| {
                let r: Vec<([f64; 2], f64)> = horizons.iter().map(|h| f(*h)).collect();
                let us = r.iter().map(|x| x.1).sum::<f64>() / r.len() as f64;
                rows.push((label.to_string(), r.into_iter().map(|x| x.0).collect(), us));
            };
            add("optimum (Wiener, true spectrum)", &|h| {
                run::<Wiener>(&preset_w, &chain, &inputs, truth, h, scale)
            });
            add("Wiener, estimated spectrum", &|h| {
                run::<Wiener>(&est_w, &chain, &inputs, truth, h, scale)
            });
            add("Kalman, true spectrum", &|h| {
                run::<Kalman>(&preset_k, &chain, &inputs, truth, h, scale)
            });
            add("Kalman, estimated spectrum", &|h| {
                run::<Kalman>(&est_k, &chain, &inputs, truth, h, scale)
            });
            add("Kalman, fitted sea", &|h| {
                run::<Kalman>(&sea_k, &chain, &inputs, truth, h, scale)
            });
            add("persistence", &|h| {
                run::<Persistence>(&[], &InputChain::CLEAN, &inputs, truth, h, scale)
            });
            let opt = rows[0].1.clone();
            for (label, r, us) in &rows {
                let cells: Vec<String> = r
                    .iter()
                    .zip(&opt)
                    .map(|(x, o)| {
                        format!(
                            "{:.3} / {:.3} ({:.2}× / {:.2}×)",
                            x[0],
                            x[1],
                            x[0] / o[0],
                            x[1] / o[1]
                        )
                    })
                    .collect();
                println!("| {name} | {label} | {} | {us:.1} |", cells.join(" | "));
            }
        }
    }
}
