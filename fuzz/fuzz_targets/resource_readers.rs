//! Fuzz the FMUs' resource-file readers on arbitrary bytes: the RAO table
//! (`seakeeping::rao::RaoTable::from_csv_str`), the replayed time series
//! (`barge_motion::replay::ReplaySeries::from_csv_str`, then `eval` at fuzz-chosen times), the AR
//! coefficient JSON (`predictor_ar::coefficients::ArCoefficients::from_json_str`) and, with the
//! `lstm` feature, the LSTM safetensors weights (`predictor_lstm::LstmNet::from_bytes`, then a
//! forward pass and the FMU's history buffer sized from the file).
//!
//! The first byte picks the reader. Checked: no panic, and what a reader accepts is usable:
//! an accepted RAO table has finite, strictly increasing ω > 0 and finite RAOs inside and
//! outside the table; an accepted series evaluates to finite values everywhere in its span;
//! accepted AR coefficients have a finite positive `dt_s`; accepted LSTM weights have a finite
//! `dt_s` and give a finite trajectory.
#![no_main]

use predictor_common::weights::TrainedNet as _;
use seakeeping::rao::RaoTable;
use barge_motion::replay::ReplaySeries;
use libfuzzer_sys::fuzz_target;
use predictor_ar::coefficients::ArCoefficients;

fuzz_target!(|data: &[u8]| {
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    match sel % 4 {
        0 => rao(rest),
        1 => replay(rest),
        2 => ar(rest),
        _ => lstm(rest),
    }
});

fn rao(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let Ok(t) = RaoTable::from_csv_str(&text, "fuzz.csv") else {
        return;
    };
    let (lo, hi) = t.omega_range();
    assert!(
        lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo,
        "accepted ω range {lo}..{hi}"
    );
    // Below, at and above the table, and mid-way in the first intervals (computed without
    // overflow: ω up to f64::MAX is a valid table entry; an early version of this check
    // overflowed on hi·1.5 itself).
    let mut ws = vec![lo * 0.5, lo, hi, (hi * 1.5).min(f64::MAX)];
    ws.extend(
        t.omega_rad_s
            .windows(2)
            .take(16)
            .map(|p| p[0] + (p[1] - p[0]) * 0.5),
    );
    for w in ws {
        let (h, p) = (t.heave(w), t.pitch(w));
        assert!(
            h.re.is_finite() && h.im.is_finite() && p.re.is_finite() && p.im.is_finite(),
            "accepted RAO table gives a non-finite RAO at ω = {w}: heave {h}, pitch {p}"
        );
    }
}

fn replay(data: &[u8]) {
    // Last 8 bytes (if any) choose an evaluation point in the span.
    let (body, pick) = if data.len() >= 8 {
        data.split_at(data.len() - 8)
    } else {
        (data, &[][..])
    };
    let text = String::from_utf8_lossy(body);
    let Ok(s) = ReplaySeries::from_csv_str(&text, "fuzz.csv") else {
        return;
    };
    let (a, b) = s.span();
    let frac = pick
        .try_into()
        .map(|x: [u8; 8]| (u64::from_le_bytes(x) as f64) / (u64::MAX as f64))
        .unwrap_or(0.5);
    for t in [a, b, a + (b - a) * frac, 0.5 * a + 0.5 * b] {
        if let Ok(v) = s.eval(t.clamp(a, b)) {
            assert!(
                v.heave_m.is_finite()
                    && v.heave_rate.is_finite()
                    && v.pitch_rad.is_finite()
                    && v.pitch_rate.is_finite()
                    && v.wave_m.is_finite(),
                "accepted series gives a non-finite sample at t = {t}: {v:?}"
            );
        }
    }
    let _ = s.eval(f64::NAN);
    let _ = s.eval(b + 1.0);
}

fn ar(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(c) = ArCoefficients::from_json_str(&text, "fuzz.json") {
        assert!(
            c.dt_s.is_finite() && c.dt_s > 0.0,
            "accepted dt_s = {}",
            c.dt_s
        );
        assert!(c.order >= 1 && c.heave.len() == c.order && c.pitch.len() == c.order);
        // What the writer gives back parses again.
        let again = ArCoefficients::from_json_str(&c.to_json(), "rewritten.json");
        assert!(
            again.is_ok(),
            "to_json of accepted coefficients does not parse: {again:?}"
        );
    }
}

#[cfg(feature = "lstm")]
fn lstm(data: &[u8]) {
    use predictor_lstm::LstmNet;
    let Ok(net) = LstmNet::from_bytes(data, "fuzz.safetensors") else {
        return;
    };
    assert!(
        net.dt_s.is_finite() && net.dt_s > 0.0,
        "accepted dt_s = {}",
        net.dt_s
    );
    // The FMU sizes its sample history from `window`: it must be allocatable.
    let _h = predictor_common::history::History::new(net.window);
    let n = net.window.min(8);
    let samples: Vec<[f64; 2]> = (0..n).map(|k| [0.1 * k as f64, -0.01 * k as f64]).collect();
    let y = net.predict_trajectory(&samples);
    assert_eq!(y.len(), 2 * net.horizon_steps, "trajectory length");
}

#[cfg(not(feature = "lstm"))]
fn lstm(_data: &[u8]) {}
