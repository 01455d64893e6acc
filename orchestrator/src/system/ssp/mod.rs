//! SSP 1.0 reader (Modelica Association, *System Structure and Parameterization* 1.0, 2019):
//! `.ssd` system structure descriptions, `.ssv` parameter sets and `.ssp` archives, and
//! [`pack`], which assembles an `.ssp` from an `.ssd`, its `.ssv` files and the packaged FMUs.
//!
//! Supported subset (anything else is refused with a [`SystemError::Schema`] naming it):
//! - one `<ssd:System>` whose `<ssd:Elements>` are `<ssd:Component>`s of type
//!   `application/x-fmu-sharedlibrary` (no nested systems, no signal dictionaries);
//! - `<ssd:Connectors>` with `<ssc:Real unit>`/`Integer`/`Boolean`/`String`/`Enumeration` types
//!   (compared with the model description by [`super::check()`]);
//! - `<ssd:ParameterBindings>` on components and on the system, with `source="x.ssv"` (relative
//!   to the `.ssd`) or inline `<ssd:ParameterValues><ssv:ParameterSet>`, and `prefix` (only
//!   parameters whose names start with it apply, with the prefix removed). On the system level a
//!   parameter is named `instance.variable`. Order of application: each component's bindings in
//!   document order, then the system's, so a system-level set overrides a component's defaults;
//! - `<ssd:Connection startElement startConnector endElement endConnector>` between components,
//!   optionally with `<ssc:LinearTransformation factor offset>` (`to = factor * from + offset`);
//! - `<ssd:DefaultExperiment startTime stopTime>`;
//! - the annotation `<ssc:Annotation type="com.sahc.cosim">` (this project's own, namespace
//!   [`NS_SAHC`]), in the `<ssd:Annotations>` of the root, the system or the default experiment:
//!
//! ```xml
//! <ssc:Annotation type="com.sahc.cosim">
//!   <sahc:CoSimulation xmlns:sahc="urn:sahc-cosim:ssp-annotation:1"
//!                      baseStepSize="0.005" algorithm="gauss-seidel">
//!     <sahc:Component name="sensor" decimation="20"/>   <!-- steps every 20 base steps -->
//!   </sahc:CoSimulation>
//! </ssc:Annotation>
//! ```
//!   `baseStepSize` \[s\] and `algorithm` are optional; components not listed have decimation 1.
//!
//! An `.ssp` is a zip with `SystemStructure.ssd` at its root. With
//! [`LoadOptions::require_fmus`] it is unpacked, within [`crate::archive`]'s limits, into the
//! process's private scratch directory ([`crate::scratch`], mode 0700, removed at exit), once
//! per archive content (SHA-256) and process, and each [`Component::fmu`] points there. The
//! FMUs of an archive must be members of it (relative `source`, no `..`) unless
//! [`crate::archive::Policy::allow_external_fmus`] is set.

mod archive;
mod files;
mod pack;
mod ssd;
mod ssv;

pub use archive::read_archive;
pub use pack::pack;
pub use ssd::read_ssd;
pub use ssv::{apply_parameter_set, parse_ssv, Param};

use super::{Detail, LoadOptions};
use std::path::Path;

/// Name of the description at the root of an `.ssp`.
pub const SSD_NAME: &str = "SystemStructure.ssd";
/// SSP 1.0 namespaces.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Namespace of this project's co-simulation annotation.
pub const NS_SAHC: &str = "urn:sahc-cosim:ssp-annotation:1";
/// `type` of this project's `<ssc:Annotation>`.
pub const ANNOTATION_TYPE: &str = "com.sahc.cosim";
/// The only component type read.
pub const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The only parameter binding type read.
pub const SSV_TYPE: &str = "application/x-ssp-parameter-set";

/// The [`Detail`] of the file `source` names, read again without touching FMUs (used by
/// [`super::check()`] for line numbers and SSD connectors). `None` if it cannot be read.
pub(crate) fn detail_of(source: &Path) -> Option<Detail> {
    let opts = LoadOptions {
        fmu_dirs: Vec::new(),
        require_fmus: false,
    };
    super::load_with(source, &opts).ok().map(|l| l.detail)
}
