//! Offline side of the barge-motion predictors: data from `barge_motion`, AR least-squares fit,
//! LSTM training with candle (paper Sect. 3), chain-aware LSTM weight sets, the noise-aware
//! ceiling, evaluation and benchmarks. See `fmus/PREDICTORS.md`.

pub mod bank;
pub mod bench;
pub mod ceiling;
pub mod chains;
pub mod cli;
pub mod data;
pub mod eval;
pub mod fit_ar;
pub mod lstm;
pub mod seas;
pub mod stream;
