//! Every packaged FMU (`<target-dir>/fmu/*.fmu`, written by `cargo xtask package`): archive
//! layout, a valid and self-consistent modelDescription.xml, and the real exported C symbols
//! driven through a full Co-Simulation run (instantiate with the packaged GUID and resource
//! URI, set up, initialise, 10 steps, terminate, free), twice, with bit-identical outputs.
//!
//! Fails when no FMU is packaged, or an FMU crate has none (run `cargo xtask package`).

use modeldesc::{Causality, VarKind, VarType};
use std::path::PathBuf;
use workspace_tests::fmi2::{self, Fmi2};
use workspace_tests::{unpack, Unpacked, Workspace};

/// Every packaged FMU, unpacked into a folder of its own per test (tests run in parallel).
fn all(test: &str) -> Vec<Unpacked> {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("packaged_fmus")
        .join(test);
    let ws = Workspace::load();
    ws.require_fmus().iter().map(|f| unpack(f, &root)).collect()
}

#[test]
fn every_fmu_crate_is_packaged() {
    let ws = Workspace::load();
    assert!(
        !ws.fmu_crates.is_empty(),
        "no FMU crate under {}/fmus",
        ws.root.display()
    );
    let missing = ws.unpackaged_crates();
    assert!(
        missing.is_empty(),
        "FMU crates without a packaged .fmu in {}: {missing:?} — run `cargo xtask package`",
        ws.fmu_dir().display()
    );
}

#[test]
fn archives_have_the_fmi_layout() {
    for u in all("archives_have_the_fmi_layout") {
        let id = u.md.model_identifier();
        let stem = u.fmu.file_stem().unwrap().to_str().unwrap();
        assert_eq!(
            id,
            stem,
            "{}: modelIdentifier must equal the file name",
            u.fmu.display()
        );
        let names = u.entry_names();
        for must in [
            "modelDescription.xml".to_string(),
            format!("binaries/linux64/{id}.so"),
            "documentation/index.html".into(),
        ] {
            assert!(
                names.contains(&must),
                "{}: no entry {must} (entries: {names:?})",
                u.fmu.display()
            );
        }
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(
            names,
            sorted,
            "{}: entries not sorted (deterministic packaging)",
            u.fmu.display()
        );
        assert!(u.so().is_file());
    }
}

#[test]
fn descriptions_are_valid_and_self_consistent() {
    let mut problems = Vec::new();
    for u in all("descriptions_are_valid_and_self_consistent") {
        let name = u.fmu.display().to_string();
        for p in modeldesc::validate(&u.md) {
            problems.push(format!("{name}: {p}"));
        }
        let guid = modeldesc::guid_of(&u.md);
        if u.md.guid != guid {
            problems.push(format!(
                "{name}: guid {} but content hashes to {guid}",
                u.md.guid
            ));
        }
        if modeldesc::to_xml(&u.md) != u.xml {
            problems.push(format!(
                "{name}: modelDescription.xml is not reproduced by modeldesc::to_xml(from_xml(..))"
            ));
        }
        if u.md.co_simulation.needs_execution_tool {
            problems.push(format!("{name}: needsExecutionTool=true"));
        }
    }
    assert!(problems.is_empty(), "problems:\n{}", problems.join("\n"));
}

/// One complete run with declared start values; returns every output after each step.
fn run(f: &Fmi2, u: &Unpacked, instance: &str) -> Vec<Vec<f64>> {
    let md = &u.md;
    let name = u.fmu.display();
    let mut inst = f
        .instantiate(instance, &md.guid, &u.resource_uri())
        .unwrap_or_else(|| {
            panic!(
                "{name}: fmi2Instantiate returned null\n{}",
                fmi2::log_of(instance)
            )
        });
    let de = md.default_experiment.clone().unwrap_or_default();
    let t0 = de.start_time.unwrap_or(0.0);
    let h = de.step_size.unwrap_or(0.01);
    let ok = |s: fmi2::Status, what: &str| {
        assert!(
            s == fmi2::OK || s == fmi2::WARNING,
            "{name}: {what} returned {s}\n{}",
            fmi2::log_of(instance)
        );
    };
    ok(inst.setup_experiment(t0, None), "fmi2SetupExperiment");
    ok(
        inst.enter_initialization_mode(),
        "fmi2EnterInitializationMode",
    );
    // Real inputs and tunable parameters at their start values, set explicitly like an importer would.
    let (vrs, vals): (Vec<u32>, Vec<f64>) = md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .filter_map(|v| match &v.kind {
            VarKind::Real { start: Some(s), .. } => Some((v.value_reference, *s)),
            _ => None,
        })
        .unzip();
    ok(inst.set_real(&vrs, &vals), "fmi2SetReal(inputs)");
    ok(
        inst.exit_initialization_mode(),
        "fmi2ExitInitializationMode",
    );
    let by_type = |t: VarType| -> Vec<u32> {
        md.variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.kind.var_type() == t)
            .map(|v| v.value_reference)
            .collect()
    };
    let (real_out, int_out, bool_out) = (
        by_type(VarType::Real),
        by_type(VarType::Integer),
        by_type(VarType::Boolean),
    );
    let mut rows = Vec::new();
    for n in 0..10 {
        let t = t0 + n as f64 * h;
        ok(inst.do_step(t, h), &format!("fmi2DoStep(t={t}, h={h})"));
        let (s, y) = inst.get_real(&real_out);
        ok(s, "fmi2GetReal(outputs)");
        for (vr, v) in real_out.iter().zip(&y) {
            let var = md
                .variable_by_vr(VarType::Real, *vr)
                .map(|v| v.name.as_str())
                .unwrap_or("?");
            assert!(
                v.is_finite(),
                "{name}: output {var} = {v} after step {} (t = {})",
                n + 1,
                t + h
            );
        }
        ok(inst.get_integer(&int_out).0, "fmi2GetInteger(outputs)");
        ok(inst.get_boolean(&bool_out).0, "fmi2GetBoolean(outputs)");
        rows.push(y);
    }
    ok(inst.terminate(), "fmi2Terminate");
    drop(inst); // fmi2FreeInstance
    rows
}

#[test]
fn exported_symbols_run_ten_steps_deterministically() {
    for u in all("exported_symbols_run_ten_steps_deterministically") {
        let name = u.fmu.display().to_string();
        let f = Fmi2::load(&u.so()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.version(), "2.0", "{name}: fmi2GetVersion");
        assert_eq!(
            f.types_platform(),
            "default",
            "{name}: fmi2GetTypesPlatform"
        );
        let a = run(&f, &u, &format!("{}#1", u.md.model_identifier()));
        let b = run(&f, &u, &format!("{}#2", u.md.model_identifier()));
        let bits = |r: &Vec<Vec<f64>>| r.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&a),
            bits(&b),
            "{name}: two runs with the same inputs differ"
        );
    }
}

#[test]
fn wrong_guid_is_refused() {
    for u in all("wrong_guid_is_refused") {
        let f = Fmi2::load(&u.so()).unwrap_or_else(|e| panic!("{e}"));
        let inst = f.instantiate(
            "wrong_guid",
            "{00000000-0000-0000-0000-000000000000}",
            &u.resource_uri(),
        );
        assert!(
            inst.is_none(),
            "{}: fmi2Instantiate accepted a wrong GUID",
            u.fmu.display()
        );
    }
}
