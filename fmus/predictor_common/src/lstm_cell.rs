//! The LSTM cell of the network predictors (paper Eq. 20) and the dense layer of their heads:
//! the one scalar forward pass used by `predictor_lstm` (f64 reference), `predictor_lstm_stream`
//! (f32) and the training tool.
//!
//! Layer weights in PyTorch/candle-nn layout, row-major: `w_ih` [4H, 2], `w_hh` [4H, H],
//! `b_ih`, `b_hh` [4H], the 4H gate rows in the order i, f, g, o (blocks of H rows, see
//! [`Gate`]). Per step, with σ the logistic function:
//!
//!   z = W_ih·x + b_ih + W_hh·h + b_hh
//!   c' = σ(z_f)·c + σ(z_i)·tanh(z_g),   h' = σ(z_o)·tanh(c')
//!
//! Products of f32 weights and activations are taken in the activations' precision ([`Real`]);
//! dot products use 8 partial sums in a fixed order, so results are deterministic. The state
//! update is also written with the activations as parameters ([`next_c_with`],
//! [`next_h_with`]), so that a SIMD pass with its own approximations runs the same expression.
//! Nothing here indexes out of range or panics on mismatched lengths (zipped slices stop at the
//! shorter one).

use std::ops::{Add, Mul};

/// The four gates of a cell, in the order of their row blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gate {
    /// Input gate i (rows 0..H).
    I = 0,
    /// Forget gate f (rows H..2H).
    F = 1,
    /// Cell candidate g (rows 2H..3H).
    G = 2,
    /// Output gate o (rows 3H..4H).
    O = 3,
}

impl Gate {
    /// First row of this gate's block in a layer of `hidden` cells.
    pub const fn first_row(self, hidden: usize) -> usize {
        self as usize * hidden
    }
}

/// The precision a forward pass runs in: f32 (as PyTorch and candle compute) or f64 (the
/// reference, every product widened).
pub trait Real: Copy + Add<Output = Self> + Mul<Output = Self> {
    /// Additive identity.
    const ZERO: Self;
    /// An f32 weight in this precision (exact).
    fn widen(w: f32) -> Self;
    /// Logistic function 1 / (1 + e^−v).
    fn sigmoid(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// max(v, 0).
    fn relu(self) -> Self;
    /// One gate row's pre-activation from its input weights `wi` (2 values), the input `x`,
    /// the recurrent product `rec` = W_hh row · h and the two biases. The grouping of the sum
    /// belongs to the precision: f32 follows PyTorch's `(W_ih·x + b_ih) + (W_hh·h + b_hh)`;
    /// the f64 reference adds the biases first, `((b_ih + b_hh) + W_ih·x) + W_hh·h`.
    fn pre_activation(wi: &[f32], x: [Self; 2], rec: Self, b_ih: f32, b_hh: f32) -> Self;
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    #[inline(always)]
    fn widen(w: f32) -> Self {
        w
    }
    #[inline(always)]
    fn sigmoid(self) -> Self {
        1.0 / (1.0 + (-self).exp())
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        f32::tanh(self)
    }
    #[inline(always)]
    fn relu(self) -> Self {
        self.max(0.0)
    }
    #[inline(always)]
    fn pre_activation(wi: &[f32], x: [f32; 2], rec: f32, b_ih: f32, b_hh: f32) -> f32 {
        let xi = wi.iter().zip(&x).fold(0.0f32, |a, (w, v)| a + w * v);
        (xi + b_ih) + (rec + b_hh)
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    #[inline(always)]
    fn widen(w: f32) -> Self {
        w as f64
    }
    #[inline(always)]
    fn sigmoid(self) -> Self {
        1.0 / (1.0 + (-self).exp())
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline(always)]
    fn relu(self) -> Self {
        self.max(0.0)
    }
    #[inline(always)]
    fn pre_activation(wi: &[f32], x: [f64; 2], rec: f64, b_ih: f32, b_hh: f32) -> f64 {
        let xi = match wi {
            [w0, w1] => *w0 as f64 * x[0] + *w1 as f64 * x[1],
            _ => 0.0,
        };
        let acc = b_ih as f64 + b_hh as f64;
        (acc + xi) + rec
    }
}

/// Logistic function in precision `T`.
#[inline(always)]
pub fn sigmoid<T: Real>(v: T) -> T {
    v.sigmoid()
}

/// The new cell state c' = σ(z_f)·c + σ(z_i)·tanh(z_g), with the activations given.
#[inline(always)]
pub fn next_c_with<T, S, U>(zi: T, zf: T, zg: T, c: T, sigmoid: S, tanh: U) -> T
where
    T: Copy + Add<Output = T> + Mul<Output = T>,
    S: Fn(T) -> T,
    U: Fn(T) -> T,
{
    sigmoid(zf) * c + sigmoid(zi) * tanh(zg)
}

/// The new hidden state h' = σ(z_o)·tanh(c'), with the activations given.
#[inline(always)]
pub fn next_h_with<T, S, U>(zo: T, c: T, sigmoid: S, tanh: U) -> T
where
    T: Copy + Add<Output = T> + Mul<Output = T>,
    S: Fn(T) -> T,
    U: Fn(T) -> T,
{
    sigmoid(zo) * tanh(c)
}

/// [`next_c_with`] with the exact activations of `T`.
#[inline(always)]
pub fn next_c<T: Real>(zi: T, zf: T, zg: T, c: T) -> T {
    next_c_with(zi, zf, zg, c, T::sigmoid, T::tanh)
}

/// [`next_h_with`] with the exact activations of `T`.
#[inline(always)]
pub fn next_h<T: Real>(zo: T, c: T) -> T {
    next_h_with(zo, c, T::sigmoid, T::tanh)
}

/// Dot product of f32 weights and activations in precision `T`, in 8 partial sums (so that
/// the compiler vectorises it) summed pairwise at the end, then the tail.
#[inline]
pub fn dot<T: Real>(w: &[f32], x: &[T]) -> T {
    let mut lanes = [T::ZERO; 8];
    let (wc, xc) = (w.chunks_exact(8), x.chunks_exact(8));
    let (wr, xr) = (wc.remainder(), xc.remainder());
    for (w8, x8) in wc.zip(xc) {
        for ((s, u), v) in lanes.iter_mut().zip(w8).zip(x8) {
            *s = *s + T::widen(*u) * *v;
        }
    }
    let mut tail = T::ZERO;
    for (u, v) in wr.iter().zip(xr) {
        tail = tail + T::widen(*u) * *v;
    }
    let [l0, l1, l2, l3, l4, l5, l6, l7] = lanes;
    ((l0 + l4) + (l1 + l5)) + ((l2 + l6) + (l3 + l7)) + tail
}

/// Dense layer `out = W·x + b` (W row-major [b.len(), x.len()]), optionally ReLU.
pub fn dense_into<T: Real>(w: &[f32], b: &[f32], x: &[T], relu: bool, out: &mut Vec<T>) {
    out.clear();
    let k = x.len().max(1);
    out.extend(w.chunks_exact(k).zip(b).map(|(row, bv)| {
        let a = dot(row, x) + T::widen(*bv);
        if relu {
            a.relu()
        } else {
            a
        }
    }));
}

/// [`dense_into`] into a new vector.
pub fn dense<T: Real>(w: &[f32], b: &[f32], x: &[T], relu: bool) -> Vec<T> {
    let mut out = Vec::with_capacity(b.len());
    dense_into(w, b, x, relu, &mut out);
    out
}

/// An LSTM layer's weights (borrowed from a network).
#[derive(Debug, Clone, Copy)]
pub struct LstmLayer<'a> {
    /// Cells H.
    pub hidden: usize,
    /// [4H, 2]
    pub w_ih: &'a [f32],
    /// [4H, H]
    pub w_hh: &'a [f32],
    /// [4H]
    pub b_ih: &'a [f32],
    /// [4H]
    pub b_hh: &'a [f32],
}

impl LstmLayer<'_> {
    /// One step on the (normalised) input `x`: `h`, `c` (H values) updated in place, `gates`
    /// (4H values) scratch for the pre-activations.
    pub fn step<T: Real>(&self, x: [T; 2], h: &mut [T], c: &mut [T], gates: &mut [T]) {
        let n = self.hidden;
        if n == 0 {
            return;
        }
        let rows = self
            .w_ih
            .chunks_exact(2)
            .zip(self.w_hh.chunks_exact(n))
            .zip(self.b_ih.iter().zip(self.b_hh));
        for (z, ((wi, wh), (bi, bh))) in gates.iter_mut().zip(rows) {
            *z = T::pre_activation(wi, x, dot(wh, h), *bi, *bh);
        }
        let mut q = gates.chunks_exact(n);
        let (Some(zi), Some(zf), Some(zg), Some(zo)) = (q.next(), q.next(), q.next(), q.next())
        else {
            return;
        };
        let cells = h.iter_mut().zip(c.iter_mut());
        for ((((h, c), i), f), (g, o)) in cells.zip(zi).zip(zf).zip(zg.iter().zip(zo)) {
            *c = next_c(*i, *f, *g, *c);
            *h = next_h(*o, *c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_matches_naive_sum_in_both_precisions() {
        let a: Vec<f32> = (0..19).map(|i| (i as f32 * 0.37).sin()).collect();
        let b: Vec<f32> = (0..19).map(|i| (i as f32 * 0.11).cos()).collect();
        let naive: f64 = a.iter().zip(&b).map(|(x, y)| *x as f64 * *y as f64).sum();
        assert!((dot(&a, &b) as f64 - naive).abs() < 1e-5);
        let b64: Vec<f64> = b.iter().map(|v| *v as f64).collect();
        assert!((dot(&a, &b64) - naive).abs() < 1e-12);
    }

    /// A 1-cell step against the closed form of Eq. 20, in f64.
    #[test]
    fn one_cell_step_is_eq_20() {
        let (w_ih, w_hh) = (
            [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
            [0.9, -0.1, 0.2, -0.3],
        );
        let (b_ih, b_hh) = ([0.01, 0.02, 0.03, 0.04], [-0.01, 0.0, 0.01, 0.0]);
        let layer = LstmLayer {
            hidden: 1,
            w_ih: &w_ih,
            w_hh: &w_hh,
            b_ih: &b_ih,
            b_hh: &b_hh,
        };
        let (mut h, mut c, mut g) = ([0.5f64], [-0.2f64], [0.0f64; 4]);
        layer.step([0.3, -0.7], &mut h, &mut c, &mut g);
        let s = |v: f64| 1.0 / (1.0 + (-v).exp());
        let pre = |r: usize| {
            w_ih[2 * r] as f64 * 0.3 - w_ih[2 * r + 1] as f64 * 0.7
                + w_hh[r] as f64 * 0.5
                + b_ih[r] as f64
                + b_hh[r] as f64
        };
        let c1 = s(pre(1)) * -0.2 + s(pre(0)) * pre(2).tanh();
        assert!((c[0] - c1).abs() < 1e-7 && (h[0] - s(pre(3)) * c1.tanh()).abs() < 1e-7);
    }

    #[test]
    fn gate_blocks_are_i_f_g_o() {
        let rows = [Gate::I, Gate::F, Gate::G, Gate::O].map(|g| g.first_row(64));
        assert_eq!(rows, [0, 64, 128, 192]);
    }
}
