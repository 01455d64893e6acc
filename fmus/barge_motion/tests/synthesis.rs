//! Synthesised records against independent references: the response-spectrum integral,
//! an independent numpy synthesis, reproducibility by seed.

use seakeeping::rao::RaoTable;
use seakeeping::sea::{Jonswap, SeaState, FIG4_PRESETS};
use seakeeping::stats::std_dev;
use seakeeping::synth::{generate, generate_preset};

/// σ² = ∫ |RAO(ω)|² S(ω) dω by Simpson's rule on a fine ω grid (0.005 … 4 rad/s, 40,000
/// intervals) — independent of the FFT grid, the phases and the synthesis code.
fn response_std(sea: &SeaState, rao: &RaoTable) -> (f64, f64) {
    let j = Jonswap::new(sea);
    let (a, b, n) = (0.005, 4.0, 40_000usize);
    let h = (b - a) / n as f64;
    let (mut vh, mut vp) = (0.0, 0.0);
    for i in 0..=n {
        let w = a + i as f64 * h;
        let c = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let s = j.density(w);
        vh += c * rao.heave(w).norm_sqr() * s;
        vp += c * rao.pitch(w).norm_sqr() * s;
    }
    ((vh * h / 3.0).sqrt(), (vp * h / 3.0).sqrt())
}

#[test]
fn std_matches_response_spectrum_integral_all_presets() {
    let rao = RaoTable::embedded_default();
    println!(
        "preset  Tp   Hs   heave std [m] (series / integral)   pitch std [deg] (series / integral)"
    );
    for p in FIG4_PRESETS.iter() {
        let s = generate_preset(p, &rao);
        let (zh, zp) = (std_dev(&s.heave_m), std_dev(&s.pitch_rad));
        let (ih, ip) = response_std(&p.sea, &rao);
        println!(
            "{:>4} {:>5} {:>4}   {:.4} / {:.4}   {:.4} / {:.4}",
            p.index,
            p.sea.tp_s,
            p.sea.hs_m,
            zh,
            ih,
            zp.to_degrees(),
            ip.to_degrees()
        );
        assert!(
            (zh / ih - 1.0).abs() < 0.01,
            "preset {}: heave {zh} vs {ih}",
            p.index
        );
        assert!(
            (zp / ip - 1.0).abs() < 0.01,
            "preset {}: pitch {zp} vs {ip}",
            p.index
        );
    }
}

#[test]
fn test_sea_std_matches_an_independent_numpy_synthesis() {
    // Reference: the same JONSWAP spectrum (DNV form, γ 3.3) and RAO table synthesised
    // independently in numpy (deterministic amplitudes, 20 000 samples at 0.1 s, seed 12345):
    // Hs 3 / Tp 12: heave std 0.314 m, pitch std 0.684°.
    let rao = RaoTable::embedded_default();
    let sea = SeaState {
        hs_m: 3.0,
        tp_s: 12.0,
        gamma: 3.3,
    };
    let s = generate(&sea, &rao, 12345, 2000.0, 0.1);
    let (zh, zp) = (std_dev(&s.heave_m), std_dev(&s.pitch_rad).to_degrees());
    println!(
        "Hs3/Tp12 seed 12345: heave std {zh:.4} m, pitch std {zp:.4} deg, wave std {:.4} m",
        std_dev(&s.wave_m)
    );
    assert!((zh - 0.314).abs() < 0.01, "{zh}");
    assert!((zp - 0.684).abs() < 0.02, "{zp}");
}

#[test]
fn presets_reproducible_and_seeds_differ() {
    let rao = RaoTable::embedded_default();
    for p in FIG4_PRESETS.iter() {
        let a = generate_preset(p, &rao);
        let b = generate_preset(p, &rao);
        assert_eq!(a.heave_m.len(), 20_000);
        // bit-identical
        assert!(a
            .heave_m
            .iter()
            .zip(&b.heave_m)
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a
            .pitch_rad
            .iter()
            .zip(&b.pitch_rad)
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(a, b);
        let c = generate(&p.sea, &rao, p.seed + 1000, 2000.0, 0.1);
        let diff = a
            .heave_m
            .iter()
            .zip(&c.heave_m)
            .filter(|(x, y)| x != y)
            .count();
        assert!(
            diff > 19_000,
            "preset {}: seeds give nearly the same record",
            p.index
        );
        // same spectrum ⇒ same std within the discretisation (deterministic amplitudes)
        assert!((std_dev(&a.heave_m) / std_dev(&c.heave_m) - 1.0).abs() < 1e-9);
    }
}
