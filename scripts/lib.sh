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

# Library folders searched for libclang, as clang-sys (bindgen's loader) searches them.
# SAHC_LIB_DIRS replaces the list (the set-up test points it at a temporary folder).
library_dirs() {
    if [ -n "${SAHC_LIB_DIRS:-}" ]; then
        printf '%s\n' $SAHC_LIB_DIRS
        return
    fi
    [ -n "${LIBCLANG_PATH:-}" ] && printf '%s\n' "$LIBCLANG_PATH"
    printf '%s\n' /usr/lib /usr/lib64 /usr/lib/*-linux-gnu /usr/lib/llvm-*/lib /usr/local/lib /usr/local/llvm*/lib
}

# True when a folder holds the C library bindgen loads: libclang.so, libclang.so.<n>,
# libclang-<version>.so or libclang-<version>.so.<n>. libclang-cpp.so.* (the C++ interface,
# pulled in by other packages) does not count: bindgen cannot use it.
has_libclang() {
    local dir lib
    while read -r dir; do
        for lib in "$dir"/libclang.so "$dir"/libclang.so.[0-9]* \
                   "$dir"/libclang-[0-9]*.so "$dir"/libclang-[0-9]*.so.[0-9]*; do
            [ -e "$lib" ] && return 0
        done
    done < <(library_dirs)
    return 1
}

# True when the C compiler compiles and links a program (libc headers and crt files included).
has_c_compiler() {
    command -v cc >/dev/null 2>&1 || return 1
    local tmp rc
    tmp="$(mktemp -d)"
    printf '#include <stdio.h>\nint main(void) { return puts("") < 0; }\n' > "$tmp/t.c"
    cc "$tmp/t.c" -o "$tmp/t" >/dev/null 2>&1 && "$tmp/t" >/dev/null
    rc=$?
    rm -rf "$tmp"
    return $rc
}

# True when `python3 -m venv` makes an environment with a working pip (needs ensurepip).
has_python_venv() {
    command -v python3 >/dev/null 2>&1 || return 1
    local tmp rc
    tmp="$(mktemp -d)"
    python3 -m venv "$tmp/venv" >/dev/null 2>&1 && "$tmp/venv/bin/python" -m pip --version >/dev/null 2>&1
    rc=$?
    rm -rf "$tmp"
    return $rc
}

# True when the Slurm daemons and client commands are installed (slurm-wlm).
has_slurm_cluster_tools() {
    local c
    for c in sbatch squeue scontrol scancel sinfo slurmctld slurmd; do
        command -v "$c" >/dev/null 2>&1 || [ -x "/usr/sbin/$c" ] || return 1
    done
}

# True when munged (the authentication daemon Slurm uses) is installed (munge).
has_munged() {
    command -v munged >/dev/null 2>&1 || [ -x /usr/sbin/munged ]
}

# Packages only the Slurm cluster test needs: without root or apt-get the set-up goes on
# without them, and that test prints SKIP with the reason.
SLURM_PACKAGES="slurm-wlm munge"

# The Debian packages whose capability is missing, one per line.
missing_system_packages() {
    has_slurm_cluster_tools || echo slurm-wlm
    has_munged || echo munge
    has_c_compiler || echo build-essential
    command -v pkg-config >/dev/null 2>&1 || echo pkg-config
    has_libclang || echo libclang-dev
    command -v python3 >/dev/null 2>&1 || echo python3
    # A working .venv needs no venv module; otherwise python3 must be able to make one.
    venv_is_complete || has_python_venv || echo python3-venv
}

# System packages, installed with apt-get only when the capability is missing; each capability
# is checked again afterwards, so a package that did not provide it is an error, not a later
# build failure.
ensure_system_packages() {
    command -v cargo >/dev/null 2>&1 || die "cargo not found: install a Rust toolchain (rustup, >= 1.85) first"
    local want
    mapfile -t want < <(missing_system_packages)
    if [ ${#want[@]} -eq 0 ]; then
        echo "system packages: present (C compiler links, pkg-config, libclang for bindgen, python3 venv + ensurepip, Slurm daemons and clients, munged)"
        return
    fi
    if ! command -v apt-get >/dev/null 2>&1 || { [ "$(id -u)" != 0 ] && ! command -v sudo >/dev/null 2>&1; }; then
        local p required=()
        for p in "${want[@]}"; do
            [[ " $SLURM_PACKAGES " == *" $p "* ]] || required+=("$p")
        done
        if [ ${#required[@]} -eq 0 ]; then
            echo "system packages: present, except ${want[*]} (no root or no apt-get to install them): the Slurm cluster test will SKIP"
            return
        fi
    fi
    log "apt-get install ${want[*]}"
    command -v apt-get >/dev/null 2>&1 || die "missing ${want[*]} and no apt-get to install them"
    as_root apt-get update -qq
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${want[@]}"
    mapfile -t want < <(missing_system_packages)
    [ ${#want[@]} -eq 0 ] || die "still missing after apt-get install: ${want[*]}"
    echo "system packages: installed and checked"
}

# True when .venv holds fmpy, libcosimpy, pythonfmu and xmlschema at the versions of
# tests/python/requirements.txt, and they import.
venv_is_complete() {
    [ -x "$VENV/bin/python" ] && "$VENV/bin/python" - "$PY_REQUIREMENTS" <<'PY' >/dev/null 2>&1
import sys
from importlib.metadata import version
for line in open(sys.argv[1]):
    line = line.split('#')[0].strip()
    if line:
        name, want = line.split('==')
        assert version(name) == want, (name, version(name), want)
import fmpy, libcosimpy, pythonfmu, xmlschema  # noqa: F401
PY
}

# .venv with the Python packages at the tested versions (tests/python/requirements.txt).
ensure_venv() {
    if venv_is_complete; then
        echo "python venv: $VENV (fmpy, libcosimpy, pythonfmu, xmlschema at the pinned versions)"
        return
    fi
    log "creating $VENV (pip install -r tests/python/requirements.txt)"
    [ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$PY_REQUIREMENTS"
    venv_is_complete || die "$VENV: packages of $PY_REQUIREMENTS still missing or at other versions after pip install"
}

# <target-dir> as cargo sees it ($CARGO_TARGET_DIR, build.target-dir or <repo>/target).
target_dir() {
    (cd "$REPO" && cargo metadata --no-deps --format-version 1) |
        python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])'
}
