//! Interpolation on a sampled record, so outputs are smooth at any communication step.
//!
//! * [`hermite`]: cubic Hermite on one interval from values and exact derivatives at both ends
//!   (C1 across nodes; error ≈ h⁴ω⁴/384 of the amplitude: 2e-8 at ω = 0.52 rad/s, h = 0.1 s);
//! * [`Periodic`]: a synthesised periodic record evaluated at any t (t wraps modulo N·dt);
//! * [`catmull_rom_slopes`]: node slopes for data without derivatives (replayed CSV), the
//!   second-order three-point formula on a non-uniform grid, one-sided at the ends.

// Indexing here is in bounds by construction: the slope loops index t, y and the result below
// n = min(t.len(), y.len()); the periodic evaluation uses checked `get`.
#![allow(clippy::indexing_slicing)]

/// Cubic Hermite interpolation on [t0, t0 + h] at s = (t − t0)/h ∈ [0, 1]: value and derivative.
pub fn hermite(y0: f64, y1: f64, d0: f64, d1: f64, h: f64, s: f64) -> (f64, f64) {
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let v = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
    let dh00 = 6.0 * s2 - 6.0 * s;
    let dh10 = 3.0 * s2 - 4.0 * s + 1.0;
    let dh01 = -6.0 * s2 + 6.0 * s;
    let dh11 = 3.0 * s2 - 2.0 * s;
    let d = (dh00 * y0 + dh01 * y1) / h + dh10 * d0 + dh11 * d1;
    (v, d)
}

/// A periodic record y(t_n), y′(t_n) on t_n = n·dt, n = 0 … N−1, period N·dt.
pub struct Periodic<'a> {
    pub dt_s: f64,
    pub y: &'a [f64],
    pub dy: &'a [f64],
}

impl Periodic<'_> {
    /// (y, y′) at time t [s], any real t (wrapped into [0, N·dt)). `None` for an empty record or
    /// a non-finite t.
    pub fn eval(&self, t: f64) -> Option<(f64, f64)> {
        let n = self.y.len();
        if n == 0 || self.dy.len() != n || !t.is_finite() || !(self.dt_s > 0.0) {
            return None;
        }
        let period = n as f64 * self.dt_s;
        let tm = t.rem_euclid(period);
        let x = tm / self.dt_s;
        let mut i = x.floor() as usize;
        let mut s = x - i as f64;
        if i >= n {
            // tm rounded up to the period
            i = 0;
            s = 0.0;
        }
        let j = (i + 1) % n;
        Some(hermite(
            *self.y.get(i)?,
            *self.y.get(j)?,
            *self.dy.get(i)?,
            *self.dy.get(j)?,
            self.dt_s,
            s,
        ))
    }
}

/// Node slopes for C1 cubic interpolation of (t, y) data without derivatives: the three-point
/// (second-order) derivative on a non-uniform grid inside, one-sided three-point at the ends.
/// `t` must be strictly increasing; returns zeros for fewer than 2 points.
pub fn catmull_rom_slopes(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len().min(y.len());
    let mut d = vec![0.0; n];
    if n < 2 {
        return d;
    }
    if n == 2 {
        let s = (y[1] - y[0]) / (t[1] - t[0]);
        return vec![s, s];
    }
    for i in 1..n - 1 {
        let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        let (s0, s1) = ((y[i] - y[i - 1]) / h0, (y[i + 1] - y[i]) / h1);
        d[i] = (h1 * s0 + h0 * s1) / (h0 + h1);
    }
    let (h0, h1) = (t[1] - t[0], t[2] - t[1]);
    let (s0, s1) = ((y[1] - y[0]) / h0, (y[2] - y[1]) / h1);
    d[0] = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
    let m = n - 1;
    let (h0, h1) = (t[m - 1] - t[m - 2], t[m] - t[m - 1]);
    let (s0, s1) = ((y[m - 1] - y[m - 2]) / h0, (y[m] - y[m - 1]) / h1);
    d[m] = ((2.0 * h1 + h0) * s1 - h1 * s0) / (h0 + h1);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_is_exact_for_cubics() {
        let f = |t: f64| 0.3 * t * t * t - t * t + 2.0 * t - 1.0;
        let df = |t: f64| 0.9 * t * t - 2.0 * t + 2.0;
        let (t0, h) = (1.3, 0.4);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            let (v, d) = hermite(f(t0), f(t0 + h), df(t0), df(t0 + h), h, s);
            assert!((v - f(t0 + s * h)).abs() < 1e-12 && (d - df(t0 + s * h)).abs() < 1e-12);
        }
    }

    #[test]
    fn periodic_wraps_and_is_accurate_for_a_sine() {
        let (n, dt) = (200usize, 0.1);
        let w = 2.0 * std::f64::consts::PI / (n as f64 * dt) * 5.0;
        let y: Vec<f64> = (0..n).map(|i| (w * i as f64 * dt).sin()).collect();
        let dy: Vec<f64> = (0..n).map(|i| w * (w * i as f64 * dt).cos()).collect();
        let p = Periodic {
            dt_s: dt,
            y: &y,
            dy: &dy,
        };
        for k in 0..1000 {
            let t = -30.0 + k as f64 * 0.0737;
            let (v, d) = p.eval(t).unwrap();
            // ω = 1.57 rad/s, h = 0.1 s: h⁴ω⁴/384 = 1.6e-6, derivative error ~ h³ω⁴/72 ≈ 1e-4
            assert!(
                (v - (w * t).sin()).abs() < 3e-6 && (d - w * (w * t).cos()).abs() < 2e-4,
                "t {t}"
            );
        }
    }

    #[test]
    fn catmull_rom_slopes_exact_for_quadratics_on_uneven_grid() {
        let t = [0.0, 0.1, 0.25, 0.3, 0.5];
        let y: Vec<f64> = t.iter().map(|t| 2.0 * t * t - t).collect();
        let d = catmull_rom_slopes(&t, &y);
        for (ti, di) in t.iter().zip(&d) {
            assert!((di - (4.0 * ti - 1.0)).abs() < 1e-12);
        }
    }
}
