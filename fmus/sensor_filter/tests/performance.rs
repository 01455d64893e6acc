//! Measured behaviour of the sensor FMU against independent references: Eq. 21 phase delay by
//! sine fit vs the closed form, DC gain, noise σ, residual noise vs the white-noise integral, and
//! the Kalman observer's delay / residual noise vs the low-pass on synthesised barge records.
//! Run with `--nocapture` to see the table that README.md quotes.

use barge_motion::interp::Periodic;
use fmi2_export::{InstantiateContext, Model, NoLog, Values};
use seakeeping::rao::RaoTable;
use seakeeping::sea::fig4_preset;
use seakeeping::stats::std_dev;
use seakeeping::synth::generate_preset;
use sensor_filter::fmu::vr;
use sensor_filter::lowpass::phase_delay;
use sensor_filter::SensorFilter;

struct Run {
    t: Vec<f64>,
    /// per output vr: series
    out: std::collections::BTreeMap<u32, Vec<f64>>,
}

/// Drive the FMU from t = 0 with step h for n steps; `input(t)` gives (heave, pitch) at t.
fn drive(
    set: impl FnOnce(&mut Values),
    h: f64,
    n: usize,
    input: impl Fn(f64) -> (f64, f64),
) -> Run {
    let md = SensorFilter::description();
    let mut v = Values::from_description(&md);
    let ctx = InstantiateContext {
        instance_name: "s",
        resource_dir: None,
    };
    let mut m = SensorFilter::instantiate(&ctx, &mut v, &mut NoLog).unwrap();
    set(&mut v);
    let (a, b) = input(0.0);
    v.set_real(vr::HEAVE, a);
    v.set_real(vr::PITCH, b);
    m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap();
    let keys = [
        vr::HEAVE_NOISY,
        vr::PITCH_NOISY,
        vr::HEAVE_LOWPASS,
        vr::PITCH_LOWPASS,
        vr::HEAVE_KALMAN,
        vr::PITCH_KALMAN,
        vr::HEAVE_FILTERED,
        vr::PITCH_FILTERED,
    ];
    let mut run = Run {
        t: vec![],
        out: keys.iter().map(|k| (*k, vec![])).collect(),
    };
    for k in 0..n {
        let t = k as f64 * h;
        let (a, b) = input(t);
        v.set_real(vr::HEAVE, a);
        v.set_real(vr::PITCH, b);
        m.update_outputs(&mut v, t).unwrap();
        m.do_step(&mut v, t, h, &mut NoLog).unwrap();
        run.t.push((k + 1) as f64 * h);
        for (key, s) in run.out.iter_mut() {
            s.push(v.real(*key));
        }
    }
    run
}

/// Least-squares fit y ≈ a sin ωt + b cos ωt + c over t ≥ t_min: (amplitude, phase) with
/// y = A sin(ωt + φ).
fn sine_fit(t: &[f64], y: &[f64], w: f64, t_min: f64) -> (f64, f64) {
    let mut ata = [[0.0f64; 3]; 3];
    let mut aty = [0.0f64; 3];
    for (ti, yi) in t.iter().zip(y) {
        if *ti < t_min {
            continue;
        }
        let r = [(w * ti).sin(), (w * ti).cos(), 1.0];
        for i in 0..3 {
            aty[i] += r[i] * yi;
            for j in 0..3 {
                ata[i][j] += r[i] * r[j];
            }
        }
    }
    // 3x3 solve by Cramer's rule
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(ata);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = ata;
        for i in 0..3 {
            m[i][k] = aty[i];
        }
        *xk = det(m) / d;
    }
    ((x[0] * x[0] + x[1] * x[1]).sqrt(), x[1].atan2(x[0]))
}

/// Lag L [s] maximising the correlation of est(t) with truth(t − L), L on the grid of h, refined
/// by a parabola through the peak.
fn xcorr_lag(est: &[f64], truth: &[f64], h: f64, skip: usize, max_lag: usize) -> f64 {
    let corr = |l: usize| -> f64 {
        let n = est.len();
        let (mut s, mut c) = (0.0, 0usize);
        for i in skip.max(l)..n {
            s += est[i] * truth[i - l];
            c += 1;
        }
        s / c as f64
    };
    let cs: Vec<f64> = (0..=max_lag).map(corr).collect();
    let (mut bi, mut bv) = (0usize, f64::MIN);
    for (i, c) in cs.iter().enumerate() {
        if *c > bv {
            bv = *c;
            bi = i;
        }
    }
    let frac = if bi > 0 && bi < max_lag {
        let (a, b, c) = (cs[bi - 1], cs[bi], cs[bi + 1]);
        0.5 * (a - c) / (a - 2.0 * b + c)
    } else {
        0.0
    };
    (bi as f64 + frac) * h
}

#[test]
fn lowpass_phase_delay_matches_closed_form() {
    let (h, ts) = (0.005, 0.1);
    println!("Tp [s]  closed-form delay [s]  measured (sine fit) [s]  - hold T/2 [s]  gain (measured / |H|·sinc)");
    for tp in [8.0, 12.0, 16.0] {
        let w = 2.0 * std::f64::consts::PI / tp;
        let r = drive(
            |v| {
                v.set_real(vr::NOISE_HEAVE, 0.0);
                v.set_real(vr::NOISE_PITCH, 0.0);
            },
            h,
            (400.0 / h) as usize,
            |t| ((w * t).sin(), 0.01 * (w * t).sin()),
        );
        let (amp, ph) = sine_fit(&r.t, &r.out[&vr::HEAVE_LOWPASS], w, 60.0);
        let delay = -ph / w;
        let expect = phase_delay(w, 0.8);
        let x = w * ts / 2.0;
        let gain_expect = 0.8f64.powi(2) / (0.8f64.powi(2) + w * w) * x.sin() / x;
        println!(
            "{tp:>5}  {expect:>10.4}  {delay:>10.4}  {:>10.4}  {:.4} / {:.4}",
            delay - ts / 2.0,
            amp,
            gain_expect
        );
        // the sample-and-hold adds T/2 to the delay of the continuous filter
        assert!(
            (delay - ts / 2.0 - expect).abs() < 0.005,
            "Tp {tp}: {delay} vs {expect} + T/2"
        );
        assert!(
            (amp / gain_expect - 1.0).abs() < 0.002,
            "Tp {tp}: gain {amp} vs {gain_expect}"
        );
        // pitch channel identical up to scale
        let (amp_p, ph_p) = sine_fit(&r.t, &r.out[&vr::PITCH_LOWPASS], w, 60.0);
        assert!((amp_p / amp - 0.01).abs() < 1e-6 && (ph_p - ph).abs() < 1e-6);
    }
}

#[test]
fn dc_gain_is_one() {
    let r = drive(
        |v| {
            v.set_real(vr::NOISE_HEAVE, 0.0);
            v.set_real(vr::NOISE_PITCH, 0.0);
        },
        0.005,
        10_000,
        |_| (0.7, -0.02),
    );
    let last = |k: u32| *r.out[&k].last().unwrap();
    assert!(
        (last(vr::HEAVE_LOWPASS) - 0.7).abs() < 1e-12
            && (last(vr::PITCH_LOWPASS) + 0.02).abs() < 1e-12
    );
    // steady-state start: the low-pass starts at the first measurement, no transient
    assert!(r.out[&vr::HEAVE_LOWPASS]
        .iter()
        .all(|y| (y - 0.7).abs() < 1e-12));
}

#[test]
fn noise_sigma_measured_vs_set_and_residual_noise() {
    let (sh, sp) = (0.063, 2.39e-3);
    let r = drive(|_| {}, 0.1, 20_000, |_| (0.0, 0.0));
    let (mh, mp) = (
        std_dev(&r.out[&vr::HEAVE_NOISY]),
        std_dev(&r.out[&vr::PITCH_NOISY]),
    );
    println!("noise std measured: heave {mh:.5} m (set {sh}), pitch {mp:.3e} rad (set {sp})");
    // standard error of a std estimate from 20,000 samples: 0.5 %
    assert!((mh / sh - 1.0).abs() < 0.02 && (mp / sp - 1.0).abs() < 0.02);
    // residual noise after Eq. 21: continuous white-noise integral σ·√(T ωn / 4)
    let lp = std_dev(&r.out[&vr::HEAVE_LOWPASS][100..]) / sh;
    let theory = (0.1f64 * 0.8 / 4.0).sqrt();
    println!("low-pass residual noise {lp:.4} sigma (white-noise integral {theory:.4})");
    assert!((lp / theory - 1.0).abs() < 0.06, "{lp} vs {theory}");
    // seed changes the noise, same seed reproduces it bit for bit
    let r2 = drive(|_| {}, 0.1, 2000, |_| (0.0, 0.0));
    let r3 = drive(|v| v.set_integer(vr::SEED, 99), 0.1, 2000, |_| (0.0, 0.0));
    assert!(r2.out[&vr::HEAVE_NOISY]
        .iter()
        .zip(&r.out[&vr::HEAVE_NOISY])
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(
        r3.out[&vr::HEAVE_NOISY]
            .iter()
            .zip(&r2.out[&vr::HEAVE_NOISY])
            .filter(|(a, b)| a != b)
            .count()
            > 1990
    );
}

#[test]
fn outputs_do_not_depend_on_the_communication_step() {
    // same sample grid: the 0.1 s sample values agree for h = 5 ms and h = 50 ms
    let input = |t: f64| ((0.5 * t).sin(), 0.01 * (0.3 * t).cos());
    let a = drive(|v| v.set_integer(vr::ESTIMATOR, 1), 0.005, 40_000, input);
    let b = drive(|v| v.set_integer(vr::ESTIMATOR, 1), 0.05, 4_000, input);
    for j in 0..4000 {
        let i = 10 * j + 9; // same time (j+1)*0.05
        for k in [
            vr::HEAVE_NOISY,
            vr::HEAVE_LOWPASS,
            vr::PITCH_KALMAN,
            vr::HEAVE_FILTERED,
        ] {
            assert!((a.t[i] - b.t[j]).abs() < 1e-9);
            assert!(
                (a.out[&k][i] - b.out[&k][j]).abs() < 1e-12,
                "vr {k} at t {}: {} vs {}",
                b.t[j],
                a.out[&k][i],
                b.out[&k][j]
            );
        }
    }
}

/// Kalman vs low-pass on the Hs 3 m barge records (Fig. 4 presets 2, 5, 8).
#[test]
fn kalman_has_less_delay_than_the_lowpass() {
    let rao = RaoTable::embedded_default();
    let h = 0.05;
    let n = (2000.0 / h) as usize;
    println!("| Tp | channel | wave_omega | estimator | lag [s] | rms error / std | residual noise / sigma_n | std ratio |");
    println!("|---|---|---|---|---|---|---|---|");
    for idx in [2u32, 5, 8] {
        let p = fig4_preset(idx).unwrap();
        let s = generate_preset(p, &rao);
        let hv = Periodic {
            dt_s: s.dt_s,
            y: &s.heave_m,
            dy: &s.heave_rate,
        };
        let pv = Periodic {
            dt_s: s.dt_s,
            y: &s.pitch_rad,
            dy: &s.pitch_rate,
        };
        let input = |t: f64| {
            (
                hv.eval(t).map(|x| x.0).unwrap_or(0.0),
                pv.eval(t).map(|x| x.0).unwrap_or(0.0),
            )
        };
        let truth_h: Vec<f64> = (1..=n).map(|k| input(k as f64 * h).0).collect();
        let truth_p: Vec<f64> = (1..=n).map(|k| input(k as f64 * h).1).collect();
        let (sd_h, sd_p) = (std_dev(&truth_h), std_dev(&truth_p));
        for (wlabel, w) in [
            ("2pi/12", 2.0 * std::f64::consts::PI / 12.0),
            ("2pi/Tp", 2.0 * std::f64::consts::PI / p.sea.tp_s),
        ] {
            if idx == 5 && wlabel == "2pi/Tp" {
                continue;
            }
            // noise 0.2 x the record's std (the default's rule), Kalman tuned to the record's std
            let set = |v: &mut Values| {
                v.set_real(vr::NOISE_HEAVE, 0.2 * sd_h);
                v.set_real(vr::NOISE_PITCH, 0.2 * sd_p);
                v.set_real(vr::KALMAN_HEAVE_STD, sd_h);
                v.set_real(vr::KALMAN_PITCH_STD, sd_p);
                v.set_real(vr::WAVE_OMEGA, w);
            };
            let full = drive(set, h, n, input);
            let noise_only = drive(set, h, n, |_| (0.0, 0.0));
            let skip = (100.0 / h) as usize;
            for (ch, truth, sd, keys) in [
                (
                    "heave",
                    &truth_h,
                    sd_h,
                    [vr::HEAVE_LOWPASS, vr::HEAVE_KALMAN],
                ),
                (
                    "pitch",
                    &truth_p,
                    sd_p,
                    [vr::PITCH_LOWPASS, vr::PITCH_KALMAN],
                ),
            ] {
                let mut lags = [0.0; 2];
                let mut errs = [0.0; 2];
                for (e, key) in keys.iter().enumerate() {
                    let est = &full.out[key];
                    let lag = xcorr_lag(est, truth, h, skip, (5.0 / h) as usize);
                    let err = (est[skip..]
                        .iter()
                        .zip(&truth[skip..])
                        .map(|(a, b)| (a - b).powi(2))
                        .sum::<f64>()
                        / (n - skip) as f64)
                        .sqrt()
                        / sd;
                    let resid = std_dev(&noise_only.out[key][skip..]) / (0.2 * sd);
                    let ratio = std_dev(&est[skip..]) / sd;
                    lags[e] = lag;
                    errs[e] = err;
                    let name = if e == 0 { "Eq. 21 low-pass" } else { "Kalman" };
                    println!(
                        "| {} | {ch} | {wlabel} | {name} | {lag:.2} | {err:.3} | {resid:.3} | {ratio:.3} |",
                        p.sea.tp_s
                    );
                }
                if wlabel == "2pi/Tp" || idx == 5 {
                    assert!(
                        lags[1] < 0.5 * lags[0],
                        "Tp {} {ch}: Kalman lag {} vs low-pass {}",
                        p.sea.tp_s,
                        lags[1],
                        lags[0]
                    );
                    assert!(
                        errs[1] < errs[0],
                        "Tp {} {ch}: Kalman error {} vs low-pass {}",
                        p.sea.tp_s,
                        errs[1],
                        errs[0]
                    );
                }
                if idx == 5 {
                    // phase delay of the low-pass at the Tp 12 peak, 2·atan(ω/ωn)/ω = 2.21 s (+ 0.05 s hold)
                    assert!((lags[0] - 2.2).abs() < 0.25, "{}", lags[0]);
                }
            }
        }
    }
}

/// The Kalman observer's delay/noise trade-off at Tp 12: a smaller assumed motion std means less
/// process noise, a smoother estimate and more lag.
#[test]
fn kalman_tuning_tradeoff() {
    let rao = RaoTable::embedded_default();
    let p = fig4_preset(5).unwrap();
    let s = generate_preset(p, &rao);
    let hv = Periodic {
        dt_s: s.dt_s,
        y: &s.heave_m,
        dy: &s.heave_rate,
    };
    let input = |t: f64| (hv.eval(t).map(|x| x.0).unwrap_or(0.0), 0.0);
    let h = 0.05;
    let n = (2000.0 / h) as usize;
    let truth: Vec<f64> = (1..=n).map(|k| input(k as f64 * h).0).collect();
    let sd = std_dev(&truth);
    let skip = (100.0 / h) as usize;
    println!(
        "| kalman_heave_std / true std | lag [s] | rms error / std | residual noise / sigma_n |"
    );
    println!("|---|---|---|---|");
    let mut prev_resid = f64::MAX;
    for f in [1.0, 0.5, 0.25, 0.1] {
        let set = |v: &mut Values| {
            v.set_real(vr::NOISE_HEAVE, 0.2 * sd);
            v.set_real(vr::KALMAN_HEAVE_STD, f * sd);
        };
        let full = drive(set, h, n, input);
        let noise = drive(set, h, n, |_| (0.0, 0.0));
        let est = &full.out[&vr::HEAVE_KALMAN];
        let lag = xcorr_lag(est, &truth, h, skip, (5.0 / h) as usize);
        let err = (est[skip..]
            .iter()
            .zip(&truth[skip..])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / (n - skip) as f64)
            .sqrt()
            / sd;
        let resid = std_dev(&noise.out[&vr::HEAVE_KALMAN][skip..]) / (0.2 * sd);
        println!("| {f} | {lag:.2} | {err:.3} | {resid:.3} |");
        assert!(resid < prev_resid);
        prev_resid = resid;
    }
}
