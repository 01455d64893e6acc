//! Fig. 13 (Sect. 4.2), no measurement noise: no compensation, PHC, SAHC without prediction and
//! with the LSTM at 0.6 s and 1 s. Files `fig13_timeseries.svg/.csv`, `fig13_std.csv`; the
//! comparisons of PHC, SAHC and the 0.6 s prediction with the paper; the report's STD table.

use super::comparison::{Comparison, Texts};
use super::index::Index;
use super::table::std_table;
use super::timeseries::Headline;
use crate::paper_values as pv;
use anyhow::Result;
use std::fmt::Write as _;

/// The figure's cases and files.
pub const FIGURE: Headline = Headline {
    stem: "fig13",
    title: "Fig. 13 (no noise)",
    cases: &[
        "fig13_none",
        "fig13_phc",
        "fig13_sahc",
        "fig13_lstm_p0_6",
        "fig13_lstm_p1_0",
    ],
    csv: true,
};

/// PHC and SAHC against no compensation, the 0.6 s prediction against SAHC without it.
pub fn comparisons(idx: &Index, texts: &Texts) -> Result<Vec<Comparison>> {
    let (sh, sp) = idx.change("fig13_sahc", "fig13_none");
    let (lh, lp) = idx.change("fig13_lstm_p0_6", "fig13_sahc");
    Ok(vec![
        texts.qualitative("phc_vs_none", idx.change("fig13_phc", "fig13_none"))?,
        texts.pct("sahc_no_prediction_heave", pv::SAHC_NO_PRED_HEAVE_PCT, sh)?,
        texts.pct("sahc_no_prediction_pitch", pv::SAHC_NO_PRED_PITCH_PCT, sp)?,
        texts.pct("lstm_0_6_heave", pv::PRED_06_VS_NO_PRED_HEAVE_PCT, lh)?,
        texts.pct("lstm_0_6_pitch", pv::PRED_06_VS_NO_PRED_PITCH_PCT, lp)?,
    ])
}

/// The report's section.
pub fn section(md: &mut String, idx: &Index) {
    let _ = writeln!(
        md,
        "## Fig. 13: no measurement noise (`fig13_timeseries.svg`, `fig13_std.csv`)\n"
    );
    std_table(md, idx, FIGURE.cases);
}
