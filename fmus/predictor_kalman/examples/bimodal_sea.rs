//! The estimated spectra on a sea that is no JONSWAP: swell Hs 2 m / Tp 16 s plus wind sea
//! Hs 2 m / Tp 8 s (both γ 3.3, independent seeds, their motions added), 2000 s at 0.1 s, noise
//! 0.2 × the record's STD, raw and through Eq. 21. The Kalman predictor with the Welch estimate
//! (`spectrum` = 1) and with the fitted JONSWAP sea (`spectrum` = 2), scored 900–1950 s, as a
//! ratio to the theoretical error of the Wiener predictor with the true two-peaked spectrum.
//!
//! `cargo run --release -p predictor_kalman --example bimodal_sea`

mod common;

use common::{noisy_chain, rms, run, DT};
use predictor_common::vr;
use predictor_kalman::Kalman;
use predictor_wiener::{chain::apply_chain, wiener_weights_chain, ResponseSpectrum};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::generate;

fn main() {
    let rao = RaoTable::embedded_default();
    let a = SeaState {
        hs_m: 2.0,
        tp_s: 16.0,
        gamma: 3.3,
    };
    let b = SeaState {
        hs_m: 2.0,
        tp_s: 8.0,
        gamma: 3.3,
    };
    let sa = generate(&a, &rao, 6161, 2000.0, DT);
    let sb = generate(&b, &rao, 6262, 2000.0, DT);
    let heave: Vec<f64> = sa
        .heave_m
        .iter()
        .zip(&sb.heave_m)
        .map(|(x, y)| x + y)
        .collect();
    let pitch: Vec<f64> = sa
        .pitch_rad
        .iter()
        .zip(&sb.pitch_rad)
        .map(|(x, y)| x + y)
        .collect();
    let ra = ResponseSpectrum::new(&a, &rao);
    let rb = ResponseSpectrum::new(&b, &rao);
    let prod: [Vec<(f64, f64)>; 3] = [(0, 0), (0, 1), (1, 1)].map(|(i, j)| {
        (0..ra.omega().len())
            .map(|k| {
                let (p, q) = (ra.product(i, j, k), rb.product(i, j, k));
                (p.0 + q.0, p.1 + q.1)
            })
            .collect()
    });
    let rs = ResponseSpectrum::from_products(ra.omega().to_vec(), prod);
    let truth: Vec<[f64; 2]> = heave.iter().zip(&pitch).map(|(a, b)| [*a, *b]).collect();
    let sd = rms(&truth);
    let noise = [0.2 * sd[0], 0.2 * sd[1]];
    let w = vr::FIRST_EXTRA;
    for eq21 in [false, true] {
        let chain = noisy_chain(noise, eq21);
        let inputs = apply_chain(&heave, &pitch, &chain, DT, 6363);
        for h in [1.0, 3.0, 5.0] {
            let opt = wiener_weights_chain(&rs, &chain, 300, DT, h, true)
                .unwrap()
                .error_std;
            let mut line = format!(
                "bimodal eq21 {eq21} h {h}: optimum {:.3}/{:.3}",
                opt[0] / sd[0],
                opt[1] / sd[1]
            );
            for (label, sp) in [("welch", 1.0), ("fitted", 2.0)] {
                let (r, _) = run::<Kalman>(&[(w + 3, sp)], &chain, &inputs, &truth, h, opt);
                line += &format!(" | {label} {:.2}x/{:.2}x", r[0], r[1]);
            }
            println!("{line}");
        }
    }
}
