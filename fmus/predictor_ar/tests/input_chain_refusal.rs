//! The contract's input chain: the shipped model is fitted on clean samples, so every other
//! declared chain is refused at exit_initialization, naming the parameters that declare it.

use predictor_common::testing::check_refuses_chain;
use predictor_common::InputChain;
use std::path::PathBuf;

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

#[test]
fn noisy_or_filtered_input_is_refused_naming_the_parameter() {
    let noisy = InputChain {
        noise_std: [0.063, 0.00239],
        eq21: false,
        omega_n: 0.8,
        target_filtered: false,
    };
    for chain in [
        noisy,
        InputChain {
            eq21: true,
            ..noisy
        },
        InputChain {
            eq21: true,
            ..InputChain::CLEAN
        },
    ] {
        check_refuses_chain::<predictor_ar::Ar>(Some(&resources()), &[], &chain);
    }
}
