//! The state-space model and its steady-state Kalman filter (equations in README.md).
//!
//! Motion model: M damped resonators, one per frequency band of the response spectrum,
//!   p̈_j + 2ζ_j ω_j ṗ_j + ω_j² p_j = √(4ζ_j ω_j³) w_j   (w_j unit white noise: Var p_j = 1),
//! heave and pitch  x_a = Σ_j Re(g_aj) p_j − Im(g_aj) ṗ_j / ω_j, with g_j the principal
//! eigenvector × √eigenvalue of the band's integrated 2 × 2 cross-spectral matrix (one wave
//! elevation drives both channels, so each band is coherent). Exact discretisation (Van Loan).
//!
//! Input chain: u_k = z_k[0] per channel, z_{k+1} = Φ_f z_k + Γ_f (x_k + n_k) for Eq. 21 (the
//! sensor's timing: the value at t_k holds measurements up to k − 1), or u_k = x_k + n_k without
//! it; n white with the contract's std. With the filtered target (`target` = 1) a second,
//! noise-free copy of the filter states, driven by the motion alone, gives F(x) ([`discretise`]).

// Indexing here is in bounds by construction: matrix kernels over the state dimension n fixed when the model is built; every index is below n by the loop bounds.
#![allow(clippy::indexing_slicing)]

use nalgebra::DMatrix;
use predictor_common::InputChain;
use predictor_wiener::ResponseSpectrum;
use serde::{Deserialize, Serialize};

/// Relative measurement-noise floor (keeps the innovation covariance invertible on clean or
/// filtered inputs, whose measurement equation has no noise): R ≥ (1e-4 · signal std)².
pub const R_FLOOR: f64 = 1e-4;
/// Energy quantiles that bound the modelled band.
const BAND_QUANTILES: (f64, f64) = (0.002, 0.998);
/// Riccati iterations at most, and the relative convergence tolerance.
const RICCATI_MAX_ITER: usize = 40_000;
const RICCATI_TOL: f64 = 1e-11;
/// Doubling steps at most (each doubles the horizon of the recursion).
const SDA_MAX_ITER: usize = 60;

/// Resonator-sum model of the clean motion (continuous time).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Resonators {
    /// Centre frequencies ω_j [rad/s].
    pub omega: Vec<f64>,
    /// Damping ratios ζ_j.
    pub zeta: Vec<f64>,
    /// Output gains g_aj as (re, im): `gain[a][j]`.
    pub gain: [Vec<(f64, f64)>; 2],
    /// Second-order stages per band (1: a resonator; 2: a resonator driven by another, with
    /// the same ω_j and ζ_j, whose spectrum falls off twice as fast away from ω_j).
    pub stages: usize,
}

/// Fit `m` resonators to `rs`; `bandwidth` = half-power bandwidth / band width (κ).
pub fn fit_resonators(
    rs: &ResponseSpectrum,
    m: usize,
    bandwidth: f64,
    stages: usize,
) -> Option<Resonators> {
    let stages = stages.clamp(1, 2);
    let om = rs.omega();
    let var = [rs.cov(0, 0, 0.0), rs.cov(1, 1, 0.0)];
    if !(var[0] > 0.0 && var[1] > 0.0) || om.is_empty() || m == 0 {
        return None;
    }
    // Band limits from the cumulative normalised energy.
    let e: Vec<f64> = (0..om.len())
        .map(|k| rs.product(0, 0, k).0 / var[0] + rs.product(1, 1, k).0 / var[1])
        .collect();
    let total: f64 = e.iter().sum();
    let quantile = |q: f64| {
        let mut acc = 0.0;
        for (k, v) in e.iter().enumerate() {
            acc += v;
            if acc >= q * total {
                return om[k];
            }
        }
        om[om.len() - 1]
    };
    let (lo, hi) = (quantile(BAND_QUANTILES.0), quantile(BAND_QUANTILES.1));
    if !(hi > lo) {
        return None;
    }
    // Band edges: the mean of equal-energy edges (narrow where the spectrum peaks) and
    // equal-width edges (so the tails are not left to a few wide resonators).
    let mix = EDGE_MIX;
    let edges: Vec<f64> = (0..=m)
        .map(|i| {
            let f = i as f64 / m as f64;
            let qe = quantile(BAND_QUANTILES.0 + (BAND_QUANTILES.1 - BAND_QUANTILES.0) * f);
            mix * qe + (1.0 - mix) * (lo + (hi - lo) * f)
        })
        .collect();
    let d_omega = if om.len() > 1 { om[1] - om[0] } else { 1.0 };
    // Per band: centre, damping and the principal direction e_j of the band's integrated
    // 2 × 2 cross-spectral matrix [[a, c], [c*, b]] (one wave elevation drives both channels).
    type Band = (f64, f64, [(f64, f64); 2], f64);
    let mut cand: Vec<Band> = Vec::new();
    for j in 0..m {
        let (a0, a1) = (edges[j], edges[j + 1]);
        let width = (a1 - a0).max(d_omega);
        let (mut a, mut b, mut cr, mut ci) = (0.0, 0.0, 0.0, 0.0);
        for (k, w) in om.iter().enumerate() {
            if *w >= a0 && (*w < a1 || (j == m - 1 && *w <= a1)) {
                a += rs.product(0, 0, k).0;
                b += rs.product(1, 1, k).0;
                let p = rs.product(0, 1, k);
                cr += p.0;
                ci += p.1;
            }
        }
        let c2 = cr * cr + ci * ci;
        let half = 0.5 * (a - b);
        let lambda = 0.5 * (a + b) + (half * half + c2).sqrt();
        if lambda <= 0.0 {
            continue;
        }
        // Eigenvector for λ: (λ − b, c*) or (c, λ − a), the better conditioned.
        let (v0, v1) = if a >= b {
            ((lambda - b, 0.0), (cr, -ci))
        } else {
            ((cr, ci), (lambda - a, 0.0))
        };
        let norm = (v0.0 * v0.0 + v0.1 * v0.1 + v1.0 * v1.0 + v1.1 * v1.1).sqrt();
        if norm <= 0.0 {
            continue;
        }
        let wc = 0.5 * (a0 + a1);
        let zeta = (bandwidth * width / (2.0 * wc)).min(0.7);
        cand.push((
            wc,
            zeta,
            [(v0.0 / norm, v0.1 / norm), (v1.0 / norm, v1.1 / norm)],
            lambda,
        ));
    }
    if cand.is_empty() {
        return None;
    }
    // Variances λ_j ≥ 0 by non-negative least squares on the normalised energy density
    // e(ω) = S_hh/Var h + S_pp/Var p: Σ_j λ_j L_j(ω) (|e_hj|²/Var h + |e_pj|²/Var p) ≈ e(ω),
    // L_j the one-sided density of a unit-variance resonator (the tails of neighbouring
    // resonators overlap; the fit removes their excess).
    let stride = (om.len() / 400).max(1);
    let rows: Vec<usize> = (0..om.len()).step_by(stride).collect();
    let basis: Vec<Vec<f64>> = cand
        .iter()
        .map(|(wc, z, e, _)| {
            let wt = (e[0].0 * e[0].0 + e[0].1 * e[0].1) / var[0]
                + (e[1].0 * e[1].0 + e[1].1 * e[1].1) / var[1];
            let norm = stage_norm(*wc, *z, stages);
            rows.iter()
                .map(|&k| wt * stage_density(*wc, *z, stages, norm, om[k]))
                .collect()
        })
        .collect();
    let target: Vec<f64> = rows.iter().map(|&k| e[k] / d_omega).collect();
    let nb = cand.len();
    let mut g = vec![0.0; nb * nb];
    let mut rhs = vec![0.0; nb];
    for i in 0..nb {
        rhs[i] = basis[i].iter().zip(&target).map(|(x, y)| x * y).sum();
        for j in 0..nb {
            g[i * nb + j] = basis[i].iter().zip(&basis[j]).map(|(x, y)| x * y).sum();
        }
    }
    // Start from the band variances, projected coordinate descent.
    let mut lam: Vec<f64> = cand.iter().map(|c| c.3).collect();
    for _ in 0..NNLS_SWEEPS {
        for i in 0..nb {
            let gi: f64 = (0..nb).map(|j| g[i * nb + j] * lam[j]).sum();
            let d = g[i * nb + i];
            if d > 0.0 {
                lam[i] = (lam[i] + (rhs[i] - gi) / d).max(0.0);
            }
        }
    }
    let mut out = Resonators {
        omega: vec![],
        zeta: vec![],
        gain: [vec![], vec![]],
        stages,
    };
    for ((wc, z, e, _), l) in cand.into_iter().zip(lam) {
        if l <= 0.0 {
            continue;
        }
        let s = l.sqrt();
        out.omega.push(wc);
        out.zeta.push(z);
        out.gain[0].push((e[0].0 * s, e[0].1 * s));
        out.gain[1].push((e[1].0 * s, e[1].1 * s));
    }
    (!out.omega.is_empty()).then_some(out)
}

/// Weight of the equal-energy band edges against equal-width ones.
const EDGE_MIX: f64 = 0.5;
/// Sweeps of the coordinate-descent NNLS.
const NNLS_SWEEPS: usize = 3000;

/// One-sided spectral density [1/(rad/s)] of a unit-variance resonator ω_j, ζ at ω:
/// (4ζω_j³/π) / ((ω_j² − ω²)² + 4ζ²ω_j²ω²).
pub fn resonator_density(omega_j: f64, zeta: f64, omega: f64) -> f64 {
    let d = (omega_j * omega_j - omega * omega).powi(2)
        + 4.0 * zeta * zeta * omega_j * omega_j * omega * omega;
    4.0 * zeta * omega_j.powi(3) / std::f64::consts::PI / d
}

/// One-sided density of a unit-variance band model with `stages` stages: ∝ 1/d(ω)^stages,
/// d = (ω_j² − ω²)² + 4ζ²ω_j²ω², normalised by `norm` = [`stage_norm`] (stages = 1 is
/// [`resonator_density`]).
pub fn stage_density(omega_j: f64, zeta: f64, stages: usize, norm: f64, omega: f64) -> f64 {
    if stages <= 1 {
        return resonator_density(omega_j, zeta, omega);
    }
    let d = (omega_j * omega_j - omega * omega).powi(2)
        + 4.0 * zeta * zeta * omega_j * omega_j * omega * omega;
    d.powi(-(stages as i32)) / norm
}

/// ∫₀^∞ d(ω)^−stages dω, numerically (midpoint rule, fine near ω_j, coarse elsewhere).
pub fn stage_norm(omega_j: f64, zeta: f64, stages: usize) -> f64 {
    let d = |w: f64| {
        (omega_j * omega_j - w * w).powi(2) + 4.0 * zeta * zeta * omega_j * omega_j * w * w
    };
    let half = zeta * omega_j; // half-power half-width of one stage
    let (near_lo, near_hi) = ((omega_j - 40.0 * half).max(0.0), omega_j + 40.0 * half);
    let mut sum = 0.0;
    let mut seg = |a: f64, b: f64, n: usize| {
        let h = (b - a) / n as f64;
        for i in 0..n {
            sum += d(a + (i as f64 + 0.5) * h).powi(-(stages as i32)) * h;
        }
    };
    seg(0.0, near_lo, 2000);
    seg(near_lo, near_hi, 4000);
    seg(near_hi, 10.0 * omega_j.max(near_hi), 4000);
    sum
}

/// e^{M} (nalgebra's Padé scaling and squaring).
fn expm(m: &DMatrix<f64>) -> DMatrix<f64> {
    m.clone().exp()
}

/// The discrete model with the chain: x_{k+1} = Φ x_k + w_k (Cov Q), u_k = H x_k + v_k (Cov R).
#[derive(Debug, Clone)]
pub struct Discrete {
    pub phi: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub h: DMatrix<f64>,
    pub r: DMatrix<f64>,
    /// Clean motion from the state: x = C s (zero on filter states).
    pub c: DMatrix<f64>,
    /// Continuous signal dynamics (resonator block only, padded to the full state).
    pub a_c: DMatrix<f64>,
    /// What is predicted, from the state at its own time: C (the motion), or with the
    /// filtered target the output rows of the noise-free filter copy.
    pub target: DMatrix<f64>,
    /// With the filtered target, the whole sample steps H of the horizon: the prediction is
    /// `target` Φ^H (the copy is driven by x(t_k + δ), δ = horizon − H·T, so its output
    /// H steps on is the filtered motion at t_k + horizon). `None`: C e^{A_c·horizon}.
    pub target_steps: Option<usize>,
}

/// Split `horizon_s` into whole sample periods and a remainder: (H, δ), 0 ≤ δ < `dt_s`
/// (a horizon within 1e-9 of a multiple of the period is that multiple, δ = 0).
pub fn horizon_steps(horizon_s: f64, dt_s: f64) -> (usize, f64) {
    let steps = horizon_s / dt_s;
    let near = steps.round();
    if (steps - near).abs() <= 1e-9 * near.max(1.0) {
        (near.max(0.0) as usize, 0.0)
    } else {
        let whole = steps.floor().max(0.0);
        (whole as usize, (horizon_s - whole * dt_s).max(0.0))
    }
}

/// Build the discrete model of `res` through `chain` at sample period `dt_s`, predicting
/// `horizon_s` ahead. With the filtered target (`chain.predicts_filtered()`) the state carries a
/// second, noise-free copy of the Eq. 21 filter states, driven by x(t_k + δ) (δ the part of
/// the horizon beyond whole sample periods, [`horizon_steps`]): y_{k+1} = Φ_f y_k +
/// Γ_f C e^{A_c δ} s_k, so that y_{k+H}\[0\] = Σ_j f_j x(t_k + horizon − jT), the filtered
/// motion at t_k + horizon in the sensor's timing (f the filter's taps, f_0 = 0).
pub fn discretise(res: &Resonators, chain: &InputChain, dt_s: f64, horizon_s: f64) -> Discrete {
    let m = res.omega.len();
    let bs = 2 * res.stages.clamp(1, 2);
    let ns = bs * m;
    let nz = if chain.eq21 { 4 } else { 0 };
    let ny = if chain.predicts_filtered() { 4 } else { 0 };
    let n = ns + nz + ny;
    let mut phi = DMatrix::zeros(n, n);
    let mut q = DMatrix::zeros(n, n);
    let mut a_c = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(2, n);
    for j in 0..m {
        let (w, z) = (res.omega[j], res.zeta[j]);
        // Block: [p, ṗ] (and [q, q̇] driving it: p̈ + 2ζωṗ + ω²p = q); noise on the last rate.
        let mut a = DMatrix::zeros(bs, bs);
        for st in 0..bs / 2 {
            let o = 2 * st;
            a[(o, o + 1)] = 1.0;
            a[(o + 1, o)] = -w * w;
            a[(o + 1, o + 1)] = -2.0 * z * w;
            if o + 2 < bs {
                a[(o + 1, o + 2)] = 1.0;
            }
        }
        // Van Loan: exp([[−A, G Gᵀ], [0, Aᵀ]] T) = [[·, F12], [0, F22]], Φ = F22ᵀ, Q = Φ F12.
        let mut vl = DMatrix::zeros(2 * bs, 2 * bs);
        for r in 0..bs {
            for s in 0..bs {
                vl[(r, s)] = -a[(r, s)] * dt_s;
                vl[(bs + r, bs + s)] = a[(s, r)] * dt_s;
            }
        }
        vl[(bs - 1, 2 * bs - 1)] = dt_s;
        let f = expm(&vl);
        let f22t = f.view((bs, bs), (bs, bs)).transpose();
        let f12 = f.view((0, bs), (bs, bs)).into_owned();
        let mut qd = &f22t * f12;
        qd = 0.5 * (&qd + qd.transpose());
        // Scale the driving noise to Var p = 1 (stationary covariance by doubling).
        let (mut pst, mut ak) = (qd.clone(), f22t.clone());
        for _ in 0..40 {
            pst = &pst + &ak * &pst * ak.transpose();
            ak = &ak * &ak;
        }
        let scale = if pst[(0, 0)] > 0.0 {
            1.0 / pst[(0, 0)]
        } else {
            1.0
        };
        for r in 0..bs {
            for s in 0..bs {
                phi[(bs * j + r, bs * j + s)] = f22t[(r, s)];
                q[(bs * j + r, bs * j + s)] = qd[(r, s)] * scale;
                a_c[(bs * j + r, bs * j + s)] = a[(r, s)];
            }
        }
        for ch in 0..2 {
            let g = res.gain[ch][j];
            c[(ch, bs * j)] = g.0;
            c[(ch, bs * j + 1)] = -g.1 / w;
        }
    }
    let var = [0, 1].map(|ch| {
        (0..m)
            .map(|j| {
                let g = res.gain[ch][j];
                g.0 * g.0 + g.1 * g.1
            })
            .sum::<f64>()
    });
    let floor = [0, 1].map(|ch| (R_FLOOR * var[ch].sqrt()).powi(2));
    let mut h = DMatrix::zeros(2, n);
    let mut r = DMatrix::zeros(2, 2);
    if chain.eq21 {
        let (pf, gf) = sensor_filter::lowpass::transition(chain.omega_n, dt_s);
        for ch in 0..2 {
            let o = ns + 2 * ch;
            for a in 0..2 {
                for b in 0..2 {
                    phi[(o + a, o + b)] = pf[a][b];
                }
                // z_{k+1} += Γ_f x_k = Γ_f C s_k
                for s in 0..ns {
                    phi[(o + a, s)] = gf[a] * c[(ch, s)];
                }
                for b in 0..2 {
                    q[(o + a, o + b)] = gf[a] * gf[b] * chain.noise_std[ch].powi(2);
                }
            }
            h[(ch, o)] = 1.0;
            r[(ch, ch)] = floor[ch];
        }
    } else {
        for ch in 0..2 {
            for s in 0..ns {
                h[(ch, s)] = c[(ch, s)];
            }
            r[(ch, ch)] = chain.noise_std[ch].powi(2).max(floor[ch]);
        }
    }
    let mut target = c.clone();
    let mut target_steps = None;
    if ny > 0 {
        let (steps, delta) = horizon_steps(horizon_s, dt_s);
        // C e^{A_c δ} on the resonator states (C itself when the horizon is whole samples).
        let c_delta = if delta > 0.0 {
            let e = expm(&(a_c.view((0, 0), (ns, ns)) * delta));
            c.view((0, 0), (2, ns)) * e
        } else {
            c.view((0, 0), (2, ns)).into_owned()
        };
        let (pf, gf) = sensor_filter::lowpass::transition(chain.omega_n, dt_s);
        target = DMatrix::zeros(2, n);
        for ch in 0..2 {
            let o = ns + nz + 2 * ch;
            for a in 0..2 {
                for b in 0..2 {
                    phi[(o + a, o + b)] = pf[a][b];
                }
                for s in 0..ns {
                    phi[(o + a, s)] = gf[a] * c_delta[(ch, s)];
                }
            }
            target[(ch, o)] = 1.0;
        }
        target_steps = Some(steps);
    }
    Discrete {
        phi,
        q,
        h,
        r,
        c,
        a_c,
        target,
        target_steps,
    }
}

/// Prior covariance of the steady-state filter, by the structured doubling algorithm on the
/// filtering Riccati equation P = Φ P Φᵀ − Φ P Hᵀ (H P Hᵀ + R)⁻¹ H P Φᵀ + Q (A = Φᵀ,
/// G = Hᵀ R⁻¹ H, H₀ = Q; H_k → P quadratically). `None` if it does not converge.
fn riccati_doubling(d: &Discrete) -> Option<DMatrix<f64>> {
    let n = d.phi.nrows();
    let r_inv = d.r.clone().try_inverse()?;
    let mut a = d.phi.transpose();
    let mut g = d.h.transpose() * r_inv * &d.h;
    let mut hk = d.q.clone();
    let id = DMatrix::<f64>::identity(n, n);
    for _ in 0..SDA_MAX_ITER {
        let w = (&id + &g * &hk).try_inverse()?;
        let wa = &w * &a;
        let a_next = &a * &wa;
        let g_next = &g + &a * &w * &g * a.transpose();
        let h_next = &hk + a.transpose() * &hk * &wa;
        let diff = (&h_next - &hk).abs().max();
        let scale = h_next.abs().max().max(1e-300);
        a = a_next;
        g = 0.5 * (&g_next + g_next.transpose());
        hk = 0.5 * (&h_next + h_next.transpose());
        if !scale.is_finite() {
            return None;
        }
        if diff <= RICCATI_TOL * scale {
            return Some(hk);
        }
    }
    None
}

/// One step of the Riccati recursion on the prior covariance.
fn riccati_step(d: &Discrete, p: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = d.phi.nrows();
    let ht = d.h.transpose();
    let s = &d.h * p * &ht + &d.r;
    let k = p * &ht * s.try_inverse()?;
    let post = (DMatrix::<f64>::identity(n, n) - &k * &d.h) * p;
    let next = &d.phi * &post * d.phi.transpose() + &d.q;
    Some(0.5 * (&next + next.transpose()))
}

/// Steady-state Kalman gain K (on the prior) and the prior covariance: the doubling
/// algorithm, polished by a few Riccati steps; plain iteration if doubling fails.
pub fn steady_gain(d: &Discrete) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let mut p = match riccati_doubling(d) {
        Some(p) => p,
        None => {
            let mut p = d.q.clone();
            for _ in 0..RICCATI_MAX_ITER {
                let next = riccati_step(d, &p)?;
                let diff = (&next - &p).abs().max();
                let scale = next.abs().max().max(1e-300);
                p = next;
                if diff <= RICCATI_TOL * scale {
                    break;
                }
            }
            p
        }
    };
    for _ in 0..3 {
        p = riccati_step(d, &p)?;
    }
    let ht = d.h.transpose();
    let s = &d.h * &p * &ht + &d.r;
    let k = &p * &ht * s.try_inverse()?;
    (k.iter().all(|v| v.is_finite())).then_some((k, p))
}

/// Everything one sample needs, as flat row-major arrays (no allocation on the step path).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Filter {
    /// State dimension.
    pub n: usize,
    /// Φ (n × n) in compressed rows: values, their columns, and each row's start.
    pub phi_val: Vec<f64>,
    pub phi_col: Vec<usize>,
    pub phi_row: Vec<usize>,
    /// K (n × 2), the gain on the prior.
    pub k: Vec<f64>,
    /// H (2 × n).
    pub h: Vec<f64>,
    /// C e^{A_c horizon} (2 × n): the clean motion `horizon` after the sample (with the
    /// filtered target, the noise-free filter copy's output rows × Φ^H).
    pub pred: Vec<f64>,
    /// Prior state x_{k|k−1}.
    pub x: Vec<f64>,
    /// Scratch for the posterior.
    post: Vec<f64>,
    /// Steady-state prediction error std of each output from the model [m], [rad].
    pub model_error_std: [f64; 2],
}

impl Filter {
    /// Build from the discrete model for `horizon_s`.
    pub fn new(d: &Discrete, horizon_s: f64) -> Option<Self> {
        let (k, p_prior) = steady_gain(d)?;
        let n = d.phi.nrows();
        let pred = match d.target_steps {
            None => &d.c * expm(&(&d.a_c * horizon_s)),
            Some(steps) => {
                let mut p = d.target.clone();
                for _ in 0..steps {
                    p = &p * &d.phi;
                }
                p
            }
        };
        // Posterior covariance and the model's own error of the prediction.
        let post_cov = (DMatrix::<f64>::identity(n, n) - &k * &d.h) * &p_prior;
        let pe = &pred * &post_cov * pred.transpose();
        let st = stationary(d);
        let sig = &d.target * &st * d.target.transpose();
        let cp = &pred * &st * pred.transpose();
        // Var(x(t+h) − C e^{Ah} ŝ) = Var(x) − C e Σ eᵀ Cᵀ + C e P eᵀ Cᵀ  (unbiased model).
        let model_error_std =
            [0, 1].map(|a| (sig[(a, a)] - cp[(a, a)] + pe[(a, a)]).max(0.0).sqrt());
        let flat = |m: &DMatrix<f64>| -> Vec<f64> {
            let mut v = Vec::with_capacity(m.len());
            for r in 0..m.nrows() {
                for c in 0..m.ncols() {
                    v.push(m[(r, c)]);
                }
            }
            v
        };
        let (mut phi_val, mut phi_col, mut phi_row) = (vec![], vec![], vec![0]);
        for r in 0..n {
            for c in 0..n {
                if d.phi[(r, c)] != 0.0 {
                    phi_val.push(d.phi[(r, c)]);
                    phi_col.push(c);
                }
            }
            phi_row.push(phi_val.len());
        }
        Some(Filter {
            n,
            phi_val,
            phi_col,
            phi_row,
            k: flat(&k),
            h: flat(&d.h),
            pred: flat(&pred),
            x: vec![0.0; n],
            post: vec![0.0; n],
            model_error_std,
        })
    }

    /// One Kalman update with the sample `u`, then the time update; returns the prediction
    /// from the posterior.
    pub fn update(&mut self, u: [f64; 2]) -> [f64; 2] {
        let n = self.n;
        let mut innov = [0.0; 2];
        for (a, iv) in innov.iter_mut().enumerate() {
            let row = &self.h[a * n..(a + 1) * n];
            *iv = u[a] - row.iter().zip(&self.x).map(|(h, x)| h * x).sum::<f64>();
        }
        for i in 0..n {
            self.post[i] = self.x[i] + self.k[2 * i] * innov[0] + self.k[2 * i + 1] * innov[1];
        }
        let mut out = [0.0; 2];
        for (a, o) in out.iter_mut().enumerate() {
            let row = &self.pred[a * n..(a + 1) * n];
            *o = row.iter().zip(&self.post).map(|(p, x)| p * x).sum();
        }
        for i in 0..n {
            let (a, b) = (self.phi_row[i], self.phi_row[i + 1]);
            self.x[i] = self.phi_val[a..b]
                .iter()
                .zip(&self.phi_col[a..b])
                .map(|(p, c)| p * self.post[*c])
                .sum();
        }
        out
    }
}

/// Stationary state covariance of the resonators (Var p = 1, Var ṗ = ω²), padded.
fn stationary(d: &Discrete) -> DMatrix<f64> {
    let mut p = d.q.clone();
    // Doubling of the Lyapunov sum Σ Φ^k Q Φ^kᵀ (the resonator block for C, with the
    // noise-free filter copy for the filtered target).
    let mut a = d.phi.clone();
    for _ in 0..30 {
        p = &p + &a * &p * a.transpose();
        a = &a * &a;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use seakeeping::rao::RaoTable;
    use seakeeping::sea::SeaState;

    #[test]
    fn horizon_steps_splits_whole_periods_and_the_rest() {
        assert_eq!(horizon_steps(3.0, 0.1), (30, 0.0));
        assert_eq!(horizon_steps(0.0, 0.1), (0, 0.0));
        let (h, d) = horizon_steps(0.55, 0.1);
        assert_eq!(h, 5);
        assert!((d - 0.05).abs() < 1e-12, "{d}");
    }

    /// The filtered-target prediction between samples joins the whole-sample ones at both ends
    /// (the copy driven by x(t_k + δ) is the copy driven by x(t_k) at δ = 0, and one step on
    /// at δ = T): on a record, the predictions just past 2.9 s and just short of 3 s are those
    /// at 2.9 s and 3 s, and 2.95 s lies between.
    #[test]
    fn filtered_target_prediction_is_continuous_across_sample_periods() {
        let sea = SeaState {
            hs_m: 3.0,
            tp_s: 12.0,
            gamma: 3.3,
        };
        let rao = RaoTable::embedded_default();
        let rs = ResponseSpectrum::new(&sea, &rao);
        let res = fit_resonators(&rs, 16, 1.2, 2).unwrap();
        let chain = InputChain {
            noise_std: [0.063, 0.00239],
            eq21: true,
            omega_n: 0.8,
            target_filtered: true,
        };
        let s = seakeeping::synth::generate(&sea, &rao, 9006, 300.0, 0.1);
        let inputs = predictor_wiener::chain::apply_chain(&s.heave_m, &s.pitch_rad, &chain, 0.1, 3);
        let run = |h: f64| -> Vec<[f64; 2]> {
            let mut f = Filter::new(&discretise(&res, &chain, 0.1, h), h).unwrap();
            inputs.iter().map(|u| f.update(*u)).skip(600).collect()
        };
        // RMS difference, relative to the RMS of `b`, heave and pitch.
        let dist = |a: &[[f64; 2]], b: &[[f64; 2]]| {
            [0, 1].map(|c| {
                let d: f64 = a.iter().zip(b).map(|(x, y)| (x[c] - y[c]).powi(2)).sum();
                let n: f64 = b.iter().map(|y| y[c] * y[c]).sum();
                (d / n).sqrt()
            })
        };
        let (whole, next, mid) = (run(2.9), run(3.0), run(2.95));
        let (after, before) = (run(2.9 + 1e-6), run(3.0 - 1e-6));
        for c in 0..2 {
            assert!(dist(&after, &whole)[c] < 1e-4, "{:?}", dist(&after, &whole));
            assert!(dist(&before, &next)[c] < 1e-4, "{:?}", dist(&before, &next));
            let gap = dist(&whole, &next)[c];
            assert!(
                dist(&mid, &whole)[c] < 0.75 * gap && dist(&mid, &next)[c] < 0.75 * gap,
                "2.95 s: {:?} from 2.9 s, {:?} from 3 s",
                dist(&mid, &whole),
                dist(&mid, &next)
            );
        }
    }
}
