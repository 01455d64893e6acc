//! The observer role: read-only recording of values after each step. Observers never change
//! the simulation; they receive a row of values already read by the algorithm.

pub mod atomic;
pub mod csv;
pub mod stats;

/// Error writing results; names the file.
#[derive(Debug, thiserror::Error)]
pub enum ObserverError {
    #[error("{file}: {message}")]
    Io { file: String, message: String },
}

/// Something that records rows of observed values.
pub trait Observer {
    /// Called once with the column names (`instance.variable`), before the first row.
    fn start(&mut self, columns: &[String]) -> Result<(), ObserverError>;
    /// Called at every recorded communication point: step count `n`, time `t` [s] and one
    /// value per column (Integers and Booleans as f64, exact).
    fn record(&mut self, n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError>;
    /// The last row of a run a slave ended ([`crate::algorithm::Termination`]): recorded
    /// even where the recording decimation would skip it. Default: [`record`](Self::record).
    fn record_final(&mut self, n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError> {
        self.record(n, t, row)
    }
    /// Flush and make the results durable (atomic rename). Called on success and after a
    /// mid-run simulation failure, so the rows so far are kept.
    fn finish(&mut self) -> Result<(), ObserverError>;
}
