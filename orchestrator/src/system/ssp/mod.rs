//! SSP 1.0 reader (Modelica Association, *System Structure and Parameterization* 1.0, 2019):
//! `.ssd` system structure descriptions, `.ssv` parameter sets and `.ssp` archives, and
//! [`pack`], which assembles an `.ssp` from an `.ssd`, its `.ssv` files and the packaged FMUs.
//!
//! Supported subset (anything else is refused with a [`SystemError::Schema`] naming it):
//! - one `<ssd:System>` whose `<ssd:Elements>` are `<ssd:Component>`s of type
//!   `application/x-fmu-sharedlibrary` (no nested systems, no signal dictionaries);
//! - `<ssd:Connectors>` with `<ssc:Real unit>`/`Integer`/`Boolean`/`String`/`Enumeration` types
//!   (compared with the model description by [`super::check()`]);
//! - `<ssd:ParameterBindings>` on components and on the system, with `source="x.ssv"` (relative
//!   to the `.ssd`) or inline `<ssd:ParameterValues><ssv:ParameterSet>`, and `prefix` (only
//!   parameters whose names start with it apply, with the prefix removed). On the system level a
//!   parameter is named `instance.variable`. Order of application: each component's bindings in
//!   document order, then the system's, so a system-level set overrides a component's defaults;
//! - `<ssd:Connection startElement startConnector endElement endConnector>` between components,
//!   optionally with `<ssc:LinearTransformation factor offset>` (`to = factor * from + offset`);
//! - `<ssd:DefaultExperiment startTime stopTime>`;
//! - the annotation `<ssc:Annotation type="com.sahc.cosim">` (this project's own, namespace
//!   [`NS_SAHC`]), in the `<ssd:Annotations>` of the root, the system or the default experiment:
//!
//! ```xml
//! <ssc:Annotation type="com.sahc.cosim">
//!   <sahc:CoSimulation xmlns:sahc="urn:sahc-cosim:ssp-annotation:1"
//!                      baseStepSize="0.005" algorithm="gauss-seidel">
//!     <sahc:Component name="sensor" decimation="20"/>   <!-- steps every 20 base steps -->
//!   </sahc:CoSimulation>
//! </ssc:Annotation>
//! ```
//!   `baseStepSize` \[s\] and `algorithm` are optional; components not listed have decimation 1.
//!
//! An `.ssp` is a zip with `SystemStructure.ssd` at its root. With
//! [`LoadOptions::require_fmus`] it is unpacked, within [`crate::archive`]'s limits, into the
//! process's private scratch directory ([`crate::scratch`], mode 0700, removed at exit), once
//! per archive content (SHA-256) and process, and each [`Component::fmu`] points there. The
//! FMUs of an archive must be members of it (relative `source`, no `..`) unless
//! [`crate::archive::Policy::allow_external_fmus`] is set.

use std::collections::BTreeMap;
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use super::error::SystemError;
use super::xml::{self, Element};
use super::{
    find_fmu, parse_bool, parse_double, resolve_source, Component, Connection, Connector, Detail,
    Endpoint, LoadOptions, Loaded, Loc, SystemStructure, Value,
};

/// Name of the description at the root of an `.ssp`.
pub const SSD_NAME: &str = "SystemStructure.ssd";
/// SSP 1.0 namespaces.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Namespace of this project's co-simulation annotation.
pub const NS_SAHC: &str = "urn:sahc-cosim:ssp-annotation:1";
/// `type` of this project's `<ssc:Annotation>`.
pub const ANNOTATION_TYPE: &str = "com.sahc.cosim";
/// The only component type read.
pub const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The only parameter binding type read.
pub const SSV_TYPE: &str = "application/x-ssp-parameter-set";

/// Where the `.ssd`'s relative references (FMUs, `.ssv`) are looked up.
enum Files {
    /// A directory: the `.ssd`'s own, or an unpacked archive (then `archive` labels messages).
    Dir {
        dir: PathBuf,
        archive: Option<String>,
    },
    /// Members of an archive held in memory (structure-only reading: no FMU is unpacked).
    Zip {
        archive: PathBuf,
        label: String,
        members: BTreeMap<String, Vec<u8>>,
    },
}

fn member_name(src: &str) -> String {
    let s = src.strip_prefix("file:").unwrap_or(src).replace('\\', "/");
    let mut s = s.as_str();
    while let Some(r) = s.strip_prefix("./") {
        s = r;
    }
    s.to_string()
}

impl Files {
    fn label(&self, src: &str) -> String {
        match self {
            Files::Dir { dir, archive: None } => resolve_source(dir, src).display().to_string(),
            Files::Dir {
                archive: Some(a), ..
            } => format!("{a}!{}", member_name(src)),
            Files::Zip { label, .. } => format!("{label}!{}", member_name(src)),
        }
    }
    fn path(&self, src: &str) -> PathBuf {
        match self {
            Files::Dir { dir, .. } => resolve_source(dir, src),
            Files::Zip { archive, .. } => archive.join(member_name(src)),
        }
    }
    fn read(&self, src: &str) -> std::io::Result<String> {
        match self {
            Files::Dir { dir, .. } => {
                crate::input::read_text(&resolve_source(dir, src), crate::input::MAX_TEXT_BYTES)
            }
            Files::Zip { members, .. } => match members.get(&member_name(src)) {
                Some(b) => String::from_utf8(b.clone()).map_err(|e| {
                    std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string())
                }),
                None => Err(std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "no such member in the archive",
                )),
            },
        }
    }
    /// An archive's FMU must be one of its members unless the policy allows otherwise.
    fn confined(&self, src: &str) -> Result<(), String> {
        let in_archive = matches!(
            self,
            Files::Zip { .. }
                | Files::Dir {
                    archive: Some(_),
                    ..
                }
        );
        if !in_archive || crate::archive::policy().allow_external_fmus {
            return Ok(());
        }
        let name = member_name(src);
        if name.is_empty()
            || name.starts_with('/')
            || src.starts_with("file://")
            || name.split('/').any(|s| s == "..")
        {
            return Err(format!(
                "source=\"{src}\": expected a member of the archive (a relative path without ..); sahc-master --allow-external-fmus accepts FMUs outside it"
            ));
        }
        Ok(())
    }

    /// The FMU's path; `None` if it must exist and does not.
    fn fmu(&self, src: &str, opts: &LoadOptions) -> Option<PathBuf> {
        match self {
            Files::Dir {
                dir,
                archive: Some(_),
            } if !crate::archive::policy().allow_external_fmus => {
                // Only the member itself: no search by name in other directories.
                let p = dir.join(member_name(src));
                if p.is_file() || !opts.require_fmus {
                    Some(super::absolute(&p))
                } else {
                    None
                }
            }
            Files::Dir { dir, .. } => match find_fmu(dir, src, opts) {
                Some(p) => Some(p),
                None if !opts.require_fmus => Some(super::absolute(&resolve_source(dir, src))),
                None => None,
            },
            Files::Zip { archive, .. } => Some(super::absolute(&archive.join(member_name(src)))),
        }
    }
}

fn req<'a>(file: &str, el: &'a Element, name: &str) -> Result<&'a str, SystemError> {
    el.attr(name)
        .ok_or_else(|| SystemError::schema(file, el, format!("missing attribute {name}")))
}

fn opt_f64(file: &str, el: &Element, name: &str) -> Result<Option<f64>, SystemError> {
    match el.attr(name) {
        None => Ok(None),
        Some(s) => parse_double(s).map(Some).ok_or_else(|| {
            SystemError::schema(
                file,
                el,
                format!("attribute {name}: expected a number (xs:double), found '{s}'"),
            )
        }),
    }
}

fn loc(file: &str, el: &Element) -> Loc {
    Loc {
        file: file.to_string(),
        line: el.line,
    }
}

/// One value read from a parameter set: name, value, where, and the `unit` of an `ssv:Real`.
pub type Param = (String, Value, Loc, Option<String>);

/// Read the `<ssv:Parameter>`s of a `<ssv:ParameterSet>` element.
fn parameter_set(file: &str, set: &Element) -> Result<Vec<Param>, SystemError> {
    if !set.is(NS_SSV, "ParameterSet") {
        return Err(SystemError::schema(
            file,
            set,
            format!(
                "expected <ssv:ParameterSet xmlns:ssv=\"{NS_SSV}\">, found <{}> in namespace '{}'",
                set.qname, set.ns
            ),
        ));
    }
    let mut out = Vec::new();
    for params in set.children_named(NS_SSV, "Parameters") {
        for p in &params.children {
            if !p.is(NS_SSV, "Parameter") {
                return Err(SystemError::schema(file, p, "expected <ssv:Parameter>"));
            }
            let name = req(file, p, "name")?;
            let Some(v) = p.children.iter().find(|c| c.ns == NS_SSV) else {
                return Err(SystemError::schema(
                    file,
                    p,
                    format!("parameter {name}: expected a value element <ssv:Real|Integer|Boolean|String value>"),
                ));
            };
            let raw = req(file, v, "value")?;
            let bad = |what: &str| {
                SystemError::schema(
                    file,
                    v,
                    format!("parameter {name}: expected {what}, found value=\"{raw}\""),
                )
            };
            let value = match v.name.as_str() {
                "Real" => Value::Real(parse_double(raw).ok_or_else(|| bad("a number (xs:double)"))?),
                "Integer" => Value::Integer(raw.trim().parse().map_err(|_| bad("a 32-bit integer"))?),
                "Boolean" => Value::Boolean(parse_bool(raw).ok_or_else(|| bad("true or false"))?),
                "String" => Value::String(raw.to_string()),
                other => {
                    return Err(SystemError::schema(
                        file,
                        v,
                        format!("parameter {name}: value type {other} not supported (expected Real, Integer, Boolean or String)"),
                    ))
                }
            };
            let unit = if v.name == "Real" {
                v.attr("unit").map(str::to_string)
            } else {
                None
            };
            out.push((name.to_string(), value, loc(file, p), unit));
        }
    }
    Ok(out)
}

/// Read one `.ssv` file's text.
pub fn parse_ssv(file: &str, text: &str) -> Result<Vec<Param>, SystemError> {
    let root = xml::parse(file, text)?;
    parameter_set(file, &root)
}

/// The parameters an `<ssd:ParameterBindings>` gives, in order; `refs` collects `.ssv` sources.
fn bindings(
    file: &str,
    el: &Element,
    files: &Files,
    refs: &mut Vec<String>,
) -> Result<Vec<Param>, SystemError> {
    let mut out = Vec::new();
    for b in &el.children {
        if !b.is(NS_SSD, "ParameterBinding") {
            return Err(SystemError::schema(
                file,
                b,
                "expected <ssd:ParameterBinding>",
            ));
        }
        let ty = b.attr("type").unwrap_or(SSV_TYPE);
        if ty != SSV_TYPE {
            return Err(SystemError::schema(
                file,
                b,
                format!("type=\"{ty}\" not supported: expected {SSV_TYPE}"),
            ));
        }
        if b.attr("sourceBase").is_some_and(|s| s != "SSD") {
            return Err(SystemError::schema(
                file,
                b,
                "sourceBase=\"component\" not supported: expected SSD",
            ));
        }
        if b.child(NS_SSD, "ParameterMapping").is_some() {
            return Err(SystemError::schema(
                file,
                b,
                "<ssd:ParameterMapping> not supported",
            ));
        }
        let inline = b.child(NS_SSD, "ParameterValues");
        let params = match (b.attr("source"), inline) {
            (Some(_), Some(_)) => {
                return Err(SystemError::schema(
                    file,
                    b,
                    "both source and <ssd:ParameterValues> given: expected one",
                ))
            }
            (None, None) => {
                return Err(SystemError::schema(
                    file,
                    b,
                    "expected a source attribute or <ssd:ParameterValues>",
                ))
            }
            (Some(src), None) => {
                let text = files.read(src).map_err(|e| SystemError::MissingFile {
                    file: file.to_string(),
                    line: b.line,
                    element: b.qname.clone(),
                    path: files.path(src),
                    source: e,
                })?;
                refs.push(src.to_string());
                parse_ssv(&files.label(src), &text)?
            }
            (None, Some(pv)) => {
                let Some(set) = pv.children.first() else {
                    return Err(SystemError::schema(
                        file,
                        pv,
                        "expected <ssv:ParameterSet> inside",
                    ));
                };
                parameter_set(file, set)?
            }
        };
        let prefix = b.attr("prefix").unwrap_or("");
        out.extend(
            params.into_iter().filter_map(|(n, v, l, u)| {
                n.strip_prefix(prefix).map(|s| (s.to_string(), v, l, u))
            }),
        );
    }
    Ok(out)
}

/// Give `full` = `instance.variable` its value (the longest instance name that prefixes it
/// wins, since variable names contain dots too). Returns (instance, variable).
fn assign_system_parameter(
    components: &mut [Component],
    full: &str,
    value: Value,
    l: &Loc,
) -> Result<(String, String), SystemError> {
    let target = components
        .iter_mut()
        .filter(|c| {
            full.len() > c.name.len() + 1
                && full.starts_with(&c.name)
                && full.as_bytes()[c.name.len()] == b'.'
        })
        .max_by_key(|c| c.name.len());
    let Some(c) = target else {
        return Err(SystemError::Schema {
            file: l.file.clone(),
            line: l.line,
            element: "ssv:Parameter".into(),
            message: format!(
                "parameter {full} bound on the system: expected <instance>.<variable> naming a component of the system"
            ),
        });
    };
    let var = full[c.name.len() + 1..].to_string();
    c.parameters.push((var.clone(), value));
    Ok((c.name.clone(), var))
}

/// Apply a system-level parameter set (names `instance.variable`, e.g. `sahc_3.mode`) on top of
/// a loaded structure: its values are appended to each component's parameters, so they win.
/// This is how a scenario switches e.g. the compensation mode (`mode_phc.ssv`) without another
/// `.ssd`. Returns the (instance, variable, where) of each value applied, in order; on error
/// nothing is applied.
pub fn apply_parameter_set(
    sys: &mut SystemStructure,
    ssv: &Path,
) -> Result<Vec<(String, String, Loc)>, SystemError> {
    let file = ssv.display().to_string();
    let text = crate::input::read_text(ssv, crate::input::MAX_TEXT_BYTES).map_err(|e| {
        SystemError::Io {
            file: file.clone(),
            source: e,
        }
    })?;
    let mut components = sys.components.clone();
    let mut applied = Vec::new();
    for (full, value, l, _) in parse_ssv(&file, &text)? {
        let (i, v) = assign_system_parameter(&mut components, &full, value, &l)?;
        applied.push((i, v, l));
    }
    sys.components = components;
    Ok(applied)
}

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

/// The references a description makes, for [`pack`].
#[derive(Default)]
struct Refs {
    fmus: Vec<(String, String, usize)>, // (instance, source, line)
    ssvs: Vec<String>,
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

fn parse_ssd(
    file: &str,
    text: &str,
    files: &Files,
    opts: &LoadOptions,
    source: PathBuf,
) -> Result<(Loaded, Refs), SystemError> {
    let root = xml::parse(file, text)?;
    if !root.is(NS_SSD, "SystemStructureDescription") {
        return Err(SystemError::schema(
            file,
            &root,
            format!(
                "expected <ssd:SystemStructureDescription xmlns:ssd=\"{NS_SSD}\">, found <{}> in namespace '{}'",
                root.qname, root.ns
            ),
        ));
    }
    let version = req(file, &root, "version")?;
    if !(version == "1.0" || version.starts_with("1.0.")) {
        return Err(SystemError::schema(
            file,
            &root,
            format!("version=\"{version}\": expected 1.0"),
        ));
    }
    let Some(system) = root.child(NS_SSD, "System") else {
        return Err(SystemError::schema(
            file,
            &root,
            "expected an <ssd:System> child",
        ));
    };
    let mut refs = Refs::default();
    let mut detail = Detail {
        file: file.to_string(),
        ..Detail::default()
    };
    let mut components: Vec<Component> = Vec::new();

    // Components.
    for elements in system.children_named(NS_SSD, "Elements") {
        for el in &elements.children {
            if !el.is(NS_SSD, "Component") {
                return Err(SystemError::schema(
                    file,
                    el,
                    "not supported: expected <ssd:Component> (nested systems and signal dictionaries are not read)",
                ));
            }
            let name = req(file, el, "name")?;
            let src = req(file, el, "source")?;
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
                        format!(
                            "component {name}: implementation=\"{imp}\": expected CoSimulation"
                        ),
                    ));
                }
            }
            files
                .confined(src)
                .map_err(|m| SystemError::schema(file, el, format!("component {name}: {m}")))?;
            let fmu = files
                .fmu(src, opts)
                .ok_or_else(|| SystemError::MissingFmu {
                    file: file.to_string(),
                    line: el.line,
                    instance: name.to_string(),
                    source_attr: src.to_string(),
                    path: files.path(src),
                    searched: opts.fmu_dirs.clone(),
                })?;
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
            components.push(Component {
                name: name.to_string(),
                fmu,
                decimation: 1,
                parameters,
            });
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

    // Connections.
    let mut connections = Vec::new();
    for conns in system.children_named(NS_SSD, "Connections") {
        for c in &conns.children {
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
            connections.push(Connection {
                from,
                to,
                factor,
                offset,
            });
        }
    }

    // Default experiment.
    let (mut start_time, mut stop_time) = (None, None);
    if let Some(de) = root.child(NS_SSD, "DefaultExperiment") {
        start_time = opt_f64(file, de, "startTime")?;
        stop_time = opt_f64(file, de, "stopTime")?;
    }

    // Co-simulation annotation.
    let mut found = Vec::new();
    sahc_annotations(&root, &mut found);
    sahc_annotations(system, &mut found);
    if let Some(de) = root.child(NS_SSD, "DefaultExperiment") {
        sahc_annotations(de, &mut found);
    }
    let (mut base_step, mut algorithm) = (None, None);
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
    if let Some(a) = found.first() {
        let Some(cs) = a.child(NS_SAHC, "CoSimulation") else {
            return Err(SystemError::schema(
                file,
                a,
                format!("expected <sahc:CoSimulation xmlns:sahc=\"{NS_SAHC}\"> inside the {ANNOTATION_TYPE} annotation"),
            ));
        };
        base_step = opt_f64(file, cs, "baseStepSize")?;
        if let Some(h) = base_step {
            if !(h.is_finite() && h > 0.0) {
                return Err(SystemError::schema(
                    file,
                    cs,
                    format!("baseStepSize=\"{h}\": expected a positive step in s"),
                ));
            }
        }
        algorithm = cs.attr("algorithm").map(str::to_string);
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
    }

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

fn archive_err(file: &str, message: String) -> SystemError {
    SystemError::Archive {
        file: file.to_string(),
        message,
    }
}

/// Open an archive for reading: a regular file only (a FIFO would block the open).
fn open_archive(
    file: &str,
    path: &Path,
) -> Result<zip::ZipArchive<std::io::BufReader<fs::File>>, SystemError> {
    let io = |e: std::io::Error| SystemError::Io {
        file: file.to_string(),
        source: e,
    };
    let meta = fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    let f = fs::File::open(path).map_err(io)?;
    zip::ZipArchive::new(std::io::BufReader::new(f))
        .map_err(|e| archive_err(file, format!("not a readable zip file: {e}")))
}

/// SHA-256 of a file, read in blocks.
fn sha256_file(path: &Path) -> std::io::Result<[u8; 32]> {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    let mut f = fs::File::open(path)?;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(h.finalize().into())
}

/// Archives this process has unpacked, by the SHA-256 of their bytes (a sweep loading one
/// `.ssp` per case unpacks it once). The directories are private to the process.
static UNPACKED: std::sync::Mutex<BTreeMap<[u8; 32], PathBuf>> =
    std::sync::Mutex::new(BTreeMap::new());

/// Unpack the archive at `path` into a private directory of this process (or return the one
/// it was unpacked to before, if its content is the same).
fn unpack(file: &str, path: &Path) -> Result<PathBuf, SystemError> {
    let digest = sha256_file(path).map_err(|e| SystemError::Io {
        file: file.to_string(),
        source: e,
    })?;
    // Held while unpacking: threads of a sweep wait for the first one instead of unpacking twice.
    let mut cache = UNPACKED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(d) = cache.get(&digest) {
        if d.join(SSD_NAME).is_file() {
            return Ok(d.clone());
        }
    }
    let mut zip = open_archive(file, path)?;
    let limits = crate::archive::policy().limits;
    let dir = crate::archive::extract(&mut zip, "ssp-", &limits)
        .map_err(|m| archive_err(file, m))?
        .keep();
    cache.insert(digest, dir.clone());
    Ok(dir)
}

/// Read an `.ssp` archive.
pub fn read_archive(path: &Path, opts: &LoadOptions) -> Result<Loaded, SystemError> {
    let file = path.display().to_string();
    let mut zip = open_archive(&file, path)?;
    if zip.by_name(SSD_NAME).is_err() {
        let names: Vec<&str> = zip.file_names().take(8).collect();
        return Err(archive_err(
            &file,
            format!(
                "expected {SSD_NAME} at the archive root, found: {}",
                names.join(", ")
            ),
        ));
    }
    let ssd_label = format!("{file}!{SSD_NAME}");
    let (files, text) = if opts.require_fmus {
        let dir = unpack(&file, path)?;
        let text = crate::input::read_text(&dir.join(SSD_NAME), crate::input::MAX_TEXT_BYTES)
            .map_err(|e| archive_err(&file, format!("{SSD_NAME}: {e}")))?;
        (
            Files::Dir {
                dir,
                archive: Some(file.clone()),
            },
            text,
        )
    } else {
        let limits = crate::archive::policy().limits;
        if zip.len() > limits.max_entries {
            return Err(archive_err(
                &file,
                format!(
                    "{} members, at most {} accepted (sahc-master --archive-limits entries=N raises the limit)",
                    zip.len(),
                    limits.max_entries
                ),
            ));
        }
        let mut members = BTreeMap::new();
        let mut total = 0u64;
        for i in 0..zip.len() {
            let m = zip
                .by_index(i)
                .map_err(|e| archive_err(&file, format!("member #{i}: {e}")))?;
            let name = m.name().to_string();
            if name.ends_with(".ssd") || name.ends_with(".ssv") {
                let max = crate::input::MAX_TEXT_BYTES;
                let mut data = Vec::new();
                m.take(max + 1)
                    .read_to_end(&mut data)
                    .map_err(|e| archive_err(&file, format!("member {name}: {e}")))?;
                if data.len() as u64 > max {
                    return Err(archive_err(
                        &file,
                        format!("member {name}: larger than {max} bytes, the most accepted"),
                    ));
                }
                total += data.len() as u64;
                if total > limits.max_bytes {
                    return Err(archive_err(
                        &file,
                        format!("the system files unpack to more than {} bytes (--archive-limits bytes=N raises the limit)", limits.max_bytes),
                    ));
                }
                members.insert(member_name(&name), data);
            }
        }
        let text = members
            .get(SSD_NAME)
            .and_then(|b| String::from_utf8(b.clone()).ok())
            .ok_or_else(|| archive_err(&file, format!("{SSD_NAME} is not UTF-8 text")))?;
        (
            Files::Zip {
                archive: path.to_path_buf(),
                label: file.clone(),
                members,
            },
            text,
        )
    };
    Ok(parse_ssd(&ssd_label, &text, &files, opts, path.to_path_buf())?.0)
}

/// Assemble an `.ssp` archive: `ssd` (a `.ssd` file, or a directory holding
/// `SystemStructure.ssd`) is stored as `SystemStructure.ssd` at the root, with each component's
/// parameter values and the OSP step annotations added for other SSP tools
/// ([`super::ssp_export`]); every `.ssv` it binds
/// is stored under its relative path; every component's FMU is stored under its `source` path
/// (e.g. `resources/barge_motion.fmu`), taken from beside the `.ssd` if there, else from
/// `fmu_dir` by file name (the packaged `target/fmu/<id>.fmu`). Written atomically to `out`.
///
/// Example (the salvage system with the packaged FMUs):
/// `pack("examples/salvage/SystemStructure.ssd", "target/fmu", "target/salvage.ssp")`.
pub fn pack(
    ssd: impl AsRef<Path>,
    fmu_dir: impl AsRef<Path>,
    out: impl AsRef<Path>,
) -> Result<PathBuf, SystemError> {
    let ssd = ssd.as_ref();
    let ssd = if ssd.is_dir() {
        ssd.join(SSD_NAME)
    } else {
        ssd.to_path_buf()
    };
    let (fmu_dir, out) = (fmu_dir.as_ref(), out.as_ref());
    let file = ssd.display().to_string();
    let text = fs::read_to_string(&ssd).map_err(|e| SystemError::Io {
        file: file.clone(),
        source: e,
    })?;
    let dir = ssd
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let opts = LoadOptions {
        fmu_dirs: vec![fmu_dir.to_path_buf()],
        require_fmus: false,
    };
    let files = Files::Dir {
        dir: dir.clone(),
        archive: None,
    };
    let (loaded, refs) = parse_ssd(&file, &text, &files, &opts, ssd.clone())?;
    // parameters on each component, OSP step annotations (super::ssp_export)
    let packed = super::ssp_export::packed_ssd(&file, &text, &loaded)?;

    let out_s = out.display().to_string();
    let wio = |e: std::io::Error| SystemError::Io {
        file: out_s.clone(),
        source: e,
    };
    let wzip = |e: zip::result::ZipError| SystemError::Io {
        file: out_s.clone(),
        source: std::io::Error::other(e),
    };
    // An exclusive temporary file (O_EXCL, random name, never a symlink followed) in the
    // destination's directory, renamed over `out` at the end.
    let out_dir = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".sahc-pack-")
        .suffix(".tmp")
        .tempfile_in(&out_dir)
        .map_err(wio)?;
    let tmp_path = tmp.path().to_path_buf();
    crate::scratch::register_file(&tmp_path);
    let mut zw = zip::ZipWriter::new(tmp);
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let result = (|| {
        zw.start_file(SSD_NAME, deflate).map_err(wzip)?;
        zw.write_all(packed.as_bytes()).map_err(wio)?;
        let mut done = std::collections::BTreeSet::new();
        for src in &refs.ssvs {
            let name = member_name(src);
            if name.starts_with('/') || name.split('/').any(|s| s == "..") {
                return Err(SystemError::Schema {
                    file: file.clone(),
                    line: 1,
                    element: "ssd:ParameterBinding".into(),
                    message: format!(
                        "source=\"{src}\": expected a path inside the archive (relative, no ..)"
                    ),
                });
            }
            if done.insert(name.clone()) {
                let data = fs::read(resolve_source(&dir, src)).map_err(|e| SystemError::Io {
                    file: resolve_source(&dir, src).display().to_string(),
                    source: e,
                })?;
                zw.start_file(name.as_str(), deflate).map_err(wzip)?;
                zw.write_all(&data).map_err(wio)?;
            }
        }
        for (instance, src, line) in &refs.fmus {
            let name = member_name(src);
            if name.starts_with('/') || name.split('/').any(|s| s == "..") {
                return Err(SystemError::Schema {
                    file: file.clone(),
                    line: *line,
                    element: "ssd:Component".into(),
                    message: format!("component {instance}: source=\"{src}\": expected a path inside the archive (relative, no ..)"),
                });
            }
            if !done.insert(name.clone()) {
                continue;
            }
            let path = find_fmu(&dir, src, &opts).ok_or_else(|| SystemError::MissingFmu {
                file: file.clone(),
                line: *line,
                instance: instance.clone(),
                source_attr: src.clone(),
                path: resolve_source(&dir, src),
                searched: vec![fmu_dir.to_path_buf()],
            })?;
            let data = fs::read(&path).map_err(|e| SystemError::Io {
                file: path.display().to_string(),
                source: e,
            })?;
            zw.start_file(name.as_str(), stored).map_err(wzip)?;
            zw.write_all(&data).map_err(wio)?;
        }
        let tmp = zw.finish().map_err(wzip)?;
        tmp.persist(out).map_err(|e| wio(e.error))?;
        Ok(())
    })();
    crate::scratch::unregister_file(&tmp_path);
    result.map(|()| out.to_path_buf())
}

/// The [`Detail`] of the file `source` names, read again without touching FMUs (used by
/// [`super::check()`] for line numbers and SSD connectors). `None` if it cannot be read.
pub(crate) fn detail_of(source: &Path) -> Option<Detail> {
    let opts = LoadOptions {
        fmu_dirs: Vec::new(),
        require_fmus: false,
    };
    super::load_with(source, &opts).ok().map(|l| l.detail)
}
