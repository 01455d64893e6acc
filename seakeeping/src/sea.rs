//! Sea states: the JONSWAP spectrum (DNV-RP-C205 sect. 3.5.5) and the nine sea states of the
//! paper's Fig. 4 (Sect. 2.3).
//!
//! S(ω) = C(γ) · (5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴) · γ^exp(−(ω−ωp)²/(2σ²ωp²)),
//! σ = 0.07 for ω ≤ ωp, 0.09 above, ωp = 2π/Tp. DNV approximates the normalising factor by
//! C = 1 − 0.287 ln γ; here C(γ) is computed by quadrature so that 4·√m0 = Hs exactly
//! (to ~1e-10). Units: Hs [m], Tp [s], ω [rad/s], S [m² s/rad].

use serde::{Deserialize, Serialize};

/// A JONSWAP sea state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeaState {
    /// Significant wave height Hs = 4√m0 [m].
    pub hs_m: f64,
    /// Peak period Tp [s].
    pub tp_s: f64,
    /// Peak enhancement factor γ [-] (3.3 = mean JONSWAP; 1 = Pierson–Moskowitz).
    pub gamma: f64,
}

/// What the paper uses a Fig. 4 sea state for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Role {
    /// Training set of the LSTM predictor (eight sea states).
    Train,
    /// Test set / input of the compensation simulations (Hs 3 m, Tp 12 s).
    Test,
}

/// One of the nine sea states of Fig. 4 with the seed this project uses for it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Preset {
    /// 1..=9, row-major over Tp (8, 12, 16 s) × Hs (1, 3, 5 m): 1 = Tp 8/Hs 1, 5 = Tp 12/Hs 3.
    pub index: u32,
    pub sea: SeaState,
    /// Phase seed (our choice: the paper gives none; seed = index).
    pub seed: u64,
    pub role: Role,
}

/// γ used for all Fig. 4 presets (the paper says only "JONSWAP"; 3.3 is the standard mean value).
pub const FIG4_GAMMA: f64 = 3.3;

const fn preset(index: u32, tp_s: f64, hs_m: f64, role: Role) -> Preset {
    Preset {
        index,
        sea: SeaState {
            hs_m,
            tp_s,
            gamma: FIG4_GAMMA,
        },
        seed: index as u64,
        role,
    }
}

/// The nine sea states of Fig. 4: index 1..9 = Tp {8, 12, 16} s × Hs {1, 3, 5} m (Hs varies
/// fastest); Hs 3 m / Tp 12 s (index 5) is the test set, the other eight train the predictor.
pub const FIG4_PRESETS: [Preset; 9] = [
    preset(1, 8.0, 1.0, Role::Train),
    preset(2, 8.0, 3.0, Role::Train),
    preset(3, 8.0, 5.0, Role::Train),
    preset(4, 12.0, 1.0, Role::Train),
    preset(5, 12.0, 3.0, Role::Test),
    preset(6, 12.0, 5.0, Role::Train),
    preset(7, 16.0, 1.0, Role::Train),
    preset(8, 16.0, 3.0, Role::Train),
    preset(9, 16.0, 5.0, Role::Train),
];

/// The Fig. 4 preset with this index (1..=9), `None` otherwise.
pub fn fig4_preset(index: u32) -> Option<&'static Preset> {
    FIG4_PRESETS.iter().find(|p| p.index == index)
}

/// Spectral width σ of DNV-RP-C205 Eq. 3.5.
fn sigma(x: f64) -> f64 {
    if x <= 1.0 {
        0.07
    } else {
        0.09
    }
}

/// Unnormalised JONSWAP in dimensionless form: S(ω)/(Hs² /ωp) with x = ω/ωp and C = 1
/// (0 for x ≤ 0); S(ω) = C(γ) Hs² jonswap_shape(ω/ωp, γ) / ωp, C from [`jonswap_normalisation`].
pub fn jonswap_shape(x: f64, gamma: f64) -> f64 {
    if !(x > 0.0) {
        return 0.0;
    }
    let pm = 5.0 / 16.0 * x.powi(-5) * (-1.25 * x.powi(-4)).exp();
    let s = sigma(x);
    let r = (-(x - 1.0).powi(2) / (2.0 * s * s)).exp();
    pm * gamma.powf(r)
}

/// The normalising factor C(γ) such that ∫S dω = Hs²/16. Quadrature in u = x⁻⁴ (where the
/// Pierson–Moskowitz part is (5/4)e^{−5u/4}/... and integrates to 1/16 exactly), composite
/// Simpson on u ∈ [0, 48] with 48,000 intervals; the truncated tail is below e⁻⁶⁰.
pub fn jonswap_normalisation(gamma: f64) -> f64 {
    // ∫ jonswap_shape(x) dx = ∫_0^∞ (5/64) e^{-5u/4} γ^{r(x(u))} du with x = u^{-1/4}.
    let f = |u: f64| -> f64 {
        if u <= 0.0 {
            return 5.0 / 64.0; // x → ∞: r → 0, γ^0 = 1
        }
        let x = u.powf(-0.25);
        let s = sigma(x);
        let r = (-(x - 1.0).powi(2) / (2.0 * s * s)).exp();
        5.0 / 64.0 * (-1.25 * u).exp() * gamma.powf(r)
    };
    let n = 48_000usize;
    let (a, b) = (0.0, 48.0);
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + i as f64 * h);
    }
    let integral = sum * h / 3.0;
    (1.0 / 16.0) / integral
}

/// A JONSWAP spectrum with its normalisation computed once (use this in loops).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonswap {
    pub sea: SeaState,
    /// C(γ) of [`jonswap_normalisation`].
    pub norm: f64,
}

impl Jonswap {
    pub fn new(sea: &SeaState) -> Self {
        Jonswap {
            sea: *sea,
            norm: jonswap_normalisation(sea.gamma),
        }
    }
    /// S(ω) [m² s/rad]; 0 for ω ≤ 0.
    pub fn density(&self, omega: f64) -> f64 {
        let wp = 2.0 * std::f64::consts::PI / self.sea.tp_s;
        self.norm * self.sea.hs_m * self.sea.hs_m / wp * jonswap_shape(omega / wp, self.sea.gamma)
    }
}

/// JONSWAP spectral density S(ω) [m² s/rad], DNV-RP-C205 form, normalised so that 4√m0 = Hs.
/// Computes the normalisation on every call; in loops build a [`Jonswap`] once.
pub fn jonswap(omega: f64, sea: &SeaState) -> f64 {
    Jonswap::new(sea).density(omega)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain trapezoid over ω (a different variable and rule from the normalisation).
    fn m_n(sea: &SeaState, n: i32) -> f64 {
        let j = Jonswap::new(sea);
        let (w0, w1, m) = (0.01, 12.0, 400_000);
        let h = (w1 - w0) / m as f64;
        (0..=m)
            .map(|i| {
                let w = w0 + i as f64 * h;
                let c = if i == 0 || i == m { 0.5 } else { 1.0 };
                c * w.powi(n) * j.density(w)
            })
            .sum::<f64>()
            * h
            + if n == 0 {
                // analytic ω⁻⁵ tail beyond w1 (γ-factor = 1 there): (5/64) Hs² ωp⁴ C / w1⁴
                let wp = 2.0 * std::f64::consts::PI / sea.tp_s;
                5.0 / 64.0 * sea.hs_m * sea.hs_m * wp.powi(4) * j.norm / w1.powi(4)
            } else {
                0.0
            }
    }

    #[test]
    fn hs_is_four_sqrt_m0_for_all_presets_and_gammas() {
        for p in FIG4_PRESETS.iter() {
            let hs = 4.0 * m_n(&p.sea, 0).sqrt();
            assert!((hs / p.sea.hs_m - 1.0).abs() < 1e-7, "{p:?}: Hs {hs}");
        }
        for g in [1.0, 2.0, 5.0, 7.0] {
            let sea = SeaState {
                hs_m: 2.0,
                tp_s: 10.0,
                gamma: g,
            };
            let hs = 4.0 * m_n(&sea, 0).sqrt();
            assert!((hs / 2.0 - 1.0).abs() < 1e-7, "gamma {g}: Hs {hs}");
        }
    }

    #[test]
    fn pierson_moskowitz_needs_no_correction_and_dnv_factor_is_close() {
        assert!((jonswap_normalisation(1.0) - 1.0).abs() < 1e-9);
        // DNV's approximation 1 − 0.287 ln γ is within a couple of per cent.
        let c = jonswap_normalisation(3.3);
        assert!(
            (c / (1.0 - 0.287 * 3.3f64.ln()) - 1.0).abs() < 0.03,
            "C(3.3) = {c}"
        );
    }

    #[test]
    fn peak_is_at_omega_p() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let wp = 2.0 * std::f64::consts::PI / 12.0;
        let j = Jonswap::new(&sea);
        let s0 = j.density(wp);
        for dw in [-0.01, -0.003, 0.003, 0.01] {
            assert!(j.density(wp + dw) < s0);
        }
        assert_eq!(j.density(0.0), 0.0);
        assert_eq!(jonswap(-1.0, &sea), 0.0);
    }

    #[test]
    fn presets_follow_fig4() {
        assert_eq!(
            FIG4_PRESETS.iter().filter(|p| p.role == Role::Test).count(),
            1
        );
        let t = fig4_preset(5).map(|p| (p.sea.hs_m, p.sea.tp_s, p.role));
        assert_eq!(t, Some((3.0, 12.0, Role::Test)));
        for (i, p) in FIG4_PRESETS.iter().enumerate() {
            assert_eq!(p.index as usize, i + 1);
        }
        assert!(fig4_preset(0).is_none() && fig4_preset(10).is_none());
    }
}
