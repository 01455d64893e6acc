//! Irregular-sea synthesis of barge heave and pitch (paper Sect. 2.3: 2000 s records at 0.1 s).
//!
//! Linear superposition with deterministic amplitudes and seeded random phases:
//!
//! η(t) = Re Σ_j A_j e^{−iω_j t},  A_j = a_j e^{iφ_j},  a_j = √(2 S(ω_j) Δω),
//! z_b(t) = Re Σ_j H(ω_j) A_j e^{−iω_j t},  θ(t) = Re Σ_j P(ω_j) A_j e^{−iω_j t},
//!
//! with ω_j = j·Δω, Δω = 2π/(N·dt), j = 1 … ⌈N/2⌉−1 (no mean, no Nyquist term), N = duration/dt,
//! φ_j uniform on [0, 2π) from `ChaCha8Rng::seed_from_u64(seed)` drawn in order of j, S the
//! JONSWAP spectrum ([`crate::sea`]), H the heave RAO and P the pitch RAO in the paper's
//! convention ([`crate::rao::RaoTable::pitch_paper`]). All samples t_n = n·dt come from one FFT of
//! length N, so the record is exactly one period of the sum: it repeats with period N·dt and has
//! no repetition inside it. Rates are spectral (exact derivatives of the sum: factor −iω_j).
//!
//! Because the amplitudes are deterministic, var(z_b) = Σ |H|² S Δω does not depend on the seed;
//! only the phases (the time history) do.

use crate::rao::RaoTable;
use crate::sea::{Jonswap, SeaState};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::{num_complex::Complex64, FftPlanner};
use serde::{Deserialize, Serialize};

/// A synthesised record on the grid t_n = n·dt_s, n = 0 … N−1, periodic with period N·dt_s.
/// Heave is positive up [m], pitch in the paper's convention (positive raises +x, Eq. 3) [rad].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BargeSeries {
    /// Sample interval [s].
    pub dt_s: f64,
    /// Heave z_b at the centre of gravity [m].
    pub heave_m: Vec<f64>,
    /// Pitch θ, paper convention [rad].
    pub pitch_rad: Vec<f64>,
    /// dz_b/dt [m/s] (spectral, exact).
    pub heave_rate: Vec<f64>,
    /// dθ/dt [rad/s] (spectral, exact).
    pub pitch_rate: Vec<f64>,
    /// Wave elevation η at the barge centre (x = 0), undisturbed incident wave [m].
    pub wave_m: Vec<f64>,
    /// dη/dt [m/s].
    pub wave_rate: Vec<f64>,
}

impl BargeSeries {
    /// `[heave m, pitch rad]` per sample.
    pub fn motion(&self) -> Vec<[f64; 2]> {
        self.heave_m
            .iter()
            .zip(&self.pitch_rad)
            .map(|(h, p)| [*h, *p])
            .collect()
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.heave_m.len()
    }
    /// True for an empty record.
    pub fn is_empty(&self) -> bool {
        self.heave_m.is_empty()
    }
    /// The period N·dt of the record [s].
    pub fn period_s(&self) -> f64 {
        self.len() as f64 * self.dt_s
    }
    /// Time of sample n [s].
    pub fn time(&self, n: usize) -> f64 {
        n as f64 * self.dt_s
    }
}

/// Number of samples for a record of `duration_s` at `dt_s`, `None` unless both are finite,
/// positive and the record has at least 4 samples (and at most 2^28).
pub fn sample_count(duration_s: f64, dt_s: f64) -> Option<usize> {
    if !(duration_s.is_finite() && dt_s.is_finite() && dt_s > 0.0 && duration_s > 0.0) {
        return None;
    }
    let n = (duration_s / dt_s).round();
    if (4.0..=(1u64 << 28) as f64).contains(&n) {
        Some(n as usize)
    } else {
        None
    }
}

/// Synthesise heave, pitch, their rates and the wave elevation for `sea` through `rao`.
///
/// N = round(duration_s/dt_s) samples; Δf = 1/(N·dt_s). Invalid durations/steps (see
/// [`sample_count`]) give an empty series (the FMU validates its parameters before calling).
/// Same arguments ⇒ bit-identical output.
pub fn generate(
    sea: &SeaState,
    rao: &RaoTable,
    seed: u64,
    duration_s: f64,
    dt_s: f64,
) -> BargeSeries {
    let empty = BargeSeries {
        dt_s,
        heave_m: vec![],
        pitch_rad: vec![],
        heave_rate: vec![],
        pitch_rate: vec![],
        wave_m: vec![],
        wave_rate: vec![],
    };
    let Some(n) = sample_count(duration_s, dt_s) else {
        return empty;
    };
    let period = n as f64 * dt_s;
    let dw = 2.0 * std::f64::consts::PI / period;
    let spec = Jonswap::new(sea);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let zero = Complex64::new(0.0, 0.0);
    // Spectra of: wave, wave rate, heave, heave rate, pitch, pitch rate.
    let mut bins = vec![vec![zero; n]; 6];
    for j in 1..n.div_ceil(2) {
        let phi = 2.0 * std::f64::consts::PI * rng.gen::<f64>();
        let w = j as f64 * dw;
        let a = (2.0 * spec.density(w) * dw).sqrt();
        let amp = Complex64::from_polar(a, phi);
        let d = Complex64::new(0.0, -w); // d/dt of e^{-iωt}
        let h = rao.heave(w) * amp;
        let p = rao.pitch_paper(w) * amp;
        bins[0][j] = amp;
        bins[1][j] = d * amp;
        bins[2][j] = h;
        bins[3][j] = d * h;
        bins[4][j] = p;
        bins[5][j] = d * p;
    }
    // x[n] = Σ_j X_j e^{-2πi jn/N} = Σ_j X_j e^{-iω_j t_n}: rustfft's forward transform.
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(6);
    for mut b in bins {
        fft.process(&mut b);
        out.push(b.iter().map(|c| c.re).collect());
    }
    let mut it = out.into_iter();
    let mut next = || it.next().unwrap_or_default();
    let wave_m = next();
    let wave_rate = next();
    let heave_m = next();
    let heave_rate = next();
    let pitch_rad = next();
    let pitch_rate = next();
    BargeSeries {
        dt_s,
        heave_m,
        pitch_rad,
        heave_rate,
        pitch_rate,
        wave_m,
        wave_rate,
    }
}

/// The 2000 s / 0.1 s record of a Fig. 4 preset with the embedded RAO table (the paper's
/// data set, Sect. 2.3).
pub fn generate_preset(preset: &crate::sea::Preset, rao: &RaoTable) -> BargeSeries {
    generate(&preset.sea, rao, preset.seed, 2000.0, 0.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::stats::std_dev;

    #[test]
    fn wave_std_is_hs_over_four_and_mean_zero() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let s = generate(&sea, &RaoTable::embedded_default(), 7, 2000.0, 0.1);
        assert_eq!(s.len(), 20_000);
        assert!(
            (std_dev(&s.wave_m) / 0.75 - 1.0).abs() < 0.002,
            "{}",
            std_dev(&s.wave_m)
        );
        assert!(s.heave_m.iter().sum::<f64>().abs() / 20_000.0 < 1e-12);
    }

    #[test]
    fn spectral_rate_matches_finite_difference() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let s = generate(&sea, &RaoTable::embedded_default(), 3, 2000.0, 0.1);
        let n = s.len();
        let mut err = 0.0f64;
        for i in 0..n {
            let (a, b) = (s.heave_m[(i + n - 1) % n], s.heave_m[(i + 1) % n]);
            err = err.max(((b - a) / 0.2 - s.heave_rate[i]).abs());
        }
        // central difference error ~ h²ω²/6 · |ż| ≲ 1e-3 · 0.5 m/s
        assert!(err < 2e-3, "{err}");
    }

    #[test]
    fn invalid_grid_gives_empty_series() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let r = RaoTable::embedded_default();
        assert!(generate(&sea, &r, 1, 2000.0, 0.0).is_empty());
        assert!(generate(&sea, &r, 1, f64::NAN, 0.1).is_empty());
        assert!(generate(&sea, &r, 1, 0.2, 0.1).is_empty());
    }
}
