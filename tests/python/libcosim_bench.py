"""libcosim (libcosimpy) side of `cargo bench -p orchestrator --bench compare`.

Usage:
    libcosim_bench.py chain <dahlquist.fmu> <feedthrough.fmu> <instances> <steps> <step_s>
    libcosim_bench.py system <OspSystemStructure.xml> <steps>
    libcosim_bench.py omsimulator            (exit 0 and print "available" if OMSimPython imports)

`chain`: one Dahlquist instance d0 and <instances>-1 Feedthrough instances f1.. chained
d0.x -> f1.u, f(i).y -> f(i+1).u, no observer, one warm-up step count of steps/10; prints
`libcosim <seconds> s for <steps> steps`, timed around `step(steps)` (the loop runs in C++).
`system`: the OSP system, `step(steps)` timed the same way. libcosim's fixed-step algorithm
is Jacobi and steps the simulators of a macro step on its worker pool.
"""
import os
import sys
import time


def lib():
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)


def chain(dq, ft, k, steps, h):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    lib()
    ex = CosimExecution.from_step_size(step_size=int(round(h * 1e9)))
    idx = []
    for i in range(k):
        path, name = (dq, "d0") if i == 0 else (ft, f"f{i}")
        j = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=os.path.abspath(path), instance_name=name))
        if j < 0:
            raise RuntimeError(f"add_local_slave: {get_last_error_message()}")
        idx.append(j)

    def refs(j):
        return {v.name.decode(): v.reference for v in ex.slave_variables(j) if v.type == CosimVariableType.REAL.value}

    r0, rf = refs(idx[0]), refs(idx[1])
    for i in range(1, k):
        src, var = (idx[0], r0["x"]) if i == 1 else (idx[i - 1], rf["y"])
        if ex.connect_real_variables(src, var, idx[i], rf["u"]) < 0:
            raise RuntimeError(f"connect: {get_last_error_message()}")
    return timed(ex, steps)


def system(osp, steps):
    from libcosimpy.CosimExecution import CosimExecution

    lib()
    ex = CosimExecution.from_osp_config_file(osp_path=osp)
    return timed(ex, steps)


def timed(ex, steps):
    from libcosimpy._internal import get_last_error_message

    if not ex.step(step_count=max(steps // 10, 1)):
        raise RuntimeError(f"step: {get_last_error_message()}")
    t0 = time.perf_counter()
    ok = ex.step(step_count=steps)
    dt = time.perf_counter() - t0
    if not ok:
        raise RuntimeError(f"step: {get_last_error_message()}")
    return dt


def main(a):
    if len(a) >= 1 and a[0] == "omsimulator":
        try:
            import OMSimPython  # noqa: F401
        except Exception as e:  # not installable from PyPI on this platform
            print(f"not importable: {e}")
            return 3
        print("available")
        return 0
    if len(a) == 6 and a[0] == "chain":
        dt = chain(a[1], a[2], int(a[3]), int(a[4]), float(a[5]))
        steps = int(a[4])
    elif len(a) == 3 and a[0] == "system":
        dt = system(a[1], int(a[2]))
        steps = int(a[2])
    else:
        print(__doc__)
        return 2
    print(f"libcosim {dt:.6f} s for {steps} steps")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
