//! Wreck heave and pitch dynamics, Zhang et al. 2023 Sect. 2.2.3 (Eqs. 7–14), written about the
//! static equilibrium (deviation form, README). FMI-free.
//!
//! ```text
//! k_add·m·z̈ + D_z·ż|ż| = F                        (7), F = Σ k_s·Δl_i (deviation force)
//! D_z = ½·C_D·ρ·L·B·cosθ                          (8)
//! k_add·I·θ̈ + D_r·θ̇|θ̇| = M                        (9, θ̂ read as θ̈ / θ̇), M from Eq. 10
//! v = θ̇·r,  dD = ½C_Dρ v|v| B dr                  (11, 12; θ in Eq. 11 read as θ̇)
//! D_r = 2∫₀^{L/2} ½C_Dρ B r³ dr = C_D·ρ·B·L⁴/64     (13, 14)
//! ```
//!
//! Gravity, buoyancy F_b and the static sling preloads cancel in the static balance, so they do
//! not appear. Heave is upward positive; pitch positive raises the +x end (paper Eq. 3).

use fmi2_export::stepping::{rk4, Rk4Sum, StateVector};
use serde::{Deserialize, Serialize};

/// Wreck parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// m, (effective) mass before the added-mass factor [kg].
    pub mass_kg: f64,
    /// I, pitch inertia before the added-mass factor [kg·m²].
    pub inertia_kg_m2: f64,
    /// k_add, added-mass factor applied to both m and I [-] (Table 3: 1.5).
    pub added_mass_factor: f64,
    /// C_D, drag shape coefficient [-] (not given; 1.2, README). 0 switches drag off.
    pub cd: f64,
    /// L_w [m] (90).
    pub length_m: f64,
    /// B_w [m] (20).
    pub breadth_m: f64,
    /// ρ_sea [kg/m³] (1025).
    pub rho_sea_kg_m3: f64,
}

/// Which mass/inertia pair to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MassVariant {
    /// Paper-literal: m = 2500 t, I = 1.7e9 kg·m² (Table 3; I = 2500 t·(90² + 8²)/12).
    PaperLiteral,
    /// Wreck + nine claws: m = 4660 t (= 9 × 517.8 t, the per-sling 518 t), I = 1.7e9 +
    /// 240 t·Σx² = 3.14e9 kg·m² (default; the README derives it).
    WreckAndClaws,
    /// The `mass` and `inertia` parameters as given.
    Custom,
}

impl MassVariant {
    /// From the FMI Integer `mass_variant` (0, 1, 2).
    pub fn from_int(i: i32) -> Option<MassVariant> {
        match i {
            0 => Some(MassVariant::PaperLiteral),
            1 => Some(MassVariant::WreckAndClaws),
            2 => Some(MassVariant::Custom),
            _ => None,
        }
    }
    /// (mass [kg], inertia [kg·m²]) of the variant; `custom` for [`MassVariant::Custom`].
    pub fn mass_inertia(self, custom: (f64, f64)) -> (f64, f64) {
        match self {
            MassVariant::PaperLiteral => (2.5e6, 1.7e9),
            MassVariant::WreckAndClaws => (4.66e6, 1.7e9 + 240e3 * 6000.0),
            MassVariant::Custom => custom,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        let (m, i) = MassVariant::WreckAndClaws.mass_inertia((0.0, 0.0));
        Params {
            mass_kg: m,
            inertia_kg_m2: i,
            added_mass_factor: 1.5,
            cd: 1.2,
            length_m: 90.0,
            breadth_m: 20.0,
            rho_sea_kg_m3: 1025.0,
        }
    }
}

impl Params {
    /// Heave drag coefficient D_z(θ) = ½·C_D·ρ·L·B·cosθ [N·s²/m²] (Eq. 8).
    pub fn heave_drag(&self, pitch_rad: f64) -> f64 {
        0.5 * self.cd * self.rho_sea_kg_m3 * self.length_m * self.breadth_m * pitch_rad.cos()
    }
    /// Pitch drag coefficient D_r = C_D·ρ·B·L⁴/64 [N·m·s²] (Eq. 14).
    pub fn pitch_drag(&self) -> f64 {
        self.cd * self.rho_sea_kg_m3 * self.breadth_m * self.length_m.powi(4) / 64.0
    }
    /// k_add·m [kg].
    pub fn dynamic_mass(&self) -> f64 {
        self.added_mass_factor * self.mass_kg
    }
    /// k_add·I [kg·m²].
    pub fn dynamic_inertia(&self) -> f64 {
        self.added_mass_factor * self.inertia_kg_m2
    }
}

/// Wreck state about static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct State {
    /// z_w [m], upward.
    pub heave_m: f64,
    /// θ_w [rad], +x end up.
    pub pitch_rad: f64,
    /// ż_w [m/s].
    pub heave_rate_m_s: f64,
    /// θ̇_w [rad/s].
    pub pitch_rate_rad_s: f64,
}

impl StateVector for State {
    #[inline(always)]
    fn zip_map<const K: usize>(&self, o: [&Self; K], f: impl Fn(f64, [f64; K]) -> f64) -> Self {
        State {
            heave_m: f(self.heave_m, o.map(|s| s.heave_m)),
            pitch_rad: f(self.pitch_rad, o.map(|s| s.pitch_rad)),
            heave_rate_m_s: f(self.heave_rate_m_s, o.map(|s| s.heave_rate_m_s)),
            pitch_rate_rad_s: f(self.pitch_rate_rad_s, o.map(|s| s.pitch_rate_rad_s)),
        }
    }
}

/// Time derivatives for deviation force `force_n` [N] and moment `moment_n_m` [N·m]
/// (Eqs. 7 and 9 solved for the accelerations).
pub fn derivatives(p: &Params, s: &State, force_n: f64, moment_n_m: f64) -> State {
    let zd = s.heave_rate_m_s;
    let td = s.pitch_rate_rad_s;
    let zdd = (force_n - p.heave_drag(s.pitch_rad) * zd * zd.abs()) / p.dynamic_mass();
    let tdd = (moment_n_m - p.pitch_drag() * td * td.abs()) / p.dynamic_inertia();
    State {
        heave_m: zd,
        pitch_rad: td,
        heave_rate_m_s: zdd,
        pitch_rate_rad_s: tdd,
    }
}

/// One RK4 step with force and moment held (ZOH).
pub fn rk4_step(p: &Params, s: &State, force_n: f64, moment_n_m: f64, h_s: f64) -> State {
    rk4_step_with(p, s, h_s, |_| (force_n, moment_n_m))
}

/// One RK4 step with the loads evaluated from the state at each stage (`loads(&State) ->
/// (force, moment)`), e.g. locked slings `(−9k_s·z, −k_sΣx²·θ)` for a monolithic run. The
/// step is the shared [`fmi2_export::stepping::rk4`] ([`Rk4Sum::InOrder`]).
pub fn rk4_step_with<F: FnMut(&State) -> (f64, f64)>(
    p: &Params,
    s: &State,
    h_s: f64,
    mut loads: F,
) -> State {
    rk4(0.0, s, h_s, Rk4Sum::InOrder, |_, y: &State| {
        let (force_n, moment_n_m) = loads(y);
        derivatives(p, y, force_n, moment_n_m)
    })
}

/// Kinetic energy ½k_add·m·ż² + ½k_add·I·θ̇² [J].
pub fn kinetic_energy(p: &Params, s: &State) -> f64 {
    0.5 * p.dynamic_mass() * s.heave_rate_m_s.powi(2)
        + 0.5 * p.dynamic_inertia() * s.pitch_rate_rad_s.powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    const KS: f64 = 1.31e6;
    const X: [f64; 9] = [-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0];

    /// Exact locked-sling loads (Eqs. 4–6, 10 with x_c = 0, still barge).
    fn locked_loads(s: &State) -> (f64, f64) {
        let (mut f, mut m) = (0.0, 0.0);
        for x in X {
            let dl = -(s.heave_m + x * s.pitch_rad.sin());
            f += KS * dl;
            m += KS * dl * x * s.pitch_rad.cos();
        }
        (f, m)
    }
    fn spring_energy(s: &State) -> f64 {
        X.iter()
            .map(|x| 0.5 * KS * (s.heave_m + x * s.pitch_rad.sin()).powi(2))
            .sum()
    }

    #[test]
    fn drag_coefficients_eq8_eq14() {
        let p = Params::default();
        assert!((p.heave_drag(0.0) - 1.107e6).abs() < 1e3);
        assert!(
            (p.pitch_drag() - 2.522e10).abs() < 1e7,
            "{}",
            p.pitch_drag()
        );
        // Eq. 14 by numerical integration of Eq. 13: 2∫₀^{L/2} ½CdρB r³ dr
        let n = 10000;
        let dr = p.length_m / 2.0 / n as f64;
        let s: f64 = (0..n).map(|i| ((i as f64 + 0.5) * dr).powi(3) * dr).sum();
        let dr_num = 2.0 * 0.5 * p.cd * p.rho_sea_kg_m3 * p.breadth_m * s;
        assert!((dr_num - p.pitch_drag()).abs() < 1e-6 * p.pitch_drag());
    }

    #[test]
    fn free_oscillation_period_locked_matches_closed_form() {
        for variant in [MassVariant::PaperLiteral, MassVariant::WreckAndClaws] {
            let (m, i) = variant.mass_inertia((0.0, 0.0));
            let p = Params {
                mass_kg: m,
                inertia_kg_m2: i,
                cd: 0.0,
                ..Params::default()
            };
            let t_closed = 2.0 * std::f64::consts::PI * (p.dynamic_mass() / (9.0 * KS)).sqrt();
            let h = 1e-3;
            let mut s = State {
                heave_m: 0.01,
                ..State::default()
            };
            let mut crossings = vec![];
            let mut t = 0.0;
            for n in 0..40_000 {
                let s1 = rk4_step_with(&p, &s, h, locked_loads);
                if s.heave_rate_m_s > 0.0 && s1.heave_rate_m_s <= 0.0 {
                    // interpolate the maximum (velocity zero crossing)
                    let frac = s.heave_rate_m_s / (s.heave_rate_m_s - s1.heave_rate_m_s);
                    crossings.push(t + frac * h);
                }
                s = s1;
                t = (n + 1) as f64 * h;
            }
            let t_num =
                (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
            assert!(
                (t_num - t_closed).abs() < 1e-4 * t_closed,
                "{variant:?}: {t_num} vs {t_closed}"
            );
            // Pitch: closed form 2π√(k_add·I/(k_s·Σx²)), small amplitude.
            let tp = 2.0 * std::f64::consts::PI * (p.dynamic_inertia() / (KS * 6000.0)).sqrt();
            let mut s = State {
                pitch_rad: 1e-4,
                ..State::default()
            };
            let mut cr = vec![];
            for n in 0..40_000 {
                let s1 = rk4_step_with(&p, &s, h, locked_loads);
                if s.pitch_rate_rad_s > 0.0 && s1.pitch_rate_rad_s <= 0.0 {
                    let frac = s.pitch_rate_rad_s / (s.pitch_rate_rad_s - s1.pitch_rate_rad_s);
                    cr.push(n as f64 * h + frac * h);
                }
                s = s1;
            }
            let tp_num = (cr[cr.len() - 1] - cr[0]) / (cr.len() - 1) as f64;
            eprintln!(
                "{variant:?}: heave period {t_num:.5} s (closed {t_closed:.5}), pitch {tp_num:.5} s (closed {tp:.5})"
            );
            assert!(
                (tp_num - tp).abs() < 1e-4 * tp,
                "{variant:?}: pitch {tp_num} vs {tp}"
            );
        }
    }

    #[test]
    fn energy_conserved_without_drag() {
        let p = Params {
            cd: 0.0,
            ..Params::default()
        };
        let mut s = State {
            heave_m: 0.3,
            pitch_rad: 0.01,
            ..State::default()
        };
        let e0 = kinetic_energy(&p, &s) + spring_energy(&s);
        let h = 5e-3;
        let mut worst: f64 = 0.0;
        for _ in 0..(200.0 / h) as usize {
            s = rk4_step_with(&p, &s, h, locked_loads);
            let e = kinetic_energy(&p, &s) + spring_energy(&s);
            worst = worst.max(((e - e0) / e0).abs());
        }
        eprintln!("energy drift over 200 s at h = 5 ms: {worst:.2e}");
        assert!(worst < 1e-6, "relative energy drift {worst}");
    }

    #[test]
    fn drag_dissipates() {
        let p = Params::default();
        let mut s = State {
            heave_m: 0.3,
            pitch_rad: 0.01,
            ..State::default()
        };
        let e0 = kinetic_energy(&p, &s) + spring_energy(&s);
        for _ in 0..20_000 {
            s = rk4_step_with(&p, &s, 1e-3, locked_loads);
        }
        assert!(kinetic_energy(&p, &s) + spring_energy(&s) < 0.9 * e0);
    }

    #[test]
    fn no_load_no_motion() {
        let p = Params::default();
        let mut s = State::default();
        for _ in 0..1000 {
            s = rk4_step(&p, &s, 0.0, 0.0, 0.01);
        }
        assert_eq!(s, State::default());
    }
}
