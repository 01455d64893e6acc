//! The salvage system variants a case runs on (`examples/salvage/*.ssd`), the compensation
//! mode of the cylinders and the sea state.

use serde::Serialize;

/// A salvage system file of `examples/salvage/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Variant {
    /// `oracle.ssd`: `barge.*_oracle` (true motion shifted by `barge.lead`) → cylinders.
    Oracle,
    /// `noise_free.ssd`: `barge` → LSTM predictor → cylinders.
    NoiseFree,
    /// `no_prediction_noisy.ssd`: noisy, filtered measurement → cylinders.
    NoPredictionNoisy,
    /// `SystemStructure.ssd`: noisy, filtered → LSTM predictor → cylinders.
    Noisy,
    /// `predictor_ar.ssd`: as `Noisy` with the AR predictor.
    NoisyAr,
    /// `predictor_wiener.ssd`: as `Noisy` with the Wiener predictor.
    NoisyWiener,
    /// `predictor_lstm_stream.ssd`: as `Noisy` with the streaming LSTM predictor.
    NoisyLstmStream,
    /// `predictor_kalman.ssd`: as `Noisy` with the Kalman predictor.
    NoisyKalman,
    /// `noise_free_kalman.ssd`: as `NoiseFree` with the Kalman predictor.
    NoiseFreeKalman,
    /// `prediction_lstm.ssd`: barge → LSTM predictor only (clean input, 0.1 s base step).
    PredLstm,
    /// `prediction_ar.ssd`: barge → AR predictor only.
    PredAr,
    /// `prediction_wiener.ssd`: barge → Wiener predictor only.
    PredWiener,
}

impl Variant {
    /// All variants, in a fixed order.
    pub const ALL: [Variant; 12] = [
        Variant::Oracle,
        Variant::NoiseFree,
        Variant::NoPredictionNoisy,
        Variant::Noisy,
        Variant::NoisyAr,
        Variant::NoisyWiener,
        Variant::NoisyLstmStream,
        Variant::NoisyKalman,
        Variant::NoiseFreeKalman,
        Variant::PredLstm,
        Variant::PredAr,
        Variant::PredWiener,
    ];
    /// The `.ssd` file in `examples/salvage/`.
    pub fn ssd(self) -> &'static str {
        match self {
            Variant::Oracle => "oracle.ssd",
            Variant::NoiseFree => "noise_free.ssd",
            Variant::NoPredictionNoisy => "no_prediction_noisy.ssd",
            Variant::Noisy => "SystemStructure.ssd",
            Variant::NoisyAr => "predictor_ar.ssd",
            Variant::NoisyWiener => "predictor_wiener.ssd",
            Variant::NoisyLstmStream => "predictor_lstm_stream.ssd",
            Variant::NoisyKalman => "predictor_kalman.ssd",
            Variant::NoiseFreeKalman => "noise_free_kalman.ssd",
            Variant::PredLstm => "prediction_lstm.ssd",
            Variant::PredAr => "prediction_ar.ssd",
            Variant::PredWiener => "prediction_wiener.ssd",
        }
    }
    /// Short name (file stem of the packed `.ssp`).
    pub fn key(self) -> &'static str {
        match self {
            Variant::Oracle => "oracle",
            Variant::NoiseFree => "noise_free",
            Variant::NoPredictionNoisy => "no_prediction_noisy",
            Variant::Noisy => "lstm_noisy",
            Variant::NoisyAr => "ar_noisy",
            Variant::NoisyWiener => "wiener_noisy",
            Variant::NoisyLstmStream => "lstm_stream_noisy",
            Variant::NoisyKalman => "kalman_noisy",
            Variant::NoiseFreeKalman => "kalman_noise_free",
            Variant::PredLstm => "pred_lstm",
            Variant::PredAr => "pred_ar",
            Variant::PredWiener => "pred_wiener",
        }
    }
    /// Does its predictor refuse the sensor's noisy chain? `predictor_ar` ships clean-input
    /// coefficients only and, by the predictor contract, refuses noisy inputs at
    /// initialization instead of predicting from them in silence.
    pub fn refuses_noisy_chain(self) -> bool {
        self == Variant::NoisyAr
    }
    /// Does the system have a `predictor` instance?
    pub fn has_predictor(self) -> bool {
        !matches!(self, Variant::Oracle | Variant::NoPredictionNoisy)
    }
    /// Does the system have a `sensor` instance?
    pub fn has_sensor(self) -> bool {
        matches!(
            self,
            Variant::NoPredictionNoisy
                | Variant::Noisy
                | Variant::NoisyAr
                | Variant::NoisyWiener
                | Variant::NoisyLstmStream
                | Variant::NoisyKalman
        )
    }
    /// A prediction-only system (no cylinders, slings or wreck)?
    pub fn prediction_only(self) -> bool {
        matches!(
            self,
            Variant::PredLstm | Variant::PredAr | Variant::PredWiener
        )
    }
    /// The predictor's name, if the system has one.
    pub fn predictor(self) -> Option<&'static str> {
        match self {
            Variant::NoiseFree | Variant::Noisy | Variant::PredLstm => Some("LSTM"),
            Variant::NoisyAr | Variant::PredAr => Some("AR"),
            Variant::NoisyWiener | Variant::PredWiener => Some("Wiener"),
            Variant::NoisyLstmStream => Some("LSTM (streaming)"),
            Variant::NoisyKalman | Variant::NoiseFreeKalman => Some("Kalman"),
            Variant::Oracle | Variant::NoPredictionNoisy => None,
        }
    }
}

/// Compensation mode of every cylinder (`sahc_i.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Mode {
    /// 0: cylinders locked.
    None = 0,
    /// 1: passive only.
    Phc = 1,
    /// 2: semi-active.
    Sahc = 2,
}

/// Sea state of a case: a Fig. 4 preset (1..9, 5 = the test sea Hs 3 m / Tp 12 s) and a seed
/// (0 = the preset's own seed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sea {
    pub preset: u32,
    pub seed: i64,
}

impl Sea {
    /// The paper's test sea (preset 5), its default seed.
    pub const TEST: Sea = Sea { preset: 5, seed: 0 };
    /// (Hs [m], Tp [s]) of the preset.
    pub fn hs_tp(self) -> (f64, f64) {
        let tp = [8.0, 12.0, 16.0][((self.preset.max(1) - 1) / 3) as usize % 3];
        let hs = [1.0, 3.0, 5.0][((self.preset.max(1) - 1) % 3) as usize];
        (hs, tp)
    }
}
