//! The three FMUs coupled in-process by ZOH (see `harness`): still barge, agreement with a fine
//! step, and the ZOH negative-damping growth rate against its closed form.
mod harness;
use harness::{amplitude_growth, compare, run, Case};

#[test]
fn still_barge_nothing_moves_in_all_modes() {
    for mode in [0, 1, 2] {
        let c = Case {
            mode,
            h_s: 0.01,
            t_end_s: 100.0,
            heave_amp_m: 0.0,
            pitch_amp_rad: 0.0,
            ..Case::default()
        };
        let tr = run(&c);
        assert!(tr.failed.is_none(), "{:?}", tr.failed);
        let hmax = tr.heave.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let pmax = tr.pitch.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            hmax < 1e-9 && pmax < 1e-12,
            "mode {mode}: heave {hmax}, pitch {pmax}"
        );
        let t0 = 572.0e3 * 9.81;
        assert!(
            tr.tension_end.iter().all(|t| (t - t0).abs() < 1e-3),
            "mode {mode}"
        );
        assert!(tr.x_c_end.iter().all(|x| x.abs() < 1e-12));
    }
}

#[test]
fn zoh_1ms_agrees_with_fine_step() {
    let base = Case {
        mode: 2,
        t_end_s: 20.0,
        ..Case::default()
    };
    let r = run(&Case {
        h_s: 1e-4,
        internal_s: 1e-4,
        ..base
    });
    let a = run(&Case { h_s: 1e-3, ..base });
    assert!(r.failed.is_none() && a.failed.is_none());
    let ag = compare(&a, &r);
    assert!(ag.heave_err_max_m < 2e-3, "{ag:?}");
    assert!(ag.tension_err_max_n < 0.02 * ag.tension_dyn_max_n, "{ag:?}");
}

#[test]
fn locked_zoh_growth_matches_negative_damping_closed_form() {
    // Locked SAHCs, no drag: the ZOH delay H/2 on nine slings acts as damping −9·k_s·H/2, so the
    // wreck heave amplitude grows at σ = 9·k_s·H / (4·k_add·m).
    let h = 0.01;
    let c = Case {
        mode: 0,
        h_s: h,
        wreck_cd: 0.0,
        heave_amp_m: 0.0,
        pitch_amp_rad: 0.0,
        wreck_heave_start_m: 0.1,
        t_end_s: 100.0,
        ..Case::default()
    };
    let tr = run(&c);
    let g = amplitude_growth(&tr.t, &tr.heave);
    let sigma = 9.0 * 1.31e6 * h / (4.0 * 1.5 * 4.66e6);
    assert!(
        (g - sigma).abs() < 0.05 * sigma,
        "growth {g} vs closed form {sigma}"
    );
}
