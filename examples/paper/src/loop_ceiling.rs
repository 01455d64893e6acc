//! What the ceiling's prediction error alone would cost in the loop: the reduction of the
//! "Predictors in the loop" table's second-to-last column.
//!
//! A predictor at horizon h feeds the cylinders x(t + h) + e(t); if e were white-like and passed
//! the loop unamplified, the wreck heave STD would be √(σ_o(h)² + (ε(h) σ_x)²), σ_o(h) the
//! oracle's at lead h (Fig. 12's sweep, the same run), ε(h) the noise-aware ceiling's nRMSE at h
//! for the row's input chain (`predictor_wiener::wiener_weights_chain`: 30 s window, the test
//! sea's JONSWAP × RAO spectrum with the chain's noise and filter in the covariances) and σ_x the
//! barge heave STD. The gap between this and the measured reduction is what the loop adds to the
//! error (the amplification at the sling-suspension resonance).

use predictor_common::InputChain;
use predictor_wiener::{wiener_weights_chain, ResponseSpectrum};
use seakeeping::rao::RaoTable;

/// Window of the ceiling [samples at 0.1 s]: 30 s.
const WINDOW: usize = 300;
/// Sample period of the predictors [s].
const DT_S: f64 = 0.1;

/// The input chain a ceiling is computed for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CeilingChain {
    /// The barge motion itself.
    Clean,
    /// The paper's sensor: white noise per sample through the Eq. 21 low-pass.
    NoisyEq21,
}

/// The test sea's heave spectrum and the chains' ceilings.
pub struct LoopCeiling {
    rs: ResponseSpectrum,
    noise_std: [f64; 2],
    omega_n: f64,
}

impl LoopCeiling {
    /// For the Fig. 4 test sea (preset 5) and the sensor's noise `noise_std` [m, rad] and
    /// Eq. 21 natural frequency `omega_n` [rad/s].
    pub fn new(noise_std: [f64; 2], omega_n: f64) -> Option<Self> {
        let sea = seakeeping::sea::fig4_preset(5)?.sea;
        Some(LoopCeiling {
            rs: ResponseSpectrum::new(&sea, &RaoTable::embedded_default()),
            noise_std,
            omega_n,
        })
    }

    /// The barge heave STD of the spectrum [m].
    pub fn heave_std_m(&self) -> f64 {
        self.rs.cov(0, 0, 0.0).sqrt()
    }

    /// The ceiling's heave nRMSE at `horizon_s` on `chain` (true-motion target).
    pub fn heave_nrmse(&self, chain: CeilingChain, horizon_s: f64) -> Option<f64> {
        let c = match chain {
            CeilingChain::Clean => InputChain::CLEAN,
            CeilingChain::NoisyEq21 => InputChain {
                noise_std: self.noise_std,
                eq21: true,
                omega_n: self.omega_n,
                target_filtered: false,
            },
        };
        let w = wiener_weights_chain(&self.rs, &c, WINDOW, DT_S, horizon_s, true)?;
        Some(w.error_std[0] / w.signal_std[0])
    }

    /// The wreck heave STD [m] that the oracle's `oracle_std_m` at lead h and the ceiling's
    /// error at h would give, the error passing the loop unamplified.
    pub fn wreck_heave_std_m(
        &self,
        chain: CeilingChain,
        horizon_s: f64,
        oracle_std_m: f64,
    ) -> Option<f64> {
        let e = self.heave_nrmse(chain, horizon_s)? * self.heave_std_m();
        Some((oracle_std_m * oracle_std_m + e * e).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noisy chain's ceiling is worse than the clean one's, its error grows with the
    /// horizon, and an error adds to the oracle's residual in quadrature.
    #[test]
    fn noisy_ceiling_costs_more_than_clean_and_grows_with_the_horizon() {
        let c = LoopCeiling::new([0.063, 0.00239], 0.8).unwrap();
        let clean = c.heave_nrmse(CeilingChain::Clean, 0.6).unwrap();
        let noisy = c.heave_nrmse(CeilingChain::NoisyEq21, 0.6).unwrap();
        let noisy_far = c.heave_nrmse(CeilingChain::NoisyEq21, 2.0).unwrap();
        assert!(clean < 0.01 && noisy > 5.0 * clean, "{clean} {noisy}");
        assert!(noisy_far > noisy, "{noisy} {noisy_far}");
        let s = c
            .wreck_heave_std_m(CeilingChain::NoisyEq21, 0.6, 0.04)
            .unwrap();
        let e = noisy * c.heave_std_m();
        assert!((s * s - (0.04f64.powi(2) + e * e)).abs() < 1e-12);
        assert!(c.heave_std_m() > 0.1 && c.heave_std_m() < 1.0);
    }
}
