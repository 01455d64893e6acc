//! A serialised `predictor_lstm` state carries the network; one edited to claim a hidden
//! size of 2^36 (a 512 GiB allocation in the next forward pass) or tensors of the wrong
//! shape is refused by `fmi2DeSerializeFMUstate` with fmi2Error, through the same bounds the
//! weights file passes at instantiation.

use fmi2_conformance::{deserialize_altered, Ctx};
use fmi2_export::types::{fmi2Error, fmi2OK};
use predictor_lstm::LstmFmu;
use std::sync::Arc;

fn ctx() -> Ctx {
    Ctx::new(concat!(env!("CARGO_MANIFEST_DIR"), "/resources"))
}

#[test]
fn an_unchanged_state_is_accepted() {
    let (r, log) = deserialize_altered::<LstmFmu>(&ctx(), |_| {});
    assert_eq!(r, fmi2OK, "{log}");
}

#[test]
fn a_state_claiming_a_huge_network_is_refused_without_allocating() {
    for (what, f) in [
        (
            "hidden 2^36",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| n.hidden = 1 << 36)
                as Box<dyn Fn(&mut _)>,
        ),
        (
            "window 2^40",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| n.window = 1 << 40),
        ),
        (
            "hidden + 1",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| n.hidden += 1),
        ),
        (
            "short w_hh",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| {
                n.w_hh.pop();
            }),
        ),
        (
            "dt_s inf",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| n.dt_s = f64::INFINITY),
        ),
        (
            "nan weight",
            Box::new(|n: &mut predictor_lstm::net::LstmNet| n.fc3_b[0] = f32::NAN),
        ),
    ] {
        let (r, log) = deserialize_altered::<LstmFmu>(&ctx(), |s| {
            f(Arc::make_mut(&mut s.model.predictor.net));
        });
        assert_eq!(r, fmi2Error, "{what}: {log}");
        assert!(log.contains("restored state"), "{what}: {log}");
    }
}
