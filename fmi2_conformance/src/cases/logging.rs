//! `fmi2SetDebugLogging`: categories, and what arrives with logging off and on.

use crate::ctx::{count, Ctx};
use crate::harness::Harness;
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Model, State};
use std::ffi::CString;
use std::ptr::null;

/// `fmi2SetDebugLogging`: unknown category refused; every declared category accepted; with
/// logging off no OK-level message arrives but errors still do.
pub fn debug_logging<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    unsafe {
        let c = h.in_state(State::Instantiated);
        let bogus = [c"noSuchCategory%s".as_ptr()];
        h.check(
            "unknown category",
            abi::set_debug_logging::<M>(c, fmi2True, 1, bogus.as_ptr()),
            fmi2Error,
            &["unknown log category", "noSuchCategory%s"],
        );
        h.free(c);
        let c = h.in_state(State::Instantiated);
        let cats: Vec<CString> = h
            .desc
            .md
            .log_categories
            .iter()
            .map(|k| CString::new(k.name.clone()).unwrap_or_default())
            .collect();
        for k in &cats {
            let p = [k.as_ptr()];
            h.check_ok(
                &format!("category {k:?}"),
                abi::set_debug_logging::<M>(c, fmi2True, 1, p.as_ptr()),
                false,
            );
        }
        let null_entry = [null()];
        h.check(
            "null category entry",
            abi::set_debug_logging::<M>(c, fmi2True, 1, null_entry.as_ptr()),
            fmi2Error,
            &["categories[0]", "null"],
        );
        h.free(c);

        // Logging off: a successful call logs nothing; an error is logged anyway.
        let c = h.in_state(State::Instantiated);
        h.check_ok(
            "all off",
            abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
            false,
        );
        h.ok(
            "setup",
            abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        );
        h.ok("enter", abi::enter_initialization_mode::<M>(c));
        count();
        let quiet = h.take();
        assert!(quiet.is_empty(), "logging off but got {quiet:?}");
        h.check(
            "error with logging off",
            abi::exit_initialization_mode::<M>(c).max(abi::do_step::<M>(c, 5.0, h.h, fmi2True)),
            fmi2Error,
            &["fmi2DoStep"],
        );
        h.free(c);

        // Logging on for all: life-cycle events arrive (if the model declares logEvents).
        if h.desc
            .md
            .log_categories
            .iter()
            .any(|k| k.name == "logEvents")
        {
            let c = h.in_state(State::Instantiated);
            h.check_ok(
                "all on",
                abi::set_debug_logging::<M>(c, fmi2True, 0, null()),
                false,
            );
            h.ok(
                "setup",
                abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            );
            count();
            let msgs = h.take();
            assert!(
                msgs.iter().any(|m| m.category == "logEvents" && m.as_data),
                "no logEvents message: {msgs:?}"
            );
            h.free(c);
        }
    }
}
