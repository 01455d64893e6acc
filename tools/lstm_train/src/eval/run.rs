//! The whole evaluation ([`run`]): both input variants, the sweep, and their CSV and SVG files.

use super::score::evaluate;
use super::tables::{horizon_csv, length_csv, rolling_csv, table_text};
use super::{
    length_sweep, shipped_predictors, svg, test_series, HorizonTable, Inputs, LengthSweep, Rolling,
    HORIZONS_S,
};
use anyhow::{Context, Result};
use std::path::Path;

/// Options of [`run`].
#[derive(Debug, Clone)]
pub struct EvalOptions {
    /// Score every `stride`-th instant (1 = every 0.1 s).
    pub stride: usize,
    /// Epochs of each Fig. 9 LSTM retraining (0 = skip the LSTM in the sweep).
    pub fig9_epochs: usize,
    /// Window-end stride of those retrainings (larger = fewer steps per epoch).
    pub fig9_stride: usize,
    /// Skip the whole length sweep.
    pub skip_sweep: bool,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            stride: 2,
            fig9_epochs: 3,
            fig9_stride: 100,
            skip_sweep: false,
        }
    }
}

/// Everything [`run`] computed.
#[derive(Debug, Clone)]
pub struct EvalReport {
    pub tables: Vec<HorizonTable>,
    pub rolling: Vec<Rolling>,
    pub sweep: Option<LengthSweep>,
    /// Predictors not evaluated and why.
    pub notes: Vec<String>,
}

fn write(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))
}

/// Run the whole evaluation and write the CSV and SVG files into `out`.
pub fn run(
    root: &Path,
    out: &Path,
    opts: &EvalOptions,
    log: &mut dyn FnMut(&str),
) -> Result<EvalReport> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut notes = vec![];
    let mut tables = vec![];
    let mut rolling = vec![];
    for inputs in [Inputs::Clean, Inputs::NoisyFiltered] {
        let (input, truth) = test_series(inputs);
        let mut preds = shipped_predictors(root, &mut notes)?;
        let t0 = std::time::Instant::now();
        let (tab, roll) = evaluate(&mut preds, &input, &truth, inputs, &HORIZONS_S, opts.stride);
        log(&format!(
            "{} inputs: {} instants in {:.1} s",
            inputs.tag(),
            tab.rows.first().map_or(0, |r| r.count),
            t0.elapsed().as_secs_f64()
        ));
        log(&table_text(&tab));
        write(
            &out.join(format!("nrmse_{}.csv", inputs.tag())),
            &horizon_csv(&tab),
        )?;
        write(
            &out.join(format!("rolling_{}.csv", inputs.tag())),
            &rolling_csv(&roll),
        )?;
        svg::horizon_plot(&out.join(format!("nrmse_{}.svg", inputs.tag())), &tab)?;
        for (name, _) in &roll.preds {
            if name != "persistence" {
                svg::rolling_plot(
                    &out.join(format!("rolling_{name}_{}.svg", inputs.tag())),
                    &roll,
                    name,
                )?;
            }
        }
        tables.push(tab);
        rolling.push(roll);
    }
    notes.sort();
    notes.dedup();
    let sweep = if opts.skip_sweep {
        None
    } else {
        log("input-length sweep (Fig. 9)");
        let s = length_sweep(opts.fig9_epochs, opts.fig9_stride, opts.stride.max(4), log)?;
        write(&out.join("nrmse_vs_input_length.csv"), &length_csv(&s))?;
        svg::length_plot(&out.join("nrmse_vs_input_length.svg"), &s)?;
        Some(s)
    };
    Ok(EvalReport {
        tables,
        rolling,
        sweep,
        notes,
    })
}
