//! The generic predictor FMU: the contract's variable table, sampling, ready flag and
//! pass-through, around a [`Predictor`] that only maps a history window to a prediction.

use crate::history::History;
pub use crate::variables::vr;
use crate::variables::{check_contract_real, describe, read_config};
use fmi2_export::table::Var;
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::ModelDescription;
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Default Eq. 21 natural frequency [rad/s] (paper Sect. 4.3).
pub const DEFAULT_OMEGA_N: f64 = 0.8;

/// What the predictor's inputs are and what it predicts: the contract parameters `noise_heave`,
/// `noise_pitch`, `input_filter`, `omega_n` and `target`. The inputs are u = F(x + n): x the true
/// motion, n white noise of std `noise_std` per sample, F the Eq. 21 low-pass (ωn = `omega_n`)
/// when `eq21`, else identity. The prediction is of x, or of F(x) (the chain without its noise)
/// when `target_filtered`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InputChain {
    /// Std of the white measurement noise per sample, `[heave m, pitch rad]`; 0 = clean.
    pub noise_std: [f64; 2],
    /// The inputs passed the Eq. 21 low-pass (`input_filter` = 1).
    pub eq21: bool,
    /// Natural frequency of the Eq. 21 filter [rad/s] (used when `eq21`).
    pub omega_n: f64,
    /// The prediction is of the filtered motion F(x) (`target` = 1; only with `eq21`, F being
    /// the identity otherwise): what the paper's network was trained to predict.
    #[serde(default)]
    pub target_filtered: bool,
}

impl Default for InputChain {
    fn default() -> Self {
        InputChain::CLEAN
    }
}

impl InputChain {
    /// Clean, unfiltered samples of the true motion (the contract's default).
    pub const CLEAN: InputChain = InputChain {
        noise_std: [0.0, 0.0],
        eq21: false,
        omega_n: DEFAULT_OMEGA_N,
        target_filtered: false,
    };
    /// True when the inputs are noise-free.
    pub fn is_noise_free(&self) -> bool {
        self.noise_std == [0.0, 0.0]
    }
    /// True for noise-free, unfiltered inputs.
    pub fn is_clean(&self) -> bool {
        self.is_noise_free() && !self.eq21
    }
    /// True when the prediction is of the filtered motion F(x), not of x (`target` = 1 with
    /// `input_filter` = 1).
    pub fn predicts_filtered(&self) -> bool {
        self.eq21 && self.target_filtered
    }
    /// Name of the chain's kind: `clean`, `noisy`, `noisy_eq21` or `clean_eq21`, with
    /// `_target_filtered` appended when the prediction is of the filtered motion (weight sets
    /// and coefficient sets are named after it).
    pub fn tag(&self) -> &'static str {
        match (self.is_noise_free(), self.eq21, self.predicts_filtered()) {
            (true, false, _) => "clean",
            (false, false, _) => "noisy",
            (false, true, false) => "noisy_eq21",
            (true, true, false) => "clean_eq21",
            (false, true, true) => "noisy_eq21_target_filtered",
            (true, true, true) => "clean_eq21_target_filtered",
        }
    }
    /// The contract parameters that declare this chain, with their values (for messages).
    pub fn describe(&self) -> String {
        format!(
            "noise_heave {} m, noise_pitch {} rad, input_filter {}{}",
            self.noise_std[0],
            self.noise_std[1],
            self.eq21 as i32,
            if self.eq21 {
                format!(
                    ", omega_n {} rad/s, target {}",
                    self.omega_n, self.target_filtered as i32
                )
            } else {
                String::new()
            }
        )
    }
    /// The refusal of a predictor that has no model for this chain: names the parameters that
    /// declare it and the chains `available`.
    pub fn refusal(&self, model: &str, available: &[&str]) -> ModelError {
        let params = match (self.is_noise_free(), self.eq21, self.predicts_filtered()) {
            (false, true, false) => "noise_heave/noise_pitch/input_filter",
            (false, true, true) => "noise_heave/noise_pitch/input_filter/target",
            (true, true, true) => "input_filter/target",
            (false, false, _) => "noise_heave/noise_pitch",
            _ => "input_filter",
        };
        ModelError::Error(format!(
            "{params}: {model} has no model for {} input ({}); it has: {}",
            self.tag(),
            self.describe(),
            if available.is_empty() {
                "none".to_string()
            } else {
                available.join(", ")
            }
        ))
    }
}

/// Largest horizon the contract allows [s].
pub const MAX_HORIZON_S: f64 = 5.0;
/// Default horizon [s]: the paper's best prediction time (Sect. 4.3).
pub const DEFAULT_HORIZON_S: f64 = 3.0;
/// Default sampling period [s]: the paper's data rate (Sect. 2.3).
pub const DEFAULT_SAMPLE_PERIOD_S: f64 = 0.1;

/// Parameter values seen at `exit_initialization`, each within its declared range; `X` holds
/// the predictor's own parameters ([`Predictor::Extra`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Config<X = ()> {
    /// Prediction horizon [s], 0..=[`MAX_HORIZON_S`].
    pub horizon_s: f64,
    /// Sampling period [s], >= 1 ms.
    pub sample_period_s: f64,
    /// What the inputs are (noise, Eq. 21 filter).
    pub chain: InputChain,
    /// Values of [`Predictor::extra_parameters`].
    pub extra: X,
}

/// What a predictor implements: everything else (sampling, ready, FMI) is generic.
pub trait Predictor: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// FMI modelIdentifier (= crate name).
    const MODEL_IDENTIFIER: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// Values of the predictor's own parameters, read from [`Predictor::extra_parameters`]
    /// (`()` for a predictor without any).
    type Extra: Default + Clone;
    /// The predictor's own Real parameters, each declared once (name, unit, start, range,
    /// description, the field of [`Predictor::Extra`] it is read into): build them with
    /// [`crate::parameter`] and list them through [`crate::numbered`] (value references from
    /// [`vr::FIRST_EXTRA`]). Their ranges are checked before [`Predictor::configure`].
    fn extra_parameters() -> Vec<Var<Self::Extra>> {
        Vec::new()
    }
    /// Load resources (coefficients, weights) at instantiation.
    fn load(ctx: &InstantiateContext) -> Result<Self, ModelError>;
    /// Check the rules that tie parameters together or to the resources, and precompute (e.g.
    /// Wiener weights for the horizon); each value is already within its declared range.
    fn configure(&mut self, cfg: &Config<Self::Extra>) -> Result<(), ModelError>;
    /// Samples needed before `predict` may be called (also the history kept).
    fn history_len(&self) -> usize;
    /// Called for every sample, before `predict` (streaming predictors update state here).
    fn on_sample(&mut self, _sample: [f64; 2]) {}
    /// Predict `[heave_m, pitch_rad]` at `t_s + horizon_s` from `window` (oldest first, the
    /// last element is the sample at t_s, `window.len() == history_len()`).
    fn predict(&mut self, window: &[[f64; 2]], horizon_s: f64) -> Result<[f64; 2], ModelError>;
    /// Check a predictor restored from a serialised FMU state against the bounds that
    /// [`Predictor::load`] and [`Predictor::configure`] apply (weights sizes, shapes). A
    /// predictor whose state holds sizes or tables must override this; the default accepts.
    fn check_restored(&self) -> Result<(), ModelError> {
        Ok(())
    }
}

/// The FMU model of predictor `P`: implements [`fmi2_export::Model`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PredictorFmu<P> {
    /// The predictor itself.
    pub predictor: P,
    history: History,
    t0_s: f64,
    sample_period_s: f64,
    horizon_s: f64,
    /// Index of the next sample instant t0 + n*sample_period.
    next_sample: u64,
}

impl<P: Predictor> PredictorFmu<P> {
    /// Feed one sample and return `(prediction, ready)`, as the FMU does at a sample instant.
    pub fn sample(&mut self, s: [f64; 2]) -> Result<([f64; 2], bool), ModelError> {
        self.history.push(s);
        self.predictor.on_sample(s);
        let need = self.predictor.history_len();
        if self.history.len() < need {
            return Ok((s, false));
        }
        if self.horizon_s == 0.0 {
            // The contract: horizon 0 is the current sample, whatever the predictor.
            return Ok((s, true));
        }
        let horizon = self.horizon_s;
        let p = self.predictor.predict(self.history.as_slice(), horizon)?;
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(ModelError::Error(format!(
                "{}: non-finite prediction {:?} at horizon {} s",
                P::MODEL_IDENTIFIER,
                p,
                horizon
            )));
        }
        Ok((p, true))
    }
}

impl<P: Predictor> Model for PredictorFmu<P> {
    fn description() -> ModelDescription {
        describe::<P>()
    }

    fn validate_restored(&mut self, _values: &Values) -> Result<(), ModelError> {
        let bad =
            |m: String| ModelError::Error(format!("{}: restored state: {m}", P::MODEL_IDENTIFIER));
        self.predictor.check_restored()?;
        let need = self.predictor.history_len();
        if !self.history.is_consistent()
            || (self.history.capacity() != 1 && self.history.capacity() != need)
        {
            return Err(bad(format!(
                "history of capacity {} holding {} samples, expected capacity {need}",
                self.history.capacity(),
                self.history.len()
            )));
        }
        if !(self.t0_s.is_finite()) {
            return Err(bad(format!("t0 = {} s, expected finite", self.t0_s)));
        }
        for (r, x) in [
            (vr::SAMPLE_PERIOD, self.sample_period_s),
            (vr::HORIZON, self.horizon_s),
        ] {
            check_contract_real(r, x).map_err(|e| bad(e.to_string()))?;
        }
        Ok(())
    }

    fn instantiate(
        ctx: &InstantiateContext,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        let predictor = P::load(ctx)?;
        Ok(PredictorFmu {
            predictor,
            history: History::new(1),
            t0_s: 0.0,
            sample_period_s: DEFAULT_SAMPLE_PERIOD_S,
            horizon_s: DEFAULT_HORIZON_S,
            next_sample: 0,
        })
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let cfg = read_config::<P>(values)?;
        self.predictor.configure(&cfg)?;
        self.history = History::new(self.predictor.history_len());
        self.t0_s = t;
        self.sample_period_s = cfg.sample_period_s;
        self.horizon_s = cfg.horizon_s;
        self.next_sample = 0;
        values.set_real(vr::HEAVE_PRED, 0.0);
        values.set_real(vr::PITCH_PRED, 0.0);
        values.set_boolean(vr::READY, false);
        log.log(
            LogLevel::Ok,
            "logEvents",
            &format!(
                "{}: horizon {} s, sample_period {} s, {} input ({}), {} samples of history",
                P::MODEL_IDENTIFIER,
                cfg.horizon_s,
                cfg.sample_period_s,
                cfg.chain.tag(),
                cfg.chain.describe(),
                self.predictor.history_len()
            ),
        );
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let end = t + h;
        // Tolerance for communication points accumulated in floating point by the master.
        let eps = 1e-6 * self.sample_period_s;
        let s = [values.real(vr::HEAVE), values.real(vr::PITCH)];
        loop {
            let ts = self.t0_s + self.next_sample as f64 * self.sample_period_s;
            if ts >= end - eps {
                break;
            }
            self.next_sample += 1;
            if ts < t - eps {
                // An instant before this step's start (only after a restored FMU state at an
                // earlier time): skip it, nothing was observed then.
                continue;
            }
            if !(s[0].is_finite() && s[1].is_finite()) {
                return Err(ModelError::Error(format!(
                    "heave/pitch: expected finite inputs, found {} m / {} rad at t = {t} s",
                    s[0], s[1]
                )));
            }
            let (p, ready) = self.sample(s)?;
            values.set_real(vr::HEAVE_PRED, p[0]);
            values.set_real(vr::PITCH_PRED, p[1]);
            values.set_boolean(vr::READY, ready);
        }
        Ok(())
    }
}

/// The persistence predictor: the prediction is the last sample (the baseline every other
/// predictor must beat). Needs one sample of history.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Persistence;

impl Predictor for Persistence {
    const MODEL_IDENTIFIER: &'static str = "predictor_persistence";
    const DESCRIPTION: &'static str = "Persistence baseline: predicted motion = last sample";
    type Extra = ();
    fn load(_ctx: &InstantiateContext) -> Result<Self, ModelError> {
        Ok(Persistence)
    }
    fn configure(&mut self, _cfg: &Config) -> Result<(), ModelError> {
        Ok(())
    }
    fn history_len(&self) -> usize {
        1
    }
    fn predict(&mut self, window: &[[f64; 2]], _horizon_s: f64) -> Result<[f64; 2], ModelError> {
        window
            .last()
            .copied()
            .ok_or_else(|| ModelError::Error("persistence: empty history".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn persistence_satisfies_the_contract() {
        crate::testing::check_contract::<Persistence>(None, &[]);
    }

    #[test]
    fn sample_instants_are_counted_not_accumulated() {
        // 0.03 s communication steps: sample instants 0, 0.1, 0.2 ... fall inside steps
        // [0.09, 0.12), [0.18, 0.21) ...; exactly one sample per 0.1 s.
        let (mut m, mut v) = crate::testing::instantiate::<Persistence>(None, 1.0, &[]).unwrap();
        let mut seen = Vec::new();
        for k in 0..100 {
            let t = k as f64 * 0.03;
            v.set_real(vr::HEAVE, t);
            m.do_step(&mut v, t, 0.03, &mut fmi2_export::NoLog).unwrap();
            let y = v.real(vr::HEAVE_PRED);
            if seen.last() != Some(&y) {
                seen.push(y);
            }
        }
        // Each sample is the (ZOH) input at the communication point whose step holds the instant.
        assert_eq!(seen.len(), 30);
        assert!((seen[1] - 0.09).abs() < 1e-12 && (seen[2] - 0.18).abs() < 1e-12);
    }

    #[test]
    fn bad_sample_period_is_an_error_naming_it() {
        let md = describe::<Persistence>();
        let mut values = Values::from_description(&md);
        let ctx = InstantiateContext {
            instance_name: "x",
            resource_dir: None,
        };
        let mut m =
            PredictorFmu::<Persistence>::instantiate(&ctx, &mut values, &mut fmi2_export::NoLog)
                .unwrap();
        values.set_real(vr::SAMPLE_PERIOD, 0.0);
        let e = m
            .exit_initialization(&mut values, 0.0, &mut fmi2_export::NoLog)
            .unwrap_err();
        assert!(e.to_string().contains("sample_period"), "{e}");
    }
}
