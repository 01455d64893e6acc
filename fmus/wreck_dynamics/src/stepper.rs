//! The wreck's internal grid `t0 + n·dt`: the shared [`fmi2_export::stepping::Grid`], the same
//! grid the `sahc_cylinder` FMU steps on.

pub use fmi2_export::stepping::{Grid, SubStep};
