//! How the report writes numbers and CSV files: `f` (shortest round-trip form, empty when not
//! finite) for CSV cells, `pct` (`+x.xx %`, `n/a`) for the Markdown tables.

use anyhow::{Context, Result};
use std::path::Path;

/// A CSV file of `header` and `rows` (cells as given, comma-separated).
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).with_context(|| format!("writing {}", path.display()))
}

/// A CSV number: shortest round-trip form, empty when not finite.
pub fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A change in per cent for the Markdown tables: `+x.xx %`, `n/a` when not finite.
pub fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{x:+.2} %")
    } else {
        "n/a".into()
    }
}
