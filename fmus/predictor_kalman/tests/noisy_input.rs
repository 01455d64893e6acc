//! On a short record of the test sea through the sensor's own noise and Eq. 21 code, the Kalman
//! predictor beats persistence by far and comes close to the noise-aware optimum's theoretical
//! error (the 30 s finite-window linear predictor for the same chain, `predictor_wiener`).

use predictor_common::testing::{chain_rmse, instantiate};
use predictor_common::{InputChain, Persistence, Predictor};
use predictor_kalman::Kalman;
use predictor_wiener::chain::apply_chain;
use predictor_wiener::{wiener_weights_chain, ResponseSpectrum};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::generate;

/// Samples before the error is counted.
const WARMUP: usize = 600;

#[test]
fn beats_persistence_on_noisy_filtered_input() {
    let sea = SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: 3.3,
    };
    let rao = RaoTable::embedded_default();
    let s = generate(&sea, &rao, 9001, 700.0, 0.1);
    let truth = s.motion();
    let chain = InputChain {
        noise_std: [0.063, 0.00239],
        eq21: true,
        omega_n: 0.8,
        target_filtered: false,
    };
    let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 77);
    let rs = ResponseSpectrum::new(&sea, &rao);
    for h in [1.0, 3.0] {
        let kal = chain_rmse::<Kalman>(&chain, &inputs, &truth, h, WARMUP);
        let per = chain_rmse::<Persistence>(&InputChain::CLEAN, &inputs, &truth, h, WARMUP);
        let opt = wiener_weights_chain(&rs, &chain, 300, 0.1, h, true)
            .unwrap()
            .error_std;
        for a in 0..2 {
            assert!(
                kal[a] < 0.3 * per[a],
                "h {h} ch {a}: Kalman {} vs persistence {}",
                kal[a],
                per[a]
            );
            assert!(
                kal[a] < 1.3 * opt[a],
                "h {h} ch {a}: Kalman {} vs optimum {}",
                kal[a],
                opt[a]
            );
        }
    }
}

/// A parameter outside what the model offers is refused at initialization, naming it.
#[test]
fn bad_stages_is_refused_naming_it() {
    let stages = predictor_common::vr::FIRST_EXTRA
        + Kalman::extra_parameters()
            .iter()
            .position(|p| p.name == "stages")
            .unwrap() as u32;
    match instantiate::<Kalman>(None, 1.0, &[(stages, 1.5)]) {
        Err(fmi2_export::ModelError::Error(m)) => assert!(m.contains("stages"), "{m}"),
        other => panic!("accepted: {:?}", other.map(|_| ())),
    }
}
