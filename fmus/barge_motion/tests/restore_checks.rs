//! A serialised `barge_motion` state is checked like the parameters at instantiation: a state
//! edited to ask for an arbitrarily fine synthesis grid, an endless record or a broken RAO
//! table is refused by `fmi2DeSerializeFMUstate` (fmi2Error, message naming the parameter)
//! instead of allocating gigabytes on the next step.

use barge_motion::fmu::{BargeMotion, Source};
use fmi2_conformance::{deserialize_altered, Ctx};
use fmi2_export::types::{fmi2Error, fmi2OK, fmi2Status};

fn ctx() -> Ctx {
    Ctx::new(concat!(env!("CARGO_MANIFEST_DIR"), "/resources"))
}

fn alter_synthesis(
    f: impl FnOnce(&mut f64, &mut f64, &mut seakeeping::rao::RaoTable),
) -> (fmi2Status, String) {
    let (r, log) = deserialize_altered::<BargeMotion>(&ctx(), |s| {
        let Some(cfg) = s.model.config.as_mut() else {
            panic!("the fixture state has no configuration")
        };
        match &mut cfg.source {
            Source::Synthesis {
                duration_s,
                dt_s,
                rao,
                ..
            } => f(duration_s, dt_s, rao),
            Source::Replay { .. } => panic!("the fixture state is a replay"),
        }
    });
    (r, log)
}

#[test]
fn an_unchanged_state_is_accepted() {
    let (r, log) = alter_synthesis(|_, _, _| {});
    assert_eq!(r, fmi2OK, "{log}");
}

#[test]
fn a_state_with_a_tiny_synthesis_step_is_refused() {
    let (r, log) = alter_synthesis(|_, dt, _| *dt = 1e-9);
    assert_eq!(r, fmi2Error, "{log}");
    assert!(log.contains("synthesis_step"), "{log}");
}

#[test]
fn a_state_with_too_many_samples_is_refused() {
    let (r, log) = alter_synthesis(|d, dt, _| {
        *d = 1e7;
        *dt = 1e-3;
    });
    assert_eq!(r, fmi2Error, "{log}");
    assert!(log.contains("samples"), "{log}");
}

#[test]
fn a_state_with_a_broken_rao_table_is_refused() {
    for (what, f) in [
        (
            "descending",
            Box::new(|t: &mut seakeeping::rao::RaoTable| t.omega_rad_s.reverse())
                as Box<dyn Fn(&mut _)>,
        ),
        (
            "nan amplitude",
            Box::new(|t: &mut seakeeping::rao::RaoTable| t.heave_amp[0] = f64::NAN),
        ),
        (
            "short column",
            Box::new(|t: &mut seakeeping::rao::RaoTable| {
                t.pitch_phase.pop();
            }),
        ),
        (
            "huge omega",
            Box::new(|t: &mut seakeeping::rao::RaoTable| {
                let n = t.omega_rad_s.len();
                t.omega_rad_s[n - 1] = 1e200;
            }),
        ),
    ] {
        let (r, log) = alter_synthesis(|_, _, rao| f(rao));
        assert_eq!(r, fmi2Error, "{what}: {log}");
        assert!(log.contains("RAO table"), "{what}: {log}");
    }
}
