//! The plant under one integrator: the joint state 9 × SAHC (x_c, ẋ_c, P1, P2) + wreck
//! (z, θ, ż, θ̇), its right-hand side (sling tensions from the stage state and the barge motion
//! at the stage time, then each crate's `derivatives`), and the loop that samples the SAHC
//! controllers on the grid and takes one [`try_rk4`] step of the whole state per grid step.
//!
//! The integration step defaults to the SAHC's `internal_step`; time is `t0 + n·dt` on a
//! [`Grid`] with t0 = 0.

use crate::configure::configured;
use crate::series::Series;
use crate::{setup_err, MonolithicError};
use barge_motion::fmu::{BargeMotion, Record};
use fmi2_export::stepping::{try_rk4, Grid, Rk4Sum, StateVector};
use fmi2_export::{Model, Values};
use orchestrator::system::{Component, SystemStructure};
use sahc_cylinder::controller::{pid_sample, PidState};
use sahc_cylinder::physics as sp;
use sahc_cylinder::{policy, SahcCylinder};
use sling_set::SlingSet;
use std::path::Path;
use wreck_dynamics::physics as wp;
use wreck_dynamics::WreckDynamics;

/// Number of lifters.
pub const N: usize = sling_set::physics::N;

/// The plant, ready to integrate.
pub struct Plant {
    sahc: Vec<SahcCylinder>,
    /// Each cylinder's orifice pole bound ([`policy::orifice_pole_gain`]), for the step cut.
    pole_gain: Vec<f64>,
    slings: sling_set::physics::Params,
    wreck: wp::Params,
    barge: Record,
    lead_s: f64,
    /// Integration step [s].
    pub dt_s: f64,
}

/// The joint state: every SAHC in sling order and the wreck.
#[derive(Clone, Copy)]
struct Joint {
    s: [sp::State; N],
    w: wp::State,
}

impl StateVector for Joint {
    #[inline(always)]
    fn zip_map<const K: usize>(&self, o: [&Self; K], f: impl Fn(f64, [f64; K]) -> f64) -> Self {
        Joint {
            s: self.s.zip_map(o.map(|j| &j.s), &f),
            w: self.w.zip_map(o.map(|j| &j.w), &f),
        }
    }
}

impl Joint {
    fn x_c_m(&self) -> [f64; N] {
        self.s.map(|s| s.x_m)
    }
}

/// The SAHC controllers' memory while integrating.
struct Controllers {
    /// Controller period in integration steps, per lifter.
    ratio: Vec<u64>,
    pid: Vec<PidState>,
    last_sample: Vec<Option<u64>>,
    /// Held valve openings x_v [m].
    x_v_m: [f64; N],
}

/// The models the plant is made of.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Sahc,
    Slings,
    Wreck,
    Barge,
}

impl Kind {
    /// The model whose crate declares `model_id` as its `modelIdentifier`.
    fn of(model_id: &str) -> Option<Kind> {
        [
            (Kind::Sahc, SahcCylinder::description()),
            (Kind::Slings, SlingSet::description()),
            (Kind::Wreck, WreckDynamics::description()),
            (Kind::Barge, BargeMotion::description()),
        ]
        .into_iter()
        .find(|(_, md)| md.model_identifier() == model_id)
        .map(|(k, _)| k)
    }
}

/// The components the plant is built from, as they are found.
#[derive(Default)]
struct Parts {
    sahc: Vec<SahcCylinder>,
    sahc_dt_s: Option<f64>,
    slings: Option<sling_set::physics::Params>,
    wreck: Option<wp::Params>,
    barge: Option<(Record, f64)>,
}

impl Parts {
    /// Add component `c`, a `kind` model.
    fn add(&mut self, c: &Component, kind: Kind, barge_res: &Path) -> Result<(), MonolithicError> {
        match kind {
            Kind::Sahc => {
                let (m, v): (SahcCylinder, Values) = configured(&c.name, &c.parameters, None)?;
                self.sahc_dt_s = Some(v.real(sahc_cylinder::fmu::vr::INTERNAL_STEP));
                self.sahc.push(m);
            }
            Kind::Slings => {
                let m: SlingSet = configured(&c.name, &c.parameters, None)?.0;
                self.slings = Some(m.params);
            }
            Kind::Wreck => {
                let m: WreckDynamics = configured(&c.name, &c.parameters, None)?.0;
                self.wreck = Some(m.params);
            }
            Kind::Barge => {
                let (_m, v): (BargeMotion, Values) =
                    configured(&c.name, &c.parameters, Some(barge_res))?;
                let cfg = BargeMotion::read_config(&v, Some(barge_res))
                    .map_err(|e| setup_err(format!("{}: {e}", c.name)))?;
                let rec = cfg
                    .build()
                    .map_err(|e| setup_err(format!("{}: {e}", c.name)))?;
                self.barge = Some((rec, cfg.lead_s));
            }
        }
        Ok(())
    }

    fn finish(self, dt_s: Option<f64>) -> Result<Plant, MonolithicError> {
        if self.sahc.len() != N {
            return Err(setup_err(format!(
                "{} sahc_cylinder components, {N} expected",
                self.sahc.len()
            )));
        }
        let slings = self
            .slings
            .ok_or_else(|| setup_err("no sling_set component"))?;
        let wreck = self
            .wreck
            .ok_or_else(|| setup_err("no wreck_dynamics component"))?;
        let (barge, lead_s) = self
            .barge
            .ok_or_else(|| setup_err("no barge_motion component"))?;
        let dt_s = dt_s.or(self.sahc_dt_s).unwrap_or(1e-3);
        if !(dt_s > 0.0) {
            return Err(setup_err(format!(
                "integration step {dt_s} s: positive expected"
            )));
        }
        let pole_gain = (self.sahc.iter())
            .map(|c| policy::orifice_pole_gain(&c.params))
            .collect();
        Ok(Plant {
            sahc: self.sahc,
            pole_gain,
            slings,
            wreck,
            barge,
            lead_s,
            dt_s,
        })
    }
}

impl Plant {
    /// Build from a system structure whose FMUs exist: components are identified by the
    /// `modelIdentifier` of their FMU ([`crate::model_identifiers`]): `barge_motion`,
    /// 9 × `sahc_cylinder` in sling order, `sling_set`, `wreck_dynamics`; others are ignored.
    /// `barge_resources` is the `barge_motion` resources directory (RAO table); `dt_s`
    /// overrides the integration step.
    pub fn from_system(
        sys: &SystemStructure,
        barge_resources: &Path,
        dt_s: Option<f64>,
    ) -> Result<Plant, MonolithicError> {
        let ids = crate::model_identifiers(sys)?;
        Self::from_identified(sys, &ids, barge_resources, dt_s)
    }

    /// [`Self::from_system`] with each component's `modelIdentifier` given (in component
    /// order), so the FMUs themselves are not read.
    pub fn from_identified(
        sys: &SystemStructure,
        model_ids: &[String],
        barge_resources: &Path,
        dt_s: Option<f64>,
    ) -> Result<Plant, MonolithicError> {
        if model_ids.len() != sys.components.len() {
            return Err(setup_err(format!(
                "{} model identifiers for {} components",
                model_ids.len(),
                sys.components.len()
            )));
        }
        let mut parts = Parts::default();
        for (c, id) in sys.components.iter().zip(model_ids) {
            if let Some(kind) = Kind::of(id) {
                parts.add(c, kind, barge_resources)?;
            }
        }
        parts.finish(dt_s)
    }

    fn barge_pose(&self, t: f64) -> Result<sling_set::Pose, MonolithicError> {
        let m = self
            .barge
            .eval(t)
            .map_err(|e| setup_err(format!("barge at t = {t}: {e}")))?;
        Ok(sling_set::Pose {
            heave_m: m.heave_m,
            pitch_rad: m.pitch_rad,
        })
    }

    /// dy/dt of the joint state at `t` with the valve openings `xv` held.
    fn deriv(&self, t: f64, y: &Joint, xv: &[f64; N]) -> Result<Joint, MonolithicError> {
        let barge = self.barge_pose(t)?;
        let wreck = sling_set::Pose {
            heave_m: y.w.heave_m,
            pitch_rad: y.w.pitch_rad,
        };
        let loads = sling_set::tensions(&self.slings, &barge, &wreck, &y.x_c_m());
        let mut d = *y;
        for (i, (di, c)) in d.s.iter_mut().zip(&self.sahc).enumerate() {
            *di = sp::derivatives(&c.params, &y.s[i], loads.slings[i].tension_top_n, xv[i]);
        }
        d.w = wp::derivatives(&self.wreck, &y.w, loads.force_n, loads.moment_n_m);
        Ok(d)
    }

    fn controllers(&self) -> Controllers {
        Controllers {
            ratio: (self.sahc.iter())
                .map(|s| policy::sample_ratio(s.pid.period_s, self.dt_s))
                .collect(),
            pid: self.sahc.iter().map(|s| s.pid_state).collect(),
            last_sample: self.sahc.iter().map(|s| s.last_sample).collect(),
            x_v_m: [0.0; N],
        }
    }

    /// The controllers whose sample is due at grid index `n` (time `t`) sample the oracle
    /// reference; every valve opening is then held over the step.
    fn sample(
        &self,
        n: u64,
        t: f64,
        y: &Joint,
        c: &mut Controllers,
    ) -> Result<(), MonolithicError> {
        let oracle = self
            .barge
            .eval(t + self.lead_s)
            .map_err(|e| setup_err(format!("barge oracle at t = {t}: {e}")))?;
        for (i, s) in self.sahc.iter().enumerate() {
            if policy::sample_due(s.params.mode, true, n, c.last_sample[i], c.ratio[i]) {
                let x_ref =
                    sp::compensation_reference(oracle.heave_m, oracle.pitch_rad, s.x_position_m);
                pid_sample(&s.pid, &mut c.pid[i], x_ref, y.s[i].x_m);
                c.last_sample[i] = Some(n);
            }
            c.x_v_m[i] = c.pid[i].x_v_m;
        }
        Ok(())
    }

    /// One step of the joint state from `t` ([`policy::rk4_splits`] RK4 steps), with the SAHC
    /// policy after it (Locked cylinders stay, active ones are clamped).
    fn step(&self, t: f64, y: &Joint, xv: &[f64; N]) -> Result<Joint, MonolithicError> {
        // The step is cut into equal RK4 steps as the FMU cuts its sub-step, by the most any
        // cylinder needs (1 unless a chamber is nearly empty with the valve wide open).
        let splits = (self.sahc.iter().zip(&self.pole_gain).zip(&y.s).zip(xv))
            .map(|(((c, &gain), s), &v)| policy::rk4_splits(&c.params, gain, s.x_m, v, self.dt_s))
            .max()
            .unwrap_or(1);
        let h = self.dt_s / f64::from(splits);
        let mut ny = *y;
        for k in 0..splits {
            let tk = t + f64::from(k) * h;
            ny = try_rk4(tk, &ny, h, Rk4Sum::InOrder, |ts, st: &Joint| {
                self.deriv(ts, st, xv)
            })?;
        }
        for (i, c) in self.sahc.iter().enumerate() {
            ny.s[i] = if policy::integrates(c.params.mode) {
                policy::clamp_after_step(&c.params, ny.s[i])
            } else {
                y.s[i]
            };
        }
        let finite = ny.w.heave_m.is_finite()
            && ny
                .s
                .iter()
                .all(|s| s.x_m.is_finite() && s.p1_pa.is_finite());
        if !finite {
            return Err(setup_err(format!("state became non-finite at t = {t}")));
        }
        Ok(ny)
    }

    /// Integrate to `stop_s`, recording every `record_every_s` (rounded to steps).
    pub fn run(&mut self, stop_s: f64, record_every_s: f64) -> Result<Series, MonolithicError> {
        let grid = Grid::new(0.0, self.dt_s);
        let n_end = (stop_s / self.dt_s).round() as u64;
        let rec_every = ((record_every_s / self.dt_s).round() as u64).max(1);
        let mut y = Joint {
            s: [sp::State::default(); N],
            w: wp::State::default(),
        };
        for (yi, c) in y.s.iter_mut().zip(&self.sahc) {
            *yi = c.state;
        }
        let mut ctl = self.controllers();
        let mut out = Series::default();
        for n in 0..=n_end {
            let t = grid.point(n);
            if n % rec_every == 0 {
                out.time_s.push(t);
                out.wreck_heave_m.push(y.w.heave_m);
                out.wreck_pitch_rad.push(y.w.pitch_rad);
                out.x_c_m.push(y.x_c_m());
            }
            if n == n_end {
                break;
            }
            self.sample(n, t, &y, &mut ctl)?;
            y = self.step(t, &y, &ctl.x_v_m)?;
        }
        Ok(out)
    }
}
