//! On a short record of the test sea through the sensor's own noise and Eq. 21 code, the Kalman
//! predictor beats persistence by far and comes close to the noise-aware optimum's theoretical
//! error (the 30 s finite-window linear predictor for the same chain, `predictor_wiener`).

use predictor_common::testing::{chain_rmse, chain_settings, instantiate};
use predictor_common::{InputChain, Persistence, Predictor};
use predictor_kalman::Kalman;
use predictor_wiener::chain::{apply_chain, FilteredTargetRecord};
use predictor_wiener::{wiener_weights_chain, ResponseSpectrum, Wiener};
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

/// With `target` = 1 the Kalman predictor estimates the motion through the Eq. 21 filter without
/// the noise (the paper's network target): at 3 s it beats persistence against that target, comes
/// within 1.15× of the noise-aware Wiener predictor for the same chain and target, and is far
/// better than its own prediction of the true motion scored against the filtered one.
#[test]
fn predicts_the_filtered_motion_when_its_target_says_so() {
    let r = FilteredTargetRecord::test_sea(9003, 1500.0, 79);
    let h = 3.0;
    let kal = chain_rmse::<Kalman>(&r.filtered_target, &r.inputs, &r.filtered_truth, h, WARMUP);
    let wie = chain_rmse::<Wiener>(&r.filtered_target, &r.inputs, &r.filtered_truth, h, WARMUP);
    let motion = chain_rmse::<Kalman>(&r.motion_target, &r.inputs, &r.filtered_truth, h, WARMUP);
    let per =
        chain_rmse::<Persistence>(&InputChain::CLEAN, &r.inputs, &r.filtered_truth, h, WARMUP);
    for a in 0..2 {
        assert!(
            kal[a] < per[a],
            "ch {a}: Kalman {} vs persistence {}",
            kal[a],
            per[a]
        );
        assert!(
            kal[a] < 1.15 * wie[a],
            "ch {a}: Kalman {} vs Wiener {}",
            kal[a],
            wie[a]
        );
        assert!(
            kal[a] < 0.5 * motion[a],
            "ch {a}: Kalman {} vs its motion-target prediction {}",
            kal[a],
            motion[a]
        );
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

/// `spectrum` takes 0, 1 or 2: 3 is refused at initialization, naming it.
#[test]
fn spectrum_beyond_the_fitted_sea_is_refused_naming_it() {
    let spectrum = predictor_common::vr::FIRST_EXTRA
        + Kalman::extra_parameters()
            .iter()
            .position(|p| p.name == "spectrum")
            .unwrap() as u32;
    match instantiate::<Kalman>(None, 1.0, &[(spectrum, 3.0)]) {
        Err(fmi2_export::ModelError::Error(m)) => assert!(m.contains("spectrum"), "{m}"),
        other => panic!("accepted: {:?}", other.map(|_| ())),
    }
    assert!(instantiate::<Kalman>(None, 1.0, &[(spectrum, 2.0)]).is_ok());
}

/// The filtered target has the sensor's timing (the value at t_k holds the motion up to
/// k − 1, `apply_chain`): on noise-free Eq. 21 input the prediction of the filtered motion
/// 0.5 s ahead is near exact against that sequence, and a sample off either way is far worse.
#[test]
fn filtered_target_keeps_the_sensor_timing() {
    let sea = SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: 3.3,
    };
    let rao = RaoTable::embedded_default();
    let s = generate(&sea, &rao, 9004, 300.0, 0.1);
    let chain = InputChain {
        noise_std: [0.0; 2],
        eq21: true,
        omega_n: 0.8,
        target_filtered: true,
    };
    let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 0);
    let truth = inputs.clone();
    let later: Vec<[f64; 2]> = truth.iter().skip(1).copied().collect();
    let earlier: Vec<[f64; 2]> = std::iter::once(truth[0])
        .chain(truth.iter().copied())
        .collect();
    let h = 0.5;
    let on = chain_rmse::<Kalman>(&chain, &inputs, &truth, h, WARMUP);
    let late = chain_rmse::<Kalman>(&chain, &inputs, &later, h, WARMUP);
    let early = chain_rmse::<Kalman>(&chain, &inputs, &earlier, h, WARMUP);
    for a in 0..2 {
        assert!(
            on[a] < 0.1 * late[a] && on[a] < 0.1 * early[a],
            "ch {a}: {} on the sensor's timing, {} a sample later, {} a sample earlier",
            on[a],
            late[a],
            early[a]
        );
    }
}

/// Prediction RMSE at horizon `h_s` of the Kalman predictor with the estimated spectrum
/// (`spectrum` = 1), scored once it is ready.
fn estimated_rmse(
    chain: &InputChain,
    inputs: &[[f64; 2]],
    truth: &[[f64; 2]],
    h_s: f64,
) -> [f64; 2] {
    source_rmse(1.0, chain, inputs, truth, h_s)
}

/// Prediction RMSE at horizon `h_s` of the Kalman predictor with the spectrum source
/// `spectrum` (1 Welch, 2 the fitted sea), scored once it is ready.
fn source_rmse(
    spectrum_value: f64,
    chain: &InputChain,
    inputs: &[[f64; 2]],
    truth: &[[f64; 2]],
    h_s: f64,
) -> [f64; 2] {
    let spectrum = predictor_common::vr::FIRST_EXTRA
        + Kalman::extra_parameters()
            .iter()
            .position(|p| p.name == "spectrum")
            .unwrap() as u32;
    let mut extra = vec![(spectrum, spectrum_value)];
    extra.extend(chain_settings(chain));
    let (mut m, _) = instantiate::<Kalman>(None, h_s, &extra).unwrap();
    let k = (h_s / 0.1f64).round() as usize;
    let (mut se, mut n) = ([0.0; 2], 0.0);
    for (t, u) in inputs.iter().enumerate() {
        let (p, ready) = m.sample(*u).unwrap();
        if let (true, Some(x)) = (ready, truth.get(t + k)) {
            for a in 0..2 {
                se[a] += (p[a] - x[a]).powi(2);
            }
            n += 1.0;
        }
    }
    assert!(n > 1000.0, "{n} samples scored");
    se.map(|s| (s / n).sqrt())
}

/// With the spectrum estimated from the input, `target` = 1 still predicts the filtered motion:
/// far better against it than the true-motion prediction, and close to the Wiener predictor
/// that knows the true spectrum.
#[test]
fn predicts_the_filtered_motion_with_the_estimated_spectrum() {
    let r = FilteredTargetRecord::test_sea(9005, 1500.0, 81);
    let h = 3.0;
    let kal = estimated_rmse(&r.filtered_target, &r.inputs, &r.filtered_truth, h);
    let motion = estimated_rmse(&r.motion_target, &r.inputs, &r.filtered_truth, h);
    let rs = ResponseSpectrum::new(&r.sea, &r.rao);
    let opt = wiener_weights_chain(&rs, &r.filtered_target, 300, 0.1, h, true)
        .unwrap()
        .error_std;
    for a in 0..2 {
        assert!(
            kal[a] < 0.5 * motion[a] && kal[a] < 1.4 * opt[a],
            "ch {a}: {} vs the motion-target prediction {} and the optimum {}",
            kal[a],
            motion[a],
            opt[a]
        );
    }
}

/// With the sea fitted to the input (`spectrum` = 2), on noisy, filtered input of a sea it was
/// not told, the prediction 2 s ahead beats persistence by far, comes within 1.1× of the
/// noise-aware optimum (the Wiener predictor with the true spectrum, scored on the same
/// samples) and is no worse than with the Welch estimate (`spectrum` = 1).
#[test]
fn fitted_sea_comes_near_the_optimum_on_noisy_filtered_input() {
    let sea = SeaState {
        hs_m: 2.5,
        tp_s: 11.0,
        gamma: 3.3,
    };
    let rao = RaoTable::embedded_default();
    let s = generate(&sea, &rao, 9007, 1500.0, 0.1);
    let truth = s.motion();
    let chain = InputChain {
        noise_std: [0.05, 0.002],
        eq21: true,
        omega_n: 0.8,
        target_filtered: false,
    };
    let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 83);
    let h = 2.0;
    let fitted = source_rmse(2.0, &chain, &inputs, &truth, h);
    let welch = source_rmse(1.0, &chain, &inputs, &truth, h);
    // Scored from the same sample as the estimated variants (ready after 900 s).
    let ready = 9000;
    let per = chain_rmse::<Persistence>(&InputChain::CLEAN, &inputs, &truth, h, ready);
    let w = predictor_common::vr::FIRST_EXTRA;
    let mut extra = vec![(w, sea.hs_m), (w + 1, sea.tp_s), (w + 2, sea.gamma)];
    extra.extend(chain_settings(&chain));
    let (mut opt_fmu, _) = instantiate::<Wiener>(None, h, &extra).unwrap();
    let k = (h / 0.1f64).round() as usize;
    let (mut se, mut n) = ([0.0; 2], 0.0);
    for (t, u) in inputs.iter().enumerate() {
        let (p, _) = opt_fmu.sample(*u).unwrap();
        if let (true, Some(x)) = (t >= ready, truth.get(t + k)) {
            for a in 0..2 {
                se[a] += (p[a] - x[a]).powi(2);
            }
            n += 1.0;
        }
    }
    let opt = se.map(|v| (v / n).sqrt());
    for a in 0..2 {
        assert!(
            fitted[a] < 0.3 * per[a] && fitted[a] < 1.1 * opt[a] && fitted[a] <= welch[a],
            "ch {a}: fitted sea {} vs persistence {}, optimum {}, Welch {}",
            fitted[a],
            per[a],
            opt[a],
            welch[a]
        );
    }
}
