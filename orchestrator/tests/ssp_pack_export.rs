//! `sahc-master pack` writes the parameter values on each component (libcosim applies only
//! component-level bindings, and only the first set of each) and the OSP step annotations,
//! and the packed description still reads back in sahc-master as the same system.

use orchestrator::system::{load_with, LoadOptions, SystemStructure, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const FMUS: [&str; 9] = [
    "barge_motion",
    "sensor_filter",
    "predictor_ar",
    "predictor_lstm",
    "predictor_wiener",
    "predictor_lstm_stream",
    "sahc_cylinder",
    "sling_set",
    "wreck_dynamics",
];

fn salvage(f: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/salvage")
        .join(f)
}

/// Pack `ssd` with placeholder FMU files (pack copies them; nothing here loads them).
fn pack(ssd: &str, dir: &Path) -> PathBuf {
    let fmus = dir.join("fmus");
    std::fs::create_dir_all(&fmus).unwrap();
    for f in FMUS {
        std::fs::write(fmus.join(format!("{f}.fmu")), b"placeholder").unwrap();
    }
    let out = dir.join(ssd.replace(".ssd", ".ssp"));
    orchestrator::system::ssp::pack(salvage(ssd), &fmus, &out).unwrap();
    out
}

fn structure_only(p: &Path) -> SystemStructure {
    let opts = LoadOptions {
        fmu_dirs: Vec::new(),
        require_fmus: false,
    };
    load_with(p, &opts).unwrap().system
}

/// Each component's final values: the last value given per variable.
fn final_values(sys: &SystemStructure) -> BTreeMap<(String, String), Value> {
    let mut m = BTreeMap::new();
    for c in &sys.components {
        for (v, x) in &c.parameters {
            m.insert((c.name.clone(), v.clone()), x.clone());
        }
    }
    m
}

fn packed_text(ssp: &Path) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut s = String::new();
    std::io::Read::read_to_string(&mut z.by_name("SystemStructure.ssd").unwrap(), &mut s).unwrap();
    s
}

/// The `<ssd:Component ...>` ... `</ssd:Component>` text of instance `name`.
fn component_text<'a>(text: &'a str, name: &str) -> &'a str {
    let start = text
        .find(&format!("<ssd:Component name=\"{name}\""))
        .unwrap_or_else(|| panic!("no component {name}"));
    let end = start + text[start..].find("</ssd:Component>").unwrap();
    &text[start..end]
}

#[test]
fn packed_ssd_binds_every_cylinder_position_on_its_component() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = pack("oracle.ssd", dir.path());
    let text = packed_text(&ssp);
    for (i, x) in (1..=9).zip([-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0]) {
        let c = component_text(&text, &format!("sahc_{i}"));
        assert_eq!(
            c.matches("<ssd:ParameterBinding>").count(),
            1,
            "one parameter set per component (libcosim applies only the first): {c}"
        );
        assert!(
            c.contains(&format!(
                "<ssv:Parameter name=\"x_position\"><ssv:Real value=\"{x:?}\" unit=\"m\"/>"
            )),
            "sahc_{i}.x_position = {x} m inline on the component: {c}"
        );
        assert!(
            c.contains("<ssv:Parameter name=\"mode\"><ssv:Integer value=\"2\"/>"),
            "{c}"
        );
    }
    // the system-level bindings stay (sahc-master and OMSimulator read them as well)
    assert!(text.contains("<ssd:ParameterBinding source=\"cylinders.ssv\"/>"));
    // libcosim's base step
    assert!(
        text.contains("<osp:FixedStepAlgorithm baseStepSize=\"0.005\"/>"),
        "{text}"
    );
}

#[test]
fn packed_ssp_reads_back_as_the_same_system() {
    let dir = tempfile::tempdir().unwrap();
    for ssd in [
        "oracle.ssd",
        "predictor_ar.ssd",
        "SystemStructure.ssd",
        "prediction_ar.ssd",
    ] {
        let ssp = pack(ssd, dir.path());
        let src = structure_only(&salvage(ssd));
        let packed = structure_only(&ssp);
        assert_eq!(
            final_values(&src),
            final_values(&packed),
            "{ssd}: parameters"
        );
        assert_eq!(src.connections, packed.connections, "{ssd}: connections");
        assert_eq!(src.base_step, packed.base_step, "{ssd}");
        assert_eq!(
            src.components
                .iter()
                .map(|c| (&c.name, c.decimation))
                .collect::<Vec<_>>(),
            packed
                .components
                .iter()
                .map(|c| (&c.name, c.decimation))
                .collect::<Vec<_>>(),
            "{ssd}: instances and decimations"
        );
    }
}

#[test]
fn decimated_components_carry_the_osp_step_size_hint() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = pack("predictor_ar.ssd", dir.path());
    let text = packed_text(&ssp);
    let sys = structure_only(&salvage("predictor_ar.ssd"));
    let h = sys.base_step.unwrap();
    for c in &sys.components {
        let t = component_text(&text, &c.name);
        if c.decimation > 1 {
            let hint = h * c.decimation as f64;
            assert!(
                t.contains(&format!("<osp:StepSizeHint value=\"{hint:?}\"/>")),
                "{}: decimation {} -> step size hint {hint} s: {t}",
                c.name,
                c.decimation
            );
        } else {
            assert!(!t.contains("StepSizeHint"), "{}: {t}", c.name);
        }
    }
    // the component's own binding of predictor_noisy.ssv is replaced by the merged inline set
    let p = component_text(&text, "predictor");
    assert!(!p.contains("predictor_noisy.ssv"), "{p}");
    assert!(
        p.contains("<ssv:Parameter name=\"horizon\"><ssv:Real value=\"3.0\" unit=\"s\"/>"),
        "{p}"
    );
}
