//! One FMI 2.0 Co-Simulation instance ([`FmuSlave`]): `fmi2Instantiate` with the log sink as
//! component environment, the status of each call mapped to a result (a Fatal poisons the
//! instance), and `fmi2FreeInstance` on drop. The [`Slave`](crate::slave::Slave) calls are in
//! [`super::calls`], the FMU state in [`super::state`].

use super::ffi::*;
use super::log::LogSink;
use super::{file_uri, once, FmuError, FmuLibrary, LogSettings};
use crate::slave::{LogCounts, SlaveError, StepOutcome};
use std::ffi::CString;
use std::sync::Arc;

/// One FMI 2.0 Co-Simulation instance, implementing [`Slave`].
pub struct FmuSlave {
    pub(super) lib: Arc<FmuLibrary>,
    pub(super) name: String,
    pub(super) c: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
    pub(super) sink: Box<LogSink>,
    pub(super) states: Vec<fmi2FMUstate>,
    /// Set after an fmi2Fatal: only fmi2FreeInstance is allowed then.
    pub(super) poisoned: bool,
    pub(super) bool_buf: Vec<fmi2Boolean>,
    /// Held while the instance lives when the FMU is `canBeInstantiatedOnlyOncePerProcess`.
    _once: Option<once::OnlyOnce>,
    /// Calls that returned fmi2Warning.
    pub(super) warning_returns: u64,
}

// An FMI instance may be moved between threads as long as calls do not overlap (FMI 2.0
// sect. 2.1.2 for FMUs not flagged canBeInstantiatedOnlyOncePerProcess); &mut self ensures it.
unsafe impl Send for FmuSlave {}

impl FmuSlave {
    pub(super) fn new(
        lib: Arc<FmuLibrary>,
        instance: &str,
        log: &LogSettings,
    ) -> Result<FmuSlave, FmuError> {
        let name_c = CString::new(instance).map_err(|_| FmuError::InstanceName {
            file: lib.source.clone(),
            instance: instance.into(),
        })?;
        let only_once = only_once(&lib, instance)?;
        let guid = CString::new(lib.md.guid.clone()).unwrap_or_default();
        let res = CString::new(file_uri(&lib.root.join("resources"))).unwrap_or_default();
        let sink = Box::new(LogSink::new(instance, log.writer.clone()));
        let cats = category_strings(&lib, instance, &log.categories)?;
        let logging_on = log.enabled && cats.is_empty();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(sahc_master_fmi2_logger),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut _,
        });
        // SAFETY: all strings are NUL-terminated and live across the call; callbacks is boxed
        // and kept in the FmuSlave for the instance's lifetime, as FMI 2.0 requires.
        let c = unsafe {
            (lib.api.instantiate)(
                name_c.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                0,
                logging_on as fmi2Boolean,
            )
        };
        if c.is_null() {
            let messages = sink
                .recent
                .lock()
                .map(|v| v.iter().map(|m| m.message.clone()).collect())
                .unwrap_or_default();
            return Err(FmuError::Instantiate {
                file: lib.source.clone(),
                instance: instance.into(),
                messages,
            });
        }
        let slave = FmuSlave {
            lib,
            name: instance.into(),
            c,
            _callbacks: callbacks,
            sink,
            states: Vec::new(),
            poisoned: false,
            bool_buf: Vec::new(),
            _once: only_once,
            warning_returns: 0,
        };
        if log.enabled && !cats.is_empty() {
            slave.log_categories(&cats, &log.categories)?;
        }
        Ok(slave)
    }

    /// Switch on the log categories `cats` (`names` for messages) with `fmi2SetDebugLogging`.
    fn log_categories(&self, cats: &[CString], names: &[String]) -> Result<(), FmuError> {
        let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `ptrs` holds cats.len() NUL-terminated strings alive
        // across the call.
        let s = unsafe { (self.lib.api.set_debug_logging)(self.c, 1, ptrs.len(), ptrs.as_ptr()) };
        if s == FMI2_OK || s == FMI2_WARNING {
            return Ok(());
        }
        let messages = self.recent_messages();
        Err(FmuError::Instantiate {
            file: self.lib.source.clone(),
            instance: self.name.clone(),
            messages: std::iter::once(format!(
                "fmi2SetDebugLogging({}) returned {}",
                names.join(", "),
                status_name(s)
            ))
            .chain(messages)
            .collect(),
        })
    }

    /// Log messages and warning returns of this instance so far.
    pub fn log_counts(&self) -> LogCounts {
        LogCounts {
            warning_returns: self.warning_returns,
            ..self.sink.counts()
        }
    }

    /// The library this instance came from.
    pub fn library(&self) -> &Arc<FmuLibrary> {
        &self.lib
    }

    /// Raw component pointer (for the FFI-overhead benchmark).
    pub fn raw_component(&self) -> fmi2Component {
        self.c
    }

    fn recent_messages(&self) -> Vec<String> {
        self.sink
            .recent
            .lock()
            .map(|v| {
                v.iter()
                    .rev()
                    .take(5)
                    .rev()
                    .map(|m| format!("[{}] {}", m.category, m.message))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Map a returned status to a result (the OK path inline, the rest out of line).
    #[inline]
    pub(super) fn check(&mut self, call: &'static str, s: fmi2Status) -> Result<(), SlaveError> {
        if s == FMI2_OK {
            return Ok(());
        }
        self.check_status(call, s)
    }

    #[cold]
    #[inline(never)]
    fn check_status(&mut self, call: &'static str, s: fmi2Status) -> Result<(), SlaveError> {
        match s {
            FMI2_OK => Ok(()),
            FMI2_WARNING => {
                self.warning_returns += 1;
                Ok(())
            }
            other => {
                if other == FMI2_FATAL {
                    self.poisoned = true;
                }
                Err(SlaveError::Failed {
                    instance: self.name.clone(),
                    call,
                    status: status_name(other),
                    messages: self.recent_messages(),
                })
            }
        }
    }

    /// After `fmi2Discard`: does the slave ask to end the simulation
    /// (`fmi2GetBooleanStatus(fmi2Terminated)`), and until when did it step
    /// (`fmi2GetRealStatus(fmi2LastSuccessfulTime)`)? A missing function or a status other
    /// than OK counts as "no" / "unknown".
    pub(super) fn discard_outcome(&mut self) -> StepOutcome {
        let mut terminated: fmi2Boolean = 0;
        let asked = match self.lib.api.get_boolean_status {
            // SAFETY: live instance in the stepFailed state, where status queries are allowed.
            Some(f) => (unsafe { f(self.c, FMI2_TERMINATED, &mut terminated) }) == FMI2_OK,
            None => false,
        };
        if !(asked && terminated != 0) {
            return StepOutcome::Discard;
        }
        let mut t: fmi2Real = f64::NAN;
        let known = match self.lib.api.get_real_status {
            // SAFETY: as above.
            Some(f) => (unsafe { f(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }) == FMI2_OK,
            None => false,
        };
        StepOutcome::Terminated {
            last_successful_time: if known && t.is_finite() {
                Some(t)
            } else {
                None
            },
        }
    }

    #[inline]
    pub(super) fn guard(&self, call: &'static str) -> Result<(), SlaveError> {
        if self.poisoned {
            Err(Self::poisoned_error(&self.name, call))
        } else {
            Ok(())
        }
    }

    #[cold]
    #[inline(never)]
    fn poisoned_error(name: &str, call: &'static str) -> SlaveError {
        SlaveError::Failed {
            instance: name.to_string(),
            call,
            status: "instance is poisoned by an earlier fmi2Fatal".into(),
            messages: Vec::new(),
        }
    }

    pub(super) fn unsupported(&self, call: &'static str, what: &str) -> SlaveError {
        SlaveError::Unsupported {
            instance: self.name.clone(),
            call,
            reason: format!("{} does not export {what}", self.lib.source.display()),
        }
    }
}

/// The log categories as C strings (none may contain a NUL byte).
fn category_strings(
    lib: &FmuLibrary,
    instance: &str,
    categories: &[String],
) -> Result<Vec<CString>, FmuError> {
    categories
        .iter()
        .map(|c| {
            CString::new(c.as_str()).map_err(|_| FmuError::Instantiate {
                file: lib.source.clone(),
                instance: instance.into(),
                messages: vec![format!("log category {c:?} contains a NUL byte")],
            })
        })
        .collect()
}

/// The claim on a `canBeInstantiatedOnlyOncePerProcess` FMU, `None` for others.
fn only_once(lib: &FmuLibrary, instance: &str) -> Result<Option<once::OnlyOnce>, FmuError> {
    if !lib
        .md
        .co_simulation
        .can_be_instantiated_only_once_per_process
    {
        return Ok(None);
    }
    once::OnlyOnce::acquire(&lib.md.guid, instance)
        .map(Some)
        .map_err(|other| FmuError::Instantiate {
            file: lib.source.clone(),
            instance: instance.into(),
            messages: vec![format!(
                "the FMU is canBeInstantiatedOnlyOncePerProcess and instance {other} of it exists in this process"
            )],
        })
}

impl Drop for FmuSlave {
    fn drop(&mut self) {
        // SAFETY: c is a live instance; after fmi2Fatal only FreeInstance is allowed.
        unsafe {
            if !self.poisoned {
                if let Some(f) = self.lib.api.free_fmu_state {
                    for s in self.states.iter_mut().filter(|s| !s.is_null()) {
                        f(self.c, s);
                    }
                }
            }
            (self.lib.api.free_instance)(self.c);
        }
    }
}
