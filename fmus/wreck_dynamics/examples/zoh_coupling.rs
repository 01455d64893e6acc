//! ZOH co-simulation stability of the shipped split (9 SAHC | sling_set | wreck) at H = 1, 2,
//! 5, 10, 20 ms against a 0.1 ms run, 200 s of sinusoidal barge heave (0.5 m) and pitch
//! (0.01 rad) at 0.52 rad/s, in the three modes, with and without wreck drag.
//! `cargo run -p wreck_dynamics --release --example zoh_coupling [t_end_s]`
#[path = "../tests/harness/mod.rs"]
mod harness;
use harness::{amplitude_growth, compare, run, Case};

fn main() {
    let t_end: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200.0);
    println!("mode cd   H_ms  status   heave_err_max_m  heave_max_m  T9_err_max_kN  T9_dyn_max_kN  err_growth_1/s");
    for mode in [0, 1, 2] {
        for cd in [1.2, 0.0] {
            let base = Case {
                mode,
                wreck_cd: cd,
                t_end_s: t_end,
                ..Case::default()
            };
            let reference = run(&Case {
                h_s: 1e-4,
                internal_s: 1e-4,
                ..base
            });
            if let Some(f) = &reference.failed {
                println!("{mode}    {cd:<4} 0.1   reference failed: {f}");
                continue;
            }
            for h in [1e-3, 2e-3, 5e-3, 10e-3, 20e-3] {
                let tr = run(&Case { h_s: h, ..base });
                let a = compare(&tr, &reference);
                let status = match &tr.failed {
                    Some(_) => "DIVERGED",
                    None if a.growth_1_s > 1e-3 || a.tension_err_max_n > a.tension_dyn_max_n => {
                        "UNSTABLE"
                    }
                    None => "ok",
                };
                println!(
                    "{mode}    {cd:<4} {:<5} {status:<8} {:<16.3e} {:<12.4} {:<14.2} {:<14.1} {:.2e}",
                    h * 1e3,
                    a.heave_err_max_m,
                    a.heave_max_m,
                    a.tension_err_max_n / 1e3,
                    a.tension_dyn_max_n / 1e3,
                    a.growth_1_s
                );
                if let Some(f) = &tr.failed {
                    println!("        {f}");
                }
            }
        }
    }

    println!();
    println!("Free oscillation (still barge, wreck heave_start 0.1 m, no wreck drag): amplitude growth rate [1/s]");
    println!("mode  H_ms  growth_heave  growth_T9");
    for mode in [0, 1, 2] {
        for h in [1e-4, 1e-3, 2e-3, 5e-3, 10e-3, 20e-3] {
            let c = Case {
                mode,
                h_s: h,
                internal_s: h.min(1e-3),
                wreck_cd: 0.0,
                heave_amp_m: 0.0,
                pitch_amp_rad: 0.0,
                wreck_heave_start_m: 0.1,
                t_end_s: t_end,
                ..Case::default()
            };
            let tr = run(&c);
            if let Some(f) = &tr.failed {
                println!("{mode}     {:<5} DIVERGED: {f}", h * 1e3);
                continue;
            }
            let t0 = 572.0e3 * 9.81;
            let dt: Vec<f64> = tr.tension_end.iter().map(|x| x - t0).collect();
            println!(
                "{mode}     {:<5} {:<13.3e} {:.3e}",
                h * 1e3,
                amplitude_growth(&tr.t, &tr.heave),
                amplitude_growth(&tr.t, &dt)
            );
        }
    }
}
