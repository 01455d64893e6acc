//! `train`: the paper's windowed LSTM predictor (Sect. 3.1, Fig. 8, Table 2) trained with candle
//! on the CPU; writes the weights the `predictor_lstm` FMU reads (`fmus/predictor_lstm/src/net.rs`
//! documents the file).
//!
//! * Data ([`crate::data`]): the eight Fig. 4 training records (2000 s at 0.1 s). A sample is
//!   `x_k = [heave_k / s_h, pitch_k / s_p]`, `s_h`, `s_p` the std of the eight records pooled
//!   (stored in the file as `norm.scale`). A training pair is the window `x_{t-n+1..=t}` (n = 250,
//!   25 s) and the target `[heave_{t+1..=t+m}, pitch_{t+1..=t+m}]` (m = 50, 5 s), normalised the
//!   same way.
//! * Epoch: every `stride`-th window end t of every record, from a phase in `0..stride` drawn per
//!   record and epoch (so successive epochs see different windows), shuffled into mini-batches.
//!   With `--stride 1` an epoch is the paper's full pass (~158 000 windows).
//! * Network: LSTM(H) over the window, its last hidden state → FC 512 → ReLU → FC 512 → ReLU →
//!   FC 2m. The paper gives no activation between its FC layers: ReLU is our choice.
//! * Loss: MSE over the 2m normalised outputs. Optimiser: Adam (candle's AdamW, weight decay
//!   0), `lr_e = lr · decay^floor(e / decay_every)` (paper: lr 1e-4, decay 0.4 every 4 epochs,
//!   20 epochs).
//! * Initialisation: PyTorch's defaults (LSTM U(−1/√H, 1/√H); linear U(−1/√fan_in,
//!   1/√fan_in)) drawn from `ChaCha8Rng(seed)`: candle cannot seed its CPU generator. Same
//!   seed, options and thread count ⇒ the same weights.
//!
//! The LSTM cell is written out in candle ops (not `candle_nn::LSTM`) so that the input
//! projection of all n steps is one matmul; the pin test (`tests/lstm_pin.rs`) checks it against
//! `candle_nn::LSTM` and the FMU's forward pass.
//!
//! Files: [`config`] (options), [`series`] (records and windows), [`candle_net`] (the network in
//! candle), [`cell`] (its fused cell ops), [`train`] (the loop), [`evaluate`] (test-sea nRMSE);
//! the command itself is `crate::cli::train`.

pub mod candle_net;
pub mod cell;
pub mod config;
pub mod evaluate;
pub mod series;
pub mod train;

pub use candle_net::CandleNet;
pub use config::TrainConfig;
pub use evaluate::{as_stored, evaluate, print_eval, report_eval, EVAL_HORIZONS_S};
pub use series::{noisy_filtered, pooled_scale, series, window_ends, Series};
pub use train::{train, EpochLog};
