//! CSV recorder, fmpy-style: header `"time","<instance>.<variable>",...`, one row per recorded
//! communication point, numbers in Rust's shortest round-trip form (`{:?}`: `0.005`, `4.78e-6`, bit-exact re-reading).
//! Recording decimation: every `every`-th base step (1 = all). Written atomically.

use super::atomic::AtomicFile;
use super::{Observer, ObserverError};
use std::io::Write;
use std::path::Path;

/// Records chosen columns to a CSV file.
pub struct CsvRecorder {
    file: AtomicFile,
    every: u64,
    rows: u64,
    line: String,
}

impl CsvRecorder {
    /// Record to `dest` every `every` base steps (0 is taken as 1).
    pub fn create(dest: &Path, every: u64) -> Result<CsvRecorder, ObserverError> {
        Ok(CsvRecorder {
            file: AtomicFile::create(dest)?,
            every: every.max(1),
            rows: 0,
            line: String::with_capacity(4096),
        })
    }
    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }
    fn io(&self, e: std::io::Error) -> ObserverError {
        ObserverError::Io {
            file: self.file.dest().display().to_string(),
            message: e.to_string(),
        }
    }
}

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

impl Observer for CsvRecorder {
    fn start(&mut self, columns: &[String]) -> Result<(), ObserverError> {
        let mut h = quote("time");
        for c in columns {
            h.push(',');
            h.push_str(&quote(c));
        }
        h.push('\n');
        let r = self.file.writer()?.write_all(h.as_bytes());
        r.map_err(|e| self.io(e))
    }
    fn record(&mut self, n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError> {
        if n % self.every != 0 {
            return Ok(());
        }
        self.record_final(n, t, row)
    }
    fn record_final(&mut self, _n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError> {
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(self.line, "{t:?}");
        for v in row {
            let _ = write!(self.line, ",{v:?}");
        }
        self.line.push('\n');
        let line = std::mem::take(&mut self.line);
        let r = self.file.writer()?.write_all(line.as_bytes());
        self.line = line;
        r.map_err(|e| self.io(e))?;
        self.rows += 1;
        Ok(())
    }
    fn finish(&mut self) -> Result<(), ObserverError> {
        self.file.commit()
    }
}
