//! The `sensor_filter` FMU (FMI 2.0 Co-Simulation): the variable table around [`crate::sensor`].
//! No FFI here; the FMI layer is `fmi2_export`.
//!
//! Feedthrough: `heave_true`/`pitch_true` are the inputs passed through (they depend directly on
//! `heave`/`pitch`); every other output depends on no input at the same communication point (see
//! [`crate::sensor`] for why), so a master may step this FMU before or after its source.

use crate::sensor::{Estimator, Sensor, SensorParams};
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, Causality, ModelDescription, Variability};
use serde::{Deserialize, Serialize};

/// Value references (dense from 0 per type).
pub mod vr {
    pub const HEAVE: u32 = 0;
    pub const PITCH: u32 = 1;
    pub const NOISE_HEAVE: u32 = 2;
    pub const NOISE_PITCH: u32 = 3;
    pub const SAMPLE_PERIOD: u32 = 4;
    pub const OMEGA_N: u32 = 5;
    pub const WAVE_OMEGA: u32 = 6;
    pub const KALMAN_HEAVE_STD: u32 = 7;
    pub const KALMAN_PITCH_STD: u32 = 8;
    pub const HEAVE_TRUE: u32 = 9;
    pub const PITCH_TRUE: u32 = 10;
    pub const HEAVE_NOISY: u32 = 11;
    pub const PITCH_NOISY: u32 = 12;
    pub const HEAVE_LOWPASS: u32 = 13;
    pub const PITCH_LOWPASS: u32 = 14;
    pub const HEAVE_KALMAN: u32 = 15;
    pub const PITCH_KALMAN: u32 = 16;
    pub const HEAVE_FILTERED: u32 = 17;
    pub const PITCH_FILTERED: u32 = 18;
    // Integer
    pub const SEED: u32 = 0;
    pub const ESTIMATOR: u32 = 1;
}

/// Most samples one communication step may take (guards against absurd h/T).
pub const MAX_SAMPLES_PER_STEP: u64 = 10_000_000;

/// The FMU model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SensorFilter {
    /// Set at exit_initialization.
    pub sensor: Option<Sensor>,
}

fn check(name: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(ModelError::Error(format!(
            "{name}: expected {lo} <= {name} <= {hi} {unit}, found {v}"
        )))
    }
}

impl SensorFilter {
    /// Read and check the parameters.
    pub fn read_params(values: &Values) -> Result<SensorParams, ModelError> {
        let estimator = match values.integer(vr::ESTIMATOR) {
            0 => Estimator::LowPass,
            1 => Estimator::Kalman,
            e => {
                return Err(ModelError::Error(format!(
                    "estimator: expected 0 (Eq. 21 low-pass) or 1 (Kalman), found {e}"
                )))
            }
        };
        Ok(SensorParams {
            noise_std: [
                check("noise_heave", values.real(vr::NOISE_HEAVE), 0.0, 100.0, "m")?,
                check("noise_pitch", values.real(vr::NOISE_PITCH), 0.0, 1.0, "rad")?,
            ],
            signal_std: [
                check(
                    "kalman_heave_std",
                    values.real(vr::KALMAN_HEAVE_STD),
                    1e-6,
                    100.0,
                    "m",
                )?,
                check(
                    "kalman_pitch_std",
                    values.real(vr::KALMAN_PITCH_STD),
                    1e-8,
                    1.0,
                    "rad",
                )?,
            ],
            seed: values.integer(vr::SEED) as i64 as u64,
            sample_period_s: check(
                "sample_period",
                values.real(vr::SAMPLE_PERIOD),
                1e-4,
                10.0,
                "s",
            )?,
            omega_n: check("omega_n", values.real(vr::OMEGA_N), 1e-3, 1e3, "rad/s")?,
            wave_omega: check(
                "wave_omega",
                values.real(vr::WAVE_OMEGA),
                0.05,
                10.0,
                "rad/s",
            )?,
            estimator,
        })
    }

    fn inputs(values: &Values) -> Result<[f64; 2], ModelError> {
        let u = [values.real(vr::HEAVE), values.real(vr::PITCH)];
        for (n, v) in ["heave", "pitch"].iter().zip(u) {
            if !v.is_finite() {
                return Err(ModelError::Error(format!(
                    "{n}: expected a finite input, found {v}"
                )));
            }
        }
        Ok(u)
    }

    fn write(&self, values: &mut Values, t: f64) {
        values.set_real(vr::HEAVE_TRUE, values.real(vr::HEAVE));
        values.set_real(vr::PITCH_TRUE, values.real(vr::PITCH));
        let Some(s) = &self.sensor else { return };
        let [h, p] = s.outputs(t);
        values.set_real(vr::HEAVE_NOISY, h.noisy);
        values.set_real(vr::PITCH_NOISY, p.noisy);
        values.set_real(vr::HEAVE_LOWPASS, h.lowpass);
        values.set_real(vr::PITCH_LOWPASS, p.lowpass);
        values.set_real(vr::HEAVE_KALMAN, h.kalman);
        values.set_real(vr::PITCH_KALMAN, p.kalman);
        values.set_real(vr::HEAVE_FILTERED, h.filtered);
        values.set_real(vr::PITCH_FILTERED, p.filtered);
    }
}

impl Model for SensorFilter {
    fn description() -> ModelDescription {
        use Causality::{Input, Output, Parameter};
        use Variability::{Continuous, Discrete, Fixed};
        let mut b = Builder::new(
            "sensor_filter",
            "Barge motion sensor: white measurement noise sampled at sample_period, the Eq. 21 low-pass (Zhang et al. 2023, Sect. 4.3) and a Kalman wave-model observer",
        );
        b.default_experiment(0.0, 2000.0, 0.1);
        b.real(vr::HEAVE, "heave", Input, Continuous)
            .unit("m")
            .start(0.0)
            .describe("True barge heave");
        b.real(vr::PITCH, "pitch", Input, Continuous)
            .unit("rad")
            .display_unit("deg")
            .start(0.0)
            .describe("True barge pitch (paper convention)");
        b.real(vr::NOISE_HEAVE, "noise_heave", Parameter, Fixed)
            .unit("m")
            .start(0.063)
            .min(0.0)
            .describe("Std of white Gaussian heave noise per sample (0 = off); default 0.2 x heave std at Hs 3/Tp 12 (a choice: the paper gives no level)");
        b.real(vr::NOISE_PITCH, "noise_pitch", Parameter, Fixed)
            .unit("rad")
            .display_unit("deg")
            .start(2.39e-3)
            .min(0.0)
            .describe("Std of white Gaussian pitch noise per sample (0 = off); default 0.137 deg = 0.2 x pitch std (a choice: the paper gives no level)");
        b.integer(vr::SEED, "seed", Parameter, Fixed)
            .start_int(1)
            .describe("Noise seed (ChaCha8, counter-based per sample)");
        b.real(vr::SAMPLE_PERIOD, "sample_period", Parameter, Fixed)
            .unit("s")
            .start(0.1)
            .min(0.0)
            .describe("Sensor sample period: noise drawn and filters updated at t0 + k*sample_period whatever the communication step");
        b.real(vr::OMEGA_N, "omega_n", Parameter, Fixed)
            .unit("rad/s")
            .start(0.8)
            .min(0.0)
            .describe("Eq. 21 cut-off frequency (Sect. 4.3: 0.8)");
        b.integer(vr::ESTIMATOR, "estimator", Parameter, Fixed)
            .start_int(0)
            .min(0.0)
            .max(1.0)
            .describe("*_filtered shows: 0 = Eq. 21 low-pass, 1 = Kalman wave-model observer");
        b.real(vr::WAVE_OMEGA, "wave_omega", Parameter, Fixed)
            .unit("rad/s")
            .start(2.0 * std::f64::consts::PI / 12.0)
            .min(0.0)
            .describe("Kalman model peak frequency (modes at 0.7, 1.0, 1.4 x wave_omega)");
        b.real(vr::KALMAN_HEAVE_STD, "kalman_heave_std", Parameter, Fixed)
            .unit("m")
            .start(0.314)
            .min(0.0)
            .describe(
                "Expected heave std for the Kalman process noise (default: Hs 3/Tp 12 record)",
            );
        b.real(vr::KALMAN_PITCH_STD, "kalman_pitch_std", Parameter, Fixed)
            .unit("rad")
            .display_unit("deg")
            .start(0.01194)
            .min(0.0)
            .describe(
                "Expected pitch std for the Kalman process noise (default 0.684 deg, Hs 3/Tp 12)",
            );
        b.real(vr::HEAVE_TRUE, "heave_true", Output, Continuous)
            .unit("m")
            .depends_on(&["heave"])
            .describe("Input heave passed through");
        b.real(vr::PITCH_TRUE, "pitch_true", Output, Continuous)
            .unit("rad")
            .display_unit("deg")
            .depends_on(&["pitch"])
            .describe("Input pitch passed through");
        let outs: [(u32, &str, &str); 8] = [
            (
                vr::HEAVE_NOISY,
                "heave_noisy",
                "Measured heave (true + noise), held between samples",
            ),
            (
                vr::PITCH_NOISY,
                "pitch_noisy",
                "Measured pitch (true + noise), held between samples",
            ),
            (
                vr::HEAVE_LOWPASS,
                "heave_lowpass",
                "Eq. 21 low-pass of the measured heave",
            ),
            (
                vr::PITCH_LOWPASS,
                "pitch_lowpass",
                "Eq. 21 low-pass of the measured pitch",
            ),
            (
                vr::HEAVE_KALMAN,
                "heave_kalman",
                "Kalman wave-model estimate of heave",
            ),
            (
                vr::PITCH_KALMAN,
                "pitch_kalman",
                "Kalman wave-model estimate of pitch",
            ),
            (
                vr::HEAVE_FILTERED,
                "heave_filtered",
                "Selected estimator's heave",
            ),
            (
                vr::PITCH_FILTERED,
                "pitch_filtered",
                "Selected estimator's pitch",
            ),
        ];
        for (r, n, d) in outs {
            let var = if n.ends_with("noisy") {
                Discrete
            } else {
                Continuous
            };
            let v = b.real(r, n, Output, var).depends_on(&[]).describe(d);
            if n.starts_with("heave") {
                v.unit("m");
            } else {
                v.unit("rad").display_unit("deg");
            }
        }
        b.finish()
    }

    fn instantiate(
        _ctx: &InstantiateContext,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        Ok(SensorFilter { sensor: None })
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let p = Self::read_params(values)?;
        Self::inputs(values)?;
        log.log_with(LogLevel::Ok, "logEvents", &|| {
            format!(
                "sensor: T = {} s, noise {} m / {} rad, omega_n {} rad/s, estimator {:?}",
                p.sample_period_s, p.noise_std[0], p.noise_std[1], p.omega_n, p.estimator
            )
        });
        self.sensor = Some(Sensor::new(p, t));
        self.write(values, t);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let u = Self::inputs(values)?;
        let s = self
            .sensor
            .as_mut()
            .ok_or_else(|| ModelError::Error("sensor_filter: not initialised".into()))?;
        if s.advance_to(t + h, u, MAX_SAMPLES_PER_STEP).is_none() {
            return Err(ModelError::Error(format!(
                "communication step {h} s: more than {MAX_SAMPLES_PER_STEP} samples of sample_period {} s in one step",
                s.params.sample_period_s
            )));
        }
        self.write(values, t + h);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values, _t: f64) -> Result<(), ModelError> {
        values.set_real(vr::HEAVE_TRUE, values.real(vr::HEAVE));
        values.set_real(vr::PITCH_TRUE, values.real(vr::PITCH));
        Ok(())
    }
}
