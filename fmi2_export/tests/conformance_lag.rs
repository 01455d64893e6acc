//! The generated conformance suite on the lag test model, and the documented case count.
#![deny(unsafe_code)]

mod common;

fmi2_conformance::conformance_tests!(
    common::Lag,
    resources = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/resources")
);

#[test]
fn case_count_is_documented() {
    let ctx = fmi2_conformance::Ctx::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/resources"));
    let n = fmi2_conformance::run_all::<common::Lag>(&ctx);
    let readme = include_str!("../README.md");
    assert!(
        readme.contains(&format!("**{n}** misuse and conformance cases")),
        "README.md must state the case count for the lag model: **{n}** misuse and conformance cases"
    );
}
