//! The monolithic reference built from `examples/salvage/oracle.ssd`: components found by
//! their model's `modelIdentifier`, whatever their FMU files are called, and the SAHC modes
//! applied as in the FMU.

use barge_motion::fmu::BargeMotion;
use fmi2_export::Model;
use monolithic::Plant;
use orchestrator::system::{load_with, LoadOptions, SystemStructure, Value};
use sahc_cylinder::SahcCylinder;
use sling_set::SlingSet;
use std::path::{Path, PathBuf};
use wreck_dynamics::WreckDynamics;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The oracle system with every SAHC in `mode`; no FMU needs to exist.
fn oracle_system(mode: i32) -> SystemStructure {
    let opts = LoadOptions {
        fmu_dirs: vec![],
        require_fmus: false,
    };
    let mut sys = load_with(root().join("examples/salvage/oracle.ssd"), &opts)
        .expect("oracle.ssd")
        .system;
    for c in &mut sys.components {
        for (name, v) in &mut c.parameters {
            if name == "mode" {
                *v = Value::Integer(mode);
            }
        }
    }
    sys
}

/// Each component's `modelIdentifier` as its crate declares it, from the FMU file name the
/// example system uses; then every FMU file is renamed so the name carries no information.
fn identified_and_renamed(sys: &mut SystemStructure) -> Vec<String> {
    let known = [
        SahcCylinder::description(),
        SlingSet::description(),
        WreckDynamics::description(),
        BargeMotion::description(),
    ];
    let mut ids = Vec::new();
    for (i, c) in sys.components.iter_mut().enumerate() {
        let stem = c.fmu.file_stem().unwrap_or_default().to_string_lossy();
        let id = known
            .iter()
            .map(|md| md.model_identifier())
            .find(|id| *id == stem)
            .unwrap_or("sensor_or_predictor");
        ids.push(id.to_string());
        c.fmu = PathBuf::from(format!("renamed/component_{i}.fmu"));
    }
    ids
}

fn barge_resources() -> PathBuf {
    root().join("fmus/barge_motion/resources")
}

/// The oracle plant in `mode`, built from renamed FMU files and the model identifiers.
fn renamed_plant(mode: i32) -> Plant {
    let mut sys = oracle_system(mode);
    let ids = identified_and_renamed(&mut sys);
    Plant::from_identified(&sys, &ids, &barge_resources(), None).expect("plant")
}

#[test]
fn components_are_matched_by_model_identifier_not_file_name() {
    let s = renamed_plant(2).run(2.0, 0.1).expect("run");
    assert_eq!(s.time_s.len(), 21);
    assert!(s.wreck_heave_m.iter().all(|z| z.is_finite()));
    // nothing identified: the SAHC count is reported
    let sys = oracle_system(2);
    let none = vec!["unknown".to_string(); sys.components.len()];
    let e = Plant::from_identified(&sys, &none, &barge_resources(), None)
        .err()
        .expect("no components");
    assert!(e.to_string().contains("0 sahc_cylinder components"), "{e}");
}

#[test]
fn locked_cylinders_keep_their_pistons_at_rest() {
    let s = renamed_plant(0).run(5.0, 0.05).expect("run");
    assert!(s.x_c_m.iter().flatten().all(|x| *x == 0.0));
    // the barge still moves the wreck through the locked slings
    assert!(s.wreck_heave_m.iter().any(|z| z.abs() > 1e-4));
}

#[test]
fn missing_fmu_is_named_by_its_component() {
    let mut sys = oracle_system(2);
    for c in &mut sys.components {
        c.fmu = PathBuf::from("no/such/dir").join(c.fmu.file_name().unwrap_or_default());
    }
    let e = monolithic::model_identifiers(&sys).expect_err("no FMU files");
    assert!(e.to_string().contains("component barge"), "{e}");
}
