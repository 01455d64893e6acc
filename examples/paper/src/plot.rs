//! SVG figures with `plotters` (SVG backend only, no fonts needed: text is written as SVG
//! `<text>`). One function: stacked panels of line (or point) series.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Draw markers as well as the line.
    pub markers: bool,
    /// Dashed reference line style (drawn thinner).
    pub thin: bool,
}

impl Series {
    /// A plain line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            markers: false,
            thin: false,
        }
    }
    /// A line with markers.
    pub fn marked(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            markers: true,
            thin: false,
        }
    }
    /// A thin reference line.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            markers: false,
            thin: true,
        }
    }
}

/// One panel.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

fn range(panels: &Panel, axis: usize) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &panels.series {
        for p in &s.points {
            let v = if axis == 0 { p.0 } else { p.1 };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    if axis == 1 {
        let pad = 0.06 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// Write `panels`, stacked vertically, to an SVG file.
pub fn panels(path: &Path, width: u32, panel_height: u32, panels: &[Panel]) -> Result<()> {
    let n = panels.len().max(1);
    let root = SVGBackend::new(path, (width, panel_height * n as u32)).into_drawing_area();
    let e = |x: &dyn std::fmt::Display| anyhow!("{}: {x}", path.display());
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let areas = root.split_evenly((n, 1));
    for (area, p) in areas.iter().zip(panels) {
        let (x0, x1) = range(p, 0);
        let (y0, y1) = range(p, 1);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (i, s) in p.series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let style = if s.thin {
                color.stroke_width(1)
            } else {
                color.stroke_width(2)
            };
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .cloned()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), style))
                .map_err(|x| e(&x))?
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            if s.markers {
                chart
                    .draw_series(
                        pts.iter()
                            .map(|&(x, y)| Circle::new((x, y), 3, color.filled())),
                    )
                    .map_err(|x| e(&x))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_an_svg_with_the_labels() {
        let dir = std::env::temp_dir().join(format!("paper-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("t.svg");
        let p = Panel {
            title: "sine".into(),
            x_label: "t (s)".into(),
            y_label: "m".into(),
            series: vec![
                Series::marked(
                    "a",
                    (0..50)
                        .map(|i| (i as f64, (i as f64 * 0.2).sin()))
                        .collect(),
                ),
                Series::reference("b", vec![(0.0, 0.0), (49.0, 0.0)]),
            ],
        };
        panels(&f, 600, 300, &[p.clone(), p]).unwrap();
        let s = std::fs::read_to_string(&f).unwrap();
        assert!(s.starts_with("<svg"));
        assert!(s.contains("sine") && s.contains("t (s)"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
