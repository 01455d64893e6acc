//! Barge response amplitude operators (RAOs) in head seas: heave and pitch per metre of wave
//! amplitude, from a Capytaine table (`resources/barge_rao.csv`, made by
//! `scripts/capytaine/barge_rao.py`).
//!
//! Conventions (Capytaine, as the CSV): the wave elevation at the barge centre is
//! η(t) = Re(A e^{−iωt}); a response is Re(RAO(ω)·A·e^{−iωt}). Waves travel towards +x. Pitch in
//! the table is right-handed about +y, so a positive table pitch puts the +x end DOWN; the paper's
//! Eq. 3 pitch raises +x, hence θ_paper = −θ_table ([`RaoTable::pitch_paper`]).
//!
//! Between table rows the amplitude and the unwrapped phase are interpolated linearly in ω.
//! Outside the table:
//! * ω below the smallest tabulated ω (T longer than the longest period): the long-wave limit,
//!   heave = 1 (follows the surface) and table pitch = −i·k, k = ω²/g (the barge follows the
//!   wave slope ∂η/∂x = Re(i k A e^{−iωt}) at x = 0; −i because of the sign flip above);
//! * ω above the largest tabulated ω (T shorter than the shortest period): 0 (a 140 m hull does
//!   not respond to waves much shorter than itself).

use rustfft::num_complex::Complex64;
use std::path::Path;

/// g [m/s²], as in the Capytaine run.
pub const G: f64 = 9.81;

/// The CSV header this crate reads and writes.
pub const CSV_COLUMNS: [&str; 6] = [
    "period_s",
    "omega_rad_s",
    "heave_amp_m_per_m",
    "heave_phase_rad",
    "pitch_amp_rad_per_m",
    "pitch_phase_rad",
];

/// Failure to read an RAO table; the message names the file, line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RaoError {
    #[error("{file}: cannot read: {reason}")]
    Io { file: String, reason: String },
    #[error("{file}: line {line}: {message}")]
    Format {
        file: String,
        line: usize,
        message: String,
    },
}

/// An RAO table sorted by ascending ω, phases unwrapped along ω.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RaoTable {
    /// Angular frequency ω [rad/s], strictly ascending.
    pub omega_rad_s: Vec<f64>,
    /// |heave| [m/m].
    pub heave_amp: Vec<f64>,
    /// arg(heave) [rad], unwrapped.
    pub heave_phase: Vec<f64>,
    /// |pitch| [rad/m], table (Capytaine) convention.
    pub pitch_amp: Vec<f64>,
    /// arg(pitch) [rad], unwrapped, table convention.
    pub pitch_phase: Vec<f64>,
}

fn unwrap_phase(p: &mut [f64]) {
    use std::f64::consts::PI;
    for i in 1..p.len() {
        let mut d = p[i] - p[i - 1];
        // One reduction into (−π, π] instead of a ±2π loop: the loop never ends for a phase
        // jump of 1e300 rad (d − 2π == d).
        if !(-PI..=PI).contains(&d) {
            d -= 2.0 * PI * ((d + PI) / (2.0 * PI)).floor();
            if d <= -PI {
                d += 2.0 * PI;
            }
        }
        p[i] = p[i - 1] + d;
    }
}

/// Largest ω accepted [rad/s] (a period of 6 ms; ocean-wave tables end near 10 rad/s). Keeps
/// the long-wave pitch limit ω²/g below the table finite: a table starting at ω = 1e200 gave an
/// infinite pitch RAO (resource_readers fuzz target, crash-90a8a5dd).
pub const MAX_OMEGA_RAD_S: f64 = 1e3;
/// Largest RAO table file read [bytes] (the shipped one has 3 kB).
pub const MAX_FILE_BYTES: u64 = 4 << 20;
/// Largest RAO amplitude accepted (|heave| [m/m], |pitch| [rad/m]).
pub const MAX_AMPLITUDE: f64 = 1e3;
/// Largest |phase| accepted [rad].
pub const MAX_ABS_PHASE_RAD: f64 = 1e3;

impl RaoTable {
    /// Read a table with the columns of [`CSV_COLUMNS`] (any order, extra columns ignored;
    /// `period_s` is not needed when `omega_rad_s` is present). Rows may come in any order.
    pub fn from_csv(path: impl AsRef<Path>) -> Result<Self, RaoError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text =
            modeldesc::resource::read_text(path, MAX_FILE_BYTES).map_err(|e| RaoError::Io {
                file: file.clone(),
                reason: e.to_string(),
            })?;
        Self::from_csv_str(&text, &file)
    }

    /// Parse CSV text; `file` is only used in error messages.
    pub fn from_csv_str(text: &str, file: &str) -> Result<Self, RaoError> {
        let ferr = |line: usize, message: String| RaoError::Format {
            file: file.to_string(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (hline, header) = lines
            .next()
            .ok_or_else(|| ferr(1, "empty file, expected a header".into()))?;
        let names: Vec<&str> = header.split(',').map(|s| s.trim()).collect();
        let col = |name: &str| names.iter().position(|n| *n == name);
        let need = [
            "heave_amp_m_per_m",
            "heave_phase_rad",
            "pitch_amp_rad_per_m",
            "pitch_phase_rad",
        ];
        let mut idx = [0usize; 4];
        for (k, n) in need.iter().enumerate() {
            idx[k] = col(n).ok_or_else(|| {
                ferr(
                    hline + 1,
                    // The header is not echoed: the file may be any file at all.
                    format!(
                        "missing column '{n}' in the header ({} columns)",
                        names.len()
                    ),
                )
            })?;
        }
        let c_omega = col("omega_rad_s");
        let c_period = col("period_s");
        if c_omega.is_none() && c_period.is_none() {
            return Err(ferr(
                hline + 1,
                format!(
                    "missing column 'omega_rad_s' (or 'period_s') in the header ({} columns)",
                    names.len()
                ),
            ));
        }
        let mut rows: Vec<[f64; 5]> = Vec::new();
        for (ln, l) in lines {
            let f: Vec<&str> = l.split(',').map(|s| s.trim()).collect();
            let get = |c: usize, name: &str| -> Result<f64, RaoError> {
                let s = f.get(c).ok_or_else(|| {
                    ferr(
                        ln + 1,
                        format!("column '{name}' missing ({} fields)", f.len()),
                    )
                })?;
                let v: f64 = s
                    .parse()
                    .map_err(|_| ferr(ln + 1, format!("column '{name}': '{s}' is not a number")))?;
                if !v.is_finite() {
                    return Err(ferr(ln + 1, format!("column '{name}': {v} is not finite")));
                }
                Ok(v)
            };
            let omega = match (c_omega, c_period) {
                (Some(c), _) => get(c, "omega_rad_s")?,
                (None, Some(c)) => 2.0 * std::f64::consts::PI / get(c, "period_s")?,
                (None, None) => return Err(ferr(hline + 1, "missing column 'omega_rad_s'".into())),
            };
            if !(omega > 0.0 && omega <= MAX_OMEGA_RAD_S) {
                return Err(ferr(
                    ln + 1,
                    format!("column 'omega_rad_s': 0 < ω <= {MAX_OMEGA_RAD_S:e} rad/s expected, found {omega}"),
                ));
            }
            let ha = get(idx[0], need[0])?;
            let hp = get(idx[1], need[1])?;
            let pa = get(idx[2], need[2])?;
            let pp = get(idx[3], need[3])?;
            if ha < 0.0 || pa < 0.0 {
                return Err(ferr(ln + 1, "amplitudes must be >= 0".into()));
            }
            if ha > MAX_AMPLITUDE || pa > MAX_AMPLITUDE {
                return Err(ferr(
                    ln + 1,
                    format!("amplitudes <= {MAX_AMPLITUDE:e} expected, found {ha} and {pa}"),
                ));
            }
            if hp.abs() > MAX_ABS_PHASE_RAD || pp.abs() > MAX_ABS_PHASE_RAD {
                return Err(ferr(
                    ln + 1,
                    format!("|phase| <= {MAX_ABS_PHASE_RAD:e} rad expected, found {hp} and {pp}"),
                ));
            }
            rows.push([omega, ha, hp, pa, pp]);
        }
        if rows.len() < 2 {
            return Err(ferr(
                hline + 1,
                format!("need at least 2 data rows, found {}", rows.len()),
            ));
        }
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
        for w in rows.windows(2) {
            if w[1][0] <= w[0][0] {
                return Err(ferr(0, format!("duplicate frequency omega = {}", w[0][0])));
            }
        }
        let mut t = RaoTable {
            omega_rad_s: rows.iter().map(|r| r[0]).collect(),
            heave_amp: rows.iter().map(|r| r[1]).collect(),
            heave_phase: rows.iter().map(|r| r[2]).collect(),
            pitch_amp: rows.iter().map(|r| r[3]).collect(),
            pitch_phase: rows.iter().map(|r| r[4]).collect(),
        };
        unwrap_phase(&mut t.heave_phase);
        unwrap_phase(&mut t.pitch_phase);
        Ok(t)
    }

    /// The table shipped with the crate (`resources/barge_rao.csv`, compiled in). For use
    /// outside the FMU (the FMU loads its table from the resources directory).
    pub fn embedded_default() -> Self {
        // The embedded file is checked by the unit test `embedded_table_parses`.
        match Self::from_csv_str(EMBEDDED_CSV, "resources/barge_rao.csv (embedded)") {
            Ok(t) => t,
            Err(e) => panic!("embedded RAO table is broken: {e}"),
        }
    }

    /// Smallest and largest tabulated ω [rad/s].
    pub fn omega_range(&self) -> (f64, f64) {
        (
            self.omega_rad_s.first().copied().unwrap_or(0.0),
            self.omega_rad_s.last().copied().unwrap_or(0.0),
        )
    }

    fn interp(&self, omega: f64, amp: &[f64], phase: &[f64]) -> Option<Complex64> {
        let w = &self.omega_rad_s;
        let (lo, hi) = self.omega_range();
        if omega < lo || omega > hi || w.len() < 2 {
            return None;
        }
        // First index with w[i] >= omega.
        let i = w.partition_point(|&x| x < omega).clamp(1, w.len() - 1);
        let s = (omega - w[i - 1]) / (w[i] - w[i - 1]);
        let a = amp[i - 1] + s * (amp[i] - amp[i - 1]);
        let p = phase[i - 1] + s * (phase[i] - phase[i - 1]);
        Some(Complex64::from_polar(a, p))
    }

    /// Heave RAO [m/m] at ω (Capytaine convention, see the module header).
    pub fn heave(&self, omega: f64) -> Complex64 {
        match self.interp(omega, &self.heave_amp, &self.heave_phase) {
            Some(c) => c,
            None if omega < self.omega_range().0 && omega > 0.0 => Complex64::new(1.0, 0.0),
            None => Complex64::new(0.0, 0.0),
        }
    }

    /// Pitch RAO [rad/m] at ω in the TABLE (Capytaine) convention: positive = +x end down.
    pub fn pitch(&self, omega: f64) -> Complex64 {
        match self.interp(omega, &self.pitch_amp, &self.pitch_phase) {
            Some(c) => c,
            None if omega < self.omega_range().0 && omega > 0.0 => {
                Complex64::new(0.0, -omega * omega / G)
            }
            None => Complex64::new(0.0, 0.0),
        }
    }

    /// Pitch RAO [rad/m] in the PAPER's convention (Eq. 3, positive raises +x): −[`Self::pitch`].
    pub fn pitch_paper(&self, omega: f64) -> Complex64 {
        -self.pitch(omega)
    }

    /// (|heave|, arg heave) at ω.
    pub fn heave_amp_phase(&self, omega: f64) -> (f64, f64) {
        let c = self.heave(omega);
        (c.norm(), c.arg())
    }

    /// (|pitch|, arg pitch) at ω, table convention.
    pub fn pitch_amp_phase(&self, omega: f64) -> (f64, f64) {
        let c = self.pitch(omega);
        (c.norm(), c.arg())
    }
}

/// The compiled-in default table.
pub const EMBEDDED_CSV: &str = include_str!("../../fmus/barge_motion/resources/barge_rao.csv");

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_table_parses() {
        let t = RaoTable::from_csv_str(EMBEDDED_CSV, "embedded").unwrap();
        assert!(t.omega_rad_s.len() >= 20);
        let (lo, hi) = t.omega_range();
        assert!(lo < 0.25 && hi > 1.5, "{lo} {hi}");
    }

    #[test]
    fn long_wave_limits() {
        let t = RaoTable::embedded_default();
        let (lo, _) = t.omega_range();
        // Inside the table, near its long-period end, the RAO already approaches the limits.
        let w = lo * 1.0001;
        let h = t.heave(w);
        assert!((h.norm() - 1.0).abs() < 0.03, "heave {h}");
        let k = w * w / G;
        let p = t.pitch_paper(w);
        assert!(
            (p.norm() / k - 1.0).abs() < 0.05,
            "pitch {} vs k {k}",
            p.norm()
        );
        // paper pitch = +i k: in phase with the slope, a quarter period ahead of η
        assert!(
            (p.arg() - std::f64::consts::FRAC_PI_2).abs() < 0.05,
            "pitch phase {}",
            p.arg()
        );
        // Beyond the table: exact limits.
        let w = lo * 0.5;
        assert_eq!(t.heave(w), Complex64::new(1.0, 0.0));
        assert_eq!(t.pitch_paper(w), Complex64::new(0.0, w * w / G));
        // Short waves: zero
        let (_, hi) = t.omega_range();
        assert_eq!(t.heave(hi * 1.5), Complex64::new(0.0, 0.0));
        assert_eq!(t.pitch(hi * 1.5), Complex64::new(0.0, 0.0));
    }

    #[test]
    fn pitch_peak_near_twelve_seconds() {
        // Paper Sect. 2.3 / Fig. 5: "the pitch motion exhibits a peak value at around 12 s".
        let t = RaoTable::embedded_default();
        let (mut best, mut tb) = (0.0, 0.0);
        for i in 0..2000 {
            let period = 4.0 + i as f64 * 0.013;
            let a = t.pitch(2.0 * std::f64::consts::PI / period).norm();
            if a > best {
                best = a;
                tb = period;
            }
        }
        assert!((10.5..13.0).contains(&tb), "pitch peak at {tb} s");
        assert!((0.017..0.020).contains(&best), "pitch peak {best} rad/m");
    }

    #[test]
    fn interpolation_hits_table_rows_and_unwraps() {
        let t = RaoTable::embedded_default();
        for i in 0..t.omega_rad_s.len() {
            let w = t.omega_rad_s[i];
            let (a, p) = (t.heave(w).norm(), t.heave(w).arg());
            assert!((a - t.heave_amp[i]).abs() < 1e-12);
            let d = (p - t.heave_phase[i]).rem_euclid(2.0 * std::f64::consts::PI);
            assert!(!(1e-9..=2.0 * std::f64::consts::PI - 1e-9).contains(&d));
        }
        for w in t.heave_phase.windows(2) {
            assert!((w[1] - w[0]).abs() <= std::f64::consts::PI);
        }
    }

    #[test]
    fn bad_tables_name_file_line_and_column() {
        let e =
            RaoTable::from_csv_str("omega_rad_s,heave_amp_m_per_m\n0.1,1\n", "my.csv").unwrap_err();
        assert!(
            e.to_string().contains("my.csv") && e.to_string().contains("heave_phase_rad"),
            "{e}"
        );
        let h = CSV_COLUMNS.join(",");
        let e = RaoTable::from_csv_str(
            &format!("{h}\n10,0.6,1,0,0.01,0\n12,0.5,x,0,0.01,0\n"),
            "my.csv",
        )
        .unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("line 3") && m.contains("heave_amp_m_per_m"),
            "{m}"
        );
        let e = RaoTable::from_csv_str(
            &format!("{h}\n10,0.6,1,NaN,0.01,0\n12,0.5,1,0,0.01,0\n"),
            "my.csv",
        )
        .unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        assert!(RaoTable::from_csv("/nonexistent/rao.csv")
            .unwrap_err()
            .to_string()
            .contains("/nonexistent/rao.csv"));
    }

    /// Found reviewing the resource_readers fuzz finding: a phase jump of 1e300 rad hung `unwrap_phase`
    /// (d − 2π == d); a period of 1e-320 s gave ω = ∞; amplitudes / phases of 1e308 gave
    /// non-finite RAOs between the rows.
    #[test]
    fn fuzz_huge_phase_period_and_amplitude_are_refused() {
        let h = CSV_COLUMNS.join(",");
        let e = RaoTable::from_csv_str(
            &format!("{h}\n10,0.6,1,1e300,0.01,0\n12,0.5,1,0,0.01,0\n"),
            "my.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("phase"), "{e}");
        let e = RaoTable::from_csv_str(
            "period_s,heave_amp_m_per_m,heave_phase_rad,pitch_amp_rad_per_m,pitch_phase_rad\n1e-320,1,0,0,0\n10,1,0,0,0\n",
            "my.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("rad/s expected"), "{e}");
        // ω far above any wave table (the long-wave pitch limit ω²/g overflowed below it).
        let e = RaoTable::from_csv_str(
            &format!("{h}\n1,1e200,1,0,0.01,0\n1,2e200,1,0,0.01,0\n"),
            "my.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("omega_rad_s"), "{e}");
        let e = RaoTable::from_csv_str(
            &format!("{h}\n10,0.6,1e308,0,0.01,0\n12,0.5,1,0,0.01,0\n"),
            "my.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("amplitudes"), "{e}");
        // Large but accepted phase jumps unwrap in one step, and the RAO stays finite.
        let t = RaoTable::from_csv_str(
            &format!("{h}\n10,0.6,1,999,0.01,-999\n12,0.5,1,-999,0.01,999\n"),
            "my.csv",
        )
        .unwrap();
        let d = t.heave_phase[1] - t.heave_phase[0];
        assert!(d.abs() <= std::f64::consts::PI + 1e-9, "{d}");
        let (lo, hi) = t.omega_range();
        let c = t.heave(0.5 * (lo + hi));
        assert!(c.re.is_finite() && c.im.is_finite());
    }
}
