//! The noise-aware Wiener predictor on noisy input (the sensor's own noise and Eq. 21 code):
//! its empirical error matches its theoretical error (so the covariances of the chain are
//! right), it beats persistence, and the clean-input weights it replaces do far worse.

use predictor_common::testing::chain_rmse;
use predictor_common::{InputChain, Persistence};
use predictor_wiener::chain::{apply_chain, FilteredTargetRecord};
use predictor_wiener::{wiener_weights_chain, ResponseSpectrum, Wiener};
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use seakeeping::synth::generate;

/// Samples before the error is counted.
const WARMUP: usize = 300;

#[test]
fn beats_persistence_and_matches_its_theory_on_noisy_input() {
    let sea = SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: 3.3,
    };
    let rao = RaoTable::embedded_default();
    let s = generate(&sea, &rao, 9002, 1500.0, 0.1);
    let truth = s.motion();
    let rs = ResponseSpectrum::new(&sea, &rao);
    for eq21 in [false, true] {
        let chain = InputChain {
            noise_std: [0.063, 0.00239],
            eq21,
            omega_n: 0.8,
            target_filtered: false,
        };
        let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 78);
        let h = 2.0;
        let wie = chain_rmse::<Wiener>(&chain, &inputs, &truth, h, WARMUP);
        let clean_weights = chain_rmse::<Wiener>(&InputChain::CLEAN, &inputs, &truth, h, WARMUP);
        let per = chain_rmse::<Persistence>(&InputChain::CLEAN, &inputs, &truth, h, WARMUP);
        let theory = wiener_weights_chain(&rs, &chain, 300, 0.1, h, true)
            .unwrap()
            .error_std;
        for a in 0..2 {
            assert!(
                wie[a] < 0.3 * per[a],
                "eq21 {eq21} ch {a}: {} vs persistence {}",
                wie[a],
                per[a]
            );
            assert!(
                (wie[a] / theory[a] - 1.0).abs() < 0.15,
                "eq21 {eq21} ch {a}: empirical {} vs theory {}",
                wie[a],
                theory[a]
            );
            assert!(
                wie[a] < 0.5 * clean_weights[a],
                "eq21 {eq21} ch {a}: {} vs clean-input weights {}",
                wie[a],
                clean_weights[a]
            );
        }
    }
}

/// With `target` = 1 the predictor estimates the motion through the Eq. 21 filter (the noise-free
/// chain output), to its own theoretical error, and far better than the weights for the true
/// motion do at that target.
#[test]
fn predicts_the_filtered_motion_when_its_target_says_so() {
    let r = FilteredTargetRecord::test_sea(9003, 1500.0, 79);
    let rs = ResponseSpectrum::new(&r.sea, &r.rao);
    let h = 3.0;
    let wie = chain_rmse::<Wiener>(&r.filtered_target, &r.inputs, &r.filtered_truth, h, WARMUP);
    let motion = chain_rmse::<Wiener>(&r.motion_target, &r.inputs, &r.filtered_truth, h, WARMUP);
    let per =
        chain_rmse::<Persistence>(&InputChain::CLEAN, &r.inputs, &r.filtered_truth, h, WARMUP);
    let theory = wiener_weights_chain(&rs, &r.filtered_target, 300, 0.1, h, true)
        .unwrap()
        .error_std;
    for a in 0..2 {
        assert!(
            (wie[a] / theory[a] - 1.0).abs() < 0.15,
            "ch {a}: empirical {} vs theory {}",
            wie[a],
            theory[a]
        );
        assert!(
            wie[a] < 0.5 * motion[a] && wie[a] < 0.3 * per[a],
            "ch {a}: {} vs motion-target weights {} and persistence {}",
            wie[a],
            motion[a],
            per[a]
        );
    }
}
