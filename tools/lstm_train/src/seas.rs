//! Sea sets and input chains of the chain-aware predictors.
//!
//! The barge synthesis (`seakeeping::synth`) gives unlimited records, so training, validation
//! and evaluation use disjoint sea states *and* disjoint seeds:
//!
//! * **training** ([`training_seas`]): JONSWAP (γ 3.3) at Tp 8, 9, …, 16 s × Hs 1, 2, …, 5 m
//!   (the nine Fig. 4 states and the states between them) except the three evaluation states,
//!   42 records of 2000 s at 0.1 s, seeds 10 000 + index (no Fig. 4 preset uses them);
//! * **validation** ([`validation_sea`]): Hs 2.5 m / Tp 11 s, seed 6001, 2000 s: every
//!   hyper-parameter choice (bank poles, ridge) is made on it and on nothing else;
//! * **evaluation** ([`evaluation_seas`]): the Fig. 4 test sea (#5, Hs 3 m / Tp 12 s, seed 5) and
//!   two states no training or fitting used, Hs 2 m / Tp 10 s (off the Fig. 4 grid) and
//!   Hs 4 m / Tp 14 s, seeds 7001 and 7002.
//!
//! Input chains ([`Chain`]) as the salvage system feeds a predictor: the clean motion; the raw
//! noisy samples (`sensor_filter` white noise, σ = 0.063 m / 2.39e-3 rad per 0.1 s sample: 0.2 ×
//! the test-sea std); the same noisy samples through the Eq. 21 low-pass (ωn 0.8 rad/s). The
//! targets are the clean motion, except for the filtered-target chain (the paper's network
//! target: the clean motion through the same low-pass, without noise). Noise seeds: training record i uses 10 000 + i, the
//! validation sea 3000, evaluation sea j uses 2000 + j (the test sea keeps 2000); no seed is
//! shared between the three sets.

use crate::data::DT_S;
use seakeeping::rao::RaoTable;
use seakeeping::sea::{SeaState, FIG4_GAMMA};
use sensor_filter::sensor::{Sensor, SensorParams};

/// One synthesised sea: state, seed and the noise seed of its noisy inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaSpec {
    pub label: String,
    pub sea: SeaState,
    /// Phase seed of `seakeeping::synth::generate`.
    pub seed: u64,
    /// Noise seed of the noisy chains on this sea.
    pub noise_seed: u64,
    pub duration_s: f64,
}

impl SeaSpec {
    fn new(hs_m: f64, tp_s: f64, seed: u64, noise_seed: u64, what: &str) -> Self {
        SeaSpec {
            label: format!("{what} Hs {hs_m} m Tp {tp_s} s seed {seed}"),
            sea: SeaState {
                hs_m,
                tp_s,
                gamma: FIG4_GAMMA,
            },
            seed,
            noise_seed,
            duration_s: 2000.0,
        }
    }

    /// The clean record `[heave_m, pitch_rad]` per 0.1 s sample.
    pub fn clean(&self) -> Vec<[f64; 2]> {
        let s = seakeeping::synth::generate(
            &self.sea,
            &RaoTable::embedded_default(),
            self.seed,
            self.duration_s,
            DT_S,
        );
        s.heave_m
            .iter()
            .zip(&s.pitch_rad)
            .map(|(h, p)| [*h, *p])
            .collect()
    }

    /// (input through `chain`, the chain's target: the clean truth, or the clean truth through
    /// the Eq. 21 low-pass for [`Chain::NoisyEq21TargetFiltered`]).
    pub fn series(&self, chain: Chain) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let clean = self.clean();
        (chain.apply(&clean, self.noise_seed), chain.target(&clean))
    }
}

/// Sea states excluded from training: the evaluation states.
pub const HELD_OUT_STATES: [(f64, f64); 3] = [(3.0, 12.0), (2.0, 10.0), (4.0, 14.0)];

/// The 42 training seas (see the module text).
pub fn training_seas() -> Vec<SeaSpec> {
    let mut v = vec![];
    for tp in 8..=16 {
        for hs in 1..=5 {
            let (hs, tp) = (hs as f64, tp as f64);
            if HELD_OUT_STATES.contains(&(hs, tp)) {
                continue;
            }
            let i = v.len() as u64;
            v.push(SeaSpec::new(hs, tp, 10_000 + i, 10_000 + i, "train"));
        }
    }
    v
}

/// The validation sea (hyper-parameters only).
pub fn validation_sea() -> SeaSpec {
    SeaSpec::new(2.5, 11.0, 6001, 3000, "validation")
}

/// The evaluation seas: the Fig. 4 test sea, then the two unseen states.
pub fn evaluation_seas() -> Vec<SeaSpec> {
    let p = seakeeping::sea::fig4_preset(5).expect("Fig. 4 has preset 5");
    let mut test = SeaSpec::new(p.sea.hs_m, p.sea.tp_s, p.seed, 2000, "test (Fig. 4 #5)");
    test.sea = p.sea;
    vec![
        test,
        SeaSpec::new(2.0, 10.0, 7001, 2001, "unseen"),
        SeaSpec::new(4.0, 14.0, 7002, 2002, "unseen"),
    ]
}

/// What the predictor's input is (the contract's noise_heave / noise_pitch / input_filter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Chain {
    /// The motion itself.
    Clean,
    /// Raw noisy samples.
    Noisy,
    /// Noisy samples through the Eq. 21 low-pass.
    NoisyEq21,
    /// As [`Chain::NoisyEq21`], the target being the motion through the Eq. 21 low-pass
    /// without the noise (the contract's `target` = 1: the paper's network target).
    NoisyEq21TargetFiltered,
}

impl Chain {
    /// The three input chains, each predicting the true motion (the ceiling's chains).
    pub const ALL: [Chain; 3] = [Chain::Clean, Chain::Noisy, Chain::NoisyEq21];
    /// Every chain a network set is fitted for: [`Chain::ALL`] and the filtered target.
    pub const SETS: [Chain; 4] = [
        Chain::Clean,
        Chain::Noisy,
        Chain::NoisyEq21,
        Chain::NoisyEq21TargetFiltered,
    ];

    /// Tag used in file names and tables (the contract's chain tag).
    pub fn tag(self) -> &'static str {
        match self {
            Chain::Clean => "clean",
            Chain::Noisy => "noisy",
            Chain::NoisyEq21 => "noisy_eq21",
            Chain::NoisyEq21TargetFiltered => "noisy_eq21_target_filtered",
        }
    }

    /// Parse a tag.
    pub fn from_tag(s: &str) -> Option<Chain> {
        Chain::SETS.into_iter().find(|c| c.tag() == s)
    }

    /// The target is the filtered motion (contract `target` = 1).
    pub fn target_filtered(self) -> bool {
        self == Chain::NoisyEq21TargetFiltered
    }

    /// White-noise std per sample [m, rad] (0 for clean).
    pub fn noise_std(self) -> [f64; 2] {
        match self {
            Chain::Clean => [0.0; 2],
            _ => SensorParams::defaults().noise_std,
        }
    }

    /// Eq. 21 filter in the chain.
    pub fn eq21(self) -> bool {
        matches!(self, Chain::NoisyEq21 | Chain::NoisyEq21TargetFiltered)
    }

    /// Eq. 21 natural frequency [rad/s].
    pub fn omega_n(self) -> f64 {
        SensorParams::defaults().omega_n
    }

    /// The contract's declaration of this chain.
    pub fn input_chain(self) -> predictor_common::InputChain {
        predictor_common::InputChain {
            noise_std: self.noise_std(),
            eq21: self.eq21(),
            omega_n: self.omega_n(),
            target_filtered: self.target_filtered(),
        }
    }

    /// What a predictor for this chain predicts, for the clean motion `x`: `x` itself, or `x`
    /// through the Eq. 21 low-pass without noise (in the sensor's timing, as [`Chain::apply`]).
    pub fn target(self, x: &[[f64; 2]]) -> Vec<[f64; 2]> {
        if !self.target_filtered() {
            return x.to_vec();
        }
        sensor_outputs(x, [0.0; 2], 0, true)
    }

    /// The input the predictor sees for the clean motion `x`, noise stream `seed`: output k is
    /// what the sensor FMU shows at t_k after taking sample k.
    pub fn apply(self, x: &[[f64; 2]], seed: u64) -> Vec<[f64; 2]> {
        if self == Chain::Clean {
            return x.to_vec();
        }
        sensor_outputs(x, self.noise_std(), seed, self.eq21())
    }

    /// Impulse response of the chain's linear part (noise off), `len` taps: h[j] is the input
    /// at sample k + j for a unit sample at k (h = [1, 0, …] without the filter).
    pub fn impulse_response(self, len: usize) -> Vec<f64> {
        if !self.eq21() {
            let mut h = vec![0.0; len];
            if len > 0 {
                h[0] = 1.0;
            }
            return h;
        }
        let mut s = Sensor::new(
            SensorParams {
                noise_std: [0.0; 2],
                ..SensorParams::defaults()
            },
            0.0,
        );
        // One zero sample first (the filter starts at steady state of its first sample).
        let mut out = vec![];
        for k in 0..=len {
            let u = if k == 1 { [1.0, 1.0] } else { [0.0, 0.0] };
            s.take_sample(u);
            if k >= 1 {
                out.push(s.outputs(k as f64 * DT_S)[0].lowpass);
            }
        }
        out
    }
}

/// The sensor FMU's outputs for the clean motion `x` with white noise `noise_std` (stream
/// `seed`): at each t_k after taking sample k, the Eq. 21 low-pass (`lowpass`) or the noisy
/// sample.
fn sensor_outputs(x: &[[f64; 2]], noise_std: [f64; 2], seed: u64, lowpass: bool) -> Vec<[f64; 2]> {
    let mut s = Sensor::new(
        SensorParams {
            noise_std,
            seed,
            ..SensorParams::defaults()
        },
        0.0,
    );
    x.iter()
        .enumerate()
        .map(|(k, u)| {
            s.take_sample(*u);
            let o = s.outputs(k as f64 * DT_S);
            if lowpass {
                [o[0].lowpass, o[1].lowpass]
            } else {
                [o[0].noisy, o[1].noisy]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Training, validation and evaluation share no sea state and no seed.
    #[test]
    fn sea_sets_are_disjoint() {
        let tr = training_seas();
        assert_eq!(tr.len(), 42);
        let mut others = evaluation_seas();
        others.push(validation_sea());
        for o in &others {
            for t in &tr {
                assert!(
                    (o.sea.hs_m, o.sea.tp_s) != (t.sea.hs_m, t.sea.tp_s),
                    "{} shares its state with {}",
                    o.label,
                    t.label
                );
                assert_ne!(o.seed, t.seed);
                assert_ne!(o.noise_seed, t.noise_seed);
            }
        }
        assert!(evaluation_seas()
            .iter()
            .all(|e| e.seed != validation_sea().seed && e.noise_seed != 3000));
    }

    /// The chain's linear part is what `apply` does with the noise off: filtering a record by
    /// the impulse response reproduces the sensor's low-pass output.
    #[test]
    fn impulse_response_reproduces_the_filter() {
        let h = Chain::NoisyEq21.impulse_response(400);
        assert_eq!(h[0], 0.0, "the filter output at t_k does not see sample k");
        let dc: f64 = h.iter().sum();
        assert!((dc - 1.0).abs() < 1e-9, "DC gain {dc}");
        let x: Vec<[f64; 2]> = (0..1500)
            .map(|k| {
                let t = k as f64 * DT_S;
                [
                    (0.5 * t).sin() + 0.3 * (0.9 * t).cos(),
                    0.01 * (0.7 * t).sin(),
                ]
            })
            .collect();
        let mut s = Sensor::new(
            SensorParams {
                noise_std: [0.0; 2],
                ..SensorParams::defaults()
            },
            0.0,
        );
        for (k, u) in x.iter().enumerate() {
            s.take_sample(*u);
            if k >= 600 {
                let o = s.outputs(k as f64 * DT_S)[0].lowpass;
                let conv: f64 = (0..400).map(|j| h[j] * x[k - j][0]).sum();
                assert!((o - conv).abs() < 1e-9, "k {k}: {o} vs {conv}");
            }
        }
    }
}
