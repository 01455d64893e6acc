//! Checks of a predictor restored from a serialised FMU state. A weights file is validated by
//! [`crate::weights::WeightsFile`] when it is loaded; a network that arrives inside a
//! serialised state (bytes from a file, possibly someone else's) must meet the same bounds
//! before the forward pass allocates anything from its sizes.

use crate::weights::MAX_SIZE;

/// A network restored from a state: sizes within `1..=MAX_SIZE`, tensors of exactly the
/// shapes the sizes give and finite, the sample period finite and positive, the scales
/// positive. Messages start with `what` (the model identifier).
pub struct NetCheck<'a> {
    pub what: &'a str,
}

impl NetCheck<'_> {
    /// A size from the metadata.
    pub fn size(&self, key: &str, n: usize) -> Result<(), String> {
        if n == 0 || n > MAX_SIZE {
            return Err(format!(
                "{}: restored state: {key} = {n}, expected 1 ..= {MAX_SIZE}",
                self.what
            ));
        }
        Ok(())
    }

    /// A tensor of `shape` (the product computed without overflow).
    pub fn tensor(&self, name: &str, data: &[f32], shape: &[usize]) -> Result<(), String> {
        let n = shape
            .iter()
            .try_fold(1usize, |a, &d| a.checked_mul(d))
            .ok_or_else(|| {
                format!(
                    "{}: restored state: tensor {name}: shape {shape:?} overflows",
                    self.what
                )
            })?;
        if data.len() != n || data.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "{}: restored state: tensor {name}: expected {n} finite values (shape {shape:?}), found {}",
                self.what,
                data.len()
            ));
        }
        Ok(())
    }

    /// The sample period and the two scale divisors.
    pub fn dt_and_scale(&self, dt_s: f64, scale: [f64; 2]) -> Result<(), String> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(format!(
                "{}: restored state: dt_s = {dt_s}, expected a finite positive number",
                self.what
            ));
        }
        if !scale.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(format!(
                "{}: restored state: scale {scale:?}, expected two finite positive values",
                self.what
            ));
        }
        Ok(())
    }
}
