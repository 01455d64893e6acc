//! The `sensor_filter` FMU (FMI 2.0 Co-Simulation): the variable table around [`crate::sensor`].
//! No FFI here; the FMI layer is `fmi2_export`.
//!
//! Feedthrough: `heave_true`/`pitch_true` are the inputs passed through (they depend directly on
//! `heave`/`pitch`); every other output depends on no input at the same communication point (see
//! [`crate::sensor`] for why), so a master may step this FMU before or after its source.

use crate::sensor::{Estimator, Sensor, SensorParams};
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, ModelDescription};
use serde::{Deserialize, Serialize};

/// The parameters as the variable table reads them (ranges checked there): the sensor's
/// parameters, with the seed and the estimator as the FMI Integers they arrive as.
struct Settings {
    params: SensorParams,
    seed: i32,
    estimator: i32,
}

fmi2_export::variables! {
    fn table() -> [Settings];
    Real HEAVE: Input Continuous "heave" .unit("m").start(0.0).describe("True barge heave");
    Real PITCH: Input Continuous "pitch" .unit("rad").display_unit("deg").start(0.0)
        .describe("True barge pitch (paper convention)");
    Real NOISE_HEAVE: Parameter Fixed "noise_heave" .unit("m").start(0.063).range(0.0, 100.0)
        .bind_f64(|s| { let [heave, _] = &mut s.params.noise_std; heave })
        .describe("Std of white Gaussian heave noise per sample (0 = off); default 0.2 x heave std at Hs 3/Tp 12 (a choice: the paper gives no level)");
    Real NOISE_PITCH: Parameter Fixed "noise_pitch" .unit("rad").display_unit("deg").start(2.39e-3)
        .range(0.0, 1.0)
        .bind_f64(|s| { let [_, pitch] = &mut s.params.noise_std; pitch })
        .describe("Std of white Gaussian pitch noise per sample (0 = off); default 0.137 deg = 0.2 x pitch std (a choice: the paper gives no level)");
    Integer SEED: Parameter Fixed "seed" .start(1).bind_i32(|s| &mut s.seed)
        .describe("Noise seed (ChaCha8, counter-based per sample)");
    Real SAMPLE_PERIOD: Parameter Fixed "sample_period" .unit("s").start(0.1).range(1e-4, 10.0)
        .bind_f64(|s| &mut s.params.sample_period_s)
        .describe("Sensor sample period: noise drawn and filters updated at t0 + k*sample_period whatever the communication step");
    Real OMEGA_N: Parameter Fixed "omega_n" .unit("rad/s").start(0.8).range(1e-3, 1e3)
        .bind_f64(|s| &mut s.params.omega_n)
        .describe("Eq. 21 cut-off frequency (Sect. 4.3: 0.8)");
    Integer ESTIMATOR: Parameter Fixed "estimator" .start(0).range(0.0, 1.0)
        .bind_i32(|s| &mut s.estimator)
        .describe("*_filtered shows: 0 = Eq. 21 low-pass, 1 = Kalman wave-model observer");
    Real WAVE_OMEGA: Parameter Fixed "wave_omega" .unit("rad/s")
        .start(2.0 * std::f64::consts::PI / 12.0).range(0.05, 10.0)
        .bind_f64(|s| &mut s.params.wave_omega)
        .describe("Kalman model peak frequency (modes at 0.7, 1.0, 1.4 x wave_omega)");
    Real KALMAN_HEAVE_STD: Parameter Fixed "kalman_heave_std" .unit("m").start(0.314)
        .range(1e-6, 100.0)
        .bind_f64(|s| { let [heave, _] = &mut s.params.signal_std; heave })
        .describe("Expected heave std for the Kalman process noise (default: Hs 3/Tp 12 record)");
    Real KALMAN_PITCH_STD: Parameter Fixed "kalman_pitch_std" .unit("rad").display_unit("deg")
        .start(0.01194).range(1e-8, 1.0)
        .bind_f64(|s| { let [_, pitch] = &mut s.params.signal_std; pitch })
        .describe("Expected pitch std for the Kalman process noise (default 0.684 deg, Hs 3/Tp 12)");
    Real HEAVE_TRUE: Output Continuous "heave_true" .unit("m").depends_on(&["heave"])
        .describe("Input heave passed through");
    Real PITCH_TRUE: Output Continuous "pitch_true" .unit("rad").display_unit("deg")
        .depends_on(&["pitch"]).describe("Input pitch passed through");
    Real HEAVE_NOISY: Output Discrete "heave_noisy" .unit("m").depends_on(&[])
        .describe("Measured heave (true + noise), held between samples");
    Real PITCH_NOISY: Output Discrete "pitch_noisy" .unit("rad").display_unit("deg")
        .depends_on(&[]).describe("Measured pitch (true + noise), held between samples");
    Real HEAVE_LOWPASS: Output Continuous "heave_lowpass" .unit("m").depends_on(&[])
        .describe("Eq. 21 low-pass of the measured heave");
    Real PITCH_LOWPASS: Output Continuous "pitch_lowpass" .unit("rad").display_unit("deg")
        .depends_on(&[]).describe("Eq. 21 low-pass of the measured pitch");
    Real HEAVE_KALMAN: Output Continuous "heave_kalman" .unit("m").depends_on(&[])
        .describe("Kalman wave-model estimate of heave");
    Real PITCH_KALMAN: Output Continuous "pitch_kalman" .unit("rad").display_unit("deg")
        .depends_on(&[]).describe("Kalman wave-model estimate of pitch");
    Real HEAVE_FILTERED: Output Continuous "heave_filtered" .unit("m").depends_on(&[])
        .describe("Selected estimator's heave");
    Real PITCH_FILTERED: Output Continuous "pitch_filtered" .unit("rad").display_unit("deg")
        .depends_on(&[]).describe("Selected estimator's pitch");
}

/// Most samples one communication step may take (guards against absurd h/T).
pub const MAX_SAMPLES_PER_STEP: u64 = 10_000_000;

/// The FMU model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SensorFilter {
    /// Set at exit_initialization.
    pub sensor: Option<Sensor>,
}

impl SensorFilter {
    /// Read and check the parameters.
    pub fn read_params(values: &Values) -> Result<SensorParams, ModelError> {
        let mut s = Settings {
            params: SensorParams::defaults(),
            seed: 0,
            estimator: 0,
        };
        fmi2_export::table::read(table(), values, &mut s)?;
        let estimator = match s.estimator {
            0 => Estimator::LowPass,
            1 => Estimator::Kalman,
            e => {
                return Err(ModelError::Error(format!(
                    "estimator: expected 0 (Eq. 21 low-pass) or 1 (Kalman), found {e}"
                )))
            }
        };
        Ok(SensorParams {
            seed: s.seed as i64 as u64,
            estimator,
            ..s.params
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
        let mut b = Builder::new(
            "sensor_filter",
            "Barge motion sensor: white measurement noise sampled at sample_period, the Eq. 21 low-pass (Zhang et al. 2023, Sect. 4.3) and a Kalman wave-model observer",
        );
        b.default_experiment(0.0, 2000.0, 0.1);
        fmi2_export::table::describe(&mut b, table());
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
