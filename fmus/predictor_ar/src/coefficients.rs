//! The AR coefficient file (`resources/ar_coefficients.json`).
//!
//! ```json
//! { "format": "predictor_ar/1", "dt_s": 0.1, "order": 40,
//!   "generated_by": "cargo run -p lstm_train --release -- fit-ar",
//!   "training": "...", "heave": [a_1, ..., a_p], "pitch": [a_1, ..., a_p] }
//! ```
//! `a_1` multiplies the newest sample: x̂(t_n) = Σ_k a_k x(t_{n−k}).

use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format tag written and expected in the file.
pub const FORMAT: &str = "predictor_ar/1";

/// AR coefficients of both channels.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ArCoefficients {
    pub format: String,
    /// Sample period the model was fitted at [s].
    pub dt_s: f64,
    /// p, the number of coefficients per channel.
    pub order: usize,
    /// The command that wrote the file.
    pub generated_by: String,
    /// What the coefficients were fitted on.
    pub training: String,
    /// Heave coefficients a_1..a_p (dimensionless).
    pub heave: Vec<f64>,
    /// Pitch coefficients a_1..a_p (dimensionless).
    pub pitch: Vec<f64>,
}

impl ArCoefficients {
    /// p.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Parse and validate; `file` names the source in messages.
    pub fn from_json_str(text: &str, file: &str) -> Result<Self, String> {
        let c: ArCoefficients = serde_json::from_str(text)
            .map_err(|e| format!("{file}: not a valid AR coefficient file: {e}"))?;
        if c.format != FORMAT {
            return Err(format!(
                "{file}: format: expected \"{FORMAT}\", found \"{}\"",
                c.format
            ));
        }
        if c.order == 0 || c.heave.len() != c.order || c.pitch.len() != c.order {
            return Err(format!(
                "{file}: expected order >= 1 and {} heave and pitch coefficients, found {} and {}",
                c.order,
                c.heave.len(),
                c.pitch.len()
            ));
        }
        if !(c.dt_s > 0.0) || c.heave.iter().chain(&c.pitch).any(|a| !a.is_finite()) {
            return Err(format!("{file}: expected dt_s > 0 and finite coefficients"));
        }
        Ok(c)
    }

    /// Read and validate a file.
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let text = modeldesc::resource::read_text(path, 4 << 20)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        Self::from_json_str(&text, &path.display().to_string())
    }

    /// Pretty JSON text of the file.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn wrong_length_is_rejected_with_the_file_name() {
        let t = r#"{"format":"predictor_ar/1","dt_s":0.1,"order":3,"generated_by":"","training":"","heave":[1,2],"pitch":[1,2,3]}"#;
        let e = ArCoefficients::from_json_str(t, "x.json").unwrap_err();
        assert!(e.contains("x.json") && e.contains("3 heave"), "{e}");
    }
}
