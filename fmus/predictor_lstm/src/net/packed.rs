//! The fast forward pass of [`LstmNet`], in f32 as PyTorch and candle compute it.
//!
//! [`Packed`] lays the recurrent weights out in blocks of 32 gate rows so that each block's 32
//! accumulators stay in SIMD registers across the products of a step; the cell update is
//! `cell_simd.rs`, four cells at a time ([`wide::f32x4`]). [`FastNet`] holds a network with its packed weights, built
//! once. The f64 [`LstmNet::step`] / [`LstmNet::head`] remain the reference (test
//! `fast_forward_agrees_with_the_f64_reference` in `net.rs`).

use super::cell_simd::cell_step;
use super::LstmNet;
use predictor_common::lstm_cell::Gate;
use std::sync::Arc;
use wide::f32x4;

/// Gate rows per register block of the recurrent product (8 × f32x4).
const BLOCK: usize = 32;

/// A network with its recurrent weights packed for the fast pass once, for a caller that runs
/// many predictions (the FMU); shared like the network (`Arc`), cheap to clone.
#[derive(Debug, Clone)]
pub struct FastNet {
    net: Arc<LstmNet>,
    /// `None` when the sizes do not fit the blocks (then the f64 reference runs).
    packed: Option<Arc<Packed>>,
}

impl FastNet {
    /// Pack `net`'s weights.
    pub fn new(net: Arc<LstmNet>) -> FastNet {
        let packed = Packed::new(&net).map(Arc::new);
        FastNet { net, packed }
    }

    /// The network.
    pub fn net(&self) -> &Arc<LstmNet> {
        &self.net
    }

    /// [`LstmNet::forward_normalised`] without the packing.
    pub fn forward_normalised(&self, x: &[[f64; 2]]) -> Vec<f64> {
        match &self.packed {
            Some(p) => p.forward(&self.net, x),
            None => self.net.forward_reference(x),
        }
    }

    /// [`LstmNet::predict_trajectory`] without the packing.
    pub fn predict_trajectory(&self, samples: &[[f64; 2]]) -> Vec<f64> {
        let mut y = self.forward_normalised(&self.net.normalised_window(samples));
        self.net.outputs_to_si(&mut y);
        y
    }
}

/// The weights of [`LstmNet`] in the layout of the fast forward pass: `w_hh` as
/// `[4H / 32][H][32]` (block-major, then the hidden unit, then 32 gate rows), the input weights
/// split by input, the two LSTM biases summed (64 K values for H = 64).
#[derive(Debug)]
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
                let (cn, hn) = cell_step(
                    z(Gate::I),
                    z(Gate::F),
                    z(Gate::G),
                    z(Gate::O),
                    lanes(&c[j..j + 4]),
                );
                c[j..j + 4].copy_from_slice(&cn.to_array());
                h[j..j + 4].copy_from_slice(&hn.to_array());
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
