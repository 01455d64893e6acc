//! The element tree of a `modelDescription.xml` (quick-xml events to [`Elem`]): names,
//! unescaped attributes and byte offsets for line numbers, nesting bounded by [`MAX_DEPTH`],
//! freed without recursion.

use super::ParseError;
use quick_xml::events::{BytesStart, Event};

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

/// One element: name, attributes (unescaped), children in document order.
#[derive(Debug)]
pub(super) struct Elem {
    pub(super) name: String,
    pub(super) attrs: Vec<(String, String)>,
    pub(super) children: Vec<Elem>,
    /// Byte offset of the end of the start tag (for line numbers).
    pub(super) pos: usize,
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
    /// The value of attribute `k`.
    pub(super) fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    }
    /// The children named `name`.
    pub(super) fn children_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl Iterator<Item = &'a Elem> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// An error at byte offset `pos` of `xml`, with its line.
pub(super) fn err(file: &str, xml: &str, pos: usize, msg: impl std::fmt::Display) -> ParseError {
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

/// A complete element `el` becomes the last child of the open element, or the root.
fn attach(el: Elem, stack: &mut [Elem], root: &mut Option<Elem>) -> Result<(), &'static str> {
    match stack.last_mut() {
        Some(p) => p.children.push(el),
        None if root.is_none() => *root = Some(el),
        None => return Err("a second root element; expected one <fmiModelDescription>"),
    }
    Ok(())
}

/// Read `xml` into its element tree; `file` names the source in errors.
pub(super) fn read_tree(file: &str, xml: &str) -> Result<Elem, ParseError> {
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
                attach(el, &mut stack, &mut root).map_err(|m| err(file, xml, pos, m))?;
            }
            Event::End(_) => {
                let Some(el) = stack.pop() else {
                    return Err(err(file, xml, pos, "closing tag without an opening one"));
                };
                attach(el, &mut stack, &mut root).map_err(|m| err(file, xml, pos, m))?;
            }
            Event::Text(t)
                if stack.is_empty() && !t.iter().all(|b| b.is_ascii_whitespace()) => {
                    return Err(err(file, xml, pos, "text outside the root element"));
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
