//! Compiles the FMI 2.0 logger shim (variadic C callback → Rust), see csrc/fmi2_logger.c.
fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi2_logger.c");
    cc::Build::new()
        .file("csrc/fmi2_logger.c")
        .warnings(true)
        .compile("sahc_fmi2_logger");
}
