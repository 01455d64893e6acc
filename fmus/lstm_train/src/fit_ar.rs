//! `fit-ar`: least-squares AR(p) per channel on the eight training records; writes
//! `fmus/predictor_ar/resources/ar_coefficients.json`.

use crate::data::{self, DT_S};
use predictor_ar::{fit_ar, ArCoefficients};

/// Default order: chosen by the validation sweep `fit-ar --sweep` (see PREDICTORS.md).
pub const DEFAULT_ORDER: usize = 120;

/// Fit both channels with order `p`; each record is scaled to unit std first.
pub fn fit(p: usize) -> anyhow::Result<ArCoefficients> {
    let recs = data::training();
    let mut chans: [Vec<Vec<f64>>; 2] = [vec![], vec![]];
    for r in &recs {
        for (c, x) in [&r.series.heave_m, &r.series.pitch_rad]
            .into_iter()
            .enumerate()
        {
            let s = data::std(x);
            chans[c].push(x.iter().map(|v| v / s).collect());
        }
    }
    let mut coef = [vec![], vec![]];
    for c in 0..2 {
        let refs: Vec<&[f64]> = chans[c].iter().map(|v| v.as_slice()).collect();
        coef[c] = fit_ar(&refs, p)
            .ok_or_else(|| anyhow::anyhow!("AR({p}) normal equations not positive definite"))?;
    }
    let [heave, pitch] = coef;
    Ok(ArCoefficients {
        format: predictor_ar::coefficients::FORMAT.into(),
        dt_s: DT_S,
        order: p,
        generated_by: format!("cargo run -p lstm_train --release -- fit-ar --order {p}"),
        training: recs
            .iter()
            .map(|r| r.label.as_str())
            .collect::<Vec<_>>()
            .join("; ")
            + " (barge_motion synth, 2000 s at 0.1 s, each record scaled to unit std)",
        heave,
        pitch,
    })
}

/// Validation nRMSE at 3 s of AR(p), fitted on seven training records and evaluated on the
/// eighth (leave-one-out over the training set, never the test record), averaged.
pub fn loo_nrmse(p: usize, horizon_steps: usize) -> [f64; 2] {
    let recs = data::training();
    let mut acc = [0.0; 2];
    for hold in 0..recs.len() {
        for c in 0..2 {
            let get = |r: &data::Record| {
                if c == 0 {
                    r.series.heave_m.clone()
                } else {
                    r.series.pitch_rad.clone()
                }
            };
            let train: Vec<Vec<f64>> = recs
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != hold)
                .map(|(_, r)| {
                    let x = get(r);
                    let s = data::std(&x);
                    x.iter().map(|v| v / s).collect()
                })
                .collect();
            let refs: Vec<&[f64]> = train.iter().map(|v| v.as_slice()).collect();
            let Some(a) = fit_ar(&refs, p) else {
                return [f64::NAN; 2];
            };
            let x = get(&recs[hold]);
            let s = data::std(&x);
            let mut se = 0.0;
            let mut n = 0usize;
            let mut t = 300;
            while t + horizon_steps < x.len() {
                let pred = predictor_ar::predict_iterated(&a, &x[t + 1 - p..=t], horizon_steps);
                let e = pred[horizon_steps - 1] - x[t + horizon_steps];
                se += e * e;
                n += 1;
                t += 7;
            }
            acc[c] += (se / n as f64).sqrt() / s / recs.len() as f64;
        }
    }
    acc
}
