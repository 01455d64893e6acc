//! The contract's input chain: a chain the shipped weights were not trained for (clean samples
//! through the Eq. 21 filter) is refused at exit_initialization, naming the parameter.

use predictor_common::testing::check_refuses_chain;
use predictor_common::InputChain;
use std::path::PathBuf;

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

#[test]
fn untrained_chain_is_refused_naming_the_parameter() {
    let chain = InputChain {
        eq21: true,
        ..InputChain::CLEAN
    };
    check_refuses_chain::<predictor_lstm::Lstm>(Some(&resources()), &[], &chain);
}
