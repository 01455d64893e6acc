//! Monolithic reference of the salvage plant: the same physics crates as the FMUs
//! (`sahc_cylinder`, `sling_set`, `wreck_dynamics`, `barge_motion`, linked as rlibs) under
//! **one** fixed-step RK4 integrator over the joint state — 9 × (x_c, ẋ_c, P1, P2) + wreck
//! (z, θ, ż, θ̇) — with the algebraic sling tensions evaluated at every RK4 stage from the
//! stage state and the barge motion at the stage time. No co-simulation splitting, so the
//! difference between a co-simulation and this run is the coupling error.
//!
//! Parameters are those of the system file's components (applied to each crate's variable
//! table exactly as the FMU would receive them, through the crate's own `Model` impl), so both
//! runs share every parameter. Kept as in the FMUs: the SAHC PID sampled every
//! `controller_period` on the integration grid with the valve held in between (ZOH), the
//! cavitation clamp P ≥ p_min after each step in active mode, and the reference
//! `x_c,ref = −Δz_lifter` from the barge's *oracle* motion at `t + lead` (the wiring of
//! `examples/salvage/oracle.ssd`; sensor/predictor instances are not modelled here).
//! The integration step defaults to the SAHC's `internal_step`.

use crate::system::{SystemStructure, Value};
use fmi2_export::{InstantiateContext, Model, NoLog, Values};
use modeldesc::VarKind;
use std::path::Path;

use barge_motion::fmu::{BargeMotion, Record};
use sahc_cylinder::physics as sp;
use sahc_cylinder::SahcCylinder;
use sling_set::SlingSet;
use wreck_dynamics::physics as wp;
use wreck_dynamics::WreckDynamics;

/// Number of lifters.
pub const N: usize = sling_set::physics::N;

/// Why the reference could not be built.
#[derive(Debug, thiserror::Error)]
pub enum MonolithicError {
    #[error("monolithic reference: {0}")]
    Setup(String),
}

fn setup_err(m: impl std::fmt::Display) -> MonolithicError {
    MonolithicError::Setup(m.to_string())
}

/// Apply a component's parameters to a crate's variable table, instantiate and initialize it.
fn configured<M: Model>(
    instance: &str,
    params: &[(String, Value)],
    resource_dir: Option<&Path>,
) -> Result<(M, Values), MonolithicError> {
    let md = M::description();
    let mut v = Values::from_description(&md);
    for (name, val) in params {
        let sv = md
            .variable(name)
            .ok_or_else(|| setup_err(format!("{instance}: no variable {name:?}")))?;
        let vr = sv.value_reference;
        match (&sv.kind, val) {
            (VarKind::Real { .. }, Value::Real(x)) => v.set_real(vr, *x),
            (VarKind::Real { .. }, Value::Integer(x)) => v.set_real(vr, *x as f64),
            (VarKind::Integer { .. }, Value::Integer(x)) => v.set_integer(vr, *x),
            (VarKind::Boolean { .. }, Value::Boolean(x)) => v.set_boolean(vr, *x),
            (VarKind::String { .. }, Value::String(x)) => v.set_string(vr, x),
            _ => {
                return Err(setup_err(format!(
                    "{instance}.{name}: value {val:?} does not fit the variable type"
                )))
            }
        }
    }
    let ctx = InstantiateContext {
        instance_name: instance,
        resource_dir,
    };
    let mut m = M::instantiate(&ctx, &mut v, &mut NoLog)
        .map_err(|e| setup_err(format!("{instance}: {e}")))?;
    m.exit_initialization(&mut v, 0.0, &mut NoLog)
        .map_err(|e| setup_err(format!("{instance}: {e}")))?;
    Ok((m, v))
}

fn model_of(fmu: &Path) -> String {
    fmu.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The plant, ready to integrate.
pub struct Plant {
    sahc: Vec<SahcCylinder>,
    slings: sling_set::physics::Params,
    wreck: wp::Params,
    barge: Record,
    lead_s: f64,
    /// Integration step [s].
    pub dt_s: f64,
}

/// Recorded reference series.
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub time_s: Vec<f64>,
    pub wreck_heave_m: Vec<f64>,
    pub wreck_pitch_rad: Vec<f64>,
    pub x_c_m: Vec<[f64; N]>,
}

#[derive(Clone, Copy)]
struct Joint {
    s: [sp::State; N],
    w: wp::State,
}

impl Plant {
    /// Build from a system structure (components identified by their FMU file name:
    /// `barge_motion`, 9 × `sahc_cylinder` in sling order, `sling_set`, `wreck_dynamics`).
    /// `barge_resources` is the `barge_motion` resources directory (RAO table).
    pub fn from_system(
        sys: &SystemStructure,
        barge_resources: &Path,
        dt_s: Option<f64>,
    ) -> Result<Plant, MonolithicError> {
        let mut sahc = Vec::new();
        let mut slings = None;
        let mut wreck = None;
        let mut barge = None;
        let mut sahc_dt = None;
        for c in &sys.components {
            match model_of(&c.fmu).as_str() {
                "sahc_cylinder" => {
                    let (m, v): (SahcCylinder, Values) = configured(&c.name, &c.parameters, None)?;
                    sahc_dt = Some(v.real(sahc_cylinder::fmu::vr::INTERNAL_STEP));
                    sahc.push(m);
                }
                "sling_set" => {
                    slings = Some(
                        configured::<SlingSet>(&c.name, &c.parameters, None)?
                            .0
                            .params,
                    )
                }
                "wreck_dynamics" => {
                    wreck = Some(
                        configured::<WreckDynamics>(&c.name, &c.parameters, None)?
                            .0
                            .params,
                    )
                }
                "barge_motion" => {
                    let (_m, v): (BargeMotion, Values) =
                        configured(&c.name, &c.parameters, Some(barge_resources))?;
                    let cfg = BargeMotion::read_config(&v, Some(barge_resources))
                        .map_err(|e| setup_err(format!("{}: {e}", c.name)))?;
                    let rec = cfg
                        .build()
                        .map_err(|e| setup_err(format!("{}: {e}", c.name)))?;
                    barge = Some((rec, cfg.lead_s));
                }
                _ => {}
            }
        }
        if sahc.len() != N {
            return Err(setup_err(format!(
                "{} sahc_cylinder components, {N} expected",
                sahc.len()
            )));
        }
        let slings = slings.ok_or_else(|| setup_err("no sling_set component"))?;
        let wreck = wreck.ok_or_else(|| setup_err("no wreck_dynamics component"))?;
        let (barge, lead_s) = barge.ok_or_else(|| setup_err("no barge_motion component"))?;
        let dt_s = dt_s.or(sahc_dt).unwrap_or(1e-3);
        if !(dt_s > 0.0) {
            return Err(setup_err(format!(
                "integration step {dt_s} s: positive expected"
            )));
        }
        Ok(Plant {
            sahc,
            slings,
            wreck,
            barge,
            lead_s,
            dt_s,
        })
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

    fn deriv(&self, t: f64, y: &Joint, xv: &[f64; N]) -> Result<Joint, MonolithicError> {
        let barge = self.barge_pose(t)?;
        let wreck = sling_set::Pose {
            heave_m: y.w.heave_m,
            pitch_rad: y.w.pitch_rad,
        };
        let mut xc = [0.0; N];
        for i in 0..N {
            xc[i] = y.s[i].x_m;
        }
        let loads = sling_set::tensions(&self.slings, &barge, &wreck, &xc);
        let mut d = *y;
        for i in 0..N {
            d.s[i] = sp::derivatives(
                &self.sahc[i].params,
                &y.s[i],
                loads.slings[i].tension_top_n,
                xv[i],
            );
        }
        d.w = wp::derivatives(&self.wreck, &y.w, loads.force_n, loads.moment_n_m);
        Ok(d)
    }

    /// Integrate to `stop_s`, recording every `record_every_s` (rounded to steps).
    pub fn run(&mut self, stop_s: f64, record_every_s: f64) -> Result<Series, MonolithicError> {
        let dt = self.dt_s;
        let n_end = (stop_s / dt).round() as u64;
        let rec_every = ((record_every_s / dt).round() as u64).max(1);
        let mut y = Joint {
            s: [sp::State::default(); N],
            w: wp::State::default(),
        };
        for i in 0..N {
            y.s[i] = self.sahc[i].state;
        }
        let ratio: Vec<u64> = self
            .sahc
            .iter()
            .map(|s| ((s.pid.period_s / dt).round() as u64).max(1))
            .collect();
        let mut pid: Vec<_> = self.sahc.iter().map(|s| s.pid_state).collect();
        let mut xv = [0.0; N];
        let mut out = Series::default();
        let axpy = |a: &Joint, h: f64, d: &Joint| -> Joint {
            let mut r = *a;
            for i in 0..N {
                r.s[i].x_m += h * d.s[i].x_m;
                r.s[i].v_m_s += h * d.s[i].v_m_s;
                r.s[i].p1_pa += h * d.s[i].p1_pa;
                r.s[i].p2_pa += h * d.s[i].p2_pa;
            }
            r.w.heave_m += h * d.w.heave_m;
            r.w.pitch_rad += h * d.w.pitch_rad;
            r.w.heave_rate_m_s += h * d.w.heave_rate_m_s;
            r.w.pitch_rate_rad_s += h * d.w.pitch_rate_rad_s;
            r
        };
        for n in 0..=n_end {
            let t = n as f64 * dt;
            if n % rec_every == 0 {
                out.time_s.push(t);
                out.wreck_heave_m.push(y.w.heave_m);
                out.wreck_pitch_rad.push(y.w.pitch_rad);
                let mut xc = [0.0; N];
                for i in 0..N {
                    xc[i] = y.s[i].x_m;
                }
                out.x_c_m.push(xc);
            }
            if n == n_end {
                break;
            }
            // controller samples on the grid (the FMU's rule: grid index multiple of the ratio)
            let oracle = self
                .barge
                .eval(t + self.lead_s)
                .map_err(|e| setup_err(format!("barge oracle at t = {t}: {e}")))?;
            for i in 0..N {
                let s = &self.sahc[i];
                if s.params.mode == sp::Mode::Active && n % ratio[i] == 0 {
                    let x_ref = sp::compensation_reference(
                        oracle.heave_m,
                        oracle.pitch_rad,
                        s.x_position_m,
                    );
                    sahc_cylinder::controller::pid_sample(&s.pid, &mut pid[i], x_ref, y.s[i].x_m);
                }
                xv[i] = pid[i].x_v_m;
            }
            let k1 = self.deriv(t, &y, &xv)?;
            let k2 = self.deriv(t + 0.5 * dt, &axpy(&y, 0.5 * dt, &k1), &xv)?;
            let k3 = self.deriv(t + 0.5 * dt, &axpy(&y, 0.5 * dt, &k2), &xv)?;
            let k4 = self.deriv(t + dt, &axpy(&y, dt, &k3), &xv)?;
            let mut ny = y;
            let sum = |a: f64, b: f64, c: f64, d: f64| dt / 6.0 * (a + 2.0 * b + 2.0 * c + d);
            for i in 0..N {
                if self.sahc[i].params.mode == sp::Mode::Locked {
                    continue;
                }
                ny.s[i].x_m += sum(k1.s[i].x_m, k2.s[i].x_m, k3.s[i].x_m, k4.s[i].x_m);
                ny.s[i].v_m_s += sum(k1.s[i].v_m_s, k2.s[i].v_m_s, k3.s[i].v_m_s, k4.s[i].v_m_s);
                ny.s[i].p1_pa += sum(k1.s[i].p1_pa, k2.s[i].p1_pa, k3.s[i].p1_pa, k4.s[i].p1_pa);
                ny.s[i].p2_pa += sum(k1.s[i].p2_pa, k2.s[i].p2_pa, k3.s[i].p2_pa, k4.s[i].p2_pa);
                if self.sahc[i].params.mode == sp::Mode::Active {
                    let pmin = self.sahc[i].params.p_min_pa;
                    ny.s[i].p1_pa = ny.s[i].p1_pa.max(pmin);
                    ny.s[i].p2_pa = ny.s[i].p2_pa.max(pmin);
                }
            }
            ny.w.heave_m += sum(k1.w.heave_m, k2.w.heave_m, k3.w.heave_m, k4.w.heave_m);
            ny.w.pitch_rad += sum(
                k1.w.pitch_rad,
                k2.w.pitch_rad,
                k3.w.pitch_rad,
                k4.w.pitch_rad,
            );
            ny.w.heave_rate_m_s += sum(
                k1.w.heave_rate_m_s,
                k2.w.heave_rate_m_s,
                k3.w.heave_rate_m_s,
                k4.w.heave_rate_m_s,
            );
            ny.w.pitch_rate_rad_s += sum(
                k1.w.pitch_rate_rad_s,
                k2.w.pitch_rate_rad_s,
                k3.w.pitch_rate_rad_s,
                k4.w.pitch_rate_rad_s,
            );
            let finite = ny.w.heave_m.is_finite()
                && ny
                    .s
                    .iter()
                    .all(|s| s.x_m.is_finite() && s.p1_pa.is_finite());
            if !finite {
                return Err(setup_err(format!("state became non-finite at t = {t}")));
            }
            y = ny;
        }
        Ok(out)
    }
}

/// Standard deviation of `x` over samples whose time is ≥ `from_s`.
pub fn std_from(t: &[f64], x: &[f64], from_s: f64) -> f64 {
    let v: Vec<f64> = t
        .iter()
        .zip(x)
        .filter(|(t, _)| **t >= from_s)
        .map(|(_, x)| *x)
        .collect();
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}
