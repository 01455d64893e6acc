//! The contract test every predictor FMU runs (`predictor_common::testing::check_contract`).
//! Test support only: it asserts (panics) on a violation, and is never reachable from the ABI.

use crate::contract::{vr, Predictor, PredictorFmu};
use fmi2_export::{InstantiateContext, Model, ModelError, NoLog, Values};
use modeldesc::{Causality, VarKind};
use std::path::Path;

/// A synthetic barge-like motion: two incommensurate swells [m], [rad].
pub fn test_motion(t: f64) -> [f64; 2] {
    let h = 0.3 * (0.52 * t).sin() + 0.1 * (0.71 * t + 0.4).sin();
    let p = 0.012 * (0.52 * t + 1.2).sin() + 0.004 * (0.8 * t).cos();
    [h, p]
}

/// Instantiate `P` with `resource_dir`, set `horizon`, and return the model and its values.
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
        values.set_real(*r, *v);
    }
    let x0 = test_motion(0.0);
    values.set_real(vr::HEAVE, x0[0]);
    values.set_real(vr::PITCH, x0[1]);
    m.exit_initialization(&mut values, 0.0, &mut NoLog)?;
    Ok((m, values))
}

/// Check the whole predictor contract for `P` (see `fmus/PREDICTORS.md`).
pub fn check_contract<P: Predictor>(resource_dir: Option<&Path>, extra: &[(u32, f64)]) {
    // 1. Names, value references, causalities, units, feedthrough.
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
