//! Fig. 12 (Sect. 4.1): the wreck heave and pitch STD against the oracle lead (`barge.lead`,
//! the true barge motion τ s ahead). Files `fig12_lead_sweep.csv/.svg`; the best lead (sampled
//! and parabola-refined) and the 0.6 s lead against the paper; the report's section.

use super::comparison::{Comparison, Texts, Values};
use super::format::{f, write_csv};
use super::index::sweep;
use crate::metrics::reduction_pct;
use crate::observer::CaseMetrics;
use crate::paper_values as pv;
use crate::plot::{panels, Panel, Series};
use crate::runner::CaseResult;
use anyhow::Result;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The lead of the smallest wreck motion.
#[derive(Serialize)]
pub struct BestLead {
    heave_lead_s: f64,
    pitch_lead_s: f64,
    heave_lead_refined_s: f64,
    pitch_lead_refined_s: f64,
}

/// The lead sweep: (lead [s], metrics) in increasing lead, and its best lead.
pub struct Fig12 {
    pub points: Vec<(f64, CaseMetrics)>,
    pub best: Option<BestLead>,
}

/// Minimum of a sampled curve refined by a parabola through the best point and its neighbours.
pub fn refined_minimum(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (i, _) = pts
        .iter()
        .enumerate()
        .filter(|(_, p)| p.1.is_finite())
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    if i == 0 || i + 1 >= pts.len() {
        return Some(pts[i]);
    }
    let ((x0, y0), (x1, y1), (x2, y2)) = (pts[i - 1], pts[i], pts[i + 1]);
    let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    if !(a > 0.0) {
        return Some(pts[i]);
    }
    let xv = (-b / (2.0 * a)).clamp(x0, x2);
    let c = y1 - a * x1 * x1 - b * x1;
    Some((xv, a * xv * xv + b * xv + c))
}

fn best_lead(points: &[(f64, CaseMetrics)]) -> Option<BestLead> {
    let h: Vec<(f64, f64)> = points
        .iter()
        .map(|(x, m)| (*x, m.wreck_heave_std_m))
        .collect();
    let p: Vec<(f64, f64)> = points
        .iter()
        .map(|(x, m)| (*x, m.wreck_pitch_std_rad))
        .collect();
    let bh = h.iter().cloned().min_by(|a, b| a.1.total_cmp(&b.1))?;
    let bp = p.iter().cloned().min_by(|a, b| a.1.total_cmp(&b.1))?;
    Some(BestLead {
        heave_lead_s: bh.0,
        pitch_lead_s: bp.0,
        heave_lead_refined_s: refined_minimum(&h)?.0,
        pitch_lead_refined_s: refined_minimum(&p)?.0,
    })
}

impl Fig12 {
    /// The `fig12` cases of `results`.
    pub fn new(results: &[CaseResult]) -> Fig12 {
        let points = sweep(results, "fig12", None, |_| true);
        let best = best_lead(&points);
        Fig12 { points, best }
    }

    /// `fig12_lead_sweep.csv` and `.svg` (with the no-compensation level `none`).
    pub fn write_files(&self, out: &Path, none: Option<&CaseMetrics>) -> Result<()> {
        if self.points.is_empty() {
            return Ok(());
        }
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .map(|(x, m)| {
                vec![
                    f(*x),
                    f(-x),
                    f(m.wreck_heave_std_m),
                    f(m.wreck_pitch_std_deg),
                    f(m.peak_tension_n / 1e3),
                    f(100.0 * m.valve_saturated_frac),
                ]
            })
            .collect();
        let header = [
            "lead_s",
            "paper_axis_lag_s",
            "wreck_heave_std_m",
            "wreck_pitch_std_deg",
            "peak_tension_kN",
            "valve_saturated_pct",
        ];
        write_csv(&out.join("fig12_lead_sweep.csv"), &header, &rows)?;
        self.write_svg(out, none)
    }

    fn write_svg(&self, out: &Path, none: Option<&CaseMetrics>) -> Result<()> {
        let pts = |pick: fn(&CaseMetrics) -> f64| -> Vec<(f64, f64)> {
            self.points.iter().map(|(x, m)| (*x, pick(m))).collect()
        };
        let mut ph = Panel {
            title:
                "Fig. 12: wreck heave STD vs oracle lead (lead > 0: reference ahead of the barge)"
                    .into(),
            x_label: "lead (s)".into(),
            y_label: "heave STD (m)".into(),
            series: vec![Series::marked(
                "SAHC, oracle reference",
                pts(|m| m.wreck_heave_std_m),
            )],
        };
        let mut pp = Panel {
            title: "Fig. 12: wreck pitch STD vs oracle lead".into(),
            x_label: "lead (s)".into(),
            y_label: "pitch STD (deg)".into(),
            series: vec![Series::marked(
                "SAHC, oracle reference",
                pts(|m| m.wreck_pitch_std_deg),
            )],
        };
        if let (Some(n), Some(first), Some(last)) = (none, self.points.first(), self.points.last())
        {
            let (a, b) = (first.0, last.0);
            ph.series.push(Series::reference(
                "no compensation",
                vec![(a, n.wreck_heave_std_m), (b, n.wreck_heave_std_m)],
            ));
            pp.series.push(Series::reference(
                "no compensation",
                vec![(a, n.wreck_pitch_std_deg), (b, n.wreck_pitch_std_deg)],
            ));
        }
        panels(&out.join("fig12_lead_sweep.svg"), 1000, 360, &[ph, pp])
    }

    fn at(&self, lead_s: f64) -> Option<&CaseMetrics> {
        self.points
            .iter()
            .find(|(x, _)| (x - lead_s).abs() < 1e-9)
            .map(|(_, m)| m)
    }

    /// The 0.6 s lead against lead 0, and the best lead, against the paper.
    pub fn comparisons(&self, texts: &Texts) -> Result<Vec<Comparison>> {
        let mut v = Vec::new();
        if let (Some(m06), Some(m0)) = (self.at(0.6), self.at(0.0)) {
            let ours = reduction_pct(m06.wreck_heave_std_m, m0.wreck_heave_std_m);
            v.push(texts.pct(
                "oracle_0_6_heave",
                pv::PRED_06_VS_NO_PRED_HEAVE_PCT,
                Some(ours),
            )?);
        }
        if let Some(b) = &self.best {
            let values = Values {
                paper: format!("{:.1} s", pv::BEST_ORACLE_LEAD_S),
                ours: format!(
                    "{:.1} / {:.1} s ({:.2} / {:.2} s)",
                    b.heave_lead_s, b.pitch_lead_s, b.heave_lead_refined_s, b.pitch_lead_refined_s
                ),
                difference: format!("{:+.2} s", b.heave_lead_refined_s - pv::BEST_ORACLE_LEAD_S),
                paper_value: Some(pv::BEST_ORACLE_LEAD_S),
                our_value: Some(b.heave_lead_refined_s),
            };
            v.push(texts.compare("best_oracle_lead", values)?);
        }
        Ok(v)
    }

    /// The report's section: the best lead and every second point of the sweep.
    pub fn section(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "## Fig. 12: oracle lead/lag sweep (`fig12_lead_sweep.svg`, `fig12_lead_sweep.csv`)\n"
        );
        let _ = writeln!(md, "`barge.lead` τ > 0 feeds the cylinders the true barge motion τ s ahead (the paper's axis is −τ: positive = lag).");
        if let Some(b) = &self.best {
            let _ = writeln!(md, "Minimum of the wreck heave STD at **{:.1} s** lead (parabola {:.2} s), of the pitch STD at **{:.1} s** ({:.2} s); paper: {:.1} s.\n", b.heave_lead_s, b.heave_lead_refined_s, b.pitch_lead_s, b.pitch_lead_refined_s, pv::BEST_ORACLE_LEAD_S);
        }
        if self.points.is_empty() {
            return;
        }
        let _ = writeln!(
            md,
            "| lead (s) | heave STD (m) | pitch STD (deg) |\n|---|---|---|"
        );
        for (x, m) in self
            .points
            .iter()
            .filter(|(x, _)| ((x * 10.0).round() as i64) % 2 == 0)
        {
            let _ = writeln!(
                md,
                "| {x:+.1} | {:.4} | {:.4} |",
                m.wreck_heave_std_m, m.wreck_pitch_std_deg
            );
        }
        let _ = writeln!(md, "\n(every second point; all in the CSV)\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_refines_a_sampled_minimum() {
        let pts: Vec<(f64, f64)> = (-10..=10)
            .map(|i| i as f64 * 0.2)
            .map(|x| (x, (x - 0.63).powi(2) + 1.0))
            .collect();
        let (x, y) = refined_minimum(&pts).unwrap();
        assert!((x - 0.63).abs() < 1e-9 && (y - 1.0).abs() < 1e-9);
    }
}
