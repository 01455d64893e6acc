//! The Rust co-simulation master.
