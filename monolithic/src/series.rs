//! The reference series recorded by [`crate::Plant::run`] and the statistic the coupling
//! error is measured with.

use crate::plant::N;

/// Recorded reference series, one entry per recorded time.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Time [s].
    pub time_s: Vec<f64>,
    /// Wreck heave z_w [m].
    pub wreck_heave_m: Vec<f64>,
    /// Wreck pitch θ_w [rad].
    pub wreck_pitch_rad: Vec<f64>,
    /// Piston displacement x_c of each lifter, in sling order [m].
    pub x_c_m: Vec<[f64; N]>,
}

/// Standard deviation of `x` over samples whose time is ≥ `from_s` (NaN for fewer than 2).
pub fn std_from(t: &[f64], x: &[f64], from_s: f64) -> f64 {
    let v: Vec<f64> = t
        .iter()
        .zip(x)
        .filter(|(t, _)| **t >= from_s)
        .map(|(_, x)| *x)
        .collect();
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn std_over_the_samples_after_the_transient() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let x = [100.0, 1.0, 3.0, 1.0, 3.0];
        let s = std_from(&t, &x, 1.0);
        assert!((s - (4.0f64 / 3.0).sqrt()).abs() < 1e-15, "{s}");
        assert!(std_from(&t, &x, 4.0).is_nan());
    }
}
