//! Barge motion sensor model (work in progress).
#![deny(unsafe_code)]
