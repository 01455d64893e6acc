//! Algorithm options: Jacobi or Gauss–Seidel, and the strong-coupling settings (tolerances,
//! iterations, relaxation, hold rule) with their defaults.

use serde::{Deserialize, Serialize};

/// Jacobi or Gauss–Seidel (see the module documentation for the exact convention).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AlgorithmKind {
    Jacobi,
    GaussSeidel,
}

impl std::str::FromStr for AlgorithmKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().replace('_', "-").as_str() {
            "jacobi" => Ok(AlgorithmKind::Jacobi),
            "gauss-seidel" | "gaussseidel" | "gs" | "sequential" => Ok(AlgorithmKind::GaussSeidel),
            other => Err(format!(
                "unknown algorithm {other:?}: expected jacobi or gauss-seidel"
            )),
        }
    }
}

/// Strong-coupling options.
#[derive(Debug, Clone, PartialEq)]
pub struct StrongCoupling {
    /// Iterate coupled groups to convergence (off: plain Jacobi/Gauss–Seidel lag).
    pub enabled: bool,
    /// Restrict to groups containing one of these instances (empty = every coupled group).
    pub instances: Vec<String>,
    /// Absolute tolerance on each exchanged value (unit of the value). Default 1e-9.
    pub abs_tol: f64,
    /// Relative tolerance on each exchanged value. Default 1e-9.
    pub rel_tol: f64,
    /// Most repetitions of one step. Default 20.
    pub max_iterations: u32,
    /// Under-relaxation ω of the coupling values on repeats (1 = plain fixed point). Default 1.
    pub relaxation: f64,
    /// What value a coupled input holds over the step once converged. Default `Midpoint`.
    pub hold: CouplingHold,
}

/// The value a strongly coupled input holds over a step `t_n → t_{n+1}` (FMI 2.0 inputs are
/// piecewise constant unless the FMU can interpolate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CouplingHold {
    /// `u = (y(t_n) + y(t_{n+1}))/2`: the step average of a linearly varying coupling value;
    /// second order, adds no artificial damping to first order. For stiff dynamic loops
    /// (SAHC–sling–wreck). Algebraic loops settle to the consistent value over a few steps.
    Midpoint,
    /// `u = y(t_{n+1})`: consistent at every communication point (algebraic loops), but the
    /// step-ahead hold injects energy into stiff oscillating loops (negative damping ≈ k·h/2),
    /// like the one-step lag of plain Jacobi/Gauss–Seidel does.
    End,
}

impl Default for StrongCoupling {
    fn default() -> Self {
        StrongCoupling {
            enabled: false,
            instances: Vec::new(),
            abs_tol: 1e-9,
            rel_tol: 1e-9,
            max_iterations: 20,
            relaxation: 1.0,
            hold: CouplingHold::Midpoint,
        }
    }
}

/// Algorithm options.
#[derive(Debug, Clone, PartialEq)]
pub struct AlgorithmConfig {
    pub kind: AlgorithmKind,
    pub strong_coupling: StrongCoupling,
}

impl Default for AlgorithmConfig {
    fn default() -> Self {
        AlgorithmConfig {
            kind: AlgorithmKind::GaussSeidel,
            strong_coupling: StrongCoupling::default(),
        }
    }
}
