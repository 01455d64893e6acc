//! Discrete PID position loop of one SAHC (paper Sect. 4: "traditional PID controllers for
//! position closed-loop control"; gains not given: tuned for the paper's 0.6 s lag, see the crate README).
//!
//! Sampled every `period_s` (default 10 ms, held in between — zero-order hold on the valve):
//!
//! ```text
//! e_k   = x_ref,k − x_c,k                       [m]
//! I_k   = I_{k−1} + e_k·T     (only while the output is not saturated in the same direction)
//! D_k   = (e_k − e_{k−1}) / T (0 on the first sample)
//! x_v,k = clamp(Kp·e_k + Ki·I_k + Kd·D_k, ±valve_limit)   [m]
//! ```
//!
//! Anti-windup by conditional integration. Gains in m of spool per m of error (Kp), per m·s (Ki),
//! m·s/m (Kd).

use serde::{Deserialize, Serialize};

/// PID gains and timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PidParams {
    /// Kp [m/m] (default 0.14, tuned for ≈ 0.6 s closed-loop lag, see README).
    pub kp: f64,
    /// Ki [m/(m·s)] (default 0.02).
    pub ki: f64,
    /// Kd [m·s/m] (default 0).
    pub kd: f64,
    /// Sample period T [s] (default 0.01).
    pub period_s: f64,
    /// Output clamp |x_v| ≤ limit [m] (the valve limit).
    pub limit_m: f64,
}

impl Default for PidParams {
    fn default() -> Self {
        PidParams {
            kp: 0.14,
            ki: 0.02,
            kd: 0.0,
            period_s: 0.01,
            limit_m: 0.10,
        }
    }
}

/// Controller memory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PidState {
    /// ∫e dt [m·s].
    pub integral_m_s: f64,
    /// Error of the previous sample [m]; `None` before the first sample.
    pub prev_error_m: Option<f64>,
    /// Held output x_v [m] (after the clamp).
    pub x_v_m: f64,
    /// Whether the last unclamped output exceeded the limit.
    pub saturated: bool,
}

/// One controller sample: updates `st` and returns the new valve opening x_v [m].
pub fn pid_sample(c: &PidParams, st: &mut PidState, reference_m: f64, measured_m: f64) -> f64 {
    let e = reference_m - measured_m;
    let d = match st.prev_error_m {
        Some(e0) => (e - e0) / c.period_s,
        None => 0.0,
    };
    let trial_integral = st.integral_m_s + e * c.period_s;
    let u_trial = c.kp * e + c.ki * trial_integral + c.kd * d;
    // Conditional integration: keep the new integral unless it drives further into saturation.
    let winds_up = (u_trial > c.limit_m && e > 0.0) || (u_trial < -c.limit_m && e < 0.0);
    if !winds_up {
        st.integral_m_s = trial_integral;
    }
    let u = c.kp * e + c.ki * st.integral_m_s + c.kd * d;
    st.saturated = winds_up || u.abs() > c.limit_m;
    st.x_v_m = u.clamp(-c.limit_m, c.limit_m);
    st.prev_error_m = Some(e);
    st.x_v_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_and_integral_parts() {
        let c = PidParams {
            kp: 0.2,
            ki: 0.1,
            kd: 0.0,
            period_s: 0.01,
            limit_m: 1.0,
        };
        let mut st = PidState::default();
        let u = pid_sample(&c, &mut st, 1.0, 0.5);
        assert!((u - (0.2 * 0.5 + 0.1 * 0.5 * 0.01)).abs() < 1e-15);
        let u = pid_sample(&c, &mut st, 1.0, 0.5);
        assert!((u - (0.1 + 0.1 * 0.01)).abs() < 1e-15);
    }

    #[test]
    fn clamps_and_does_not_wind_up() {
        let c = PidParams {
            kp: 1.0,
            ki: 1.0,
            kd: 0.0,
            period_s: 0.01,
            limit_m: 0.1,
        };
        let mut st = PidState::default();
        for _ in 0..1000 {
            pid_sample(&c, &mut st, 1.0, 0.0);
        }
        assert_eq!(st.x_v_m, 0.1);
        assert!(st.saturated);
        assert!(
            st.integral_m_s < 1e-9,
            "integral wound up: {}",
            st.integral_m_s
        );
    }
}
