//! The fast forward pass of [`LstmNet`], in f32 as PyTorch and candle compute it.
//!
//! [`Packed`] lays the recurrent weights out in blocks of 32 gate rows so that each block's 32
//! accumulators stay in SIMD registers across the products of a step; the cell update is
//! `cell_simd.rs`, four cells at a time ([`wide::f32x4`]). [`FastNet`] holds a network with
//! its packed weights, built once. The f64 [`LstmNet::step`] / [`LstmNet::head`] remain the
//! reference (test `fast_forward_agrees_with_the_f64_reference` in `net.rs`).

// Indexing here is in bounds by construction: packed weight blocks whose lengths are checked against hidden, fc and horizon when the set is read; the SIMD loops index inside those blocks.
#![allow(clippy::indexing_slicing)]

use super::cell_simd::cell_step;
use super::LstmNet;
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

/// Eight vectors: one block's 32 gate rows.
type Rows = [f32x4; BLOCK / 4];

/// The weights of [`LstmNet`] in the layout of the fast forward pass, as aligned vectors:
/// `w_hh` as `[4H / 32][H]` blocks of 32 gate rows (block-major, then the hidden unit), and per
/// block the summed LSTM biases and the two input columns (64 K values for H = 64).
#[derive(Debug)]
pub(crate) struct Packed {
    n: usize,
    whh: Vec<Rows>,
    /// Per block: b_ih + b_hh, then `w_ih`'s columns for heave and for pitch.
    init: Vec<[Rows; 3]>,
}

impl Packed {
    /// `None` when 4H is not a multiple of the block or a tensor has the wrong length (then
    /// the reference path runs).
    pub(crate) fn new(net: &LstmNet) -> Option<Packed> {
        let n = net.hidden;
        let g4 = 4 * n;
        if n == 0 || g4 % BLOCK != 0 || n % 4 != 0 {
            return None;
        }
        if net.w_hh.len() != g4 * n
            || net.w_ih.len() != 2 * g4
            || net.b_ih.len() != g4
            || net.b_hh.len() != g4
        {
            return None;
        }
        // The 32 values v(r) of one block's rows r = 32·b … 32·b + 31.
        let rows = |b: usize, v: &dyn Fn(usize) -> f32| -> Rows {
            std::array::from_fn(|k| f32x4::from(std::array::from_fn(|l| v(b * BLOCK + 4 * k + l))))
        };
        let blocks = g4 / BLOCK;
        let whh = (0..blocks)
            .flat_map(|b| (0..n).map(move |j| (b, j)))
            .map(|(b, j)| rows(b, &|r| net.w_hh[r * n + j]))
            .collect();
        let init = (0..blocks)
            .map(|b| {
                [
                    rows(b, &|r| net.b_ih[r] + net.b_hh[r]),
                    rows(b, &|r| net.w_ih[2 * r]),
                    rows(b, &|r| net.w_ih[2 * r + 1]),
                ]
            })
            .collect();
        Some(Packed { n, whh, init })
    }

    pub(crate) fn forward(&self, net: &LstmNet, x: &[[f64; 2]]) -> Vec<f64> {
        let mut h = vec![0.0f32; self.n];
        let mut c = vec![f32x4::ZERO; self.n / 4];
        let mut gates = vec![f32x4::ZERO; self.n];
        for s in x {
            self.gates(*s, &h, &mut gates);
            cells(&gates, &mut c, &mut h);
        }
        let a1 = dense32(&net.fc1_w, &net.fc1_b, &h, true);
        let a2 = dense32(&net.fc2_w, &net.fc2_b, &a1, true);
        dense32(&net.fc3_w, &net.fc3_b, &a2, false)
            .into_iter()
            .map(f64::from)
            .collect()
    }

    /// The 4H gate pre-activations (b_ih + b_hh + W_ih·x) + W_hh·h as 4H/4 vectors, one block
    /// of 32 rows at a time, its accumulators in registers; two hidden units per iteration,
    /// added in order (the sum is that of one unit per iteration).
    fn gates(&self, x: [f64; 2], h: &[f32], out: &mut [f32x4]) {
        let (x0, x1) = (f32x4::splat(x[0] as f32), f32x4::splat(x[1] as f32));
        let blocks = self.init.iter().zip(self.whh.chunks_exact(self.n));
        for (([bias, w0, w1], cols), out) in blocks.zip(out.chunks_exact_mut(BLOCK / 4)) {
            let mut acc: Rows = std::array::from_fn(|k| bias[k] + w0[k] * x0 + w1[k] * x1);
            for (pair, hp) in cols.chunks_exact(2).zip(h.chunks_exact(2)) {
                let (ha, hb) = (f32x4::splat(hp[0]), f32x4::splat(hp[1]));
                for (k, a) in acc.iter_mut().enumerate() {
                    *a += pair[0][k] * ha;
                    *a += pair[1][k] * hb;
                }
            }
            out.copy_from_slice(&acc);
        }
    }
}

/// The cell update of all H cells from the gate pre-activations (four blocks of H/4 vectors,
/// in the order i, f, g, o): `c` (H/4 vectors) and `h` (H values) in place.
fn cells(gates: &[f32x4], c: &mut [f32x4], h: &mut [f32]) {
    let mut q = gates.chunks_exact(c.len().max(1));
    let (Some(zi), Some(zf), Some(zg), Some(zo)) = (q.next(), q.next(), q.next(), q.next()) else {
        return;
    };
    let state = c.iter_mut().zip(h.chunks_exact_mut(4));
    for ((c, h), ((i, f), (g, o))) in state.zip(zi.iter().zip(zf).zip(zg.iter().zip(zo))) {
        let (cn, hn) = cell_step(*i, *f, *g, *o, *c);
        *c = cn;
        h.copy_from_slice(&hn.to_array());
    }
}

/// Dense layer in f32, eight accumulators per row (two vectors, x converted once):
/// `y = W·x + b`, optionally ReLU.
fn dense32(w: &[f32], b: &[f32], x: &[f32], relu: bool) -> Vec<f32> {
    let xc = x.chunks_exact(8);
    let xr = xc.remainder();
    let xv: Vec<[f32x4; 2]> = xc.map(|x8| [quad(&x8[..4]), quad(&x8[4..])]).collect();
    b.iter()
        .zip(w.chunks_exact(x.len().max(1)))
        .map(|(bv, row)| {
            let wc = row.chunks_exact(8);
            let wr = wc.remainder();
            let (mut lo, mut hi) = (f32x4::ZERO, f32x4::ZERO);
            for (w8, [x_lo, x_hi]) in wc.zip(&xv) {
                lo += quad(&w8[..4]) * *x_lo;
                hi += quad(&w8[4..]) * *x_hi;
            }
            let [s0, s1, s2, s3] = (lo + hi).to_array();
            let mut acc = *bv + ((s0 + s1) + (s2 + s3));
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

/// Four consecutive values as one vector (`v.len() == 4`, else zeros).
#[inline(always)]
fn quad(v: &[f32]) -> f32x4 {
    <[f32; 4]>::try_from(v).map_or(f32x4::ZERO, f32x4::from)
}
