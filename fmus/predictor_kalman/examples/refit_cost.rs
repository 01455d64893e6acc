//! Cost of the Kalman predictor per sample with the preset (`spectrum` = 0), the Welch estimate
//! (1) and the fitted sea (2): noisy + Eq. 21 input of Hs 2.5 m / Tp 11 s, 2000 s at 0.1 s,
//! horizon 3 s, wall time of each `PredictorFmu::sample` from 900 s on; samples over 2 ms are
//! counted as refits.
//!
//! `cargo run --release -p predictor_kalman --example refit_cost`

use predictor_common::testing::{chain_settings, instantiate};
use predictor_common::{vr, InputChain};
use predictor_kalman::Kalman;
use predictor_wiener::chain::apply_chain;
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::generate;
use std::time::Instant;
fn main() {
    let rao = RaoTable::embedded_default();
    let s = generate(
        &SeaState {
            hs_m: 2.5,
            tp_s: 11.0,
            gamma: 3.3,
        },
        &rao,
        5151,
        2000.0,
        0.1,
    );
    let chain = InputChain {
        noise_std: [0.06, 0.002],
        eq21: true,
        omega_n: 0.8,
        target_filtered: false,
    };
    let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 9);
    let w = vr::FIRST_EXTRA;
    for sp in [0.0, 1.0, 2.0] {
        let mut e = vec![(w + 3, sp)];
        e.extend(chain_settings(&chain));
        let (mut m, _) = instantiate::<Kalman>(None, 3.0, &e).unwrap();
        let (mut t_all, mut t_refit, mut n_refit, mut n) = (0.0, 0.0, 0, 0);
        for (t, u) in inputs.iter().enumerate() {
            let t0 = Instant::now();
            let _ = m.sample(*u).unwrap();
            let dt = t0.elapsed().as_secs_f64();
            if t >= 9000 {
                t_all += dt;
                n += 1;
                if dt > 2e-3 {
                    t_refit += dt;
                    n_refit += 1;
                }
            }
        }
        let steady = (t_all - t_refit) / (n - n_refit) as f64;
        println!("spectrum {sp}: {n} samples from 900 s, {n_refit} refits, {:.1} ms per refit, {:.2} us per other sample, {:.1} us/sample on average (refit period 1200 samples: {:.1} us)",
            t_refit * 1e3 / n_refit.max(1) as f64, steady * 1e6, t_all * 1e6 / n as f64,
            (1200.0 * steady + t_refit / n_refit.max(1) as f64) / 1200.0 * 1e6);
    }
}
