#!/usr/bin/env python3
"""Long-run sweep: every Fig. 4 sea state x every compensation mode in ONE
`sahc-master sweep`, peak RSS of the sweep against a single case (/usr/bin/time -v), and a
summary of warnings at the end.

  python3 tests/python/long_run_sweep.py --master <target>/release/sahc-master \
      --fmu-dir <target>/fmu --stop 2000 --threads 2 --out long-run-sweep

Writes <out>/sweep.toml (27 cases: barge.preset 1..9 x sahc_i.mode 0/1/2 on
examples/salvage/oracle.ssd), runs it under `nice -n 10 /usr/bin/time -v`, runs case 0 alone the
same way (`--case-index 0`) and a short single case (--single-short s) for the RSS baseline,
then reads every result CSV (recorded every --record-every base steps) and prints:
  * a table per case: peak top tension, time with any stroke end / valve saturation / slack /
    overload (from the recorded samples), slack events (rising edges in the samples), non-finite
    values, wall time;
  * peak RSS of the sweep, of one 2000 s case and of one short case;
  * the warnings summary: failed cases, non-finite values, saturations, slack, overloads.
Exit 1 when a case failed or a recorded value is not finite.
Needs only the Python standard library.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
MODES = {0: "none", 1: "PHC", 2: "SAHC"}


def sea(preset):
    return [8.0, 12.0, 16.0][(preset - 1) // 3], [1.0, 3.0, 5.0][(preset - 1) % 3]


def record_columns():
    cols = ["wreck.heave", "wreck.pitch", "barge.heave", "slings.max_tension"]
    cols += [f"slings.sling[{i}].slack" for i in range(1, 10)]
    cols += [f"slings.sling[{i}].overload" for i in range(1, 10)]
    cols += [f"sahc_{i}.stroke_saturated" for i in range(1, 10)]
    cols += [f"sahc_{i}.valve_saturated" for i in range(1, 10)]
    cols += [f"sahc_{i}.x_c" for i in range(1, 10)]
    return cols


def write_sweep(path, args, presets, modes):
    system = os.path.join(REPO, "examples", "salvage", args.system)
    lines = [
        f'system = "{system}"',
        f"stop = {float(args.stop)!r}",
        'algorithm = "gauss-seidel"',
        'output_dir = "results"',
        f"record_every = {args.record_every}",
        "record = [" + ", ".join(f'"{c}"' for c in record_columns()) + "]",
        "",
    ]
    for p in presets:
        for m in modes:
            sets = ", ".join([f'"barge.preset" = {p}'] + [f'"sahc_{i}.mode" = {m}' for i in range(1, 10)])
            lines += ["[[case]]", f'name = "p{p}_{MODES[m]}"', f"set = {{ {sets} }}", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def timed(cmd, env, log):
    """Run under nice -n 10 /usr/bin/time -v; returns (rc, wall s, peak RSS kB, stderr)."""
    full = ["nice", "-n", "10", "/usr/bin/time", "-v"] + cmd
    t = time.time()
    p = subprocess.run(full, env=env, capture_output=True, text=True)
    wall = time.time() - t
    with open(log, "w") as f:
        f.write(" ".join(full) + "\n" + p.stdout + p.stderr)
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    return p.returncode, wall, int(m.group(1)) if m else -1, p.stderr


def analyse(path, h_rec):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        idx = {c: i for i, c in enumerate(head)}
        slack = [idx[f"slings.sling[{i}].slack"] for i in range(1, 10)]
        over = [idx[f"slings.sling[{i}].overload"] for i in range(1, 10)]
        stroke = [idx[f"sahc_{i}.stroke_saturated"] for i in range(1, 10)]
        valve = [idx[f"sahc_{i}.valve_saturated"] for i in range(1, 10)]
        xc = [idx[f"sahc_{i}.x_c"] for i in range(1, 10)]
        it, iten, ih = idx["time"], idx["slings.max_tension"], idx["wreck.heave"]
        s = dict(rows=0, t_end=0.0, non_finite=0, first_non_finite=None, peak_tension=0.0,
                 peak_t=0.0, peak_after_30=0.0, stroke_s=0.0, valve_s=0.0, slack_s=0.0,
                 overload_s=0.0, slack_events=0, max_xc=0.0, max_heave=0.0)
        prev = [False] * 9
        for row in r:
            v = [float(x) for x in row]
            s["rows"] += 1
            t = v[it]
            s["t_end"] = t
            bad = [head[k] for k, x in enumerate(v) if not math.isfinite(x)]
            if bad:
                s["non_finite"] += len(bad)
                s["first_non_finite"] = s["first_non_finite"] or (bad[0], t)
                continue
            if v[iten] > s["peak_tension"]:
                s["peak_tension"], s["peak_t"] = v[iten], t
            if t >= 30.0:
                s["peak_after_30"] = max(s["peak_after_30"], v[iten])
            if s["rows"] > 1:
                s["stroke_s"] += h_rec * any(v[k] != 0 for k in stroke)
                s["valve_s"] += h_rec * any(v[k] != 0 for k in valve)
                s["slack_s"] += h_rec * any(v[k] != 0 for k in slack)
                s["overload_s"] += h_rec * any(v[k] != 0 for k in over)
            for j, k in enumerate(slack):
                on = v[k] != 0
                s["slack_events"] += on and not prev[j]
                prev[j] = on
            s["max_xc"] = max([s["max_xc"]] + [abs(v[k]) for k in xc])
            s["max_heave"] = max(s["max_heave"], abs(v[ih]))
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--master", required=True)
    ap.add_argument("--fmu-dir", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--stop", type=float, default=2000.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--record-every", type=int, default=20, help="base steps per recorded row")
    ap.add_argument("--presets", default="1,2,3,4,5,6,7,8,9")
    ap.add_argument("--modes", default="0,1,2")
    ap.add_argument("--system", default="oracle.ssd")
    ap.add_argument("--single-short", type=float, default=60.0, help="stop of the short RSS baseline case")
    ap.add_argument("--skip-run", action="store_true", help="only analyse an earlier run in --out")
    args = ap.parse_args()
    presets = [int(x) for x in args.presets.split(",")]
    modes = [int(x) for x in args.modes.split(",")]
    os.makedirs(args.out, exist_ok=True)
    sweep = os.path.join(args.out, "sweep.toml")
    env = dict(os.environ, SAHC_FMU_DIR=os.path.abspath(args.fmu_dir))
    master = os.path.abspath(args.master)
    runs = {}
    if not args.skip_run:
        write_sweep(sweep, args, presets, modes)
        rc, wall, rss, err = timed([master, "sweep", sweep, "--threads", str(args.threads)], env,
                                   os.path.join(args.out, "sweep.log"))
        runs["sweep"] = dict(rc=rc, wall_s=wall, peak_rss_kb=rss, cases=len(presets) * len(modes))
        print(f"sweep: {len(presets) * len(modes)} cases x {args.stop} s, threads {args.threads}: "
              f"exit {rc}, {wall:.0f} s wall, peak RSS {rss / 1024:.1f} MiB", flush=True)
        single = os.path.join(args.out, "single")
        os.makedirs(single, exist_ok=True)
        # one case alone, the same length (case 0 of the sweep file, to its own output dir)
        one = os.path.join(single, "one.toml")
        with open(sweep) as f:
            text = f.read().replace('output_dir = "results"', 'output_dir = "single-results"')
        with open(one, "w") as f:
            f.write(text)
        rc1, wall1, rss1, _ = timed([master, "sweep", one, "--case-index", "0"], env,
                                    os.path.join(args.out, "single.log"))
        runs["single_case_same_stop"] = dict(rc=rc1, wall_s=wall1, peak_rss_kb=rss1)
        print(f"single case ({args.stop} s): exit {rc1}, {wall1:.0f} s wall, peak RSS {rss1 / 1024:.1f} MiB", flush=True)
        short = text.replace(f"stop = {float(args.stop)!r}", f"stop = {float(args.single_short)!r}") \
                    .replace('output_dir = "single-results"', 'output_dir = "short-results"')
        with open(os.path.join(single, "short.toml"), "w") as f:
            f.write(short)
        rc2, wall2, rss2, _ = timed([master, "sweep", os.path.join(single, "short.toml"), "--case-index", "0"],
                                    env, os.path.join(args.out, "short.log"))
        runs["single_case_short"] = dict(rc=rc2, wall_s=wall2, peak_rss_kb=rss2, stop_s=args.single_short)
        print(f"single case ({args.single_short} s): exit {rc2}, {wall2:.0f} s wall, peak RSS {rss2 / 1024:.1f} MiB", flush=True)
        with open(os.path.join(args.out, "runs.json"), "w") as f:
            json.dump(runs, f, indent=1)
    elif os.path.exists(os.path.join(args.out, "runs.json")):
        runs = json.load(open(os.path.join(args.out, "runs.json")))

    summary_file = os.path.join(args.out, "results", "sweep-summary.json")
    results = {r["name"]: r for r in json.load(open(summary_file))} if os.path.exists(summary_file) else {}
    h_rec = 0.005 * args.record_every
    rows, warnings = [], []
    for p in presets:
        for m in modes:
            name = f"p{p}_{MODES[m]}"
            res = results.get(name, {})
            csv_path = os.path.join(args.out, "results", f"{name}.csv")
            if not res.get("ok", False):
                warnings.append(f"FAILED  {name}: {res.get('error', 'no result')}")
            if not os.path.exists(csv_path):
                continue
            s = analyse(csv_path, h_rec)
            s.update(name=name, preset=p, mode=m, wall_s=res.get("wall_s", float("nan")))
            rows.append(s)
            if s["non_finite"]:
                warnings.append(f"NONFINITE {name}: {s['non_finite']} values, first {s['first_non_finite']}")
            if abs(s["t_end"] - args.stop) > 1e-6:
                warnings.append(f"SHORT   {name}: ends at {s['t_end']} s, {args.stop} s expected")
            for key, what in (("stroke_s", "stroke end"), ("valve_s", "valve saturation"),
                              ("slack_s", "slack sling"), ("overload_s", "sling overload")):
                if s[key] > 0:
                    warnings.append(f"{what:<16} {name}: {s[key]:.1f} s")
    print(f"\n{args.stop:g} s per case, {args.system}, recorded every {h_rec:g} s (flags/times from the samples)\n")
    print("| case | Tp [s] | Hs [m] | mode | peak tension [kN] (t [s]) | peak after 30 s [kN] | stroke end [s] | valve sat [s] | slack [s] | slack events | overload [s] | max abs x_c [m] | max wreck heave [m] | non-finite | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in rows:
        tp, hs = sea(s["preset"])
        print(f"| {s['name']} | {tp:g} | {hs:g} | {MODES[s['mode']]} | {s['peak_tension'] / 1e3:.0f} ({s['peak_t']:.1f}) | "
              f"{s['peak_after_30'] / 1e3:.0f} | {s['stroke_s']:.1f} | {s['valve_s']:.1f} | {s['slack_s']:.1f} | "
              f"{s['slack_events']} | {s['overload_s']:.1f} | {s['max_xc']:.3f} | {s['max_heave']:.3f} | "
              f"{s['non_finite']} | {s['wall_s']:.1f} |")
    if runs:
        print("\n| run | exit | wall [s] | peak RSS [MiB] |\n|---|---|---|---|")
        for k, v in runs.items():
            print(f"| {k} | {v['rc']} | {v['wall_s']:.0f} | {v['peak_rss_kb'] / 1024:.1f} |")
    with open(os.path.join(args.out, "analysis.json"), "w") as f:
        json.dump(dict(rows=rows, runs=runs, warnings=warnings), f, indent=1)
    n_fail = sum(w.startswith(("FAILED", "NONFINITE", "SHORT")) for w in warnings)
    print(f"\n==== warnings summary: {len(warnings)} ({n_fail} errors) over {len(rows)} cases ====")
    for w in warnings:
        print("  " + w)
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main())
