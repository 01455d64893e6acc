//! The `.ssd` system structure description: its components (with connectors and parameter
//! bindings), system-level bindings, connections, default experiment and this project's
//! co-simulation annotation (base step, algorithm, decimations).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::super::attr::{loc, opt_f64, req};
use super::super::error::SystemError;
use super::super::xml::{self, Element};
use super::super::{
    Component, Connection, Connector, Detail, Endpoint, LoadOptions, Loaded, SystemStructure,
};
use super::files::Files;
use super::ssv::{assign_system_parameter, bindings};
use super::{ANNOTATION_TYPE, FMU_TYPE, NS_SAHC, NS_SSC, NS_SSD};

/// The references a description makes, for [`super::pack`].
#[derive(Default)]
pub(super) struct Refs {
    /// (instance, source, line) of each component.
    pub(super) fmus: Vec<(String, String, usize)>,
    pub(super) ssvs: Vec<String>,
}

/// Read an `.ssd` (relative references resolve against its directory).
pub fn read_ssd(path: &Path, opts: &LoadOptions) -> Result<Loaded, SystemError> {
    let file = path.display().to_string();
    let text = crate::input::read_text(path, crate::input::MAX_TEXT_BYTES).map_err(|e| {
        SystemError::Io {
            file: file.clone(),
            source: e,
        }
    })?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let files = Files::Dir { dir, archive: None };
    Ok(parse_ssd(&file, &text, &files, opts, path.to_path_buf())?.0)
}

/// Parse the text of an `.ssd` named `file`, its references looked up in `files`.
pub(super) fn parse_ssd(
    file: &str,
    text: &str,
    files: &Files,
    opts: &LoadOptions,
    source: PathBuf,
) -> Result<(Loaded, Refs), SystemError> {
    let root = xml::parse(file, text)?;
    let system = system_element(file, &root)?;
    let mut refs = Refs::default();
    let mut detail = Detail {
        file: file.to_string(),
        ..Detail::default()
    };
    let mut components: Vec<Component> = Vec::new();
    for elements in system.children_named(NS_SSD, "Elements") {
        for el in &elements.children {
            components.push(component(file, el, files, opts, &mut refs, &mut detail)?);
        }
    }
    // System-level parameter bindings: `instance.variable`.
    for pb in system.children_named(NS_SSD, "ParameterBindings") {
        for (full, value, l, unit) in bindings(file, pb, files, &mut refs.ssvs)? {
            let (instance, var) = assign_system_parameter(&mut components, &full, value, &l)?;
            if let Some(u) = unit {
                detail
                    .parameter_units
                    .push((instance.clone(), var.clone(), u, l.clone()));
            }
            detail.parameters.push((instance, var, l));
        }
    }
    let mut connections = Vec::new();
    for conns in system.children_named(NS_SSD, "Connections") {
        for c in &conns.children {
            connections.push(connection(file, c, &mut detail)?);
        }
    }
    let (mut start_time, mut stop_time) = (None, None);
    if let Some(de) = root.child(NS_SSD, "DefaultExperiment") {
        start_time = opt_f64(file, de, "startTime")?;
        stop_time = opt_f64(file, de, "stopTime")?;
    }
    let (base_step, algorithm) = cosim_annotation(file, &root, system, &mut components)?;
    let system = SystemStructure {
        source,
        components,
        connections,
        base_step,
        start_time,
        stop_time,
        algorithm,
    };
    Ok((Loaded { system, detail }, refs))
}

/// The one `<ssd:System>` of an SSP 1.0 `<ssd:SystemStructureDescription>` root.
fn system_element<'a>(file: &str, root: &'a Element) -> Result<&'a Element, SystemError> {
    if !root.is(NS_SSD, "SystemStructureDescription") {
        return Err(SystemError::schema(
            file,
            root,
            format!(
                "expected <ssd:SystemStructureDescription xmlns:ssd=\"{NS_SSD}\">, found <{}> in namespace '{}'",
                root.qname, root.ns
            ),
        ));
    }
    let version = req(file, root, "version")?;
    if !(version == "1.0" || version.starts_with("1.0.")) {
        return Err(SystemError::schema(
            file,
            root,
            format!("version=\"{version}\": expected 1.0"),
        ));
    }
    root.child(NS_SSD, "System")
        .ok_or_else(|| SystemError::schema(file, root, "expected an <ssd:System> child"))
}

/// One `<ssd:Component>`: its FMU, connectors and parameter bindings.
fn component(
    file: &str,
    el: &Element,
    files: &Files,
    opts: &LoadOptions,
    refs: &mut Refs,
    detail: &mut Detail,
) -> Result<Component, SystemError> {
    if !el.is(NS_SSD, "Component") {
        return Err(SystemError::schema(
            file,
            el,
            "not supported: expected <ssd:Component> (nested systems and signal dictionaries are not read)",
        ));
    }
    let name = req(file, el, "name")?;
    let src = req(file, el, "source")?;
    let fmu = component_fmu(file, el, name, src, files, opts)?;
    refs.fmus.push((name.to_string(), src.to_string(), el.line));
    if let Some(cs) = el.child(NS_SSD, "Connectors") {
        detail.declares_connectors.push(name.to_string());
        for c in &cs.children {
            if !c.is(NS_SSD, "Connector") {
                return Err(SystemError::schema(file, c, "expected <ssd:Connector>"));
            }
            detail.connectors.push(connector(file, name, c)?);
        }
    }
    let mut parameters = Vec::new();
    for pb in el.children_named(NS_SSD, "ParameterBindings") {
        for (var, value, l, unit) in bindings(file, pb, files, &mut refs.ssvs)? {
            if let Some(u) = unit {
                detail
                    .parameter_units
                    .push((name.to_string(), var.clone(), u, l.clone()));
            }
            detail.parameters.push((name.to_string(), var.clone(), l));
            parameters.push((var, value));
        }
    }
    detail.components.push((name.to_string(), loc(file, el)));
    Ok(Component {
        name: name.to_string(),
        fmu,
        decimation: 1,
        parameters,
    })
}

/// The FMU of component `name` (`source` `src`): its type and implementation checked, found
/// as `files` and `opts` say.
fn component_fmu(
    file: &str,
    el: &Element,
    name: &str,
    src: &str,
    files: &Files,
    opts: &LoadOptions,
) -> Result<PathBuf, SystemError> {
    let ty = el.attr("type").unwrap_or(FMU_TYPE);
    if ty != FMU_TYPE {
        return Err(SystemError::schema(
            file,
            el,
            format!("component {name}: type=\"{ty}\": expected {FMU_TYPE}"),
        ));
    }
    if let Some(imp) = el.attr("implementation") {
        if imp != "CoSimulation" && imp != "any" {
            return Err(SystemError::schema(
                file,
                el,
                format!("component {name}: implementation=\"{imp}\": expected CoSimulation"),
            ));
        }
    }
    files
        .confined(src)
        .map_err(|m| SystemError::schema(file, el, format!("component {name}: {m}")))?;
    files.fmu(src, opts).ok_or_else(|| SystemError::MissingFmu {
        file: file.to_string(),
        line: el.line,
        instance: name.to_string(),
        source_attr: src.to_string(),
        path: files.path(src),
        searched: opts.fmu_dirs.clone(),
    })
}

/// One `<ssd:Connector name kind>` of component `instance`, with its `ssc:` type and unit.
fn connector(file: &str, instance: &str, c: &Element) -> Result<Connector, SystemError> {
    use modeldesc::VarType;
    let name = req(file, c, "name")?;
    let kind = req(file, c, "kind")?;
    if ![
        "input",
        "output",
        "parameter",
        "calculatedParameter",
        "inout",
        "structuralParameter",
    ]
    .contains(&kind)
    {
        return Err(SystemError::schema(
            file,
            c,
            format!("connector {instance}.{name}: kind=\"{kind}\": expected input, output, parameter or calculatedParameter"),
        ));
    }
    let mut ty = None;
    let mut unit = None;
    for t in c.children.iter().filter(|t| t.ns == NS_SSC) {
        ty = match t.name.as_str() {
            "Real" => {
                unit = t.attr("unit").map(str::to_string);
                Some(VarType::Real)
            }
            "Integer" | "Enumeration" => Some(VarType::Integer),
            "Boolean" => Some(VarType::Boolean),
            "String" => Some(VarType::String),
            _ => continue,
        };
    }
    Ok(Connector {
        instance: instance.to_string(),
        name: name.to_string(),
        kind: kind.to_string(),
        ty,
        unit,
        loc: loc(file, c),
    })
}

/// One `<ssd:Connection>` between two components, with an optional
/// `<ssc:LinearTransformation>`.
fn connection(file: &str, c: &Element, detail: &mut Detail) -> Result<Connection, SystemError> {
    if !c.is(NS_SSD, "Connection") {
        return Err(SystemError::schema(file, c, "expected <ssd:Connection>"));
    }
    let (Some(se), Some(ee)) = (c.attr("startElement"), c.attr("endElement")) else {
        return Err(SystemError::schema(
            file,
            c,
            "expected startElement and endElement (connections to the system's own connectors are not supported)",
        ));
    };
    let from = Endpoint {
        instance: se.to_string(),
        variable: req(file, c, "startConnector")?.to_string(),
    };
    let to = Endpoint {
        instance: ee.to_string(),
        variable: req(file, c, "endConnector")?.to_string(),
    };
    let (mut factor, mut offset) = (1.0, 0.0);
    for t in c.children.iter().filter(|t| t.ns == NS_SSC) {
        match t.name.as_str() {
            "LinearTransformation" => {
                factor = opt_f64(file, t, "factor")?.unwrap_or(1.0);
                offset = opt_f64(file, t, "offset")?.unwrap_or(0.0);
            }
            "ConnectionGeometry" => {}
            other => {
                return Err(SystemError::schema(
                    file,
                    t,
                    format!("connection {}.{} -> {}.{}: {other} not supported (expected ssc:LinearTransformation)", from.instance, from.variable, to.instance, to.variable),
                ))
            }
        }
    }
    detail
        .connections
        .push((from.clone(), to.clone(), loc(file, c)));
    Ok(Connection {
        from,
        to,
        factor,
        offset,
    })
}

/// The `com.sahc.cosim` annotations under an `<ssd:Annotations>` parent.
fn sahc_annotations<'a>(parent: &'a Element, found: &mut Vec<&'a Element>) {
    for anns in parent.children_named(NS_SSD, "Annotations") {
        for a in anns.children_named(NS_SSC, "Annotation") {
            if a.attr("type") == Some(ANNOTATION_TYPE) {
                found.push(a);
            }
        }
    }
}

/// The co-simulation annotation (at most one, on the root, the system or the default
/// experiment): base step and algorithm, and the decimations it gives the components.
fn cosim_annotation(
    file: &str,
    root: &Element,
    system: &Element,
    components: &mut [Component],
) -> Result<(Option<f64>, Option<String>), SystemError> {
    let mut found = Vec::new();
    sahc_annotations(root, &mut found);
    sahc_annotations(system, &mut found);
    if let Some(de) = root.child(NS_SSD, "DefaultExperiment") {
        sahc_annotations(de, &mut found);
    }
    if let [first, second, ..] = found.as_slice() {
        return Err(SystemError::schema(
            file,
            second,
            format!(
                "annotation {ANNOTATION_TYPE} given twice (first at line {}): expected one",
                first.line
            ),
        ));
    }
    let Some(a) = found.first() else {
        return Ok((None, None));
    };
    let Some(cs) = a.child(NS_SAHC, "CoSimulation") else {
        return Err(SystemError::schema(
            file,
            a,
            format!("expected <sahc:CoSimulation xmlns:sahc=\"{NS_SAHC}\"> inside the {ANNOTATION_TYPE} annotation"),
        ));
    };
    let base_step = opt_f64(file, cs, "baseStepSize")?;
    if let Some(h) = base_step {
        if !(h.is_finite() && h > 0.0) {
            return Err(SystemError::schema(
                file,
                cs,
                format!("baseStepSize=\"{h}\": expected a positive step in s"),
            ));
        }
    }
    let algorithm = cs.attr("algorithm").map(str::to_string);
    decimations(file, cs, components)?;
    Ok((base_step, algorithm))
}

/// The `<sahc:Component name decimation>` entries of `<sahc:CoSimulation>`.
fn decimations(file: &str, cs: &Element, components: &mut [Component]) -> Result<(), SystemError> {
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for d in &cs.children {
        if !d.is(NS_SAHC, "Component") {
            return Err(SystemError::schema(
                file,
                d,
                "expected <sahc:Component name decimation>",
            ));
        }
        let name = req(file, d, "name")?;
        let raw = req(file, d, "decimation")?;
        let dec: u32 = match raw.trim().parse() {
            Ok(n) if n >= 1 => n,
            _ => {
                return Err(SystemError::schema(
                    file,
                    d,
                    format!("component {name}: decimation=\"{raw}\": expected an integer >= 1"),
                ))
            }
        };
        if let Some(l) = seen.insert(name, d.line) {
            return Err(SystemError::schema(
                file,
                d,
                format!("component {name}: decimation given twice (first at line {l})"),
            ));
        }
        let Some(c) = components.iter_mut().find(|c| c.name == name) else {
            return Err(SystemError::schema(
                file,
                d,
                format!("decimation for component {name}: expected the name of a component of the system"),
            ));
        };
        c.decimation = dec;
    }
    Ok(())
}
