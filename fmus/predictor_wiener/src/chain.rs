//! The input chain as the predictors see it: u_k = Σ_j f_j (x_{k−j} + n_{k−j}), n white with the
//! contract's std per sample, f the sampled Eq. 21 low-pass (or f = δ without the filter).
//!
//! Taps of the Eq. 21 filter in the sensor's timing (`sensor_filter::sensor`): the filter state
//! at t_k is the ZOH response to the measurements held over [t_{k−1}, t_k), ..., so the value at
//! t_k holds measurements up to k − 1: f_0 = 0, f_1 = Γ(T)[0], f_{j+1} = [Φ(T)^j Γ(T)]_0, with
//! (Φ, Γ) = `sensor_filter::lowpass::transition` (exact discretisation).

use predictor_common::InputChain;
use seakeeping::rao::RaoTable;
use seakeeping::sea::SeaState;
use serde::{Deserialize, Serialize};

/// Taps below this fraction of the largest are dropped (the filter decays as e^{−ωn t}).
const TAP_TOLERANCE: f64 = 1e-12;
/// At most this many taps are kept.
const MAX_TAPS: usize = 4000;

/// The impulse response of the chain's filter on the sample grid, and its noise level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainModel {
    /// f_j, j = 0, 1, ...
    pub taps: Vec<f64>,
}

/// Sampled impulse response of Eq. 21 at natural frequency `omega_n` [rad/s], period `dt_s`.
pub fn eq21_taps(omega_n: f64, dt_s: f64) -> Vec<f64> {
    let (phi, gamma) = sensor_filter::lowpass::transition(omega_n, dt_s);
    let mut taps = vec![0.0];
    let mut x = gamma;
    let mut peak: f64 = 0.0;
    while taps.len() < MAX_TAPS {
        taps.push(x[0]);
        peak = peak.max(x[0].abs());
        x = [
            phi[0][0] * x[0] + phi[0][1] * x[1],
            phi[1][0] * x[0] + phi[1][1] * x[1],
        ];
        if taps.len() > 3
            && x[0].abs() < TAP_TOLERANCE * peak
            && x[1].abs() * dt_s < TAP_TOLERANCE * peak
        {
            break;
        }
    }
    taps
}

impl ChainModel {
    /// The taps of `chain` at sample period `dt_s`.
    pub fn new(chain: &InputChain, dt_s: f64) -> Self {
        let taps = if chain.eq21 {
            eq21_taps(chain.omega_n, dt_s)
        } else {
            vec![1.0]
        };
        ChainModel { taps }
    }
    /// G(ω) = Σ_j f_j e^{iωjΔ} at each frequency, as (re, im): the chain's transfer in the
    /// synthesis convention z = Re Σ H A e^{−iωt} (a delay of jΔ multiplies by e^{iωjΔ}).
    pub fn transfer(&self, omega: &[f64], dt_s: f64) -> Vec<(f64, f64)> {
        omega
            .iter()
            .map(|w| {
                let (ds, dc) = (w * dt_s).sin_cos();
                let (mut s, mut c) = (0.0f64, 1.0f64);
                let (mut re, mut im) = (0.0, 0.0);
                for f in &self.taps {
                    re += f * c;
                    im += f * s;
                    let c2 = c * dc - s * ds;
                    s = s * dc + c * ds;
                    c = c2;
                }
                (re, im)
            })
            .collect()
    }
    /// Σ_j f_j f_{j+m}: the autocovariance at lag m of unit white noise through the taps.
    pub fn noise_autocov(&self, m: usize) -> f64 {
        self.taps
            .iter()
            .zip(self.taps.iter().skip(m))
            .map(|(a, b)| a * b)
            .sum()
    }
}

/// The inputs a predictor sees for the true motion `heave_m`, `pitch_rad` (sampled at `dt_s`)
/// through `chain`, produced by the sensor FMU's own code (`sensor_filter::Sensor`, noise
/// stream `seed`): the noisy samples, or their Eq. 21 low-pass output, at each t_k.
pub fn apply_chain(
    heave_m: &[f64],
    pitch_rad: &[f64],
    chain: &InputChain,
    dt_s: f64,
    seed: u64,
) -> Vec<[f64; 2]> {
    let p = sensor_filter::SensorParams {
        noise_std: chain.noise_std,
        seed,
        sample_period_s: dt_s,
        omega_n: chain.omega_n,
        ..sensor_filter::SensorParams::defaults()
    };
    let mut s = sensor_filter::Sensor::new(p, 0.0);
    heave_m
        .iter()
        .zip(pitch_rad)
        .enumerate()
        .map(|(k, (h, q))| {
            s.take_sample([*h, *q]);
            let o = s.outputs(k as f64 * dt_s);
            if chain.eq21 {
                [o[0].lowpass, o[1].lowpass]
            } else {
                [o[0].noisy, o[1].noisy]
            }
        })
        .collect()
}

/// The record a filtered-target check needs: the test sea (Hs 3 m, Tp 12 s, γ 3.3) through the
/// embedded RAOs, sampled at 0.1 s; the contract's noise (0.063 m, 0.00239 rad) and Eq. 21 at
/// ω_n = 0.8 rad/s, with `target` = 0 and with `target` = 1; the inputs a predictor sees through
/// that chain, and the truth of `target` = 1 (the motion through Eq. 21 without the noise).
#[derive(Debug, Clone)]
pub struct FilteredTargetRecord {
    /// The sea the record is drawn from.
    pub sea: SeaState,
    /// The RAOs it went through.
    pub rao: RaoTable,
    /// The noisy + Eq. 21 chain with `target` = 0 (the true motion).
    pub motion_target: InputChain,
    /// The same chain with `target` = 1 (the motion through Eq. 21 without the noise).
    pub filtered_target: InputChain,
    /// The inputs through the chain ([`apply_chain`], noise stream `noise_seed`).
    pub inputs: Vec<[f64; 2]>,
    /// The noise-free chain output: the truth of `filtered_target`.
    pub filtered_truth: Vec<[f64; 2]>,
}

impl FilteredTargetRecord {
    /// `duration_s` of the test sea from synthesis seed `seed`, the inputs with noise stream
    /// `noise_seed`.
    pub fn test_sea(seed: u64, duration_s: f64, noise_seed: u64) -> Self {
        let dt_s = 0.1;
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let s = seakeeping::synth::generate(&sea, &rao, seed, duration_s, dt_s);
        let motion_target = InputChain {
            noise_std: [0.063, 0.00239],
            eq21: true,
            omega_n: 0.8,
            target_filtered: false,
        };
        let filtered_target = InputChain {
            target_filtered: true,
            ..motion_target
        };
        let inputs = apply_chain(&s.heave_m, &s.pitch_rad, &motion_target, dt_s, noise_seed);
        let noise_free = InputChain {
            noise_std: [0.0; 2],
            ..motion_target
        };
        let filtered_truth = apply_chain(&s.heave_m, &s.pitch_rad, &noise_free, dt_s, 0);
        FilteredTargetRecord {
            sea,
            rao,
            motion_target,
            filtered_target,
            inputs,
            filtered_truth,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sensor_filter::lowpass::LowPass;

    /// The taps reproduce the sensor's low-pass on an arbitrary measurement sequence, in the
    /// sensor's timing (value at t_k from the measurements before k).
    #[test]
    fn taps_reproduce_the_sensor_lowpass() {
        let (wn, dt) = (0.8, 0.1);
        let taps = eq21_taps(wn, dt);
        let y: Vec<f64> = (0..600)
            .map(|k| ((k as f64) * 0.37).sin() + 0.1 * (k % 7) as f64)
            .collect();
        let mut lp = LowPass::default();
        for k in 1..y.len() {
            lp = lp.advanced(wn, y[k - 1], dt);
            let conv: f64 = (0..=k)
                .map(|j| taps.get(j).copied().unwrap_or(0.0) * y[k - j])
                .sum();
            assert!(
                (lp.output() - conv).abs() < 1e-9,
                "k {k}: {} vs {conv}",
                lp.output()
            );
        }
        // DC gain 1.
        assert!((taps.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    }
}
