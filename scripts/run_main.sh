#!/usr/bin/env bash
# The main job (README's first command): package every FMU, then reproduce the paper's
# experiments through the Rust master (examples/paper) into results/.
# Extra arguments go to the reproduction, e.g. `./scripts/run_main.sh --all-seas --seeds 3 --threads 8`.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$REPO"

ensure_system_packages
log "cargo xtask package"
cargo xtask package
log "cargo run --release -p paper -- --out results/ --fmu-dir $(target_dir)/fmu $*"
start=$(date +%s)
cargo run --release -p paper -- --out results/ --fmu-dir "$(target_dir)/fmu" "$@"
echo "reproduction: $(( $(date +%s) - start )) s (build included); see results/report.md"
