//! The paper's published numbers (Zhang et al. 2023, Sect. 4 and 5). These are constants copied
//! from the text, labelled as the paper's; every number of ours in the report comes from a run.
//! Beside them, `comparisons.toml`: the wording of each comparison in the report and the reason
//! our number differs from the paper's ([`COMPARISONS_TOML`]).

/// `comparisons.toml`: per comparison of the report, the quantity, the paper's qualitative
/// statement where it has no number, and the reason for the difference (read by
/// `report::comparison`).
pub const COMPARISONS_TOML: &str = include_str!("comparisons.toml");

/// SAHC without prediction, no noise: wreck heave STD change against no compensation [%]
/// (Sect. 4.2, "decrements of about 67.59 % and 53.77 %").
pub const SAHC_NO_PRED_HEAVE_PCT: f64 = -67.59;
/// Same, wreck pitch [%].
pub const SAHC_NO_PRED_PITCH_PCT: f64 = -53.77;
/// 0.6 s prediction, no noise: further change of wreck heave STD relative to SAHC without
/// prediction [%] (Sect. 4.2, "further reduced by about 66.89 % and 68 %").
pub const PRED_06_VS_NO_PRED_HEAVE_PCT: f64 = -66.89;
/// Same, pitch [%].
pub const PRED_06_VS_NO_PRED_PITCH_PCT: f64 = -68.0;
/// With noise and the Eq. 21 filter, best prediction time [s] (Sect. 4.3).
pub const NOISY_BEST_PREDICTION_S: f64 = 3.0;
/// With noise, 3 s prediction: wreck heave STD change against no compensation [%].
pub const NOISY_PRED_3_HEAVE_PCT: f64 = -44.14;
/// Same, pitch [%].
pub const NOISY_PRED_3_PITCH_PCT: f64 = -43.19;
/// Best oracle lead of Fig. 12 [s] (Sect. 4.1: "minimum ... at 0.6 s of lead compensation").
pub const BEST_ORACLE_LEAD_S: f64 = 0.6;
/// Filter delay the paper states for Eq. 21 [s] (Sect. 4.3, "approximately 2.5 to 3 s").
pub const FILTER_DELAY_S: (f64, f64) = (2.5, 3.0);
/// Best input length of the LSTM [s] (Sect. 3.2).
pub const BEST_INPUT_LENGTH_S: f64 = 25.0;

/// Closed-form and linear cross-checks, quoted in the report. Not the paper's numbers and not
/// ours: each is printed by `scripts/linear_crosscheck.py` (standard-library Python), whose
/// docstring gives the formulas.
pub mod cross_checks {
    /// Eq. 21 phase delay at Tp = 12 s [s]: 2·atan(ω/ωn)/ω, ω = 2π/12 s, ωn = 0.8 rad/s.
    pub const FILTER_DELAY_TP12_S: f64 = 2.21;
    /// Eq. 21 amplitude at Tp = 12 s: ωn²/(ωn² + ω²).
    pub const FILTER_GAIN_TP12: f64 = 0.70;
    /// SAHC as a 0.6 s first-order lag, residual |1 − C(iω)| weighted over the Hs 3 / Tp 12
    /// barge heave spectrum: heave change [%].
    pub const LINEAR_LAG_06_HEAVE_PCT: f64 = -71.0;
    /// The same with the Eq. 21 filter before the lag (no prediction): heave change [%].
    pub const LINEAR_FILTER_NO_PRED_HEAVE_PCT: f64 = 11.0;

    /// The constant of this module whose lower-case name is `name` (the placeholders of the
    /// reasons in `comparisons.toml`).
    pub fn by_name(name: &str) -> Option<f64> {
        match name {
            "filter_delay_tp12_s" => Some(FILTER_DELAY_TP12_S),
            "filter_gain_tp12" => Some(FILTER_GAIN_TP12),
            "linear_lag_06_heave_pct" => Some(LINEAR_LAG_06_HEAVE_PCT),
            "linear_filter_no_pred_heave_pct" => Some(LINEAR_FILTER_NO_PRED_HEAVE_PCT),
            _ => None,
        }
    }
}

/// Length of the paper's records and runs [s] (Sect. 3: "2000 s of time-series data for the
/// barge's heave and pitch motions" for each sea condition).
pub const ANALYSED_S: f64 = 2000.0;
