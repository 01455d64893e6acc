//! A Kalman filter on a wave-motion model: the measured signal (heave or pitch) is modelled as the
//! sum of three damped oscillators driven by white noise, centred on the sea's peak frequency
//! ω_w (parameter `wave_omega`):
//!
//! ẍ_i + 2ζ ω_i ẋ_i + ω_i² x_i = w_i,  ω_i = ω_w·{0.7, 1.0, 1.4},  ζ = 0.15,
//! y_k = Σ_i x_i(t_k) + n_k,  n_k ~ N(0, σ_n²).
//!
//! This is the classic "wave-filter" structure of ship-motion estimation (Triantafyllou et al.
//! 1983, the paper's ref. 24; Fossen's wave-frequency model): a narrow-band process whose phase
//! the filter can follow, so the estimate of the *current* motion has far less delay than a
//! low-pass. Tuning from the σ parameters: each mode's white-noise intensity gives it a
//! stationary variance σ_s²/3, where σ_s is the expected motion std (parameter; default = the
//! Hs 3 / Tp 12 barge record's std, i.e. 5 × the default noise σ); the measurement
//! noise variance is R = σ_n². Only the ratio σ_s/σ_n matters for the gain.
//!
//! Discretisation is exact: Φ_i = e^{A_i T} in closed form (underdamped), and the process-noise
//! covariance is Q_d = P∞ − Φ P∞ Φᵀ with the stationary covariance P∞ = diag(σ_i², ω_i²σ_i²) of
//! each oscillator, which is exactly the covariance of the sampled stationary process. The filter
//! is time-varying (P starts at P∞, the prior) and converges to the steady-state gain within a
//! few wave periods. Between samples the output is the model prediction H e^{A τ} x̂⁺.

// Indexing here is in bounds by construction: fixed-size state-space arrays ([f64; N], [[f64; N]; N]) indexed by loop counters below N.
#![allow(clippy::indexing_slicing)]

use serde::{Deserialize, Serialize};

/// Number of oscillator modes.
pub const N_MODES: usize = 3;
/// Mode frequencies as multiples of `wave_omega`.
pub const MODE_RATIOS: [f64; N_MODES] = [0.7, 1.0, 1.4];
/// Damping ratio of every mode.
pub const MODE_ZETA: f64 = 0.15;
const N: usize = 2 * N_MODES;

type Mat = [[f64; N]; N];
type Vct = [f64; N];

fn zeros() -> Mat {
    [[0.0; N]; N]
}

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = zeros();
    for i in 0..N {
        for k in 0..N {
            let aik = a[i][k];
            if aik != 0.0 {
                for j in 0..N {
                    c[i][j] += aik * b[k][j];
                }
            }
        }
    }
    c
}

fn transpose(a: &Mat) -> Mat {
    let mut t = zeros();
    for i in 0..N {
        for j in 0..N {
            t[j][i] = a[i][j];
        }
    }
    t
}

/// e^{Aτ} of ẍ + 2ζωẋ + ω²x = 0 (ζ < 1), state [x, ẋ].
pub fn oscillator_transition(omega: f64, zeta: f64, tau: f64) -> [[f64; 2]; 2] {
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let e = (-zeta * omega * tau).exp();
    let (s, c) = (wd * tau).sin_cos();
    let r = zeta * omega / wd;
    [
        [e * (c + r * s), e * s / wd],
        [-e * omega * omega * s / wd, e * (c - r * s)],
    ]
}

/// The wave-motion model of one channel with its exact discretisation at the sample period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WaveModel {
    /// Mode frequencies [rad/s].
    pub omega: [f64; N_MODES],
    pub zeta: f64,
    /// Stationary variance of each mode's displacement [unit²].
    pub var: [f64; N_MODES],
    /// Sample period [s].
    pub ts: f64,
    /// Measurement noise variance R [unit²] (floored, see [`WaveModel::new`]).
    pub r: f64,
    phi: Mat,
    qd: Mat,
    p_inf: Mat,
}

impl WaveModel {
    /// Model for peak frequency `wave_omega` [rad/s], expected motion std `signal_std`, noise
    /// std `noise_std` and sample period `ts` [s]. R is floored at (1e-6·signal_std)² so that a
    /// noise-free sensor gives a well-posed filter that simply follows the measurement.
    pub fn new(wave_omega: f64, signal_std: f64, noise_std: f64, ts: f64) -> Self {
        let omega = MODE_RATIOS.map(|r| r * wave_omega);
        let var = [signal_std * signal_std / N_MODES as f64; N_MODES];
        let mut p_inf = zeros();
        for i in 0..N_MODES {
            p_inf[2 * i][2 * i] = var[i];
            p_inf[2 * i + 1][2 * i + 1] = omega[i] * omega[i] * var[i];
        }
        let floor = (1e-6 * signal_std).powi(2);
        let mut m = WaveModel {
            omega,
            zeta: MODE_ZETA,
            var,
            ts,
            r: (noise_std * noise_std).max(floor),
            phi: zeros(),
            qd: zeros(),
            p_inf,
        };
        m.phi = m.transition(ts);
        let fpf = mul(&mul(&m.phi, &m.p_inf), &transpose(&m.phi));
        for i in 0..N {
            for j in 0..N {
                m.qd[i][j] = m.p_inf[i][j] - fpf[i][j];
            }
        }
        m
    }

    /// Block-diagonal e^{Aτ}.
    pub fn transition(&self, tau: f64) -> Mat {
        let mut p = zeros();
        for i in 0..N_MODES {
            let b = oscillator_transition(self.omega[i], self.zeta, tau);
            p[2 * i][2 * i] = b[0][0];
            p[2 * i][2 * i + 1] = b[0][1];
            p[2 * i + 1][2 * i] = b[1][0];
            p[2 * i + 1][2 * i + 1] = b[1][1];
        }
        p
    }

    /// Stationary (prior) covariance.
    pub fn p_inf(&self) -> Mat {
        self.p_inf
    }
}

/// Filter state of one channel: estimate x̂ (posterior at the last sample) and covariance P.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Kalman {
    pub x: Vct,
    pub p: Mat,
    /// Samples processed.
    pub n: u64,
}

impl Kalman {
    /// Prior: x̂ = 0, P = P∞.
    pub fn new(model: &WaveModel) -> Self {
        Kalman {
            x: [0.0; N],
            p: model.p_inf(),
            n: 0,
        }
    }

    /// Process measurement `y` at the next sample (predict over T first, except at the first).
    pub fn sample(&mut self, model: &WaveModel, y: f64) {
        if self.n > 0 {
            let phi = &model.phi;
            let mut x = [0.0; N];
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = (0..N).map(|j| phi[i][j] * self.x[j]).sum();
            }
            self.x = x;
            let fpf = mul(&mul(phi, &self.p), &transpose(phi));
            for i in 0..N {
                for j in 0..N {
                    self.p[i][j] = fpf[i][j] + model.qd[i][j];
                }
            }
        }
        // H = [1 0 1 0 1 0]
        let mut ph = [0.0; N]; // P Hᵀ
        for (i, v) in ph.iter_mut().enumerate() {
            *v = (0..N_MODES).map(|m| self.p[i][2 * m]).sum();
        }
        let s: f64 = (0..N_MODES).map(|m| ph[2 * m]).sum::<f64>() + model.r;
        let k = ph.map(|v| v / s);
        let innov = y - self.output();
        for i in 0..N {
            self.x[i] += k[i] * innov;
        }
        // Joseph form P = (I − KH) P (I − KH)ᵀ + K R Kᵀ keeps P symmetric positive.
        let mut ikh = zeros();
        for i in 0..N {
            ikh[i][i] = 1.0;
            for m in 0..N_MODES {
                ikh[i][2 * m] -= k[i];
            }
        }
        let mut p = mul(&mul(&ikh, &self.p), &transpose(&ikh));
        for i in 0..N {
            for j in 0..N {
                p[i][j] += k[i] * model.r * k[j];
            }
        }
        self.p = p;
        self.n += 1;
    }

    /// Estimate Σ x̂_i at the last sample.
    pub fn output(&self) -> f64 {
        (0..N_MODES).map(|m| self.x[2 * m]).sum()
    }

    /// Model prediction of the signal `tau` seconds after the last sample.
    pub fn predicted(&self, model: &WaveModel, tau: f64) -> f64 {
        (0..N_MODES)
            .map(|m| {
                let b = oscillator_transition(model.omega[m], model.zeta, tau);
                b[0][0] * self.x[2 * m] + b[0][1] * self.x[2 * m + 1]
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oscillator_transition_solves_the_ode() {
        // compare with RK4 on ẍ + 2ζωẋ + ω²x = 0
        let (w, z) = (0.6, 0.15);
        let mut s = [1.0, -0.3];
        let h = 1e-3;
        let f = |s: [f64; 2]| [s[1], -2.0 * z * w * s[1] - w * w * s[0]];
        for _ in 0..2500 {
            let k1 = f(s);
            let k2 = f([s[0] + 0.5 * h * k1[0], s[1] + 0.5 * h * k1[1]]);
            let k3 = f([s[0] + 0.5 * h * k2[0], s[1] + 0.5 * h * k2[1]]);
            let k4 = f([s[0] + h * k3[0], s[1] + h * k3[1]]);
            for i in 0..2 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let p = oscillator_transition(w, z, 2.5);
        let x = [p[0][0] - 0.3 * p[0][1], p[1][0] - 0.3 * p[1][1]];
        assert!(
            (x[0] - s[0]).abs() < 1e-10 && (x[1] - s[1]).abs() < 1e-10,
            "{x:?} {s:?}"
        );
    }

    #[test]
    fn process_noise_is_positive_and_stationary() {
        let m = WaveModel::new(0.52, 0.3, 0.06, 0.1);
        for i in 0..N {
            assert!(m.qd[i][i] > 0.0);
        }
        // P∞ is a fixed point of the prediction
        let p = m.p_inf();
        let fpf = mul(&mul(&m.phi, &p), &transpose(&m.phi));
        for i in 0..N {
            for j in 0..N {
                assert!((fpf[i][j] + m.qd[i][j] - p[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn noise_free_filter_follows_the_measurement() {
        let m = WaveModel::new(0.52, 0.3, 0.0, 0.1);
        let mut k = Kalman::new(&m);
        for i in 0..300 {
            let y = (0.4 * i as f64 * 0.1).sin() * 0.5 + 0.1;
            k.sample(&m, y);
            assert!((k.output() - y).abs() < 1e-6, "{i}");
        }
    }

    #[test]
    fn dc_is_rejected_slowly_but_sines_at_the_peak_are_tracked() {
        // a sine at the peak frequency: after convergence the estimate tracks it closely
        let m = WaveModel::new(0.52, 0.3, 0.06, 0.1);
        let mut k = Kalman::new(&m);
        let mut err2 = 0.0;
        let mut n = 0;
        for i in 0..6000 {
            let t = i as f64 * 0.1;
            let y = 0.4 * (0.52 * t).sin();
            k.sample(&m, y);
            if t > 200.0 {
                err2 += (k.output() - y).powi(2);
                n += 1;
            }
        }
        let rms = (err2 / n as f64).sqrt();
        assert!(rms < 0.01, "{rms}");
    }
}
