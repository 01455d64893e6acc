//! The evaluation's tables as CSV and as fixed-width text.

use super::{HorizonTable, LengthSweep, Rolling, HORIZONS_S};
use std::fmt::Write as _;

/// CSV of a horizon table: `predictor,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_wiener,pitch_vs_wiener,count`.
/// `*_vs_wiener` is nRMSE / nRMSE(wiener) (1 = the linear ceiling; empty without a Wiener row).
pub fn horizon_csv(t: &HorizonTable) -> String {
    let wiener = t.rows.iter().find(|r| r.name == "wiener");
    let mut s = String::from("predictor,inputs,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_wiener,pitch_vs_wiener,count\n");
    for r in &t.rows {
        for (j, h) in t.horizons_s.iter().enumerate() {
            let (a, b) = match wiener {
                Some(w) => (
                    format!("{:.4}", r.nrmse[j][0] / w.nrmse[j][0]),
                    format!("{:.4}", r.nrmse[j][1] / w.nrmse[j][1]),
                ),
                None => (String::new(), String::new()),
            };
            let _ = writeln!(
                s,
                "{},{},{h},{:.6},{:.6},{a},{b},{}",
                r.name,
                t.inputs.tag(),
                r.nrmse[j][0],
                r.nrmse[j][1],
                r.count
            );
        }
    }
    s
}

/// CSV of the length sweep: `predictor,input_length_s,horizon_s,heave_nrmse,pitch_nrmse,note`.
pub fn length_csv(l: &LengthSweep) -> String {
    let mut s = String::from("predictor,input_length_s,horizon_s,heave_nrmse,pitch_nrmse,note\n");
    for r in &l.rows {
        for (j, h) in HORIZONS_S.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{},{h},{:.6},{:.6},\"{}\"",
                r.predictor,
                r.input_length_s,
                r.nrmse[j][0],
                r.nrmse[j][1],
                r.note.replace('"', "'")
            );
        }
    }
    s
}

/// CSV of rolling predictions: `time_s` (= t + h), `horizon_s`, truth and each predictor's
/// heave [m] and pitch [rad].
pub fn rolling_csv(r: &Rolling) -> String {
    let mut s = String::from("time_s,horizon_s,truth_heave_m,truth_pitch_rad");
    for (name, _) in &r.preds {
        let _ = write!(s, ",{name}_heave_m,{name}_pitch_rad");
    }
    s.push('\n');
    for (hi, h) in r.horizons_s.iter().enumerate() {
        for (i, t) in r.t_s.iter().enumerate() {
            let tr = r.truth[hi][i];
            let _ = write!(s, "{:.1},{h},{:.6},{:.7}", t + h, tr[0], tr[1]);
            for (_, p) in &r.preds {
                match p[hi].get(i) {
                    Some(v) => {
                        let _ = write!(s, ",{:.6},{:.7}", v[0], v[1]);
                    }
                    None => s.push_str(",,"),
                }
            }
            s.push('\n');
        }
    }
    s
}

/// A fixed-width text table (heave | pitch per horizon, and the ratio to Wiener at 3 s).
pub fn table_text(t: &HorizonTable) -> String {
    let mut s = format!(
        "nRMSE, {} inputs (heave | pitch)\npredictor    ",
        t.inputs.tag()
    );
    for h in &t.horizons_s {
        let _ = write!(s, "{:>13}", format!("{h} s"));
    }
    s.push('\n');
    for r in &t.rows {
        let _ = write!(s, "{:12} ", r.name);
        for v in &r.nrmse {
            let _ = write!(s, " {:.3}|{:.3}", v[0], v[1]);
        }
        s.push('\n');
    }
    s
}
