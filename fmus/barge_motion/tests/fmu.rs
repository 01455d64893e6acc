//! The barge_motion FMU through the `Model` trait (no FFI): smoothness at 5 ms steps, oracle
//! shift, replay round trip and errors, reproducibility, state serialisation.

use barge_motion::fmu::vr;
use barge_motion::replay::write_csv;
use barge_motion::BargeMotion;
use fmi2_export::{InstantiateContext, Model, ModelError, NoLog, Values};
use seakeeping::rao::RaoTable;
use seakeeping::synth::generate;
use seakeeping::SeaState;
use std::path::Path;

fn res() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/resources"))
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("barge_motion_test_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Instantiate, let `set` change parameters, exit initialisation at t0.
fn init(set: impl FnOnce(&mut Values), t0: f64) -> Result<(BargeMotion, Values), ModelError> {
    let md = BargeMotion::description();
    let mut v = Values::from_description(&md);
    let ctx = InstantiateContext {
        instance_name: "barge",
        resource_dir: Some(res()),
    };
    let mut m = BargeMotion::instantiate(&ctx, &mut v, &mut NoLog)?;
    set(&mut v);
    m.exit_initialization(&mut v, t0, &mut NoLog)?;
    Ok((m, v))
}

/// Run with step h for n steps from t0; returns rows (t, heave, pitch, heave_rate, pitch_rate,
/// heave_oracle, pitch_oracle, wave).
fn run(
    m: &mut BargeMotion,
    v: &mut Values,
    t0: f64,
    h: f64,
    n: usize,
) -> Result<Vec<[f64; 8]>, ModelError> {
    let row = |t: f64, v: &Values| {
        [
            t,
            v.real(vr::HEAVE),
            v.real(vr::PITCH),
            v.real(vr::HEAVE_RATE),
            v.real(vr::PITCH_RATE),
            v.real(vr::HEAVE_ORACLE),
            v.real(vr::PITCH_ORACLE),
            v.real(vr::WAVE),
        ]
    };
    let mut out = vec![row(t0, v)];
    for k in 0..n {
        let t = t0 + k as f64 * h;
        m.do_step(v, t, h, &mut NoLog)?;
        out.push(row(t0 + (k + 1) as f64 * h, v));
    }
    Ok(out)
}

#[test]
fn smooth_at_5ms_and_rate_is_the_derivative() {
    let (mut m, mut v) = init(|_| {}, 0.0).unwrap();
    let h = 0.005;
    let rows = run(&mut m, &mut v, 0.0, h, 40_000).unwrap(); // 200 s
    let (mut max_err_h, mut max_err_p, mut max_jump) = (0.0f64, 0.0f64, 0.0f64);
    let mut prev_d: Option<f64> = None;
    for w in rows.windows(3) {
        // central difference of the output vs the rate output at the middle point
        let dh = (w[2][1] - w[0][1]) / (2.0 * h);
        let dp = (w[2][2] - w[0][2]) / (2.0 * h);
        max_err_h = max_err_h.max((dh - w[1][3]).abs());
        max_err_p = max_err_p.max((dp - w[1][4]).abs());
        // derivative continuity: consecutive one-step slopes may only change by ~ z'' h
        let d = (w[1][1] - w[0][1]) / h;
        if let Some(p) = prev_d {
            max_jump = max_jump.max((d - p).abs());
        }
        prev_d = Some(d);
    }
    println!("5 ms: max |FD(heave) - heave_rate| = {max_err_h:.2e} m/s, pitch {max_err_p:.2e} rad/s, max slope change per step {max_jump:.2e} m/s");
    // heave_rate std ~0.17 m/s; a ZOH record would show slope jumps of ~heave_rate*0.1/0.005
    assert!(max_err_h < 1e-3, "{max_err_h}");
    assert!(max_err_p < 1e-4, "{max_err_p}");
    // |z''| ≲ 0.3 m/s² → slope change per 5 ms step ≲ 1.5e-3 m/s (plus Hermite's C2 kink)
    assert!(max_jump < 5e-3, "{max_jump}");
}

#[test]
fn matches_the_synthesis_grid_at_nodes() {
    // At t = n·0.1 s the FMU returns the synthesised samples exactly.
    let (mut m, mut v) = init(|_| {}, 0.0).unwrap();
    let s = generate(
        &SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        },
        &RaoTable::embedded_default(),
        5,
        2000.0,
        0.1,
    );
    let rows = run(&mut m, &mut v, 0.0, 0.1, 100).unwrap();
    for (i, r) in rows.iter().enumerate() {
        assert!((r[1] - s.heave_m[i]).abs() < 1e-12 && (r[2] - s.pitch_rad[i]).abs() < 1e-14);
        assert!((r[3] - s.heave_rate[i]).abs() < 1e-12 && (r[7] - s.wave_m[i]).abs() < 1e-12);
    }
    // wrap: t and t + duration give the same motion
    let (a, _) = m.eval(123.45).unwrap();
    let (b, _) = m.eval(123.45 + 2000.0).unwrap();
    let (c, _) = m.eval(123.45 - 4000.0).unwrap();
    assert!((a.heave_m - b.heave_m).abs() < 1e-9 && (a.heave_m - c.heave_m).abs() < 1e-9);
}

#[test]
fn oracle_is_the_output_shifted_by_lead() {
    for lead in [3.0, -1.5] {
        let (mut m, mut v) = init(|v| v.set_real(vr::LEAD, lead), 0.0).unwrap();
        let h = 0.005;
        let rows = run(&mut m, &mut v, 0.0, h, 20_000).unwrap();
        let k = (lead / h).round() as i64;
        let mut err = 0.0f64;
        for i in 0..rows.len() as i64 {
            let j = i + k;
            if j < 0 || j >= rows.len() as i64 {
                continue;
            }
            let (a, b) = (&rows[i as usize], &rows[j as usize]);
            err = err.max((a[5] - b[1]).abs()).max((a[6] - b[2]).abs());
        }
        assert!(err < 1e-12, "lead {lead}: {err}");
        // and the oracle is not trivially the plain output
        assert!(rows.iter().any(|r| (r[5] - r[1]).abs() > 0.1));
    }
}

#[test]
fn presets_reproducible_and_seed_parameter_changes_phases() {
    for p in 1..=9 {
        let a = {
            let (mut m, mut v) = init(|v| v.set_integer(vr::PRESET, p), 0.0).unwrap();
            run(&mut m, &mut v, 0.0, 0.05, 2000).unwrap()
        };
        let b = {
            let (mut m, mut v) = init(|v| v.set_integer(vr::PRESET, p), 0.0).unwrap();
            run(&mut m, &mut v, 0.0, 0.05, 2000).unwrap()
        };
        assert!(a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        let c = {
            let (mut m, mut v) = init(
                |v| {
                    v.set_integer(vr::PRESET, p);
                    v.set_integer(vr::SEED, 777)
                },
                0.0,
            )
            .unwrap();
            run(&mut m, &mut v, 0.0, 0.05, 2000).unwrap()
        };
        assert!(
            a.iter().zip(&c).filter(|(x, y)| x[1] != y[1]).count() > 1900,
            "preset {p}"
        );
    }
}

#[test]
fn serialised_state_rebuilds_bit_identically() {
    let (mut m, mut v) = init(|v| v.set_real(vr::LEAD, 2.0), 0.0).unwrap();
    run(&mut m, &mut v, 0.0, 0.1, 10).unwrap();
    let bytes = postcard::to_allocvec(&m).unwrap();
    let mut m2: BargeMotion = postcard::from_bytes(&bytes).unwrap();
    let mut v2 = v.clone();
    let a = run(&mut m, &mut v, 1.0, 0.013, 500).unwrap();
    let b = run(&mut m2, &mut v2, 1.0, 0.013, 500).unwrap();
    assert!(a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(
        bytes.len() < 10_000,
        "state should not carry the record: {} bytes",
        bytes.len()
    );
}

/// Determinism after checkpoint-and-restart: a state serialised by an instance whose
/// resources directory is gone afterwards (the master's first run removed its unpack directory)
/// is restored in another instance and rebuilds the record bit-identically: the RAO table
/// travels in the state instead of being re-read from the first instance's path.
#[test]
fn state_restores_after_the_resources_directory_is_gone() {
    let d = tmpdir("restore_without_resources");
    std::fs::copy(res().join("barge_rao.csv"), d.join("barge_rao.csv")).unwrap();
    let md = BargeMotion::description();
    let mut v = Values::from_description(&md);
    let ctx = InstantiateContext {
        instance_name: "barge",
        resource_dir: Some(&d),
    };
    let mut m = BargeMotion::instantiate(&ctx, &mut v, &mut NoLog).unwrap();
    v.set_integer(vr::PRESET, 9);
    m.exit_initialization(&mut v, 0.0, &mut NoLog).unwrap();
    run(&mut m, &mut v, 0.0, 0.005, 100).unwrap();
    let bytes = postcard::to_allocvec(&m).unwrap();
    std::fs::remove_dir_all(&d).unwrap();
    let mut m2: BargeMotion = postcard::from_bytes(&bytes).unwrap();
    let mut v2 = v.clone();
    let a = run(&mut m, &mut v, 0.5, 0.005, 400).unwrap();
    let b = run(&mut m2, &mut v2, 0.5, 0.005, 400)
        .expect("restored state must not need the removed resources directory");
    assert!(a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
}

#[test]
fn replay_round_trip_and_end_of_file() {
    let d = tmpdir("replay");
    let s = generate(
        &SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        },
        &RaoTable::embedded_default(),
        5,
        2000.0,
        0.1,
    );
    let f = d.join("rec.csv");
    write_csv(&s, &f).unwrap();
    let fname = f.to_string_lossy().to_string();
    let (mut ms, mut vs) = init(|_| {}, 0.0).unwrap();
    let (mut mr, mut vr_) = init(
        |v| {
            v.set_integer(vr::SOURCE, 1);
            v.set_string(vr::SERIES_FILE, &fname);
            v.set_real(vr::LEAD, 1.0);
        },
        0.0,
    )
    .unwrap();
    let h = 0.02;
    let a = run(&mut ms, &mut vs, 0.0, h, 50_000).unwrap(); // 1000 s
    let b = run(&mut mr, &mut vr_, 0.0, h, 50_000).unwrap();
    let (mut eh, mut ep, mut er) = (0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(&b) {
        eh = eh.max((x[1] - y[1]).abs());
        ep = ep.max((x[2] - y[2]).abs());
        er = er.max((x[3] - y[3]).abs());
    }
    println!("replay vs synthesis (Catmull-Rom vs exact-slope Hermite): max heave {eh:.2e} m, pitch {ep:.2e} rad, heave_rate {er:.2e} m/s");
    assert!(eh < 2e-4 && ep < 5e-6 && er < 5e-3, "{eh} {ep} {er}");
    // nodes exact (the CSV holds round-trip decimals)
    let (mm, _) = mr.eval(12.3).unwrap();
    assert_eq!(mm.heave_m.to_bits(), s.heave_m[123].to_bits());
    // the file ends at 1999.9 s: a step past it is an error naming the file and the time
    let e = mr.do_step(&mut vr_, 1999.0, 1.0, &mut NoLog).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, ModelError::Error(_)) && msg.contains("rec.csv") && msg.contains("2000"),
        "{msg}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_series_files_name_file_line_and_column() {
    let d = tmpdir("bad");
    let cases = [
        (
            "missing.csv",
            "time,heave\n0,0\n0.1,0\n",
            "line 1",
            "'pitch'",
        ),
        (
            "nan.csv",
            "time,heave,pitch\n0,0,0\n0.1,0,NaN\n",
            "line 3",
            "'pitch'",
        ),
        (
            "order.csv",
            "time,heave,pitch\n0,0,0\n0.2,0,0\n0.1,0,0\n",
            "line 4",
            "'time'",
        ),
    ];
    for (name, text, line, col) in cases {
        std::fs::write(d.join(name), text).unwrap();
        // relative path: resolves against the resources dir, so pass it absolute here
        let p = d.join(name).to_string_lossy().to_string();
        let e = init(
            |v| {
                v.set_integer(vr::SOURCE, 1);
                v.set_string(vr::SERIES_FILE, &p)
            },
            0.0,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains(name) && e.contains(line) && e.contains(col),
            "{e}"
        );
    }
    let e = init(|v| v.set_integer(vr::SOURCE, 1), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("series_file"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_parameters_are_named() {
    let e = init(|v| v.set_integer(vr::PRESET, 12), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("preset") && e.contains("12"), "{e}");
    let e = init(
        |v| {
            v.set_integer(vr::PRESET, 0);
            v.set_real(vr::TP, f64::NAN)
        },
        0.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("tp"), "{e}");
    let e = init(|v| v.set_string(vr::RAO_FILE, "nope.csv"), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rao_file") && e.contains("nope.csv"), "{e}");
    let e = init(|v| v.set_real(vr::SYNTHESIS_STEP, 0.0), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("synthesis_step"), "{e}");
    let e = init(|v| v.set_integer(vr::SOURCE, 3), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("source"), "{e}");
}

#[test]
fn custom_sea_state_and_user_rao_file() {
    // preset 0 uses hs/tp/gamma; a user's RAO table with heave = 1 everywhere makes heave = wave
    let d = tmpdir("rao");
    let f = d.join("flat.csv");
    let mut t = String::from("period_s,omega_rad_s,heave_amp_m_per_m,heave_phase_rad,pitch_amp_rad_per_m,pitch_phase_rad\n");
    for i in 0..50 {
        let w = 0.1 + i as f64 * 0.65; // up to 32 rad/s > the 0.1 s Nyquist frequency
        t += &format!("{},{w},1,0,0,0\n", 2.0 * std::f64::consts::PI / w);
    }
    std::fs::write(&f, t).unwrap();
    let p = f.to_string_lossy().to_string();
    let (mut m, mut v) = init(
        |v| {
            v.set_integer(vr::PRESET, 0);
            v.set_real(vr::HS, 2.0);
            v.set_real(vr::TP, 9.0);
            v.set_string(vr::RAO_FILE, &p);
        },
        0.0,
    )
    .unwrap();
    let rows = run(&mut m, &mut v, 0.0, 0.1, 19_999).unwrap();
    let std = |k: usize| (rows.iter().map(|r| r[k] * r[k]).sum::<f64>() / rows.len() as f64).sqrt();
    assert!((std(7) / 0.5 - 1.0).abs() < 0.002, "wave std {}", std(7));
    assert!(rows.iter().all(|r| (r[1] - r[7]).abs() < 1e-9));
    std::fs::remove_dir_all(&d).ok();
}
