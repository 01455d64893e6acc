#!/usr/bin/env python3
"""Third-party checks of every packaged FMU (run by scripts/test.sh in the project's .venv).

For each <fmu-dir>/*.fmu:
  1. fmpy.validation.validate_fmu: XML schema, variable names, ModelStructure, start values,
     causality/variability, units -- must report no problem;
  2. fmpy.simulate_fmu as Co-Simulation for 10 communication steps of the default step size
     (start values, inputs at their defaults) -- must run and give finite outputs;
  3. libcosimpy: the FMU in a libcosim execution (own FMI importer, fmilib), 10 steps --
     must succeed and give finite last values of every Real output.

Usage: check_fmus.py <fmu-dir>.  Exits 1 with every problem listed if anything fails.
No pytest, no network.
"""
import glob
import math
import os
import sys
import traceback


def default_times(md):
    de = md.defaultExperiment
    t0 = float(de.startTime) if de is not None and de.startTime is not None else 0.0
    h = float(de.stepSize) if de is not None and de.stepSize is not None else 0.01
    return t0, h


def check_fmpy(path, md, problems):
    from fmpy.validation import validate_fmu
    from fmpy import simulate_fmu

    for p in validate_fmu(path):
        problems.append(f"fmpy validate: {p}")
    t0, h = default_times(md)
    res = simulate_fmu(path, fmi_type="CoSimulation", start_time=t0, stop_time=t0 + 10 * h,
                       output_interval=h, validate=False)
    if len(res) < 10:
        problems.append(f"fmpy simulate: {len(res)} result rows, expected at least 10")
    for name in res.dtype.names:
        col = res[name]
        if col.dtype.kind == "f":
            bad = [float(x) for x in col if not math.isfinite(float(x))]
            if bad:
                problems.append(f"fmpy simulate: output {name} not finite: {bad[:3]}")
    return len(res)


def check_libcosim(path, md, problems):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    t0, h = default_times(md)
    step_ns = int(round(h * 1e9))
    ex = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=os.path.abspath(path), instance_name=md.coSimulation.modelIdentifier)
    idx = ex.add_local_slave(local_slave=slave)
    if idx < 0:
        problems.append(f"libcosim: add_local_slave failed: {get_last_error_message()}")
        return
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    if not ex.step(step_count=10):
        problems.append(f"libcosim: 10 steps failed: {get_last_error_message()}")
        return
    st = ex.status()
    if st.current_time != 10 * step_ns:
        problems.append(f"libcosim: time after 10 steps is {st.current_time} ns, expected {10 * step_ns}")
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    if outs:
        vals = obs.last_real_values(slave_index=idx, variable_references=outs)
        bad = [(vr, x) for vr, x in zip(outs, vals) if not math.isfinite(x)]
        if bad:
            problems.append(f"libcosim: non-finite outputs (vr, value): {bad[:5]}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    fmu_dir = sys.argv[1]
    fmus = sorted(glob.glob(os.path.join(fmu_dir, "*.fmu")))
    if not fmus:
        print(f"check_fmus: no .fmu in {fmu_dir} (run `cargo xtask package`)")
        return 1
    from fmpy import read_model_description
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)  # libcosim/fmilib are chatty at the default level
    failed = 0
    for path in fmus:
        problems = []
        rows = "-"
        try:
            md = read_model_description(path)
        except Exception as e:  # noqa: BLE001 - report whatever the reader says
            md = None
            problems.append(f"read_model_description: {e}")
        if md is not None:
            for what, fn in (("fmpy", check_fmpy), ("libcosim", check_libcosim)):
                try:
                    r = fn(path, md, problems)
                    if what == "fmpy":
                        rows = r
                except Exception:  # noqa: BLE001
                    problems.append(f"{what}: exception:\n" + traceback.format_exc())
        name = os.path.basename(path)
        if problems:
            failed += 1
            print(f"FAIL {name}")
            for p in problems:
                print(f"     {p}")
        else:
            print(f"ok   {name}: fmpy validate 0 problems, fmpy simulate {rows} rows, libcosim 10 steps")
    print(f"check_fmus: {len(fmus) - failed}/{len(fmus)} FMUs passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
