//! Parser tests: round trip with the writer, malformed input named by file and line, and
//! descriptions written by other tools.

use super::*;
use crate::types::*;
use crate::{to_xml, with_guid, Builder};

fn rich() -> ModelDescription {
    let mut b = Builder::new("rich_model", "Rich <sample> & \"quotes\"\nsecond line");
    b.default_experiment(0.0, 120.5, 1e-3);
    b.log_category("logPhysics", "Physics warnings");
    b.real(0, "mass", Causality::Parameter, Variability::Fixed)
        .unit("kg")
        .display_unit("t")
        .start(4.66e6)
        .min(1.0)
        .max(1e21)
        .nominal(1e6)
        .describe("Wreck mass");
    b.real(
        1,
        "sling[1].tension",
        Causality::Input,
        Variability::Continuous,
    )
    .unit("N")
    .start(0.0);
    b.real(
        2,
        "sling[2].tension",
        Causality::Input,
        Variability::Continuous,
    )
    .unit("N")
    .start(-1e-9);
    b.real(3, "heave", Causality::Output, Variability::Continuous)
        .unit("m")
        .depends_on(&[]);
    b.real(4, "force", Causality::Output, Variability::Continuous)
        .unit("N")
        .display_unit("kN")
        .depends_on(&["sling[1].tension", "sling[2].tension"]);
    b.real(5, "angle", Causality::Output, Variability::Continuous)
        .unit("rad")
        .display_unit("deg");
    b.real(6, "pitch0", Causality::Output, Variability::Continuous)
        .unit("rad")
        .start(0.25)
        .depends_on(&[]);
    b.real(
        7,
        "k_eff",
        Causality::CalculatedParameter,
        Variability::Fixed,
    )
    .unit("N/m")
    .depends_on(&["mass"]);
    b.real(8, "scratch", Causality::Local, Variability::Continuous);
    b.integer(0, "mode", Causality::Parameter, Variability::Fixed)
        .start_int(-3)
        .min(-5.0)
        .max(5.0);
    b.integer(1, "count", Causality::Output, Variability::Discrete)
        .depends_on(&["sling[1].tension"]);
    b.boolean(0, "enabled", Causality::Input, Variability::Discrete)
        .start_bool(true);
    b.string(0, "table_file", Causality::Parameter, Variability::Fixed)
        .start_str("rao <1>.csv");
    let mut md = b.finish();
    md.author = Some("A & B".into());
    md.co_simulation.can_interpolate_inputs = true;
    md.co_simulation.max_output_derivative_order = 2;
    md.default_experiment.as_mut().unwrap().tolerance = Some(1e-6);
    with_guid(md)
}

#[test]
fn round_trip_write_parse_equal() {
    let md = rich();
    assert_eq!(crate::validate(&md), Vec::<String>::new());
    let xml = to_xml(&md);
    let back = from_xml("rich.xml", &xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back, md);
    assert_eq!(to_xml(&back), xml);
    assert_eq!(crate::guid_of(&back), md.guid);
    // None vs Some(vec![]) survive.
    assert_eq!(back.variable("angle").unwrap().dependencies, None);
    assert_eq!(back.variable("heave").unwrap().dependencies, Some(vec![]));
    let units = parse_units("rich.xml", &xml).unwrap();
    let kg = units.iter().find(|u| u.name == "kg").unwrap();
    assert_eq!(kg.base.unwrap().kg, 1);
    assert_eq!(kg.display, vec![("t".to_string(), 1e-3, 0.0)]);
    let names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["N", "N/m", "kg", "m", "rad"]);
}

#[test]
fn malformed_xml_names_file_and_line() {
    let xml = to_xml(&rich());
    // Break a closing tag on a known line.
    let bad = xml.replacen("</ScalarVariable>", "</ScalarVariabel>", 1);
    let line = line_of(&bad, bad.find("</ScalarVariabel>").unwrap());
    let e = from_xml("broken.xml", &bad).unwrap_err().to_string();
    assert!(e.starts_with("broken.xml: line "), "{e}");
    assert!(
        e.contains(&format!("line {line}:")),
        "expected line {line}: {e}"
    );

    let cut = xml.find("  </ModelVariables>").unwrap();
    let e = from_xml("trunc.xml", &xml[..cut]).unwrap_err().to_string();
    assert!(
        e.contains("trunc.xml") && e.contains("unexpected end of file, expected </ModelVariables>"),
        "{e}"
    );
    let e = from_xml("trunc.xml", &xml[..xml.len() / 2])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("trunc.xml: line ") && e.contains("malformed XML"),
        "{e}"
    );

    let e = from_xml("x.xml", "<?xml version=\"1.0\"?>\n<foo/>")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "x.xml: line 2: root element <foo>, expected <fmiModelDescription>"
    );

    let bad = xml.replacen("valueReference=\"3\"", "valueReference=\"three\"", 1);
    let e = from_xml("vr.xml", &bad).unwrap_err().to_string();
    assert!(
        e.contains("valueReference=\"three\"") && e.contains("expected an unsigned 32-bit integer"),
        "{e}"
    );

    let bad = xml.replacen("<Unknown index=\"4\"", "<Unknown index=\"99\"", 1);
    let e = from_xml("idx.xml", &bad).unwrap_err().to_string();
    assert!(e.contains("index 99 out of range, expected 1..=13"), "{e}");

    let bad = xml.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1);
    assert!(from_xml("v3.xml", &bad)
        .unwrap_err()
        .to_string()
        .contains("expected an FMI 2.0 description"));
    assert!(from_xml("empty.xml", "")
        .unwrap_err()
        .to_string()
        .contains("no root element"));
    assert!(from_xml("attr.xml", "<fmiModelDescription a=\"1\" a=\"2\"/>").is_err());
}

/// The Reference-FMUs BouncingBall description (FMI 2.0, ME + CS), as published by
/// modelica/Reference-FMUs: TypeDefinitions with declaredType, `FMUstate` spelling,
/// Derivatives, outputs without dependencies, a variable without causality.
const BOUNCING_BALL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BouncingBall"
  description="This model calculates the trajectory, over time, of a ball dropped from a height of 1 m."
  guid="{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}"
  numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="BouncingBall" canNotUseMemoryManagementFunctions="true"
canGetAndSetFMUstate="true" canSerializeFMUstate="true">
<SourceFiles><File name="all.c"/></SourceFiles>
  </ModelExchange>
  <CoSimulation modelIdentifier="BouncingBall" canHandleVariableCommunicationStepSize="true"
canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true">
<SourceFiles><File name="all.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
<Unit name="m"><BaseUnit m="1"/></Unit>
<Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
<Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
<SimpleType name="Position"><Real quantity="Position" unit="m"/></SimpleType>
<SimpleType name="Velocity"><Real quantity="Velocity" unit="m/s"/></SimpleType>
<SimpleType name="Acceleration"><Real quantity="Acceleration" unit="m/s2"/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
<Category name="logEvents" description="Log events"/>
<Category name="logStatusError" description="Log error messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="1e-2"/>
  <ModelVariables>
<ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
  <Real/>
</ScalarVariable>
<ScalarVariable name="h" valueReference="1" causality="output" variability="continuous" initial="exact" description="Position of the ball">
  <Real start="1" declaredType="Position"/>
</ScalarVariable>
<ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated" description="Derivative of h">
  <Real derivative="2" declaredType="Velocity"/>
</ScalarVariable>
<ScalarVariable name="v" valueReference="3" causality="output" variability="continuous" initial="exact" description="Velocity of the ball">
  <Real start="0" reinit="true" declaredType="Velocity"/>
</ScalarVariable>
<ScalarVariable name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated" description="Derivative of v">
  <Real derivative="4" declaredType="Acceleration"/>
</ScalarVariable>
<ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Gravity acting on the ball">
  <Real start="-9.81" declaredType="Acceleration"/>
</ScalarVariable>
<ScalarVariable name="e" valueReference="6" causality="parameter" variability="tunable" initial="exact" description="Coefficient of restitution">
  <Real start="0.7" min="0.5" max="1"/>
</ScalarVariable>
<ScalarVariable name="v_min" valueReference="7" variability="constant" initial="exact" description="Velocity below which the ball stops bouncing">
  <Real start="0.1" declaredType="Velocity"/>
</ScalarVariable>
  </ModelVariables>
  <ModelStructure>
<Outputs>
  <Unknown index="2"/>
  <Unknown index="4"/>
</Outputs>
<Derivatives>
  <Unknown index="3"/>
  <Unknown index="5"/>
</Derivatives>
<InitialUnknowns>
  <Unknown index="3"/>
  <Unknown index="5"/>
</InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn reference_fmu_bouncing_ball() {
    let md = from_xml("BouncingBall/modelDescription.xml", BOUNCING_BALL)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(md.guid, "{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}");
    assert_eq!(md.model_identifier(), "BouncingBall");
    let cs = &md.co_simulation;
    assert!(
        cs.can_handle_variable_communication_step_size
            && cs.can_get_and_set_fmu_state
            && cs.can_serialize_fmu_state
    );
    assert!(!cs.needs_execution_tool && !cs.can_interpolate_inputs);
    assert_eq!(md.variables.len(), 8);
    let de = md.default_experiment.as_ref().unwrap();
    assert_eq!(
        (de.start_time, de.stop_time, de.step_size, de.tolerance),
        (Some(0.0), Some(3.0), Some(0.01), None)
    );
    let h = md.variable("h").unwrap();
    assert_eq!(h.causality, Causality::Output);
    assert_eq!(h.initial, Some(Initial::Exact));
    assert_eq!(h.kind.unit(), Some("m")); // from declaredType="Position"
    assert_eq!(md.variable("der(v)").unwrap().kind.unit(), Some("m/s2"));
    assert_eq!(md.variable("v_min").unwrap().causality, Causality::Local); // default
    assert_eq!(
        md.variable("v_min").unwrap().variability,
        Variability::Constant
    );
    match &md.variable("e").unwrap().kind {
        VarKind::Real {
            start,
            min,
            max,
            unit,
            ..
        } => {
            assert_eq!(
                (*start, *min, *max, unit.as_deref()),
                (Some(0.7), Some(0.5), Some(1.0), None)
            )
        }
        k => panic!("{k:?}"),
    }
    // Outputs without a dependencies attribute: depend on everything (None).
    assert_eq!(h.dependencies, None);
    assert!(md.output_depends_on("h", "anything"));
    assert_eq!(md.log_categories.len(), 2);
    let units = parse_units("bb", BOUNCING_BALL).unwrap();
    assert_eq!(units[2].name, "m/s2");
    assert_eq!(
        (units[2].base.unwrap().m, units[2].base.unwrap().s),
        (1, -2)
    );
}

#[test]
fn third_party_dependencies_and_enumerations() {
    // pythonfmu-style: dependencies on inputs, an Enumeration-typed variable, FMUState spelling.
    let xml = r#"<?xml version="1.0" encoding="utf-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PyModel" guid="abc" generationTool="PythonFMU 0.6.2">
  <CoSimulation modelIdentifier="PyModel" canGetAndSetFMUState="true"/>
  <TypeDefinitions>
<SimpleType name="Mode"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
<ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="1.5"/></ScalarVariable>
<ScalarVariable name="m" valueReference="1" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
<ScalarVariable name="y" valueReference="2" causality="output" variability="continuous"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
<Outputs><Unknown index="3" dependencies="1" dependenciesKind="dependent"/></Outputs>
  </ModelStructure>
</fmiModelDescription>"#;
    let md = from_xml("py.xml", xml).unwrap();
    assert!(md.co_simulation.can_get_and_set_fmu_state);
    assert_eq!(
        md.variable("y").unwrap().dependencies,
        Some(vec!["u".to_string()])
    );
    assert!(md.output_depends_on("y", "u"));
    assert_eq!(
        md.variable("m").unwrap().kind,
        VarKind::Integer {
            start: Some(2),
            min: None,
            max: None
        }
    );
    assert!(md.default_experiment.is_none());
}
