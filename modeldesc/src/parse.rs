//! `modelDescription.xml` parser, for our own FMUs and for third-party ones (Reference-FMUs,
//! pythonfmu, Modelica tools).
//!
//! quick-xml reads the file into a small element tree (names, unescaped attributes, byte
//! offsets); the tree is then interpreted per the FMI 2.0 schema. Unknown elements
//! (`ModelExchange`, `VendorAnnotations`, `Annotations`, `SourceFiles`, `Derivatives`) are
//! skipped. `declaredType` references into `<TypeDefinitions>` are resolved, so a variable's
//! `unit`/`displayUnit`/`min`/`max`/`nominal` come from its type when it does not state them.
//! `<Enumeration>` variables are read as Integer (that is how FMI 2.0 accesses them).
//!
//! `<ModelStructure><Outputs>` dependencies (1-based indices) become variable names in
//! [`ScalarVariable::dependencies`]; an absent attribute gives `None` ("depends on all"). For
//! calculated parameters the `<InitialUnknowns>` entry supplies them.
//!
//! Errors name the file, the line and what was expected.
//!
//! Bounded for files from other vendors: elements nest at most [`MAX_DEPTH`] deep (vendor
//! annotations included), and the tree is dropped without recursion.

use crate::types::*;
use crate::units::BaseUnit;
use quick_xml::events::{BytesStart, Event};
use std::collections::BTreeMap;

/// A description that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    /// `message` starts with `line N:` where the position is known.
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

/// Parse FMI 2.0 XML. `file` only names the source in error messages.
pub fn from_xml(file: &str, xml: &str) -> Result<ModelDescription, ParseError> {
    let root = read_tree(file, xml)?;
    let cx = Cx { file, xml };
    cx.model_description(&root)
}

/// One `<Unit>` of `<UnitDefinitions>` as a file declares it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedUnit {
    pub name: String,
    /// `None` when the unit has no `<BaseUnit>`.
    pub base: Option<BaseUnit>,
    /// `(name, factor, offset)` of each `<DisplayUnit>`.
    pub display: Vec<(String, f64, f64)>,
}

/// The `<UnitDefinitions>` of a model description (empty if it has none).
pub fn parse_units(file: &str, xml: &str) -> Result<Vec<ParsedUnit>, ParseError> {
    let root = read_tree(file, xml)?;
    let cx = Cx { file, xml };
    cx.expect_root(&root)?;
    let mut out = Vec::new();
    for ud in root.children_named("UnitDefinitions") {
        for u in ud.children_named("Unit") {
            let name = cx.req(u, "name")?.to_string();
            let base = match u.children_named("BaseUnit").next() {
                None => None,
                Some(b) => {
                    let i = |k: &str| cx.opt_parse::<i32>(b, k).map(|v| v.unwrap_or(0));
                    Some(BaseUnit {
                        kg: i("kg")?,
                        m: i("m")?,
                        s: i("s")?,
                        a: i("A")?,
                        k: i("K")?,
                        mol: i("mol")?,
                        cd: i("cd")?,
                        rad: i("rad")?,
                        factor: cx.opt_f64(b, "factor")?.unwrap_or(1.0),
                        offset: cx.opt_f64(b, "offset")?.unwrap_or(0.0),
                    })
                }
            };
            let mut display = Vec::new();
            for d in u.children_named("DisplayUnit") {
                display.push((
                    cx.req(d, "name")?.to_string(),
                    cx.opt_f64(d, "factor")?.unwrap_or(1.0),
                    cx.opt_f64(d, "offset")?.unwrap_or(0.0),
                ));
            }
            out.push(ParsedUnit {
                name,
                base,
                display,
            });
        }
    }
    Ok(out)
}

/// 1-based line of byte offset `pos` in `xml`.
pub fn line_of(xml: &str, pos: usize) -> usize {
    let end = pos.min(xml.len());
    xml.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Deepest element nesting accepted (the root is depth 1); FMI 2.0 itself nests 5 deep.
pub const MAX_DEPTH: usize = 256;

#[derive(Debug)]
struct Elem {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Elem>,
    /// Byte offset of the end of the start tag (for line numbers).
    pos: usize,
}

impl Drop for Elem {
    /// Without recursion: a deep tree must not exhaust the stack while it is freed.
    fn drop(&mut self) {
        let mut pending = std::mem::take(&mut self.children);
        while let Some(mut e) = pending.pop() {
            pending.append(&mut e.children);
        }
    }
}

impl Elem {
    fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    }
    fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Elem> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn err(file: &str, xml: &str, pos: usize, msg: impl std::fmt::Display) -> ParseError {
    ParseError::Invalid {
        file: file.into(),
        message: format!("line {}: {msg}", line_of(xml, pos)),
    }
}

fn elem_of(file: &str, xml: &str, e: &BytesStart, pos: usize) -> Result<Elem, ParseError> {
    let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|x| {
            err(
                file,
                xml,
                pos,
                format!("<{name}>: malformed attribute: {x}"),
            )
        })?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|x| {
                err(
                    file,
                    xml,
                    pos,
                    format!("<{name} {key}=...>: bad escape in value: {x}"),
                )
            })?
            .into_owned();
        attrs.push((key, value));
    }
    Ok(Elem {
        name,
        attrs,
        children: Vec::new(),
        pos,
    })
}

fn read_tree(file: &str, xml: &str) -> Result<Elem, ParseError> {
    let mut r = quick_xml::Reader::from_str(xml);
    r.config_mut().trim_text(true);
    r.config_mut().check_end_names = true;
    let mut stack: Vec<Elem> = Vec::new();
    let mut root: Option<Elem> = None;
    loop {
        let ev = r.read_event();
        let pos = r.buffer_position() as usize;
        let ev = match ev {
            Ok(ev) => ev,
            Err(e) => {
                let at = r.error_position() as usize;
                return Err(err(file, xml, at, format!("malformed XML: {e}")));
            }
        };
        match ev {
            Event::Start(_) | Event::Empty(_) if stack.len() >= MAX_DEPTH => {
                return Err(err(
                    file,
                    xml,
                    pos,
                    format!("elements nested more than {MAX_DEPTH} deep; at most {MAX_DEPTH} levels accepted"),
                ))
            }
            Event::Start(e) => stack.push(elem_of(file, xml, &e, pos.saturating_sub(1))?),
            Event::Empty(e) => {
                let el = elem_of(file, xml, &e, pos.saturating_sub(1))?;
                match stack.last_mut() {
                    Some(p) => p.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => {
                        return Err(err(
                            file,
                            xml,
                            pos,
                            "a second root element; expected one <fmiModelDescription>",
                        ))
                    }
                }
            }
            Event::End(_) => {
                let Some(el) = stack.pop() else {
                    return Err(err(file, xml, pos, "closing tag without an opening one"));
                };
                match stack.last_mut() {
                    Some(p) => p.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => {
                        return Err(err(
                            file,
                            xml,
                            pos,
                            "a second root element; expected one <fmiModelDescription>",
                        ))
                    }
                }
            }
            Event::Text(t) => {
                if stack.is_empty() && !t.iter().all(|b| b.is_ascii_whitespace()) {
                    return Err(err(file, xml, pos, "text outside the root element"));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(err(
            file,
            xml,
            xml.len(),
            format!("unexpected end of file, expected </{}>", open.name),
        ));
    }
    root.ok_or_else(|| {
        err(
            file,
            xml,
            0,
            "no root element, expected <fmiModelDescription>",
        )
    })
}

/// Attributes of a `<SimpleType>`'s type element that a variable inherits.
#[derive(Default, Clone)]
struct TypeDef {
    kind: String,
    unit: Option<String>,
    display_unit: Option<String>,
    min: Option<String>,
    max: Option<String>,
    nominal: Option<String>,
}

struct Cx<'a> {
    file: &'a str,
    xml: &'a str,
}

impl Cx<'_> {
    fn err(&self, e: &Elem, msg: impl std::fmt::Display) -> ParseError {
        err(self.file, self.xml, e.pos, msg)
    }
    fn req<'e>(&self, e: &'e Elem, k: &str) -> Result<&'e str, ParseError> {
        e.attr(k)
            .ok_or_else(|| self.err(e, format!("<{}>: required attribute {k} missing", e.name)))
    }
    fn parse_val<T: std::str::FromStr>(
        &self,
        e: &Elem,
        k: &str,
        v: &str,
        what: &str,
    ) -> Result<T, ParseError> {
        v.trim()
            .parse::<T>()
            .map_err(|_| self.err(e, format!("<{} {k}=\"{v}\">: expected {what}", e.name)))
    }
    fn opt_parse<T: std::str::FromStr>(&self, e: &Elem, k: &str) -> Result<Option<T>, ParseError> {
        e.attr(k)
            .map(|v| self.parse_val(e, k, v, "an integer"))
            .transpose()
    }
    fn opt_f64(&self, e: &Elem, k: &str) -> Result<Option<f64>, ParseError> {
        e.attr(k).map(|v| self.f64_of(e, k, v)).transpose()
    }
    fn f64_of(&self, e: &Elem, k: &str, v: &str) -> Result<f64, ParseError> {
        let t = v.trim();
        // xs:double spells infinity INF; Rust also accepts inf/infinity, which is harmless.
        self.parse_val(e, k, t, "a number (xs:double)")
    }
    fn opt_bool(&self, e: &Elem, k: &str) -> Result<Option<bool>, ParseError> {
        match e.attr(k).map(str::trim) {
            None => Ok(None),
            Some("true") | Some("1") => Ok(Some(true)),
            Some("false") | Some("0") => Ok(Some(false)),
            Some(v) => Err(self.err(
                e,
                format!("<{} {k}=\"{v}\">: expected true or false", e.name),
            )),
        }
    }
    /// First of several spellings (FMI 2.0 writes `FMUstate`; some tools write `FMUState`).
    fn opt_bool_any(&self, e: &Elem, ks: &[&str]) -> Result<Option<bool>, ParseError> {
        for k in ks {
            if let Some(b) = self.opt_bool(e, k)? {
                return Ok(Some(b));
            }
        }
        Ok(None)
    }

    fn expect_root(&self, root: &Elem) -> Result<(), ParseError> {
        if root.name != "fmiModelDescription" {
            return Err(self.err(
                root,
                format!(
                    "root element <{}>, expected <fmiModelDescription>",
                    root.name
                ),
            ));
        }
        Ok(())
    }

    fn model_description(&self, root: &Elem) -> Result<ModelDescription, ParseError> {
        self.expect_root(root)?;
        let fmi_version = self.req(root, "fmiVersion")?.to_string();
        if !fmi_version.starts_with("2.") && fmi_version != "2" {
            return Err(self.err(
                root,
                format!("fmiVersion=\"{fmi_version}\", expected an FMI 2.0 description"),
            ));
        }
        let opt = |k: &str| root.attr(k).map(str::to_string);

        let cs_el = root.children_named("CoSimulation").next().ok_or_else(|| {
            self.err(root, "no <CoSimulation> element: expected a Co-Simulation FMU (Model Exchange only is not supported)")
        })?;
        let b = |k: &str| self.opt_bool(cs_el, k).map(|v| v.unwrap_or(false));
        let co_simulation = CoSimulationCaps {
            model_identifier: self.req(cs_el, "modelIdentifier")?.to_string(),
            needs_execution_tool: b("needsExecutionTool")?,
            can_handle_variable_communication_step_size: b(
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: b("canInterpolateInputs")?,
            max_output_derivative_order: self
                .opt_parse::<u32>(cs_el, "maxOutputDerivativeOrder")?
                .unwrap_or(0),
            can_run_asynchronuously: b("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: b("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: b("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: self
                .opt_bool_any(cs_el, &["canGetAndSetFMUstate", "canGetAndSetFMUState"])?
                .unwrap_or(false),
            can_serialize_fmu_state: self
                .opt_bool_any(cs_el, &["canSerializeFMUstate", "canSerializeFMUState"])?
                .unwrap_or(false),
            provides_directional_derivative: b("providesDirectionalDerivative")?,
        };

        let mut log_categories = Vec::new();
        for lc in root.children_named("LogCategories") {
            for c in lc.children_named("Category") {
                log_categories.push(LogCategory {
                    name: self.req(c, "name")?.to_string(),
                    description: c.attr("description").map(str::to_string),
                });
            }
        }

        let default_experiment = match root.children_named("DefaultExperiment").next() {
            None => None,
            Some(d) => Some(DefaultExperiment {
                start_time: self.opt_f64(d, "startTime")?,
                stop_time: self.opt_f64(d, "stopTime")?,
                tolerance: self.opt_f64(d, "tolerance")?,
                step_size: self.opt_f64(d, "stepSize")?,
            }),
        };

        let mut types: BTreeMap<String, TypeDef> = BTreeMap::new();
        for td in root.children_named("TypeDefinitions") {
            for st in td.children_named("SimpleType") {
                let name = self.req(st, "name")?.to_string();
                let Some(t) = st.children.first() else {
                    return Err(self.err(st, format!("<SimpleType name=\"{name}\">: expected a Real, Integer, Boolean, String or Enumeration child")));
                };
                let a = |k: &str| t.attr(k).map(str::to_string);
                types.insert(
                    name,
                    TypeDef {
                        kind: t.name.clone(),
                        unit: a("unit"),
                        display_unit: a("displayUnit"),
                        min: a("min"),
                        max: a("max"),
                        nominal: a("nominal"),
                    },
                );
            }
        }

        let mv = root
            .children_named("ModelVariables")
            .next()
            .ok_or_else(|| self.err(root, "no <ModelVariables> element"))?;
        let mut variables = Vec::new();
        for sv in &mv.children {
            if sv.name != "ScalarVariable" {
                continue;
            }
            variables.push(self.variable(sv, &types)?);
        }

        if let Some(ms) = root.children_named("ModelStructure").next() {
            for outs in ms.children_named("Outputs") {
                for u in outs.children_named("Unknown") {
                    let (i, deps) = self.unknown(u, &variables)?;
                    variables[i].dependencies = deps;
                }
            }
            for iu in ms.children_named("InitialUnknowns") {
                for u in iu.children_named("Unknown") {
                    let (i, deps) = self.unknown(u, &variables)?;
                    if variables[i].causality == Causality::CalculatedParameter {
                        variables[i].dependencies = deps;
                    }
                }
            }
        }

        Ok(ModelDescription {
            fmi_version,
            model_name: self.req(root, "modelName")?.to_string(),
            guid: self.req(root, "guid")?.to_string(),
            description: opt("description"),
            author: opt("author"),
            version: opt("version"),
            generation_tool: opt("generationTool"),
            generation_date_and_time: opt("generationDateAndTime"),
            variable_naming_convention: opt("variableNamingConvention"),
            co_simulation,
            log_categories,
            default_experiment,
            variables,
        })
    }

    /// `(0-based variable index, dependency names)` of an `<Unknown>`.
    fn unknown(
        &self,
        u: &Elem,
        vars: &[ScalarVariable],
    ) -> Result<(usize, Option<Vec<String>>), ParseError> {
        let n = vars.len();
        let index_of = |k: &str, s: &str| -> Result<usize, ParseError> {
            let i: usize = self.parse_val(u, k, s, "a 1-based ScalarVariable index")?;
            if i == 0 || i > n {
                return Err(self.err(
                    u,
                    format!("<Unknown {k}=...>: index {i} out of range, expected 1..={n}"),
                ));
            }
            Ok(i - 1)
        };
        let i = index_of("index", self.req(u, "index")?)?;
        let deps = match u.attr("dependencies") {
            None => None,
            Some(d) => Some(
                d.split_ascii_whitespace()
                    .map(|s| index_of("dependencies", s).map(|j| vars[j].name.clone()))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        Ok((i, deps))
    }

    fn variable(
        &self,
        sv: &Elem,
        types: &BTreeMap<String, TypeDef>,
    ) -> Result<ScalarVariable, ParseError> {
        let name = self.req(sv, "name")?.to_string();
        let value_reference: u32 = self.parse_val(
            sv,
            "valueReference",
            self.req(sv, "valueReference")?,
            "an unsigned 32-bit integer",
        )?;
        let causality = match sv.attr("causality").unwrap_or("local") {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            c => return Err(self.err(sv, format!("variable '{name}': causality=\"{c}\", expected parameter, calculatedParameter, input, output, local or independent"))),
        };
        let variability = match sv.attr("variability").unwrap_or("continuous") {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            "continuous" => Variability::Continuous,
            c => return Err(self.err(sv, format!("variable '{name}': variability=\"{c}\", expected constant, fixed, tunable, discrete or continuous"))),
        };
        let initial = match sv.attr("initial") {
            None => None,
            Some("exact") => Some(Initial::Exact),
            Some("approx") => Some(Initial::Approx),
            Some("calculated") => Some(Initial::Calculated),
            Some(c) => {
                return Err(self.err(
                    sv,
                    format!(
                        "variable '{name}': initial=\"{c}\", expected exact, approx or calculated"
                    ),
                ))
            }
        };
        let t = sv
            .children
            .iter()
            .find(|c| matches!(c.name.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration"))
            .ok_or_else(|| self.err(sv, format!("variable '{name}': expected a <Real>, <Integer>, <Boolean>, <String> or <Enumeration> child")))?;
        let declared = match t.attr("declaredType") {
            None => None,
            Some(dt) => Some(types.get(dt).ok_or_else(|| {
                self.err(t, format!("variable '{name}': declaredType=\"{dt}\" is not a <SimpleType> of <TypeDefinitions>"))
            })?),
        };
        if let Some(d) = declared {
            if d.kind != t.name {
                return Err(self.err(
                    t,
                    format!(
                        "variable '{name}': <{}> with a declaredType of kind <{}>",
                        t.name, d.kind
                    ),
                ));
            }
        }
        // Attribute on the variable, else inherited from its declared type.
        let get = |k: &str| -> Option<String> {
            t.attr(k).map(str::to_string).or_else(|| {
                declared.and_then(|d| match k {
                    "unit" => d.unit.clone(),
                    "displayUnit" => d.display_unit.clone(),
                    "min" => d.min.clone(),
                    "max" => d.max.clone(),
                    "nominal" => d.nominal.clone(),
                    _ => None,
                })
            })
        };
        let f = |k: &str| get(k).map(|v| self.f64_of(t, k, &v)).transpose();
        let int = |k: &str| {
            get(k)
                .map(|v| self.parse_val::<i32>(t, k, &v, "a 32-bit integer"))
                .transpose()
        };
        let kind = match t.name.as_str() {
            "Real" => VarKind::Real {
                unit: get("unit"),
                display_unit: get("displayUnit"),
                start: f("start")?,
                min: f("min")?,
                max: f("max")?,
                nominal: f("nominal")?,
            },
            "Integer" | "Enumeration" => VarKind::Integer {
                start: int("start")?,
                min: int("min")?,
                max: int("max")?,
            },
            "Boolean" => VarKind::Boolean {
                start: self.opt_bool(t, "start")?,
            },
            _ => VarKind::String {
                start: t.attr("start").map(str::to_string),
            },
        };
        Ok(ScalarVariable {
            name,
            value_reference,
            description: sv.attr("description").map(str::to_string),
            causality,
            variability,
            initial,
            kind,
            dependencies: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
            e.contains("trunc.xml")
                && e.contains("unexpected end of file, expected </ModelVariables>"),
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
            e.contains("valueReference=\"three\"")
                && e.contains("expected an unsigned 32-bit integer"),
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
}
