//! Loop-aware shaping of a prediction: a causal second-order notch on the predicted motion.
//!
//! In the salvage loop the cylinders follow the predicted motion; whatever the reference
//! carries near the wreck's sling-suspension resonance (≈ 1.29 rad/s, a 4.9 s period, where the
//! barge itself has almost no motion) is prediction error and noise, and the loop amplifies it.
//! A notch at that frequency removes it at the cost of a small phase lag in the wave band
//! (compensated by a slightly longer horizon). The notch is the bilinear transform, pre-warped
//! at ω0, of H(s) = (s² + ω0²) / (s² + (ω0/Q) s + ω0²): unit gain at DC and far above ω0, zero
//! gain at ω0, −3 dB bandwidth ω0/Q. With K = tan(ω0 T / 2) and n = 1 / (1 + K/Q + K²):
//!
//!   b0 = b2 = (1 + K²) n,  b1 = a1 = 2 (K² − 1) n,  a2 = (1 − K/Q + K²) n,
//!   y_k = b0 x_k + b1 x_{k−1} + b2 x_{k−2} − a1 y_{k−1} − a2 y_{k−2}.

// Indexing here is in bounds by construction: the notch's per-channel state ([[f64; 4]; 2]) and coefficients ([f64; 3]) indexed by the channel loop and constants.
#![allow(clippy::indexing_slicing)]

use serde::{Deserialize, Serialize};

/// A two-channel causal notch; `None` state until the first sample (which it starts from in
/// steady state, so switching it on makes no transient).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Notch {
    b: [f64; 3],
    a: [f64; 2],
    /// Per channel: [x_{k−1}, x_{k−2}, y_{k−1}, y_{k−2}].
    state: Option<[[f64; 4]; 2]>,
}

impl Notch {
    /// A notch at `omega0` [rad/s] with quality `q`, for samples every `dt_s`. `None` when
    /// `omega0` is 0 (shaping off) or not below the Nyquist frequency.
    pub fn new(omega0: f64, q: f64, dt_s: f64) -> Option<Self> {
        if !(omega0 > 0.0 && q > 0.0 && omega0 * dt_s < std::f64::consts::PI) {
            return None;
        }
        let k = (0.5 * omega0 * dt_s).tan();
        let n = 1.0 / (1.0 + k / q + k * k);
        let b0 = (1.0 + k * k) * n;
        let b1 = 2.0 * (k * k - 1.0) * n;
        Some(Notch {
            b: [b0, b1, b0],
            a: [b1, (1.0 - k / q + k * k) * n],
            state: None,
        })
    }

    /// Filter one sample of both channels.
    pub fn apply(&mut self, x: [f64; 2]) -> [f64; 2] {
        let st = self
            .state
            .get_or_insert([[x[0], x[0], x[0], x[0]], [x[1], x[1], x[1], x[1]]]);
        let mut y = [0.0; 2];
        for c in 0..2 {
            let s = &mut st[c];
            y[c] = self.b[0] * x[c] + self.b[1] * s[0] + self.b[2] * s[1]
                - self.a[0] * s[2]
                - self.a[1] * s[3];
            *s = [x[c], s[0], y[c], s[2]];
        }
        y
    }

    /// |H(e^{iωT})| at ω [rad/s] for sample period `dt_s`.
    pub fn gain(&self, omega: f64, dt_s: f64) -> f64 {
        let z = |k: f64| ((omega * dt_s * k).cos(), -(omega * dt_s * k).sin());
        let (z1, z2) = (z(1.0), z(2.0));
        let num = (
            self.b[0] + self.b[1] * z1.0 + self.b[2] * z2.0,
            self.b[1] * z1.1 + self.b[2] * z2.1,
        );
        let den = (
            1.0 + self.a[0] * z1.0 + self.a[1] * z2.0,
            self.a[0] * z1.1 + self.a[1] * z2.1,
        );
        (num.0.hypot(num.1)) / (den.0.hypot(den.1))
    }
}

/// The notch's parameters (`notch_omega`, `notch_q`), declared once for every predictor that
/// offers the shaping (they follow the predictor's own parameters), read into the fields
/// `omega` and `q` point at.
pub fn notch_parameters<S>(
    omega: fn(&mut S) -> &mut f64,
    q: fn(&mut S) -> &mut f64,
) -> [fmi2_export::table::Var<S>; 2] {
    [
        crate::parameter("notch_omega")
            .unit("rad/s")
            .start(0.0)
            .range(0.0, 10.0)
            .bind_f64(omega)
            .describe("Loop-aware shaping: causal notch on the prediction at this frequency (0 = off; 1.29 for the salvage system's wreck-sling resonance)"),
        crate::parameter("notch_q")
            .start(3.0)
            .range(0.1, 100.0)
            .bind_f64(q)
            .describe("Quality factor of the notch (-3 dB bandwidth notch_omega/notch_q)"),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removes_the_notch_frequency_and_passes_the_wave_band() {
        let dt = 0.1;
        let n = Notch::new(1.29, 3.0, dt).unwrap();
        assert!(n.gain(1.29, dt) < 1e-9);
        assert!((n.gain(0.0, dt) - 1.0).abs() < 1e-12);
        // −3 dB at the band edges ω0 (√(1 + 1/4Q²) ± 1/2Q).
        let q: f64 = 3.0;
        let hi = 1.29 * ((1.0 + 1.0 / (4.0 * q * q)).sqrt() + 0.5 / q);
        assert!(
            (n.gain(hi, dt) - 0.5f64.sqrt()).abs() < 0.02,
            "{}",
            n.gain(hi, dt)
        );
        // The Tp 12 s wave peak passes within 5 %.
        assert!(n.gain(0.52, dt) > 0.95);
        // A sinusoid at ω0, filtered in time, dies out; one at 0.52 rad/s keeps its amplitude.
        for (w, expect) in [(1.29, 0.0), (0.52, n.gain(0.52, dt))] {
            let mut f = Notch::new(1.29, 3.0, dt).unwrap();
            let mut peak: f64 = 0.0;
            for k in 0..3000 {
                let y = f.apply([(w * k as f64 * dt).sin(), 0.0]);
                if k > 2000 {
                    peak = peak.max(y[0].abs());
                }
            }
            assert!((peak - expect).abs() < 0.01, "ω {w}: {peak} vs {expect}");
        }
        assert!(Notch::new(0.0, 3.0, dt).is_none());
    }
}
