"""The salvage system in libcosim (libcosimpy) and in `sahc-master run --algorithm jacobi`:
same OSP file, same FMUs, same base step; compare the recorded series.

Usage:
    libcosim_salvage.py <fmu-dir> <sahc-master> [--stop 120] [--settle 60]
        [--predictor predictor_kalman] [--rtol 1e-9] [--loop-rtol 5e-3] [--keep DIR]

<fmu-dir> holds the packaged FMUs (`cargo xtask package`), <sahc-master> is the master's
binary. The system is examples/salvage/OspSystemStructure.xml (sensor and predictor at 0.1 s,
barge, nine SAHC cylinders, slings and wreck at the 0.005 s base step) with the predictor's
FMU swapped by `--predictor` (default predictor_kalman, as predictor_kalman.ssd does; the
predictor must have a model for the noisy, Eq. 21 filtered chain the file declares). The file is copied into a temporary directory
with the FMUs under resources/ (its sources are relative), and both programs read that copy.
Every base step is sampled.

libcosim's fixed-step algorithm is Jacobi: every simulator steps from t_n with the inputs
transferred after the previous step, a fed-through output reaches its receiver one macro step
later, and a decimated simulator's outputs are transferred after the base step that ends its
own step. The master's Jacobi follows the same convention (orchestrator/src/algorithm/mod.rs).

Criteria:
  * feed-forward chain (barge -> sensor (0.1 s) -> predictor (0.1 s)), over the whole run:
    max abs difference <= rtol * max |x| (rounding only; this checks the multi-rate timing);
  * mechanical loop (sahc_i, slings, wreck), over [settle, stop]: <= loop-rtol * max |x| and
    <= 1/5 of Gauss-Seidel's difference from libcosim (so the test still tells the two
    exchange conventions apart).
    The two importers start the loop from different inputs: the libcosim build in libcosimpy
    0.0.6 hands the slings' *start* outputs (sling tension 5.61 MN, force 0) to the cylinders
    and the wreck for the first step, where the master transfers the values the slings compute
    after initialization (6.53 MN); the difference is a damped initial transient (in the
    reference run it falls from 2e-3 to 2e-5 of the amplitude between the first 10 s and
    60-120 s), whereas Gauss-Seidel, run for contrast, stays at ~1e-2 of the amplitude.
    With the ridge-regularised AR predictor the cylinders compensate instead of sitting on their
    valve limits, the loop is less damped and the transient decays more slowly (measured: wreck
    heave 1.55e-3 of the amplitude over 60-120 s, 1.24e-4 over 200-300 s; Gauss-Seidel 4.7e-2
    and 5.1e-2), hence loop-rtol 5e-3 on the default 120 s run.
Prints a table (variable, window, max |x|, max abs diff, relative, Gauss-Seidel's relative)
and exits 1 if a criterion fails, 2 on a usage or setup error. No network, no pytest.
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
OSP = os.path.join(ROOT, "examples", "salvage", "OspSystemStructure.xml")

# (instance, variable) compared: outputs of every FMU; the first FEED_FORWARD are the
# measurement chain, the rest the mechanical loop
FEED_FORWARD = 5
VARIABLES = [
    ("barge", "heave"),
    ("barge", "pitch"),
    ("sensor", "heave_filtered"),
    ("predictor", "heave_pred"),
    ("predictor", "pitch_pred"),
    ("sahc_1", "x_c"),
    ("sahc_5", "x_c"),
    ("sahc_9", "x_c"),
    ("slings", "sling[1].tension"),
    ("slings", "sling[9].tension"),
    ("slings", "force"),
    ("slings", "moment"),
    ("wreck", "heave"),
    ("wreck", "pitch"),
]


def opt(args, name, default):
    if name in args:
        i = args.index(name)
        if i + 1 < len(args):
            return args[i + 1]
    return default


def prepare(work, fmu_dir, predictor):
    """Copy the OSP file into `work` (predictor swapped) with resources/<id>.fmu links."""
    with open(OSP, encoding="utf-8") as f:
        text = f.read()
    if predictor != "predictor_lstm":
        text = text.replace("resources/predictor_lstm.fmu", f"resources/{predictor}.fmu")
    res = os.path.join(work, "resources")
    os.makedirs(res)
    for ident in ("barge_motion", "sensor_filter", predictor, "sahc_cylinder", "sling_set", "wreck_dynamics"):
        src = os.path.join(fmu_dir, f"{ident}.fmu")
        if not os.path.isfile(src):
            raise FileNotFoundError(f"{src}: not packaged (run `cargo xtask package`)")
        shutil.copy(src, os.path.join(res, f"{ident}.fmu"))
    path = os.path.join(work, "OspSystemStructure.xml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def run_libcosim(osp, stop, every):
    """Rows (step, time, values...) every `every` base steps, from t0 to `stop`."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(osp_path=osp)
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    slaves = {s.name.decode(): s.index for s in ex.slave_infos()}
    cols = []
    for inst, var in VARIABLES:
        if inst not in slaves:
            raise KeyError(f"libcosim: no simulator {inst}")
        refs = {v.name.decode(): v.reference for v in ex.slave_variables(slaves[inst])}
        if var not in refs:
            raise KeyError(f"libcosim: {inst} has no variable {var}")
        cols.append((slaves[inst], refs[var]))
    base_ns = 5_000_000  # BaseStepSize 0.005 s of the OSP file
    n_end = int(round(stop / 0.005))
    rows = []

    def sample(n):
        vals = [obs.last_real_values(slave_index=s, variable_references=[r])[0] for s, r in cols]
        rows.append((n, ex.status().current_time * 1e-9, vals))

    t0 = time.perf_counter()
    n = 0
    while n < n_end:
        k = min(every, n_end - n)
        if not ex.step(step_count=k):
            raise RuntimeError(f"libcosim: step {n} failed: {get_last_error_message()}")
        n += k
        if ex.status().current_time != n * base_ns:
            raise RuntimeError(f"libcosim: time {ex.status().current_time} ns after {n} steps")
        sample(n)
    return rows, time.perf_counter() - t0


def run_master(master, osp, stop, every, out, algorithm):
    rec = ",".join(f"{i}.{v}" for i, v in VARIABLES)
    cmd = [master, "run", osp, "--algorithm", algorithm, "--stop", repr(stop), "--record", rec,
           "--record-every", str(every), "--quiet", "--output", out]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"sahc-master exited {p.returncode}: {p.stderr.strip()}")
    with open(out, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        want = ["time"] + [f"{i}.{v}" for i, v in VARIABLES]
        if head != want:
            raise RuntimeError(f"master CSV header {head}, expected {want}")
        rows = [[float(x) for x in line] for line in r]
    return rows, wall


def compare(lc, ms, j, t_from):
    """(max |x| of libcosim, max abs diff) for variable j over libcosim samples t >= t_from."""
    scale, diff = 0.0, 0.0
    for n, t, v in lc:
        if t < t_from - 1e-9:
            continue
        m = ms.get(n)
        if m is None:
            return scale, math.inf
        scale = max(scale, abs(v[j]))
        d = abs(m[j] - v[j])
        diff = max(diff, d if math.isfinite(d) else math.inf)
    return scale, diff


def main():
    args = sys.argv[1:]
    if len(args) < 2 or args[0].startswith("-"):
        print(__doc__)
        return 2
    fmu_dir, master = args[0], args[1]
    stop = float(opt(args, "--stop", "120"))
    settle = float(opt(args, "--settle", "60"))
    predictor = opt(args, "--predictor", "predictor_kalman")
    rtol = float(opt(args, "--rtol", "1e-9"))
    loop_rtol = float(opt(args, "--loop-rtol", "5e-3"))
    keep = opt(args, "--keep", None)
    if not 0 <= settle < stop:
        print(f"libcosim_salvage: --settle {settle} must lie in [0, stop = {stop})")
        return 2
    work = tempfile.mkdtemp(prefix="libcosim-salvage-")
    try:
        try:
            osp = prepare(work, fmu_dir, predictor)
        except (OSError, FileNotFoundError) as e:
            print(f"libcosim_salvage: {e}")
            return 2
        try:
            lc, lc_wall = run_libcosim(osp, stop, 1)
            ms, ms_wall = run_master(master, osp, stop, 1, os.path.join(work, "master.csv"), "jacobi")
            gs, _ = run_master(master, osp, stop, 1, os.path.join(work, "gs.csv"), "gauss-seidel")
        except (AssertionError, KeyError, RuntimeError, OSError) as e:
            print(f"FAIL libcosim_salvage: {e}")
            return 1
        ms_by = {int(round(r[0] / 0.005)): r[1:] for r in ms}
        gs_by = {int(round(r[0] / 0.005)): r[1:] for r in gs}
        print(f"salvage OSP ({predictor}), base step 0.005 s, 0..{stop:g} s, {len(lc)} samples: "
              f"libcosim {lc_wall:.1f} s wall, sahc-master (Jacobi) {ms_wall:.1f} s wall")
        print(f"{'variable':26} {'window [s]':>12} {'max |x|':>11} {'max abs diff':>13} "
              f"{'relative':>9} {'bound':>7} {'G-S rel.':>9}")
        failed = 0
        for j, (inst, var) in enumerate(VARIABLES):
            t_from, bound = (0.0, rtol) if j < FEED_FORWARD else (settle, loop_rtol)
            scale, diff = compare(lc, ms_by, j, t_from)
            gscale, gdiff = compare(lc, gs_by, j, t_from)
            rel = diff / scale if scale > 0 else diff
            grel = gdiff / gscale if gscale > 0 else gdiff
            bad = not (diff <= bound * max(scale, 1e-300))
            if j >= FEED_FORWARD:
                bad = bad or not (rel <= 0.2 * grel)
            failed += bad
            window = f"{t_from:g}-{stop:g}"
            print(f"{'FAIL ' if bad else ''}{inst + '.' + var:26} {window:>12} {scale:11.5g} "
                  f"{diff:13.3e} {rel:9.2e} {bound:7.0e} {grel:9.2e}")
        print(f"libcosim_salvage: {len(VARIABLES) - failed}/{len(VARIABLES)} variables agree "
              f"(feed-forward rtol {rtol:g} over the run, loop rtol {loop_rtol:g} after {settle:g} s)")
        return 1 if failed else 0
    finally:
        if keep:
            shutil.copytree(work, keep, dirs_exist_ok=True)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
