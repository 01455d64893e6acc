//! The contract test every predictor FMU runs (`predictor_common::testing::check_contract`).
//! Test support only: it asserts (panics) on a violation, and is never reachable from the ABI.

// Test support, not called from the FMI functions: a panic here is a failing test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)]

use crate::contract::{vr, InputChain, Predictor, PredictorFmu};
use fmi2_export::{InstantiateContext, Model, ModelError, NoLog, Values};
use modeldesc::{Causality, VarKind};
use std::path::Path;

/// A synthetic barge-like motion: two incommensurate swells [m], [rad].
pub fn test_motion(t: f64) -> [f64; 2] {
    let h = 0.3 * (0.52 * t).sin() + 0.1 * (0.71 * t + 0.4).sin();
    let p = 0.012 * (0.52 * t + 1.2).sin() + 0.004 * (0.8 * t).cos();
    [h, p]
}

/// Parameter settings declaring `chain`, as `extra` pairs for [`instantiate`] (the Integers
/// `input_filter` and `target` through [`INPUT_FILTER_MARKER`] and [`TARGET_MARKER`]).
pub fn chain_settings(chain: &InputChain) -> Vec<(u32, f64)> {
    vec![
        (vr::NOISE_HEAVE, chain.noise_std[0]),
        (vr::NOISE_PITCH, chain.noise_std[1]),
        (vr::OMEGA_N, chain.omega_n),
        (INPUT_FILTER_MARKER, chain.eq21 as i32 as f64),
        (TARGET_MARKER, chain.target_filtered as i32 as f64),
    ]
}

/// In the `extra` list of [`instantiate`], this pseudo value reference sets the Integer
/// `input_filter` (Real value references never reach it).
pub const INPUT_FILTER_MARKER: u32 = u32::MAX;
/// In the `extra` list of [`instantiate`], this pseudo value reference sets the Integer
/// `target`.
pub const TARGET_MARKER: u32 = u32::MAX - 1;

fn with_filter(extra: &[(u32, f64)], filter: i32) -> Vec<(u32, f64)> {
    let mut v = extra.to_vec();
    v.push((INPUT_FILTER_MARKER, filter as f64));
    v
}

/// Assert that `P` refuses `chain` at exit_initialization with an error naming one of the
/// contract parameters that declare it.
pub fn check_refuses_chain<P: Predictor>(
    resource_dir: Option<&Path>,
    extra: &[(u32, f64)],
    chain: &InputChain,
) {
    let mut e = extra.to_vec();
    e.extend(chain_settings(chain));
    match instantiate::<P>(resource_dir, 1.0, &e) {
        Err(ModelError::Error(msg)) => assert!(
            ["noise_heave", "noise_pitch", "input_filter", "target"]
                .iter()
                .any(|p| msg.contains(p)),
            "refusal of {} names no contract parameter: {msg}",
            chain.tag()
        ),
        other => panic!(
            "{} accepted a {} chain: {:?}",
            P::MODEL_IDENTIFIER,
            chain.tag(),
            other.map(|_| ())
        ),
    }
}

/// Instantiate `P` with `resource_dir`, set `horizon` and the `extra` Real parameters (the
/// pseudo reference [`INPUT_FILTER_MARKER`] sets `input_filter`), and return the model and its
/// values after exit_initialization.
pub fn instantiate<P: Predictor>(
    resource_dir: Option<&Path>,
    horizon_s: f64,
    extra: &[(u32, f64)],
) -> Result<(PredictorFmu<P>, Values), ModelError> {
    let md = PredictorFmu::<P>::description();
    let mut values = Values::from_description(&md);
    let ctx = InstantiateContext {
        instance_name: "contract",
        resource_dir,
    };
    let mut m = PredictorFmu::<P>::instantiate(&ctx, &mut values, &mut NoLog)?;
    values.set_real(vr::HORIZON, horizon_s);
    for (r, v) in extra {
        if *r == INPUT_FILTER_MARKER {
            values.set_integer(vr::INPUT_FILTER, *v as i32);
        } else if *r == TARGET_MARKER {
            values.set_integer(vr::TARGET, *v as i32);
        } else {
            values.set_real(*r, *v);
        }
    }
    let x0 = test_motion(0.0);
    values.set_real(vr::HEAVE, x0[0]);
    values.set_real(vr::PITCH, x0[1]);
    m.exit_initialization(&mut values, 0.0, &mut NoLog)?;
    Ok((m, values))
}

/// Check the whole predictor contract for `P` (see `fmus/PREDICTORS.md`).
pub fn check_contract<P: Predictor>(resource_dir: Option<&Path>, extra: &[(u32, f64)]) {
    // 1. Names, value references, causalities, units, feedthrough; the predictor's own
    // parameters consistent with the contract's.
    let problems = crate::variables::problems::<P>();
    assert!(problems.is_empty(), "{problems:#?}");
    let md = PredictorFmu::<P>::description();
    let expect = [
        ("heave", vr::HEAVE, Causality::Input, "m"),
        ("pitch", vr::PITCH, Causality::Input, "rad"),
        ("horizon", vr::HORIZON, Causality::Parameter, "s"),
        (
            "sample_period",
            vr::SAMPLE_PERIOD,
            Causality::Parameter,
            "s",
        ),
        ("heave_pred", vr::HEAVE_PRED, Causality::Output, "m"),
        ("pitch_pred", vr::PITCH_PRED, Causality::Output, "rad"),
        ("noise_heave", vr::NOISE_HEAVE, Causality::Parameter, "m"),
        ("noise_pitch", vr::NOISE_PITCH, Causality::Parameter, "rad"),
        ("omega_n", vr::OMEGA_N, Causality::Parameter, "rad/s"),
    ];
    for (name, r, c, unit) in expect {
        let v = md
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(v.value_reference, r, "{name}: value reference");
        assert_eq!(v.causality, c, "{name}: causality");
        assert_eq!(v.kind.unit(), Some(unit), "{name}: unit");
        if c == Causality::Output {
            assert_eq!(
                v.dependencies,
                Some(vec![]),
                "{name}: no direct feedthrough"
            );
        }
    }
    let ready = md
        .variables
        .iter()
        .find(|v| v.name == "ready")
        .expect("ready missing");
    assert!(matches!(ready.kind, VarKind::Boolean { .. }) && ready.value_reference == vr::READY);
    assert_eq!(ready.dependencies, Some(vec![]));
    let filter = md
        .variables
        .iter()
        .find(|v| v.name == "input_filter")
        .expect("input_filter missing");
    assert!(
        matches!(filter.kind, VarKind::Integer { .. })
            && filter.value_reference == vr::INPUT_FILTER
            && filter.causality == Causality::Parameter
    );
    let target = md
        .variables
        .iter()
        .find(|v| v.name == "target")
        .expect("target missing");
    assert!(
        matches!(target.kind, VarKind::Integer { .. })
            && target.value_reference == vr::TARGET
            && target.causality == Causality::Parameter
    );

    // 1b. An input_filter other than 0/1 is an error naming it.
    match instantiate::<P>(resource_dir, 1.0, &with_filter(extra, 2)) {
        Err(ModelError::Error(msg)) => assert!(msg.contains("input_filter"), "{msg}"),
        other => panic!("input_filter 2 accepted: {:?}", other.map(|_| ())),
    }

    // 1c. A target other than 0/1 is an error naming it.
    let mut bad_target = extra.to_vec();
    bad_target.push((TARGET_MARKER, 2.0));
    match instantiate::<P>(resource_dir, 1.0, &bad_target) {
        Err(ModelError::Error(msg)) => assert!(msg.contains("target"), "{msg}"),
        other => panic!("target 2 accepted: {:?}", other.map(|_| ())),
    }

    // 2. Ready flag, pass-through, sample_period at a 5 ms communication step.
    let (mut m, mut v) = instantiate::<P>(resource_dir, 2.0, extra).expect("instantiate");
    assert_eq!(
        v.real(vr::HEAVE_PRED),
        0.0,
        "before any sample the outputs are 0"
    );
    assert!(!v.boolean(vr::READY));
    let need = m.predictor.history_len();
    let h = 0.005;
    let per_sample = 20; // 0.1 s / 5 ms
    let mut n_samples = 0usize;
    let mut last_out = [f64::NAN; 2];
    for k in 0..(need + 40) * per_sample {
        let t = k as f64 * h;
        // Inputs change every step: only those at sample instants may be seen.
        let x = test_motion(t);
        v.set_real(vr::HEAVE, x[0]);
        v.set_real(vr::PITCH, x[1]);
        m.do_step(&mut v, t, h, &mut fmi2_export::NoLog)
            .expect("do_step");
        let out = [v.real(vr::HEAVE_PRED), v.real(vr::PITCH_PRED)];
        let is_sample = k % per_sample == 0;
        if is_sample {
            n_samples += 1;
            let ready = v.boolean(vr::READY);
            assert_eq!(
                ready,
                n_samples >= need,
                "ready after {n_samples} samples (need {need})"
            );
            if !ready {
                assert_eq!(out, x, "pass-through of the sample before ready");
            }
        } else {
            assert_eq!(
                out, last_out,
                "outputs change only at sample instants (step {k})"
            );
        }
        last_out = out;
    }

    // 3. Horizon 0: the prediction is the current sample.
    let (mut m, mut v) = instantiate::<P>(resource_dir, 0.0, extra).expect("instantiate");
    for k in 0..(need + 5) {
        let t = k as f64 * 0.1;
        let x = test_motion(t);
        v.set_real(vr::HEAVE, x[0]);
        v.set_real(vr::PITCH, x[1]);
        m.do_step(&mut v, t, 0.1, &mut NoLog).expect("do_step");
        assert_eq!([v.real(vr::HEAVE_PRED), v.real(vr::PITCH_PRED)], x);
    }
    assert!(v.boolean(vr::READY));

    // 4. Out-of-range horizon is an error naming the variable.
    match instantiate::<P>(resource_dir, 6.0, extra) {
        Err(ModelError::Error(msg)) => assert!(msg.contains("horizon"), "{msg}"),
        other => panic!("horizon 6 s accepted: {:?}", other.map(|_| ())),
    }

    // 5. FMU state: a clone continues identically.
    let (mut a, mut va) = instantiate::<P>(resource_dir, 1.0, extra).expect("instantiate");
    for k in 0..need + 3 {
        let x = test_motion(k as f64 * 0.1);
        va.set_real(vr::HEAVE, x[0]);
        va.set_real(vr::PITCH, x[1]);
        a.do_step(&mut va, k as f64 * 0.1, 0.1, &mut NoLog)
            .expect("do_step");
    }
    let (mut b, mut vb) = (a.clone(), va.clone());
    for (m, v) in [(&mut a, &mut va), (&mut b, &mut vb)] {
        let t = (need + 3) as f64 * 0.1;
        let x = test_motion(t);
        v.set_real(vr::HEAVE, x[0]);
        v.set_real(vr::PITCH, x[1]);
        m.do_step(v, t, 0.1, &mut NoLog).expect("do_step");
    }
    assert_eq!(va, vb);
}

/// The weight-set tests of a predictor that ships one set per input chain
/// (`<stem>_<tag>.safetensors`, a public `sets` list and the `net` in use): each shipped set is
/// chosen by its chain, and chains no set was fitted for are refused naming the parameter.
/// Expands to a test module in the calling test file.
#[macro_export]
macro_rules! weight_set_selection_tests {
    ($fmu:ty, $stem:expr) => {
        mod weight_set_selection {
            fn resources() -> ::std::path::PathBuf {
                ::std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
            }

            /// The sensor defaults (0.2 × the test-sea std per 0.1 s sample; Eq. 21 at 0.8 rad/s).
            fn chain(tag: &str) -> $crate::InputChain {
                let noisy = [0.063, 2.39e-3];
                match tag {
                    "clean" => $crate::InputChain::CLEAN,
                    "noisy" => $crate::InputChain {
                        noise_std: noisy,
                        eq21: false,
                        omega_n: 0.8,
                        target_filtered: false,
                    },
                    "noisy_eq21" => $crate::InputChain {
                        noise_std: noisy,
                        eq21: true,
                        omega_n: 0.8,
                        target_filtered: false,
                    },
                    _ => $crate::InputChain {
                        noise_std: noisy,
                        eq21: true,
                        omega_n: 0.8,
                        target_filtered: true,
                    },
                }
            }

            /// Run 300 samples of the test motion through the FMU configured for `c`; the prediction
            /// and the chain tag of the set in use.
            fn run(c: &$crate::InputChain) -> (f64, String) {
                let (mut m, mut v) = $crate::testing::instantiate::<$fmu>(
                    Some(&resources()),
                    2.0,
                    &$crate::testing::chain_settings(c),
                )
                .unwrap();
                for k in 0..300 {
                    let t = k as f64 * 0.1;
                    let x = $crate::testing::test_motion(t);
                    ::fmi2_export::Values::set_real(&mut v, $crate::vr::HEAVE, x[0]);
                    ::fmi2_export::Values::set_real(&mut v, $crate::vr::PITCH, x[1]);
                    ::fmi2_export::Model::do_step(
                        &mut m,
                        &mut v,
                        t,
                        0.1,
                        &mut ::fmi2_export::NoLog,
                    )
                    .unwrap();
                }
                let used = m
                    .predictor
                    .sets
                    .iter()
                    .find(|s| std::sync::Arc::ptr_eq(&s.1, &m.predictor.net))
                    .map(|s| s.0.chain.tag().to_string())
                    .unwrap();
                (
                    ::fmi2_export::Values::real(&v, $crate::vr::HEAVE_PRED),
                    used,
                )
            }

            #[test]
            fn every_shipped_set_is_chosen_by_its_chain() {
                let mut preds = vec![];
                for tag in $crate::weights::SET_TAGS {
                    assert!(
                        resources()
                            .join($crate::weights::set_file($stem, tag))
                            .exists(),
                        "no {tag} set shipped"
                    );
                    let (p, used) = run(&chain(tag));
                    assert_eq!(used, tag, "the {tag} chain ran the {used} set");
                    preds.push(p);
                }
                // A different network for every set.
                for (i, a) in preds.iter().enumerate() {
                    for b in preds.iter().skip(i + 1) {
                        assert!(a != b, "{preds:?}");
                    }
                }
            }

            #[test]
            fn chains_no_set_was_fitted_for_are_refused() {
                let res = resources();
                // Filtered but noise-free: no set.
                $crate::testing::check_refuses_chain::<$fmu>(
                    Some(&res),
                    &[],
                    &$crate::InputChain {
                        eq21: true,
                        ..$crate::InputChain::CLEAN
                    },
                );
                // Ten times the fitted noise: refused naming noise_heave.
                let mut c = chain("noisy_eq21");
                c.noise_std[0] *= 10.0;
                match $crate::testing::instantiate::<$fmu>(
                    Some(&res),
                    2.0,
                    &$crate::testing::chain_settings(&c),
                ) {
                    Err(::fmi2_export::ModelError::Error(m)) => {
                        assert!(m.contains("noise_heave"), "{m}")
                    }
                    other => panic!("accepted: {:?}", other.map(|_| ())),
                }
                // Another Eq. 21 cut-off: refused naming omega_n.
                let c = $crate::InputChain {
                    omega_n: 1.2,
                    ..chain("noisy_eq21")
                };
                match $crate::testing::instantiate::<$fmu>(
                    Some(&res),
                    2.0,
                    &$crate::testing::chain_settings(&c),
                ) {
                    Err(::fmi2_export::ModelError::Error(m)) => {
                        assert!(m.contains("omega_n"), "{m}")
                    }
                    other => panic!("accepted: {:?}", other.map(|_| ())),
                }
                // Half the fitted noise is still the noisy set.
                let mut c = chain("noisy");
                c.noise_std = [c.noise_std[0] * 0.6, c.noise_std[1] * 0.6];
                assert_eq!(run(&c).1, "noisy");
            }
        }
    };
}

/// RMS error per channel `[heave m, pitch rad]` of predictor `P` at horizon `h_s` on the chain's
/// `inputs` (0.1 s samples) against the true motion `truth`, over samples from `warmup` on.
pub fn chain_rmse<P: Predictor>(
    chain: &InputChain,
    inputs: &[[f64; 2]],
    truth: &[[f64; 2]],
    h_s: f64,
    warmup: usize,
) -> [f64; 2] {
    let (mut m, _) = instantiate::<P>(None, h_s, &chain_settings(chain)).unwrap();
    let k = (h_s / 0.1f64).round() as usize;
    let (mut se, mut n) = ([0.0; 2], 0.0);
    for (t, u) in inputs.iter().enumerate() {
        let (p, _) = m.sample(*u).unwrap();
        if t >= warmup {
            if let Some(x) = truth.get(t + k) {
                for a in 0..2 {
                    se[a] += (p[a] - x[a]).powi(2);
                }
                n += 1.0;
            }
        }
    }
    se.map(|s| (s / n).sqrt())
}
