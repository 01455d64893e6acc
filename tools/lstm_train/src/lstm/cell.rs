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
        let (b, h) = dims(l1, l2)?;
        let (g, c0) = (slice(s1, l1, "gates")?, slice(s2, l2, "c_prev")?);
        let mut out = vec![0f32; b * h];
        for r in 0..b {
            let gr = &g[r * 4 * h..(r + 1) * 4 * h];
            for j in 0..h {
                out[r * h + j] = next_c(gr[j], gr[h + j], gr[2 * h + j], c0[r * h + j]);
            }
        }
        Ok((CpuStorage::F32(out), Shape::from((b, h))))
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
        Ok((
            Some(Tensor::from_vec(dg, (b, 4 * h), g.device())?),
            Some(Tensor::from_vec(dc0, (b, h), g.device())?),
        ))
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
        let (b, h) = dims(l1, l2)?;
        let (g, c) = (slice(s1, l1, "gates")?, slice(s2, l2, "c")?);
        let mut out = vec![0f32; b * h];
        for r in 0..b {
            for j in 0..h {
                out[r * h + j] = next_h(g[r * 4 * h + 3 * h + j], c[r * h + j]);
            }
        }
        Ok((CpuStorage::F32(out), Shape::from((b, h))))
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
        Ok((
            Some(Tensor::from_vec(dg, (b, 4 * h), g.device())?),
            Some(Tensor::from_vec(dc, (b, h), g.device())?),
        ))
    }
}
