//! The FMU's predictions run on weights packed once ([`FastNet`]): they are the bits of the pass
//! that packs per call, for every shipped set, and a change of the network in use is followed
//! (the packed copy belongs to one network).

use predictor_common::weights::TrainedNet as _;
use predictor_common::Predictor;
use predictor_lstm::{FastNet, Lstm, LstmNet};
use std::path::PathBuf;
use std::sync::Arc;

fn resource(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("resources")
        .join(name)
}

/// 30 s of two-component motion in SI units (more than one window).
fn samples() -> Vec<[f64; 2]> {
    (0..300)
        .map(|k| {
            let t = k as f64 * 0.1;
            [1.2 * (0.52 * t).sin(), 0.03 * (0.41 * t + 0.4).cos()]
        })
        .collect()
}

#[test]
fn packed_once_gives_the_bits_of_packing_per_call() {
    for name in [
        "lstm.safetensors",
        "lstm_noisy.safetensors",
        "lstm_noisy_eq21.safetensors",
    ] {
        let net = Arc::new(LstmNet::from_file(&resource(name)).unwrap());
        let fast = FastNet::new(net.clone());
        let (a, b) = (
            fast.predict_trajectory(&samples()),
            net.predict_trajectory(&samples()),
        );
        assert_eq!(a.len(), 2 * net.horizon_steps, "{name}");
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}"
        );
    }
}

#[test]
fn a_new_network_in_use_is_packed_before_the_next_prediction() {
    let clean = resource("lstm.safetensors");
    let noisy = resource("lstm_noisy.safetensors");
    let mut p = Lstm::from_file(&clean).unwrap();
    let mut other = Lstm::from_file(&noisy).unwrap();
    let w = samples();
    let before = p.predict(&w, 3.0).unwrap();
    p.net = other.net.clone();
    let after = p.predict(&w, 3.0).unwrap();
    assert_eq!(after, other.predict(&w, 3.0).unwrap());
    assert_ne!(
        after, before,
        "the two sets predict alike: no check of the switch"
    );
}
