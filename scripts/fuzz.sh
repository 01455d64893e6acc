#!/usr/bin/env bash
# cargo-fuzz (libFuzzer) runs of the fuzz/ targets. See fuzz/README.md.
#
#   scripts/fuzz.sh smoke            short run of every target (SMOKE_SECONDS each, default 20)
#   scripts/fuzz.sh long [seconds]   one target after another, [seconds] each (default 600),
#                                    corpora kept in fuzz/corpus/<target> (git-ignored)
#   scripts/fuzz.sh build            build only
#   scripts/fuzz.sh seeds DIR        write the seed corpora into DIR/<target>
#   FUZZ_TARGETS="fmi_abi model_description" scripts/fuzz.sh long 60   a subset
#
# Only the stable toolchain is assumed: cargo-fuzz passes nightly flags (-Zsanitizer,
# -Cpasses=sancov-module ...), which stable rustc accepts with RUSTC_BOOTSTRAP=1. The ASan
# runtime ships with stable rustc (librustc-stable_rt.asan.a), so the default AddressSanitizer
# build works; FUZZ_SANITIZER=none gives a plain coverage-guided build (faster, panics and
# aborts still caught, no memory-error detection). Builds go to their own target dir
# (FUZZ_TARGET_DIR, default ~/.cache/sahc-fuzz-target): the flags differ from the workspace's.
#
# Exit status: 0 when every target ran without a crash, 1 when one crashed (its input is
# under fuzz/artifacts/<target>/), 2 when the build failed or cargo-fuzz is missing.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FUZZ="$ROOT/fuzz"
MODE="${1:-smoke}"
TD="${FUZZ_TARGET_DIR:-$HOME/.cache/sahc-fuzz-target}"
SAN="${FUZZ_SANITIZER:-address}"
TRIPLE="$(rustc -vV | sed -n 's/^host: //p')"
BIN="$TD/$TRIPLE/release"
ALL_TARGETS="fmi_abi model_description system_structure resource_readers restored_state"
TARGETS="${FUZZ_TARGETS:-$ALL_TARGETS}"
export RUSTC_BOOTSTRAP=1
unset CARGO_TARGET_DIR
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-2}"

log() { echo "fuzz.sh: $*" >&2; }

ensure_cargo_fuzz() {
    if ! cargo fuzz --version >/dev/null 2>&1; then
        log "cargo-fuzz missing; installing it from crates.io (cargo install cargo-fuzz)"
        nice -n 10 cargo install cargo-fuzz --locked >&2 || { log "cannot install cargo-fuzz"; exit 2; }
    fi
}

# Build every target. The LSTM predictor is added (feature `lstm`) when it builds.
build() {
    ensure_cargo_fuzz
    local common=(-a -s "$SAN" --codegen-units 16 --target-dir "$TD")
    cd "$FUZZ"
    if nice -n 10 cargo fuzz build "${common[@]}" --features lstm >&2; then
        FEATURES=lstm
    else
        log "build with the predictor_lstm feature failed; building without it"
        nice -n 10 cargo fuzz build "${common[@]}" >&2 || { log "fuzz build failed"; exit 2; }
        FEATURES=none
    fi
    cd "$ROOT"
    log "built ($SAN sanitizer, features: $FEATURES) in $BIN"
}

# Seed corpora from committed files and generated model descriptions, into $1/<target>.
seeds() {
    local out="$1"
    mkdir -p "$out"/{fmi_abi,model_description,system_structure,resource_readers,restored_state,generated}
    # Generated modelDescription.xml of every FMU (and the fuzz LSTM weights): written by the
    # fmi_abi binary itself when SAHC_FUZZ_SEEDS is set.
    : >"$out/generated/empty"
    SAHC_FUZZ_SEEDS="$out/generated" "$BIN/fmi_abi" -runs=1 "$out/generated/empty" >/dev/null 2>&1 || true
    rm -f "$out/generated/empty"
    # Real serialised FMU states and a real checkpoint (raw and sealed): written by the
    # restored_state binary itself.
    : >"$out/restored_state/empty"
    SAHC_FUZZ_SEEDS="$out/restored_state" "$BIN/restored_state" -runs=1 "$out/restored_state/empty" >/dev/null 2>&1 || true
    rm -f "$out/restored_state/empty"
    python3 - "$ROOT" "$out" <<'PY'
import glob, io, os, random, re, sys, zipfile
root, out = sys.argv[1], sys.argv[2]
def put(target, name, data):
    with open(os.path.join(out, target, name), "wb") as f:
        f.write(data)
def rd(p):
    with open(p, "rb") as f:
        return f.read()
fx = os.path.join(root, "orchestrator/tests/fixtures")
ex = os.path.join(root, "examples/salvage")
gen = os.path.join(out, "generated")
# fmi_abi: a model selector byte, then deterministic pseudo-random call sequences.
rng = random.Random(7)
for m in range(8):
    for k in range(4):
        put("fmi_abi", f"m{m}_{k}", bytes([m]) + bytes(rng.randrange(256) for _ in range(64 + 64 * k)))
# model_description: generated descriptions + the C test FMU's hand-written one.
for p in glob.glob(os.path.join(gen, "*.xml")) + [os.path.join(fx, "ctest_modelDescription.xml")]:
    put("model_description", os.path.basename(p), rd(p))
# system_structure: first byte picks the reader (see fuzz_targets/system_structure.rs).
osp = [os.path.join(fx, "good_osp.xml"), os.path.join(fx, "bad_ratio_osp.xml"), os.path.join(ex, "OspSystemStructure.xml")]
for p in osp:
    put("system_structure", "osp_" + os.path.basename(p), b"\x00" + rd(p))
ssv = sorted(glob.glob(os.path.join(fx, "*.ssv")) + glob.glob(os.path.join(ex, "*.ssv")))
for i, p in enumerate(sorted(glob.glob(os.path.join(fx, "*.ssd")) + glob.glob(os.path.join(ex, "*.ssd")))):
    d = rd(p)
    s = rd(ssv[i % len(ssv)])
    d2 = re.sub(rb'source="[^"]*\.ssv"', b'source="p.ssv"', d)
    put("system_structure", "ssd_" + os.path.basename(p), b"\x01" + d2 + b"\x00" + s)
for p in ssv:
    put("system_structure", "ssv_" + os.path.basename(p), b"\x02" + rd(p))
def ssp(ssd, extra):
    b = io.BytesIO()
    with zipfile.ZipFile(b, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for n, d in extra:
            z.writestr(n, d)
    return b.getvalue()
put("system_structure", "ssp_good", b"\x03" + ssp(rd(os.path.join(fx, "good.ssd")), [("crane.ssv", rd(os.path.join(fx, "crane.ssv")))]))
put("system_structure", "ssp_salvage", b"\x04" + ssp(rd(os.path.join(ex, "SystemStructure.ssd")), [(os.path.basename(p), rd(p)) for p in glob.glob(os.path.join(ex, "*.ssv"))]))
put("system_structure", "ssp_broken", b"\x03" + rd(os.path.join(fx, "broken.ssp")))
sweep = b'''system = "OspSystemStructure.xml"
stop = 20.0
step = 0.005
algorithm = "gauss-seidel"
record = ["wreck.heave"]
record_every = 20
seed_variables = ["barge.seed"]
[set]
"barge.hs" = 3.0
[[case]]
name = "tp12_seed1"
seed = 1
set = { "barge.tp" = 12.0 }
[[case]]
name = "b"
'''
put("system_structure", "sweep_toml", b"\x05" + sweep)
put("system_structure", "sweep_json", b"\x05" + b' {"stop": 10.0, "set": {"barge.hs": 2}, "case": [{"name": "a", "seed": 3}, {"name": "b", "stop": 1e3}]}')
# resource_readers: 0 RAO table, 1 replayed series, 2 AR coefficients, 3 LSTM weights.
put("resource_readers", "rao", b"\x00" + rd(os.path.join(root, "fmus/barge_motion/resources/barge_rao.csv")))
put("resource_readers", "rao_period", b"\x00period_s,heave_amp_m_per_m,heave_phase_rad,pitch_amp_rad_per_m,pitch_phase_rad\n20,1,0,0.01,0\n10,0.8,0.3,0.02,1\n5,0.1,3.1,0.001,-3\n")
series = "time,heave,pitch,wave\n" + "".join(f"{0.1*k:.1f},{0.5*((k*7)%5-2)},{0.01*((k*3)%4-1)},{0.2*k}\n" for k in range(12))
put("resource_readers", "series", b"\x01" + series.encode())
put("resource_readers", "series_nowave", b"\x01time,heave,pitch\n0,0,0\n0.5,1,0.01\n1.0,0,0\n")
put("resource_readers", "ar", b"\x02" + rd(os.path.join(root, "fmus/predictor_ar/resources/ar_coefficients.json")))
for p in glob.glob(os.path.join(root, "fmus/predictor_lstm/resources/*.safetensors")) + glob.glob(os.path.join(gen, "*.safetensors")):
    d = rd(p)
    if len(d) < 1 << 20:
        put("resource_readers", "lstm_" + os.path.basename(p), b"\x03" + d)
PY
    # Inputs that once crashed (fuzz/regressions/<target>/, committed): replayed by every run.
    local t
    for t in $ALL_TARGETS; do
        if [ -d "$FUZZ/regressions/$t" ]; then
            cp "$FUZZ/regressions/$t"/* "$out/$t/" 2>/dev/null || true
        fi
    done
}

# Run one target for $2 seconds on corpus dir $3 (plus the seeds in $4). Prints one summary
# line "target seconds executions crashes" on stdout.
run_target() {
    local t="$1" secs="$2" corpus="$3" seed="$4"
    local dict="" maxlen=4096
    case "$t" in
        model_description | system_structure) dict="-dict=$FUZZ/dicts/xml.dict"; maxlen=32768 ;;
        resource_readers) dict="-dict=$FUZZ/dicts/readers.dict"; maxlen=16384 ;;
        restored_state) maxlen=65536 ;;
    esac
    mkdir -p "$corpus" "$FUZZ/artifacts/$t"
    local logf
    logf="$(mktemp "${TMPDIR:-/tmp}/sahc-fuzz-$t.XXXXXX")"
    local t0 rc=0
    t0=$(date +%s)
    # -timeout: one input may not run for more than 10 s; -rss_limit_mb: a 2 GiB ceiling.
    nice -n 10 "$BIN/$t" "$corpus" "$seed" $dict -max_total_time="$secs" -max_len="$maxlen" \
        -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$FUZZ/artifacts/$t/" >"$logf" 2>&1 || rc=$?
    local el=$(($(date +%s) - t0))
    local execs
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$logf" | tail -1)
    local crash=0
    if [ "$rc" -ne 0 ]; then
        crash=1
        log "$t CRASHED (exit $rc); last lines of its log ($logf):"
        tail -40 "$logf" >&2
    else
        rm -f "$logf"
    fi
    echo "$t ${el}s ${execs:-?} execs ${crash} crash"
    return "$rc"
}

case "$MODE" in
    build)
        build
        ;;
    seeds)
        [ -x "$BIN/fmi_abi" ] || build
        seeds "${2:?seeds DIR}"
        ;;
    smoke | long)
        build
        if [ "$MODE" = smoke ]; then
            SECS="${SMOKE_SECONDS:-20}"
        else
            SECS="${2:-600}"
        fi
        WORK="$(mktemp -d "${TMPDIR:-/tmp}/sahc-fuzz.XXXXXX")"
        trap 'rm -rf "$WORK"' EXIT
        seeds "$WORK/seeds"
        failed=0
        for t in $TARGETS; do
            if [ "$MODE" = smoke ]; then
                corpus="$WORK/corpus/$t"
            else
                corpus="$FUZZ/corpus/$t"
            fi
            run_target "$t" "$SECS" "$corpus" "$WORK/seeds/$t" || failed=1
        done
        if [ "$failed" -ne 0 ]; then
            log "a target crashed; inputs under fuzz/artifacts/ (reproduce: $BIN/<target> <file>)"
            exit 1
        fi
        ;;
    *)
        echo "usage: scripts/fuzz.sh smoke | long [seconds] | build | seeds DIR" >&2
        exit 2
        ;;
esac
