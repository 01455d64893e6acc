//! FMI 2.0 model-description data: the variable table every FMU of this project dispatches on,
//! the SI unit definitions, the `modelDescription.xml` writer and parser, and the GUID derived
//! from the description's content.
//!
//! Pure data, no `unsafe`; its one piece of I/O is [`resource`], the bounded reader of files
//! someone else wrote (FMU resources, system files, checkpoints). The same [`ModelDescription`] value is (a) what an FMU crate builds
//! from its static table, (b) what the packager writes to `modelDescription.xml`, and (c) what the
//! master parses back from any third-party FMU.
#![forbid(unsafe_code)]

pub mod builder;
pub mod guid;
pub mod parse;
pub mod resource;
pub mod types;
pub mod units;
pub mod validate;
pub mod write;

pub use builder::{Builder, VarMut};
pub use guid::{guid_of, with_guid};
pub use parse::{from_xml, parse_units, ParseError, ParsedUnit};
pub use types::*;
pub use units::{unit_def, BaseUnit, DisplayUnit, UnitDef};
pub use validate::validate;
pub use write::to_xml;
