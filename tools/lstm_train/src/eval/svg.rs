//! The evaluation's figures as SVG (plotters, SVG backend): nRMSE against horizon, Fig. 9 and
//! Fig. 11.

use super::{HorizonTable, LengthSweep, Rolling, HORIZONS_S};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// One line of a panel.
struct Curve {
    label: String,
    pts: Vec<(f64, f64)>,
    thin: bool,
}

/// The finite data range of `cs` (x0, x1, y0, y1); the unit square when there is none.
fn bounds(cs: &[Curve]) -> (f64, f64, f64, f64) {
    let all = cs
        .iter()
        .flat_map(|c| c.pts.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in all {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    (x0, x1, y0, y1)
}

/// Panels stacked vertically, one per entry of `curves`, titled `title[i]`, axes `xl` and
/// `yl[i]`.
fn panels(
    path: &Path,
    title: &[String],
    xl: &str,
    yl: &[String],
    curves: &[Vec<Curve>],
) -> Result<()> {
    let n = curves.len().max(1);
    let root = SVGBackend::new(path, (900, 320 * n as u32)).into_drawing_area();
    let e = |x: &dyn std::fmt::Display| anyhow::anyhow!("{}: {x}", path.display());
    root.fill(&WHITE).map_err(|x| e(&x))?;
    for (i, (area, cs)) in root.split_evenly((n, 1)).iter().zip(curves).enumerate() {
        let label = |v: &[String]| v.get(i).map(|s| s.as_str()).unwrap_or("").to_string();
        panel(area, &label(title), xl, &label(yl), cs).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// One panel: axes over the data range (y padded by 6 %), the curves, their legend.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xl: &str,
    yl: &str,
    cs: &[Curve],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x0, x1, y0, y1) = bounds(cs);
    let pad = 0.06 * (y1 - y0).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc(xl)
        .y_desc(yl)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (k, c) in cs.iter().enumerate() {
        let color = if c.thin {
            BLACK.to_rgba()
        } else {
            Palette99::pick(k).to_rgba()
        };
        let style = color.stroke_width(if c.thin { 1 } else { 2 });
        chart
            .draw_series(LineSeries::new(c.pts.clone(), style))?
            .label(c.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .label_font(("sans-serif", 13))
        .draw()
}

/// nRMSE vs horizon, heave and pitch panels, one curve per predictor.
pub fn horizon_plot(path: &Path, t: &HorizonTable) -> Result<()> {
    let curves = (0..2)
        .map(|c| {
            t.rows
                .iter()
                .map(|r| Curve {
                    label: r.name.clone(),
                    pts: t
                        .horizons_s
                        .iter()
                        .zip(&r.nrmse)
                        .map(|(h, v)| (*h, v[c]))
                        .collect(),
                    thin: false,
                })
                .collect()
        })
        .collect::<Vec<_>>();
    let tag = t.inputs.tag();
    panels(
        path,
        &[
            format!("Heave nRMSE, test sea Hs 3 m Tp 12 s, {tag} inputs"),
            format!("Pitch nRMSE, {tag} inputs"),
        ],
        "prediction horizon (s)",
        &["RMSE / STD (heave)".into(), "RMSE / STD (pitch)".into()],
        &curves,
    )
}

/// Fig. 9: nRMSE vs horizon, one curve per (predictor, input length); heave and pitch.
pub fn length_plot(path: &Path, s: &LengthSweep) -> Result<()> {
    let curves = (0..2)
        .map(|c| {
            s.rows
                .iter()
                .map(|r| Curve {
                    label: format!("{} {} s", r.predictor, r.input_length_s),
                    pts: HORIZONS_S
                        .iter()
                        .zip(&r.nrmse)
                        .map(|(h, v)| (*h, v[c]))
                        .collect(),
                    thin: r.predictor == "wiener",
                })
                .collect()
        })
        .collect::<Vec<_>>();
    panels(
        path,
        &[
            "Heave nRMSE vs input length (Fig. 9a)".into(),
            "Pitch nRMSE vs input length (Fig. 9b)".into(),
        ],
        "prediction horizon (s)",
        &["RMSE / STD (heave)".into(), "RMSE / STD (pitch)".into()],
        &curves,
    )
}

/// Fig. 11: rolling predictions of `name` at each horizon against the truth; heave and pitch.
pub fn rolling_plot(path: &Path, r: &Rolling, name: &str) -> Result<()> {
    let Some((_, p)) = r.preds.iter().find(|(n, _)| n == name) else {
        return Ok(());
    };
    let mut curves = vec![];
    for c in 0..2 {
        let mut cs = vec![Curve {
            label: "truth".into(),
            pts: r
                .t_s
                .iter()
                .zip(&r.truth[0])
                .map(|(t, v)| (t + r.horizons_s[0], v[c]))
                .collect(),
            thin: true,
        }];
        for (hi, h) in r.horizons_s.iter().enumerate() {
            cs.push(Curve {
                label: format!("{name} {h} s ahead"),
                pts: r
                    .t_s
                    .iter()
                    .zip(&p[hi])
                    .map(|(t, v)| (t + h, v[c]))
                    .collect(),
                thin: false,
            });
        }
        curves.push(cs);
    }
    let tag = r.inputs.tag();
    panels(
        path,
        &[
            format!("Rolling heave predictions, {name}, {tag} inputs (Fig. 11)"),
            format!("Rolling pitch predictions, {name}, {tag} inputs"),
        ],
        "time (s)",
        &["heave (m)".into(), "pitch (rad)".into()],
        &curves,
    )
}
