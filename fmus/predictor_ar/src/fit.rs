//! Least-squares fit of an AR(p) model and its iterated multi-step prediction.

// Indexing here is in bounds by construction: least-squares fit over lag matrices of sizes set by the order and record length checked at entry.
#![allow(clippy::indexing_slicing)]

use nalgebra::{DMatrix, DVector};

/// Fit x(t_n) ≈ Σ_{k=1..p} a_k x(t_{n−k}) by least squares over all `series` (each used from
/// n = p on, no cross-series windows). Solved from the normal equations by Cholesky, with a
/// relative ridge of 1e-10·trace/p for conditioning only. Returns a_1..a_p (a_1 on the newest).
pub fn fit_ar(series: &[&[f64]], p: usize) -> Option<Vec<f64>> {
    fit_ar_ridge(series, p, 1e-10)
}

/// [`fit_ar`] with a relative ridge `rel`: `rel·trace(G)/p` is added to the diagonal of the
/// normal matrix G. For unit-variance records this is the least-squares fit one would get if
/// the regressors carried white noise of variance `rel` (and the targets did not): it bounds
/// the coefficients' noise gain, which an almost-unregularised high-order fit on a clean,
/// narrow-band sea leaves huge (AR(120) on filtered noisy inputs then diverges).
pub fn fit_ar_ridge(series: &[&[f64]], p: usize, rel: f64) -> Option<Vec<f64>> {
    let mut g = DMatrix::<f64>::zeros(p, p);
    let mut r = DVector::<f64>::zeros(p);
    let mut lag = vec![0.0; p];
    for x in series {
        for n in p..x.len() {
            for k in 0..p {
                lag[k] = x[n - 1 - k];
            }
            for i in 0..p {
                r[i] += lag[i] * x[n];
                for j in 0..=i {
                    g[(i, j)] += lag[i] * lag[j];
                }
            }
        }
    }
    for i in 0..p {
        for j in 0..i {
            g[(j, i)] = g[(i, j)];
        }
    }
    let ridge = rel * g.trace() / p as f64;
    for i in 0..p {
        g[(i, i)] += ridge;
    }
    let a = g.cholesky()?.solve(&r);
    Some(a.iter().copied().collect())
}

/// Iterate the one-step model `steps` times from `window` (oldest first, at least p samples);
/// returns the predictions at 1..=steps grid steps ahead.
pub fn predict_iterated(coef: &[f64], window: &[f64], steps: usize) -> Vec<f64> {
    let p = coef.len();
    let start = window.len().saturating_sub(p);
    let mut buf: Vec<f64> = window[start..].to_vec();
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let n = buf.len();
        let y: f64 = coef
            .iter()
            .enumerate()
            .map(|(k, a)| a * buf.get(n.wrapping_sub(1 + k)).copied().unwrap_or(0.0))
            .sum();
        buf.push(y);
        out.push(y);
    }
    out
}

/// The prediction at `horizon_s` (linear between the bracketing grid points; 0 ⇒ last sample).
pub fn predict_at(coef: &[f64], window: &[f64], horizon_s: f64, dt_s: f64) -> f64 {
    let last = window.last().copied().unwrap_or(0.0);
    if horizon_s <= 0.0 {
        return last;
    }
    let x = horizon_s / dt_s;
    let k = x.ceil().max(1.0) as usize;
    // Snap to the grid when h is a multiple of dt up to rounding.
    let kr = x.round();
    if (x - kr).abs() < 1e-9 && kr >= 1.0 {
        let traj = predict_iterated(coef, window, kr as usize);
        return traj.last().copied().unwrap_or(last);
    }
    let traj = predict_iterated(coef, window, k);
    let hi = traj[k - 1];
    let lo = if k >= 2 { traj[k - 2] } else { last };
    let s = x - (k - 1) as f64;
    lo + s * (hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_ar2() {
        // x_n = 2 cos(w) x_{n-1} - x_{n-2}: a pure sinusoid is an exact AR(2).
        let w: f64 = 0.05;
        let x: Vec<f64> = (0..2000).map(|n| (w * n as f64 + 0.3).sin()).collect();
        let a = fit_ar(&[&x], 2).unwrap();
        assert!(
            (a[0] - 2.0 * w.cos()).abs() < 1e-6 && (a[1] + 1.0).abs() < 1e-6,
            "{a:?}"
        );
        // And iterates it exactly 50 steps ahead.
        let p = predict_iterated(&a, &x[..1000], 50);
        assert!((p[49] - x[1049]).abs() < 1e-4, "{} vs {}", p[49], x[1049]);
    }

    #[test]
    fn interpolates_between_grid_points() {
        let a = [1.0]; // random walk: prediction = last sample at any horizon
        assert_eq!(predict_at(&a, &[0.0, 2.0], 0.35, 0.1), 2.0);
        let a = [2.0]; // doubling per step: 2 -> 4 -> 8 -> 16
        let v = predict_at(&a, &[2.0], 0.25, 0.1);
        assert!((v - 12.0).abs() < 1e-12, "{v}");
    }
}
