//! The `SystemStructure.ssd` that [`super::ssp::pack`] writes into an `.ssp`: the source
//! description with what other SSP tools need to build the same system from it. One file for
//! every reader (no per-tool variant):
//!
//! * **Parameters on each component.** libcosim 0.11 applies only bindings on components (it
//!   ignores `<ssd:ParameterBindings>` on the system, so `sahc_i.x_position` bound there stays 0)
//!   and only the *first* parameter set of each component. Every component therefore gets one
//!   inline `<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet>` with the values it
//!   ends up with in sahc-master (its own bindings in document order, then the system's; the last
//!   value of a variable wins), Real values with the unit the `.ssv` gave. The component's own
//!   bindings of the source are replaced by it; the system-level bindings stay as they are, so a
//!   reader that applies both (sahc-master, OMSimulator) sets the same values twice.
//! * **Base step and decimation for libcosim.** The project's own annotation
//!   (`com.sahc.cosim`, see [`super::ssp`]) stays; in addition the default experiment gets
//!   libcosim's `com.opensimulationplatform` annotation
//!   `<osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="…"/></osp:Algorithm>`, and each
//!   decimated component an `<osp:StepSizeHint value="d·h"/>` (libcosim steps it every `d` base
//!   steps, as OSP's `stepSize` attribute does).
//!
//! The rest of the file (comments, layout, connectors, connections) is copied as it is. The
//! prefixes `ssd:`, `ssc:` and `ssv:` are written literally: libcosim's reader matches element
//! names with these prefixes, not by namespace.

use std::collections::BTreeMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;
use quick_xml::reader::NsReader;

use super::error::SystemError;
use super::ssp::{NS_SSC, NS_SSD, NS_SSV};
use super::{Loaded, Value};

/// Namespace of the OSP annotations libcosim reads in an `.ssd`.
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// `type` of the OSP `<ssc:Annotation>`.
pub const OSP_ANNOTATION_TYPE: &str = "com.opensimulationplatform";

/// What one component gets in the packed file.
struct ComponentOut {
    /// `(variable, value, unit)` in first-given order, last value per variable.
    parameters: Vec<(String, Value, Option<String>)>,
    /// `d·h` when the component steps every `d > 1` base steps.
    step_size_hint: Option<f64>,
}

fn xml_escape(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// An f64 written so that it reads back bit for bit (Rust's shortest round-trip form).
fn real(v: f64) -> String {
    format!("{v:?}")
}

fn plan(loaded: &Loaded) -> BTreeMap<String, ComponentOut> {
    let sys = &loaded.system;
    let mut out = BTreeMap::new();
    for c in &sys.components {
        let mut params: Vec<(String, Value, Option<String>)> = Vec::new();
        for (var, v) in &c.parameters {
            match params.iter_mut().find(|(n, _, _)| n == var) {
                Some(slot) => slot.1 = v.clone(),
                None => params.push((var.clone(), v.clone(), None)),
            }
        }
        for p in &mut params {
            p.2 = loaded
                .detail
                .parameter_units
                .iter()
                .rev()
                .find(|(i, v, _, _)| i == &c.name && v == &p.0)
                .map(|(_, _, u, _)| u.clone());
        }
        let step_size_hint = match sys.base_step {
            Some(h) if c.decimation > 1 => Some(h * c.decimation as f64),
            _ => None,
        };
        out.insert(
            c.name.clone(),
            ComponentOut {
                parameters: params,
                step_size_hint,
            },
        );
    }
    out
}

/// `<ssd:ParameterBindings>` with the component's one inline parameter set.
fn bindings_xml(name: &str, c: &ComponentOut, indent: &str) -> String {
    let i = indent;
    let mut s = String::new();
    s.push_str(&format!("{i}<ssd:ParameterBindings>\n"));
    s.push_str(&format!("{i}  <ssd:ParameterBinding>\n"));
    s.push_str(&format!("{i}    <ssd:ParameterValues>\n"));
    s.push_str(&format!(
        "{i}      <ssv:ParameterSet xmlns:ssv=\"{NS_SSV}\" version=\"1.0\" name=\"{}\">\n",
        xml_escape(name)
    ));
    s.push_str(&format!("{i}        <ssv:Parameters>\n"));
    for (var, v, unit) in &c.parameters {
        let value = match v {
            Value::Real(x) => {
                let u = unit
                    .as_deref()
                    .map(|u| format!(" unit=\"{}\"", xml_escape(u)))
                    .unwrap_or_default();
                format!("<ssv:Real value=\"{}\"{u}/>", real(*x))
            }
            Value::Integer(x) => format!("<ssv:Integer value=\"{x}\"/>"),
            Value::Boolean(x) => format!("<ssv:Boolean value=\"{x}\"/>"),
            Value::String(x) => format!("<ssv:String value=\"{}\"/>", xml_escape(x)),
        };
        s.push_str(&format!(
            "{i}          <ssv:Parameter name=\"{}\">{value}</ssv:Parameter>\n",
            xml_escape(var)
        ));
    }
    s.push_str(&format!("{i}        </ssv:Parameters>\n"));
    s.push_str(&format!("{i}      </ssv:ParameterSet>\n"));
    s.push_str(&format!("{i}    </ssd:ParameterValues>\n"));
    s.push_str(&format!("{i}  </ssd:ParameterBinding>\n"));
    s.push_str(&format!("{i}</ssd:ParameterBindings>\n"));
    s
}

/// One `<ssc:Annotation type="com.opensimulationplatform">` holding `body`.
fn osp_annotation(body: &str, indent: &str) -> String {
    format!(
        "{indent}<ssc:Annotation xmlns:ssc=\"{NS_SSC}\" xmlns:osp=\"{NS_OSP}\" type=\"{OSP_ANNOTATION_TYPE}\">\n{indent}  {body}\n{indent}</ssc:Annotation>\n"
    )
}

fn step_hint_xml(hint: f64, indent: &str) -> String {
    osp_annotation(
        &format!("<osp:StepSizeHint value=\"{}\"/>", real(hint)),
        indent,
    )
}

fn algorithm_xml(h: f64, indent: &str) -> String {
    osp_annotation(
        &format!(
            "<osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{}\"/></osp:Algorithm>",
            real(h)
        ),
        indent,
    )
}

/// Where the reader is, as far as the rewrite cares.
#[derive(Debug, Clone, PartialEq)]
enum Frame {
    Root,
    System,
    Component(String),
    /// The `<ssd:Annotations>` of a component.
    ComponentAnnotations,
    DefaultExperiment,
    /// The `<ssd:Annotations>` of the default experiment.
    ExperimentAnnotations,
    Other,
}

/// Where a tag is in the source and which namespace it is in.
#[derive(Debug, Clone, Copy)]
struct TagAt {
    /// Byte offset of the tag's `<`.
    before: usize,
    /// Byte offset just past the tag's `>`.
    after: usize,
    /// The tag is in the SSD namespace.
    in_ssd: bool,
    /// The tag is in the SSC namespace.
    in_ssc: bool,
}

struct Rewriter<'a> {
    file: &'a str,
    text: &'a str,
    plan: BTreeMap<String, ComponentOut>,
    base_step: Option<f64>,
    out: String,
    stack: Vec<Frame>,
    /// Per open component: bindings written yet, annotations written yet.
    comp_done: Vec<(bool, bool)>,
    experiment_seen: bool,
    experiment_annotated: bool,
    /// Depth of an element being dropped (a component's own bindings), if any.
    skipping: Option<usize>,
}

impl Rewriter<'_> {
    fn err(&self, line: usize, message: String) -> SystemError {
        SystemError::Schema {
            file: self.file.to_string(),
            line,
            element: "ssd:SystemStructureDescription".into(),
            message,
        }
    }

    /// Indentation of the line `pos` is on, plus `extra`.
    fn indent_at(&self, pos: usize, extra: &str) -> String {
        let start = self.text[..pos].rfind('\n').map(|p| p + 1).unwrap_or(0);
        let ws: String = self.text[start..pos]
            .chars()
            .take_while(|c| *c == ' ' || *c == '\t')
            .collect();
        format!("{ws}{extra}")
    }

    /// Before a child `local` of an open component (or its end, `None`): write what must come
    /// before it in SSD order (Connectors, ElementGeometry, ParameterBindings, Annotations).
    fn component_before(&mut self, local: Option<&str>, indent: &str) {
        let Some(Frame::Component(name)) = self.stack.last().cloned() else {
            return;
        };
        let Some(c) = self.plan.get(&name) else {
            return;
        };
        let (mut b, mut a) = self.comp_done.last().copied().unwrap_or((true, true));
        let bindings_go_here = !matches!(
            local,
            Some("Connectors") | Some("ElementGeometry") | Some("ParameterBindings")
        );
        if !b && bindings_go_here {
            if !c.parameters.is_empty() {
                self.out.push_str(&bindings_xml(&name, c, indent));
            }
            b = true;
        }
        if !a && local.is_none() {
            if let Some(hint) = c.step_size_hint {
                let inner = format!("{indent}  ");
                self.out.push_str(&format!(
                    "{indent}<ssd:Annotations>\n{}{indent}</ssd:Annotations>\n",
                    step_hint_xml(hint, &inner)
                ));
            }
            a = true;
        }
        if let Some(last) = self.comp_done.last_mut() {
            *last = (b, a);
        }
    }

    /// Write the text between `from` and `to` as it is.
    fn copy(&mut self, from: usize, to: usize) {
        if self.skipping.is_none() {
            self.out.push_str(&self.text[from..to]);
        }
    }

    /// Split the trailing run of blanks off the output (so that an insertion goes on
    /// its own line before the next tag); returns it.
    fn take_trailing_ws(&mut self) -> String {
        let keep = self.out.trim_end_matches([' ', '\t']).len();
        let ws = self.out[keep..].to_string();
        self.out.truncate(keep);
        ws
    }

    /// Copy the source to the output, rewriting it as the module documentation describes.
    fn run(mut self) -> Result<String, SystemError> {
        let mut reader = NsReader::from_str(self.text);
        reader.config_mut().trim_text(false);
        let mut last = 0usize;
        loop {
            let before = reader.buffer_position() as usize;
            let line = self.text[..before].matches('\n').count() + 1;
            let (ns, ev) = reader
                .read_resolved_event()
                .map_err(|e| self.err(line, format!("XML: {e}")))?;
            let in_ssd = matches!(&ns, ResolveResult::Bound(n) if n.as_ref() == NS_SSD.as_bytes());
            let in_ssc = matches!(&ns, ResolveResult::Bound(n) if n.as_ref() == NS_SSC.as_bytes());
            drop(ns);
            let at = TagAt {
                before,
                after: reader.buffer_position() as usize,
                in_ssd,
                in_ssc,
            };
            match ev {
                Event::Eof => {
                    self.copy(last, self.text.len());
                    break;
                }
                Event::Start(ref e) | Event::Empty(ref e) => {
                    let empty = matches!(ev, Event::Empty(_));
                    last = self.start_tag(e, empty, at, last)?;
                }
                Event::End(_) => last = self.end_tag(at, last),
                _ => {
                    if self.skipping.is_some() {
                        last = at.after;
                    }
                }
            }
        }
        Ok(self.out)
    }

    /// A start tag (or an empty element, `empty`) at `at`, the source copied up to `last`;
    /// returns where the copy goes on from.
    fn start_tag(
        &mut self,
        e: &BytesStart,
        empty: bool,
        at: TagAt,
        last: usize,
    ) -> Result<usize, SystemError> {
        let local = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        // the text up to this tag
        self.copy(last, at.before);
        if let Some(d) = self.skipping {
            if !empty {
                self.skipping = Some(d + 1);
            }
            return Ok(at.after);
        }
        let parent = self.stack.last().cloned();
        let indent = self.indent_at(at.before, "");
        if matches!(parent, Some(Frame::Component(_))) {
            if let Some(last) = self.component_child(&local, empty, at, &indent) {
                return Ok(last);
            }
        }
        if matches!(parent, Some(Frame::Root))
            && !self.experiment_seen
            && !((at.in_ssd || at.in_ssc)
                && matches!(
                    local.as_str(),
                    "System" | "DefaultExperiment" | "Enumerations" | "Units"
                ))
        {
            // no default experiment in the source: add one here, before MetaData /
            // Annotations of the root
            self.push_default_experiment(&indent);
        }
        let frame = self.frame_for(parent.as_ref(), at.in_ssd, &local, e)?;
        if frame == Frame::DefaultExperiment {
            self.experiment_seen = true;
        }
        if empty {
            self.write_empty(&frame, e, at.before, at.after, &indent);
        } else {
            self.copy(at.before, at.after);
            self.after_start(&frame, &indent);
            if let Frame::Component(_) = frame {
                self.comp_done.push((false, false));
            }
            self.stack.push(frame);
        }
        Ok(at.after)
    }

    /// Before a child `local` of an open component: the insertions that go before it. The
    /// component's own `<ssd:ParameterBindings>` are dropped (replaced by the merged set): then
    /// returns where the copy goes on from.
    fn component_child(
        &mut self,
        local: &str,
        empty: bool,
        at: TagAt,
        indent: &str,
    ) -> Option<usize> {
        let ws = self.take_trailing_ws();
        self.component_before(at.in_ssd.then_some(local), indent);
        self.out.push_str(&ws);
        if !(at.in_ssd && local == "ParameterBindings") {
            return None;
        }
        let mut last = at.after;
        if empty {
            self.trim_blank_line(&mut last);
        } else {
            self.skipping = Some(1);
        }
        Some(last)
    }

    /// An end tag at `at`, the source copied up to `last`; returns where the copy goes on from.
    fn end_tag(&mut self, at: TagAt, last: usize) -> usize {
        if let Some(d) = self.skipping {
            let mut last = at.after;
            if d <= 1 {
                self.skipping = None;
                self.trim_blank_line(&mut last);
            } else {
                self.skipping = Some(d - 1);
            }
            return last;
        }
        self.copy(last, at.before);
        let top = self.stack.pop();
        let indent = self.indent_at(at.before, "  ");
        match &top {
            Some(Frame::Component(_)) => {
                self.stack.push(top.clone().unwrap_or(Frame::Other));
                let ws = self.take_trailing_ws();
                self.component_before(None, &indent);
                self.out.push_str(&ws);
                self.stack.pop();
                self.comp_done.pop();
            }
            Some(Frame::DefaultExperiment) if !self.experiment_annotated => {
                // a default experiment without annotations
                self.push_experiment_annotations(&indent);
            }
            Some(Frame::Root) if !self.experiment_seen => self.push_default_experiment(&indent),
            _ => {}
        }
        self.copy(at.before, at.after);
        at.after
    }

    /// Insert a `<ssd:DefaultExperiment>` carrying the OSP algorithm annotation (when there is a
    /// base step) on its own line at `indent`; the experiment counts as seen.
    fn push_default_experiment(&mut self, indent: &str) {
        if let Some(h) = self.base_step {
            let inner = format!("{indent}    ");
            let ws = self.take_trailing_ws();
            self.out.push_str(&format!(
                "{indent}<ssd:DefaultExperiment>\n{indent}  <ssd:Annotations>\n{}{indent}  </ssd:Annotations>\n{indent}</ssd:DefaultExperiment>\n",
                algorithm_xml(h, &inner)
            ));
            self.out.push_str(&ws);
        }
        self.experiment_seen = true;
    }

    /// Insert `<ssd:Annotations>` with the OSP algorithm (when there is a base step) into a
    /// default experiment that has none, on its own line at `indent`.
    fn push_experiment_annotations(&mut self, indent: &str) {
        if let Some(h) = self.base_step {
            let ws = self.take_trailing_ws();
            let inner = format!("{indent}  ");
            self.out.push_str(&format!(
                "{indent}<ssd:Annotations>\n{}{indent}</ssd:Annotations>\n",
                algorithm_xml(h, &inner)
            ));
            self.out.push_str(&ws);
        }
        self.experiment_annotated = true;
    }

    /// After dropping an element: also drop the rest of its line when only whitespace is left,
    /// and the indentation before it, so that no blank line remains.
    fn trim_blank_line(&mut self, last: &mut usize) {
        let rest = &self.text[*last..];
        let ws = rest
            .chars()
            .take_while(|c| *c == ' ' || *c == '\t' || *c == '\r')
            .count();
        if rest[ws..].starts_with('\n') {
            *last += ws + 1;
            let keep = self.out.trim_end_matches([' ', '\t']).len();
            self.out.truncate(keep);
        }
    }

    fn frame_for(
        &self,
        parent: Option<&Frame>,
        in_ssd: bool,
        local: &str,
        e: &BytesStart,
    ) -> Result<Frame, SystemError> {
        Ok(match (parent, in_ssd, local) {
            (None, true, "SystemStructureDescription") => Frame::Root,
            (Some(Frame::Root), true, "System") => Frame::System,
            (Some(Frame::Root), true, "DefaultExperiment") => Frame::DefaultExperiment,
            (Some(Frame::DefaultExperiment), true, "Annotations") => Frame::ExperimentAnnotations,
            (Some(Frame::Component(_)), true, "Annotations") => Frame::ComponentAnnotations,
            (Some(Frame::Other), true, "Component")
                if self.stack.len() == 3 && self.stack.get(1) == Some(&Frame::System) =>
            {
                let name = e
                    .try_get_attribute("name")
                    .ok()
                    .flatten()
                    .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
                    .unwrap_or_default();
                Frame::Component(name)
            }
            _ => Frame::Other,
        })
    }

    /// Right after the start tag of `frame`: insert the OSP annotations that go first.
    fn after_start(&mut self, frame: &Frame, indent: &str) {
        match frame {
            Frame::ExperimentAnnotations => {
                if let Some(h) = self.base_step {
                    self.out.push('\n');
                    self.out.push_str(&algorithm_xml(h, &format!("{indent}  ")));
                    self.out.truncate(self.out.trim_end_matches('\n').len());
                }
                self.experiment_annotated = true;
            }
            Frame::ComponentAnnotations => {
                let parent = self.stack.last().cloned();
                if let Some(Frame::Component(name)) = parent {
                    if let Some(hint) = self.plan.get(&name).and_then(|c| c.step_size_hint) {
                        self.out.push('\n');
                        self.out
                            .push_str(&step_hint_xml(hint, &format!("{indent}  ")));
                        self.out.truncate(self.out.trim_end_matches('\n').len());
                    }
                }
                if let Some(last) = self.comp_done.last_mut() {
                    last.1 = true;
                }
            }
            _ => {}
        }
    }

    /// An empty element `<x/>` that needs content: a component or a default experiment.
    fn write_empty(
        &mut self,
        frame: &Frame,
        e: &BytesStart,
        before: usize,
        after: usize,
        indent: &str,
    ) {
        let needs = match frame {
            Frame::Component(n) => self
                .plan
                .get(n)
                .is_some_and(|c| !c.parameters.is_empty() || c.step_size_hint.is_some()),
            Frame::DefaultExperiment => self.base_step.is_some(),
            _ => false,
        };
        if !needs {
            self.copy(before, after);
            return;
        }
        let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let raw = &self.text[before..after];
        let open = raw.trim_end_matches('>').trim_end_matches('/').trim_end();
        self.out.push_str(open);
        self.out.push_str(">\n");
        let inner = format!("{indent}  ");
        match frame {
            Frame::Component(n) => {
                if let Some(c) = self.plan.get(n) {
                    if !c.parameters.is_empty() {
                        self.out.push_str(&bindings_xml(n, c, &inner));
                    }
                    if let Some(hint) = c.step_size_hint {
                        self.out.push_str(&format!(
                            "{inner}<ssd:Annotations>\n{}{inner}</ssd:Annotations>\n",
                            step_hint_xml(hint, &format!("{inner}  "))
                        ));
                    }
                }
            }
            Frame::DefaultExperiment => {
                if let Some(h) = self.base_step {
                    self.out.push_str(&format!(
                        "{inner}<ssd:Annotations>\n{}{inner}</ssd:Annotations>\n",
                        algorithm_xml(h, &format!("{inner}  "))
                    ));
                }
                self.experiment_annotated = true;
            }
            _ => {}
        }
        self.out.push_str(&format!("{indent}</{tag}>"));
    }
}

/// The packed `SystemStructure.ssd` for the source description `text` (file name `file`, for
/// messages) as loaded into `loaded` (see the module documentation).
pub fn packed_ssd(file: &str, text: &str, loaded: &Loaded) -> Result<String, SystemError> {
    Rewriter {
        file,
        text,
        plan: plan(loaded),
        base_step: loaded.system.base_step,
        out: String::with_capacity(text.len() * 2),
        stack: Vec::new(),
        comp_done: Vec::new(),
        experiment_seen: false,
        experiment_annotated: false,
        skipping: None,
    }
    .run()
}
