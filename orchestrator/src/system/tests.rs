//! Tests of the system readers and [`check`] on the fixtures in `orchestrator/tests/fixtures/`
//! (a toy system `wave -> crane <-> rope`, good and bad), with model descriptions built here
//! and placeholder `.fmu` files made in a temporary directory.

use std::path::{Path, PathBuf};

use modeldesc::{Causality, ModelDescription, ScalarVariable, VarKind, Variability};

use super::*;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn fixture(name: &str) -> PathBuf {
    fixtures().join(name)
}

/// A directory with placeholder `wave.fmu`, `crane.fmu`, `rope.fmu` (check needs only the
/// model descriptions, the readers only that the files exist).
fn fmu_dir() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("sahc-system-tests-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        for n in ["wave", "crane", "rope"] {
            std::fs::write(d.join(format!("{n}.fmu")), format!("placeholder {n}")).unwrap();
        }
        d
    })
    .clone()
}

fn opts() -> LoadOptions {
    LoadOptions {
        fmu_dirs: vec![fmu_dir()],
        require_fmus: true,
    }
}

fn real(name: &str, c: Causality, v: Variability, unit: &str) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: 0,
        description: None,
        causality: c,
        variability: v,
        initial: None,
        kind: VarKind::Real {
            unit: if unit.is_empty() {
                None
            } else {
                Some(unit.into())
            },
            display_unit: None,
            start: Some(0.0),
            min: None,
            max: None,
            nominal: None,
        },
        dependencies: None,
    }
}

fn other(name: &str, c: Causality, v: Variability, kind: VarKind) -> ScalarVariable {
    ScalarVariable {
        kind,
        ..real(name, c, v, "")
    }
}

fn mds() -> Vec<(String, ModelDescription)> {
    use Causality::*;
    use Variability::*;
    let mut wave = ModelDescription::new("wave", "wave", "toy wave");
    wave.variables = vec![
        real("heave", Output, Continuous, "m"),
        real("pitch", Output, Continuous, "rad"),
        real("amplitude", Parameter, Fixed, "m"),
    ];
    let mut crane = ModelDescription::new("crane", "crane", "toy crane");
    crane.variables = vec![
        real("heave_ref", Input, Continuous, "m"),
        real("tension", Input, Continuous, "N"),
        real("trim", Input, Fixed, "m"),
        real("x_c", Output, Continuous, "m"),
        other(
            "state",
            Output,
            Discrete,
            VarKind::Integer {
                start: None,
                min: None,
                max: None,
            },
        ),
        real("x_position", Parameter, Fixed, "m"),
        real("g", Parameter, Constant, "m/s2"),
        other(
            "mode",
            Parameter,
            Fixed,
            VarKind::Integer {
                start: Some(0),
                min: None,
                max: None,
            },
        ),
        other(
            "enabled",
            Parameter,
            Fixed,
            VarKind::Boolean { start: Some(false) },
        ),
        other("label", Parameter, Fixed, VarKind::String { start: None }),
    ];
    let mut rope = ModelDescription::new("rope", "rope", "toy rope");
    rope.variables = vec![
        real("x_c", Input, Continuous, "m"),
        real("tension", Output, Continuous, "N"),
    ];
    vec![
        ("wave".into(), wave),
        ("crane".into(), crane),
        ("rope".into(), rope),
    ]
}

fn ep(i: &str, v: &str) -> Endpoint {
    Endpoint {
        instance: i.into(),
        variable: v.into(),
    }
}

/// Load a fixture (must parse) and check it; the problems found.
fn problems(name: &str) -> Vec<Problem> {
    let l =
        load_with(fixture(name), &opts()).unwrap_or_else(|e| panic!("{name} should parse: {e}"));
    match check_with(&l.system, Some(&l.detail), &mds()) {
        Ok(()) => Vec::new(),
        Err(e) => {
            eprintln!("{e}");
            assert!(matches!(e, SystemError::Invalid { .. }));
            e.problems().to_vec()
        }
    }
}

fn has(ps: &[Problem], kind: ProblemKind, needle: &str) -> bool {
    ps.iter()
        .any(|p| p.kind == kind && p.to_string().contains(needle))
}

#[test]
fn good_ssd_parses_into_the_right_structure() {
    let l = load_with(fixture("good.ssd"), &opts()).unwrap();
    let s = &l.system;
    assert_eq!(
        s.components
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>(),
        ["wave", "crane", "rope"]
    );
    assert_eq!(s.base_step, Some(0.005));
    assert_eq!(s.algorithm.as_deref(), Some("gauss-seidel"));
    assert_eq!((s.start_time, s.stop_time), (Some(0.0), Some(60.0)));
    assert_eq!(s.components[0].decimation, 20);
    assert_eq!(s.components[1].decimation, 1);
    assert!(s
        .components
        .iter()
        .all(|c| c.fmu.is_absolute() && c.fmu.is_file()));
    assert_eq!(s.components[1].fmu.file_name().unwrap(), "crane.fmu");
    // crane: its .ssv, then the inline set, then the system-level modes.ssv.
    assert_eq!(
        s.components[1].parameters,
        vec![
            ("x_position".into(), Value::Real(10.5)),
            ("mode".into(), Value::Integer(2)),
            ("enabled".into(), Value::Boolean(true)),
            ("label".into(), Value::String("crane & co".into())),
            ("x_position".into(), Value::Real(-40.0)),
            ("mode".into(), Value::Integer(1)),
        ]
    );
    assert_eq!(
        s.components[0].parameters,
        vec![("amplitude".into(), Value::Real(1.5))]
    );
    assert_eq!(s.connections.len(), 3);
    assert_eq!(
        s.connections[0],
        Connection {
            from: ep("wave", "heave"),
            to: ep("crane", "heave_ref"),
            factor: -1.0,
            offset: 0.5
        }
    );
    assert_eq!(s.connections[2].from, ep("rope", "tension"));
    assert_eq!(
        (s.connections[2].factor, s.connections[2].offset),
        (1.0, 0.0)
    );
    // Lines and connectors.
    assert_eq!(
        l.detail
            .connection(&ep("crane", "x_c"), &ep("rope", "x_c"))
            .unwrap()
            .line,
        49
    );
    assert_eq!(l.detail.connectors.len(), 7);
    let p = l.detail.parameter("crane", "mode").unwrap();
    assert!(p.file.ends_with("modes.ssv") && p.line == 6, "{p:?}");
    check_with(s, Some(&l.detail), &mds()).unwrap();
    // check() finds the same lines by reading the source again.
    check(s, &mds()).unwrap();
}

#[test]
fn good_osp_parses_into_the_same_structure() {
    let osp = load_with(fixture("good_osp.xml"), &opts()).unwrap().system;
    let ssd = load_with(fixture("good.ssd"), &opts()).unwrap().system;
    assert_eq!(osp.base_step, Some(0.005));
    assert_eq!(osp.algorithm.as_deref(), Some("jacobi"));
    assert_eq!((osp.start_time, osp.stop_time), (Some(0.0), Some(60.0)));
    let dec: Vec<u32> = osp.components.iter().map(|c| c.decimation).collect();
    assert_eq!(dec, [20, 1, 1]);
    for (a, b) in osp.components.iter().zip(&ssd.components) {
        assert_eq!((&a.name, &a.fmu), (&b.name, &b.fmu));
    }
    // The reversed pair with causality attributes comes out output -> input.
    assert_eq!(osp.connections[2].from, ep("rope", "tension"));
    assert_eq!(osp.connections[2].to, ep("crane", "tension"));
    for (a, b) in osp.connections.iter().zip(&ssd.connections).skip(1) {
        assert_eq!(a, b);
    }
    check(&osp, &mds()).unwrap();
}

#[test]
fn ssp_archive_round_trip() {
    let d = fmu_dir();
    let out = d.join("good.ssp");
    ssp::pack(fixture("good.ssd"), &d, &out).unwrap();
    let l = load_with(
        &out,
        &LoadOptions {
            fmu_dirs: vec![],
            require_fmus: true,
        },
    )
    .unwrap();
    let direct = load_with(fixture("good.ssd"), &opts()).unwrap().system;
    assert_eq!(l.system.components.len(), 3);
    // the packed description restates each component's final values on the component (for
    // tools that read only component-level bindings): the same values, the last one per variable
    let effective = |p: &[(String, super::Value)]| {
        p.iter()
            .cloned()
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    for (a, b) in l.system.components.iter().zip(&direct.components) {
        assert_eq!(
            (&a.name, a.decimation, effective(&a.parameters)),
            (&b.name, b.decimation, effective(&b.parameters))
        );
        assert!(a.fmu.is_file(), "{}", a.fmu.display());
        assert_eq!(
            std::fs::read(&a.fmu).unwrap(),
            std::fs::read(&b.fmu).unwrap()
        );
    }
    assert_eq!(l.system.connections, direct.connections);
    assert!(l.detail.file.ends_with("good.ssp!SystemStructure.ssd"));
    assert!(l
        .detail
        .parameter("crane", "mode")
        .unwrap()
        .file
        .ends_with("good.ssp!modes.ssv"));
    check(&l.system, &mds()).unwrap();
    // Structure only: no unpacking.
    let s = load_with(
        &out,
        &LoadOptions {
            fmu_dirs: vec![],
            require_fmus: false,
        },
    )
    .unwrap();
    assert_eq!(s.system.connections, direct.connections);
}

#[test]
fn missing_fmu() {
    let e = load_with(fixture("missing_fmu.ssd"), &opts()).unwrap_err();
    assert!(
        matches!(&e, SystemError::MissingFmu { instance, line: 10, .. } if instance == "crane"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("missing_fmu.ssd:10: component crane: FMU"),
        "{e}"
    );
    // The OSP reader too.
    let osp_opts = LoadOptions {
        fmu_dirs: vec![],
        require_fmus: true,
    };
    let e = load_with(fixture("good_osp.xml"), &osp_opts).unwrap_err();
    assert!(
        matches!(&e, SystemError::MissingFmu { instance, .. } if instance == "wave"),
        "{e}"
    );
}

#[test]
fn unknown_instance() {
    let ps = problems("unknown_instance.ssd");
    assert!(
        has(
            &ps,
            ProblemKind::UnknownInstance,
            "unknown_instance.ssd:17: connection wave.pitch -> winch.pitch_ref: no instance winch"
        ),
        "{ps:?}"
    );
    assert_eq!(ps.len(), 1, "{ps:?}");
}

#[test]
fn unknown_variable() {
    let ps = problems("unknown_variable.ssd");
    assert!(has(&ps, ProblemKind::UnknownVariable, "unknown_variable.ssd:15: connection crane.x_c -> rope.x_cc: rope (rope) has no variable x_cc"), "{ps:?}");
    assert_eq!(ps.len(), 1, "{ps:?}");
}

#[test]
fn type_mismatch() {
    let ps = problems("type_mismatch.ssd");
    assert!(has(&ps, ProblemKind::TypeMismatch, ":15: connection crane.state -> rope.x_c: type Real expected by rope.x_c, found Integer"), "{ps:?}");
}

#[test]
fn causality_mismatch() {
    let ps = problems("causality_mismatch.ssd");
    assert!(has(&ps, ProblemKind::CausalityMismatch, ":14: connection crane.heave_ref -> rope.x_c: crane.heave_ref is input, expected an output"), "{ps:?}");
    assert!(
        has(
            &ps,
            ProblemKind::CausalityMismatch,
            ":15: connection wave.heave -> rope.tension: rope.tension is output, expected an input"
        ),
        "{ps:?}"
    );
}

#[test]
fn unit_mismatch() {
    let ps = problems("unit_mismatch.ssd");
    assert!(has(&ps, ProblemKind::UnitMismatch, "unit_mismatch.ssd:16: connection wave.heave -> crane.tension: unit N expected by crane.tension, found m"), "{ps:?}");
    assert!(has(&ps, ProblemKind::UnitMismatch, ":14: connection wave.pitch -> crane.heave_ref: unit m expected by crane.heave_ref, found rad"), "{ps:?}");
    assert_eq!(ps.len(), 2, "{ps:?}");
}

#[test]
fn input_connected_twice() {
    let ps = problems("input_twice.ssd");
    assert!(has(&ps, ProblemKind::InputConnectedTwice, ":17: connection crane.x_c -> crane.heave_ref: input crane.heave_ref is already connected (line 14)"), "{ps:?}");
    assert_eq!(ps.len(), 1, "{ps:?}");
}

#[test]
fn variability_mismatch() {
    let ps = problems("variability_mismatch.ssd");
    assert!(
        has(
            &ps,
            ProblemKind::VariabilityMismatch,
            "input crane.trim is fixed, expected continuous or discrete"
        ),
        "{ps:?}"
    );
}

#[test]
fn all_problems_are_collected() {
    let ps = problems("many_problems.ssd");
    use ProblemKind::*;
    for (kind, needle) in [
        (
            DuplicateInstance,
            "many_problems.ssd:34: instance rope: declared more than once",
        ),
        (
            CausalityMismatch,
            "connector crane.heave_ref: kind output declared, the FMU's variable is input",
        ),
        (
            UnitMismatch,
            "connector crane.tension: unit kN declared, the FMU's variable has unit N",
        ),
        (
            TypeMismatch,
            "connector crane.x_c: type Integer declared, the FMU's variable is Real",
        ),
        (
            UnknownVariable,
            "connector crane.ghost: crane has no variable ghost",
        ),
        (
            ValueTypeMismatch,
            "value for crane.mode: expected a Integer value, found Real 1",
        ),
        (
            NotSettable,
            "value for crane.x_c: expected a parameter or an input, found continuous output",
        ),
        (
            NotSettable,
            "value for crane.g: expected a parameter or an input, found constant parameter",
        ),
        (
            UnknownVariable,
            "value for crane.no_such: crane has no variable no_such",
        ),
        (
            UnitMismatch,
            "many_problems.ssd:26: value for crane.x_position: unit m expected, found deg",
        ),
        (
            InputConnectedTwice,
            "connection wave.pitch -> rope.x_c: input rope.x_c is already connected",
        ),
        (
            UnitMismatch,
            "connection wave.pitch -> rope.x_c: unit m expected by rope.x_c, found rad",
        ),
    ] {
        assert!(has(&ps, kind, needle), "missing {kind:?} {needle}\n{ps:#?}");
    }
    assert!(ps.iter().all(|p| p.line.is_some()), "{ps:#?}");
}

#[test]
fn broken_zip() {
    let e = load_with(fixture("broken.ssp"), &opts()).unwrap_err();
    assert!(matches!(e, SystemError::Archive { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("broken.ssp: broken SSP archive: not a readable zip file"),
        "{e}"
    );
    // A zip without SystemStructure.ssd at its root.
    let p = fmu_dir().join("no_ssd.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    z.start_file(
        "sub/SystemStructure.ssd",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    std::io::Write::write_all(&mut z, b"<x/>").unwrap();
    z.finish().unwrap();
    let e = load_with(&p, &opts()).unwrap_err();
    assert!(
        e.to_string().contains(
            "expected SystemStructure.ssd at the archive root, found: sub/SystemStructure.ssd"
        ),
        "{e}"
    );
}

#[test]
fn threads_unpack_the_same_archive() {
    // A fresh archive (unique content), so that no earlier run has unpacked it.
    let d = fmu_dir().join("threads");
    std::fs::create_dir_all(&d).unwrap();
    for f in ["good.ssd", "crane.ssv", "modes.ssv"] {
        std::fs::copy(fixture(f), d.join(f)).unwrap();
    }
    let nonce = format!("{:?}", std::time::SystemTime::now());
    let text = std::fs::read_to_string(d.join("good.ssd")).unwrap();
    std::fs::write(
        d.join("good.ssd"),
        text.replace("name=\"good\"", &format!("name=\"good {nonce}\"")),
    )
    .unwrap();
    let out = d.join("threads.ssp");
    ssp::pack(d.join("good.ssd"), fmu_dir(), &out).unwrap();
    let handles: Vec<_> = (0..4)
        .map(|_| {
            let out = out.clone();
            std::thread::spawn(move || {
                load_with(
                    &out,
                    &LoadOptions {
                        fmu_dirs: vec![],
                        require_fmus: true,
                    },
                )
            })
        })
        .collect();
    for h in handles {
        let l = h.join().unwrap().unwrap();
        assert!(l.system.components.iter().all(|c| c.fmu.is_file()));
    }
}

#[test]
fn truncated_archive() {
    let d = fmu_dir();
    let good = d.join("for_truncation.ssp");
    ssp::pack(fixture("good.ssd"), &d, &good).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let cut = d.join("truncated.ssp");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = load_with(&cut, &opts()).unwrap_err();
    assert!(matches!(e, SystemError::Archive { .. }), "{e}");
    assert!(
        e.to_string().contains("truncated.ssp: broken SSP archive"),
        "{e}"
    );
}

#[test]
fn invalid_xml_names_the_line() {
    let e = load_with(fixture("invalid_xml.ssd"), &opts()).unwrap_err();
    assert!(matches!(e, SystemError::Xml { line: 7, .. }), "{e}");
    assert!(
        e.to_string().starts_with(&format!(
            "{}:7: invalid XML:",
            fixture("invalid_xml.ssd").display()
        )),
        "{e}"
    );
}

#[test]
fn osp_step_ratio_must_be_an_integer() {
    let e = load_with(fixture("bad_ratio_osp.xml"), &opts()).unwrap_err();
    match &e {
        SystemError::StepRatio {
            simulator,
            line,
            ratio,
            ..
        } => {
            assert_eq!((simulator.as_str(), *line), ("wave", 6));
            assert!((ratio - 2.5).abs() < 1e-12);
        }
        other => panic!("{other}"),
    }
    assert!(
        e.to_string()
            .contains("stepSize 0.0125 is not an integer multiple of BaseStepSize 0.005"),
        "{e}"
    );
}

#[test]
fn schema_errors_name_element_and_expectation() {
    let d = fmu_dir();
    let cases: &[(&str, &str, &str)] = &[
        ("a.ssd", "<ssd:SystemStructureDescription xmlns:ssd=\"urn:wrong\" version=\"1.0\"/>", "expected <ssd:SystemStructureDescription"),
        (
            "b.ssd",
            "<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\">\n<ssd:System name=\"s\"><ssd:Elements>\n<ssd:Component source=\"x.fmu\"/></ssd:Elements></ssd:System></ssd:SystemStructureDescription>",
            "b.ssd:3: <ssd:Component>: missing attribute name",
        ),
        (
            "c.ssd",
            "<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\">\n<ssd:System name=\"s\"/>\n<ssd:DefaultExperiment stopTime=\"ten\"/></ssd:SystemStructureDescription>",
            "c.ssd:3: <ssd:DefaultExperiment>: attribute stopTime: expected a number (xs:double), found 'ten'",
        ),
        (
            "d.xml",
            "<OspSystemStructure xmlns=\"http://opensimulationplatform.com/MSMI/OSPSystemStructure\" version=\"0.1\">\n<Simulators>\n<Simulator name=\"w\" source=\"wave.fmu\"><InitialValues><InitialValue variable=\"a\"><Real value=\"x\"/></InitialValue></InitialValues></Simulator></Simulators></OspSystemStructure>",
            "d.xml:3: <Real>: w.a: expected a number (xs:double), found value=\"x\"",
        ),
        ("e.txt", "", "unknown system file type"),
    ];
    for (name, text, needle) in cases {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let e = load_with(&p, &opts()).unwrap_err();
        assert!(e.to_string().contains(needle), "{name}: {e}");
    }
}

#[test]
fn missing_model_description_and_no_detail() {
    let s = load_with(fixture("good.ssd"), &opts()).unwrap().system;
    let e = check_with(&s, None, &mds()[..2]).unwrap_err();
    assert_eq!(e.problems().len(), 1);
    assert_eq!(e.problems()[0].kind, ProblemKind::MissingModelDescription);
    assert!(e.problems()[0].line.is_none());
}

// ---- examples/salvage -------------------------------------------------------------------

fn salvage(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/salvage")
        .join(name)
}

fn structure_only() -> LoadOptions {
    LoadOptions {
        fmu_dirs: vec![],
        require_fmus: false,
    }
}

/// The value a component ends up with for `var` (the last one given).
fn final_value<'a>(s: &'a SystemStructure, inst: &str, var: &str) -> Option<&'a Value> {
    let c = s.components.iter().find(|c| c.name == inst)?;
    c.parameters
        .iter()
        .rev()
        .find(|(n, _)| n == var)
        .map(|(_, v)| v)
}

fn fmu_name(c: &Component) -> String {
    c.fmu.file_name().unwrap().to_string_lossy().into_owned()
}

#[test]
fn salvage_main_system_structure() {
    let s = load_with(salvage("SystemStructure.ssd"), &structure_only())
        .unwrap()
        .system;
    let names: Vec<&str> = s.components.iter().map(|c| c.name.as_str()).collect();
    let mut want = vec!["barge".to_string(), "sensor".into(), "predictor".into()];
    want.extend((1..=9).map(|i| format!("sahc_{i}")));
    want.extend(["slings".to_string(), "wreck".into()]);
    assert_eq!(names, want);
    assert_eq!(s.base_step, Some(0.005));
    assert_eq!(s.algorithm.as_deref(), Some("gauss-seidel"));
    for c in &s.components {
        let dec = if c.name == "sensor" || c.name == "predictor" {
            20
        } else {
            1
        };
        assert_eq!(c.decimation, dec, "{}", c.name);
    }
    assert_eq!(fmu_name(&s.components[2]), "predictor_lstm.fmu");
    // 2 barge->sensor, 2 sensor->predictor, 18 predictor->sahc, 2 barge->slings,
    // 18 sahc<->slings, 2 slings->wreck, 2 wreck->slings.
    assert_eq!(s.connections.len(), 46);
    for i in 1..=9 {
        let sahc = format!("sahc_{i}");
        assert_eq!(
            final_value(&s, &sahc, "x_position"),
            Some(&Value::Real(-50.0 + 10.0 * i as f64))
        );
        assert_eq!(final_value(&s, &sahc, "mode"), Some(&Value::Integer(2)));
        let into = |v: &str| {
            s.connections
                .iter()
                .filter(|c| c.to == ep(&sahc, v))
                .collect::<Vec<_>>()
        };
        assert_eq!(into("heave_ref")[0].from, ep("predictor", "heave_pred"));
        assert_eq!(
            into("tension")[0].from,
            ep("slings", &format!("sling[{i}].tension"))
        );
    }
    assert_eq!(
        final_value(&s, "predictor", "horizon"),
        Some(&Value::Real(3.0))
    );
}

#[test]
fn salvage_variants() {
    let main = load_with(salvage("SystemStructure.ssd"), &structure_only())
        .unwrap()
        .system;
    // The predictor swap changes only the predictor's source.
    for (file, fmu) in [
        ("predictor_ar.ssd", "predictor_ar.fmu"),
        ("predictor_wiener.ssd", "predictor_wiener.fmu"),
    ] {
        let v = load_with(salvage(file), &structure_only()).unwrap().system;
        assert_eq!(v.connections, main.connections, "{file}");
        assert_eq!(
            (v.base_step, &v.algorithm, v.stop_time),
            (main.base_step, &main.algorithm, main.stop_time)
        );
        for (a, b) in v.components.iter().zip(&main.components) {
            assert_eq!(
                (&a.name, a.decimation, &a.parameters),
                (&b.name, b.decimation, &b.parameters),
                "{file}"
            );
            if a.name == "predictor" {
                assert_eq!(fmu_name(a), fmu);
            } else {
                assert_eq!(a.fmu, b.fmu);
            }
        }
    }
    // Noise-free: barge -> predictor, no sensor, 0.6 s horizon.
    let nf = load_with(salvage("noise_free.ssd"), &structure_only())
        .unwrap()
        .system;
    assert!(nf.components.iter().all(|c| c.name != "sensor"));
    assert!(nf
        .connections
        .iter()
        .any(|c| c.from == ep("barge", "heave") && c.to == ep("predictor", "heave")));
    assert_eq!(
        final_value(&nf, "predictor", "horizon"),
        Some(&Value::Real(0.6))
    );
    // Oracle: barge oracle -> every sahc reference, no sensor or predictor.
    let or = load_with(salvage("oracle.ssd"), &structure_only())
        .unwrap()
        .system;
    assert_eq!(or.components.len(), 12);
    for i in 1..=9 {
        let r = or
            .connections
            .iter()
            .find(|c| c.to == ep(&format!("sahc_{i}"), "pitch_ref"))
            .unwrap();
        assert_eq!(r.from, ep("barge", "pitch_oracle"));
    }
    // No prediction with noise: filtered measurement -> sahc.
    let np = load_with(salvage("no_prediction_noisy.ssd"), &structure_only())
        .unwrap()
        .system;
    let r = np
        .connections
        .iter()
        .find(|c| c.to == ep("sahc_5", "heave_ref"))
        .unwrap();
    assert_eq!(r.from, ep("sensor", "heave_filtered"));
    // Modes by parameter set on top of any variant.
    for (set, mode) in [
        ("mode_none.ssv", 0),
        ("mode_phc.ssv", 1),
        ("mode_sahc.ssv", 2),
    ] {
        let mut s = main.clone();
        let applied = ssp::apply_parameter_set(&mut s, &salvage(set)).unwrap();
        assert_eq!(applied.len(), 9);
        for i in 1..=9 {
            assert_eq!(
                final_value(&s, &format!("sahc_{i}"), "mode"),
                Some(&Value::Integer(mode)),
                "{set}"
            );
        }
    }
    // A set naming an instance the system lacks is refused, and nothing is applied.
    let mut s = or.clone();
    let e = ssp::apply_parameter_set(&mut s, &salvage("predictor_noisy.ssv")).unwrap_err();
    assert!(
        e.to_string()
            .contains("parameter horizon bound on the system: expected <instance>.<variable>"),
        "{e}"
    );
    assert_eq!(s, or);
}

#[test]
fn salvage_osp_is_equivalent_to_the_ssd() {
    let ssd = load_with(salvage("SystemStructure.ssd"), &structure_only())
        .unwrap()
        .system;
    let osp = load_with(salvage("OspSystemStructure.xml"), &structure_only())
        .unwrap()
        .system;
    assert_eq!(osp.base_step, ssd.base_step);
    assert_eq!(osp.connections, ssd.connections);
    assert_eq!(osp.components.len(), ssd.components.len());
    for (a, b) in osp.components.iter().zip(&ssd.components) {
        assert_eq!(
            (&a.name, a.decimation, &a.fmu),
            (&b.name, b.decimation, &b.fmu)
        );
        let finals = |c: &Component| {
            let mut m = std::collections::BTreeMap::new();
            for (n, v) in &c.parameters {
                m.insert(n.clone(), format!("{v:?}"));
            }
            m
        };
        assert_eq!(finals(a), finals(b), "{}", a.name);
    }
}

/// The model description inside a packaged `.fmu`.
fn packaged_md(fmu: &Path) -> Option<ModelDescription> {
    let f = std::fs::File::open(fmu).ok()?;
    let mut z = zip::ZipArchive::new(f).ok()?;
    let mut text = String::new();
    std::io::Read::read_to_string(&mut z.by_name("modelDescription.xml").ok()?, &mut text).ok()?;
    modeldesc::from_xml(&fmu.display().to_string(), &text).ok()
}

/// Every salvage file checks against the packaged FMUs in `$CARGO_TARGET_DIR/fmu` (else
/// `target/fmu`), when they are there (`cargo xtask package`); otherwise the test says which
/// are missing and checks nothing.
#[test]
fn salvage_checks_against_packaged_fmus() {
    let packaged = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
        .join("fmu");
    let opts = LoadOptions {
        fmu_dirs: vec![packaged.clone()],
        require_fmus: true,
    };
    for file in [
        "SystemStructure.ssd",
        "predictor_ar.ssd",
        "predictor_wiener.ssd",
        "predictor_lstm_stream.ssd",
        "predictor_kalman.ssd",
        "noise_free_kalman.ssd",
        "prediction_ar.ssd",
        "prediction_lstm.ssd",
        "prediction_wiener.ssd",
        "noise_free.ssd",
        "no_prediction_noisy.ssd",
        "oracle.ssd",
        "OspSystemStructure.xml",
    ] {
        let l = match load_with(salvage(file), &opts) {
            Ok(l) => l,
            Err(SystemError::MissingFmu { path, .. }) => {
                eprintln!("{file}: not checked, {} is not packaged", path.display());
                continue;
            }
            Err(e) => panic!("{e}"),
        };
        let mut mds = Vec::new();
        for c in &l.system.components {
            match packaged_md(&c.fmu) {
                Some(md) => mds.push((c.name.clone(), md)),
                None => panic!(
                    "{file}: cannot read modelDescription.xml of {}",
                    c.fmu.display()
                ),
            }
        }
        if let Err(e) = check_with(&l.system, Some(&l.detail), &mds) {
            panic!("{e}");
        }
        // The same system packed into an .ssp reads back the same and checks too.
        if file.ends_with(".ssd") {
            let out = fmu_dir().join(file.replace(".ssd", ".ssp"));
            ssp::pack(salvage(file), &packaged, &out).unwrap();
            let p = load_with(
                &out,
                &LoadOptions {
                    fmu_dirs: vec![],
                    require_fmus: true,
                },
            )
            .unwrap();
            assert_eq!(p.system.connections, l.system.connections);
            check(&p.system, &mds).unwrap();
            let _ = std::fs::remove_file(&out);
        }
    }
}
