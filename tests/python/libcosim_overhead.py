"""libcosim's cost per FMU-step on the same FMU and chain as orchestrator/benches/overhead.rs.

Usage: libcosim_overhead.py <fmu> <input> <output> <instances> <steps> <step_s>

Builds a libcosim execution (libcosimpy, fixed-step algorithm = Jacobi) with <instances>
instances c0..c{k-1} of <fmu>, chained c{i-1}.<output> -> c{i}.<input> (libcosimpy's
connect_real_variables has no linear transformation: the values pass 1:1), no observer but
the one libcosim needs, and times `step(<steps>)` (the whole loop runs in C++). Prints

    libcosim fixed-step (libcosimpy)      <ns> ns per FMU-step

Notes: libcosim steps the simulators of one macro step on a worker pool (as many threads as
cores), so on a loaded machine the figure includes the pool's hand-offs; the FMU itself is
loaded by libcosim's own importer (FMI Library). Called by the overhead bench with
`--libcosim <python>`; runs standalone as well.
"""
import os
import sys
import time


def main():
    if len(sys.argv) != 7:
        print(__doc__)
        return 2
    fmu, inp, out = sys.argv[1], sys.argv[2], sys.argv[3]
    k, steps, h = int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6])
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel.ERROR)
    step_ns = int(round(h * 1e9))
    ex = CosimExecution.from_step_size(step_size=step_ns)
    idx = []
    for i in range(k):
        s = CosimLocalSlave(fmu_path=os.path.abspath(fmu), instance_name=f"c{i}")
        j = ex.add_local_slave(local_slave=s)
        if j < 0:
            print(f"libcosim: add_local_slave failed: {get_last_error_message()}")
            return 1
        idx.append(j)
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(idx[0]) if v.type == CosimVariableType.REAL.value}
    if inp not in refs or out not in refs:
        print(f"libcosim: {fmu}: variables {inp}/{out} not found")
        return 1
    for i in range(1, k):
        if ex.connect_real_variables(idx[i - 1], refs[out], idx[i], refs[inp]) < 0:
            print(f"libcosim: connect failed: {get_last_error_message()}")
            return 1
    warm = max(steps // 10, 1)
    if not ex.step(step_count=warm):  # initialization + warm-up
        print(f"libcosim: step failed: {get_last_error_message()}")
        return 1
    t0 = time.perf_counter()
    ok = ex.step(step_count=steps)
    dt = time.perf_counter() - t0
    if not ok:
        print(f"libcosim: step failed: {get_last_error_message()}")
        return 1
    print(f"  libcosim fixed-step (libcosimpy)     {dt / (steps * k) * 1e9:8.1f} ns per FMU-step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
