//! The variables of a predictor FMU, each declared once: the contract's table (the same in
//! every predictor, one `fmi2_export::variables!` block), then the predictor's own Real
//! parameters ([`Predictor::extra_parameters`], the same [`Var`] type, value references from
//! [`vr::FIRST_EXTRA`]). The value references, the model description ([`describe`]) and the
//! reading of the parameters into [`Config`] with their range checks ([`read_config`]) all
//! come from these declarations.

use crate::contract::{
    Config, InputChain, Predictor, DEFAULT_HORIZON_S, DEFAULT_OMEGA_N, DEFAULT_SAMPLE_PERIOD_S,
    MAX_HORIZON_S,
};
use fmi2_export::table::{self, Var};
use fmi2_export::{ModelError, Values};
use modeldesc::{Builder, ModelDescription, VarType};

/// The contract's parameter values, as the table reads them.
#[derive(Debug, Default)]
struct Settings {
    horizon_s: f64,
    sample_period_s: f64,
    noise_heave_m: f64,
    noise_pitch_rad: f64,
    omega_n: f64,
    input_filter: i32,
    target: i32,
}

/// The contract's table, in a module of its own: `variables!` generates a `vr` module there,
/// which [`vr`] extends with `FIRST_EXTRA`.
mod declared {
    use super::*;

    fmi2_export::variables! {
        pub(super) fn contract() -> [Settings];
        /// Input: barge heave [m].
        Real HEAVE: Input Continuous "heave" .unit("m").start(0.0)
            .describe("Barge heave, sampled at t0 + n*sample_period");
        /// Input: barge pitch [rad].
        Real PITCH: Input Continuous "pitch" .unit("rad").display_unit("deg").start(0.0)
            .describe("Barge pitch, sampled at t0 + n*sample_period");
        /// Parameter: prediction horizon [s].
        Real HORIZON: Parameter Fixed "horizon" .unit("s").start(DEFAULT_HORIZON_S)
            .range(0.0, MAX_HORIZON_S).bind_f64(|s| &mut s.horizon_s)
            .describe("Prediction horizon: outputs are the motion predicted for t_s + horizon");
        /// Parameter: sampling period of the inputs [s].
        Real SAMPLE_PERIOD: Parameter Fixed "sample_period" .unit("s")
            .start(DEFAULT_SAMPLE_PERIOD_S).min(1e-3).bind_f64(|s| &mut s.sample_period_s)
            .describe("Sampling period of the inputs, independent of the communication step");
        /// Output: predicted heave [m].
        Real HEAVE_PRED: Output Discrete "heave_pred" .unit("m").start(0.0).depends_on(&[])
            .describe("Predicted heave at t_s + horizon (last sample while ready is false)");
        /// Output: predicted pitch [rad].
        Real PITCH_PRED: Output Discrete "pitch_pred" .unit("rad").display_unit("deg")
            .start(0.0).depends_on(&[])
            .describe("Predicted pitch at t_s + horizon (last sample while ready is false)");
        /// Parameter: std of the white measurement noise on `heave`, per sample [m].
        Real NOISE_HEAVE: Parameter Fixed "noise_heave" .unit("m").start(0.0).range(0.0, 100.0)
            .bind_f64(|s| &mut s.noise_heave_m)
            .describe("Std of the white measurement noise on the heave samples (0 = clean); bind the sensor's value");
        /// Parameter: std of the white measurement noise on `pitch`, per sample [rad].
        Real NOISE_PITCH: Parameter Fixed "noise_pitch" .unit("rad").display_unit("deg")
            .start(0.0).range(0.0, 1.0).bind_f64(|s| &mut s.noise_pitch_rad)
            .describe("Std of the white measurement noise on the pitch samples (0 = clean); bind the sensor's value");
        /// Parameter: natural frequency of the Eq. 21 low-pass [rad/s].
        Real OMEGA_N: Parameter Fixed "omega_n" .unit("rad/s").start(DEFAULT_OMEGA_N)
            .range(1e-3, 1e3).bind_f64(|s| &mut s.omega_n)
            .describe("Natural frequency of the Eq. 21 low-pass the inputs passed (used when input_filter = 1)");
        /// Integer parameter: 0 = the inputs are the measurement samples, 1 = they passed Eq. 21.
        Integer INPUT_FILTER: Parameter Fixed "input_filter" .start(0).range(0.0, 1.0)
            .bind_i32(|s| &mut s.input_filter)
            .describe("0: the inputs are the (noisy) measurement samples; 1: they passed the Eq. 21 low-pass");
        /// Integer parameter: 0 = predict the true motion, 1 = the filtered motion.
        Integer TARGET: Parameter Fixed "target" .start(0).range(0.0, 1.0)
            .bind_i32(|s| &mut s.target)
            .describe("0: predict the true motion; 1: predict the motion through the Eq. 21 low-pass without the noise (the paper's network target; with input_filter = 0 the same as 0)");
        // The predictor's own parameters are described here, before `ready`.
        /// Boolean output: enough history held.
        Boolean READY: Output Discrete "ready" .start(false).depends_on(&[])
            .describe("True once enough history is held; before that the outputs pass the last sample through");
    }
}

/// Value references of the contract (identical in every predictor FMU): Real `HEAVE` ..
/// `OMEGA_N` then the predictor's own parameters from `FIRST_EXTRA`, Integer `INPUT_FILTER` and
/// `TARGET`, Boolean `READY`.
pub mod vr {
    pub use super::declared::vr::*;
    /// First value reference of the predictor-specific Real parameters (after the contract's
    /// last Real).
    pub const FIRST_EXTRA: u32 = OMEGA_N + 1;
}

/// The contract's entries described before the predictor's own parameters, and after them
/// (`ready`, the table's last entry).
fn contract_parts() -> (&'static [Var<Settings>], &'static [Var<Settings>]) {
    let t = declared::contract();
    t.split_at(t.len().saturating_sub(1))
}

/// The model description of predictor `P`: the contract's variables with `P`'s own parameters
/// before `ready`.
pub fn describe<P: Predictor>() -> ModelDescription {
    let mut b = Builder::new(P::MODEL_IDENTIFIER, P::DESCRIPTION);
    b.default_experiment(0.0, 100.0, 0.005);
    let (head, tail) = contract_parts();
    table::describe(&mut b, head);
    table::describe(&mut b, &P::extra_parameters());
    table::describe(&mut b, tail);
    b.finish()
}

/// The parameter values seen at `exit_initialization`, each checked against its declared
/// range (the contract's and `P`'s own).
pub fn read_config<P: Predictor>(values: &Values) -> Result<Config<P::Extra>, ModelError> {
    let mut s = Settings::default();
    table::read(declared::contract(), values, &mut s)?;
    let mut extra = P::Extra::default();
    table::read(&P::extra_parameters(), values, &mut extra)?;
    Ok(Config {
        horizon_s: s.horizon_s,
        sample_period_s: s.sample_period_s,
        chain: InputChain {
            noise_std: [s.noise_heave_m, s.noise_pitch_rad],
            eq21: s.input_filter == 1,
            omega_n: s.omega_n,
            target_filtered: s.input_filter == 1 && s.target == 1,
        },
        extra,
    })
}

/// `x` if it lies within the declared range of the contract's Real `vr`, else the table's
/// error naming the variable, its range and `x` (for values that come from elsewhere than the
/// parameters, e.g. a restored FMU state).
pub fn check_contract_real(vr: u32, x: f64) -> Result<f64, ModelError> {
    match declared::contract()
        .iter()
        .find(|v| v.ty == VarType::Real && v.vr == vr)
    {
        Some(v) => table::checked(v, 0, x),
        None => Ok(x),
    }
}

/// A Real parameter of a predictor, fixed: chain its unit, start, range, description and
/// binding, and list it in [`Predictor::extra_parameters`] through [`numbered`].
pub fn parameter<S>(name: &'static str) -> Var<S> {
    use modeldesc::{Causality, Variability};
    Var::new(
        VarType::Real,
        1,
        vr::FIRST_EXTRA,
        name,
        Causality::Parameter,
        Variability::Fixed,
    )
}

/// `vars` at value references `vr::FIRST_EXTRA`, `FIRST_EXTRA + 1`, ... in the order given.
pub fn numbered<S>(vars: impl IntoIterator<Item = Var<S>>) -> Vec<Var<S>> {
    vars.into_iter()
        .zip(vr::FIRST_EXTRA..)
        .map(|(mut v, r)| {
            v.vr = r;
            v
        })
        .collect()
}

/// The assumed JONSWAP sea of the predictors that model the motion spectrum (`hs`, `tp`,
/// `gamma`; used when their `spectrum` parameter is 0), in this order, read into the fields
/// `hs`, `tp` and `gamma` point at.
pub fn assumed_sea_parameters<S>(
    hs: fn(&mut S) -> &mut f64,
    tp: fn(&mut S) -> &mut f64,
    gamma: fn(&mut S) -> &mut f64,
) -> [Var<S>; 3] {
    [
        parameter("hs")
            .unit("m")
            .start(3.0)
            .range(0.01, 20.0)
            .bind_f64(hs)
            .describe("Significant wave height of the assumed JONSWAP sea (spectrum = 0)"),
        parameter("tp")
            .unit("s")
            .start(12.0)
            .range(3.0, 30.0)
            .bind_f64(tp)
            .describe("Peak period of the assumed JONSWAP sea (spectrum = 0)"),
        parameter("gamma")
            .start(3.3)
            .range(1.0, 10.0)
            .bind_f64(gamma)
            .describe("Peak enhancement factor of the assumed JONSWAP sea (spectrum = 0)"),
    ]
}

/// What is wrong with the variable table of predictor `P` (see [`table::problems`]): the
/// contract's and `P`'s declarations together, and `P`'s parameters numbered other than from
/// [`vr::FIRST_EXTRA`] in order. Empty for a consistent table.
pub fn problems<P: Predictor>() -> Vec<String> {
    let extra = P::extra_parameters();
    let mut out = table::problems(&extra);
    let contract_names: Vec<String> = declared::contract()
        .iter()
        .flat_map(|v| (0..v.len).map(|i| v.element_name(i)))
        .collect();
    for (v, r) in extra.iter().zip(vr::FIRST_EXTRA..) {
        if v.ty != VarType::Real || v.vr != r || v.len != 1 {
            out.push(format!(
                "{}: expected a scalar Real at value reference {r}, found {:?} at {}",
                v.name, v.ty, v.vr
            ));
        }
        if contract_names.iter().any(|n| n == v.name) {
            out.push(format!("{}: declared by the contract too", v.name));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn predictor_parameters_follow_the_contract_reals() {
        for v in declared::contract() {
            if v.ty == VarType::Real {
                assert!(v.vr + v.len <= vr::FIRST_EXTRA, "{}", v.name);
            }
        }
    }

    #[test]
    fn ready_closes_the_contract_table() {
        let (head, tail) = contract_parts();
        assert_eq!(tail.len(), 1);
        assert_eq!(tail.first().map(|v| v.name), Some("ready"));
        assert!(head.iter().all(|v| v.name != "ready"));
    }
}
