//! Logging through the importer's `fmi2CallbackLogger`.
//!
//! Policy (documented in README.md):
//! * The message is always passed as *data*: `logger(env, name, status, category, "%s", msg)`,
//!   never as the format string, so a `%` in a variable name or file path is harmless.
//! * Messages with status `fmi2Discard`, `fmi2Error` or `fmi2Fatal` are always forwarded, whatever
//!   `fmi2SetDebugLogging` says (as Reference-FMUs do for errors): an importer must be able to
//!   learn why a call failed.
//! * `fmi2OK` and `fmi2Warning` messages are forwarded only when their category is enabled, or
//!   the status category (`logStatusWarning`) is, or `logAll` is.
//! * A model message in a category the description does not declare is forwarded when debug
//!   logging was switched on for all categories (`nCategories == 0`) or `logAll` is enabled.
//! * Calls without a usable instance or logger (null `fmi2Component`, null callbacks) cannot reach
//!   the importer; their message goes to the thread's "orphan" record (read by tests with
//!   [`take_orphan_messages`]) and, unless a test captures it, to stderr.

use crate::model::{Log, LogLevel};
use crate::types::*;
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::io::Write;

/// The `fmi2Status` a log level is reported with.
pub fn level_status(level: LogLevel) -> fmi2Status {
    match level {
        LogLevel::Ok => fmi2OK,
        LogLevel::Warning => fmi2Warning,
        LogLevel::Discard => fmi2Discard,
        LogLevel::Error => fmi2Error,
        LogLevel::Fatal => fmi2Fatal,
    }
}

/// The standard category for messages of a status (`logStatusError`, ...; `logEvents` for OK).
#[allow(non_upper_case_globals)] // the C enumerator names as patterns
pub fn status_category(status: fmi2Status) -> &'static str {
    match status {
        fmi2Warning => "logStatusWarning",
        fmi2Discard => "logStatusDiscard",
        fmi2Error => "logStatusError",
        fmi2Fatal => "logStatusFatal",
        // fmi2OK, fmi2Pending (this layer produces no other value)
        _ => "logEvents",
    }
}

/// A `CString` from arbitrary text; interior NULs become U+FFFD so nothing is lost silently.
pub fn c_text(s: &str) -> CString {
    match CString::new(s) {
        Ok(c) => c,
        Err(_) => CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default(),
    }
}

/// The importer's logger plus the per-instance category switches.
pub struct Logger {
    callbacks: fmi2CallbackFunctions,
    instance_name: CString,
    /// Declared category names, in description order.
    categories: Vec<String>,
    /// Enabled flag per declared category.
    enabled: Vec<bool>,
    /// Forward model messages in undeclared categories (debug logging on for "all").
    undeclared: bool,
    /// Worst status logged since [`Logger::begin_call`] (turns an OK return into fmi2Warning).
    worst: fmi2Status,
    /// Some category (or the undeclared ones) is enabled: without it, only Discard/Error/Fatal
    /// messages are forwarded and [`Logger::would_forward`] needs no name look-up.
    any_enabled: bool,
}

impl Logger {
    /// A logger for `instance_name`; `logging_on` enables every category (FMI 2.0 `loggingOn`).
    pub fn new(
        callbacks: fmi2CallbackFunctions,
        instance_name: &str,
        categories: Vec<String>,
        logging_on: bool,
    ) -> Self {
        let enabled = vec![logging_on; categories.len()];
        Logger {
            callbacks,
            instance_name: c_text(instance_name),
            categories,
            enabled,
            undeclared: logging_on,
            worst: fmi2OK,
            any_enabled: logging_on,
        }
    }

    /// The instance name as given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// Reset the worst-status tracker at the start of an API call.
    pub fn begin_call(&mut self) {
        self.worst = fmi2OK;
    }

    /// Worst status logged during the current call.
    pub fn worst(&self) -> fmi2Status {
        self.worst
    }

    /// `fmi2SetDebugLogging`: with no categories, switch all; otherwise switch the listed ones.
    /// Unknown names are an error naming them; nothing changes then.
    pub fn set_debug_logging(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            self.undeclared = on;
            self.any_enabled = on;
            return Ok(());
        }
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            match self.categories.iter().position(|c| c == n) {
                Some(i) => idx.push(i),
                None => {
                    return Err(format!(
                        "unknown log category \"{n}\" (declared: {})",
                        self.categories.join(", ")
                    ))
                }
            }
        }
        for i in idx {
            if let Some(e) = self.enabled.get_mut(i) {
                *e = on;
            }
        }
        self.any_enabled = self.undeclared || self.enabled.iter().any(|&e| e);
        Ok(())
    }

    fn is_enabled(&self, category: &str) -> bool {
        let on = |name: &str| {
            self.categories
                .iter()
                .position(|c| c == name)
                .and_then(|i| self.enabled.get(i).copied())
        };
        match on(category) {
            Some(true) => true,
            Some(false) => on("logAll").unwrap_or(false),
            None => self.undeclared || on("logAll").unwrap_or(false),
        }
    }

    /// Would a message of this status and category be forwarded?
    pub fn would_forward(&self, status: fmi2Status, category: &str) -> bool {
        if self.callbacks.logger.is_none() {
            // nothing receives it: the message would only go to the orphan record
            return status >= fmi2Discard;
        }
        status >= fmi2Discard
            || (self.any_enabled
                && (self.is_enabled(category) || self.is_enabled(status_category(status))))
    }

    /// Record the status of a message and, only if it will be forwarded, format and forward it
    /// (a message that nobody receives costs no formatting).
    pub fn message_with(&mut self, status: fmi2Status, category: &str, msg: &dyn Fn() -> String) {
        if status > self.worst && status != fmi2Pending {
            self.worst = status;
        }
        if self.would_forward(status, category) {
            self.emit(status, category, &msg());
        }
    }

    /// Record and (per the policy) forward a message.
    pub fn message(&mut self, status: fmi2Status, category: &str, msg: &str) {
        if status > self.worst && status != fmi2Pending {
            self.worst = status;
        }
        if self.would_forward(status, category) {
            self.emit(status, category, msg);
        }
    }

    /// Forward unconditionally.
    fn emit(&self, status: fmi2Status, category: &str, msg: &str) {
        let cat = c_text(category);
        let text = c_text(msg);
        if let Some(logger) = self.callbacks.logger {
            // SAFETY: the importer gave this logger for this purpose; every pointer is a valid
            // NUL-terminated string alive for the call, and the format string "%s" consumes
            // exactly the one string argument passed.
            unsafe {
                logger(
                    self.callbacks.componentEnvironment,
                    self.instance_name.as_ptr(),
                    status,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr(),
                );
            }
        } else {
            orphan(msg);
        }
    }
}

impl Log for Logger {
    fn log(&mut self, level: LogLevel, category: &str, message: &str) {
        self.message(level_status(level), category, message);
    }
    fn log_with(&mut self, level: LogLevel, category: &str, message: &dyn Fn() -> String) {
        self.message_with(level_status(level), category, message);
    }
}

thread_local! {
    static ORPHANS: RefCell<Option<Vec<String>>> = const { RefCell::new(None) };
}

/// A message that has no importer logger to go to (null instance, null callbacks).
pub fn orphan(msg: &str) {
    let captured = ORPHANS.with(|o| match o.try_borrow_mut() {
        Ok(mut g) => match g.as_mut() {
            Some(v) => {
                v.push(msg.to_string());
                true
            }
            None => false,
        },
        Err(_) => false,
    });
    if !captured {
        // Never panic here (unlike eprintln!): a closed stderr is ignored.
        let _ = writeln!(std::io::stderr(), "fmi2_export: {msg}");
    }
}

/// Start capturing orphan messages on this thread (tests); they no longer go to stderr.
pub fn capture_orphan_messages() {
    ORPHANS.with(|o| {
        if let Ok(mut g) = o.try_borrow_mut() {
            if g.is_none() {
                *g = Some(Vec::new());
            }
        }
    });
}

/// Orphan messages captured on this thread since the last call.
pub fn take_orphan_messages() -> Vec<String> {
    ORPHANS.with(|o| match o.try_borrow_mut() {
        Ok(mut g) => g.as_mut().map(std::mem::take).unwrap_or_default(),
        Err(_) => Vec::new(),
    })
}
