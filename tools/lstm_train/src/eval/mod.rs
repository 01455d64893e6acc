//! `eval`: accuracy of every barge-motion predictor on the test sea (Fig. 4 #5, Hs 3 m, Tp 12 s,
//! 2000 s at 0.1 s), written as CSV and SVG (paper Sect. 3.2, Figs. 9 and 11).
//!
//! Metric: normalised RMSE, nRMSE(k) = RMSE(ŷ(t + k·dt) − y(t + k·dt)) / std(y), y the *clean*
//! test signal (heave [m], pitch [rad]), at the horizons [`HORIZONS_S`] = 0.5, 1, 2, 3, 4, 5 s.
//! Every predictor is scored on the same prediction instants t = 300, 300 + stride, … (30 s of
//! history: the longest window used) up to N − 51, so the figures are comparable.
//!
//! Predictors ([`TrajectoryPredictor`]): persistence (ŷ = last sample), AR(p) per channel
//! (`predictor_ar`, iterated), the joint finite-window Wiener predictor (`predictor_wiener`,
//! computed for the *true* test spectrum, hence the linear ceiling), the windowed LSTM
//! (`predictor_lstm`, its FMU forward pass) and the streaming LSTM (`predictor_lstm_stream`,
//! its FMU step, fed every sample). All use exactly the FMUs' prediction code.
//!
//! Inputs: clean, or noisy + filtered ([`Inputs::NoisyFiltered`]: the `sensor_filter` defaults,
//! white noise 0.2 × the test-sea std and the Eq. 21 low-pass, noise seed 2000 — a stream used by
//! no training record), always scored against the clean signal. The predictors were trained /
//! fitted on clean data unless a noisy-trained LSTM file is present
//! (`fmus/predictor_lstm/resources/lstm_noisy_eq21.safetensors`, then listed as `lstm_noisy_eq21`).
//!
//! Outputs of [`run`] in the output folder:
//! * `nrmse_clean.csv`, `nrmse_noisy.csv` (+ `.svg`): predictor × horizon;
//! * `nrmse_vs_input_length.csv` (+ `.svg`): Fig. 9, input length 10, 15, 20, 25, 30 s for the
//!   windowed LSTM (short retrainings, see [`EvalOptions::fig9_epochs`]), AR (order = length/dt,
//!   refitted) and Wiener (window = length);
//! * `rolling_<input>.csv` (+ `rolling_<predictor>_<input>.svg`): Fig. 11, the rolling
//!   predictions at 0.5, 2 and 5 s against the truth over [`ROLLING_SPAN_S`].
//!
//! Files: [`predictors`] (the predictors as the evaluation runs them), [`score`] (nRMSE and
//! rolling predictions), [`sweep`] (Fig. 9), [`tables`] (CSV and text), [`svg`] (figures),
//! [`run`](mod@run) (the whole evaluation and its files).
//!
//! The `pub fn`s return plain data ([`HorizonTable`], [`LengthSweep`], [`Rolling`]) so other
//! crates (examples/paper) can reuse them without the files.

pub mod predictors;
pub mod run;
pub mod score;
pub mod svg;
pub mod sweep;
pub mod tables;

pub use predictors::{
    lstm_weights, shipped_predictors, stream_weights, ArTraj, PersistenceTraj, StreamTraj,
    WienerTraj, WindowedLstmTraj,
};
pub use run::{run, EvalOptions, EvalReport};
pub use score::{evaluate, HorizonTable, PredictorErrors, Rolling};
pub use sweep::{length_sweep, LengthRow, LengthSweep};
pub use tables::{horizon_csv, length_csv, rolling_csv, table_text};

use crate::data::{self, DT_S};
use seakeeping::sea::SeaState;

/// Evaluation horizons [s].
pub const HORIZONS_S: [f64; 6] = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
/// Horizons of the rolling predictions (Fig. 11) [s].
pub const ROLLING_HORIZONS_S: [f64; 3] = [0.5, 2.0, 5.0];
/// Time span of the rolling-prediction output [s] (of the test record).
pub const ROLLING_SPAN_S: (f64, f64) = (200.0, 400.0);
/// Input lengths of the Fig. 9 sweep [s].
pub const INPUT_LENGTHS_S: [f64; 5] = [10.0, 15.0, 20.0, 25.0, 30.0];
/// First prediction instant [samples] (30 s of history).
pub const FIRST_INSTANT: usize = 300;
/// Longest horizon [samples].
pub const MAX_STEPS: usize = 50;

/// Horizon in grid steps.
pub fn steps_of(h_s: f64) -> usize {
    (h_s / DT_S).round() as usize
}

/// A predictor as the evaluation sees it.
pub trait TrajectoryPredictor {
    /// Short name used in files (`persistence`, `ar`, `wiener`, `lstm`, `lstm_stream`).
    fn name(&self) -> String;
    /// Called once per sample t, in order, with the input history `x[..=t]` (newest last).
    /// When `want`, returns the predictions `[heave_m, pitch_rad]` at t + k·dt for each k in
    /// `ks` (1..=50). Streaming predictors update their state on every call.
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>>;
}

/// Input variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inputs {
    Clean,
    NoisyFiltered,
}

impl Inputs {
    /// File-name tag.
    pub fn tag(self) -> &'static str {
        match self {
            Inputs::Clean => "clean",
            Inputs::NoisyFiltered => "noisy",
        }
    }
}

/// Noise seed of the noisy test inputs (the training records use 1000 + index).
pub const TEST_NOISE_SEED: u64 = 2000;

/// The test record as (inputs, clean truth), `[heave_m, pitch_rad]` per 0.1 s sample.
pub fn test_series(inputs: Inputs) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let r = data::test();
    let clean: Vec<[f64; 2]> = r
        .series
        .heave_m
        .iter()
        .zip(&r.series.pitch_rad)
        .map(|(h, p)| [*h, *p])
        .collect();
    let input = match inputs {
        Inputs::Clean => clean.clone(),
        Inputs::NoisyFiltered => crate::lstm::noisy_filtered(&clean, TEST_NOISE_SEED),
    };
    (input, clean)
}

/// The test sea state (Fig. 4 #5).
pub fn test_sea() -> SeaState {
    SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: seakeeping::sea::FIG4_GAMMA,
    }
}
