//! The fast forward pass of [`LstmNet`], in f32 as PyTorch and candle compute it.
//!
//! [`Packed`] lays the recurrent weights out in blocks of 32 gate rows so that each block's 32
//! accumulators stay in SIMD registers across the products of a step; the cell update is
//! [`predictor_common::lstm_cell`]'s, four lanes at a time ([`wide::f32x4`]) with a clamped
//! logistic and a polynomial tanh of its own (`f32x4::exp` is a branch-free polynomial). The
//! f64 [`LstmNet::step`] / [`LstmNet::head`] remain the reference (test
//! `fast_forward_agrees_with_the_f64_reference` in `net.rs`).

use super::LstmNet;
use predictor_common::lstm_cell::{next_c_with, next_h_with, Gate};
use wide::{f32x4, CmpLt};

/// Gate rows per register block of the recurrent product (8 × f32x4).
const BLOCK: usize = 32;

/// The weights of [`LstmNet`] in the layout of the fast forward pass: `w_hh` as
/// `[4H / 32][H][32]` (block-major, then the hidden unit, then 32 gate rows), the input weights
/// split by input, the two LSTM biases summed. Built per forward call (64 K values for H = 64,
/// a few µs against the pass's 250 recurrent steps).
pub(crate) struct Packed {
    n: usize,
    whh: Vec<f32>,
    wi0: Vec<f32>,
    wi1: Vec<f32>,
    bias: Vec<f32>,
}

impl Packed {
    /// `None` when 4H is not a multiple of the block (then the reference path runs).
    pub(crate) fn new(net: &LstmNet) -> Option<Packed> {
        let n = net.hidden;
        let g4 = 4 * n;
        if n == 0 || g4 % BLOCK != 0 || n % 4 != 0 {
            return None;
        }
        if net.w_hh.len() != g4 * n || net.w_ih.len() != 2 * g4 {
            return None;
        }
        let mut whh = vec![0.0f32; g4 * n];
        for b in 0..g4 / BLOCK {
            for j in 0..n {
                for k in 0..BLOCK {
                    whh[(b * n + j) * BLOCK + k] = net.w_hh[(b * BLOCK + k) * n + j];
                }
            }
        }
        Some(Packed {
            n,
            whh,
            wi0: (0..g4).map(|r| net.w_ih[2 * r]).collect(),
            wi1: (0..g4).map(|r| net.w_ih[2 * r + 1]).collect(),
            bias: net.b_ih.iter().zip(&net.b_hh).map(|(a, b)| a + b).collect(),
        })
    }

    pub(crate) fn forward(&self, net: &LstmNet, x: &[[f64; 2]]) -> Vec<f64> {
        let n = self.n;
        let g4 = 4 * n;
        let mut h = vec![0.0f32; n];
        let mut c = vec![0.0f32; n];
        let mut gates = vec![0.0f32; g4];
        for s in x {
            let (x0, x1) = (s[0] as f32, s[1] as f32);
            for (b, out) in gates.chunks_exact_mut(BLOCK).enumerate() {
                let r0 = b * BLOCK;
                let mut acc = [f32x4::ZERO; BLOCK / 4];
                for (k, a) in acc.iter_mut().enumerate() {
                    let r = r0 + 4 * k;
                    *a = lanes(&self.bias[r..r + 4])
                        + lanes(&self.wi0[r..r + 4]) * f32x4::splat(x0)
                        + lanes(&self.wi1[r..r + 4]) * f32x4::splat(x1);
                }
                let w = &self.whh[b * n * BLOCK..(b + 1) * n * BLOCK];
                for (col, &hj) in w.chunks_exact(BLOCK).zip(&h) {
                    let hv = f32x4::splat(hj);
                    for (k, a) in acc.iter_mut().enumerate() {
                        *a += lanes(&col[4 * k..4 * k + 4]) * hv;
                    }
                }
                for (k, a) in acc.iter().enumerate() {
                    out[4 * k..4 * k + 4].copy_from_slice(&a.to_array());
                }
            }
            for j in (0..n).step_by(4) {
                let z = |q: Gate| {
                    let r = q.first_row(n) + j;
                    lanes(&gates[r..r + 4])
                };
                let cn = next_c_with(
                    z(Gate::I),
                    z(Gate::F),
                    z(Gate::G),
                    lanes(&c[j..j + 4]),
                    sigmoid,
                    tanh,
                );
                c[j..j + 4].copy_from_slice(&cn.to_array());
                h[j..j + 4].copy_from_slice(&next_h_with(z(Gate::O), cn, sigmoid, tanh).to_array());
            }
        }
        let a1 = dense32(&net.fc1_w, &net.fc1_b, &h, true);
        let a2 = dense32(&net.fc2_w, &net.fc2_b, &a1, true);
        dense32(&net.fc3_w, &net.fc3_b, &a2, false)
            .into_iter()
            .map(f64::from)
            .collect()
    }
}

/// Four consecutive values as one vector (`v.len() == 4`).
#[inline(always)]
fn lanes(v: &[f32]) -> f32x4 {
    let mut a = [0.0f32; 4];
    a.copy_from_slice(v);
    f32x4::from(a)
}

/// Logistic function; the argument is clamped to ±40 (beyond, the f32 result is 0 or 1
/// already), inside the range of `f32x4::exp`.
#[inline(always)]
fn sigmoid(v: f32x4) -> f32x4 {
    let v = v.max(f32x4::splat(-40.0)).min(f32x4::splat(40.0));
    f32x4::ONE / (f32x4::ONE + (-v).exp())
}

/// tanh with a small relative error everywhere: for |v| < 0.625 the odd polynomial
/// v + v·s·P(s), s = v², of the Cephes `tanhf` (relative error about 1e-7), beyond it
/// 2·σ(2v) − 1. The polynomial matters near 0, where 2·σ(2v) − 1 cancels to an absolute error
/// of a few ulps of 1: a network run in its near-linear range (the fitted weight sets) would
/// see that as a large relative error of every hidden state.
#[inline(always)]
fn tanh(v: f32x4) -> f32x4 {
    let two = f32x4::splat(2.0);
    let large = two * sigmoid(two * v) - f32x4::ONE;
    let s = v * v;
    let p = (((f32x4::splat(-5.704_988_7e-3) * s + f32x4::splat(2.063_909e-2)) * s
        - f32x4::splat(5.373_971_6e-2))
        * s
        + f32x4::splat(1.333_144_2e-1))
        * s
        - f32x4::splat(3.333_328e-1);
    let small = p * s * v + v;
    v.abs().cmp_lt(f32x4::splat(0.625)).blend(small, large)
}

/// Dense layer in f32, eight accumulators per row (vectorised by the compiler):
/// `y = W·x + b`, optionally ReLU.
fn dense32(w: &[f32], b: &[f32], x: &[f32], relu: bool) -> Vec<f32> {
    b.iter()
        .zip(w.chunks_exact(x.len().max(1)))
        .map(|(bv, row)| {
            let mut lanes = [0.0f32; 8];
            let (wc, xc) = (row.chunks_exact(8), x.chunks_exact(8));
            let (wr, xr) = (wc.remainder(), xc.remainder());
            for (w8, x8) in wc.zip(xc) {
                for k in 0..8 {
                    lanes[k] += w8[k] * x8[k];
                }
            }
            let mut acc = *bv
                + (((lanes[0] + lanes[4]) + (lanes[1] + lanes[5]))
                    + ((lanes[2] + lanes[6]) + (lanes[3] + lanes[7])));
            for (a, v) in wr.iter().zip(xr) {
                acc += a * v;
            }
            if relu {
                acc.max(0.0)
            } else {
                acc
            }
        })
        .collect()
}
