#!/usr/bin/env bash
# The set-up asks for libclang-dev exactly when no library that bindgen loads is present.
# A temporary folder stands in for the system library folders (SAHC_LIB_DIRS).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/lib.sh"
# Only the libclang rule is under test: the compiler and venv probes (seconds each) are checked
# once here and then taken as given.
has_c_compiler || { echo "FAIL: no working C compiler for the test itself"; exit 1; }
has_c_compiler() { return 0; }
has_python_venv() { return 0; }

fails=0
check() { # check <description> <files in the library folder...> -- <expect: wanted|not-wanted>
    local what=$1; shift
    local dir files=() expect
    while [ "$1" != "--" ]; do files+=("$1"); shift; done
    expect=$2
    dir="$(mktemp -d)"
    for f in "${files[@]}"; do : > "$dir/$f"; done
    local got=not-wanted
    if SAHC_LIB_DIRS="$dir" missing_system_packages | grep -qx libclang-dev; then got=wanted; fi
    rm -rf "$dir"
    if [ "$got" = "$expect" ]; then
        echo "ok   $what: libclang-dev $got"
    else
        echo "FAIL $what: libclang-dev $got, expected $expect"
        fails=$((fails + 1))
    fi
}

check "empty library folder" -- wanted
check "only libclang-cpp.so.14 (C++ interface)" libclang-cpp.so.14 -- wanted
check "libclang-cpp.so and libLLVM-14.so.1" libclang-cpp.so libLLVM-14.so.1 -- wanted
check "libclang-14.so.1 (runtime library)" libclang-14.so.1 -- not-wanted
check "libclang.so (development link)" libclang.so -- not-wanted
check "libclang.so.1" libclang.so.1 -- not-wanted
check "libclang-14.so" libclang-14.so -- not-wanted
check "libclang-cpp.so.14 beside libclang-14.so.1" libclang-cpp.so.14 libclang-14.so.1 -- not-wanted

[ "$fails" -eq 0 ] || { echo "$fails libclang detection case(s) failed"; exit 1; }
echo "libclang detection: all cases passed"
