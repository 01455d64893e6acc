//! White Gaussian measurement noise, counter-based: the pair of N(0, 1) draws for sample k is a
//! pure function of (seed, k) — ChaCha8 seeded with `seed`, positioned at word 4k, two u64 through
//! Box–Muller. So the noise does not depend on the communication step, FMU states need only the
//! sample counter, and the same seed gives bit-identical noise.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Two independent standard normal values for sample `k` (heave, pitch).
pub fn gaussian_pair(seed: u64, k: u64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_word_pos(u128::from(k) * 4);
    let scale = 1.0 / (1u64 << 53) as f64;
    let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) * scale; // (0, 1]
    let u2 = (rng.next_u64() >> 11) as f64 * scale; // [0, 1)
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
    (r * c, r * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_whiteness_and_independence() {
        let n = 200_000u64;
        let (mut s1, mut s2, mut q1, mut q2, mut c12, mut ac) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut prev = 0.0;
        for k in 0..n {
            let (a, b) = gaussian_pair(42, k);
            s1 += a;
            s2 += b;
            q1 += a * a;
            q2 += b * b;
            c12 += a * b;
            ac += a * prev;
            prev = a;
        }
        let nf = n as f64;
        // standard errors: mean 1/√n = 0.0022, variance √(2/n) = 0.0032
        assert!((s1 / nf).abs() < 0.01 && (s2 / nf).abs() < 0.01);
        assert!(
            (q1 / nf - 1.0).abs() < 0.015 && (q2 / nf - 1.0).abs() < 0.015,
            "{} {}",
            q1 / nf,
            q2 / nf
        );
        assert!((c12 / nf).abs() < 0.01 && (ac / nf).abs() < 0.01);
    }

    #[test]
    fn pure_function_of_seed_and_index() {
        assert_eq!(gaussian_pair(7, 12345), gaussian_pair(7, 12345));
        assert_ne!(gaussian_pair(7, 12345), gaussian_pair(8, 12345));
        assert_ne!(gaussian_pair(7, 12345), gaussian_pair(7, 12346));
    }
}
