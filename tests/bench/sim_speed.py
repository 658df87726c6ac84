#!/usr/bin/env python3
"""Simulation speed, modelling overhead and frame scaling of `dm642tb run` (issue 8).

A benchmark, not a test: it runs the binary on a scenario for several run.frames values,
a few repetitions each, and prints medians from report.json `host` (see docs/performance.md):

  sim_to_cpu     simulated seconds per CPU second of the simulation (one core, load-independent)
  sim_to_wall    the same per wall second (what report.json host.sim_to_wall says)
  delta/s        SystemC delta cycles per CPU second (host.speed.delta_cycles_per_cpu_s)
  kernel_ms      the native kernels on the first ranged pair, CPU ms (host.speed.kernel_ms)
  platform_ms    CPU ms per ranged frame minus kernel_ms
  overhead       run CPU / (ranged frames x kernel_ms) - 1
  kin_run_ms     the kernels' CPU inside the run per ranged frame, as the firmware measured it
                 (host.speed.kernel_in_run_ms; first pair's buffers and cold caches included)
  plat_run_ms    CPU ms per ranged frame minus kin_run_ms: the platform, measured in the run
  faults         minor page faults of the simulation (host.speed.minor_faults)
  process_cpu_s  the whole process (start-up, image decoding, reports included)

Usage: tests/bench/sim_speed.py [--bin build/release/bin/dm642tb]
       [--scenario traces/default/scenario.yaml] [--frames 25,100,400] [--reps 3]
       [--baseline-bin OLD_dm642tb] [--set NAME=VALUE ...] [--baseline-set NAME=VALUE ...]

With --baseline-bin, each run of --bin is paired with a run of the baseline binary right
beside it (same size, same repetition), so both meet the same machine state; it prints both
tables and, per size, the median over the pairs of new/baseline simulation CPU time. On
these VMs, which drift between a fast and a slow state, that paired ratio is the comparison
to quote, not the difference of two medians. The second run of a pair tends to be slower
(docs/performance.md, "Ninth session"), so the order alternates: the baseline goes first in
even repetitions and second in odd ones, and the ratio is also printed for each order; a
gain that is real holds in both. --set and --baseline-set pass parameter
assignments to the runs of --bin and of the baseline: the same binary at two settings, e.g.
`--baseline-bin B --bin B --set run.fidelity=field`, is compared the same way.
"""
import argparse
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def scenario_for(scenario, frames, tmp_paths):
    """A copy of the scenario whose sequence is `frames` long (frames.repeat), beside the
    original so its relative paths still resolve; run.frames alone may be capped at the
    scenario's own length. Removed at the end of the benchmark."""
    with open(scenario) as f:
        text = f.read()
    if not re.search(r"^\s*repeat:\s*\d+", text, re.M):
        return scenario
    text = re.sub(r"^(\s*repeat:\s*)\d+", lambda m: f"{m.group(1)}{frames}", text, count=1,
                  flags=re.M)
    path = os.path.join(os.path.dirname(scenario), f".sim_speed_{frames}_{os.getpid()}.yaml")
    with open(path, "w") as f:
        f.write(text)
    tmp_paths.append(path)
    return path


def run_once(binary, scenario, frames, out_dir, assignments=()):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    extra = [arg for a in assignments for arg in ("--set", a)]
    proc = subprocess.run([binary, "run", scenario, "--set", f"run.frames={frames}", *extra,
                           "--out", out_dir], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode not in (0, 1):
        sys.exit(f"sim_speed: {binary} exited {proc.returncode}: {proc.stderr.strip()[-500:]}")
    with open(os.path.join(out_dir, "report.json")) as f:
        report = json.load(f)
    host = report["host"]
    speed = host.get("speed", {})
    process_cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {
        "ranged": report["summary"]["frames"],
        "sim_s": host["sim_s"],
        "wall_s": host["wall_s"],
        "cpu_s": speed.get("cpu_s"),
        "sim_to_cpu": speed.get("sim_to_cpu"),
        "sim_to_wall": host["sim_to_wall"],
        "delta_per_s": speed.get("delta_cycles_per_cpu_s"),
        "kernel_ms": speed.get("kernel_ms"),
        "platform_ms": speed.get("platform_ms"),
        "overhead": speed.get("modelling_overhead"),
        "kernel_in_run_ms": speed.get("kernel_in_run_ms"),
        "platform_in_run_ms": speed.get("platform_in_run_ms"),
        "minor_faults": speed.get("minor_faults"),
        "rss_mb": host["peak_rss_mb"],
        "process_cpu_s": process_cpu,
    }


def median(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None]
    return statistics.median(values) if values else None


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def print_table(binary, scenario, reps, counts, results):
    print(f"binary {binary}, scenario {os.path.relpath(scenario, ROOT)}, "
          f"{reps} repetitions, medians")
    print("frames ranged sim_s  cpu_s  sim/cpu sim/wall delta/s  kernel_ms platform_ms "
          "overhead kin_run_ms plat_run_ms faults process_cpu_s rss_mb")
    for n in counts:
        rows = results[n]
        ov = median(rows, "overhead")
        print(f"{n:6d} {median(rows, 'ranged'):6.0f} {median(rows, 'sim_s'):6.3f} "
              f"{fmt(median(rows, 'cpu_s'), '6.3f')} {fmt(median(rows, 'sim_to_cpu'), '7.2f')} "
              f"{median(rows, 'sim_to_wall'):8.2f} {fmt(median(rows, 'delta_per_s'), '7.3g')} "
              f"{fmt(median(rows, 'kernel_ms'), '9.2f')} {fmt(median(rows, 'platform_ms'), '11.2f')} "
              f"{'-' if ov is None else format(100 * ov, '7.0f') + '%'} "
              f"{fmt(median(rows, 'kernel_in_run_ms'), '10.2f')} "
              f"{fmt(median(rows, 'platform_in_run_ms'), '11.2f')} "
              f"{fmt(median(rows, 'minor_faults'), '6.0f')} "
              f"{median(rows, 'process_cpu_s'):13.3f} {median(rows, 'rss_mb'):6.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/release/bin/dm642tb"))
    ap.add_argument("--scenario", default=os.path.join(ROOT, "traces/default/scenario.yaml"))
    ap.add_argument("--frames", default="25,100,400")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--baseline-bin", default=None,
                    help="a second dm642tb, run right before each run of --bin")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="parameter assignment for the runs of --bin (repeatable)")
    ap.add_argument("--baseline-set", action="append", default=[], metavar="NAME=VALUE",
                    help="parameter assignment for the runs of --baseline-bin (repeatable)")
    args = ap.parse_args()
    counts = [int(x) for x in args.frames.split(",")]
    results = {}
    baseline = {}
    tmp_paths = []
    try:
        scenarios = {n: scenario_for(args.scenario, n, tmp_paths) for n in counts}
        with tempfile.TemporaryDirectory(prefix="sim_speed.") as tmp:
            # Interleave the sizes so a change in machine load hits all of them alike.
            for rep in range(args.reps):
                for n in counts:
                    def run_baseline():
                        row = run_once(args.baseline_bin, scenarios[n], n,
                                       os.path.join(tmp, f"base_{n}_{rep}"), args.baseline_set)
                        baseline.setdefault(n, []).append(row)

                    baseline_first = rep % 2 == 0
                    if args.baseline_bin and baseline_first:
                        run_baseline()
                    row = run_once(args.bin, scenarios[n], n, os.path.join(tmp, f"{n}_{rep}"),
                                   args.set)
                    results.setdefault(n, []).append(row)
                    if args.baseline_bin and not baseline_first:
                        run_baseline()
                print(f"sim_speed: repetition {rep + 1} of {args.reps} done", file=sys.stderr)
    finally:
        for path in tmp_paths:
            os.remove(path)
    print_table(args.bin, args.scenario, args.reps, counts, results)
    # Scaling: CPU per simulated second should not grow with the run (linear cost), and the
    # peak RSS should stay flat.
    first, last = counts[0], counts[-1]
    c0 = median(results[first], "cpu_s")
    c1 = median(results[last], "cpu_s")
    s0 = median(results[first], "sim_s")
    s1 = median(results[last], "sim_s")
    if c0 and c1:
        print(f"scaling {first}->{last} frames: cpu per simulated s {c0 / s0:.3f} -> {c1 / s1:.3f} "
              f"(ratio {c1 / s1 / (c0 / s0):.2f}; 1.00 = linear), peak RSS "
              f"{median(results[first], 'rss_mb'):.1f} -> {median(results[last], 'rss_mb'):.1f} MB")
    if args.baseline_bin:
        print()
        print_table(args.baseline_bin, args.scenario, args.reps, counts, baseline)
        print()
        for n in counts:
            pairs = [(rep, new["cpu_s"] / old["cpu_s"])
                     for rep, (new, old) in enumerate(zip(results[n], baseline[n]))
                     if new.get("cpu_s") and old.get("cpu_s")]
            ratios = [r for _, r in pairs]
            if not ratios:
                continue
            print(f"{n} frames: simulation CPU new / baseline, median of {len(ratios)} "
                  f"pairs {statistics.median(ratios):.3f} (pairs {min(ratios):.3f} .. "
                  f"{max(ratios):.3f})")
            for label, parity in (("baseline first", 0), ("baseline second", 1)):
                part = [r for rep, r in pairs if rep % 2 == parity]
                if part:
                    print(f"  {label}: median of {len(part)} {statistics.median(part):.3f}")


if __name__ == "__main__":
    main()
