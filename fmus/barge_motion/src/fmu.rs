//! The `barge_motion` FMU (FMI 2.0 Co-Simulation): the variable table and the evaluation of the
//! barge motion at any communication point. No FFI here; the FMI layer is `fmi2_export`.
//!
//! The motion is a pure function of time, built once at `fmi2ExitInitializationMode` from the
//! parameters: either a JONSWAP synthesis ([`seakeeping::synth`]) on the grid n·synthesis_step,
//! evaluated between grid points by cubic Hermite interpolation with the exact spectral rates
//! (C1, no stair steps at any communication step), or a replayed CSV ([`crate::replay`]).
//! A synthesised record is periodic with period N·synthesis_step (= `duration`), so times beyond
//! it (and before 0) wrap; a replay outside the file's interval is an error.
//!
//! The record sits behind an `Arc`, so FMU-state get/set is a cheap clone. Serialised states
//! skip the record and keep the resolved configuration; the record is rebuilt on first use after
//! deserialisation, which gives a bit-identical record because the synthesis is deterministic in
//! (parameters, seed, RAO file) and a replay re-reads the same file.

use crate::interp::Periodic;
use crate::replay::ReplaySeries;
use fmi2_export::{InstantiateContext, Log, LogLevel, Model, ModelError, Values};
use modeldesc::{Builder, ModelDescription};
use seakeeping::rao::RaoTable;
use seakeeping::sea::{fig4_preset, SeaState};
use seakeeping::synth::{generate, sample_count, BargeSeries};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The parameters as the variable table reads them (ranges checked there).
#[derive(Debug, Default)]
pub(crate) struct Settings {
    preset: i32,
    hs_m: f64,
    tp_s: f64,
    gamma: f64,
    seed: i32,
    duration_s: f64,
    synthesis_step_s: f64,
    source: i32,
    series_file: String,
    rao_file: String,
    lead_s: f64,
}

fmi2_export::variables! {
    pub(crate) fn table() -> [Settings];
    Integer PRESET: Parameter Fixed "preset" .start(5).range(0.0, 9.0)
        .bind_i32(|s| &mut s.preset)
        .describe("0 = custom sea state (hs, tp, gamma); 1..9 = Fig. 4: Tp 8/12/16 s x Hs 1/3/5 m, 5 = Hs 3 m / Tp 12 s (test set)");
    Real HS: Parameter Fixed "hs" .unit("m").start(3.0).range(0.0, 30.0)
        .bind_f64(|s| &mut s.hs_m)
        .describe("Significant wave height (preset 0 only)");
    Real TP: Parameter Fixed "tp" .unit("s").start(12.0).range(1.0, 40.0)
        .bind_f64(|s| &mut s.tp_s)
        .describe("JONSWAP peak period (preset 0 only)");
    Real GAMMA: Parameter Fixed "gamma" .start(3.3).range(1.0, 20.0)
        .bind_f64(|s| &mut s.gamma)
        .describe("JONSWAP peak enhancement factor (preset 0 only)");
    Integer SEED: Parameter Fixed "seed" .start(0)
        .bind_i32(|s| &mut s.seed)
        .describe("Phase seed (ChaCha8); with a preset, 0 = the preset's own seed (= its index)");
    Real DURATION: Parameter Fixed "duration" .unit("s").start(2000.0).range(1e-3, 1e7)
        .bind_f64(|s| &mut s.duration_s)
        .describe("Synthesised record length = its period (times beyond wrap); Sect. 2.3: 2000 s");
    Real SYNTHESIS_STEP: Parameter Fixed "synthesis_step" .unit("s").start(0.1).range(1e-4, 10.0)
        .bind_f64(|s| &mut s.synthesis_step_s)
        .describe("Synthesis grid; outputs are cubic-Hermite interpolated between grid points (Sect. 2.3: 0.1 s)");
    Integer SOURCE: Parameter Fixed "source" .start(0).range(0.0, 1.0)
        .bind_i32(|s| &mut s.source)
        .describe("0 = JONSWAP synthesis, 1 = replay series_file");
    String SERIES_FILE: Parameter Fixed "series_file" .start("")
        .bind_string(|s| &mut s.series_file)
        .describe("CSV with columns time [s], heave [m], pitch [rad, positive raises +x] (optional wave [m]); relative to resources/ unless absolute");
    String RAO_FILE: Parameter Fixed "rao_file" .start("barge_rao.csv")
        .bind_string(|s| &mut s.rao_file)
        .describe("RAO table (Capytaine convention), relative to resources/ unless absolute");
    Real LEAD: Parameter Fixed "lead" .unit("s").start(0.0).range(-1e6, 1e6)
        .bind_f64(|s| &mut s.lead_s)
        .describe("Oracle shift tau: *_oracle = true motion at t + tau (positive = future, negative = lag)");
    Real HEAVE: Output Continuous "heave" .unit("m").depends_on(&[])
        .describe("Barge heave at the CoG, positive up");
    Real PITCH: Output Continuous "pitch" .unit("rad").display_unit("deg").depends_on(&[])
        .describe("Barge pitch, paper Eq. 3 convention (positive raises the +x end)");
    Real HEAVE_RATE: Output Continuous "heave_rate" .unit("m/s").depends_on(&[])
        .describe("d(heave)/dt");
    Real PITCH_RATE: Output Continuous "pitch_rate" .unit("rad/s").display_unit("deg/s")
        .depends_on(&[]).describe("d(pitch)/dt");
    Real HEAVE_ORACLE: Output Continuous "heave_oracle" .unit("m").depends_on(&[])
        .describe("True heave at t + lead");
    Real PITCH_ORACLE: Output Continuous "pitch_oracle" .unit("rad").display_unit("deg")
        .depends_on(&[]).describe("True pitch at t + lead");
    Real WAVE: Output Continuous "wave" .unit("m").depends_on(&[])
        .describe("Incident wave elevation at the barge centre (0 in replay without a wave column)");
}

/// Most samples of a synthesised record (read_config and the restore checks).
pub const MAX_SAMPLES: usize = 1 << 24;

/// The sample count of a `duration_s` record on the grid `dt_s`, if it is 4 to [`MAX_SAMPLES`].
pub(crate) fn checked_sample_count(duration_s: f64, dt_s: f64) -> Result<usize, ModelError> {
    match sample_count(duration_s, dt_s) {
        Some(n) if n <= MAX_SAMPLES => Ok(n),
        _ => Err(ModelError::Error(format!(
            "duration/synthesis_step: expected 4 to {MAX_SAMPLES} samples, found {duration_s} s / {dt_s} s"
        ))),
    }
}

/// Where the motion comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Source {
    /// JONSWAP synthesis through the RAO table read from `rao_path`.
    Synthesis {
        sea: SeaState,
        seed: u64,
        duration_s: f64,
        dt_s: f64,
        /// Where the table was read from (messages only).
        rao_path: PathBuf,
        /// The table itself, read when the configuration is resolved and kept in the
        /// (serialised) state, so that a state restored in another instance or process, whose
        /// unpack directory differs, rebuilds the record without the original file (before,
        /// a checkpoint restarted in a fresh unpack directory failed with "rao_file: cannot read").
        rao: RaoTable,
    },
    /// Replay of the CSV at this path.
    Replay { series_path: PathBuf },
}

/// The resolved configuration (read from the parameters at exit_initialization).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub source: Source,
    /// Oracle lead τ [s]: the `*_oracle` outputs show the motion at t + τ.
    pub lead_s: f64,
}

/// The built motion record.
#[derive(Debug, Clone, PartialEq)]
pub enum Record {
    Synth(BargeSeries),
    Replay(ReplaySeries),
}

/// Motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub heave_m: f64,
    pub heave_rate: f64,
    pub pitch_rad: f64,
    pub pitch_rate: f64,
    pub wave_m: f64,
}

impl Config {
    /// Build the record (synthesis or file read). Deterministic.
    pub fn build(&self) -> Result<Record, ModelError> {
        match &self.source {
            Source::Synthesis {
                sea,
                seed,
                duration_s,
                dt_s,
                rao,
                ..
            } => {
                let s = generate(sea, rao, *seed, *duration_s, *dt_s);
                if s.is_empty() {
                    return Err(ModelError::Error(format!(
                        "duration/synthesis_step: {duration_s} s / {dt_s} s gives no valid record"
                    )));
                }
                Ok(Record::Synth(s))
            }
            Source::Replay { series_path } => ReplaySeries::from_csv(series_path)
                .map(Record::Replay)
                .map_err(|e| ModelError::Error(format!("series_file: {e}"))),
        }
    }
}

impl Record {
    /// Motion at time `t` [s]: synthesised records wrap (periodic); replay errors outside the file.
    pub fn eval(&self, t: f64) -> Result<Motion, ModelError> {
        match self {
            Record::Synth(s) => {
                let p = |y: &[f64], dy: &[f64]| {
                    Periodic {
                        dt_s: s.dt_s,
                        y,
                        dy,
                    }
                    .eval(t)
                    .ok_or_else(|| {
                        ModelError::Error(format!(
                            "barge_motion: cannot evaluate the record at t = {t} s"
                        ))
                    })
                };
                let (heave_m, heave_rate) = p(&s.heave_m, &s.heave_rate)?;
                let (pitch_rad, pitch_rate) = p(&s.pitch_rad, &s.pitch_rate)?;
                let (wave_m, _) = p(&s.wave_m, &s.wave_rate)?;
                Ok(Motion {
                    heave_m,
                    heave_rate,
                    pitch_rad,
                    pitch_rate,
                    wave_m,
                })
            }
            Record::Replay(r) => {
                let x = r
                    .eval(t)
                    .map_err(|e| ModelError::Error(format!("series_file: {e}")))?;
                Ok(Motion {
                    heave_m: x.heave_m,
                    heave_rate: x.heave_rate,
                    pitch_rad: x.pitch_rad,
                    pitch_rate: x.pitch_rate,
                    wave_m: x.wave_m,
                })
            }
        }
    }
}

/// The FMU model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BargeMotion {
    /// The unpacked FMU's resources directory (relative file parameters resolve against it).
    pub resource_dir: Option<PathBuf>,
    /// Set at exit_initialization.
    pub config: Option<Config>,
    /// The record; skipped in serialised states and rebuilt from `config` on first use.
    #[serde(skip)]
    record: Option<Arc<Record>>,
}

fn resolve(name: &str, file: &str, resource_dir: Option<&Path>) -> Result<PathBuf, ModelError> {
    let f = file.trim();
    if f.is_empty() {
        return Err(ModelError::Error(format!(
            "{name}: expected a file name, found an empty string"
        )));
    }
    let p = PathBuf::from(f);
    if p.is_absolute() {
        return Ok(p);
    }
    match resource_dir {
        Some(d) => Ok(d.join(p)),
        None => Err(ModelError::Error(format!(
            "{name}: relative path '{f}' but the importer gave no resource location"
        ))),
    }
}

/// The synthesis source of the (range-checked) settings: the sea state of the preset or of
/// hs/tp/gamma, the seed, and the RAO table read from `rao_file`.
fn synthesis(s: &Settings, resource_dir: Option<&Path>) -> Result<Source, ModelError> {
    let (sea, seed) = match s.preset {
        0 => {
            let sea = SeaState {
                hs_m: s.hs_m,
                tp_s: s.tp_s,
                gamma: s.gamma,
            };
            (sea, s.seed as i64 as u64)
        }
        i => {
            let p = u32::try_from(i).ok().and_then(fig4_preset).ok_or_else(|| {
                ModelError::Error(format!(
                    "preset: expected 0 (custom) or 1..9 (Fig. 4), found {i}"
                ))
            })?;
            let seed = if s.seed == 0 {
                p.seed
            } else {
                s.seed as i64 as u64
            };
            (p.sea, seed)
        }
    };
    checked_sample_count(s.duration_s, s.synthesis_step_s)?;
    let rao_path = resolve("rao_file", &s.rao_file, resource_dir)?;
    let rao =
        RaoTable::from_csv(&rao_path).map_err(|e| ModelError::Error(format!("rao_file: {e}")))?;
    Ok(Source::Synthesis {
        rao,
        sea,
        seed,
        duration_s: s.duration_s,
        dt_s: s.synthesis_step_s,
        rao_path,
    })
}

impl BargeMotion {
    /// A model for in-process use (no FMI), with a configuration already resolved.
    pub fn from_config(config: Config) -> Result<Self, ModelError> {
        let rec = config.build()?;
        Ok(BargeMotion {
            resource_dir: None,
            config: Some(config),
            record: Some(Arc::new(rec)),
        })
    }

    /// Read and check the parameters.
    pub fn read_config(values: &Values, resource_dir: Option<&Path>) -> Result<Config, ModelError> {
        let mut s = Settings::default();
        fmi2_export::table::read(table(), values, &mut s)?;
        let source = match s.source {
            0 => synthesis(&s, resource_dir)?,
            1 => Source::Replay {
                series_path: resolve("series_file", &s.series_file, resource_dir)?,
            },
            n => {
                return Err(ModelError::Error(format!(
                    "source: expected 0 (synthesis) or 1 (replay), found {n}"
                )))
            }
        };
        Ok(Config {
            source,
            lead_s: s.lead_s,
        })
    }

    fn record(&mut self) -> Result<Arc<Record>, ModelError> {
        if let Some(r) = &self.record {
            return Ok(r.clone());
        }
        let cfg = self
            .config
            .as_ref()
            .ok_or_else(|| ModelError::Error("barge_motion: not initialised".into()))?;
        let r = Arc::new(cfg.build()?);
        self.record = Some(r.clone());
        Ok(r)
    }

    /// Motion at `t` and the oracle motion at t + lead.
    pub fn eval(&mut self, t: f64) -> Result<(Motion, Motion), ModelError> {
        let rec = self.record()?;
        let lead = self.config.as_ref().map(|c| c.lead_s).unwrap_or(0.0);
        let now = rec.eval(t)?;
        let ahead = if lead == 0.0 {
            now
        } else {
            rec.eval(t + lead).map_err(|e| {
                ModelError::Error(format!("heave_oracle/pitch_oracle (lead {lead} s): {e}"))
            })?
        };
        Ok((now, ahead))
    }

    fn write_outputs(&mut self, values: &mut Values, t: f64) -> Result<(), ModelError> {
        let (m, o) = self.eval(t)?;
        values.set_real(vr::HEAVE, m.heave_m);
        values.set_real(vr::PITCH, m.pitch_rad);
        values.set_real(vr::HEAVE_RATE, m.heave_rate);
        values.set_real(vr::PITCH_RATE, m.pitch_rate);
        values.set_real(vr::HEAVE_ORACLE, o.heave_m);
        values.set_real(vr::PITCH_ORACLE, o.pitch_rad);
        values.set_real(vr::WAVE, m.wave_m);
        Ok(())
    }
}

impl Model for BargeMotion {
    fn description() -> ModelDescription {
        let mut b = Builder::new(
            "barge_motion",
            "Salvage barge heave and pitch in head seas (Zhang et al. 2023, Sect. 2.3): JONSWAP synthesis through Capytaine RAOs, or CSV replay",
        );
        b.default_experiment(0.0, 2000.0, 0.1);
        fmi2_export::table::describe(&mut b, table());
        b.finish()
    }

    fn instantiate(
        ctx: &InstantiateContext,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<Self, ModelError> {
        Ok(BargeMotion {
            resource_dir: ctx.resource_dir.map(Path::to_path_buf),
            config: None,
            record: None,
        })
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        t: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let cfg = Self::read_config(values, self.resource_dir.as_deref())?;
        self.record = Some(Arc::new(cfg.build()?));
        let source = cfg.source.clone();
        let msg = move || {
            match &source {
            Source::Synthesis { sea, seed, duration_s, dt_s, rao_path, .. } => format!(
                "JONSWAP Hs {} m, Tp {} s, gamma {}, seed {seed}, {duration_s} s at {dt_s} s (periodic), RAO {}",
                sea.hs_m,
                sea.tp_s,
                sea.gamma,
                rao_path.display()
            ),
            Source::Replay { series_path } => format!("replay {}", series_path.display()),
        }
        };
        self.config = Some(cfg);
        log.log_with(LogLevel::Ok, "logEvents", &msg);
        if let Some(Record::Replay(r)) = self.record.as_deref() {
            if r.wave_m.is_none() {
                log.log(
                    LogLevel::Warning,
                    "logStatusWarning",
                    "series_file has no 'wave' column: output wave = 0",
                );
            }
        }
        self.write_outputs(values, t)
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.write_outputs(values, t + h)
    }

    fn validate_restored(&mut self, _values: &Values) -> Result<(), ModelError> {
        self.check_restored()
    }
}
