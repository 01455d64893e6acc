//! A small namespace-resolved element tree over `quick-xml`'s [`NsReader`], with the 1-based
//! source line of every element, so the SSP and OSP readers can name `file:line` in every
//! message. Only what system files need: elements, attributes (unprefixed or resolved), text.
//!
//! Bounded for untrusted files: elements nest at most [`MAX_DEPTH`] deep (a deeper document is
//! refused with its line), the tree is dropped without recursion, and line numbers are counted
//! incrementally, so parsing is linear in the file's length.

use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;
use quick_xml::reader::NsReader;

use super::error::SystemError;

/// Deepest element nesting accepted (the root is depth 1). System files nest about 8 deep.
pub const MAX_DEPTH: usize = 256;

/// One element: namespace URI (empty when unbound), local name, attributes, children, text.
#[derive(Debug, Clone)]
pub struct Element {
    /// Namespace URI the element's prefix resolves to; `""` when it has none.
    pub ns: String,
    /// Local name (without prefix).
    pub name: String,
    /// Name as written (`ssd:Component`), for messages.
    pub qname: String,
    /// Attributes by local name, in document order; namespace declarations left out.
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// Concatenated text content, trimmed.
    pub text: String,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Drop for Element {
    /// Without recursion: a deep tree must not exhaust the stack while it is freed.
    fn drop(&mut self) {
        let mut pending = std::mem::take(&mut self.children);
        while let Some(mut e) = pending.pop() {
            pending.append(&mut e.children);
        }
    }
}

impl Element {
    /// Attribute value by local name.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// Children in namespace `ns` with local name `name`.
    pub fn children_named<'a>(
        &'a self,
        ns: &'a str,
        name: &'a str,
    ) -> impl Iterator<Item = &'a Element> + 'a {
        self.children
            .iter()
            .filter(move |c| c.ns == ns && c.name == name)
    }

    /// The first child in `ns` called `name`.
    pub fn child(&self, ns: &str, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.ns == ns && c.name == name)
    }

    /// Is this element `{ns}name`?
    pub fn is(&self, ns: &str, name: &str) -> bool {
        self.ns == ns && self.name == name
    }
}

/// 1-based line number of byte `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// Line numbers of increasing offsets, counted once: `at(offset)` scans only the bytes since
/// the previous call.
struct Lines<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        if end < self.pos {
            self.pos = 0;
            self.line = 1;
        }
        self.line += self.text[self.pos..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.pos = end;
        self.line
    }
}

fn xml_err(file: &str, text: &str, offset: u64, message: String) -> SystemError {
    SystemError::Xml {
        file: file.to_string(),
        line: line_of(text, offset as usize),
        message,
    }
}

fn open(
    reader: &NsReader<&[u8]>,
    e: &BytesStart,
    file: &str,
    text: &str,
    offset: u64,
    line: usize,
) -> Result<Element, SystemError> {
    let qname = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let ns = match reader.resolve_element(e.name()).0 {
        ResolveResult::Bound(n) => String::from_utf8_lossy(n.as_ref()).into_owned(),
        ResolveResult::Unbound => String::new(),
        ResolveResult::Unknown(p) => {
            return Err(xml_err(
                file,
                text,
                offset,
                format!(
                    "<{qname}>: namespace prefix '{}' is not declared",
                    String::from_utf8_lossy(&p)
                ),
            ))
        }
    };
    let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| {
            xml_err(
                file,
                text,
                offset,
                format!("<{qname}>: bad attribute: {err}"),
            )
        })?;
        let key = a.key.as_ref();
        if key == b"xmlns" || key.starts_with(b"xmlns:") {
            continue;
        }
        let (_, local) = reader.resolve_attribute(a.key);
        let local = String::from_utf8_lossy(local.as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|err| {
                xml_err(
                    file,
                    text,
                    offset,
                    format!("<{qname}> attribute {local}: {err}"),
                )
            })?
            .into_owned();
        attrs.push((local, value));
    }
    Ok(Element {
        ns,
        name,
        qname,
        attrs,
        children: Vec::new(),
        text: String::new(),
        line,
    })
}

/// Byte offset of the next tag: the reader's position with the whitespace it trims skipped.
fn next_tag_offset(reader: &NsReader<&[u8]>, text: &str) -> u64 {
    let at = (reader.buffer_position() as usize).min(text.len());
    let rest = text.get(at..).unwrap_or("");
    (at + rest.len() - rest.trim_start().len()) as u64
}

/// The element tree as it is read: the open elements, the finished root, the line counter.
struct Builder<'a> {
    file: &'a str,
    text: &'a str,
    stack: Vec<Element>,
    root: Option<Element>,
    lines: Lines<'a>,
}

impl<'a> Builder<'a> {
    /// An empty tree for `text`, read from `file`.
    fn new(file: &'a str, text: &'a str) -> Self {
        Builder {
            file,
            text,
            stack: Vec::new(),
            root: None,
            lines: Lines {
                text: text.as_bytes(),
                pos: 0,
                line: 1,
            },
        }
    }

    /// An error at byte `offset`.
    fn err(&self, offset: u64, message: String) -> SystemError {
        xml_err(self.file, self.text, offset, message)
    }

    /// A new element from start tag `e` at `offset`, refused past [`MAX_DEPTH`].
    fn open_checked(
        &mut self,
        reader: &NsReader<&[u8]>,
        e: &BytesStart,
        offset: u64,
    ) -> Result<Element, SystemError> {
        if self.stack.len() >= MAX_DEPTH {
            return Err(self.err(
                offset,
                format!(
                    "elements nested more than {MAX_DEPTH} deep; at most {MAX_DEPTH} levels accepted"
                ),
            ));
        }
        let line = self.lines.at(offset as usize);
        open(reader, e, self.file, self.text, offset, line)
    }

    /// A finished element: a child of the open element, or the root; a second root is refused.
    fn attach(&mut self, el: Element, offset: u64) -> Result<(), SystemError> {
        match self.stack.last_mut() {
            Some(parent) => parent.children.push(el),
            None if self.root.is_none() => self.root = Some(el),
            None => return Err(self.err(offset, "a second root element".into())),
        }
        Ok(())
    }

    /// An end tag: close the open element.
    fn close(&mut self, offset: u64) -> Result<(), SystemError> {
        let Some(el) = self.stack.pop() else {
            return Err(self.err(offset, "end tag without start tag".into()));
        };
        self.attach(el, offset)
    }

    /// Text: appended, trimmed, to the open element; outside the root only whitespace is allowed.
    fn add_text(&mut self, s: &str, offset: u64) -> Result<(), SystemError> {
        match self.stack.last_mut() {
            Some(parent) => parent.text.push_str(s.trim()),
            None if s.trim().is_empty() => {}
            None => return Err(self.err(offset, "text outside the root element".into())),
        }
        Ok(())
    }

    /// Handle one event; `Ok(false)` at the end of the document.
    fn event(
        &mut self,
        reader: &NsReader<&[u8]>,
        ev: Event,
        offset: u64,
    ) -> Result<bool, SystemError> {
        match ev {
            Event::Start(e) => {
                let el = self.open_checked(reader, &e, offset)?;
                self.stack.push(el);
            }
            Event::Empty(e) => {
                let el = self.open_checked(reader, &e, offset)?;
                self.attach(el, offset)?;
            }
            Event::End(_) => self.close(offset)?,
            Event::Text(t) => {
                let s = t
                    .unescape()
                    .map_err(|err| self.err(offset, err.to_string()))?;
                self.add_text(&s, offset)?;
            }
            Event::CData(t) => {
                if let Some(parent) = self.stack.last_mut() {
                    parent.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::Eof => return Ok(false),
            _ => {}
        }
        Ok(true)
    }

    /// The root, once the document has ended; an unclosed element or no root is refused.
    fn finish(self) -> Result<Element, SystemError> {
        if let Some(open) = self.stack.last() {
            return Err(SystemError::Xml {
                file: self.file.to_string(),
                line: line_of(self.text, self.text.len()),
                message: format!(
                    "unexpected end of file: <{}> opened at line {} is not closed",
                    open.qname, open.line
                ),
            });
        }
        self.root.ok_or_else(|| SystemError::Xml {
            file: self.file.to_string(),
            line: 1,
            message: "no root element".into(),
        })
    }
}

/// Parse a whole document into its root element. `file` only names the source in messages.
pub fn parse(file: &str, text: &str) -> Result<Element, SystemError> {
    let mut reader = NsReader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut tree = Builder::new(file, text);
    loop {
        let offset = next_tag_offset(&reader, text);
        let ev = match reader.read_event() {
            Ok(x) => x,
            Err(err) => {
                return Err(xml_err(
                    file,
                    text,
                    reader.error_position(),
                    err.to_string(),
                ))
            }
        };
        if !tree.event(&reader, ev, offset)? {
            break;
        }
    }
    tree.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn namespaces_and_lines() {
        let doc = "<?xml version=\"1.0\"?>\n<a:R xmlns:a=\"urn:a\" xmlns=\"urn:d\">\n  <B x=\"1\"/>\n  <a:C>t &amp; u</a:C>\n</a:R>\n";
        let r = parse("f", doc).unwrap();
        assert!(r.is("urn:a", "R"));
        assert_eq!(r.line, 2);
        assert!(r.children[0].is("urn:d", "B"));
        assert_eq!(r.children[0].attr("x"), Some("1"));
        assert_eq!(r.children[0].line, 3);
        assert_eq!(r.children[1].text, "t & u");
        assert_eq!(r.children[1].line, 4);
    }

    #[test]
    fn mismatched_end_tag_has_line() {
        let doc = "<R>\n<B>\n</C>\n</R>\n";
        match parse("f.xml", doc) {
            Err(SystemError::Xml { line, .. }) => assert_eq!(line, 3),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn unknown_prefix() {
        assert!(matches!(parse("f", "<x:R/>"), Err(SystemError::Xml { .. })));
    }
}
