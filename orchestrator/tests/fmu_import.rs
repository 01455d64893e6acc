//! The FMI 2.0 importer on a C FMU: many instances of one library, printf-format logging,
//! FMU state, errors naming instance and message.

mod common;

use orchestrator::fmu::{FmuError, FmuLibrary};
use orchestrator::slave::Slave;

#[test]
fn nine_instances_from_one_library() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::build_ctest_fmu(dir.path());
    let lib = FmuLibrary::load(&fmu).unwrap();
    assert_eq!(lib.model_description().model_identifier(), "ctest");
    assert!(
        !lib.model_description().output_depends_on("y", "u"),
        "dependencies=\"\" means no feedthrough"
    );
    let mut inst: Vec<_> = (1..=9)
        .map(|i| lib.instantiate(&format!("cyl{i}")).unwrap())
        .collect();
    for (i, s) in inst.iter_mut().enumerate() {
        s.setup(0.0, Some(1.0)).unwrap();
        s.enter_initialization().unwrap();
        s.set_real(&[2, 0], &[(i + 1) as f64, 1.0]).unwrap();
        s.exit_initialization().unwrap();
        let log = s.take_log();
        assert!(
            log.iter().any(|m| m.message.starts_with(&format!(
                "instantiated cyl{} with resources at file://",
                i + 1
            ))),
            "{log:?}"
        );
    }
    for n in 0..10 {
        for s in inst.iter_mut() {
            s.do_step(n as f64 * 0.1, 0.1).unwrap();
        }
    }
    for (i, s) in inst.iter_mut().enumerate() {
        let mut y = [0.0];
        s.get_real(&[1], &mut y).unwrap();
        assert!(
            (y[0] - (i + 1) as f64).abs() < 1e-12,
            "cyl{}: y = {}",
            i + 1,
            y[0]
        );
    }
}

#[test]
fn logger_formats_printf_arguments_and_errors_name_the_instance() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::build_ctest_fmu(dir.path());
    let lib = FmuLibrary::load(&fmu).unwrap();
    let mut s = lib.instantiate("wreck").unwrap();
    s.setup(0.0, None).unwrap();
    s.enter_initialization().unwrap();
    s.exit_initialization().unwrap();
    s.do_step(0.0, 0.1).unwrap();
    s.set_real(&[0], &[-1.5]).unwrap();
    let e = s.do_step(0.1, 0.1).unwrap_err().to_string();
    assert!(
        e.contains("wreck")
            && e.contains("fmi2DoStep")
            && e.contains("negative input u = -1.5 at t = 0.100 (step 1)"),
        "{e}"
    );
    // unknown value reference, and unsettable output
    let e = s.set_real(&[1], &[0.0]).unwrap_err().to_string();
    assert!(e.contains("cannot set value reference 1"), "{e}");
    let e = s.set_real(&[0, 1], &[0.0]).unwrap_err().to_string();
    assert!(e.contains("2 value references but 1 values"), "{e}");
}

#[test]
fn wrong_guid_fails_instantiation_with_the_fmus_message() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::build_ctest_fmu(dir.path());
    let mut md = FmuLibrary::load(&fmu).unwrap().model_description().clone();
    md.guid = "{other}".into();
    let lib = FmuLibrary::load_with_description(&fmu, md).unwrap();
    match lib.instantiate("x") {
        Err(FmuError::Instantiate {
            instance, messages, ..
        }) => {
            assert_eq!(instance, "x");
            assert!(
                messages
                    .iter()
                    .any(|m| m == "wrong GUID {other}, expected {ctest-guid} (12 chars)"),
                "{messages:?}"
            );
        }
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("instantiated with a wrong GUID"),
    }
}

#[test]
fn bad_archives_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("broken.fmu");
    std::fs::write(&p, b"not a zip").unwrap();
    let e = FmuLibrary::load(&p).err().unwrap().to_string();
    assert!(
        e.contains("broken.fmu") && e.contains("cannot read FMU archive"),
        "{e}"
    );
    let e = FmuLibrary::load(&dir.path().join("missing.fmu"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("missing.fmu"), "{e}");
}

#[test]
fn fmu_state_save_restore_serialize() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::build_ctest_fmu(dir.path());
    let lib = FmuLibrary::load(&fmu).unwrap();
    let mut s = lib.instantiate("a").unwrap();
    s.setup(0.0, None).unwrap();
    s.enter_initialization().unwrap();
    s.set_real(&[0], &[2.0]).unwrap();
    s.exit_initialization().unwrap();
    s.do_step(0.0, 0.5).unwrap();
    let h = s.save_state().unwrap();
    let bytes = s.serialize_state(h).unwrap();
    s.do_step(0.5, 0.5).unwrap();
    let mut y = [0.0];
    s.get_real(&[1], &mut y).unwrap();
    assert_eq!(y[0], 2.0);
    s.restore_state(h).unwrap();
    s.get_real(&[1], &mut y).unwrap();
    assert_eq!(y[0], 1.0);
    let mut other = lib.instantiate("b").unwrap();
    let h2 = other.deserialize_state(&bytes).unwrap();
    other.restore_state(h2).unwrap();
    other.get_real(&[1], &mut y).unwrap();
    assert_eq!(y[0], 1.0);
    other.release_state(h2).unwrap();
    assert!(other.restore_state(h2).is_err());
}
