#!/usr/bin/env bash
# The main job (README's first command). For now: package every FMU and run each one for its
# default experiment with fmpy, printing the final value of every output. The reproduction of
# the paper's experiments replaces the body below; keep this a thin script.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$REPO"

ensure_system_packages
ensure_venv
log "cargo xtask package"
cargo xtask package
FMU_DIR="$(target_dir)/fmu"
log "demonstration: each FMU alone, default experiment (fmpy, Co-Simulation)"
"$VENV/bin/python" - "$FMU_DIR" <<'PY'
import glob, os, sys
from fmpy import read_model_description, simulate_fmu
for path in sorted(glob.glob(os.path.join(sys.argv[1], "*.fmu"))):
    md = read_model_description(path)
    de = md.defaultExperiment
    t0 = float(de.startTime) if de and de.startTime is not None else 0.0
    t1 = float(de.stopTime) if de and de.stopTime is not None else t0 + 1.0
    h = float(de.stepSize) if de and de.stepSize is not None else 0.01
    t1 = min(t1, t0 + 2000 * h)
    res = simulate_fmu(path, fmi_type="CoSimulation", start_time=t0, stop_time=t1, output_interval=h)
    print(f"\n{md.modelName} ({os.path.basename(path)}): {len(res)} rows, t = {t0} .. {res['time'][-1]:g} s")
    units = {v.name: (v.unit or "") for v in md.modelVariables}
    for name in res.dtype.names[1:]:
        print(f"  {name:40s} = {res[name][-1]: .6g} {units.get(name, '')}")
PY
