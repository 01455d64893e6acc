# Shared set-up for scripts/test.sh and scripts/run_main.sh (sourced, not run).
# Idempotent: a second run checks and skips what is already in place.

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$REPO/.venv"
PY_REQUIREMENTS="$REPO/tests/python/requirements.txt"

log() { printf '\n==> %s\n' "$*"; }
die() { printf 'ERROR: %s\n' "$*" >&2; exit 1; }

# Run as root, or through sudo when available.
as_root() {
    if [ "$(id -u)" = 0 ]; then "$@"
    elif command -v sudo >/dev/null 2>&1; then sudo "$@"
    else die "need root to run: $*"; fi
}

# System packages, installed with apt-get only when the capability is missing.
ensure_system_packages() {
    local want=()
    command -v cc >/dev/null 2>&1 || want+=(build-essential)
    command -v pkg-config >/dev/null 2>&1 || want+=(pkg-config)
    # bindgen (used by the `fmi` importer crate) needs libclang.
    if ! dpkg -s libclang-dev >/dev/null 2>&1 && ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1; then
        want+=(libclang-dev)
    fi
    command -v python3 >/dev/null 2>&1 || want+=(python3)
    if command -v python3 >/dev/null 2>&1; then
        python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || want+=(python3-venv)
    else
        want+=(python3-venv)
    fi
    if [ ${#want[@]} -gt 0 ]; then
        log "apt-get install ${want[*]}"
        command -v apt-get >/dev/null 2>&1 || die "missing ${want[*]} and no apt-get to install them"
        as_root apt-get update -qq
        DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${want[@]}"
    else
        echo "system packages: present (cc, pkg-config, libclang, python3-venv)"
    fi
    command -v cargo >/dev/null 2>&1 || die "cargo not found: install a Rust toolchain (rustup, >= 1.85) first"
}

# .venv with fmpy and libcosimpy at the tested versions (tests/python/requirements.txt).
ensure_venv() {
    if [ -x "$VENV/bin/python" ] && "$VENV/bin/python" - "$PY_REQUIREMENTS" <<'PY' >/dev/null 2>&1
import sys
from importlib.metadata import version
for line in open(sys.argv[1]):
    line = line.split('#')[0].strip()
    if line:
        name, want = line.split('==')
        assert version(name) == want, (name, version(name), want)
import fmpy, libcosimpy  # noqa: F401
PY
    then
        echo "python venv: $VENV (fmpy, libcosimpy present)"
        return
    fi
    log "creating $VENV (pip install -r tests/python/requirements.txt)"
    [ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$PY_REQUIREMENTS"
}

# <target-dir> as cargo sees it ($CARGO_TARGET_DIR, build.target-dir or <repo>/target).
target_dir() {
    (cd "$REPO" && cargo metadata --no-deps --format-version 1) |
        python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])'
}
