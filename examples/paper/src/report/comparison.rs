//! The rows of "Ours against the paper": our number beside the paper's, the difference and its
//! reason. The wording and the reasons are data (`src/comparisons.toml`, beside the paper's
//! numbers in `paper_values.rs`); the figure modules give the numbers.

use super::format::pct;
use crate::paper_values::{cross_checks, COMPARISONS_TOML};
use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One comparison with the paper.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub quantity: String,
    pub paper: String,
    pub ours: String,
    pub difference: String,
    pub reason: String,
    /// Numeric values where both exist (for summary.json).
    pub paper_value: Option<f64>,
    pub our_value: Option<f64>,
}

/// The numbers of a comparison, as the table shows them.
pub struct Values {
    pub paper: String,
    pub ours: String,
    pub difference: String,
    pub paper_value: Option<f64>,
    pub our_value: Option<f64>,
}

/// One entry of `comparisons.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Text {
    quantity: String,
    paper: Option<String>,
    reason: Option<String>,
    reason_as: Option<String>,
}

/// The entries of `comparisons.toml` by key.
pub struct Texts(BTreeMap<String, Text>);

impl Texts {
    /// Parse the embedded `comparisons.toml`.
    pub fn load() -> Result<Texts> {
        toml::from_str(COMPARISONS_TOML)
            .map(Texts)
            .context("reading comparisons.toml")
    }

    fn text(&self, key: &str) -> Result<&Text> {
        self.0
            .get(key)
            .ok_or_else(|| anyhow!("comparisons.toml: no entry [{key}]"))
    }

    /// The reason of entry `key`, its cross-check placeholders filled in.
    pub fn reason(&self, key: &str) -> Result<String> {
        let t = self.text(key)?;
        match (&t.reason, &t.reason_as) {
            (Some(r), None) => fill(r).with_context(|| format!("comparisons.toml: [{key}]")),
            (None, Some(other)) if other != key => self.reason(other),
            _ => bail!(
                "comparisons.toml: [{key}]: one of `reason`, `reason_as` (another key) expected"
            ),
        }
    }

    /// The comparison `key` with `values`.
    pub fn compare(&self, key: &str, values: Values) -> Result<Comparison> {
        Ok(Comparison {
            quantity: self.text(key)?.quantity.clone(),
            paper: values.paper,
            ours: values.ours,
            difference: values.difference,
            reason: self.reason(key)?,
            paper_value: values.paper_value,
            our_value: values.our_value,
        })
    }

    /// A change in per cent: the paper's `paper`, ours `ours`, the difference in points.
    pub fn pct(&self, key: &str, paper: f64, ours: Option<f64>) -> Result<Comparison> {
        let o = ours.unwrap_or(f64::NAN);
        let difference = if o.is_finite() {
            format!("{:+.2} points", o - paper)
        } else {
            "n/a".into()
        };
        let values = Values {
            paper: pct(paper),
            ours: pct(o),
            difference,
            paper_value: Some(paper),
            our_value: ours,
        };
        self.compare(key, values)
    }

    /// Heave / pitch changes against the paper's qualitative statement (`paper` of the entry).
    pub fn qualitative(&self, key: &str, (h, p): (Option<f64>, Option<f64>)) -> Result<Comparison> {
        let paper = self.text(key)?.paper.clone();
        let paper = paper.ok_or_else(|| anyhow!("comparisons.toml: [{key}]: `paper` expected"))?;
        let values = Values {
            paper,
            ours: format!(
                "{} / {}",
                pct(h.unwrap_or(f64::NAN)),
                pct(p.unwrap_or(f64::NAN))
            ),
            difference: "qualitative".into(),
            paper_value: None,
            our_value: h,
        };
        self.compare(key, values)
    }
}

/// `text` with each `{name:.N}` / `{name:+.N}` replaced by the cross-check constant `name`
/// with N decimals (and a sign with `+`).
fn fill(text: &str) -> Result<String> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find('{') {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 1..];
        let j = tail
            .find('}')
            .ok_or_else(|| anyhow!("`{{` without `}}` in {text:?}"))?;
        out.push_str(&placeholder(&tail[..j])?);
        rest = &tail[j + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The value of one placeholder `name:.N` or `name:+.N`.
fn placeholder(p: &str) -> Result<String> {
    let bad = || anyhow!("placeholder {{{p}}}: `{{name:.N}}` or `{{name:+.N}}` expected");
    let (name, spec) = p.split_once(':').ok_or_else(bad)?;
    let v = cross_checks::by_name(name)
        .ok_or_else(|| anyhow!("placeholder {{{p}}}: no cross-check constant {name:?}"))?;
    let (sign, digits) = match spec.strip_prefix('+') {
        Some(s) => (true, s),
        None => (false, spec),
    };
    let n: usize = digits
        .strip_prefix('.')
        .and_then(|d| d.parse().ok())
        .ok_or_else(bad)?;
    Ok(if sign {
        format!("{v:+.n$}")
    } else {
        format!("{v:.n$}")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_comparison_text_has_a_quantity_and_a_reason_that_resolves() {
        let t = Texts::load().unwrap();
        assert!(!t.0.is_empty());
        for (k, e) in &t.0 {
            assert!(!e.quantity.is_empty(), "{k}");
            let r = t.reason(k).unwrap();
            assert!(!r.is_empty() && !r.contains('{'), "{k}: {r}");
        }
    }

    #[test]
    fn placeholders_take_the_cross_check_constants_with_the_given_decimals() {
        assert_eq!(
            fill("{filter_delay_tp12_s:.2} s, {linear_filter_no_pred_heave_pct:+.0} %").unwrap(),
            "2.21 s, +11 %"
        );
        assert!(fill("{no_such_constant:.2}").is_err());
        assert!(fill("{filter_gain_tp12}").is_err());
        assert!(fill("{filter_gain_tp12:.2").is_err());
    }
}
