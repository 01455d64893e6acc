//! Replay of a recorded or externally generated motion time series (CSV).
//!
//! File format: a header line naming the columns, then one row per sample, comma separated.
//! Required columns `time` [s], `heave` [m], `pitch` [rad, paper convention: positive raises
//! +x]; optional `wave` [m]; other columns are ignored; `#` lines and blank lines are skipped.
//! `time` must be strictly increasing and every value finite, with the plausibility bounds
//! [`MAX_ABS_TIME_S`], [`MAX_ABS_VALUE`] and [`MIN_TIME_STEP_S`] (so that the interpolant and its
//! rates stay finite: a file with heave 1e308 or two samples 1e-300 s apart is refused with the
//! line and column, instead of producing infinite rates). Between samples the series is
//! interpolated by C1 cubic Hermite with Catmull-Rom (three-point, non-uniform) node slopes
//! ([`crate::interp::catmull_rom_slopes`]); the rates are the derivative of that interpolant.
//! A time outside [first, last] is an error naming the file and the time (no extrapolation,
//! no wrap: a recording is not periodic).

use crate::interp::{catmull_rom_slopes, hermite};
use seakeeping::synth::BargeSeries;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Largest |time| accepted [s] (about 32 years).
pub const MAX_ABS_TIME_S: f64 = 1e9;
/// Largest |heave| [m], |pitch| [rad] or |wave| [m] accepted.
pub const MAX_ABS_VALUE: f64 = 1e6;
/// Largest series file read [bytes] (about 6 million rows).
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Smallest time step between two samples accepted [s].
pub const MIN_TIME_STEP_S: f64 = 1e-9;

/// A bad series file or a time outside it; messages name the file, line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplayError {
    #[error("{file}: cannot read: {reason}")]
    Io { file: String, reason: String },
    #[error("{file}: line {line}, column '{column}': {message}")]
    Format {
        file: String,
        line: usize,
        column: String,
        message: String,
    },
    #[error("{file}: time {t} s is outside the recorded interval [{first}, {last}] s")]
    OutOfRange {
        file: String,
        t: f64,
        first: f64,
        last: f64,
    },
}

/// A replayed series with node slopes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplaySeries {
    /// The file it came from (for messages).
    pub file: String,
    pub time_s: Vec<f64>,
    pub heave_m: Vec<f64>,
    pub pitch_rad: Vec<f64>,
    /// Wave elevation if the file has a `wave` column.
    pub wave_m: Option<Vec<f64>>,
    d_heave: Vec<f64>,
    d_pitch: Vec<f64>,
    d_wave: Vec<f64>,
}

/// One interpolated sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub heave_m: f64,
    pub heave_rate: f64,
    pub pitch_rad: f64,
    pub pitch_rate: f64,
    /// 0 when the file has no `wave` column.
    pub wave_m: f64,
}

impl ReplaySeries {
    /// Read a series file.
    pub fn from_csv(path: impl AsRef<Path>) -> Result<Self, ReplayError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text =
            modeldesc::resource::read_text(path, MAX_FILE_BYTES).map_err(|e| ReplayError::Io {
                file: file.clone(),
                reason: e.to_string(),
            })?;
        Self::from_csv_str(&text, &file)
    }

    /// Parse CSV text; `file` names it in messages.
    pub fn from_csv_str(text: &str, file: &str) -> Result<Self, ReplayError> {
        let ferr = |line: usize, column: &str, message: String| ReplayError::Format {
            file: file.to_string(),
            line,
            column: column.to_string(),
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (hl, header) = lines.next().ok_or_else(|| {
            ferr(
                1,
                "time",
                "empty file, expected a header 'time,heave,pitch'".into(),
            )
        })?;
        let names: Vec<&str> = header.split(',').map(|s| s.trim()).collect();
        let find = |n: &str| names.iter().position(|x| *x == n);
        let mut cols = [0usize; 3];
        for (col, n) in cols.iter_mut().zip(["time", "heave", "pitch"].iter()) {
            *col = find(n).ok_or_else(|| {
                ferr(
                    hl + 1,
                    n,
                    // The header is not echoed: the file may be any file at all.
                    format!(
                        "missing column (the header has {} columns, expected time,heave,pitch)",
                        names.len()
                    ),
                )
            })?;
        }
        let c_wave = find("wave");
        let (mut t, mut h, mut p, mut w) = (vec![], vec![], vec![], vec![]);
        for (ln, l) in lines {
            let f: Vec<&str> = l.split(',').map(|s| s.trim()).collect();
            let get = |c: usize, name: &str| -> Result<f64, ReplayError> {
                let s = f.get(c).ok_or_else(|| {
                    ferr(
                        ln + 1,
                        name,
                        format!("missing value ({} fields in the row)", f.len()),
                    )
                })?;
                let v: f64 = s
                    .parse()
                    .map_err(|_| ferr(ln + 1, name, format!("'{s}' is not a number")))?;
                if !v.is_finite() {
                    return Err(ferr(ln + 1, name, format!("{s} is not a finite number")));
                }
                let bound = if name == "time" {
                    MAX_ABS_TIME_S
                } else {
                    MAX_ABS_VALUE
                };
                if v.abs() > bound {
                    return Err(ferr(
                        ln + 1,
                        name,
                        format!("|value| <= {bound:e} expected, found {s}"),
                    ));
                }
                Ok(v)
            };
            let ti = get(cols[0], "time")?;
            if let Some(&prev) = t.last() {
                if ti <= prev {
                    return Err(ferr(ln + 1, "time", format!("{ti} s is not after the previous time {prev} s (time must increase strictly)")));
                }
                if ti - prev < MIN_TIME_STEP_S {
                    return Err(ferr(
                        ln + 1,
                        "time",
                        format!("{ti} s is less than {MIN_TIME_STEP_S:e} s after the previous time {prev} s"),
                    ));
                }
            }
            t.push(ti);
            h.push(get(cols[1], "heave")?);
            p.push(get(cols[2], "pitch")?);
            if let Some(c) = c_wave {
                w.push(get(c, "wave")?);
            }
        }
        if t.len() < 2 {
            return Err(ferr(
                hl + 1,
                "time",
                format!("need at least 2 samples, found {}", t.len()),
            ));
        }
        let d_heave = catmull_rom_slopes(&t, &h);
        let d_pitch = catmull_rom_slopes(&t, &p);
        let (wave_m, d_wave) = if c_wave.is_some() {
            let d = catmull_rom_slopes(&t, &w);
            (Some(w), d)
        } else {
            (None, vec![])
        };
        Ok(ReplaySeries {
            file: file.to_string(),
            time_s: t,
            heave_m: h,
            pitch_rad: p,
            wave_m,
            d_heave,
            d_pitch,
            d_wave,
        })
    }

    /// First and last time [s].
    pub fn span(&self) -> (f64, f64) {
        (
            self.time_s.first().copied().unwrap_or(0.0),
            self.time_s.last().copied().unwrap_or(0.0),
        )
    }

    /// The interpolated sample at time `t` [s]; an error outside the recorded interval.
    pub fn eval(&self, t: f64) -> Result<Sample, ReplayError> {
        let (first, last) = self.span();
        let n = self.time_s.len();
        if !(t >= first && t <= last) || n < 2 {
            return Err(ReplayError::OutOfRange {
                file: self.file.clone(),
                t,
                first,
                last,
            });
        }
        let i = self.time_s.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
        let oor = || ReplayError::OutOfRange {
            file: self.file.clone(),
            t,
            first,
            last,
        };
        let (t0, t1) = (
            *self.time_s.get(i).ok_or_else(oor)?,
            *self.time_s.get(i + 1).ok_or_else(oor)?,
        );
        let hs = t1 - t0;
        let s = (t - t0) / hs;
        let f = |y: &[f64], d: &[f64]| -> (f64, f64) {
            match (y.get(i), y.get(i + 1), d.get(i), d.get(i + 1)) {
                (Some(&a), Some(&b), Some(&da), Some(&db)) => hermite(a, b, da, db, hs, s),
                _ => (0.0, 0.0),
            }
        };
        let (heave_m, heave_rate) = f(&self.heave_m, &self.d_heave);
        let (pitch_rad, pitch_rate) = f(&self.pitch_rad, &self.d_pitch);
        let wave_m = self
            .wave_m
            .as_ref()
            .map(|w| f(w, &self.d_wave).0)
            .unwrap_or(0.0);
        Ok(Sample {
            heave_m,
            heave_rate,
            pitch_rad,
            pitch_rate,
            wave_m,
        })
    }
}

/// Write a synthesised record as a replay CSV (`time,heave,pitch,wave`, shortest round-trip
/// decimal representation, so reading it back gives the same f64 values).
pub fn write_csv(series: &BargeSeries, path: impl AsRef<Path>) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "time,heave,pitch,wave")?;
    let motion = series.heave_m.iter().zip(&series.pitch_rad);
    for (i, (heave, pitch)) in motion.enumerate() {
        let w = series.wave_m.get(i).copied().unwrap_or(0.0);
        writeln!(out, "{},{heave},{pitch},{w}", series.time(i))?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_files_name_file_line_and_column() {
        let e = ReplaySeries::from_csv_str("time,heave\n0,0\n1,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("rec.csv") && e.contains("line 1") && e.contains("'pitch'"),
            "{e}"
        );
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1,NaN,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("rec.csv") && e.contains("line 3") && e.contains("'heave'"),
            "{e}"
        );
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1,0,0\n1,0,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 4") && e.contains("'time'") && e.contains("increase"),
            "{e}"
        );
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("'pitch'"), "{e}");
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1,abc,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("'abc' is not a number"), "{e}");
        let e = ReplaySeries::from_csv("/no/such/rec.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/no/such/rec.csv"), "{e}");
    }

    /// Fuzz regression (resource_readers, crash-8825d83e): heave/pitch 1e308 were accepted and
    /// the Catmull-Rom rate overflowed to infinity; tiny time steps did the same.
    #[test]
    fn fuzz_huge_values_and_tiny_steps_are_refused() {
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n0.5,1,1e308\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3") && e.contains("'pitch'") && e.contains("1e308"),
            "{e}"
        );
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1e-300,1,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("'time'"), "{e}");
        let e = ReplaySeries::from_csv_str("time,heave,pitch\n0,0,0\n1e300,1,0\n", "rec.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("'time'"), "{e}");
        // At the bounds everything stays finite.
        let r = ReplaySeries::from_csv_str(
            "time,heave,pitch\n0,-1e6,1e6\n1e-9,1e6,-1e6\n1e9,-1e6,1e6\n",
            "rec.csv",
        )
        .unwrap();
        for t in [0.0, 5e-10, 1e-9, 1.0, 5e8, 1e9] {
            let s = r.eval(t).unwrap();
            assert!(
                s.heave_m.is_finite() && s.heave_rate.is_finite() && s.pitch_rate.is_finite(),
                "{t}: {s:?}"
            );
        }
    }

    #[test]
    fn out_of_range_names_file_and_time() {
        let r = ReplaySeries::from_csv_str("time,pitch,heave\n0,0,1\n1,0,2\n2,0,3\n", "rec.csv")
            .unwrap();
        assert_eq!(r.eval(1.0).unwrap().heave_m, 2.0);
        // linear data: exact, slope 1
        let s = r.eval(1.5).unwrap();
        assert!((s.heave_m - 2.5).abs() < 1e-12 && (s.heave_rate - 1.0).abs() < 1e-12);
        let e = r.eval(2.5).unwrap_err().to_string();
        assert!(e.contains("rec.csv") && e.contains("2.5"), "{e}");
        assert!(r.eval(-0.1).is_err() && r.eval(f64::NAN).is_err());
    }
}
