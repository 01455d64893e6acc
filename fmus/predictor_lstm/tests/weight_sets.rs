//! Each shipped weight set is chosen by the input chain the contract declares, and a chain the
//! sets were not fitted for is refused at initialization, naming the parameter.

use fmi2_export::{Model, ModelError, NoLog};
use predictor_common::testing::{chain_settings, check_refuses_chain, instantiate, test_motion};
use predictor_common::weights::{set_file, SET_TAGS};
use predictor_common::{vr, InputChain};
use predictor_lstm::{Lstm as LstmStream, WEIGHTS_STEM};
use std::path::PathBuf;

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

/// The sensor defaults (0.2 × the test-sea std per 0.1 s sample; Eq. 21 at 0.8 rad/s).
fn chain(tag: &str) -> InputChain {
    let noisy = [0.063, 2.39e-3];
    match tag {
        "clean" => InputChain::CLEAN,
        "noisy" => InputChain {
            noise_std: noisy,
            eq21: false,
            omega_n: 0.8,
        },
        _ => InputChain {
            noise_std: noisy,
            eq21: true,
            omega_n: 0.8,
        },
    }
}

/// Run 300 samples of the test motion through the FMU configured for `c`; the prediction
/// and the chain tag of the set in use.
fn run(c: &InputChain) -> (f64, String) {
    let (mut m, mut v) =
        instantiate::<LstmStream>(Some(&resources()), 2.0, &chain_settings(c)).unwrap();
    for k in 0..300 {
        let t = k as f64 * 0.1;
        let x = test_motion(t);
        v.set_real(vr::HEAVE, x[0]);
        v.set_real(vr::PITCH, x[1]);
        m.do_step(&mut v, t, 0.1, &mut NoLog).unwrap();
    }
    let used = m
        .predictor
        .sets
        .iter()
        .find(|s| std::sync::Arc::ptr_eq(&s.1, &m.predictor.net))
        .map(|s| s.0.chain.tag().to_string())
        .unwrap();
    (v.real(vr::HEAVE_PRED), used)
}

#[test]
fn every_shipped_set_is_chosen_by_its_chain() {
    let mut preds = vec![];
    for tag in SET_TAGS {
        assert!(
            resources().join(set_file(WEIGHTS_STEM, tag)).exists(),
            "no {tag} set shipped"
        );
        let (p, used) = run(&chain(tag));
        assert_eq!(used, tag, "the {tag} chain ran the {used} set");
        preds.push(p);
    }
    // Three different networks.
    assert!(
        preds[0] != preds[1] && preds[1] != preds[2] && preds[0] != preds[2],
        "{preds:?}"
    );
}

#[test]
fn chains_no_set_was_fitted_for_are_refused() {
    let res = resources();
    // Filtered but noise-free: no set.
    check_refuses_chain::<LstmStream>(
        Some(&res),
        &[],
        &InputChain {
            eq21: true,
            ..InputChain::CLEAN
        },
    );
    // Ten times the fitted noise: refused naming noise_heave.
    let mut c = chain("noisy_eq21");
    c.noise_std[0] *= 10.0;
    match instantiate::<LstmStream>(Some(&res), 2.0, &chain_settings(&c)) {
        Err(ModelError::Error(m)) => assert!(m.contains("noise_heave"), "{m}"),
        other => panic!("accepted: {:?}", other.map(|_| ())),
    }
    // Another Eq. 21 cut-off: refused naming omega_n.
    let c = InputChain {
        omega_n: 1.2,
        ..chain("noisy_eq21")
    };
    match instantiate::<LstmStream>(Some(&res), 2.0, &chain_settings(&c)) {
        Err(ModelError::Error(m)) => assert!(m.contains("omega_n"), "{m}"),
        other => panic!("accepted: {:?}", other.map(|_| ())),
    }
    // Half the fitted noise is still the noisy set.
    let mut c = chain("noisy");
    c.noise_std = [c.noise_std[0] * 0.6, c.noise_std[1] * 0.6];
    assert_eq!(run(&c).1, "noisy");
}
