//! The spectrum of a sampled signal and its RMS per frequency band: Welch's method (segments
//! of 1024 samples, Hann window, 50 % overlap), one-sided, in unit²/(rad/s), evaluated by
//! direct DFT on the bins up to 2 rad/s; band RMS = √(Σ PSD Δω) over the band.

/// Welch segment [samples].
const SEGMENT: usize = 1024;
/// Highest frequency of the spectrum [rad/s].
pub const OMEGA_MAX: f64 = 2.0;
/// Bands whose RMS the report gives [rad/s].
pub const BANDS: [(f64, f64, &str); 3] = [
    (0.3, 0.8, "wave band"),
    (0.8, 1.1, "between"),
    (1.1, 1.6, "sling-suspension resonance"),
];

/// One-sided PSD of `x` sampled at `dt_s`: (ω [rad/s], PSD [unit²/(rad/s)]).
pub fn welch(x: &[f64], dt_s: f64) -> Vec<(f64, f64)> {
    let l = SEGMENT.min(x.len());
    if l < 64 {
        return Vec::new();
    }
    let hop = l / 2;
    let n_seg = (x.len() - l) / hop + 1;
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let win: Vec<f64> = (0..l)
        .map(|t| (std::f64::consts::PI * t as f64 / l as f64).sin().powi(2))
        .collect();
    let sw2: f64 = win.iter().map(|w| w * w).sum();
    let d_omega = 2.0 * std::f64::consts::PI / (l as f64 * dt_s);
    let k_max = (OMEGA_MAX / d_omega) as usize;
    (1..=k_max)
        .map(|k| {
            let w = k as f64 * d_omega;
            let mut p = 0.0;
            for s in 0..n_seg {
                let (mut re, mut im) = (0.0, 0.0);
                for (t, v) in x[s * hop..s * hop + l].iter().enumerate() {
                    let ph = w * t as f64 * dt_s;
                    re += win[t] * (v - mean) * ph.cos();
                    im += win[t] * (v - mean) * ph.sin();
                }
                p += re * re + im * im;
            }
            // 2 |X|² / (L Σw²) per bin is the bin's variance; divide by Δω for the density.
            (w, 2.0 * p / (n_seg as f64 * l as f64 * sw2) / d_omega)
        })
        .collect()
}

/// RMS of a PSD over [lo, hi) rad/s.
pub fn band_rms(psd: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    let dw = if psd.len() > 1 {
        psd[1].0 - psd[0].0
    } else {
        0.0
    };
    psd.iter()
        .filter(|(w, _)| *w >= lo && *w < hi)
        .map(|(_, p)| p * dw)
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sinusoid of amplitude A at ω0 puts A²/2 into the band around ω0 and nothing elsewhere.
    #[test]
    fn welch_band_rms_of_a_sinusoid() {
        let (a, w0) = (0.3, 1.29);
        let x: Vec<f64> = (0..6000).map(|k| a * (w0 * k as f64 * 0.1).sin()).collect();
        let psd = welch(&x, 0.1);
        let rms = band_rms(&psd, 1.1, 1.6);
        assert!((rms / (a / 2f64.sqrt()) - 1.0).abs() < 0.02, "{rms}");
        assert!(band_rms(&psd, 0.3, 0.8) < 0.01 * rms);
    }
}
