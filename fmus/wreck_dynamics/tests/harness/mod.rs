//! In-process co-simulation of the three FMUs (9 × sahc_cylinder, sling_set, wreck_dynamics)
//! through their `fmi2_export::Model` implementations, coupled by zero-order hold at a fixed
//! communication step H — the split the master ships (sling set as its own algebraic FMU).
//!
//! At each communication point t: the sling set is evaluated from the barge motion at t and the
//! state-based outputs x_c(t), heave(t), pitch(t) (it is feedthrough); then every SAHC steps
//! [t, t+H] with tension(t) and the wreck steps with force(t), moment(t) (Jacobi between the two
//! dynamic FMUs, consistent algebraic evaluation in between).
#![allow(dead_code)]

use fmi2_export::{InstantiateContext, Model, NoLog, Values};
use sahc_cylinder::fmu::vr as cvr;
use sahc_cylinder::SahcCylinder;
use sling_set::fmu::vr as svr;
use sling_set::SlingSet;
use wreck_dynamics::fmu::vr as wvr;
use wreck_dynamics::WreckDynamics;

pub const X: [f64; 9] = [-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0];

/// One coupled run.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// 0 locked, 1 PHC, 2 SAHC.
    pub mode: i32,
    /// Communication step [s].
    pub h_s: f64,
    /// Internal step of the SAHC and the wreck [s].
    pub internal_s: f64,
    pub t_end_s: f64,
    /// Barge heave amplitude [m] and pitch amplitude [rad] at `w` (pitch 90° ahead).
    pub heave_amp_m: f64,
    pub pitch_amp_rad: f64,
    pub w_rad_s: f64,
    /// Wreck drag coefficient (0 = no wreck damping).
    pub wreck_cd: f64,
    /// Record every `record_every_s`.
    pub record_every_s: f64,
    /// Initial wreck heave [m] (free-oscillation runs).
    pub wreck_heave_start_m: f64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            mode: 2,
            h_s: 1e-3,
            internal_s: 1e-3,
            t_end_s: 200.0,
            heave_amp_m: 0.5,
            pitch_amp_rad: 0.01,
            w_rad_s: std::f64::consts::FRAC_PI_6,
            wreck_cd: 1.2,
            record_every_s: 0.01,
            wreck_heave_start_m: 0.0,
        }
    }
}

/// Barge motion (heave, pitch) at t, with a 10 s (1 − cos) ramp-in.
pub fn barge(c: &Case, t: f64) -> (f64, f64) {
    let ramp = if t < 10.0 {
        0.5 * (1.0 - (std::f64::consts::PI * t / 10.0).cos())
    } else {
        1.0
    };
    (
        ramp * c.heave_amp_m * (c.w_rad_s * t).sin(),
        ramp * c.pitch_amp_rad * (c.w_rad_s * t).cos(),
    )
}

/// Recorded signals at the record times.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub t: Vec<f64>,
    pub heave: Vec<f64>,
    pub pitch: Vec<f64>,
    pub tension_end: Vec<f64>,
    pub x_c_end: Vec<f64>,
    /// Run ended early with an error or a non-finite value.
    pub failed: Option<String>,
}

fn ctx() -> InstantiateContext<'static> {
    InstantiateContext {
        instance_name: "harness",
        resource_dir: None,
    }
}

pub fn run(c: &Case) -> Trace {
    let mut log = NoLog;
    // SAHCs
    let mut cyl = Vec::new();
    for x in X {
        let md = SahcCylinder::description();
        let mut v = Values::from_description(&md);
        let mut m = SahcCylinder::instantiate(&ctx(), &mut v, &mut log).expect("instantiate sahc");
        v.set_integer(cvr::MODE, c.mode);
        v.set_real(cvr::X_POSITION, x);
        v.set_real(cvr::INTERNAL_STEP, c.internal_s);
        if c.internal_s < 1e-3 {
            // keep the controller period an integer multiple
            v.set_real(cvr::CONTROLLER_PERIOD, 0.01);
        }
        m.exit_initialization(&mut v, 0.0, &mut log)
            .expect("init sahc");
        cyl.push((m, v));
    }
    let md = SlingSet::description();
    let mut sv = Values::from_description(&md);
    let mut sl = SlingSet::instantiate(&ctx(), &mut sv, &mut log).expect("instantiate slings");
    sl.exit_initialization(&mut sv, 0.0, &mut log)
        .expect("init slings");
    let md = WreckDynamics::description();
    let mut wv = Values::from_description(&md);
    let mut wr = WreckDynamics::instantiate(&ctx(), &mut wv, &mut log).expect("instantiate wreck");
    wv.set_real(wvr::CD, c.wreck_cd);
    wv.set_real(wvr::INTERNAL_STEP, c.internal_s.min(c.h_s));
    wv.set_real(wvr::HEAVE_START, c.wreck_heave_start_m);
    wr.exit_initialization(&mut wv, 0.0, &mut log)
        .expect("init wreck");

    let n = (c.t_end_s / c.h_s).round() as u64;
    let rec = ((c.record_every_s / c.h_s).round() as u64).max(1);
    let mut tr = Trace::default();
    for k in 0..n {
        let t = k as f64 * c.h_s;
        let (zb, th) = barge(c, t);
        // sling set at t
        sv.set_real(svr::BARGE_HEAVE, zb);
        sv.set_real(svr::BARGE_PITCH, th);
        sv.set_real(svr::WRECK_HEAVE, wv.real(wvr::HEAVE));
        sv.set_real(svr::WRECK_PITCH, wv.real(wvr::PITCH));
        for (i, (_, v)) in cyl.iter().enumerate() {
            sv.set_real(svr::X_C + i as u32, v.real(cvr::X_C));
        }
        if let Err(e) = sl.update_outputs(&mut sv, t) {
            tr.failed = Some(format!("sling_set at t = {t}: {e}"));
            return tr;
        }
        if k % rec == 0 {
            tr.t.push(t);
            tr.heave.push(wv.real(wvr::HEAVE));
            tr.pitch.push(wv.real(wvr::PITCH));
            tr.tension_end.push(sv.real(svr::TENSION + 8));
            tr.x_c_end.push(cyl[8].1.real(cvr::X_C));
        }
        for (i, (m, v)) in cyl.iter_mut().enumerate() {
            v.set_real(cvr::HEAVE_REF, zb);
            v.set_real(cvr::PITCH_REF, th);
            v.set_real(cvr::TENSION, sv.real(svr::TENSION + i as u32));
            if let Err(e) = m.do_step(v, t, c.h_s, &mut log) {
                tr.failed = Some(format!("sahc {i} at t = {t}: {e}"));
                return tr;
            }
        }
        wv.set_real(wvr::FORCE, sv.real(svr::FORCE));
        wv.set_real(wvr::MOMENT, sv.real(svr::MOMENT));
        if let Err(e) = wr.do_step(&mut wv, t, c.h_s, &mut log) {
            tr.failed = Some(format!("wreck at t = {t}: {e}"));
            return tr;
        }
        let h = wv.real(wvr::HEAVE);
        if !h.is_finite() || h.abs() > 100.0 {
            tr.failed = Some(format!("diverged at t = {t}: heave = {h}"));
            return tr;
        }
    }
    tr
}

/// Comparison of a run against a reference on the common record times.
#[derive(Debug, Clone, Copy)]
pub struct Agreement {
    /// max |heave − heave_ref| over the run [m].
    pub heave_err_max_m: f64,
    /// max |T_9 − T_9,ref| over the run [N].
    pub tension_err_max_n: f64,
    /// Growth rate of the tension error envelope between [T/2, 3T/4] and [3T/4, T] [1/s].
    pub growth_1_s: f64,
    /// max |heave_ref| (signal size) [m].
    pub heave_max_m: f64,
    /// max |T_9,ref − T_0| [N].
    pub tension_dyn_max_n: f64,
}

pub fn compare(a: &Trace, r: &Trace) -> Agreement {
    let n = a.t.len().min(r.t.len());
    let mut he: f64 = 0.0;
    let mut te: f64 = 0.0;
    let mut hm: f64 = 0.0;
    let mut tm: f64 = 0.0;
    let t0 = 572.0e3 * 9.81;
    let (mut q3, mut q4) = (0.0f64, 0.0f64);
    for i in 0..n {
        he = he.max((a.heave[i] - r.heave[i]).abs());
        let e = (a.tension_end[i] - r.tension_end[i]).abs();
        te = te.max(e);
        hm = hm.max(r.heave[i].abs());
        tm = tm.max((r.tension_end[i] - t0).abs());
        if i >= n / 2 && i < 3 * n / 4 {
            q3 = q3.max(e);
        } else if i >= 3 * n / 4 {
            q4 = q4.max(e);
        }
    }
    let span = if n > 0 { a.t[n - 1] / 4.0 } else { 1.0 };
    Agreement {
        heave_err_max_m: he,
        tension_err_max_n: te,
        growth_1_s: if q3 > 0.0 && q4 > 0.0 {
            (q4 / q3).ln() / span
        } else {
            0.0
        },
        heave_max_m: hm,
        tension_dyn_max_n: tm,
    }
}

/// Exponential growth rate of the oscillation amplitude of `y` [1/s]: peak |y| over the last
/// 20 % of the record against the peak over 10–30 % (negative = decaying).
pub fn amplitude_growth(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len();
    if n < 10 {
        return f64::NAN;
    }
    let peak = |a: usize, b: usize| y[a..b].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (a0, a1, b0) = (n / 10, 3 * n / 10, 8 * n / 10);
    let p1 = peak(a0, a1);
    let p2 = peak(b0, n);
    let dt = 0.5 * (t[n - 1] + t[b0]) - 0.5 * (t[a0] + t[a1]);
    (p2 / p1).ln() / dt
}
