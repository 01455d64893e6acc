//! Scoring: the nRMSE of several predictors at a set of horizons on one input record, fed in
//! order sample by sample, and the rolling predictions of Fig. 11.

use super::{
    steps_of, Inputs, TrajectoryPredictor, FIRST_INSTANT, ROLLING_HORIZONS_S, ROLLING_SPAN_S,
};
use crate::data::DT_S;

/// nRMSE of one predictor: `nrmse[j] = [heave, pitch]` at `horizons_s[j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictorErrors {
    pub name: String,
    pub nrmse: Vec<[f64; 2]>,
    /// Number of prediction instants scored.
    pub count: usize,
}

/// The nRMSE of several predictors on one input variant.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonTable {
    pub inputs: Inputs,
    pub horizons_s: Vec<f64>,
    pub rows: Vec<PredictorErrors>,
}

/// Rolling predictions (Fig. 11): predictions made at t for t + h, plotted at t + h.
#[derive(Debug, Clone, PartialEq)]
pub struct Rolling {
    pub inputs: Inputs,
    /// Target times t + h are `t_s[i] + horizon`; t_s are the prediction instants [s].
    pub t_s: Vec<f64>,
    /// Clean truth at each t_s[i] + h, per horizon: `truth[hi][i]`.
    pub truth: Vec<Vec<[f64; 2]>>,
    /// `(predictor, pred[hi][i])`.
    pub preds: Vec<(String, Vec<Vec<[f64; 2]>>)>,
    pub horizons_s: Vec<f64>,
}

impl Rolling {
    /// No predictions yet, one list per predictor and rolling horizon.
    fn empty(inputs: Inputs, preds: &[Box<dyn TrajectoryPredictor>]) -> Rolling {
        let nh = ROLLING_HORIZONS_S.len();
        Rolling {
            inputs,
            t_s: vec![],
            truth: vec![vec![]; nh],
            preds: preds.iter().map(|p| (p.name(), vec![vec![]; nh])).collect(),
            horizons_s: ROLLING_HORIZONS_S.to_vec(),
        }
    }

    /// Record predictor `pi`'s predictions `y` (at the steps `ks`) at the rolling steps.
    fn push_pred(&mut self, pi: usize, ks: &[usize], roll_k: &[usize], y: &[[f64; 2]]) {
        for (hi, k) in roll_k.iter().enumerate() {
            if let Some(j) = ks.iter().position(|kk| kk == k) {
                self.preds[pi].1[hi].push(y[j]);
            }
        }
    }
}

/// The steps of `horizons_s`, then those of [`ROLLING_HORIZONS_S`] not among them; and the
/// rolling steps alone.
fn scored_steps(horizons_s: &[f64]) -> (Vec<usize>, Vec<usize>) {
    let mut ks: Vec<usize> = horizons_s.iter().map(|h| steps_of(*h)).collect();
    let roll_k: Vec<usize> = ROLLING_HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    for k in &roll_k {
        if !ks.contains(k) {
            ks.push(*k);
        }
    }
    (ks, roll_k)
}

/// Score `preds` on `(input, truth)` at `horizons_s`, every `stride`-th instant from
/// [`FIRST_INSTANT`]; also collect the rolling predictions at [`ROLLING_HORIZONS_S`] within
/// [`ROLLING_SPAN_S`].
pub fn evaluate(
    preds: &mut [Box<dyn TrajectoryPredictor>],
    input: &[[f64; 2]],
    truth: &[[f64; 2]],
    inputs: Inputs,
    horizons_s: &[f64],
    stride: usize,
) -> (HorizonTable, Rolling) {
    let (ks, roll_k) = scored_steps(horizons_s);
    let kmax = ks.iter().copied().max().unwrap_or(1);
    let n = input.len().min(truth.len());
    let mut se = vec![vec![[0.0f64; 2]; ks.len()]; preds.len()];
    let mut count = 0usize;
    let mut roll = Rolling::empty(inputs, preds);
    for t in 0..n.saturating_sub(kmax) {
        let want = t >= FIRST_INSTANT && (t - FIRST_INSTANT) % stride.max(1) == 0;
        let ts = t as f64 * DT_S;
        let in_roll = want && ts >= ROLLING_SPAN_S.0 && ts < ROLLING_SPAN_S.1;
        if in_roll {
            roll.t_s.push(ts);
            for (hi, k) in roll_k.iter().enumerate() {
                roll.truth[hi].push(truth[t + k]);
            }
        }
        for (pi, p) in preds.iter_mut().enumerate() {
            let Some(y) = p.feed(&input[..=t], want, &ks) else {
                continue;
            };
            for (j, (k, yv)) in ks.iter().zip(&y).enumerate() {
                for c in 0..2 {
                    se[pi][j][c] += (yv[c] - truth[t + k][c]).powi(2);
                }
            }
            if in_roll {
                roll.push_pred(pi, &ks, &roll_k, &y);
            }
        }
        if want {
            count += 1;
        }
    }
    let table = HorizonTable {
        inputs,
        horizons_s: horizons_s.to_vec(),
        rows: nrmse_rows(preds, &se, count, truth, horizons_s.len()),
    };
    (table, roll)
}

/// RMSE / std of the clean truth per predictor, from the summed squared errors `se` over
/// `count` instants, at the first `nh` steps.
fn nrmse_rows(
    preds: &[Box<dyn TrajectoryPredictor>],
    se: &[Vec<[f64; 2]>],
    count: usize,
    truth: &[[f64; 2]],
    nh: usize,
) -> Vec<PredictorErrors> {
    let sd = [
        seakeeping::stats::std_dev(&truth.iter().map(|v| v[0]).collect::<Vec<_>>()),
        seakeeping::stats::std_dev(&truth.iter().map(|v| v[1]).collect::<Vec<_>>()),
    ];
    preds
        .iter()
        .zip(se)
        .map(|(p, e)| PredictorErrors {
            name: p.name(),
            nrmse: (0..nh)
                .map(|j| {
                    let m = count.max(1) as f64;
                    [(e[j][0] / m).sqrt() / sd[0], (e[j][1] / m).sqrt() / sd[1]]
                })
                .collect(),
            count,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::{horizon_csv, rolling_csv, PersistenceTraj, HORIZONS_S};

    /// A predictor that knows the future scores 0; persistence at k steps on a sine of period
    /// P scores the closed form √(2(1 − cos(2πk·dt/P))) (RMSE/STD of x(t+k) − x(t)).
    #[test]
    fn evaluate_scores_closed_forms() {
        struct Oracle(Vec<[f64; 2]>);
        impl TrajectoryPredictor for Oracle {
            fn name(&self) -> String {
                "oracle".into()
            }
            fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
                let t = x.len() - 1;
                want.then(|| ks.iter().map(|k| self.0[t + k]).collect())
            }
        }
        let period = 10.0;
        let x: Vec<[f64; 2]> = (0..4000)
            .map(|i| {
                let w = 2.0 * std::f64::consts::PI * i as f64 * DT_S / period;
                [w.sin(), 0.5 * w.cos()]
            })
            .collect();
        let mut preds: Vec<Box<dyn TrajectoryPredictor>> =
            vec![Box::new(PersistenceTraj), Box::new(Oracle(x.clone()))];
        let (tab, roll) = evaluate(&mut preds, &x, &x, Inputs::Clean, &HORIZONS_S, 1);
        for (j, h) in HORIZONS_S.iter().enumerate() {
            let want = (2.0 * (1.0 - (2.0 * std::f64::consts::PI * h / period).cos())).sqrt();
            for c in 0..2 {
                assert!(
                    (tab.rows[0].nrmse[j][c] - want).abs() < 0.01,
                    "{h} s: {} vs {want}",
                    tab.rows[0].nrmse[j][c]
                );
                assert!(tab.rows[1].nrmse[j][c] < 1e-12);
            }
        }
        assert_eq!(roll.preds[1].1[0].len(), roll.t_s.len());
        assert!(rolling_csv(&roll).lines().count() > 3 * 1000);
        assert!(horizon_csv(&tab).contains("persistence,clean,0.5,"));
    }
}
