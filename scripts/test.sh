#!/usr/bin/env bash
# THE test command: set up what is missing, package every FMU, run every Rust test, and check
# every packaged FMU with third-party tools (fmpy validate + simulate, libcosim).
# Fresh Debian machine as root: installs libclang-dev, slurm-wlm, munge etc. with apt-get and creates .venv;
# a second run skips both. Exits non-zero on the first failing stage, with a summary.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$REPO"

declare -a SUMMARY=()
T_ALL=$SECONDS
stage() { # stage <name> <command...>
    local name=$1; shift
    local t=$SECONDS
    log "$name"
    if "$@"; then
        SUMMARY+=("ok    $(printf '%4ds' $((SECONDS - t)))  $name")
    else
        local rc=$?
        SUMMARY+=("FAIL  $(printf '%4ds' $((SECONDS - t)))  $name (exit $rc)")
        report; exit "$rc"
    fi
}
report() {
    printf '\n==== scripts/test.sh summary (%ds total) ====\n' $((SECONDS - T_ALL))
    printf '%s\n' "${SUMMARY[@]}"
}

stage "set-up detection test (libclang for bindgen)" ./tests/shell/libclang_detection.sh
stage "no build-machine paths in tracked text" ./tests/shell/no_machine_paths.sh
stage "system packages" ensure_system_packages
stage "python venv (fmpy, libcosimpy, xmlschema)" ensure_venv
stage "cargo fmt --check" cargo fmt --all --check
stage "cargo clippy --workspace --all-targets -D warnings" cargo clippy --workspace --all-targets -- -D warnings
FMU_DIR="$(target_dir)/fmu"
stage "cargo xtask package -> $FMU_DIR" cargo xtask package
# Release: the packaging step has already built every dependency in release, so the tests
# reuse it (a debug test build would compile the dependency tree a second time).
stage "cargo test --workspace --release" cargo test --workspace --release
stage "fmpy validate/simulate + libcosim on $FMU_DIR/*.fmu" "$VENV/bin/python" tests/python/check_fmus.py "$FMU_DIR"
MASTER="$(target_dir)/release/sahc-master"
stage "sahc-master binary" cargo build --release -p orchestrator --bin sahc-master
stage "sweep as a Slurm job array on a single-node Slurm (submit, cancel, gather, resubmit)" ./tests/shell/slurm_cluster.sh "$MASTER" "$FMU_DIR"
stage "libcosim vs sahc-master Jacobi (salvage OSP, 120 s)" "$VENV/bin/python" tests/python/libcosim_salvage.py "$FMU_DIR" "$MASTER"
stage "packed .ssp: SSP 1.0 schema, parameters and series in libcosim vs sahc-master (60 s)" "$VENV/bin/python" tests/python/libcosim_ssp.py "$FMU_DIR" "$MASTER"
stage "fuzz smoke (cargo-fuzz, every target 15 s + committed regressions)" env SMOKE_SECONDS=15 ./scripts/fuzz.sh smoke
stage "third-party FMUs (pythonfmu) in sahc-master vs fmpy/libcosim" "$VENV/bin/python" tests/python/check_thirdparty.py --master "$MASTER"
report
echo "FMUs: $FMU_DIR"
