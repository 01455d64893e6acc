//! Checks of a restored (deserialised) `barge_motion` state: the configuration inside it went
//! through [`BargeMotion::read_config`] once, in whichever process wrote it; a state read back
//! from bytes must pass the same bounds again before anything is built from it, since a
//! changed `synthesis_step` alone asks for an arbitrarily large record. The bounds are those
//! declared in the variable table (`fmu::table()`), checked by the same function that checks the
//! parameters.

use crate::fmu::{checked_sample_count, table, vr, BargeMotion, Config, Source};
use fmi2_export::ModelError;
use modeldesc::VarType;

/// A message of the restore checks.
fn restored(e: ModelError) -> ModelError {
    ModelError::Error(format!("restored state: {e}"))
}

/// `x` checked against the declared range of the Real parameter with value reference `vr`.
fn within(vr: u32, x: f64) -> Result<(), ModelError> {
    let var = table()
        .iter()
        .find(|v| v.ty == VarType::Real && v.vr == vr)
        .ok_or_else(|| restored(ModelError::Error(format!("no Real parameter {vr}"))))?;
    fmi2_export::table::checked(var, 0, x)
        .map(|_| ())
        .map_err(restored)
}

impl Config {
    /// The bounds `read_config` applies, checked on a configuration from anywhere.
    pub fn check(&self) -> Result<(), ModelError> {
        within(vr::LEAD, self.lead_s)?;
        match &self.source {
            Source::Synthesis {
                sea,
                duration_s,
                dt_s,
                rao,
                ..
            } => {
                within(vr::HS, sea.hs_m)?;
                within(vr::TP, sea.tp_s)?;
                within(vr::GAMMA, sea.gamma)?;
                within(vr::DURATION, *duration_s)?;
                within(vr::SYNTHESIS_STEP, *dt_s)?;
                checked_sample_count(*duration_s, *dt_s).map_err(restored)?;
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
