//! Fig. 15 (Sect. 4.3), measurement noise and the Eq. 21 filter: SAHC without prediction and
//! with the LSTM at 1, 3 and 4 s. Files `fig15_timeseries.svg/.csv`, `fig15_std.csv`; the
//! comparisons with the paper; the report's STD table (Fig. 14's estimator table follows it).

use super::comparison::{Comparison, Texts};
use super::index::Index;
use super::table::std_table;
use super::timeseries::Headline;
use crate::paper_values as pv;
use anyhow::Result;
use std::fmt::Write as _;

/// The figure's cases and files.
pub const FIGURE: Headline = Headline {
    stem: "fig15",
    title: "Fig. 15 (noise + Eq. 21 filter)",
    cases: &[
        "fig13_none",
        "fig15_sahc",
        "fig15_lstm_p1_0",
        "fig15_lstm_p3_0",
        "fig15_lstm_p4_0",
    ],
    csv: true,
};

/// SAHC without prediction and the LSTM at 3 s against no compensation.
pub fn comparisons(idx: &Index, texts: &Texts) -> Result<Vec<Comparison>> {
    let (qh, qp) = idx.change("fig15_lstm_p3_0", "fig13_none");
    Ok(vec![
        texts.qualitative(
            "noisy_no_prediction",
            idx.change("fig15_sahc", "fig13_none"),
        )?,
        texts.pct("noisy_lstm_3_heave", pv::NOISY_PRED_3_HEAVE_PCT, qh)?,
        texts.pct("noisy_lstm_3_pitch", pv::NOISY_PRED_3_PITCH_PCT, qp)?,
    ])
}

/// The report's section.
pub fn section(md: &mut String, idx: &Index) {
    let _ = writeln!(md, "## Fig. 15: measurement noise + Eq. 21 filter (`fig15_timeseries.svg`, `fig15_std.csv`, `fig14_filter.svg`)\n");
    std_table(md, idx, FIGURE.cases);
}
