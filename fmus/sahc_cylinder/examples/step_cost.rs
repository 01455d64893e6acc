//! Cost of one 5 ms communication step of the cylinder, in process, and the sling tension it
//! gives, for an internal step given in ms (default: the FMU's `internal_step`):
//! `cargo run -p sahc_cylinder --release --example step_cost -- [internal_step_ms] [seconds]
//! [advance|do_step]` (the last: time only that one).
//! Two figures: `advance` (the plant and its PID alone) and `do_step` (the FMU's
//! `Model::do_step` with its input checks and outputs, everything of `fmi2DoStep` but the C
//! boundary). Load case: barge heave 1 m at Tp = 12 s, the sling a 1.31 MN/m spring to a fixed
//! wreck. For instruction counts run it under `valgrind --tool=callgrind` at two lengths.
use fmi2_export::{InstantiateContext, Model, NoLog, Values};
use sahc_cylinder::controller::PidParams;
use sahc_cylinder::fmu::{vr, DEFAULT_INTERNAL_STEP_S};
use sahc_cylinder::physics::Params;
use sahc_cylinder::SahcCylinder;
use std::time::Instant;

const H_S: f64 = 0.005;
const SLING_N_M: f64 = 1.31e6;
const W: f64 = 2.0 * std::f64::consts::PI / 12.0;

/// Tension statistics over the second half of a run.
#[derive(Default)]
struct Stats {
    s1: f64,
    s2: f64,
    peak: f64,
    m: u64,
}

impl Stats {
    fn add(&mut self, f: f64) {
        self.s1 += f;
        self.s2 += f * f;
        self.peak = self.peak.max(f);
        self.m += 1;
    }
    fn std(&self) -> f64 {
        let mean = self.s1 / self.m as f64;
        (self.s2 / self.m as f64 - mean * mean).max(0.0).sqrt()
    }
}

/// `advance` over `seconds`: ns per step and the tension statistics.
fn run_advance(dt_s: f64, seconds: f64) -> (f64, Stats) {
    let p = Params::table3();
    let mut c = SahcCylinder::with_params(p, PidParams::default(), 0.0, dt_s, 0.0);
    let n = (seconds / H_S).round() as u64;
    let mut st = Stats::default();
    let t0 = Instant::now();
    for k in 0..n {
        let t = k as f64 * H_S;
        let zb = (W * t).sin();
        let tension = p.static_load_n + SLING_N_M * (zb + c.state.x_m);
        c.advance(t + H_S, zb, 0.0, tension);
        if t >= 0.5 * seconds {
            st.add(p.static_load_n + SLING_N_M * ((W * (t + H_S)).sin() + c.state.x_m));
        }
    }
    (t0.elapsed().as_nanos() as f64 / n as f64, st)
}

/// `Model::do_step` over `seconds`: ns per step.
fn run_do_step(dt_s: f64, seconds: f64) -> f64 {
    let md = SahcCylinder::description();
    let mut v = Values::from_description(&md);
    let ctx = InstantiateContext {
        instance_name: "step_cost",
        resource_dir: None,
    };
    let init = SahcCylinder::instantiate(&ctx, &mut v, &mut NoLog).and_then(|mut m| {
        v.set_real(vr::INTERNAL_STEP, dt_s);
        m.exit_initialization(&mut v, 0.0, &mut NoLog).map(|()| m)
    });
    let mut m = match init {
        Ok(m) => m,
        Err(e) => {
            eprintln!("step_cost: do_step not timed: {e}");
            return f64::NAN;
        }
    };
    let f0 = v.real(vr::STATIC_LOAD);
    let n = (seconds / H_S).round() as u64;
    let t0 = Instant::now();
    for k in 0..n {
        let t = k as f64 * H_S;
        let zb = (W * t).sin();
        v.set_real(vr::HEAVE_REF, zb);
        v.set_real(vr::TENSION, f0 + SLING_N_M * (zb + v.real(vr::X_C)));
        if let Err(e) = m.do_step(&mut v, t, H_S, &mut NoLog) {
            eprintln!("step_cost: do_step failed at t = {t}: {e}");
            return f64::NAN;
        }
    }
    t0.elapsed().as_nanos() as f64 / n as f64
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let dt_ms = args
        .first()
        .copied()
        .unwrap_or(DEFAULT_INTERNAL_STEP_S * 1e3);
    let seconds = args.get(1).copied().unwrap_or(200.0);
    let only = std::env::args().skip(1).find(|a| a.parse::<f64>().is_err());
    let timed = |name: &str| only.as_deref().is_none_or(|o| o == name);
    let (mut best_adv, mut best_do) = (f64::NAN, f64::NAN);
    let mut st = Stats::default();
    for _ in 0..5 {
        if timed("advance") {
            let (ns, s) = run_advance(dt_ms * 1e-3, seconds);
            best_adv = best_adv.min(ns);
            st = s;
        }
        if timed("do_step") {
            best_do = best_do.min(run_do_step(dt_ms * 1e-3, seconds));
        }
    }
    println!(
        "internal_step {dt_ms} ms: advance {best_adv:.1} ns, do_step {best_do:.1} ns per 5 ms step (best of 5), tension std {:.3} N, peak {:.3} N",
        st.std(),
        st.peak
    );
}
