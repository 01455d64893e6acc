//! A read-only observer of the master ([`orchestrator::observer::Observer`]) that computes the
//! engineering metrics of one case at every base step, after a warm-up, and keeps a decimated
//! copy of the recorded columns for the time-series plots and the prediction errors.
//!
//! Columns it understands (`instance.variable`, as the salvage system names them): `wreck.heave`,
//! `wreck.pitch`, `barge.heave`, `barge.pitch`, `slings.sling[i].tension`, `slings.sling[i].slack`,
//! `sahc_i.stroke_saturated`, `sahc_i.valve_saturated`, `sahc_i.power`, `sahc_i.x_c`. Other
//! recorded columns are only kept in the series.

use crate::metrics::{amplification, efficiency, EdgeCounter, Fraction, Moments, Peak};
use orchestrator::observer::{Observer, ObserverError};
use serde::Serialize;

/// Metrics of one case (SI units; pitch in rad, with degree copies for the report).
#[derive(Debug, Clone, Default, Serialize)]
pub struct CaseMetrics {
    /// Simulated time used for the statistics (after warm-up) [s].
    pub analysed_s: f64,
    pub wreck_heave_std_m: f64,
    pub wreck_pitch_std_rad: f64,
    pub wreck_pitch_std_deg: f64,
    pub barge_heave_std_m: f64,
    pub barge_pitch_std_rad: f64,
    /// 1 − STD(wreck heave)/STD(lifter motion), lifter motion = barge heave (the midship lifter
    /// and the mean of the nine lifters).
    pub heave_efficiency: f64,
    /// 1 − STD(wreck pitch)/STD(barge pitch).
    pub pitch_efficiency: f64,
    /// Static top tension per sling [N] (`slings.static_tension`).
    pub static_tension_n: f64,
    /// Largest top tension of any sling [N] and when.
    pub peak_tension_n: f64,
    pub peak_tension_time_s: f64,
    /// Largest per-sling tension STD [N].
    pub tension_std_max_n: f64,
    /// Mean over slings of the tension STD [N].
    pub tension_std_mean_n: f64,
    /// Dynamic amplification factor: peak / static tension.
    pub daf: f64,
    /// Share of time with any cylinder on its stroke end stop.
    pub stroke_saturated_frac: f64,
    /// Share of time with any cylinder's valve command clamped.
    pub valve_saturated_frac: f64,
    /// Share of time with any sling slack at the wreck end.
    pub slack_frac: f64,
    /// Slack-sling events: rising edges of any `sling[i].slack`, summed over slings.
    pub slack_events: u64,
    /// Mean hydraulic power drawn by the nine cylinders together [W].
    pub mean_power_w: f64,
    /// Largest |x_c| of any cylinder [m].
    pub max_stroke_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    WreckHeave,
    WreckPitch,
    BargeHeave,
    BargePitch,
    Tension(usize),
    Slack(usize),
    Stroke(usize),
    Valve(usize),
    Power(usize),
    Xc(usize),
    Other,
}

fn index_in(name: &str, prefix: &str, suffix: &str) -> Option<usize> {
    name.strip_prefix(prefix)?
        .strip_suffix(suffix)?
        .parse::<usize>()
        .ok()
        .filter(|&i| (1..=64).contains(&i))
        .map(|i| i - 1)
}

fn role(col: &str) -> Role {
    match col {
        "wreck.heave" => return Role::WreckHeave,
        "wreck.pitch" => return Role::WreckPitch,
        "barge.heave" => return Role::BargeHeave,
        "barge.pitch" => return Role::BargePitch,
        _ => {}
    }
    if let Some(i) = index_in(col, "slings.sling[", "].tension") {
        return Role::Tension(i);
    }
    if let Some(i) = index_in(col, "slings.sling[", "].slack") {
        return Role::Slack(i);
    }
    for (suffix, f) in [
        (".stroke_saturated", Role::Stroke as fn(usize) -> Role),
        (".valve_saturated", Role::Valve),
        (".power", Role::Power),
        (".x_c", Role::Xc),
    ] {
        if let Some(i) = index_in(col, "sahc_", suffix) {
            return f(i);
        }
    }
    Role::Other
}

/// The observer of one case.
pub struct CaseObserver {
    warmup_s: f64,
    /// Keep every `series_every`-th base step in [`series`](Self::series) (0 = keep nothing).
    series_every: u64,
    columns: Vec<String>,
    roles: Vec<Role>,
    /// Columns kept in the series (`None` = all).
    keep: Option<Vec<String>>,
    kept: Vec<usize>,
    /// Decimated rows: time, then one value per kept column.
    pub series_t: Vec<f64>,
    pub series: Vec<Vec<f64>>,
    static_tension_n: f64,
    t_first: f64,
    t_last: f64,
    wreck_heave: Moments,
    wreck_pitch: Moments,
    barge_heave: Moments,
    barge_pitch: Moments,
    tension: Vec<Moments>,
    peak: Peak,
    slack_edges: Vec<EdgeCounter>,
    slack_any: Fraction,
    stroke_any: Fraction,
    valve_any: Fraction,
    power: Vec<Moments>,
    max_stroke: f64,
}

impl CaseObserver {
    /// Statistics from `warmup_s` on; series every `series_every` base steps (0 = none).
    /// `keep` names the columns kept in the series (`None` = all).
    pub fn new(
        warmup_s: f64,
        series_every: u64,
        static_tension_n: f64,
        keep: Option<Vec<String>>,
    ) -> CaseObserver {
        CaseObserver {
            warmup_s,
            series_every,
            columns: Vec::new(),
            roles: Vec::new(),
            keep,
            kept: Vec::new(),
            series_t: Vec::new(),
            series: Vec::new(),
            static_tension_n,
            t_first: f64::NAN,
            t_last: f64::NAN,
            wreck_heave: Moments::new(),
            wreck_pitch: Moments::new(),
            barge_heave: Moments::new(),
            barge_pitch: Moments::new(),
            tension: Vec::new(),
            peak: Peak::default(),
            slack_edges: Vec::new(),
            slack_any: Fraction::default(),
            stroke_any: Fraction::default(),
            valve_any: Fraction::default(),
            power: Vec::new(),
            max_stroke: 0.0,
        }
    }

    /// Names of the columns kept in the series.
    pub fn kept_columns(&self) -> Vec<String> {
        self.kept.iter().map(|&j| self.columns[j].clone()).collect()
    }

    /// The decimated series of one kept column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.kept.iter().position(|&j| self.columns[j] == name)?;
        Some(self.series.iter().map(|r| r[k]).collect())
    }

    /// The metrics so far.
    pub fn metrics(&self) -> CaseMetrics {
        let tstd: Vec<f64> = self
            .tension
            .iter()
            .map(|m| m.std())
            .filter(|x| x.is_finite())
            .collect();
        let mean_power: f64 = self
            .power
            .iter()
            .map(|m| m.mean())
            .filter(|x| x.is_finite())
            .sum();
        let wp = self.wreck_pitch.std();
        CaseMetrics {
            analysed_s: if self.t_first.is_finite() {
                self.t_last - self.t_first
            } else {
                0.0
            },
            wreck_heave_std_m: self.wreck_heave.std(),
            wreck_pitch_std_rad: wp,
            wreck_pitch_std_deg: wp.to_degrees(),
            barge_heave_std_m: self.barge_heave.std(),
            barge_pitch_std_rad: self.barge_pitch.std(),
            heave_efficiency: efficiency(self.wreck_heave.std(), self.barge_heave.std()),
            pitch_efficiency: efficiency(wp, self.barge_pitch.std()),
            static_tension_n: self.static_tension_n,
            peak_tension_n: self.peak.value,
            peak_tension_time_s: self.peak.time_s,
            tension_std_max_n: tstd.iter().cloned().fold(f64::NAN, f64::max),
            tension_std_mean_n: if tstd.is_empty() {
                f64::NAN
            } else {
                tstd.iter().sum::<f64>() / tstd.len() as f64
            },
            daf: amplification(self.peak.value, self.static_tension_n),
            stroke_saturated_frac: self.stroke_any.value(),
            valve_saturated_frac: self.valve_any.value(),
            slack_frac: self.slack_any.value(),
            slack_events: self.slack_edges.iter().map(|e| e.edges).sum(),
            mean_power_w: mean_power,
            max_stroke_m: self.max_stroke,
        }
    }
}

fn grow<T: Default + Clone>(v: &mut Vec<T>, i: usize) -> &mut T {
    if v.len() <= i {
        v.resize(i + 1, T::default());
    }
    &mut v[i]
}

impl Observer for CaseObserver {
    fn start(&mut self, columns: &[String]) -> Result<(), ObserverError> {
        self.columns = columns.to_vec();
        self.roles = columns.iter().map(|c| role(c)).collect();
        self.kept = (0..columns.len())
            .filter(|&j| self.keep.as_ref().is_none_or(|k| k.contains(&columns[j])))
            .collect();
        Ok(())
    }

    fn record(&mut self, n: u64, t: f64, row: &[f64]) -> Result<(), ObserverError> {
        if self.series_every > 0 && n % self.series_every == 0 {
            self.series_t.push(t);
            self.series
                .push(self.kept.iter().map(|&j| row[j]).collect());
        }
        if t < self.warmup_s - 1e-9 {
            return Ok(());
        }
        if !self.t_first.is_finite() {
            self.t_first = t;
        }
        self.t_last = t;
        let (mut slack, mut stroke, mut valve) = (false, false, false);
        for (r, &x) in self.roles.iter().zip(row) {
            match *r {
                Role::WreckHeave => self.wreck_heave.push(x),
                Role::WreckPitch => self.wreck_pitch.push(x),
                Role::BargeHeave => self.barge_heave.push(x),
                Role::BargePitch => self.barge_pitch.push(x),
                Role::Tension(i) => {
                    grow(&mut self.tension, i).push(x);
                    self.peak.push(t, x);
                }
                Role::Slack(i) => {
                    let f = x != 0.0;
                    grow(&mut self.slack_edges, i).push(f);
                    slack |= f;
                }
                Role::Stroke(_) => stroke |= x != 0.0,
                Role::Valve(_) => valve |= x != 0.0,
                Role::Power(i) => grow(&mut self.power, i).push(x),
                Role::Xc(_) => self.max_stroke = self.max_stroke.max(x.abs()),
                Role::Other => {}
            }
        }
        self.slack_any.push(slack);
        self.stroke_any.push(stroke);
        self.valve_any.push(valve);
        Ok(())
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_of_the_salvage_columns() {
        assert_eq!(role("wreck.heave"), Role::WreckHeave);
        assert_eq!(role("slings.sling[9].tension"), Role::Tension(8));
        assert_eq!(role("slings.sling[1].slack"), Role::Slack(0));
        assert_eq!(role("sahc_3.power"), Role::Power(2));
        assert_eq!(role("sahc_3.x_c"), Role::Xc(2));
        assert_eq!(role("sahc_10.valve_saturated"), Role::Valve(9));
        assert_eq!(role("sensor.heave_filtered"), Role::Other);
        assert_eq!(role("slings.sling[0].tension"), Role::Other);
    }

    #[test]
    fn observer_computes_metrics_after_warmup_only() {
        let cols: Vec<String> = [
            "wreck.heave",
            "barge.heave",
            "slings.sling[1].tension",
            "slings.sling[1].slack",
            "sahc_1.power",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let mut o = CaseObserver::new(10.0, 2, 100.0, None);
        o.start(&cols).unwrap();
        let dt = 0.01;
        for n in 0..=4000u64 {
            let t = n as f64 * dt;
            let big = if t < 10.0 { 1e3 } else { 1.0 };
            let w = 0.5;
            let s = (w * t).sin();
            let slack = if (t - 20.0).abs() < 0.5 || (t - 30.0).abs() < 0.5 {
                1.0
            } else {
                0.0
            };
            o.record(
                n,
                t,
                &[big * 0.3 * s, big * s, 100.0 + big * 10.0 * s, slack, 50.0],
            )
            .unwrap();
        }
        let m = o.metrics();
        // 30 s of a 0.5 rad/s sine is not whole periods; compare with the exact sample STD
        let xs: Vec<f64> = (1000..=4000).map(|n| (0.5 * n as f64 * dt).sin()).collect();
        let s = crate::metrics::std(&xs);
        assert!((m.barge_heave_std_m - s).abs() < 1e-12);
        assert!((m.heave_efficiency - 0.7).abs() < 1e-9);
        assert!((m.daf - 1.1).abs() < 1e-6);
        assert_eq!(m.slack_events, 2);
        assert!((m.mean_power_w - 50.0).abs() < 1e-9);
        assert_eq!(o.series_t.len(), 2001);
    }
}
