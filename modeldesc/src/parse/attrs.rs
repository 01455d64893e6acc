//! Typed attribute reading for the parser ([`Cx`]): required attributes, numbers, booleans,
//! each error naming the file, the line, the element and what was expected.

use super::tree::{err, Elem};
use super::ParseError;

/// The file being parsed (name for messages, text for line numbers).
pub(super) struct Cx<'a> {
    pub(super) file: &'a str,
    pub(super) xml: &'a str,
}

impl Cx<'_> {
    pub(super) fn err(&self, e: &Elem, msg: impl std::fmt::Display) -> ParseError {
        err(self.file, self.xml, e.pos, msg)
    }
    pub(super) fn req<'e>(&self, e: &'e Elem, k: &str) -> Result<&'e str, ParseError> {
        e.attr(k)
            .ok_or_else(|| self.err(e, format!("<{}>: required attribute {k} missing", e.name)))
    }
    pub(super) fn parse_val<T: std::str::FromStr>(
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
    pub(super) fn opt_parse<T: std::str::FromStr>(
        &self,
        e: &Elem,
        k: &str,
    ) -> Result<Option<T>, ParseError> {
        e.attr(k)
            .map(|v| self.parse_val(e, k, v, "an integer"))
            .transpose()
    }
    pub(super) fn opt_f64(&self, e: &Elem, k: &str) -> Result<Option<f64>, ParseError> {
        e.attr(k).map(|v| self.f64_of(e, k, v)).transpose()
    }
    pub(super) fn f64_of(&self, e: &Elem, k: &str, v: &str) -> Result<f64, ParseError> {
        let t = v.trim();
        // xs:double spells infinity INF; Rust also accepts inf/infinity, which is harmless.
        self.parse_val(e, k, t, "a number (xs:double)")
    }
    pub(super) fn opt_bool(&self, e: &Elem, k: &str) -> Result<Option<bool>, ParseError> {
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
    pub(super) fn opt_bool_any(&self, e: &Elem, ks: &[&str]) -> Result<Option<bool>, ParseError> {
        for k in ks {
            if let Some(b) = self.opt_bool(e, k)? {
                return Ok(Some(b));
            }
        }
        Ok(None)
    }

    pub(super) fn expect_root(&self, root: &Elem) -> Result<(), ParseError> {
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
}
