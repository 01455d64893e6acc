//! Closed-loop lag of the SAHC position loop: sine tracking at 0.52 rad/s (Tp = 12 s) for a
//! sweep of Kp. `cargo run -p sahc_cylinder --release --example lag`
use sahc_cylinder::analysis::sine_tracking;
use sahc_cylinder::controller::PidParams;
use sahc_cylinder::physics::Params;
use sahc_cylinder::SahcCylinder;

fn main() {
    let w = std::f64::consts::FRAC_PI_6;
    println!("kp      ki     amp_m  gain    phase_deg  lag_s   residual");
    for &(kp, ki) in &[
        (0.10, 0.0),
        (0.14, 0.0),
        (0.14, 0.02),
        (0.14, 0.025),
        (0.15, 0.025),
        (0.30, 0.02),
    ] {
        for &amp in &[0.3, 1.0] {
            let pid = PidParams {
                kp,
                ki,
                ..PidParams::default()
            };
            let r = sine_tracking(Params::table3(), pid, 1.31e6, amp, w, 120.0);
            println!(
                "{kp:<7} {ki:<6} {amp:<6} {:<7.4} {:<10.2} {:<7.3} {:.3}",
                r.gain,
                r.phase_lag_rad.to_degrees(),
                r.lag_s,
                r.residual_ratio
            );
        }
    }
    // Step response of the default loop: 0.2 m reference step (barge heave −0.2 m held).
    let p = Params::table3();
    let pid = PidParams::default();
    let dt = 1e-3;
    let mut c = SahcCylinder::with_params(p, pid, 0.0, dt, 0.0);
    let (mut t63, mut t95, mut peak) = (f64::NAN, f64::NAN, 0.0f64);
    for k in 0..20_000u64 {
        let t = k as f64 * dt;
        c.advance(
            t + dt,
            -0.2,
            0.0,
            p.static_load_n + 1.31e6 * (-0.2 + c.state.x_m),
        );
        if t63.is_nan() && c.state.x_m >= 0.632 * 0.2 {
            t63 = t + dt;
        }
        if t95.is_nan() && c.state.x_m >= 0.95 * 0.2 {
            t95 = t + dt;
        }
        peak = peak.max(c.state.x_m);
    }
    println!(
        "step 0.2 m: t63 = {t63:.3} s, t95 = {t95:.3} s, overshoot = {:.2} %, x_c(20 s) = {:.4} m",
        (peak / 0.2 - 1.0) * 100.0,
        c.state.x_m
    );
}
