//! Closed-loop lag of the SAHC position loop: sine tracking at 0.52 rad/s (Tp = 12 s) for a
//! sweep of Kp. `cargo run -p sahc_cylinder --release --example lag`
use sahc_cylinder::analysis::sine_tracking;
use sahc_cylinder::controller::PidParams;
use sahc_cylinder::physics::Params;

fn main() {
    let w = 0.5236;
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
}
