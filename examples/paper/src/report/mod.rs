//! The results folder: per-figure CSV files and SVG plots, `cases.csv` (every metric of every
//! case), `summary.json` and `report.md` (ours beside the paper's numbers, the difference and
//! its reason). Every number of ours comes from the runs; the paper's are the constants of
//! [`crate::paper_values`], the reasons for the differences are `src/comparisons.toml`.
//!
//! One module per figure, each with its data, its files and its section of `report.md`
//! ([`fig9`] … [`fig15`], [`horizon`] for the prediction-time sweeps and the predictor swap,
//! [`beyond`], [`seas`]); this module orders them.

mod beyond;
mod comparison;
mod fig11;
mod fig12;
mod fig13;
mod fig14;
mod fig15;
mod fig9;
mod format;
mod horizon;
mod index;
mod seas;
mod summary;
mod table;
mod timeseries;

pub use comparison::Comparison;
pub use fig12::refined_minimum;
pub use fig14::FilterCheck;
pub use fig9::PredictionError;

use crate::cases::Plan;
use crate::runner::{CaseResult, Systems};
use anyhow::{Context, Result};
use comparison::Texts;
use index::Index;
use std::fmt::Write as _;
use std::path::Path;

/// Write the whole results folder.
pub fn write_all(
    out: &Path,
    plan: &Plan,
    results: &[CaseResult],
    systems: &Systems,
    wall_s: f64,
    threads: usize,
) -> Result<()> {
    let (idx, texts) = (Index::new(results), Texts::load()?);
    table::write_metric_csv(&out.join("cases.csv"), results, |r| idx.none_for(r))?;
    let f12 = fig12::Fig12::new(results);
    f12.write_files(out, idx.reference())?;
    for fig in [&fig13::FIGURE, &fig15::FIGURE, &horizon::SWAP] {
        fig.write_files(out, &idx, plan)?;
    }
    let f14 = fig14::Fig14::new(&idx);
    fig14::Fig14::write_files(out, &idx, plan)?;
    let hz = horizon::Horizon::new(results);
    hz.write_files(out, &idx)?;
    let f9 = fig9::Fig9::new(results);
    f9.write_files(out)?;
    fig11::write_files(out, &idx)?;
    seas::write_files(out, &idx, results)?;
    beyond::write_files(out, &idx, results)?;
    let comps = comparisons(&idx, &texts, &f12, &hz, &f14)?;

    let mut md = String::new();
    header(&mut md, plan, results, systems, wall_s, threads);
    comparison_table(&mut md, &comps);
    fig13::section(&mut md, &idx);
    fig15::section(&mut md, &idx);
    f14.section(&mut md);
    f12.section(&mut md);
    hz.section(&mut md, &idx);
    beyond::section(&mut md, &idx, results, &hz.best, &f12.points, &f9.errors);
    crate::loop_section::write(&mut md, out, results)?;
    f9.section(&mut md);
    seas::section(&mut md, &idx, results);
    closing(&mut md, &idx, results);
    std::fs::write(out.join("report.md"), md).context("writing report.md")?;

    summary::Summary {
        title: "Zhang et al. 2023 reproduction through the Rust master",
        wall_s,
        threads,
        plan,
        missing_systems: summary::missing(systems),
        comparisons: &comps,
        prediction_errors: &f9.errors,
        filter_checks: &f14.checks,
        best_oracle_lead: f12.best.as_ref(),
        best_noisy_horizon: &hz.best,
        cases: summary::cases(&idx, results),
    }
    .write(out)
}

/// The rows of "Ours against the paper", in the table's order: without noise (Figs. 13 and
/// 12), then with noise (Fig. 15, the prediction-time sweep, Fig. 14).
fn comparisons(
    idx: &Index,
    texts: &Texts,
    f12: &fig12::Fig12,
    hz: &horizon::Horizon,
    f14: &fig14::Fig14,
) -> Result<Vec<Comparison>> {
    Ok([
        fig13::comparisons(idx, texts)?,
        f12.comparisons(texts)?,
        fig15::comparisons(idx, texts)?,
        hz.comparisons(texts)?,
        f14.comparisons(texts)?,
    ]
    .concat())
}

/// The title, how the cases ran, and what failed.
fn header(
    md: &mut String,
    plan: &Plan,
    results: &[CaseResult],
    systems: &Systems,
    wall_s: f64,
    threads: usize,
) {
    let _ = writeln!(
        md,
        "# Reproduction of Zhang et al. (2023), Sect. 3.2 and 4 (Figs. 9–15)\n"
    );
    let _ = writeln!(md, "Every case ran through the Rust master (`orchestrator`) on a salvage `.ssp` archive packed from `examples/salvage/*.ssd` and the packaged FMUs (`systems/`). The case list is also a master sweep file, `sweep.toml`: `sahc-master sweep sweep.toml --threads 2` re-runs it and records CSVs. Numbers marked *paper* are constants copied from the paper; all others come from these runs.\n");
    let _ = writeln!(md, "- Wall time of this run: **{wall_s:.1} s** on {threads} thread(s); {} cases, {:.0} simulated s.", results.len(), results.iter().map(|r| r.spec.stop_s).sum::<f64>());
    let _ = writeln!(md, "{}", lengths_line(plan));
    let _ = writeln!(md, "- STD = population standard deviation over the analysed window. Reductions are `100·(STD/STD_ref − 1)`; negative = smaller motion.");
    if !systems.missing.is_empty() {
        let _ = writeln!(md, "- **Systems not available** (their cases failed):");
        for (v, why) in &systems.missing {
            let _ = writeln!(md, "  - `{}`: {}", v.ssd(), why.replace('\n', " "));
        }
    }
    let names = |keep: fn(&CaseResult) -> bool| -> Vec<&str> {
        (results.iter().filter(|r| keep(r)))
            .map(|r| r.spec.name.as_str())
            .collect()
    };
    let failed = names(CaseResult::failed_unexpectedly);
    if !failed.is_empty() {
        let _ = writeln!(
            md,
            "- **{} case(s) failed**: {}",
            failed.len(),
            failed.join(", ")
        );
    }
    let refused = names(CaseResult::refused_as_expected);
    if !refused.is_empty() {
        let _ = writeln!(
            md,
            "- {} case(s) refused at initialization by their predictor, as planned (it declares no \
             model for the noisy chain): {}",
            refused.len(),
            refused.join(", ")
        );
    }
}

/// The sea and the analysed lengths, with any shortening against the paper's 2000 s said.
fn lengths_line(plan: &Plan) -> String {
    let d = &plan.durations;
    let mut line = format!(
        "- Sea: Fig. 4 preset 5 (Hs 3 m, Tp 12 s, JONSWAP γ 3.3), the barge FMU's default seed. \
         Headline cases (Figs. 13, 15, swap): {:.0} s analysed after {:.0} s warm-up. Sweep cases \
         (Fig. 12, prediction-time sweeps, estimator, beyond, prediction-only Figs. 9/11, sea \
         states): {:.0} s after the same warm-up. All cases of one figure use the same sea \
         record, so their differences are not sampling noise.",
        d.headline_s, d.warmup_s, d.sweep_s
    );
    let paper_s = crate::paper_values::ANALYSED_S;
    if d.headline_s < paper_s || d.sweep_s < paper_s {
        let _ = write!(
            line,
            " **Shortened** against the paper's {paper_s:.0} s: a shorter window of the same \
             record, so a case's STD differs from the paper-length one."
        );
    } else {
        let _ = write!(
            line,
            " The paper's length ({paper_s:.0} s), no case shortened."
        );
    }
    line
}

/// "Ours against the paper".
fn comparison_table(md: &mut String, comps: &[Comparison]) {
    let _ = writeln!(md, "\n## Ours against the paper\n");
    let _ = writeln!(
        md,
        "| quantity | paper | ours | difference | reason |\n|---|---|---|---|---|"
    );
    for c in comps {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.quantity, c.paper, c.ours, c.difference, c.reason
        );
    }
    let _ = writeln!(md);
}

/// How the metrics are defined, and the STD table of every closed-loop case.
fn closing(md: &mut String, idx: &Index, results: &[CaseResult]) {
    let _ = writeln!(md, "## Metrics\n");
    let _ = writeln!(md, "- wreck heave / pitch STD; compensation efficiency `1 − STD(wreck heave)/STD(lifter motion)`, with the lifter motion = barge heave (the midship lifter and the mean of the nine); pitch efficiency likewise with the barge pitch.");
    let _ = writeln!(md, "- sling top tension: peak over the nine slings and the window, largest per-sling STD, DAF = peak / static (`slings.static_tension`, 572 t·g).");
    let _ = writeln!(md, "- share of time with any cylinder on its stroke end stop / with any valve command clamped; slack-sling events = rising edges of any `sling[i].slack`; mean hydraulic power = Σ over cylinders of the mean `power` (P_s·q drawn from the supply).");
    let _ = writeln!(md, "- All metrics at every base step (0.005 s) by an observer of the master; every case's metrics are in `cases.csv` and `summary.json`.\n");
    let _ = writeln!(md, "## All cases\n");
    let all: Vec<&str> = results
        .iter()
        .filter(|r| r.spec.group != "seas" && !r.spec.variant.prediction_only())
        .map(|r| r.spec.name.as_str())
        .collect();
    table::std_table(md, idx, &all);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::Durations;

    fn plan(headline_s: f64, sweep_s: f64) -> Plan {
        Plan::default_with(Durations {
            headline_s,
            sweep_s,
            warmup_s: 50.0,
        })
    }

    #[test]
    fn lengths_line_says_shortened_only_below_the_papers_length() {
        let full = lengths_line(&plan(2000.0, 2000.0));
        assert!(full.contains("no case shortened"), "{full}");
        assert!(!full.contains("Shortened"), "{full}");
        for (h, s) in [(600.0, 2000.0), (2000.0, 200.0)] {
            let short = lengths_line(&plan(h, s));
            assert!(short.contains("**Shortened**"), "{short}");
        }
    }
}
