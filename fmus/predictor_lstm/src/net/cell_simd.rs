//! The cell update of the fast pass, four cells at a time on baseline x86-64 (SSE2: no FMA, no
//! rounding instruction), without libm and without branches:
//!
//!   c' = σ(z_f)·c + σ(z_i)·tanh(z_g),   h' = σ(z_o)·tanh(c')
//!
//! (paper Eq. 20, as [`predictor_common::lstm_cell::next_c`] / `next_h`), with
//!
//! * σ(v) = 1/D(v), D(v) = 1 + e^−v, v clamped to ±40 (beyond, the f32 σ is 0 or 1 already);
//!   e^x by [`exp_in_range`], which skips the range and NaN checks of `wide::f32x4::exp`
//!   because its argument is clamped;
//! * tanh(v) = N(v)/M(v): below |v| = 0.625 N is the odd polynomial v + v·s·P(s), s = v², of
//!   the Cephes `tanhf` and M = 1; beyond, N/M is the 13/6 rational minimax form of Eigen's
//!   `ptanh_float` (argument clamped to ±7.9988, where it reaches 1). The polynomial is kept
//!   near 0 because the rational form is biased there by about −1e-7 (relative), a bias that
//!   a network run in its near-linear range (the fitted weight sets) carries through every
//!   step of the window (with the rational form alone the shipped network's outputs moved
//!   from 3e-6 to 8e-6 of the largest output away from PyTorch's);
//! * each σ·tanh product taken as one quotient, σ(a)·tanh(b) = N(b) / (D(a)·M(b)): three
//!   divisions per four cells instead of five.
//!
//! Test `nonlinearities_match_f64_within_a_few_ulp` bounds σ and tanh against f64, and
//! tanh's mean relative error near 0.

use wide::{f32x4, i32x4, CmpLt};

/// One step of four cells from their gate pre-activations: (c', h').
#[inline(always)]
pub(crate) fn cell_step(zi: f32x4, zf: f32x4, zg: f32x4, zo: f32x4, c: f32x4) -> (f32x4, f32x4) {
    let (ng, mg) = tanh_quotient(zg);
    let c1 = c / logistic_denominator(zf) + ng / (mg * logistic_denominator(zi));
    let (nc, mc) = tanh_quotient(c1);
    (c1, nc / (mc * logistic_denominator(zo)))
}

/// e^v for |v| ≤ 87 (the caller clamps): v = r·ln 2 + x with r = round(v / ln 2) and
/// |x| ≤ ln 2 / 2, e^x by the degree-7 series of the Cephes `expf` (Horner, ln 2 split in two
/// for an exact reduction), 2^r put straight into the exponent bits.
#[inline(always)]
fn exp_in_range(v: f32x4) -> f32x4 {
    let c = f32x4::splat;
    let r: i32x4 = (v * c(std::f32::consts::LOG2_E)).fast_round_int();
    let rf = r.round_float();
    let x = v - rf * c(0.693_359_4) - rf * c(-2.121_944_4e-4);
    let p = (((((c(1.987_569_1e-4) * x + c(1.398_199_9e-3)) * x + c(8.333_452e-3)) * x
        + c(4.166_579_6e-2))
        * x
        + c(1.666_666_5e-1))
        * x
        + c(0.5))
        * (x * x)
        + x
        + f32x4::ONE;
    let two_r: f32x4 = bytemuck::cast((r + i32x4::splat(127)) << 23);
    p * two_r
}

/// D(v) = 1 + e^−v, v clamped to ±40: σ(v) = 1/D(v).
#[inline(always)]
fn logistic_denominator(v: f32x4) -> f32x4 {
    let v = v.fast_max(f32x4::splat(-40.0)).fast_min(f32x4::splat(40.0));
    f32x4::ONE + exp_in_range(-v)
}

/// (N(v), M(v)) with tanh(v) = N(v)/M(v) (module documentation).
#[inline(always)]
fn tanh_quotient(v: f32x4) -> (f32x4, f32x4) {
    let c = f32x4::splat;
    let s = v * v;
    let p = (((c(-5.704_988_7e-3) * s + c(2.063_909e-2)) * s - c(5.373_971_6e-2)) * s
        + c(1.333_144_2e-1))
        * s
        - c(3.333_328e-1);
    let small = p * s * v + v;
    let x = v.fast_max(c(-7.998_811_7)).fast_min(c(7.998_811_7));
    let x2 = x * x;
    let n = (((((c(-2.760_768_5e-16) * x2 + c(2.000_188e-13)) * x2 - c(8.604_672e-11)) * x2
        + c(5.122_297e-8))
        * x2
        + c(1.485_722_4e-5))
        * x2
        + c(6.372_619_3e-4))
        * x2
        + c(4.893_524_6e-3);
    let m = ((c(1.198_258_4e-6) * x2 + c(1.185_347_1e-4)) * x2 + c(2.268_434_6e-3)) * x2
        + c(4.893_525e-3);
    let near_0 = v.abs().cmp_lt(c(0.625));
    (near_0.blend(small, n * x), near_0.blend(f32x4::ONE, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sigmoid(v: f32x4) -> f32x4 {
        f32x4::ONE / logistic_denominator(v)
    }

    fn tanh(v: f32x4) -> f32x4 {
        let (n, m) = tanh_quotient(v);
        n / m
    }

    /// Largest relative error of `f` against `exact` over `xs` (|exact| ≥ 1e-30), and the
    /// mean relative error over those with |x| < 0.1.
    fn errors(f: fn(f32x4) -> f32x4, exact: fn(f64) -> f64, xs: &[f32]) -> (f64, f64) {
        let (mut worst, mut sum, mut count) = (0f64, 0f64, 0usize);
        for q in xs.chunks_exact(4) {
            let y = f(f32x4::from([q[0], q[1], q[2], q[3]])).to_array();
            for (x, y) in q.iter().zip(y) {
                let e = exact(*x as f64);
                let rel = (y as f64 - e) / e.abs().max(1e-30);
                worst = worst.max(rel.abs());
                if x.abs() < 0.1 {
                    sum += rel;
                    count += 1;
                }
            }
        }
        (worst, sum / count.max(1) as f64)
    }

    #[test]
    fn nonlinearities_match_f64_within_a_few_ulp() {
        // ±20 in steps of 1/1024 (the sigmoid's far tails, tanh's saturation), and small
        // magnitudes down to 1e-9, where tanh must keep its relative accuracy.
        let mut xs: Vec<f32> = (-20_480..20_480).map(|k| k as f32 / 1024.0).collect();
        xs.extend((0..400).flat_map(|k| {
            let a = 1e-9f32 * 1.05f32.powi(k);
            [a, a * 1.01, -a, a * 1.02]
        }));
        let (exp, _) = errors(exp_in_range, f64::exp, &xs);
        let (sig, _) = errors(sigmoid, |x| 1.0 / (1.0 + (-x).exp()), &xs);
        let (th, th_bias) = errors(tanh, f64::tanh, &xs);
        assert!(exp < 2e-7, "exp: relative error {exp:e}");
        assert!(sig < 3e-7, "sigmoid: relative error {sig:e}");
        assert!(th < 5e-7, "tanh: relative error {th:e}");
        assert!(
            th_bias.abs() < 2e-8,
            "tanh: mean relative error near 0 {th_bias:e}"
        );
    }
}
