//! Fused element-wise LSTM cell ops for candle, with their backward passes.
//!
//! `g` = pre-activation gates [B, 4H] in the order i, f, g, o (PyTorch/candle layout).
//! * [`CellC`]: `(g, c_prev) ↦ c = σ(g_f)·c_prev + σ(g_i)·tanh(g_g)`;
//! * [`CellH`]: `(g, c) ↦ h = σ(g_o)·tanh(c)`.
//!
//! The forward passes are the FMUs' own state update ([`predictor_common::lstm_cell`], f32).

use candle_core::{CpuStorage, CustomOp2, Layout, Result, Shape, Tensor};
use predictor_common::lstm_cell::{next_c, next_h, sigmoid};

fn slice<'a>(s: &'a CpuStorage, l: &Layout, what: &str) -> Result<&'a [f32]> {
    let CpuStorage::F32(v) = s else {
        candle_core::bail!("lstm cell: {what}: expected f32 storage");
    };
    match l.contiguous_offsets() {
        Some((a, b)) => Ok(&v[a..b]),
        None => candle_core::bail!("lstm cell: {what}: expected a contiguous tensor"),
    }
}

fn dims(lg: &Layout, lc: &Layout) -> Result<(usize, usize)> {
    let (b, h4) = lg.shape().dims2()?;
    let (b2, h) = lc.shape().dims2()?;
    if b != b2 || h4 != 4 * h {
        candle_core::bail!("lstm cell: gates [{b}, {h4}] vs state [{b2}, {h}]");
    }
    Ok((b, h))
}

/// Forward pass of an element-wise cell op: `out[r, j] = f(gate row r, state[r, j], j)`.
fn forward(
    (s1, l1): (&CpuStorage, &Layout),
    (s2, l2): (&CpuStorage, &Layout),
    state: &str,
    f: impl Fn(&[f32], f32, usize) -> f32,
) -> Result<(CpuStorage, Shape)> {
    let (b, h) = dims(l1, l2)?;
    let (g, x) = (slice(s1, l1, "gates")?, slice(s2, l2, state)?);
    let out: Vec<f32> = g
        .chunks_exact(4 * h)
        .zip(x.chunks_exact(h))
        .take(b)
        .flat_map(|(gr, xr)| xr.iter().enumerate().map(move |(j, &xj)| (gr, xj, j)))
        .map(|(gr, xj, j)| f(gr, xj, j))
        .collect();
    Ok((CpuStorage::F32(out), Shape::from((b, h))))
}

/// The gradients of a cell op as tensors: gates [B, 4H] and state [B, H].
fn grads(
    dg: Vec<f32>,
    ds: Vec<f32>,
    (b, h): (usize, usize),
    like: &Tensor,
) -> Result<(Option<Tensor>, Option<Tensor>)> {
    Ok((
        Some(Tensor::from_vec(dg, (b, 4 * h), like.device())?),
        Some(Tensor::from_vec(ds, (b, h), like.device())?),
    ))
}

fn data(t: &Tensor) -> Result<Vec<f32>> {
    t.flatten_all()?.to_vec1::<f32>()
}

/// `c = σ(g_f)·c_prev + σ(g_i)·tanh(g_g)`.
pub struct CellC;

impl CustomOp2 for CellC {
    fn name(&self) -> &'static str {
        "lstm-cell-c"
    }
    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let h = l2.shape().dims2()?.1;
        forward((s1, l1), (s2, l2), "c_prev", |gr, c0, j| {
            next_c(gr[j], gr[h + j], gr[2 * h + j], c0)
        })
    }
    fn bwd(
        &self,
        g: &Tensor,
        c0: &Tensor,
        _res: &Tensor,
        dc: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>)> {
        let (b, h) = c0.dims2()?;
        let (gv, cv, dv) = (data(g)?, data(c0)?, data(dc)?);
        let mut dg = vec![0f32; b * 4 * h];
        let mut dc0 = vec![0f32; b * h];
        for r in 0..b {
            let gr = &gv[r * 4 * h..(r + 1) * 4 * h];
            let dgr = &mut dg[r * 4 * h..(r + 1) * 4 * h];
            for j in 0..h {
                let d = dv[r * h + j];
                let (si, sf, tg) = (sigmoid(gr[j]), sigmoid(gr[h + j]), gr[2 * h + j].tanh());
                dgr[j] = d * tg * si * (1.0 - si);
                dgr[h + j] = d * cv[r * h + j] * sf * (1.0 - sf);
                dgr[2 * h + j] = d * si * (1.0 - tg * tg);
                dc0[r * h + j] = d * sf;
            }
        }
        grads(dg, dc0, (b, h), g)
    }
}

/// `h = σ(g_o)·tanh(c)`.
pub struct CellH;

impl CustomOp2 for CellH {
    fn name(&self) -> &'static str {
        "lstm-cell-h"
    }
    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let h = l2.shape().dims2()?.1;
        forward((s1, l1), (s2, l2), "c", |gr, c, j| next_h(gr[3 * h + j], c))
    }
    fn bwd(
        &self,
        g: &Tensor,
        c: &Tensor,
        _res: &Tensor,
        dh: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>)> {
        let (b, h) = c.dims2()?;
        let (gv, cv, dv) = (data(g)?, data(c)?, data(dh)?);
        let mut dg = vec![0f32; b * 4 * h];
        let mut dc = vec![0f32; b * h];
        for r in 0..b {
            for j in 0..h {
                let d = dv[r * h + j];
                let so = sigmoid(gv[r * 4 * h + 3 * h + j]);
                let tc = cv[r * h + j].tanh();
                dg[r * 4 * h + 3 * h + j] = d * tc * so * (1.0 - so);
                dc[r * h + j] = d * so * (1.0 - tc * tc);
            }
        }
        grads(dg, dc, (b, h), g)
    }
}
