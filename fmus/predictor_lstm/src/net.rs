//! The LSTM network's weights (safetensors) and its forward pass (Eq. 20 + three FC layers).
//!
//! Tensors (F16 or F32, PyTorch/candle-nn names and layouts, row-major `[out, in]`; the shipped
//! file stores F16 to stay under 1 MB, the FC 512 x 512 layer alone being 1 MB in F32):
//!
//! | name | shape |
//! |---|---|
//! | `lstm.weight_ih_l0` | [4H, 2] |
//! | `lstm.weight_hh_l0` | [4H, H] |
//! | `lstm.bias_ih_l0`, `lstm.bias_hh_l0` | [4H] |
//! | `fc1.weight`, `fc1.bias` | [F, H], [F] |
//! | `fc2.weight`, `fc2.bias` | [F, F], [F] |
//! | `fc3.weight`, `fc3.bias` | [2m, F], [2m] |
//! | `norm.scale` | [2] (heave [m], pitch [rad] divisors) |
//!
//! Metadata (`__metadata__`, strings): `format` = `predictor_lstm/1`, `hidden` (H), `fc` (F),
//! `window` (n), `horizon_steps` (m), `dt_s`, plus free-text `trained_by`, `training`.
//! Gate order in the 4H rows: i, f, g, o. Weights are held as f32 (F16 widened exactly);
//! dot products accumulate in f64.

use predictor_common::weights::WeightsFile;
use safetensors::Dtype;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;
use wide::{f32x4, CmpLt};

pub use predictor_common::weights::{WeightsError, MAX_SIZE};

/// Format tag in the metadata.
pub const FORMAT: &str = "predictor_lstm/1";

/// The network and its metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LstmNet {
    pub hidden: usize,
    pub fc: usize,
    pub window: usize,
    pub horizon_steps: usize,
    pub dt_s: f64,
    /// Input/output divisors: heave [m], pitch [rad].
    pub scale: [f64; 2],
    pub trained_by: String,
    pub training: String,
    pub w_ih: Vec<f32>,
    pub w_hh: Vec<f32>,
    pub b_ih: Vec<f32>,
    pub b_hh: Vec<f32>,
    pub fc1_w: Vec<f32>,
    pub fc1_b: Vec<f32>,
    pub fc2_w: Vec<f32>,
    pub fc2_b: Vec<f32>,
    pub fc3_w: Vec<f32>,
    pub fc3_b: Vec<f32>,
}

/// (name, shape, data) of one tensor.
pub type NamedTensor = (String, Vec<usize>, Vec<f32>);

impl LstmNet {
    /// Read and validate a weights file.
    pub fn from_file(path: &Path) -> Result<Self, WeightsError> {
        let bytes = predictor_common::weights::read(path)?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }

    /// Parse and validate; `file` names the source in messages.
    pub fn from_bytes(bytes: &[u8], file: &str) -> Result<Self, WeightsError> {
        let w = WeightsFile::parse(bytes, file, FORMAT)?;
        let dt_s = w.dt_s()?;
        let hidden = w.size("hidden")?;
        let fc = w.size("fc")?;
        let window = w.size("window")?;
        let horizon_steps = w.size("horizon_steps")?;
        let get = |name: &str, shape: &[usize]| w.tensor(name, shape);
        let (h4, m2) = (4 * hidden, 2 * horizon_steps);
        let scale = w.scale()?;
        Ok(LstmNet {
            hidden,
            fc,
            window,
            horizon_steps,
            dt_s,
            scale: [scale[0] as f64, scale[1] as f64],
            trained_by: w.text("trained_by"),
            training: w.text("training"),
            w_ih: get("lstm.weight_ih_l0", &[h4, 2])?,
            w_hh: get("lstm.weight_hh_l0", &[h4, hidden])?,
            b_ih: get("lstm.bias_ih_l0", &[h4])?,
            b_hh: get("lstm.bias_hh_l0", &[h4])?,
            fc1_w: get("fc1.weight", &[fc, hidden])?,
            fc1_b: get("fc1.bias", &[fc])?,
            fc2_w: get("fc2.weight", &[fc, fc])?,
            fc2_b: get("fc2.bias", &[fc])?,
            fc3_w: get("fc3.weight", &[m2, fc])?,
            fc3_b: get("fc3.bias", &[m2])?,
        })
    }

    /// All tensors with their names and shapes (the file's content).
    pub fn to_tensors(&self) -> Vec<NamedTensor> {
        let (h, f, h4, m2) = (
            self.hidden,
            self.fc,
            4 * self.hidden,
            2 * self.horizon_steps,
        );
        vec![
            ("lstm.weight_ih_l0".into(), vec![h4, 2], self.w_ih.clone()),
            ("lstm.weight_hh_l0".into(), vec![h4, h], self.w_hh.clone()),
            ("lstm.bias_ih_l0".into(), vec![h4], self.b_ih.clone()),
            ("lstm.bias_hh_l0".into(), vec![h4], self.b_hh.clone()),
            ("fc1.weight".into(), vec![f, h], self.fc1_w.clone()),
            ("fc1.bias".into(), vec![f], self.fc1_b.clone()),
            ("fc2.weight".into(), vec![f, f], self.fc2_w.clone()),
            ("fc2.bias".into(), vec![f], self.fc2_b.clone()),
            ("fc3.weight".into(), vec![m2, f], self.fc3_w.clone()),
            ("fc3.bias".into(), vec![m2], self.fc3_b.clone()),
            (
                "norm.scale".into(),
                vec![2],
                vec![self.scale[0] as f32, self.scale[1] as f32],
            ),
        ]
    }

    /// The metadata strings.
    pub fn metadata(&self) -> HashMap<String, String> {
        let mut m = HashMap::new();
        m.insert("format".into(), FORMAT.into());
        m.insert("hidden".into(), self.hidden.to_string());
        m.insert("fc".into(), self.fc.to_string());
        m.insert("window".into(), self.window.to_string());
        m.insert("horizon_steps".into(), self.horizon_steps.to_string());
        m.insert("dt_s".into(), self.dt_s.to_string());
        m.insert("trained_by".into(), self.trained_by.clone());
        m.insert("training".into(), self.training.clone());
        m
    }

    /// One LSTM step (Eq. 20) on normalised input `x`, updating `h`, `c` in place.
    /// `gates` is scratch of length 4H.
    pub fn step(&self, x: [f64; 2], h: &mut [f64], c: &mut [f64], gates: &mut [f64]) {
        let n = self.hidden;
        for ((g, row), r) in gates.iter_mut().zip(self.w_hh.chunks_exact(n)).zip(0..) {
            let mut acc = self.b_ih[r] as f64 + self.b_hh[r] as f64;
            acc += self.w_ih[2 * r] as f64 * x[0] + self.w_ih[2 * r + 1] as f64 * x[1];
            *g = acc + dot(row, h);
        }
        let sig = |v: f64| 1.0 / (1.0 + (-v).exp());
        for j in 0..n {
            let i = sig(gates[j]);
            let f = sig(gates[n + j]);
            let g = gates[2 * n + j].tanh();
            let o = sig(gates[3 * n + j]);
            c[j] = f * c[j] + i * g;
            h[j] = o * c[j].tanh();
        }
    }

    /// The FC head on a final hidden state: 2m normalised outputs.
    pub fn head(&self, h: &[f64]) -> Vec<f64> {
        let dense = |w: &[f32], b: &[f32], x: &[f64], relu: bool| -> Vec<f64> {
            b.iter()
                .zip(w.chunks_exact(x.len()))
                .map(|(bv, row)| {
                    let acc = *bv as f64 + dot(row, x);
                    if relu {
                        acc.max(0.0)
                    } else {
                        acc
                    }
                })
                .collect()
        };
        let a1 = dense(&self.fc1_w, &self.fc1_b, h, true);
        let a2 = dense(&self.fc2_w, &self.fc2_b, &a1, true);
        dense(&self.fc3_w, &self.fc3_b, &a2, false)
    }

    /// Forward pass on a normalised window (oldest first, any length): 2m normalised outputs.
    ///
    /// The fast path, in f32 as PyTorch and candle compute it: [`Packed`] lays the recurrent
    /// weights out in blocks of 32 gate rows so that each block's 32 accumulators stay in
    /// SIMD registers across the 64 products of a step, and the gate nonlinearities run four
    /// lanes at a time ([`wide::f32x4`], whose `exp` is a branch-free polynomial). The f64
    /// [`LstmNet::step`] / [`LstmNet::head`] remain the reference (test
    /// `fast_forward_agrees_with_the_f64_reference`).
    pub fn forward_normalised(&self, x: &[[f64; 2]]) -> Vec<f64> {
        match Packed::new(self) {
            Some(p) => p.forward(self, x),
            None => self.forward_reference(x),
        }
    }

    /// The f64 reference forward pass ([`LstmNet::step`] then [`LstmNet::head`]).
    pub fn forward_reference(&self, x: &[[f64; 2]]) -> Vec<f64> {
        let mut h = vec![0.0; self.hidden];
        let mut c = vec![0.0; self.hidden];
        let mut gates = vec![0.0; 4 * self.hidden];
        for s in x {
            self.step(*s, &mut h, &mut c, &mut gates);
        }
        self.head(&h)
    }

    /// Predicted trajectory in SI units from the newest `window` samples of `samples`
    /// (oldest first): heave at t+dt…t+m·dt [m] then pitch [rad].
    pub fn predict_trajectory(&self, samples: &[[f64; 2]]) -> Vec<f64> {
        let start = samples.len().saturating_sub(self.window);
        let x: Vec<[f64; 2]> = samples[start..]
            .iter()
            .map(|s| [s[0] / self.scale[0], s[1] / self.scale[1]])
            .collect();
        let mut y = self.forward_normalised(&x);
        let m = self.horizon_steps;
        for (k, v) in y.iter_mut().enumerate() {
            *v *= if k < m { self.scale[0] } else { self.scale[1] };
        }
        y
    }
}

/// Gate rows per register block of the recurrent product (8 × f32x4).
const BLOCK: usize = 32;

/// The weights of [`LstmNet`] in the layout of the fast forward pass: `w_hh` as
/// `[4H / 32][H][32]` (block-major, then the hidden unit, then 32 gate rows), the input weights
/// split by input, the two LSTM biases summed. Built per forward call (64 K values for H = 64,
/// a few µs against the pass's 250 recurrent steps).
struct Packed {
    n: usize,
    whh: Vec<f32>,
    wi0: Vec<f32>,
    wi1: Vec<f32>,
    bias: Vec<f32>,
}

impl Packed {
    /// `None` when 4H is not a multiple of the block (then the reference path runs).
    fn new(net: &LstmNet) -> Option<Packed> {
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

    fn forward(&self, net: &LstmNet, x: &[[f64; 2]]) -> Vec<f64> {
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
                let i = sigmoid(lanes(&gates[j..j + 4]));
                let f = sigmoid(lanes(&gates[n + j..n + j + 4]));
                let g = tanh(lanes(&gates[2 * n + j..2 * n + j + 4]));
                let o = sigmoid(lanes(&gates[3 * n + j..3 * n + j + 4]));
                let cn = f * lanes(&c[j..j + 4]) + i * g;
                c[j..j + 4].copy_from_slice(&cn.to_array());
                h[j..j + 4].copy_from_slice(&(o * tanh(cn)).to_array());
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
    let p = (((f32x4::splat(-5.704_988_7e-3) * s + f32x4::splat(2.063_908_9e-2)) * s
        - f32x4::splat(5.373_971_6e-2))
        * s
        + f32x4::splat(1.333_144_2e-1))
        * s
        - f32x4::splat(3.333_328_2e-1);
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

/// Dot product of f32 weights and f64 activations, accumulated in f64 in 8 independent lanes
/// (so that the compiler vectorises it), summed pairwise at the end. `w.len() == x.len()`.
fn dot(w: &[f32], x: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let (wc, xc) = (w.chunks_exact(8), x.chunks_exact(8));
    let (wr, xr) = (wc.remainder(), xc.remainder());
    for (w8, x8) in wc.zip(xc) {
        for k in 0..8 {
            lanes[k] += w8[k] as f64 * x8[k];
        }
    }
    let mut tail = 0.0;
    for (a, b) in wr.iter().zip(xr) {
        tail += *a as f64 * b;
    }
    ((lanes[0] + lanes[4]) + (lanes[1] + lanes[5]))
        + ((lanes[2] + lanes[6]) + (lanes[3] + lanes[7]))
        + tail
}

/// Serialise tensors and metadata to safetensors bytes, storing every tensor as `dtype`
/// (`Dtype::F32`, or `Dtype::F16` rounded to nearest even).
pub fn serialize(
    tensors: &[NamedTensor],
    metadata: &HashMap<String, String>,
    dtype: Dtype,
) -> Result<Vec<u8>, WeightsError> {
    let bytes: Vec<(String, Vec<usize>, Vec<u8>)> = tensors
        .iter()
        .map(|(n, s, d)| {
            let raw: Vec<u8> = match dtype {
                Dtype::F32 => d.iter().flat_map(|v| v.to_le_bytes()).collect(),
                Dtype::F16 => d
                    .iter()
                    .flat_map(|v| f32_to_f16(*v).to_le_bytes())
                    .collect(),
                other => {
                    return Err(WeightsError(format!(
                        "tensor '{n}': cannot store as {other:?} (F16 or F32)"
                    )))
                }
            };
            Ok((n.clone(), s.clone(), raw))
        })
        .collect::<Result<_, _>>()?;
    let views: Vec<(String, safetensors::tensor::TensorView<'_>)> = bytes
        .iter()
        .map(|(n, s, d)| {
            safetensors::tensor::TensorView::new(dtype, s.clone(), d)
                .map(|v| (n.clone(), v))
                .map_err(|e| WeightsError(format!("tensor '{n}': {e}")))
        })
        .collect::<Result<_, _>>()?;
    safetensors::serialize(views, Some(metadata.clone()))
        .map_err(|e| WeightsError(format!("serialise: {e}")))
}

/// IEEE 754 binary16 bits to f32 (exact: every f16 value is an f32 value); the `half` crate.
pub fn f16_to_f32(bits: u16) -> f32 {
    half::f16::from_bits(bits).to_f32()
}

/// f32 to IEEE 754 binary16 bits, rounded to nearest, ties to even (overflow to infinity);
/// the `half` crate.
pub fn f32_to_f16(x: f32) -> u16 {
    half::f16::from_f32(x).to_bits()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A safetensors file with no tensors and the given metadata (JSON object body).
    fn meta_only(meta: &str) -> Vec<u8> {
        let mut h = format!("{{\"__metadata__\":{{{meta}}}}}");
        while h.len() % 8 != 0 {
            h.push(' ');
        }
        let mut b = (h.len() as u64).to_le_bytes().to_vec();
        b.extend_from_slice(h.as_bytes());
        b
    }

    /// Fuzz regression (resource_readers target): `dt_s = "inf"` was accepted, and a huge
    /// `hidden` / `window` reached `4 * hidden` (overflow) and the FMU's history allocation.
    #[test]
    fn fuzz_infinite_dt_and_huge_sizes_are_refused() {
        let base = |dt: &str, hidden: &str, window: &str| {
            meta_only(&format!(
                "\"format\":\"{FORMAT}\",\"hidden\":\"{hidden}\",\"fc\":\"4\",\"window\":\"{window}\",\"horizon_steps\":\"50\",\"dt_s\":\"{dt}\""
            ))
        };
        let e = LstmNet::from_bytes(&base("inf", "3", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("w.safetensors") && e.contains("dt_s"), "{e}");
        let e = LstmNet::from_bytes(&base("0.1", "18446744073709551615", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("'hidden'") && e.contains("at most"), "{e}");
        let e = LstmNet::from_bytes(&base("0.1", "3", "4611686018427387904"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("'window'") && e.contains("at most"), "{e}");
        // Within the bounds the next problem is reported (no tensors here).
        let e = LstmNet::from_bytes(&base("0.1", "3", "30"), "w.safetensors")
            .unwrap_err()
            .0;
        assert!(e.contains("missing"), "{e}");
    }

    /// A network with deterministic pseudo-random weights of roughly trained magnitude.
    fn random_net(hidden: usize, fc: usize, m: usize) -> LstmNet {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut r = |scale: f32, k: usize| -> Vec<f32> {
            (0..k)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 2.0 * scale
                })
                .collect()
        };
        let h4 = 4 * hidden;
        let sh = 1.0 / (hidden as f32).sqrt();
        let sf = 1.0 / (fc as f32).sqrt();
        LstmNet {
            hidden,
            fc,
            window: 250,
            horizon_steps: m,
            dt_s: 0.1,
            scale: [1.0, 0.05],
            trained_by: String::new(),
            training: String::new(),
            w_ih: r(1.0, h4 * 2),
            w_hh: r(sh, h4 * hidden),
            b_ih: r(0.5, h4),
            b_hh: r(0.5, h4),
            fc1_w: r(sh, fc * hidden),
            fc1_b: r(0.1, fc),
            fc2_w: r(sf, fc * fc),
            fc2_b: r(0.1, fc),
            fc3_w: r(sf, 2 * m * fc),
            fc3_b: r(0.1, 2 * m),
        }
    }

    #[test]
    fn fast_forward_agrees_with_the_f64_reference() {
        for (hidden, fc) in [(64, 512), (8, 16), (3, 4)] {
            let net = random_net(hidden, fc, 50);
            let x: Vec<[f64; 2]> = (0..250)
                .map(|k| {
                    let t = k as f64 * 0.1;
                    [1.5 * (0.52 * t).sin(), 0.8 * (0.31 * t + 1.0).cos()]
                })
                .collect();
            let fast = net.forward_normalised(&x);
            let reference = net.forward_reference(&x);
            let big = reference.iter().fold(0f64, |a, v| a.max(v.abs()));
            assert!(big > 1e-3, "degenerate test network");
            for (k, (a, b)) in fast.iter().zip(&reference).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-5 * big,
                    "H {hidden}: output {k}: fast {a} vs reference {b} (max {big})"
                );
            }
        }
    }

    #[test]
    fn f16_round_trip_and_rounding() {
        // Every f16 bit pattern (but NaNs) survives f16 -> f32 -> f16.
        for bits in 0..=u16::MAX {
            let x = f16_to_f32(bits);
            if !x.is_nan() {
                assert_eq!(f32_to_f16(x), bits, "bits {bits:#06x} -> {x}");
            }
        }
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x0001), f32::powi(2.0, -24));
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        // Ties to even: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10.
        assert_eq!(f32_to_f16(1.0 + f32::powi(2.0, -11)), 0x3c00);
        assert_eq!(f32_to_f16(1.0 + 3.0 * f32::powi(2.0, -11)), 0x3c02);
        assert_eq!(f32_to_f16(1e6), 0x7c00);
        assert_eq!(f32_to_f16(1e-9), 0);
        // Relative error of rounding <= 2^-11 for normal values.
        for x in [0.1f32, -0.337, 2.71, 1234.5, 7.0e-5] {
            let y = f16_to_f32(f32_to_f16(x));
            assert!(((y - x) / x).abs() <= f32::powi(2.0, -11), "{x} -> {y}");
        }
    }
}
