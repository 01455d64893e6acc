//! In-process FMI 2.0 conformance and misuse tests for models exported with `fmi2_export`,
//! generic over a [`Model`]; generated into a model crate's tests by [`conformance_tests!`]
//! (a dev-dependency). Each case drives the very `fmi2_export::abi` functions the exported
//! symbols call, as an importer would, with a recording logger, and asserts for every case
//! the returned status AND (for every failing case) that a message naming the problem was
//! logged with the message passed as data (`"%s"` format). Nothing is printed. Only what the
//! FMI API cannot show or reach (the state-machine state, states no call sequence enters, the
//! resource directory given to the model) is read or set directly, in [`inspect`].
//!
//! Every checked case increments a per-thread counter ([`cases_on_this_thread`]);
//! fmi2_export's README.md documents the count for its test model.
//!
//! Layout: [`ctx`] (what the tests know about the model crate, the case counter),
//! [`recorder`] (the recording logger), [`harness`] (the [`Harness`] and its checks),
//! [`drive`], [`call`] and [`values`] (driving instances), [`inspect`], [`cases`] (the cases).
//!
//! This is test code: it asserts (panics) on failure, which is its job.
// The harness takes `fmi2Component`s as plain pointers: it is test support, and every
// component it is handed is one it created itself.
// No unwrap, expect or unchecked indexing: a failed check is an assert with a message.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]
#![allow(clippy::missing_safety_doc, clippy::not_unsafe_ptr_arg_deref)]

pub mod call;
pub mod cases;
pub mod ctx;
pub mod drive;
pub mod harness;
pub mod inspect;
pub mod recorder;
pub mod values;

pub use cases::*;
pub use ctx::{cases_on_this_thread, Ctx};
pub use fmi2_export::Model;
pub use harness::Harness;
pub use inspect::{force_state, resource_dir_of, state_of};
pub use recorder::Logged;

/// Generate the in-process FMI conformance and misuse tests for a model type.
///
/// ```ignore
/// #[cfg(test)]
/// fmi2_conformance::conformance_tests!(MyModel);
/// // or, with resources somewhere other than `<crate>/resources`:
/// #[cfg(test)]
/// fmi2_conformance::conformance_tests!(MyModel, resources = concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
/// ```
///
/// Expands to a module `fmi2_conformance_cases` of `#[test]` functions, each calling the case of the
/// same name in this crate, which drives the `fmi2_export::abi` functions (those the exported
/// symbols call) with a recording logger and asserts the
/// returned status and the logged message of every misuse case (see README.md for the list).
/// The model must instantiate and initialise with its declared start values and the given
/// resource directory (`<crate>/resources` by default, passed only if it exists).
#[macro_export]
macro_rules! conformance_tests {
    ($model:ty) => {
        $crate::conformance_tests!(
            $model,
            resources = concat!(env!("CARGO_MANIFEST_DIR"), "/resources")
        );
    };
    ($model:ty, resources = $res:expr) => {
        #[cfg(test)]
        #[allow(non_snake_case)]
        mod fmi2_conformance_cases {
            #[allow(unused_imports)]
            use super::*;
            type M = $model;
            fn ctx() -> $crate::Ctx {
                $crate::Ctx::new($res)
            }
            $crate::__conformance_cases!(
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
                fmu_state_flipped_bytes,
                deserialize_ignores_stale_pointer,
                start_values,
                value_references_unique,
                outputs_depend_on_inputs_only,
                full_sequence_and_reset
            );
        }
    };
}

/// Helper of [`conformance_tests!`]: one `#[test]` per conformance function.
#[doc(hidden)]
#[macro_export]
macro_rules! __conformance_cases {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                $crate::$name::<M>(&ctx());
            }
        )*
    };
}
