//! In-process conformance tests (work in progress).
use crate::model::Model;
/// Test context.
pub struct Ctx {
    pub resources: Option<std::path::PathBuf>,
}
impl Ctx {
    pub fn new(p: &str) -> Ctx {
        let p = std::path::PathBuf::from(p);
        Ctx {
            resources: p.is_dir().then_some(p),
        }
    }
}
macro_rules! stub { ($($n:ident),*) => { $( pub fn $n<M: Model>(_c: &Ctx) {} )* } }
stub!(
    null_instance_every_function,
    null_arrays_with_nvr,
    nvr_zero_with_null_arrays_is_ok,
    unknown_value_references,
    state_table,
    instantiate_misuse,
    non_finite_real_inputs,
    setting_what_cannot_be_set,
    do_step_arguments,
    calls_after_terminate,
    calls_after_error,
    fatal_instance_accepts_only_free,
    refused_capabilities,
    status_functions,
    debug_logging,
    fmu_state_round_trip,
    fmu_state_misuse,
    start_values,
    value_references_unique,
    outputs_depend_on_inputs_only,
    full_sequence_and_reset
);
