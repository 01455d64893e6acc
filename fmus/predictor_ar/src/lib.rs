//! `predictor_ar`: an autoregressive predictor of barge heave and pitch.
//!
//! Each channel x (heave [m], pitch [rad]) has its own AR(p) model on the 0.1 s grid,
//!
//!   x̂(t_n) = Σ_{k=1..p} a_k x(t_{n−k}),
//!
//! fitted by least squares ([`fit_ar`]) on the eight Fig. 4 training sea states (2000 s at 0.1 s,
//! each record scaled to unit std so that every sea state weighs the same). Zero mean, no
//! intercept (the motion is zero-mean). The prediction at horizon h is the one-step model
//! iterated `ceil(h/dt)` times on its own outputs ([`predict_iterated`]), linearly interpolated
//! between the two grid points that bracket h.
//!
//! Coefficients: `resources/ar_coefficients.json`, written by
//! `cargo run -p lstm_train --release -- fit-ar` (see `fmus/PREDICTORS.md`).
#![deny(unsafe_code)]
// No unwrap, expect or unchecked indexing outside tests: this code is reachable from the C ABI
// (a module that indexes says why its indices are in bounds).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

pub mod coefficients;
pub mod fit;

pub use coefficients::ArCoefficients;
pub use fit::{fit_ar, fit_ar_ridge, predict_at, predict_iterated};

use fmi2_export::{InstantiateContext, ModelError};
use predictor_common::{Config, Predictor, PredictorFmu};
use serde::{Deserialize, Serialize};

/// File name of the coefficients inside the FMU's `resources/`.
pub const COEFFICIENTS_FILE: &str = "ar_coefficients.json";

/// The AR predictor (see the module header).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Ar {
    pub coef: ArCoefficients,
}

impl Ar {
    /// Predict `[heave, pitch]` at `horizon_s` after the last sample of `window` (oldest first).
    pub fn predict_window(&self, window: &[[f64; 2]], horizon_s: f64) -> [f64; 2] {
        let n = window.len();
        let mut out = [0.0; 2];
        let mut buf = Vec::with_capacity(n);
        let channels = [&self.coef.heave, &self.coef.pitch];
        for (c, (coef, o)) in channels.into_iter().zip(&mut out).enumerate() {
            buf.clear();
            buf.extend(window.iter().filter_map(|s| s.get(c)));
            *o = predict_at(coef, &buf, horizon_s, self.coef.dt_s);
        }
        out
    }
}

impl Predictor for Ar {
    const MODEL_IDENTIFIER: &'static str = "predictor_ar";
    const DESCRIPTION: &'static str =
        "Barge heave/pitch predictor: AR(p) per channel, least squares on the Fig. 4 training seas, iterated to the horizon";
    type Extra = ();

    fn load(ctx: &InstantiateContext) -> Result<Self, ModelError> {
        let dir = ctx.resource_dir.ok_or_else(|| {
            ModelError::Error(format!(
                "predictor_ar: no resource directory given; {COEFFICIENTS_FILE} is needed"
            ))
        })?;
        let path = dir.join(COEFFICIENTS_FILE);
        let coef = ArCoefficients::from_file(&path).map_err(ModelError::Error)?;
        Ok(Ar { coef })
    }

    fn configure(&mut self, cfg: &Config) -> Result<(), ModelError> {
        // The coefficients model the clean motion; iterated on noisy or filtered samples they
        // predict the noise and the filter's lag (predictor_kalman carries both).
        if !cfg.chain.is_clean() {
            return Err(cfg.chain.refusal(Self::MODEL_IDENTIFIER, &["clean"]));
        }
        if (cfg.sample_period_s - self.coef.dt_s).abs() > 1e-9 {
            return Err(ModelError::Error(format!(
                "sample_period: the AR coefficients were fitted at {} s, found {} s",
                self.coef.dt_s, cfg.sample_period_s
            )));
        }
        Ok(())
    }

    fn history_len(&self) -> usize {
        self.coef.order()
    }

    fn predict(&mut self, window: &[[f64; 2]], horizon_s: f64) -> Result<[f64; 2], ModelError> {
        Ok(self.predict_window(window, horizon_s))
    }
}

/// The FMU model type.
pub type ArFmu = PredictorFmu<Ar>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn resources() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
    }

    #[test]
    fn satisfies_the_predictor_contract() {
        predictor_common::testing::check_contract::<Ar>(Some(&resources()), &[]);
    }

    #[test]
    fn one_step_prediction_is_the_dot_product() {
        let ar = Ar::load(&InstantiateContext {
            instance_name: "t",
            resource_dir: Some(&resources()),
        })
        .unwrap();
        let p = ar.coef.order();
        let w: Vec<[f64; 2]> = (0..p)
            .map(|i| predictor_common::testing::test_motion(i as f64 * 0.1))
            .collect();
        let got = ar.predict_window(&w, ar.coef.dt_s);
        for c in 0..2 {
            let coef = if c == 0 {
                &ar.coef.heave
            } else {
                &ar.coef.pitch
            };
            // a_1 multiplies the newest sample.
            let manual: f64 = (0..p).map(|k| coef[k] * w[p - 1 - k][c]).sum();
            assert!(
                (got[c] - manual).abs() <= 1e-12 * manual.abs().max(1e-6),
                "{c}: {} vs {manual}",
                got[c]
            );
        }
    }

    #[test]
    fn missing_coefficients_file_is_a_clear_error() {
        let dir = std::env::temp_dir().join("predictor_ar_no_such_dir");
        match Ar::load(&InstantiateContext {
            instance_name: "t",
            resource_dir: Some(&dir),
        }) {
            Err(ModelError::Error(m)) => assert!(m.contains(COEFFICIENTS_FILE), "{m}"),
            other => panic!("expected an error, got {:?}", other.map(|_| ())),
        }
    }
}

#[cfg(test)]
fmi2_conformance::conformance_tests!(ArFmu);

#[cfg(feature = "export")]
fmi2_export::export_fmu!(ArFmu);
