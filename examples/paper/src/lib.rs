//! Reproduction of Zhang et al. (2023), Sect. 3.2 and 4 (Figs. 9–15), through the Rust master
//! (`orchestrator`) on the salvage `.ssp` systems of `examples/salvage/`.
//!
//! - [`cases`]: the experiments as cases (system variant, mode, overrides, durations).
//! - [`runner`]: pack/load the systems, write the master sweep file, run the cases in parallel.
//! - [`cluster`]: the cases as a sweep file for a cluster job array, and the results back from
//!   its gathered output.
//! - [`case_result`]: the outcome of a case, built from the metrics observer (local run and
//!   cluster replay alike); [`sweep_file`]: the cases as a master sweep file; [`progress`]: the
//!   progress bar of a local run.
//! - [`observer`]: the per-step metrics observer.
//! - [`metrics`]: STD, peaks, efficiencies, events (tested against closed forms);
//!   [`spectrum`]: Welch spectra and band RMS.
//! - [`loop_section`]: the closed-loop predictor study of `report.md`; [`loop_ceiling`]: what
//!   the ceiling's prediction error alone would cost there.
//! - [`report`]: CSV, `summary.json`, `report.md`, one module per figure; [`plot`]: SVG figures.
//! - [`paper_values`]: the paper's published numbers (constants, labelled as the paper's), and
//!   beside them `comparisons.toml`: the reason for each difference from them.

pub mod case_result;
pub mod cases;
pub mod cluster;
pub mod loop_ceiling;
pub mod loop_section;
pub mod metrics;
pub mod observer;
pub mod paper_values;
pub mod plot;
pub mod progress;
pub mod report;
pub mod runner;
pub mod spectrum;
pub mod sweep_file;
