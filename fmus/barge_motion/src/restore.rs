//! Checks of a restored (deserialised) `barge_motion` state: the configuration inside it went
//! through [`BargeMotion::read_config`] once, in whichever process wrote it; a state read back
//! from bytes must pass the same bounds again before anything is built from it, since a
//! changed `synthesis_step` alone asks for an arbitrarily large record.

use crate::fmu::{BargeMotion, Config, Source, LIMITS};
use fmi2_export::ModelError;
use seakeeping::synth::sample_count;

/// Ranges of the configuration, shared by `read_config` and the restore checks:
/// (name, min, max, unit).
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub lead_s: (f64, f64),
    pub hs_m: (f64, f64),
    pub tp_s: (f64, f64),
    pub gamma: (f64, f64),
    pub duration_s: (f64, f64),
    pub synthesis_step_s: (f64, f64),
    /// Most samples of a synthesised record.
    pub max_samples: usize,
}

fn within(name: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ModelError::Error(format!(
            "restored state: {name}: expected {lo} <= {name} <= {hi} {unit}, found {v}"
        )))
    }
}

impl Config {
    /// The bounds `read_config` applies, checked on a configuration from anywhere.
    pub fn check(&self) -> Result<(), ModelError> {
        let l = LIMITS;
        within("lead", self.lead_s, l.lead_s, "s")?;
        match &self.source {
            Source::Synthesis {
                sea,
                duration_s,
                dt_s,
                rao,
                ..
            } => {
                within("hs", sea.hs_m, l.hs_m, "m")?;
                within("tp", sea.tp_s, l.tp_s, "s")?;
                within("gamma", sea.gamma, l.gamma, "")?;
                within("duration", *duration_s, l.duration_s, "s")?;
                within("synthesis_step", *dt_s, l.synthesis_step_s, "s")?;
                match sample_count(*duration_s, *dt_s) {
                    Some(n) if n <= l.max_samples => {}
                    _ => {
                        return Err(ModelError::Error(format!(
                            "restored state: duration/synthesis_step: expected 4 to {} samples, found {duration_s} s / {dt_s} s",
                            l.max_samples
                        )))
                    }
                }
                rao.check()
                    .map_err(|e| ModelError::Error(format!("restored state: {e}")))?;
            }
            // The series is read again (size-capped, regular files only) when first used.
            Source::Replay { .. } => {}
        }
        Ok(())
    }
}

impl BargeMotion {
    /// [`fmi2_export::Model::validate_restored`] for this model.
    pub fn check_restored(&self) -> Result<(), ModelError> {
        match &self.config {
            Some(c) => c.check(),
            None => Ok(()),
        }
    }
}
