//! The conformance cases, one public function per `#[test]` that [`crate::conformance_tests!`]
//! generates, grouped by what they exercise.

mod description;
mod fmu_state;
mod instantiate;
mod logging;
mod null_pointers;
mod sequence;
mod states;
mod step;
mod variables;

pub use description::*;
pub use fmu_state::*;
pub use instantiate::*;
pub use logging::*;
pub use null_pointers::*;
pub use sequence::*;
pub use states::*;
pub use step::*;
pub use variables::*;
