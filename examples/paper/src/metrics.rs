//! Engineering metrics of one run, computed as streams (one pass, every base step).
//!
//! - [`Moments`]: mean and standard deviation (Welford's algorithm, population form
//!   `σ² = Σ(x − x̄)²/N`, the paper's "standard deviation" of a time series).
//! - [`Peak`]: largest value and its time.
//! - [`Fraction`]: share of samples where a flag is set (time in saturation for equal steps).
//! - [`EdgeCounter`]: rising edges of a flag (slack-sling events).
//! - [`reduction_pct`], [`efficiency`], [`amplification`]: the derived figures of the report.
//!
//! Units are whatever is fed in (SI: m, rad, N, W).

use serde::Serialize;

/// Running mean and population standard deviation (Welford).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Moments {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Moments {
    /// Empty accumulator.
    pub fn new() -> Moments {
        Moments::default()
    }
    /// Add one sample (non-finite samples are ignored and should not occur).
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }
    /// Samples seen.
    pub fn count(&self) -> u64 {
        self.n
    }
    /// Mean (NaN when empty).
    pub fn mean(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.mean
        }
    }
    /// Population standard deviation √(Σ(x − x̄)²/N) (NaN when empty).
    pub fn std(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.m2 / self.n as f64).max(0.0).sqrt()
        }
    }
}

/// Population standard deviation of a slice (NaN when empty).
pub fn std(x: &[f64]) -> f64 {
    let mut m = Moments::new();
    x.iter().for_each(|&v| m.push(v));
    m.std()
}

/// Root mean square of a slice (NaN when empty).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Largest value seen and when.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    pub value: f64,
    pub time_s: f64,
}

impl Default for Peak {
    fn default() -> Peak {
        Peak {
            value: f64::NEG_INFINITY,
            time_s: f64::NAN,
        }
    }
}

impl Peak {
    /// Offer a sample at time `t` [s].
    pub fn push(&mut self, t: f64, x: f64) {
        if x > self.value {
            self.value = x;
            self.time_s = t;
        }
    }
}

/// Share of samples with a flag set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Fraction {
    pub set: u64,
    pub total: u64,
}

impl Fraction {
    /// Count one sample.
    pub fn push(&mut self, flag: bool) {
        self.total += 1;
        self.set += flag as u64;
    }
    /// Share in 0..=1 (0 when empty).
    pub fn value(&self) -> f64 {
        if self.total == 0 {
            0.0
        } else {
            self.set as f64 / self.total as f64
        }
    }
}

/// Rising edges (false → true) of a flag; a flag already set at the first sample counts as one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EdgeCounter {
    last: bool,
    pub edges: u64,
}

impl EdgeCounter {
    /// Count one sample.
    pub fn push(&mut self, flag: bool) {
        if flag && !self.last {
            self.edges += 1;
        }
        self.last = flag;
    }
}

/// Change of `value` against `reference` in percent: `100·(value/reference − 1)`
/// (negative = reduction, the sign convention of the paper's "decrement of 67.59 %").
pub fn reduction_pct(value: f64, reference: f64) -> f64 {
    100.0 * (value / reference - 1.0)
}

/// Compensation efficiency `1 − STD(compensated motion)/STD(disturbance)` (1 = perfect, 0 =
/// none, < 0 = amplified).
pub fn efficiency(std_motion: f64, std_disturbance: f64) -> f64 {
    1.0 - std_motion / std_disturbance
}

/// Dynamic amplification factor: peak tension / static tension.
pub fn amplification(peak: f64, static_value: f64) -> f64 {
    peak / static_value
}

/// Lag [s] at which `y` best matches `x` delayed (`y(t) ≈ x(t − lag)`), searched over
/// `0..=max_lag` samples of period `dt` by the largest cross-correlation of the demeaned series.
pub fn best_lag(x: &[f64], y: &[f64], dt: f64, max_lag: usize) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 {
        return f64::NAN;
    }
    let (mx, my) = (
        x[..n].iter().sum::<f64>() / n as f64,
        y[..n].iter().sum::<f64>() / n as f64,
    );
    let mut best = (f64::NEG_INFINITY, 0usize);
    for k in 0..=max_lag.min(n - 1) {
        let c: f64 = (k..n).map(|i| (y[i] - my) * (x[i - k] - mx)).sum::<f64>() / (n - k) as f64;
        if c > best.0 {
            best = (c, k);
        }
    }
    best.1 as f64 * dt
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(a: f64, w: f64, dt: f64, n: usize, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (w * i as f64 * dt + phase).sin())
            .collect()
    }

    #[test]
    fn std_of_a_sine_over_whole_periods_is_amplitude_over_root_two() {
        // 10 periods of 8 s sampled at 0.01 s
        let x = sine(1.7, 2.0 * PI / 8.0, 0.01, 8000, 0.3);
        assert!((std(&x) - 1.7 / 2f64.sqrt()).abs() < 1e-9, "{}", std(&x));
        assert!((rms(&x) - 1.7 / 2f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn std_ignores_the_mean_and_matches_two_pass() {
        let x: Vec<f64> = (0..1000)
            .map(|i| 1e6 + ((i * 7919) % 101) as f64 * 0.01)
            .collect();
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let two_pass = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        assert!((std(&x) - two_pass).abs() < 1e-9 * two_pass.max(1.0));
        let mut mo = Moments::new();
        x.iter().for_each(|&v| mo.push(v));
        assert!((mo.mean() - m).abs() < 1e-6);
        assert_eq!(mo.count(), 1000);
    }

    #[test]
    fn std_of_a_constant_is_zero_and_of_nothing_nan() {
        assert_eq!(std(&[2.5; 10]), 0.0);
        assert!(std(&[]).is_nan());
    }

    #[test]
    fn std_of_a_sum_of_sines_adds_in_quadrature() {
        let dt = 0.01;
        let n = 24000; // 240 s: whole periods of 8 s and 12 s
        let a = sine(1.0, 2.0 * PI / 8.0, dt, n, 0.0);
        let b = sine(2.0, 2.0 * PI / 12.0, dt, n, 1.0);
        let s: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
        assert!((std(&s) - ((1.0 + 4.0) / 2f64).sqrt()).abs() < 1e-6);
    }

    #[test]
    fn peak_fraction_edges() {
        let mut p = Peak::default();
        for (i, x) in [1.0, 3.0, 2.0, 3.0].iter().enumerate() {
            p.push(i as f64, *x);
        }
        assert_eq!((p.value, p.time_s), (3.0, 1.0));
        let mut f = Fraction::default();
        let mut e = EdgeCounter::default();
        for b in [true, true, false, true, false, false, true, true] {
            f.push(b);
            e.push(b);
        }
        assert_eq!(f.value(), 5.0 / 8.0);
        assert_eq!(e.edges, 3);
    }

    #[test]
    fn derived_figures() {
        assert!((reduction_pct(0.3241, 1.0) + 67.59).abs() < 1e-9);
        assert_eq!(efficiency(0.25, 1.0), 0.75);
        assert_eq!(amplification(6.0, 5.0), 1.2);
    }

    #[test]
    fn pure_delay_residual_matches_two_sin_half_omega_tau() {
        // x(t) − x(t − τ) for a sine has amplitude 2·sin(ωτ/2)·A (the residual of a pure delay)
        let (w, tau, dt) = (0.524, 0.6, 0.005);
        let n = (2.0 * PI / w * 20.0 / dt) as usize;
        let k = (tau / dt).round() as usize;
        let x = sine(1.0, w, dt, n + k, 0.0);
        let r: Vec<f64> = (k..n + k).map(|i| x[i] - x[i - k]).collect();
        let expect = 2.0 * (w * tau / 2.0).sin() / 2f64.sqrt();
        assert!(
            (std(&r) - expect).abs() < 2e-3 * expect,
            "{} vs {}",
            std(&r),
            expect
        );
    }

    #[test]
    fn best_lag_finds_a_known_delay() {
        let dt = 0.1;
        let x: Vec<f64> = (0..4000)
            .map(|i| (0.5 * i as f64 * dt).sin() + 0.4 * (0.9 * i as f64 * dt).cos())
            .collect();
        let y: Vec<f64> = (0..4000)
            .map(|i| if i >= 22 { x[i - 22] } else { 0.0 })
            .collect();
        assert!((best_lag(&x, &y, dt, 50) - 2.2).abs() < 1e-9);
    }
}
