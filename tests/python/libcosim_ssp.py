"""The packed `.ssp` in libcosim (libcosimpy) and in `sahc-master run --algorithm jacobi`.

Usage:
    libcosim_ssp.py <fmu-dir> <sahc-master> [--stop 60] [--keep DIR] [--only oracle|multirate]
    libcosim_ssp.py <fmu-dir> <sahc-master> --conventions [--stop 200] [--steps 0.005,0.001]

`--conventions` measures instead of checking: oracle.ssp at each base step, libcosim against
sahc-master Jacobi (libcosim's and its own initial transfer), Gauss-Seidel and strong coupling:
wreck.heave at the stop time and max |diff| / max |x| over the run (the table of exchange
conventions in orchestrator/README.md).

<fmu-dir> holds the packaged FMUs (`cargo xtask package`), <sahc-master> is the master's
binary. `sahc-master pack` packs examples/salvage/oracle.ssd (single rate: barge, nine SAHC
cylinders, slings, wreck at 0.005 s) and predictor_kalman.ssd (multi-rate: sensor and Kalman predictor
every 20 base steps) into .ssp archives in a temporary directory; both programs read the same
archive. Checks, in this order:

1. Schema: the packed SystemStructure.ssd of each archive is valid against the SSP 1.0 schema
   (orchestrator/schema/ssp1.0, Python `xmlschema`); a copy with an element the schema does not
   allow must be refused (the validator is live).
2. Parameters: libcosim reads every value the packed file binds on each component (e.g.
   `sahc_i.x_position`, -40 ... 40 m from cylinders.ssv), read back through a last-value
   observer, and gets what sahc-master records for the same variables; `x_position` is also
   compared with cylinders.ssv itself. Exact equality.
3. Series: every output of every instance, at every base step, libcosim's last-value observer
   (sampled after each `step`) against the row sahc-master records after the same step (its
   exchange buffer), over 0 .. stop, max |diff| <= 1e-12 * max |x| per output, on both systems.
   sahc-master runs Jacobi with `--init-transfer initialization-mode`, libcosim's initial
   transfer: libcosim 0.11 transfers values in Initialization Mode, before
   `fmi2ExitInitializationMode`, reads the outputs once after it and steps the first macro step
   with those; an FMU computes them from the inputs it got in Initialization Mode, where the
   barge still gives its start values (its outputs exist only after initialization), so the
   slings hand their static tension to the cylinders and the wreck for the first step.
   sahc-master's default settles the initialized outputs first (the slings then give
   6.53 MN instead of 5.61 MN); that run is reported beside (first differing time, largest
   relative difference), not bounded. What remains is rounding: libcosim counts time in
   integer nanoseconds, the master as t0 + n*h, so the barge's wave is evaluated at times
   one ulp apart.
   Multi-rate (predictor_kalman.ssp, sensor and predictor every 20 base steps): the samples between
   the decimated steps (n % 20 != 0) are listed apart. libcosim transfers a decimated
   simulator's outputs, and updates its observer's values, in the base step where its step ends;
   sahc-master publishes them there too (zero-order hold between). libcosim's lcm rule
   (between two different decimations it transfers every lcm(d_from, d_to) base steps) makes no
   difference here: every connection joins d = 1 and d = 20 or two d = 20 simulators, where lcm
   is the receiver's own step, which is the master's rule too.
Prints a table per system and exits 1 if a check fails, 2 on a usage or setup error.
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SALVAGE = os.path.join(ROOT, "examples", "salvage")
SCHEMA = os.path.join(ROOT, "orchestrator", "schema", "ssp1.0", "SystemStructureDescription.xsd")
H = 0.005
RTOL = 1e-12
SYSTEMS = {
    "oracle": ("oracle.ssd", 1),  # (source, decimation of the slowest simulator)
    "multirate": ("predictor_kalman.ssd", 20),
}


def opt(args, name, default):
    if name in args:
        i = args.index(name)
        if i + 1 < len(args):
            return args[i + 1]
    return default


def pack(master, fmu_dir, ssd, out):
    p = subprocess.run([master, "pack", ssd, "--fmu-dir", fmu_dir, "--output", out],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"sahc-master pack {ssd} exited {p.returncode}: {p.stderr.strip()}")


def packed_ssd(ssp):
    with zipfile.ZipFile(ssp) as z:
        return z.read("SystemStructure.ssd").decode("utf-8")


def check_schema(ssp):
    """(ok, message): the packed .ssd valid, a broken copy refused."""
    import xmlschema

    schema = xmlschema.XMLSchema(SCHEMA)
    text = packed_ssd(ssp)
    errors = [str(e).splitlines()[0] for e in schema.iter_errors(text)]
    if errors:
        return False, f"{len(errors)} schema errors, first: {errors[0]}"
    broken = text.replace("<ssd:Elements>", "<ssd:Elements><ssd:NoSuchElement/>", 1)
    if broken == text or schema.is_valid(broken):
        return False, "a copy with <ssd:NoSuchElement/> in <ssd:Elements> passed the schema"
    return True, "valid against SSP 1.0 SystemStructureDescription.xsd (a broken copy is refused)"


def component_parameters(ssp):
    """{(instance, variable): (type, value text)} bound on components in the packed .ssd."""
    import xml.etree.ElementTree as ET

    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    root = ET.fromstring(packed_ssd(ssp))
    out = {}
    for comp in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ns):
        for p in comp.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                               "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", ns):
            (v,) = list(p)
            out[(comp.get("name"), p.get("name"))] = (v.tag.split("}")[1], v.get("value"))
    return out


class Libcosim:
    """An execution from an .ssp with a last-value observer."""

    def __init__(self, ssp):
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver

        log_output_level(CosimLogLevel.ERROR)
        self.ex = CosimExecution.from_ssp_file(ssp_path=ssp)
        self.obs = CosimObserver.create_last_value()
        self.ex.add_observer(observer=self.obs)
        self.slaves = {s.name.decode(): s.index for s in self.ex.slave_infos()}
        self.vars = {}
        for name, idx in self.slaves.items():
            for v in self.ex.slave_variables(idx):
                self.vars[(name, v.name.decode())] = (idx, v.reference, v.type, v.causality)

    def step(self, n=1):
        from libcosimpy._internal import get_last_error_message

        if not self.ex.step(step_count=n):
            raise RuntimeError(f"libcosim: step failed: {get_last_error_message()}")

    def read(self, keys):
        """Values of (instance, variable) keys, grouped per simulator and type."""
        groups = {}
        for k, key in enumerate(keys):
            idx, ref, ty, _ = self.vars[key]
            groups.setdefault((idx, ty), []).append((k, ref))
        out = [None] * len(keys)
        for (idx, ty), items in groups.items():
            refs = [r for _, r in items]
            if ty == 0:
                vals = self.obs.last_real_values(slave_index=idx, variable_references=refs)
            elif ty == 1:
                vals = self.obs.last_integer_values(slave_index=idx, variable_references=refs)
            elif ty == 3:
                vals = self.obs.last_boolean_values(slave_index=idx, variable_references=refs)
            else:
                raise KeyError(f"simulator {idx}: String variables are not compared")
            for (k, _), v in zip(items, vals):
                out[k] = float(v)
        return out

    def time_ns(self):
        return self.ex.status().current_time


def run_master(master, ssp, stop, out, record=None, init="initialization-mode"):
    cmd = [master, "run", ssp, "--algorithm", "jacobi", "--stop", repr(stop), "--quiet",
           "--init-transfer", init, "--output", out]
    if record:
        cmd += ["--record", ",".join(f"{i}.{v}" for i, v in record)]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"sahc-master exited {p.returncode}: {p.stderr.strip()}")
    with open(out, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        rows = [[float(x) for x in line] for line in r]
    cols = [tuple(h.split(".", 1)) for h in head[1:]]
    return cols, rows, wall


def check_parameters(master, ssp, work):
    """(ok, lines): libcosim's values of every component-bound parameter vs sahc-master's."""
    bound = component_parameters(ssp)
    keys = sorted(bound)
    lc = Libcosim(ssp)
    missing = [k for k in keys if k not in lc.vars]
    if missing:
        return False, [f"libcosim has no variable {missing[0][0]}.{missing[0][1]}"]
    lc.step(1)
    lc_vals = lc.read(keys)
    _, rows, _ = run_master(master, ssp, H, os.path.join(work, "params.csv"), record=keys)
    ms_vals = rows[-1][1:]
    lines, ok = [], True
    for (inst, var), a, b in zip(keys, lc_vals, ms_vals):
        same = a == b
        ok &= same
        if not same or var == "x_position":
            lines.append(f"{'' if same else 'FAIL '}{inst}.{var}: libcosim {a!r}, sahc-master {b!r}")
    # x_position against cylinders.ssv itself
    import xml.etree.ElementTree as ET

    ssv = ET.parse(os.path.join(SALVAGE, "cylinders.ssv")).getroot()
    ns = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    for p in ssv.iterfind("ssv:Parameters/ssv:Parameter", ns):
        inst, var = p.get("name").split(".", 1)
        if (inst, var) in bound:
            want = float(p.find("ssv:Real", ns).get("value"))
            got = lc_vals[keys.index((inst, var))]
            if got != want:
                ok = False
                lines.append(f"FAIL {inst}.{var}: libcosim {got!r}, cylinders.ssv {want!r}")
    lines.append(f"{len(keys)} component-bound parameters, libcosim == sahc-master: "
                 f"{'all' if ok else 'NOT all'}")
    return ok, lines


def check_series(master, ssp, stop, work, d_max):
    """(ok, lines): every recorded output, libcosim vs sahc-master Jacobi."""
    cols, rows, ms_wall = run_master(master, ssp, stop, os.path.join(work, "jacobi.csv"))
    lc = Libcosim(ssp)
    keys = [c for c in cols if c in lc.vars]
    if len(keys) != len(cols):
        miss = [c for c in cols if c not in lc.vars]
        return False, [f"libcosim lacks {miss[0][0]}.{miss[0][1]}"]
    n_end = int(round(stop / H))
    t0 = time.perf_counter()
    lc_rows = []
    for n in range(1, n_end + 1):
        lc.step(1)
        if lc.time_ns() != n * 5_000_000:
            return False, [f"libcosim: time {lc.time_ns()} ns after {n} steps"]
        lc_rows.append(lc.read(keys))
    lc_wall = time.perf_counter() - t0
    ms_by = {int(round(r[0] / H)): r[1:] for r in rows}
    lines = [f"{len(keys)} outputs, {n_end} steps of {H} s: libcosim {lc_wall:.1f} s wall, "
             f"sahc-master {ms_wall:.1f} s wall"]
    lines.append(f"{'output':28} {'max |x|':>11} {'max |diff|':>11} {'relative':>9} "
                 f"{'first diff t':>12}  between decimated steps: max |diff|, samples")
    ok = True
    worst = (0.0, "")
    for j, (inst, var) in enumerate(keys):
        scale = diff = off = 0.0
        n_off = 0
        first = None
        for n in range(1, n_end + 1):
            a, b = lc_rows[n - 1][j], ms_by[n][j]
            d = abs(a - b) if math.isfinite(a) and math.isfinite(b) else math.inf
            if d > 0 and first is None:
                first = n * H
            if d_max > 1 and n % d_max != 0 and d > 0:
                off = max(off, d)
                n_off += 1
            scale = max(scale, abs(a))
            diff = max(diff, d)
        rel = diff / scale if scale > 0 else diff
        bad = not diff <= RTOL * scale
        ok &= not bad
        if rel > worst[0]:
            worst = (rel, f"{inst}.{var}")
        first_s = "-" if first is None else f"{first:.3f}"
        off_s = f"{off:.3e}, {n_off}" if d_max > 1 else ""
        lines.append(f"{'FAIL ' if bad else ''}{inst + '.' + var:28} {scale:11.5g} {diff:11.3e} "
                     f"{rel:9.2e} {first_s:>12}  {off_s}")
    lines.append(f"largest relative difference: {worst[0]:.2e} ({worst[1] or '-'}), bound {RTOL:g}")
    # the same with sahc-master's own initial transfer (reported, not bounded)
    cols2, rows2, _ = run_master(master, ssp, stop, os.path.join(work, "default.csv"),
                                 init="after-initialization")
    by2 = {int(round(r[0] / H)): r[1:] for r in rows2}
    first, big = None, (0.0, "")
    for j, (inst, var) in enumerate(keys):
        scale = max(abs(r[j]) for r in lc_rows) or 1.0
        for n in range(1, n_end + 1):
            d = abs(lc_rows[n - 1][j] - by2[n][j])
            if d > RTOL * scale and first is None:
                first = n * H
            if d / scale > big[0]:
                big = (d / scale, f"{inst}.{var}")
    lines.append(f"with sahc-master's default initial transfer (after-initialization): first "
                 f"difference > {RTOL:g} at t = {first if first is None else f'{first:.3f}'} s, "
                 f"largest relative {big[0]:.2e} ({big[1] or '-'})")
    return ok, lines


def conventions(master, fmu_dir, work, stop, steps):
    """Print wreck.heave(stop) and its largest difference from libcosim per convention."""
    ssp = os.path.join(work, "oracle.ssp")
    pack(master, fmu_dir, os.path.join(SALVAGE, "oracle.ssd"), ssp)
    key = ("wreck", "heave")
    runs = [
        ("sahc-master Jacobi, libcosim's initial transfer", ["--algorithm", "jacobi", "--init-transfer", "initialization-mode"]),
        ("sahc-master Jacobi", ["--algorithm", "jacobi"]),
        ("sahc-master Gauss-Seidel", ["--algorithm", "gauss-seidel"]),
        ("sahc-master strong coupling (Gauss-Seidel order)", ["--algorithm", "gauss-seidel", "--strong-coupling"]),
    ]
    print(f"oracle.ssp, 0..{stop:g} s, {key[0]}.{key[1]}")
    print(f"{'run':52} {'h [s]':>6} {'heave(stop) [m]':>16} {'max|diff| / max|x| vs libcosim':>31} {'wall [s]':>8}")
    for h in steps:
        n_end = int(round(stop / h))
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver

        log_output_level(CosimLogLevel.ERROR)
        ex = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=int(round(h * 1e9)))
        obs = CosimObserver.create_last_value()
        ex.add_observer(observer=obs)
        idx = {x.name.decode(): x.index for x in ex.slave_infos()}[key[0]]
        ref = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}[key[1]]
        t0 = time.perf_counter()
        lc = []
        for _ in range(n_end):
            ex.step(step_count=1)
            lc.append(obs.last_real_values(slave_index=idx, variable_references=[ref])[0])
        wall = time.perf_counter() - t0
        if ex.status().current_time != n_end * int(round(h * 1e9)):
            raise RuntimeError(f"libcosim: time {ex.status().current_time} ns after {n_end} steps")
        scale = max(abs(x) for x in lc)
        print(f"{'libcosim 0.11 fixed-step':52} {h:6g} {lc[-1]:16.6f} {'(reference)':>31} {wall:8.1f}")
        for name, extra in runs:
            out = os.path.join(work, "conv.csv")
            cmd = [master, "run", ssp, "--stop", repr(stop), "--step", repr(h), "--quiet",
                   "--record", f"{key[0]}.{key[1]}", "--output", out] + extra
            t0 = time.perf_counter()
            p = subprocess.run(cmd, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            if p.returncode != 0:
                raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
            with open(out, newline="") as f:
                r = csv.reader(f)
                next(r)
                ms = [float(line[1]) for line in r][1:]
            d = max(abs(a - b) for a, b in zip(lc, ms))
            print(f"{name:52} {h:6g} {ms[-1]:16.6f} {d / scale:31.2e} {wall:8.1f}")


def main():
    args = sys.argv[1:]
    if len(args) < 2 or args[0].startswith("-"):
        print(__doc__)
        return 2
    fmu_dir, master = args[0], args[1]
    stop = float(opt(args, "--stop", "60"))
    keep = opt(args, "--keep", None)
    only = opt(args, "--only", None)
    work = tempfile.mkdtemp(prefix="libcosim-ssp-")
    if "--conventions" in args:
        try:
            conventions(master, fmu_dir, work, float(opt(args, "--stop", "200")),
                        [float(x) for x in opt(args, "--steps", "0.005,0.001").split(",")])
            return 0
        finally:
            shutil.rmtree(work, ignore_errors=True)
    failed = 0
    try:
        for name, (src, d_max) in SYSTEMS.items():
            if only and name != only:
                continue
            ssp = os.path.join(work, f"{name}.ssp")
            try:
                pack(master, fmu_dir, os.path.join(SALVAGE, src), ssp)
            except (OSError, RuntimeError) as e:
                print(f"libcosim_ssp: {e}")
                return 2
            print(f"== {src} -> {name}.ssp")
            try:
                for title, (ok, lines) in (
                    ("schema", (lambda r: (r[0], [r[1]]))(check_schema(ssp))),
                    ("parameters", check_parameters(master, ssp, work)),
                    (f"series 0..{stop:g} s", check_series(master, ssp, stop, work, d_max)),
                ):
                    print(f"-- {title}: {'ok' if ok else 'FAIL'}")
                    for line in lines:
                        print(f"   {line}")
                    failed += not ok
            except (AssertionError, KeyError, RuntimeError, OSError) as e:
                print(f"FAIL libcosim_ssp ({name}): {e}")
                failed += 1
        print(f"libcosim_ssp: {'all checks passed' if not failed else f'{failed} checks failed'}")
        return 1 if failed else 0
    finally:
        if keep:
            shutil.copytree(work, keep, dirs_exist_ok=True)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
