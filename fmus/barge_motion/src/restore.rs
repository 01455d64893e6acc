//! Checks of a restored (deserialised) `barge_motion` state: the configuration inside it went
//! through [`BargeMotion::read_config`] once, in whichever process wrote it; a state read back
//! from bytes must pass the same bounds again before anything is built from it, since a
//! changed `synthesis_step` alone asks for an arbitrarily large record.

use crate::fmu::{BargeMotion, Config, Source, LIMITS};
use crate::rao::{RaoTable, MAX_ABS_PHASE_RAD, MAX_AMPLITUDE, MAX_OMEGA_RAD_S};
use crate::synth::sample_count;
use fmi2_export::ModelError;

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

impl RaoTable {
    /// The invariants [`RaoTable::from_csv_str`] establishes: at least two rows, equal
    /// column lengths, ω finite, strictly ascending in (0, MAX_OMEGA_RAD_S], amplitudes in
    /// [0, MAX_AMPLITUDE], phases unwrapped (steps within ±π) and bounded.
    pub fn check(&self) -> Result<(), String> {
        let n = self.omega_rad_s.len();
        if n < 2 {
            return Err(format!("RAO table: need at least 2 rows, found {n}"));
        }
        for (name, len) in [
            ("heave_amp", self.heave_amp.len()),
            ("heave_phase", self.heave_phase.len()),
            ("pitch_amp", self.pitch_amp.len()),
            ("pitch_phase", self.pitch_phase.len()),
        ] {
            if len != n {
                return Err(format!("RAO table: {name} has {len} rows, omega has {n}"));
            }
        }
        let mut prev = 0.0;
        for &w in &self.omega_rad_s {
            if !(w > prev && w <= MAX_OMEGA_RAD_S) {
                return Err(format!(
                    "RAO table: omega {w} rad/s: expected strictly ascending in (0, {MAX_OMEGA_RAD_S:e}]"
                ));
            }
            prev = w;
        }
        for a in self.heave_amp.iter().chain(&self.pitch_amp) {
            if !(0.0..=MAX_AMPLITUDE).contains(a) {
                return Err(format!(
                    "RAO table: amplitude {a}: expected 0 ..= {MAX_AMPLITUDE:e}"
                ));
            }
        }
        // Unwrapping adds at most π per row to the first (bounded) phase.
        let bound = MAX_ABS_PHASE_RAD + std::f64::consts::PI * n as f64;
        for p in [&self.heave_phase, &self.pitch_phase] {
            if p.iter().any(|x| !(x.abs() <= bound)) {
                return Err(format!("RAO table: a phase beyond ±{bound} rad"));
            }
            if p.windows(2)
                .any(|w| !((w[1] - w[0]).abs() <= std::f64::consts::PI * (1.0 + 1e-12)))
            {
                return Err("RAO table: phases not unwrapped (a step beyond ±π)".into());
            }
        }
        Ok(())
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
