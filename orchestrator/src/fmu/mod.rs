//! FMU import: unpack a `.fmu` archive to a temporary directory, parse its
//! `modelDescription.xml` with [`modeldesc::from_xml`], load `binaries/linux64/<id>.so` once,
//! and create any number of Co-Simulation instances ([`FmuSlave`]) from the one loaded library
//! (the salvage system has 9 SAHC cylinders of one FMU).
//!
//! All `unsafe` of the master is in this module and [`ffi`]. Log messages from the FMU's
//! logger callback are formatted by a C shim (csrc/fmi2_logger.c, `vsnprintf`) and collected
//! per instance; the last ones are attached to the error of a failing call.
//!
//! Parts: [`library`] (loading), [`instance`] (instantiation, status mapping), [`calls`] (the
//! [`crate::slave::Slave`] calls), [`direct`] (the stepping loop's calls, statuses as they
//! came), [`state`] (FMU states), [`log`] (log messages), [`error`].

mod calls;
mod direct;
mod error;
pub mod ffi;
mod instance;
mod library;
mod log;
mod once;
mod state;

pub use crate::slave::LogCounts;
pub use error::FmuError;
pub use instance::FmuSlave;
pub use library::{file_uri, FmuLibrary};
pub use log::{sahc_master_log_sink, LogSettings, LogWriter};
