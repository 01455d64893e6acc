//! Barge seakeeping in head seas (Zhang et al. 2023, Sect. 2.3, Fig. 4, Table 1), with no FMI:
//! the library behind the `barge_motion` FMU, the Wiener predictor and the training tool.
//!
//! * [`sea`]: JONSWAP spectrum and the nine Fig. 4 sea states;
//! * [`rao`]: the Capytaine RAO table (140 × 56 m box, 3.6 m draft) and its interpolation;
//! * [`synth`]: seeded irregular-sea synthesis of heave, pitch and their exact rates;
//! * [`stats`]: the standard deviation of a record;
//! * [`lifter_dz`]: vertical motion of a lifter at x on the barge (paper Eq. 3).
//!
//! Sign conventions: heave positive up [m]; pitch in the PAPER's convention (Eq. 3, positive
//! raises the +x end) [rad]; head seas, waves travel towards +x. The RAO table itself keeps
//! Capytaine's convention (θ_paper = −θ_table).
#![forbid(unsafe_code)]

pub mod rao;
pub mod sea;
pub mod stats;
pub mod synth;

pub use rao::{RaoError, RaoTable};
pub use rustfft::num_complex::Complex64;
pub use sea::{jonswap, Preset, Role, SeaState, FIG4_PRESETS};
pub use synth::{generate, BargeSeries};

/// Vertical displacement [m] of a point at longitudinal position `x_m` [m] from the centre of
/// gravity, for barge heave `heave_m` [m] and pitch `pitch_rad` [rad] in the paper's convention:
///
/// Δz = z_b + x·θ  (first-order form of Eq. 3, z′ = x·sin θ + z_b; the relative difference
/// θ²/6 is below 1e-4 for |θ| < 1.4°, and linear RAO theory is first order anyway).
pub fn lifter_dz(heave_m: f64, pitch_rad: f64, x_m: f64) -> f64 {
    heave_m + x_m * pitch_rad
}

#[cfg(test)]
mod tests {
    #[test]
    fn lifter_dz_sign() {
        // positive paper pitch raises the +x end
        assert_eq!(super::lifter_dz(0.0, 0.01, 40.0), 0.4);
        assert_eq!(super::lifter_dz(0.5, 0.01, -40.0), 0.5 - 0.4);
    }
}
