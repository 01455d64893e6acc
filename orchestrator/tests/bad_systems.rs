//! Bad system files through `sahc-master run`, on real FMUs (the C test binary packed with
//! model-description variants): a missing FMU, an unknown variable, type, causality and unit
//! (m vs deg) mismatches, a feedthrough cycle, a broken zip, invalid XML. Each must give a
//! named error (file, line where there is one, instance, variable, what was expected), exit
//! code 2, and leave no result file, no statistics file and no temporary file behind.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The test FMU's model description with the units of `u` / `y`, the feedthrough of `y`
/// (`"1"`: depends on `u`) and an Integer output `n`.
fn md(u_unit: &str, y_unit: &str, y_deps: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ctest" guid="{{ctest-guid}}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="ctest" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="deg"><BaseUnit rad="1" factor="0.017453292519943295"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0" unit="{u_unit}"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0" unit="{y_unit}"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="{y_deps}"/><Unknown index="4" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies=""/><Unknown index="4" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    /// A directory with `m.fmu` (u, y in m), `deg.fmu` (y in deg), `ft.fmu` (y = f(u)).
    fn new() -> Case {
        let dir = tempfile::tempdir().unwrap();
        common::build_ctest_fmu_with(dir.path(), "m.fmu", &md("m", "m", ""));
        common::build_ctest_fmu_with(dir.path(), "deg.fmu", &md("m", "deg", ""));
        common::build_ctest_fmu_with(dir.path(), "ft.fmu", &md("m", "m", "1"));
        Case { dir }
    }

    /// Write `name` with `components` (name, source) and `connections` (a.x -> b.y); returns
    /// the path and the 1-based line of each connection.
    fn ssd(
        &self,
        name: &str,
        components: &[(&str, &str)],
        connections: &[(&str, &str, &str, &str)],
    ) -> (PathBuf, Vec<usize>) {
        let mut s = String::from(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="bad"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="bad">
    <ssd:Elements>
"#,
        );
        for (c, src) in components {
            s.push_str(&format!(
                "      <ssd:Component name=\"{c}\" source=\"{src}\" type=\"application/x-fmu-sharedlibrary\"/>\n"
            ));
        }
        s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
        let mut lines = Vec::new();
        for (a, av, b, bv) in connections {
            lines.push(s.lines().count() + 1);
            s.push_str(&format!(
                "      <ssd:Connection startElement=\"{a}\" startConnector=\"{av}\" endElement=\"{b}\" endConnector=\"{bv}\"/>\n"
            ));
        }
        s.push_str(
            r#"    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#,
        );
        let p = self.dir.path().join(name);
        std::fs::write(&p, s).unwrap();
        (p, lines)
    }

    fn out(&self) -> PathBuf {
        self.dir.path().join("out.csv")
    }

    /// Run the master on `system`; returns (exit code, stderr).
    fn run(&self, system: &Path, extra: &[&str]) -> (Option<i32>, String) {
        let o = Command::new(env!("CARGO_BIN_EXE_sahc-master"))
            .arg("run")
            .arg(system)
            .args(["--stop", "0.1", "--step", "0.01", "--quiet", "--output"])
            .arg(self.out())
            .args(extra)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    }

    /// Exit code 2, every `needle` in the message, no result/stats/temporary file.
    fn expect_bad(&self, system: &Path, needles: &[String]) {
        let (code, err) = self.run(system, &[]);
        assert_eq!(code, Some(2), "{}: {err}", system.display());
        for n in needles {
            assert!(err.contains(n.as_str()), "expected {n:?} in:\n{err}");
        }
        let left: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("out.csv"))
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    }
}

fn s(x: &str) -> String {
    x.to_string()
}

#[test]
fn a_good_system_of_the_same_fmus_runs() {
    let c = Case::new();
    let (p, _) = c.ssd(
        "good.ssd",
        &[("c1", "m.fmu"), ("c2", "m.fmu"), ("d1", "deg.fmu")],
        &[("c1", "y", "c2", "u")],
    );
    let (code, err) = c.run(&p, &["--record", "c2.y,d1.y"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(c.out().is_file());
}

#[test]
fn missing_fmu() {
    let c = Case::new();
    let (p, _) = c.ssd(
        "missing.ssd",
        &[("c1", "m.fmu"), ("c2", "nosuch.fmu")],
        &[("c1", "y", "c2", "u")],
    );
    c.expect_bad(
        &p,
        &[
            s("missing.ssd:8: component c2: FMU source=\"nosuch.fmu\" not found at"),
            s("nosuch.fmu"),
        ],
    );
}

#[test]
fn unknown_variable() {
    let c = Case::new();
    let (p, l) = c.ssd(
        "unknown.ssd",
        &[("c1", "m.fmu"), ("c2", "m.fmu")],
        &[("c1", "yy", "c2", "u")],
    );
    c.expect_bad(
        &p,
        &[format!(
            "unknown.ssd:{}: connection c1.yy -> c2.u: c1 (ctest) has no variable yy",
            l[0]
        )],
    );
}

#[test]
fn type_mismatch() {
    let c = Case::new();
    let (p, l) = c.ssd(
        "type.ssd",
        &[("c1", "m.fmu"), ("c2", "m.fmu")],
        &[("c1", "n", "c2", "u")],
    );
    c.expect_bad(
        &p,
        &[format!(
            "type.ssd:{}: connection c1.n -> c2.u: type Real expected by c2.u, found Integer",
            l[0]
        )],
    );
}

#[test]
fn causality_mismatch() {
    let c = Case::new();
    let (p, l) = c.ssd(
        "causality.ssd",
        &[("c1", "m.fmu"), ("c2", "m.fmu")],
        &[("c1", "u", "c2", "u"), ("c2", "y", "c1", "y")],
    );
    c.expect_bad(
        &p,
        &[
            format!(
                "causality.ssd:{}: connection c1.u -> c2.u: c1.u is input, expected an output",
                l[0]
            ),
            format!(
                "causality.ssd:{}: connection c2.y -> c1.y: c1.y is output, expected an input",
                l[1]
            ),
        ],
    );
}

#[test]
fn unit_mismatch_m_vs_deg() {
    let c = Case::new();
    let (p, l) = c.ssd(
        "units.ssd",
        &[("d1", "deg.fmu"), ("c2", "m.fmu")],
        &[("d1", "y", "c2", "u")],
    );
    c.expect_bad(
        &p,
        &[format!(
            "units.ssd:{}: connection d1.y -> c2.u: unit m expected by c2.u, found deg",
            l[0]
        )],
    );
    // the same in an OSP file
    let osp = c.dir.path().join("OspSystemStructure.xml");
    std::fs::write(
        &osp,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>0.01</BaseStepSize>
  <Simulators>
    <Simulator name="d1" source="deg.fmu"/>
    <Simulator name="c2" source="m.fmu"/>
  </Simulators>
  <Connections>
    <VariableConnection><Variable simulator="d1" name="y"/><Variable simulator="c2" name="u"/></VariableConnection>
  </Connections>
</OspSystemStructure>
"#,
    )
    .unwrap();
    c.expect_bad(
        &osp,
        &[s(
            "OspSystemStructure.xml:9: connection d1.y -> c2.u: unit m expected by c2.u, found deg",
        )],
    );
}

#[test]
fn feedthrough_cycle_is_an_algebraic_loop() {
    let c = Case::new();
    let (p, _) = c.ssd(
        "cycle.ssd",
        &[("f1", "ft.fmu"), ("f2", "ft.fmu")],
        &[("f1", "y", "f2", "u"), ("f2", "y", "f1", "u")],
    );
    c.expect_bad(
        &p,
        &[
            s("cycle.ssd: algebraic loop"),
            s("f1.y"),
            s("f2.u"),
            s("--strong-coupling"),
        ],
    );
    // without feedthrough the same cycle is an ordinary (lagged) loop and runs
    let (p, _) = c.ssd(
        "loop.ssd",
        &[("c1", "m.fmu"), ("c2", "m.fmu")],
        &[("c1", "y", "c2", "u"), ("c2", "y", "c1", "u")],
    );
    let (code, err) = c.run(&p, &["--record", "c1.y"]);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn broken_zip() {
    let c = Case::new();
    let p = c.dir.path().join("broken.ssp");
    std::fs::write(&p, b"PK\x03\x04 this is not a zip archive").unwrap();
    c.expect_bad(&p, &[s("broken.ssp: broken SSP archive")]);
}

#[test]
fn invalid_xml() {
    let c = Case::new();
    let p = c.dir.path().join("invalid.ssd");
    std::fs::write(
        &p,
        "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" name=\"x\">\n  <ssd:System name=\"x\">\n    <ssd:Elements>\n  </ssd:System>\n</ssd:SystemStructureDescription>\n",
    )
    .unwrap();
    c.expect_bad(&p, &[s("invalid.ssd:5: invalid XML")]);
}
