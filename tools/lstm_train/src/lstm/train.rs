//! The training loop of the windowed network: epochs of shuffled window batches, MSE loss, Adam
//! with the stepped learning-rate schedule.

use super::candle_net::CandleNet;
use super::config::TrainConfig;
use super::series::{fill, pooled_scale, window_ends, Series};
use anyhow::Result;
use candle_core::{Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// One epoch's figures.
#[derive(Debug, Clone)]
pub struct EpochLog {
    pub epoch: usize,
    pub lr: f64,
    pub steps: usize,
    pub train_mse: f64,
    pub seconds: f64,
}

/// Window ends of one epoch: (series index, t), every `stride`-th from a random phase, shuffled.
fn epoch_windows(train: &[Series], cfg: &TrainConfig, rng: &mut ChaCha8Rng) -> Vec<(usize, usize)> {
    let mut w = Vec::new();
    for (i, s) in train.iter().enumerate() {
        let r = window_ends(s.input.len(), cfg.window, cfg.horizon_steps);
        let phase = rng.gen_range(0..cfg.stride);
        w.extend(r.skip(phase).step_by(cfg.stride).map(|t| (i, t)));
    }
    w.shuffle(rng);
    w
}

/// A batch as tensors.
fn batch(
    train: &[Series],
    idx: &[(usize, usize)],
    cfg: &TrainConfig,
    scale: [f64; 2],
    dev: &Device,
) -> Result<(Tensor, Tensor)> {
    let (n, m) = (cfg.window, cfg.horizon_steps);
    let mut x = Vec::with_capacity(idx.len() * n * 2);
    let mut y = Vec::with_capacity(idx.len() * 2 * m);
    for &(i, t) in idx {
        fill(&train[i], t, n, m, scale, &mut x, &mut y);
    }
    Ok((
        Tensor::from_vec(x, (idx.len(), n, 2), dev)?,
        Tensor::from_vec(y, (idx.len(), 2 * m), dev)?,
    ))
}

/// Train on `train`; `max_steps` stops early (timing runs). Returns the network and the scale.
pub fn train(
    cfg: &TrainConfig,
    train: &[Series],
    max_steps: Option<usize>,
    mut on_epoch: impl FnMut(&EpochLog),
) -> Result<(CandleNet, [f64; 2])> {
    let dev = Device::Cpu;
    let scale = pooled_scale(train);
    let net = CandleNet::init(cfg, &dev)?;
    let mut opt = AdamW::new(
        net.vars(),
        ParamsAdamW {
            lr: cfg.lr,
            weight_decay: 0.0,
            ..ParamsAdamW::default()
        },
    )?;
    // Phases and shuffles use their own stream, so they do not depend on the network size.
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x005e_ed0f_da7a);
    let mut steps = 0usize;
    for e in 0..cfg.epochs {
        let lr = cfg.lr_at(e);
        opt.set_learning_rate(lr);
        let t0 = Instant::now();
        let w = epoch_windows(train, cfg, &mut rng);
        let (mut se, mut k) = (0.0, 0usize);
        for chunk in w.chunks(cfg.batch) {
            let (x, y) = batch(train, chunk, cfg, scale, &dev)?;
            let loss = candle_nn::loss::mse(&net.forward(&x)?, &y)?;
            opt.backward_step(&loss)?;
            se += loss.to_scalar::<f32>()? as f64;
            k += 1;
            steps += 1;
            if max_steps.is_some_and(|s| steps >= s) {
                break;
            }
        }
        on_epoch(&EpochLog {
            epoch: e + 1,
            lr,
            steps: k,
            train_mse: se / k.max(1) as f64,
            seconds: t0.elapsed().as_secs_f64(),
        });
        if max_steps.is_some_and(|s| steps >= s) {
            break;
        }
    }
    Ok((net, scale))
}

#[cfg(test)]
mod tests {
    use super::super::series::series;
    use super::*;
    use crate::data;

    #[test]
    fn training_is_deterministic_by_seed() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
        let recs = data::training();
        let tr = series(&recs[..2], false);
        let cfg = TrainConfig {
            hidden: 4,
            fc: 8,
            window: 20,
            horizon_steps: 5,
            epochs: 2,
            stride: 400,
            batch: 16,
            ..TrainConfig::default()
        };
        let run = |c: &TrainConfig| {
            let (net, scale) = train(c, &tr, None, |_| {}).unwrap();
            net.to_net(c, scale, String::new()).unwrap()
        };
        let a = run(&cfg);
        assert_eq!(a, run(&cfg), "same seed, same weights");
        assert_ne!(
            a.fc3_w,
            run(&TrainConfig {
                seed: 2,
                ..cfg.clone()
            })
            .fc3_w
        );
    }
}
