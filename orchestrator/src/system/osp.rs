//! OSP system structure reader: `OspSystemStructure.xml` as libcosim reads it (schema
//! `OspSystemStructure.xsd`, version 0.1, namespace [`NS_OSP`]).
//!
//! Read: `StartTime`, `EndTime`, `BaseStepSize` \[s\], `Algorithm` (`fixedStep`, libcosim's
//! fixed-step algorithm, which sets all inputs from the previous outputs and then steps every
//! simulator, is reported as `"jacobi"`; any other name is passed on as written), each
//! `<Simulator name source stepSize>` with its `<InitialValues>`, and each
//! `<VariableConnection>` of two `<Variable simulator name [causality]>`.
//!
//! A connection is taken as first variable → second variable, unless `causality` attributes say
//! the first is the input and the second the output (libcosim orders the pair by causality;
//! the files in `examples/` list the output first, so both tools agree).
//!
//! `stepSize` gives the decimation `stepSize / BaseStepSize`, which must be an integer ≥ 1
//! (relative tolerance 1e-9), else [`SystemError::StepRatio`]. Without `stepSize` the
//! decimation is 1. `Functions`, signal and group connections and `EccoConfiguration` are
//! refused with a message naming them.

use std::path::{Path, PathBuf};

use super::attr::{loc, parse_double, req, typed_value};
use super::error::SystemError;
use super::xml::{self, Element};
use super::{
    find_fmu, resolve_source, Component, Connection, Detail, Endpoint, LoadOptions, Loaded,
    SystemStructure, Value,
};

/// Namespace of `OspSystemStructure.xml`.
pub const NS_OSP: &str = "http://opensimulationplatform.com/MSMI/OSPSystemStructure";

fn text_f64(file: &str, el: &Element) -> Result<f64, SystemError> {
    parse_double(&el.text).ok_or_else(|| {
        SystemError::schema(
            file,
            el,
            format!("expected a number (xs:double), found '{}'", el.text),
        )
    })
}

fn initial_value(file: &str, sim: &str, iv: &Element) -> Result<(String, Value), SystemError> {
    let var = req(file, iv, "variable")?;
    let Some(v) = iv.children.iter().find(|c| c.ns == NS_OSP) else {
        return Err(SystemError::schema(
            file,
            iv,
            format!("{sim}.{var}: expected <Real|Integer|Boolean|String value> inside"),
        ));
    };
    let value = typed_value(file, v, &format!("{sim}.{var}"))?;
    Ok((var.to_string(), value))
}

fn decimation(
    file: &str,
    sim: &Element,
    name: &str,
    base: Option<f64>,
) -> Result<u32, SystemError> {
    let Some(raw) = sim.attr("stepSize") else {
        return Ok(1);
    };
    let step = parse_double(raw)
        .filter(|h| h.is_finite() && *h > 0.0)
        .ok_or_else(|| {
            SystemError::schema(
                file,
                sim,
                format!(
                    "simulator {name}: stepSize=\"{raw}\": expected a positive number of seconds"
                ),
            )
        })?;
    let Some(base) = base else {
        return Err(SystemError::schema(
            file,
            sim,
            format!("simulator {name}: stepSize given but no <BaseStepSize>: expected one to derive the decimation"),
        ));
    };
    let ratio = step / base;
    let n = ratio.round();
    if n < 1.0 || (ratio - n).abs() > 1e-9 * ratio.max(1.0) || n > u32::MAX as f64 {
        return Err(SystemError::StepRatio {
            file: file.to_string(),
            line: sim.line,
            simulator: name.to_string(),
            step_size: step,
            base_step: base,
            ratio,
        });
    }
    Ok(n as u32)
}

/// Read an `OspSystemStructure.xml` (FMU sources resolve against its directory).
pub fn read(path: &Path, opts: &LoadOptions) -> Result<Loaded, SystemError> {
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
    parse(&file, &text, &dir, opts, path.to_path_buf())
}

/// Parse the text of an `OspSystemStructure.xml`; `dir` is where relative sources resolve.
pub fn parse(
    file: &str,
    text: &str,
    dir: &Path,
    opts: &LoadOptions,
    source: PathBuf,
) -> Result<Loaded, SystemError> {
    let root = xml::parse(file, text)?;
    if !root.is(NS_OSP, "OspSystemStructure") {
        return Err(SystemError::schema(
            file,
            &root,
            format!(
                "expected <OspSystemStructure xmlns=\"{NS_OSP}\">, found <{}> in namespace '{}'",
                root.qname, root.ns
            ),
        ));
    }
    let version = req(file, &root, "version")?;
    if version != "0.1" {
        return Err(SystemError::schema(
            file,
            &root,
            format!("version=\"{version}\": expected 0.1"),
        ));
    }
    let mut detail = Detail {
        file: file.to_string(),
        ..Detail::default()
    };
    // Times first: decimations need the base step wherever it stands.
    let times = times(file, &root)?;
    let mut components = Vec::new();
    for sims in root.children_named(NS_OSP, "Simulators") {
        for sim in &sims.children {
            components.push(simulator(
                file,
                sim,
                dir,
                opts,
                times.base_step,
                &mut detail,
            )?);
        }
    }
    let mut connections = Vec::new();
    for conns in root.children_named(NS_OSP, "Connections") {
        for c in &conns.children {
            connections.push(connection(file, c, &mut detail)?);
        }
    }
    let system = SystemStructure {
        source,
        components,
        connections,
        base_step: times.base_step,
        start_time: times.start_time,
        stop_time: times.stop_time,
        algorithm: times.algorithm,
    };
    Ok(Loaded { system, detail })
}

/// What the root's `StartTime`, `EndTime`, `BaseStepSize` and `Algorithm` say.
#[derive(Default)]
struct Times {
    start_time: Option<f64>,
    stop_time: Option<f64>,
    base_step: Option<f64>,
    algorithm: Option<String>,
}

/// Read the root's time and algorithm elements, refusing elements this reader does not know.
fn times(file: &str, root: &Element) -> Result<Times, SystemError> {
    let mut t = Times::default();
    for el in &root.children {
        match (el.ns == NS_OSP, el.name.as_str()) {
            (true, "StartTime") => t.start_time = Some(text_f64(file, el)?),
            (true, "EndTime") => t.stop_time = Some(text_f64(file, el)?),
            (true, "BaseStepSize") => {
                let h = text_f64(file, el)?;
                if !(h.is_finite() && h > 0.0) {
                    return Err(SystemError::schema(file, el, format!("expected a positive step in s, found {h}")));
                }
                t.base_step = Some(h);
            }
            (true, "Algorithm") => {
                t.algorithm = Some(if el.text == "fixedStep" { "jacobi".to_string() } else { el.text.clone() })
            }
            (true, "Simulators" | "Connections") => {}
            (true, other) => {
                return Err(SystemError::schema(
                    file,
                    el,
                    format!("<{other}> not supported (expected StartTime, EndTime, BaseStepSize, Algorithm, Simulators, Connections)"),
                ))
            }
            (false, _) => {}
        }
    }
    Ok(t)
}

/// One `<Simulator name source [stepSize]>` with its initial values.
fn simulator(
    file: &str,
    sim: &Element,
    dir: &Path,
    opts: &LoadOptions,
    base_step: Option<f64>,
    detail: &mut Detail,
) -> Result<Component, SystemError> {
    if !sim.is(NS_OSP, "Simulator") {
        return Err(SystemError::schema(file, sim, "expected <Simulator>"));
    }
    let name = req(file, sim, "name")?;
    let src = req(file, sim, "source")?;
    let fmu = match find_fmu(dir, src, opts) {
        Some(p) => p,
        None if !opts.require_fmus => super::absolute(&resolve_source(dir, src)),
        None => {
            return Err(SystemError::MissingFmu {
                file: file.to_string(),
                line: sim.line,
                instance: name.to_string(),
                source_attr: src.to_string(),
                path: resolve_source(dir, src),
                searched: opts.fmu_dirs.clone(),
            })
        }
    };
    let decimation = decimation(file, sim, name, base_step)?;
    let mut parameters = Vec::new();
    for ivs in sim.children_named(NS_OSP, "InitialValues") {
        for iv in &ivs.children {
            if !iv.is(NS_OSP, "InitialValue") {
                return Err(SystemError::schema(
                    file,
                    iv,
                    "expected <InitialValue variable>",
                ));
            }
            let (var, value) = initial_value(file, name, iv)?;
            detail
                .parameters
                .push((name.to_string(), var.clone(), loc(file, iv)));
            parameters.push((var, value));
        }
    }
    detail.components.push((name.to_string(), loc(file, sim)));
    Ok(Component {
        name: name.to_string(),
        fmu,
        decimation,
        parameters,
    })
}

/// One `<VariableConnection>` of two `<Variable simulator name [causality]>`.
fn connection(file: &str, c: &Element, detail: &mut Detail) -> Result<Connection, SystemError> {
    if !c.is(NS_OSP, "VariableConnection") {
        return Err(SystemError::schema(
            file,
            c,
            format!("<{}> not supported: expected <VariableConnection>", c.qname),
        ));
    }
    let vars: Vec<&Element> = c.children_named(NS_OSP, "Variable").collect();
    let [a, b] = vars.as_slice() else {
        return Err(SystemError::schema(
            file,
            c,
            format!(
                "expected two <Variable simulator name>, found {}",
                vars.len()
            ),
        ));
    };
    let end = |v: &Element| -> Result<Endpoint, SystemError> {
        Ok(Endpoint {
            instance: req(file, v, "simulator")?.to_string(),
            variable: req(file, v, "name")?.to_string(),
        })
    };
    let (mut from, mut to) = (end(a)?, end(b)?);
    if a.attr("causality") == Some("input") && b.attr("causality") == Some("output") {
        std::mem::swap(&mut from, &mut to);
    }
    detail
        .connections
        .push((from.clone(), to.clone(), loc(file, c)));
    Ok(Connection {
        from,
        to,
        factor: 1.0,
        offset: 0.0,
    })
}
