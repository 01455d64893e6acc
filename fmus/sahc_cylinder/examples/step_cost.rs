//! Cost of one 5 ms communication step of the cylinder (in process, no FMI layer) and the
//! sling tension it gives, for an internal step given in ms (default 1):
//! `cargo run -p sahc_cylinder --release --example step_cost -- [internal_step_ms] [seconds]`.
//! Load case: barge heave 1 m at Tp = 12 s, the sling a 1.31 MN/m spring to a fixed wreck.
use sahc_cylinder::controller::PidParams;
use sahc_cylinder::physics::Params;
use sahc_cylinder::SahcCylinder;
use std::time::Instant;

fn run(dt_s: f64, seconds: f64) -> (f64, f64, f64) {
    let p = Params::table3();
    let h = 0.005;
    let w = 2.0 * std::f64::consts::PI / 12.0;
    let mut c = SahcCylinder::with_params(p, PidParams::default(), 0.0, dt_s, 0.0);
    let n = (seconds / h).round() as u64;
    let (mut s1, mut s2, mut peak, mut m) = (0.0, 0.0, 0.0f64, 0u64);
    let t0 = Instant::now();
    for k in 0..n {
        let t = k as f64 * h;
        let zb = (w * t).sin();
        let tension = p.static_load_n + 1.31e6 * (zb + c.state.x_m);
        c.advance(t + h, zb, 0.0, tension);
        if t >= 0.5 * seconds {
            let f = p.static_load_n + 1.31e6 * ((w * (t + h)).sin() + c.state.x_m);
            s1 += f;
            s2 += f * f;
            peak = peak.max(f);
            m += 1;
        }
    }
    let ns = t0.elapsed().as_nanos() as f64 / n as f64;
    let mean = s1 / m as f64;
    (ns, (s2 / m as f64 - mean * mean).max(0.0).sqrt(), peak)
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let dt_ms = args.first().copied().unwrap_or(1.0);
    let seconds = args.get(1).copied().unwrap_or(200.0);
    let mut best = f64::INFINITY;
    let mut r = (0.0, 0.0, 0.0);
    for _ in 0..5 {
        r = run(dt_ms * 1e-3, seconds);
        best = best.min(r.0);
    }
    println!(
        "internal_step {dt_ms} ms: {best:.1} ns per 5 ms step (best of 5), tension std {:.1} N, peak {:.1} N",
        r.1, r.2
    );
}
