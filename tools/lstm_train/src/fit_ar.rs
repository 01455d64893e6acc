//! `fit-ar`: least-squares AR(p) per channel on the eight training records; writes
//! `fmus/predictor_ar/resources/ar_coefficients.json`.

use crate::data::{self, DT_S};
use predictor_ar::{fit_ar_ridge, ArCoefficients};

/// Default order: chosen by the validation sweep `fit-ar --sweep` (see PREDICTORS.md).
pub const DEFAULT_ORDER: usize = 120;

/// Relative ridge of the fit (see `predictor_ar::fit_ar_ridge`): 1e-3 of the (unit) record
/// variance, about the residual noise of the filtered measurement (sensor_filter: σ = 0.2 × std
/// before the Eq. 21 low-pass). Measured on `predictor_ar.ssd` (noisy + filtered input, test sea,
/// 50–600 s), nRMSE at 3 s: ridge 1e-10 (the former fit) 20.6 (diverges), 1e-4 1.009,
/// 1e-3 0.959, 1e-2 0.943, 1e-1 0.918 (the prediction shrinks toward zero), persistence of the
/// filtered signal 1.649.
pub const DEFAULT_RIDGE: f64 = 1e-3;

/// Fit both channels with order `p` and the default ridge.
pub fn fit(p: usize) -> anyhow::Result<ArCoefficients> {
    fit_with_ridge(p, DEFAULT_RIDGE)
}

/// Fit both channels with order `p` and relative ridge `rel`; each record is scaled to unit
/// std first.
pub fn fit_with_ridge(p: usize, rel: f64) -> anyhow::Result<ArCoefficients> {
    let recs = data::training();
    let mut chans: [Vec<Vec<f64>>; 2] = [vec![], vec![]];
    for r in &recs {
        for (c, x) in [&r.series.heave_m, &r.series.pitch_rad]
            .into_iter()
            .enumerate()
        {
            let s = seakeeping::stats::std_dev(x);
            chans[c].push(x.iter().map(|v| v / s).collect());
        }
    }
    let mut coef = [vec![], vec![]];
    for c in 0..2 {
        let refs: Vec<&[f64]> = chans[c].iter().map(|v| v.as_slice()).collect();
        coef[c] = fit_ar_ridge(&refs, p, rel)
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
            + &format!(
                " (barge_motion synth, 2000 s at 0.1 s, each record scaled to unit std, relative ridge {rel:e})"
            ),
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
                    let s = seakeeping::stats::std_dev(&x);
                    x.iter().map(|v| v / s).collect()
                })
                .collect();
            let refs: Vec<&[f64]> = train.iter().map(|v| v.as_slice()).collect();
            let Some(a) = fit_ar_ridge(&refs, p, DEFAULT_RIDGE) else {
                return [f64::NAN; 2];
            };
            let x = get(&recs[hold]);
            let s = seakeeping::stats::std_dev(&x);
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
