//! `modelDescription.xml` writer, in the element and attribute order of the FMI 2.0
//! `fmi2ModelDescription.xsd` (FMI 2.0.x standard, sect. 2.2):
//!
//! `fmiModelDescription` → `CoSimulation` → `UnitDefinitions` → `LogCategories` →
//! `DefaultExperiment` → `ModelVariables` → `ModelStructure` (`Outputs`, `InitialUnknowns`).
//!
//! The output is deterministic (no date, units sorted by name, variables in declaration order),
//! because the GUID is a hash of it ([`crate::guid_of`]). Elements the schema requires to be
//! non-empty (`UnitDefinitions`, `LogCategories`, `Outputs`, `InitialUnknowns`) are left out when
//! there is nothing to put in them.

use crate::types::*;
use crate::units::unit_def;
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// Serialise a description to FMI 2.0 XML (UTF-8, two-space indentation, trailing newline).
///
/// Never fails: a unit this project does not define is written as a bare `<Unit name=".."/>`,
/// a dependency naming an unknown variable is left out. [`crate::validate`] reports both.
pub fn to_xml(md: &ModelDescription) -> String {
    let mut x = String::with_capacity(4096 + 256 * md.variables.len());
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");

    // <fmiModelDescription>
    x.push_str("<fmiModelDescription");
    attr(&mut x, "fmiVersion", &md.fmi_version);
    attr(&mut x, "modelName", &md.model_name);
    attr(&mut x, "guid", &md.guid);
    opt_attr(&mut x, "description", md.description.as_deref());
    opt_attr(&mut x, "author", md.author.as_deref());
    opt_attr(&mut x, "version", md.version.as_deref());
    opt_attr(&mut x, "generationTool", md.generation_tool.as_deref());
    opt_attr(
        &mut x,
        "generationDateAndTime",
        md.generation_date_and_time.as_deref(),
    );
    opt_attr(
        &mut x,
        "variableNamingConvention",
        md.variable_naming_convention.as_deref(),
    );
    attr(&mut x, "numberOfEventIndicators", "0");
    x.push_str(">\n");

    // <CoSimulation>
    let cs = &md.co_simulation;
    x.push_str("  <CoSimulation");
    attr(&mut x, "modelIdentifier", &cs.model_identifier);
    bool_attr(&mut x, "needsExecutionTool", cs.needs_execution_tool);
    bool_attr(
        &mut x,
        "canHandleVariableCommunicationStepSize",
        cs.can_handle_variable_communication_step_size,
    );
    bool_attr(&mut x, "canInterpolateInputs", cs.can_interpolate_inputs);
    attr(
        &mut x,
        "maxOutputDerivativeOrder",
        &cs.max_output_derivative_order.to_string(),
    );
    bool_attr(&mut x, "canRunAsynchronuously", cs.can_run_asynchronuously);
    bool_attr(
        &mut x,
        "canBeInstantiatedOnlyOncePerProcess",
        cs.can_be_instantiated_only_once_per_process,
    );
    bool_attr(
        &mut x,
        "canNotUseMemoryManagementFunctions",
        cs.can_not_use_memory_management_functions,
    );
    bool_attr(&mut x, "canGetAndSetFMUstate", cs.can_get_and_set_fmu_state);
    bool_attr(&mut x, "canSerializeFMUstate", cs.can_serialize_fmu_state);
    bool_attr(
        &mut x,
        "providesDirectionalDerivative",
        cs.provides_directional_derivative,
    );
    x.push_str("/>\n");

    // <UnitDefinitions>: only the units in use, sorted by name.
    let units: BTreeSet<&str> = md.variables.iter().filter_map(|v| v.kind.unit()).collect();
    if !units.is_empty() {
        x.push_str("  <UnitDefinitions>\n");
        for name in units {
            write_unit(&mut x, name);
        }
        x.push_str("  </UnitDefinitions>\n");
    }

    // <LogCategories>
    if !md.log_categories.is_empty() {
        x.push_str("  <LogCategories>\n");
        for c in &md.log_categories {
            x.push_str("    <Category");
            attr(&mut x, "name", &c.name);
            opt_attr(&mut x, "description", c.description.as_deref());
            x.push_str("/>\n");
        }
        x.push_str("  </LogCategories>\n");
    }

    // <DefaultExperiment>
    if let Some(de) = &md.default_experiment {
        x.push_str("  <DefaultExperiment");
        opt_f64_attr(&mut x, "startTime", de.start_time);
        opt_f64_attr(&mut x, "stopTime", de.stop_time);
        opt_f64_attr(&mut x, "tolerance", de.tolerance);
        opt_f64_attr(&mut x, "stepSize", de.step_size);
        x.push_str("/>\n");
    }

    // <ModelVariables>
    x.push_str("  <ModelVariables>\n");
    for (i, v) in md.variables.iter().enumerate() {
        let _ = writeln!(x, "    <!-- {} -->", i + 1);
        write_variable(&mut x, v);
    }
    x.push_str("  </ModelVariables>\n");

    // <ModelStructure>
    x.push_str("  <ModelStructure>\n");
    let index_of = |name: &str| {
        md.variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
    };
    let outputs: Vec<(usize, &ScalarVariable)> = md
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !outputs.is_empty() {
        x.push_str("    <Outputs>\n");
        for (index, v) in &outputs {
            x.push_str("      <Unknown");
            attr(&mut x, "index", &index.to_string());
            if let Some(deps) = &v.dependencies {
                write_dependencies(&mut x, deps, &index_of);
            }
            x.push_str("/>\n");
        }
        x.push_str("    </Outputs>\n");
    }
    // FMI 2.0 sect. 2.2.8: InitialUnknowns (Co-Simulation) = outputs with initial = approx or
    // calculated, plus all calculated parameters, ordered by index. Our `dependencies` list the
    // feedthrough inputs only, not the parameters an initial value depends on, so outputs are
    // written without the attribute ("depends on all knowns"); calculated parameters carry theirs.
    let initial_unknowns: Vec<(usize, &ScalarVariable)> = md
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| is_initial_unknown(v))
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !initial_unknowns.is_empty() {
        x.push_str("    <InitialUnknowns>\n");
        for (index, v) in &initial_unknowns {
            x.push_str("      <Unknown");
            attr(&mut x, "index", &index.to_string());
            if v.causality == Causality::CalculatedParameter {
                if let Some(deps) = &v.dependencies {
                    write_dependencies(&mut x, deps, &index_of);
                }
            }
            x.push_str("/>\n");
        }
        x.push_str("    </InitialUnknowns>\n");
    }
    x.push_str("  </ModelStructure>\n");
    x.push_str("</fmiModelDescription>\n");
    x
}

/// Is `v` one of the `<InitialUnknowns>` of a Co-Simulation FMU (FMI 2.0 sect. 2.2.8)?
pub fn is_initial_unknown(v: &ScalarVariable) -> bool {
    match v.causality {
        Causality::CalculatedParameter => true,
        Causality::Output => matches!(
            v.initial
                .or_else(|| crate::builder::default_initial(v.causality, v.variability)),
            Some(Initial::Approx) | Some(Initial::Calculated)
        ),
        _ => false,
    }
}

fn write_dependencies(x: &mut String, deps: &[String], index_of: &dyn Fn(&str) -> Option<usize>) {
    let idx: Vec<String> = deps
        .iter()
        .filter_map(|d| index_of(d))
        .map(|i| i.to_string())
        .collect();
    let kinds: Vec<&str> = idx.iter().map(|_| "dependent").collect();
    attr(x, "dependencies", &idx.join(" "));
    attr(x, "dependenciesKind", &kinds.join(" "));
}

fn write_unit(x: &mut String, name: &str) {
    x.push_str("    <Unit");
    attr(x, "name", name);
    let Some(def) = unit_def(name) else {
        x.push_str("/>\n");
        return;
    };
    x.push_str(">\n      <BaseUnit");
    let b = def.base;
    for (k, e) in [
        ("kg", b.kg),
        ("m", b.m),
        ("s", b.s),
        ("A", b.a),
        ("K", b.k),
        ("mol", b.mol),
        ("cd", b.cd),
        ("rad", b.rad),
    ] {
        if e != 0 {
            attr(x, k, &e.to_string());
        }
    }
    if b.factor != 1.0 {
        attr(x, "factor", &fmt_f64(b.factor));
    }
    if b.offset != 0.0 {
        attr(x, "offset", &fmt_f64(b.offset));
    }
    x.push_str("/>\n");
    for d in def.display {
        x.push_str("      <DisplayUnit");
        attr(x, "name", d.name);
        attr(x, "factor", &fmt_f64(d.factor));
        if d.offset != 0.0 {
            attr(x, "offset", &fmt_f64(d.offset));
        }
        x.push_str("/>\n");
    }
    x.push_str("    </Unit>\n");
}

fn write_variable(x: &mut String, v: &ScalarVariable) {
    x.push_str("    <ScalarVariable");
    attr(x, "name", &v.name);
    attr(x, "valueReference", &v.value_reference.to_string());
    opt_attr(x, "description", v.description.as_deref());
    attr(x, "causality", causality_str(v.causality));
    attr(x, "variability", variability_str(v.variability));
    if let Some(i) = v.initial {
        attr(x, "initial", initial_str(i));
    }
    x.push_str(">\n      ");
    match &v.kind {
        VarKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
            nominal,
        } => {
            x.push_str("<Real");
            opt_attr(x, "unit", unit.as_deref());
            opt_attr(x, "displayUnit", display_unit.as_deref());
            opt_f64_attr(x, "min", *min);
            opt_f64_attr(x, "max", *max);
            opt_f64_attr(x, "nominal", *nominal);
            opt_f64_attr(x, "start", *start);
        }
        VarKind::Integer { start, min, max } => {
            x.push_str("<Integer");
            if let Some(m) = min {
                attr(x, "min", &m.to_string());
            }
            if let Some(m) = max {
                attr(x, "max", &m.to_string());
            }
            if let Some(s) = start {
                attr(x, "start", &s.to_string());
            }
        }
        VarKind::Boolean { start } => {
            x.push_str("<Boolean");
            if let Some(s) = start {
                attr(x, "start", if *s { "true" } else { "false" });
            }
        }
        VarKind::String { start } => {
            x.push_str("<String");
            opt_attr(x, "start", start.as_deref());
        }
    }
    x.push_str("/>\n    </ScalarVariable>\n");
}

/// FMI spelling of a causality.
pub fn causality_str(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// FMI spelling of a variability.
pub fn variability_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// FMI spelling of an `initial` value.
pub fn initial_str(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// An f64 as an `xs:double` literal: Rust's shortest round-trip form (`{:?}`, which switches to
/// exponent notation below 1e-5 and from 1e16 on, e.g. `1e-9`, `1e21`), with a trailing `.0`
/// dropped; non-finite values as `NaN`, `INF`, `-INF`. Parsing the text with `str::parse::<f64>`
/// gives back the same bits (except the sign/payload of NaN).
pub fn fmt_f64(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "INF".into() } else { "-INF".into() };
    }
    let s = format!("{v:?}");
    match s.strip_suffix(".0") {
        Some(t) => t.to_string(),
        None => s,
    }
}

/// Escape an attribute value: quick-xml's `escape` (`< > & ' "`), plus tab/newline/carriage
/// return as character references so that attribute-value normalisation does not turn them
/// into spaces, and other C0 control characters (not allowed in XML 1.0) replaced by U+FFFD.
pub fn escape_attr(s: &str) -> String {
    let e = quick_xml::escape::escape(s);
    if !e.chars().any(|c| (c as u32) < 0x20) {
        return e.into_owned();
    }
    let mut out = String::with_capacity(e.len() + 8);
    for c in e.chars() {
        match c {
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

fn attr(x: &mut String, key: &str, value: &str) {
    x.push(' ');
    x.push_str(key);
    x.push_str("=\"");
    x.push_str(&escape_attr(value));
    x.push('"');
}

fn opt_attr(x: &mut String, key: &str, value: Option<&str>) {
    if let Some(v) = value {
        attr(x, key, v);
    }
}

fn bool_attr(x: &mut String, key: &str, value: bool) {
    attr(x, key, if value { "true" } else { "false" });
}

fn opt_f64_attr(x: &mut String, key: &str, value: Option<f64>) {
    if let Some(v) = value {
        attr(x, key, &fmt_f64(v));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builder::Builder;

    #[test]
    fn f64_literals_are_xs_double_and_round_trip() {
        for (v, s) in [
            (0.0, "0"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (1e-9, "1e-9"),
            (1e21, "1e21"),
            (4.66e6, "4660000"),
            (0.1, "0.1"),
            (57.29577951308232, "57.29577951308232"),
            (f64::INFINITY, "INF"),
            (f64::NEG_INFINITY, "-INF"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(fmt_f64(v), s, "{v}");
        }
        for v in [
            1e300,
            -1e-300,
            123_456_789.123_456_79,
            f64::MIN_POSITIVE,
            f64::MAX,
            5e-324,
            1e16,
            1e15,
        ] {
            let s = fmt_f64(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
            // xs:double lexical space: no "inf", no leading '+', mantissa digits then optional exponent.
            assert!(
                s.chars().all(|c| c.is_ascii_digit() || "-.e".contains(c)),
                "{s}"
            );
        }
    }

    #[test]
    fn attributes_are_escaped() {
        assert_eq!(
            escape_attr("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(
            escape_attr("line1\nline2\t\r\u{1}"),
            "line1&#10;line2&#9;&#13;\u{FFFD}"
        );
    }

    #[test]
    fn element_order_and_structure() {
        let mut b = Builder::new("demo", "A <demo> & \"test\"");
        b.default_experiment(0.0, 10.0, 0.01);
        b.real(0, "k", Causality::Parameter, Variability::Fixed)
            .unit("N/m")
            .start(1e3);
        b.real(1, "u", Causality::Input, Variability::Continuous)
            .unit("N")
            .start(0.0);
        b.real(2, "y", Causality::Output, Variability::Continuous)
            .unit("m")
            .display_unit("mm")
            .depends_on(&["u"]);
        b.real(3, "z", Causality::Output, Variability::Continuous)
            .unit("rad")
            .depends_on(&[]);
        b.real(4, "w", Causality::Output, Variability::Continuous)
            .start(1.0);
        let xml = to_xml(&b.finish());
        let order = [
            "<fmiModelDescription",
            "<CoSimulation",
            "<UnitDefinitions>",
            "<LogCategories>",
            "<DefaultExperiment",
            "<ModelVariables>",
            "<ModelStructure>",
            "<Outputs>",
            "<InitialUnknowns>",
        ];
        let pos: Vec<usize> = order
            .iter()
            .map(|t| xml.find(t).unwrap_or_else(|| panic!("{t} missing:\n{xml}")))
            .collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{xml}");
        assert!(xml.contains("description=\"A &lt;demo&gt; &amp; &quot;test&quot;\""));
        assert!(
            xml.contains(
                "<Unknown index=\"3\" dependencies=\"2\" dependenciesKind=\"dependent\"/>"
            ),
            "{xml}"
        );
        assert!(
            xml.contains("<Unknown index=\"4\" dependencies=\"\" dependenciesKind=\"\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("<Unknown index=\"5\"/>\n    </Outputs>"),
            "{xml}"
        );
        // w has initial=exact: not an initial unknown.
        let iu = &xml[xml.find("<InitialUnknowns>").unwrap()..];
        assert!(
            iu.contains("index=\"3\"") && iu.contains("index=\"4\"") && !iu.contains("index=\"5\""),
            "{iu}"
        );
        assert!(!xml.contains("generationDateAndTime"));
        assert!(!xml.contains("<Derivatives"));
        assert!(!xml.contains("<TypeDefinitions"));
        // Units in use only, sorted.
        let ud =
            &xml[xml.find("<UnitDefinitions>").unwrap()..xml.find("</UnitDefinitions>").unwrap()];
        let names: Vec<&str> = ud
            .match_indices("<Unit name=\"")
            .map(|(i, _)| &ud[i + 12..i + 12 + ud[i + 12..].find('"').unwrap()])
            .collect();
        assert_eq!(names, ["N", "N/m", "m", "rad"]);
        assert!(
            ud.contains("<DisplayUnit name=\"mm\" factor=\"1000\"/>"),
            "{ud}"
        );
        assert!(
            ud.contains("<DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>"),
            "{ud}"
        );
    }

    #[test]
    fn no_outputs_no_empty_elements() {
        let mut b = Builder::new("p", "params only");
        b.real(0, "k", Causality::Parameter, Variability::Fixed)
            .start(1.0);
        let xml = to_xml(&b.finish());
        assert!(!xml.contains("<Outputs"));
        assert!(!xml.contains("<InitialUnknowns"));
        assert!(!xml.contains("<UnitDefinitions"));
        assert!(xml.contains("<ModelStructure>\n  </ModelStructure>"));
    }

    #[test]
    fn deterministic() {
        let mk = || {
            let mut b = Builder::new("d", "d");
            for i in 0..50 {
                b.real(
                    i,
                    &format!("x[{}]", i + 1),
                    Causality::Output,
                    Variability::Continuous,
                )
                .unit(if i % 2 == 0 { "m" } else { "Pa" });
            }
            b.finish()
        };
        assert_eq!(to_xml(&mk()), to_xml(&mk()));
    }
}
