//! Offline side of the barge-motion predictors: data from `barge_motion`, AR least-squares fit,
//! LSTM training with candle (paper Sect. 3), evaluation and benchmarks. See `fmus/PREDICTORS.md`.

pub mod bench;
pub mod data;
pub mod eval;
pub mod fit_ar;
pub mod lstm;
pub mod stream;
