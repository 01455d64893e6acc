//! The windowed network in candle ([`CandleNet`]): the same tensors as the FMU's [`LstmNet`],
//! PyTorch's default initialisation from a seeded generator, the forward pass with the fused cell
//! ops of [`super::cell`].

use super::cell;
use super::config::TrainConfig;
use crate::data::DT_S;
use anyhow::Result;
use candle_core::{DType, Device, Tensor, Var};
use predictor_common::lstm_core::LstmCore;
use predictor_lstm::LstmNet;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The candle side of the network: the same tensors as [`LstmNet`].
pub struct CandleNet {
    pub hidden: usize,
    pub w_ih: Var,
    pub w_hh: Var,
    pub b_ih: Var,
    pub b_hh: Var,
    pub fc1_w: Var,
    pub fc1_b: Var,
    pub fc2_w: Var,
    pub fc2_b: Var,
    pub fc3_w: Var,
    pub fc3_b: Var,
}

fn uniform(rng: &mut ChaCha8Rng, shape: &[usize], bound: f64, dev: &Device) -> Result<Var> {
    let n: usize = shape.iter().product();
    let v: Vec<f32> = (0..n)
        .map(|_| rng.gen_range(-bound..bound) as f32)
        .collect();
    Ok(Var::from_tensor(&Tensor::from_vec(v, shape, dev)?)?)
}

impl CandleNet {
    /// PyTorch default initialisation from `ChaCha8Rng(seed)`.
    pub fn init(cfg: &TrainConfig, dev: &Device) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let (h, f, m2) = (cfg.hidden, cfg.fc, 2 * cfg.horizon_steps);
        let kh = 1.0 / (h as f64).sqrt();
        let kf = 1.0 / (f as f64).sqrt();
        Ok(CandleNet {
            hidden: h,
            w_ih: uniform(&mut rng, &[4 * h, 2], kh, dev)?,
            w_hh: uniform(&mut rng, &[4 * h, h], kh, dev)?,
            b_ih: uniform(&mut rng, &[4 * h], kh, dev)?,
            b_hh: uniform(&mut rng, &[4 * h], kh, dev)?,
            fc1_w: uniform(&mut rng, &[f, h], kh, dev)?,
            fc1_b: uniform(&mut rng, &[f], kh, dev)?,
            fc2_w: uniform(&mut rng, &[f, f], kf, dev)?,
            fc2_b: uniform(&mut rng, &[f], kf, dev)?,
            fc3_w: uniform(&mut rng, &[m2, f], kf, dev)?,
            fc3_b: uniform(&mut rng, &[m2], kf, dev)?,
        })
    }

    /// From the FMU's weights (for the pin test and for evaluation).
    pub fn from_net(n: &LstmNet, dev: &Device) -> Result<Self> {
        let t = |v: &[f32], shape: &[usize]| -> Result<Var> {
            Ok(Var::from_tensor(&Tensor::from_vec(
                v.to_vec(),
                shape,
                dev,
            )?)?)
        };
        let (h, f, m2) = (n.hidden, n.fc, 2 * n.horizon_steps);
        Ok(CandleNet {
            hidden: h,
            w_ih: t(&n.w_ih, &[4 * h, 2])?,
            w_hh: t(&n.w_hh, &[4 * h, h])?,
            b_ih: t(&n.b_ih, &[4 * h])?,
            b_hh: t(&n.b_hh, &[4 * h])?,
            fc1_w: t(&n.fc1_w, &[f, h])?,
            fc1_b: t(&n.fc1_b, &[f])?,
            fc2_w: t(&n.fc2_w, &[f, f])?,
            fc2_b: t(&n.fc2_b, &[f])?,
            fc3_w: t(&n.fc3_w, &[m2, f])?,
            fc3_b: t(&n.fc3_b, &[m2])?,
        })
    }

    /// The trainable variables.
    pub fn vars(&self) -> Vec<Var> {
        vec![
            self.w_ih.clone(),
            self.w_hh.clone(),
            self.b_ih.clone(),
            self.b_hh.clone(),
            self.fc1_w.clone(),
            self.fc1_b.clone(),
            self.fc2_w.clone(),
            self.fc2_b.clone(),
            self.fc3_w.clone(),
            self.fc3_b.clone(),
        ]
    }

    /// Final hidden state of the LSTM over `x` [B, n, 2] (Eq. 20, gates i, f, g, o).
    ///
    /// Per step: `g = [x_t, 1]·[W_ih | b_ih + b_hh]ᵀ + h·W_hhᵀ`, then the fused element-wise
    /// cell ops [`cell::CellC`], [`cell::CellH`] (their backward written out). The inputs are
    /// constants, so slicing them per step costs nothing in the backward pass.
    pub fn lstm_last(&self, x: &Tensor) -> Result<Tensor> {
        let (b, n, _) = x.dims3()?;
        let h = self.hidden;
        let bias = (self.b_ih.as_tensor() + self.b_hh.as_tensor())?.unsqueeze(1)?;
        let w_aug_t = Tensor::cat(&[self.w_ih.as_tensor(), &bias], 1)?
            .t()?
            .contiguous()?;
        let whh_t = self.w_hh.as_tensor().t()?.contiguous()?;
        let ones = Tensor::ones((b, n, 1), DType::F32, x.device())?;
        // [n, B, 3], detached: no gradient flows to the data.
        let xa = Tensor::cat(&[&x.detach(), &ones], 2)?
            .transpose(0, 1)?
            .contiguous()?;
        let mut hs = Tensor::zeros((b, h), DType::F32, x.device())?;
        let mut cs = hs.clone();
        for t in 0..n {
            let xg = xa.get(t)?.matmul(&w_aug_t)?;
            let g = if t == 0 {
                xg
            } else {
                (xg + hs.matmul(&whh_t)?)?
            };
            cs = g.apply_op2(&cs, cell::CellC)?;
            hs = g.apply_op2(&cs, cell::CellH)?;
        }
        Ok(hs)
    }

    /// The FC head on the last hidden state: [B, 2m] normalised outputs.
    pub fn head(&self, h: &Tensor) -> Result<Tensor> {
        let lin = |x: &Tensor, w: &Var, b: &Var| -> Result<Tensor> {
            Ok(x.matmul(&w.as_tensor().t()?)?
                .broadcast_add(b.as_tensor())?)
        };
        let a1 = lin(h, &self.fc1_w, &self.fc1_b)?.relu()?;
        let a2 = lin(&a1, &self.fc2_w, &self.fc2_b)?.relu()?;
        lin(&a2, &self.fc3_w, &self.fc3_b)
    }

    /// Forward pass: `x` [B, n, 2] normalised → [B, 2m] normalised.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.head(&self.lstm_last(x)?)
    }

    /// The weights as the FMU's network (f32, not yet rounded to the file's F16).
    pub fn to_net(&self, cfg: &TrainConfig, scale: [f64; 2], training: String) -> Result<LstmNet> {
        let v =
            |x: &Var| -> Result<Vec<f32>> { Ok(x.as_tensor().flatten_all()?.to_vec1::<f32>()?) };
        Ok(LstmNet {
            core: LstmCore {
                hidden: cfg.hidden,
                fc: cfg.fc,
                horizon_steps: cfg.horizon_steps,
                dt_s: DT_S,
                trained_by: cfg.command(),
                training,
                w_ih: v(&self.w_ih)?,
                w_hh: v(&self.w_hh)?,
                b_ih: v(&self.b_ih)?,
                b_hh: v(&self.b_hh)?,
                fc1_w: v(&self.fc1_w)?,
                fc1_b: v(&self.fc1_b)?,
            },
            window: cfg.window,
            scale,
            fc2_w: v(&self.fc2_w)?,
            fc2_b: v(&self.fc2_b)?,
            fc3_w: v(&self.fc3_w)?,
            fc3_b: v(&self.fc3_b)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::IndexOp;

    /// The cell in plain candle ops (as `candle_nn::LSTM` writes it), for the gradient check.
    fn reference_last(net: &CandleNet, x: &Tensor) -> Result<Tensor> {
        let (b, n, _) = x.dims3()?;
        let h = net.hidden;
        let mut hs = Tensor::zeros((b, h), DType::F32, x.device())?;
        let mut cs = hs.clone();
        for t in 0..n {
            let xt = x.i((.., t, ..))?.contiguous()?;
            let g = xt
                .matmul(&net.w_ih.as_tensor().t()?)?
                .broadcast_add(net.b_ih.as_tensor())?
                .add(
                    &hs.matmul(&net.w_hh.as_tensor().t()?)?
                        .broadcast_add(net.b_hh.as_tensor())?,
                )?;
            let ch = g.chunk(4, 1)?;
            let i = candle_nn::ops::sigmoid(&ch[0])?;
            let f = candle_nn::ops::sigmoid(&ch[1])?;
            let gg = ch[2].tanh()?;
            let o = candle_nn::ops::sigmoid(&ch[3])?;
            cs = ((f * &cs)? + (i * gg)?)?;
            hs = (o * cs.tanh()?)?;
        }
        Ok(hs)
    }

    #[test]
    fn fused_cell_gradients_match_plain_candle_ops() {
        let cfg = TrainConfig {
            hidden: 5,
            fc: 7,
            window: 6,
            horizon_steps: 3,
            seed: 9,
            ..TrainConfig::default()
        };
        let dev = Device::Cpu;
        let net = CandleNet::init(&cfg, &dev).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let xv: Vec<f32> = (0..4 * 6 * 2).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let yv: Vec<f32> = (0..4 * 6).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let x = Tensor::from_vec(xv, (4, 6, 2), &dev).unwrap();
        let y = Tensor::from_vec(yv, (4, 6), &dev).unwrap();
        let fused = net.forward(&x).unwrap();
        let plain = net.head(&reference_last(&net, &x).unwrap()).unwrap();
        let d = (&fused - &plain).unwrap().abs().unwrap().max_all().unwrap();
        assert!(d.to_scalar::<f32>().unwrap() < 1e-6);
        let g1 = candle_nn::loss::mse(&fused, &y)
            .unwrap()
            .backward()
            .unwrap();
        let g2 = candle_nn::loss::mse(&plain, &y)
            .unwrap()
            .backward()
            .unwrap();
        for (k, v) in net.vars().iter().enumerate() {
            let a = g1
                .get(v.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let b = g2
                .get(v.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let scale = b.iter().fold(1e-6f32, |m, v| m.max(v.abs()));
            for (p, q) in a.iter().zip(&b) {
                assert!(
                    (p - q).abs() <= 1e-5 * scale,
                    "var {k}: fused {p} vs plain {q}"
                );
            }
        }
    }
}
