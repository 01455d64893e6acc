//! The SAHC's internal grid `t0 + n·dt`: the shared [`fmi2_export::stepping::Grid`] (partial
//! last sub-steps, bit-identical results for any communication step that is a multiple of dt).

pub use fmi2_export::stepping::{Grid, SubStep};
