#!/usr/bin/env python3
"""Third-party FMUs in the master, compared with fmpy and libcosim.

Builds the pythonfmu FMUs of tests/thirdparty/models (tests/thirdparty/build.sh) -- FMUs this
project did not write: pythonfmu's C++ FMI layer, binaries from the PyPI wheel -- and runs

  1. spring_alone.ssd  (SpringDamper, parameters set by the .ssd, free response)
  2. sine_spring.ssd   (SineSource -> SpringDamper.force), master Jacobi and Gauss-Seidel
  3. faulty.ssd        (FaultyGain returns fmi2Discard and asks to terminate / raises -> fmi2Fatal at step 50)
  4. sine_spring.ssd   checkpoint at 4 s and restart: bit-identical to the straight run

through `sahc-master run`, and the same FMUs with the same step through fmpy.simulate_fmu and a
libcosim execution (libcosimpy). It prints the max abs difference per variable and exits 1 when
one is above the tolerance (1e-9) or the fault runs do not stop with a named error and intact
results.

Exchange conventions (documented in docs/HARDENING.md):
  * master Jacobi = libcosim (every slave steps from t_n with the outputs of t_n);
  * master Gauss-Seidel feeds the source's output of t_{n+1} to the spring's step t_n -> t_{n+1}
    (source steps first); reproduced in fmpy by shifting the input table one step;
  * fmpy passes doStep(t_n, t_{n+1} - t_n) with t_n = n*h rounded, so its step sizes differ
    from h in the last bits; libcosim passes integer-nanosecond times converted to seconds.

The pythonfmu binary does not link libpython: its Py* symbols must already be global in the
host. Python hosts (fmpy, libcosimpy) have them; the master gets them with
LD_PRELOAD=<libpython3.X.so> (and PYTHONHOME = this interpreter's base prefix).

Usage: check_thirdparty.py --master target/release/sahc-master [--work DIR] [--keep]
"""
import argparse
import csv
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
TP = os.path.join(REPO, "tests", "thirdparty")
TOL = 1e-9
H = 0.01
STOP = 10.0


def libpython():
    """Path of the shared libpython of this interpreter (the one the FMUs' code runs on)."""
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    ld = sysconfig.get_config_var("LDLIBRARY") or ""
    ver = sysconfig.get_config_var("VERSION") or "%d.%d" % sys.version_info[:2]
    cands = []
    if ld.endswith(".so") or ".so." in ld:
        cands.append(os.path.join(libdir, ld))
    multiarch = sysconfig.get_config_var("MULTIARCH") or "x86_64-linux-gnu"
    for d in (libdir, os.path.join("/usr/lib", multiarch), "/usr/lib", "/usr/local/lib"):
        cands += sorted(glob.glob(os.path.join(d, f"libpython{ver}*.so*")))
    for c in cands:
        if os.path.isfile(c):
            return c
    sys.exit(f"check_thirdparty: no shared libpython{ver} found (looked in {cands}); "
             "install libpython3-dev or a --enable-shared Python")


def master_env(fmu_dir):
    env = dict(os.environ)
    env["LD_PRELOAD"] = libpython()
    env["PYTHONHOME"] = sys.base_prefix
    env["SAHC_FMU_DIR"] = fmu_dir
    return env


def run_master(args, fmu_dir, ssd, out, extra=()):
    cmd = [args.master, "run", os.path.join(TP, "systems", ssd), "--output", out, "--quiet", *extra]
    p = subprocess.run(cmd, env=master_env(fmu_dir), capture_output=True, text=True, timeout=300)
    return p.returncode, p.stderr


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float).reshape(-1, len(head))
    return {h: data[:, i] for i, h in enumerate(head)}, rows


def fmpy_run(fmu, start_values=None, inputs=None, stop=STOP):
    import fmpy
    r = fmpy.simulate_fmu(fmu, start_time=0.0, stop_time=stop, step_size=H, output_interval=H,
                          start_values=start_values or {}, input=inputs, fmi_type="CoSimulation")
    return {n: np.asarray(r[n], dtype=float) for n in r.dtype.names}


def libcosim_run(slaves, connections, observe, stop=STOP):
    """slaves: [(name, fmu, {var: value})]; connections: [(from, var, to, var)];
    observe: [(instance, var)] -> {"inst.var": values at t = h, 2h, ..., stop} (index 0 = t 0 is NaN)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    step_ns = int(round(H * 1e9))
    n = int(round(stop / H))
    ex = CosimExecution.from_step_size(step_size=step_ns)
    idx, vrs = {}, {}
    for name, fmu, values in slaves:
        i = ex.add_local_slave(CosimLocalSlave(fmu_path=os.path.abspath(fmu), instance_name=name))
        if i < 0:
            raise RuntimeError(f"libcosim: add {name}: {get_last_error_message()}")
        idx[name] = i
        vrs[name] = {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(i)}
        for var, val in values.items():
            ref, ty = vrs[name][var]
            if ty == CosimVariableType.INTEGER.value:
                ex.integer_initial_value(i, ref, int(val))
            else:
                ex.real_initial_value(i, ref, float(val))
    for a, av, b, bv in connections:
        if ex.connect_real_variables(idx[a], vrs[a][av][0], idx[b], vrs[b][bv][0]) < 0:
            raise RuntimeError(f"libcosim: connect {a}.{av} -> {b}.{bv}: {get_last_error_message()}")
    obs = CosimObserver.create_time_series(buffer_size=n + 10)
    ex.add_observer(obs)
    for inst, var in observe:
        obs.start_time_series(idx[inst], vrs[inst][var][0], CosimVariableType.REAL)
    if not ex.simulate_until(target_time=n * step_ns):
        raise RuntimeError(f"libcosim: simulate_until failed: {get_last_error_message()}")
    out = {}
    for inst, var in observe:
        # from step 1: libcosimpy 0.0.6 trims its sample arrays by counting step numbers equal to
        # 0, so a read from step 0 loses the last sample. Step 0 (the initial values) is left NaN
        # and not compared.
        times, steps, vals = obs.time_series_real_samples(idx[inst], vrs[inst][var][0], from_step=1,
                                                          sample_count=n)
        t = np.asarray(times, dtype=np.int64)
        v = np.asarray(vals, dtype=float)
        full = np.full(n + 1, np.nan)  # index k = t k*h
        k = np.rint(t / step_ns).astype(int)
        ok = (k >= 0) & (k <= n)
        full[k[ok]] = v[ok]
        out[f"{inst}.{var}"] = full
    return out


class Report:
    def __init__(self):
        self.lines, self.failed, self.table = [], [], []

    def compare(self, case, what, a, b, tol=TOL):
        a, b = np.asarray(a, float), np.asarray(b, float)
        if a.shape != b.shape:
            self.failed.append(f"{case}: {what}: {a.shape[0]} vs {b.shape[0]} samples")
            print(f"FAIL {case}: {what}: length {a.shape} vs {b.shape}")
            return
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            self.failed.append(f"{case}: {what}: non-finite values")
            print(f"FAIL {case}: {what}: non-finite values")
            return
        d = float(np.max(np.abs(a - b))) if a.size else 0.0
        ok = d <= tol
        self.table.append((case, what, d, tol if tol is not None else float("nan"), ok))
        print(f"{'ok  ' if ok else 'FAIL'} {case}: {what}: max |diff| = {d:.3e} (tol {tol:g})")
        if not ok:
            self.failed.append(f"{case}: {what}: max |diff| {d:.3e} > {tol:g}")

    def check(self, case, cond, msg):
        print(f"{'ok  ' if cond else 'FAIL'} {case}: {msg}")
        if not cond:
            self.failed.append(f"{case}: {msg}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--master", required=True, help="sahc-master binary")
    ap.add_argument("--work", help="work directory (default: a temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--json", help="write the comparison table as JSON here")
    args = ap.parse_args()
    args.master = os.path.abspath(args.master)
    if not os.access(args.master, os.X_OK):
        sys.exit(f"check_thirdparty: {args.master}: not an executable (build the orchestrator first)")
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.ERROR)

    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="sahc-thirdparty-")
    os.makedirs(work, exist_ok=True)
    fmu_dir = os.path.join(work, "fmu")
    subprocess.run(["bash", os.path.join(TP, "build.sh"), fmu_dir, sys.executable], check=True)
    spring = os.path.join(fmu_dir, "SpringDamper.fmu")
    source = os.path.join(fmu_dir, "SineSource.fmu")
    print(f"libpython for the master: {libpython()} (LD_PRELOAD), PYTHONHOME={sys.base_prefix}")
    rep = Report()
    n = int(round(STOP / H))

    # 1. one FMU with parameters ---------------------------------------------------------------
    case = "spring_alone"
    pars = {"stiffness": 80.0, "damping": 2.5, "x0": 0.1, "v0": 0.3, "n_sub": 8}
    out = os.path.join(work, "spring_alone.csv")
    rc, err = run_master(args, fmu_dir, "spring_alone.ssd", out)
    rep.check(case, rc == 0, f"sahc-master exit {rc} {err.strip()[-300:]}")
    if rc == 0:
        m, _ = read_csv(out)
        f = fmpy_run(spring, pars)
        c = libcosim_run([("spring", spring, pars)], [], [("spring", v) for v in ("x", "v", "energy")])
        rep.check(case, len(m["time"]) == n + 1, f"{len(m['time'])} rows, {n + 1} expected")
        for v in ("x", "v", "energy"):
            rep.compare(case, f"master vs fmpy spring.{v}", m[f"spring.{v}"], f[v])
            rep.compare(case, f"master vs libcosim spring.{v}", m[f"spring.{v}"][1:], c[f"spring.{v}"][1:])

    # 2. two FMUs coupled ------------------------------------------------------------------------
    spars = {"amplitude": 30.0, "frequency": 1.1}
    kpars = {"stiffness": 80.0, "damping": 2.5}
    fs = fmpy_run(source, spars)
    y = fs["y"]
    t = fs["time"]
    lc = libcosim_run([("source", source, spars), ("spring", spring, kpars)],
                      [("source", "y", "spring", "force")],
                      [("source", "y"), ("source", "y_rate"), ("spring", "x"), ("spring", "v")])
    results = {}
    for alg in ("jacobi", "gauss-seidel"):
        case = f"sine_spring[{alg}]"
        out = os.path.join(work, f"sine_spring_{alg}.csv")
        rc, err = run_master(args, fmu_dir, "sine_spring.ssd", out, ["--algorithm", alg])
        rep.check(case, rc == 0, f"sahc-master exit {rc} {err.strip()[-300:]}")
        if rc != 0:
            continue
        m, _ = read_csv(out)
        results[alg] = m
        rep.compare(case, "master vs fmpy source.y", m["source.y"], y)
        rep.compare(case, "master vs libcosim source.y", m["source.y"][1:], lc["source.y"][1:])
        # fmpy: the spring alone with force(t_n) = the value the master's algorithm feeds to
        # the step t_n -> t_n+1: y(t_n) (Jacobi) or y(t_n+1) (Gauss-Seidel, source first).
        fy = y if alg == "jacobi" else np.append(y[1:], y[-1])
        sig = np.array(list(zip(t, fy)), dtype=[("time", np.float64), ("force", np.float64)])
        fsp = fmpy_run(spring, kpars, inputs=sig)
        for v in ("x", "v"):
            rep.compare(case, f"master vs fmpy(force table) spring.{v}", m[f"spring.{v}"], fsp[v])
        if alg == "jacobi":
            for v in ("x", "v"):
                rep.compare(case, f"master vs libcosim spring.{v}", m[f"spring.{v}"][1:], lc[f"spring.{v}"][1:])
    if len(results) == 2:
        d = float(np.max(np.abs(results["jacobi"]["spring.x"] - results["gauss-seidel"]["spring.x"])))
        amp = float(np.max(np.abs(results["jacobi"]["spring.x"])))
        print(f"info sine_spring: Gauss-Seidel vs Jacobi (= libcosim) spring.x: max |diff| = {d:.3e} m "
              f"(amplitude {amp:.3e} m): the one-step input shift, O(h)")
        rep.table.append(("sine_spring", "master GS vs master Jacobi/libcosim spring.x (convention)",
                          d, None, True))
        rep.check("sine_spring", d > 1e-6,
                  "Gauss-Seidel differs from Jacobi (exchange convention; reproduced above by fmpy "
                  "with the force table shifted one step)")

    # 3. faults --------------------------------------------------------------------------------
    ref_out = os.path.join(work, "faulty_ok.csv")
    rc, err = run_master(args, fmu_dir, "faulty.ssd", ref_out, ["--set", "gain.fail_at_step=0"])
    rep.check("faulty[none]", rc == 0, f"run without fault: exit {rc} {err.strip()[-200:]}")
    ref_rows = read_csv(ref_out)[1] if rc == 0 else []
    # fmi2Discard: pythonfmu answers fmi2GetBooleanStatus(fmi2Terminated) with true, so the
    # master ends the run there (exit 0, the step recorded, named in the summary and stats.json);
    # Fatal stays a simulation failure (exit 3, rows up to the failing step kept).
    for kind, status in ((1, "fmi2Discard"), (2, "Fatal")):
        case = f"faulty[{status}]"
        ended = kind == 1
        out = os.path.join(work, f"faulty_{kind}.csv")
        rc, err = run_master(args, fmu_dir, "faulty.ssd", out,
                             ["--set", "gain.fail_at_step=50", "--set", f"gain.fail_kind={kind}"])
        if ended:
            rep.check(case, rc == 0, f"exit code {rc} (0 = ended by the model expected)")
            rep.check(case, "terminated by the model: gain at t = 0.49 s" in err,
                      f"summary names instance and time: {err.strip().splitlines()[-1] if err.strip() else ''!r}")
        else:
            rep.check(case, rc == 3, f"exit code {rc} (3 = simulation failure expected)")
            rep.check(case, "gain" in err and status in err and "t = 0.49 s" in err,
                      f"error names instance, status and time: {err.strip().splitlines()[0] if err.strip() else ''!r}")
        if os.path.exists(out):
            m, rows = read_csv(out)
            want = 51 if ended else 50
            rep.check(case, len(rows) == 1 + want, f"{len(rows) - 1} data rows kept ({want} expected)")
            rep.check(case, all(np.all(np.isfinite(v)) for v in m.values()), "kept rows are finite")
            rep.check(case, rows[:51] == ref_rows[:51], "rows up to the failing step equal the run without fault")
        else:
            rep.check(case, False, f"{out}: no result file")
        stats = out + ".stats.json"
        if os.path.exists(stats):
            s = json.load(open(stats))
            if ended:
                t = s.get("terminated_by_model") or {}
                rep.check(case, t.get("instance") == "gain", f"stats.json terminated_by_model: {t!r}")
            else:
                rep.check(case, bool(s.get("error")) and "gain" in s["error"], f"stats.json error: {str(s.get('error'))[:90]!r}")
        else:
            rep.check(case, False, f"{stats}: missing")
        left = [x for x in os.listdir(work) if x.endswith(".tmp")]
        rep.check(case, not left, f"no temporary files left ({left})")

    # 4. checkpoint/restart through pythonfmu's serialized state ----------------------------------
    case = "sine_spring[checkpoint]"
    full = os.path.join(work, "sine_spring_jacobi.csv")
    ck = os.path.join(work, "ck.bin")
    a = os.path.join(work, "ck_first.csv")
    b = os.path.join(work, "ck_restart.csv")
    rc1, e1 = run_master(args, fmu_dir, "sine_spring.ssd", a,
                         ["--algorithm", "jacobi", "--checkpoint-at", "4", "--checkpoint-file", ck, "--stop", "4"])
    rc2, e2 = run_master(args, fmu_dir, "sine_spring.ssd", b, ["--algorithm", "jacobi", "--restart", ck])
    rep.check(case, rc1 == 0 and rc2 == 0, f"exit {rc1}/{rc2} {(e1 + e2).strip()[-300:]}")
    if rc1 == 0 and rc2 == 0 and os.path.exists(full):
        rows_full = read_csv(full)[1]
        rows_b = read_csv(b)[1]
        rep.check(case, rows_b[1:] == rows_full[len(rows_full) - len(rows_b) + 1:],
                  f"restarted run's {len(rows_b) - 1} rows bit-identical to the straight run's last rows")

    print()
    if args.json:
        with open(args.json, "w") as fh:
            json.dump([dict(case=c, what=w, max_abs_diff=d, tol=tl, ok=o) for c, w, d, tl, o in rep.table], fh, indent=1)
    if not args.keep and not args.work:
        shutil.rmtree(work, ignore_errors=True)
    if rep.failed:
        print(f"check_thirdparty: {len(rep.failed)} failed:\n  " + "\n  ".join(rep.failed))
        return 1
    print(f"check_thirdparty: {len(rep.table)} comparisons ok (SpringDamper, SineSource, FaultyGain from pythonfmu)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
