//! The records as the windowed network sees them: inputs (clean, or noisy + Eq. 21 filtered) and
//! clean targets, the pooled normalisation, and the training windows.

use crate::data::{Record, DT_S};
use sensor_filter::sensor::{Sensor, SensorParams};

/// A record as the network sees it: inputs (possibly noisy + filtered) and clean targets,
/// `[heave_m, pitch_rad]` per sample.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub input: Vec<[f64; 2]>,
    pub target: Vec<[f64; 2]>,
}

/// Noise and filter of the `--noisy` option: the sensor_filter defaults (white noise, Eq. 21
/// low-pass at 0.1 s sampling), `seed` selecting the noise stream. Output k is the filtered
/// value the sensor FMU shows at t_k, after taking sample k.
pub fn noisy_filtered(x: &[[f64; 2]], seed: u64) -> Vec<[f64; 2]> {
    let p = SensorParams {
        seed,
        ..SensorParams::defaults()
    };
    let mut s = Sensor::new(p, 0.0);
    x.iter()
        .enumerate()
        .map(|(k, u)| {
            s.take_sample(*u);
            let o = s.outputs(k as f64 * DT_S);
            [o[0].filtered, o[1].filtered]
        })
        .collect()
}

/// The records as [`Series`]; with `noisy`, inputs are noisy + filtered (noise seed = 1000 +
/// record index, so train and test streams differ).
pub fn series(records: &[Record], noisy: bool) -> Vec<Series> {
    records
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let clean: Vec<[f64; 2]> = r
                .series
                .heave_m
                .iter()
                .zip(&r.series.pitch_rad)
                .map(|(h, p)| [*h, *p])
                .collect();
            Series {
                label: r.label.clone(),
                input: if noisy {
                    noisy_filtered(&clean, 1000 + i as u64)
                } else {
                    clean.clone()
                },
                target: clean,
            }
        })
        .collect()
}

/// Pooled std of the clean training targets per channel: the normalisation divisors.
pub fn pooled_scale(train: &[Series]) -> [f64; 2] {
    let mut out = [0.0; 2];
    for (c, o) in out.iter_mut().enumerate() {
        let all: Vec<f64> = train
            .iter()
            .flat_map(|s| s.target.iter().map(move |v| v[c]))
            .collect();
        *o = seakeeping::stats::std_dev(&all);
    }
    out
}

/// Window ends t usable in a series of length `len`: `n-1 ..= len-1-m`.
pub fn window_ends(len: usize, n: usize, m: usize) -> std::ops::RangeInclusive<usize> {
    (n - 1)..=(len.saturating_sub(m + 1)).max(n - 1)
}

/// Fill `x` (n·2 values) and `y` (2m values, heave then pitch) for the window ending at `t`.
pub(super) fn fill(
    s: &Series,
    t: usize,
    n: usize,
    m: usize,
    scale: [f64; 2],
    x: &mut Vec<f32>,
    y: &mut Vec<f32>,
) {
    for v in &s.input[t + 1 - n..=t] {
        x.push((v[0] / scale[0]) as f32);
        x.push((v[1] / scale[1]) as f32);
    }
    for c in 0..2 {
        for v in &s.target[t + 1..=t + m] {
            y.push((v[c] / scale[c]) as f32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_aligned() {
        let s = Series {
            label: "ramp".into(),
            input: (0..20).map(|k| [k as f64, -(k as f64)]).collect(),
            target: (0..20).map(|k| [k as f64, -(k as f64)]).collect(),
        };
        assert_eq!(window_ends(20, 5, 3), 4..=16);
        let (mut x, mut y) = (vec![], vec![]);
        fill(&s, 4, 5, 3, [1.0, 2.0], &mut x, &mut y);
        assert_eq!(x, vec![0., -0., 1., -0.5, 2., -1., 3., -1.5, 4., -2.]);
        assert_eq!(y, vec![5., 6., 7., -2.5, -3., -3.5]);
    }
}
