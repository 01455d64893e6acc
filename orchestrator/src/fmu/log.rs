//! The FMU's log messages: what the instances are asked to log ([`LogSettings`]), the
//! per-instance sink the C logger shim (csrc/fmi2_logger.c) delivers to, with its counters,
//! the last messages kept for error reports and the optional echo to a writer.

use super::ffi::*;
use crate::slave::{LogCounts, LogMessage};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::sync::{Arc, Mutex};

/// A writer shared by the instances that echo their log messages (stderr or a log file).
pub type LogWriter = Arc<Mutex<dyn std::io::Write + Send>>;

/// What the FMUs are asked to log and where their messages go.
///
/// Off by default: instances are created with `loggingOn = fmi2False` (as fmpy and libcosim
/// do), so an FMU forwards only Discard/Error/Fatal messages, which are counted and attached
/// to the error of the failing call. With `enabled`, the FMU is created with
/// `loggingOn = fmi2True`, or, when `categories` are given, its listed categories are
/// switched on with `fmi2SetDebugLogging`; every message is then written to `writer` as it
/// arrives, one line `instance [status] category: message`.
#[derive(Clone, Default)]
pub struct LogSettings {
    pub enabled: bool,
    /// Categories to switch on (empty: all of them).
    pub categories: Vec<String>,
    /// Where messages are written as they arrive (`None`: counted and kept for error reports).
    pub writer: Option<LogWriter>,
}

/// Per-instance log sink; its address is the FMI `componentEnvironment`. Bounded and O(1) per
/// message: counters, the last [`LOG_KEEP`] messages in a ring (for error reports), and the
/// optional echo to a writer.
pub(super) struct LogSink {
    instance: String,
    pub(super) recent: Mutex<std::collections::VecDeque<LogMessage>>,
    counts: [std::sync::atomic::AtomicU64; 4],
    writer: Option<LogWriter>,
}

/// Most messages kept per instance for error reports (older ones are dropped).
const LOG_KEEP: usize = 16;

fn status_word(status: i32) -> &'static str {
    match status {
        FMI2_OK => "ok",
        FMI2_WARNING => "warning",
        FMI2_DISCARD => "discard",
        FMI2_ERROR => "error",
        FMI2_FATAL => "fatal",
        _ => "pending",
    }
}

impl LogSink {
    pub(super) fn new(instance: &str, writer: Option<LogWriter>) -> LogSink {
        LogSink {
            instance: instance.to_string(),
            recent: Mutex::new(std::collections::VecDeque::with_capacity(LOG_KEEP)),
            counts: Default::default(),
            writer,
        }
    }

    fn receive(&self, status: i32, category: &str, message: &str) {
        use std::sync::atomic::Ordering::Relaxed;
        let k = match status {
            FMI2_WARNING => 1,
            FMI2_DISCARD => 2,
            FMI2_ERROR | FMI2_FATAL => 3,
            _ => 0,
        };
        self.counts[k].fetch_add(1, Relaxed);
        if let Some(w) = &self.writer {
            if let Ok(mut w) = w.lock() {
                // a closed stderr or a full disk must not stop the run
                let _ = writeln!(
                    w,
                    "{} [{}] {}: {}",
                    self.instance,
                    status_word(status),
                    category,
                    message
                );
            }
        }
        if let Ok(mut v) = self.recent.lock() {
            if v.len() >= LOG_KEEP {
                v.pop_front();
            }
            v.push_back(LogMessage {
                status,
                category: category.to_string(),
                message: message.to_string(),
            });
        }
    }

    pub(super) fn counts(&self) -> LogCounts {
        use std::sync::atomic::Ordering::Relaxed;
        LogCounts {
            info: self.counts[0].load(Relaxed),
            warnings: self.counts[1].load(Relaxed),
            discards: self.counts[2].load(Relaxed),
            errors: self.counts[3].load(Relaxed),
            warning_returns: 0,
        }
    }
}

/// Called by the C shim with a formatted message. Never unwinds into C.
#[no_mangle]
pub extern "C" fn sahc_master_log_sink(
    env: *mut std::os::raw::c_void,
    _instance: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: env is the address of a LogSink boxed by FmuSlave, alive while the instance is.
        let sink = unsafe { &*(env as *const LogSink) };
        let cstr = |p: *const c_char| -> std::borrow::Cow<'_, str> {
            if p.is_null() {
                std::borrow::Cow::Borrowed("")
            } else {
                // SAFETY: FMI strings are NUL-terminated and live for the callback.
                unsafe { CStr::from_ptr(p) }.to_string_lossy()
            }
        };
        sink.receive(status, &cstr(category), &cstr(message));
    });
}
