//! The workspace as the build automation sees it ([`workspace`]): its root, its target
//! directory, its FMU crates and where their packaged `.fmu` files go. A library so that the
//! workspace tests find the same crates and packages as `cargo xtask package` writes.

pub mod workspace;
