#!/usr/bin/env python3
"""Tables for docs/performance.md from iapf_bench's JSON, and the iapf_sim process timing.

  bench_report.py gbench FILE.json        markdown tables: median and worst (max) CPU time
  bench_report.py process RUNS -- CMD...  runs CMD RUNS times (after one warm-up run): median and
                                          worst wall time, median child CPU time (user + sys)
  bench_report.py pair ROUNDS EXE_A EXE_B -- ARGS...
                                          EXE_A ARGS and EXE_B ARGS (e.g. two builds of iapf_sim)
                                          in alternation, ROUNDS rounds of 7 runs each: the
                                          medians and the per-round ratio B / A (median, range),
                                          so that the VM's changing speed cancels out
"""
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import time


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        runs.setdefault(b["run_name"], []).append(b)
    return data.get("context", {}), runs


def to_ns(b, key):
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    return b[key] * scale


def med_max(bs, key):
    v = [to_ns(b, key) for b in bs]
    return statistics.median(v), max(v), len(v)


def fmt_ns(x):
    if x >= 1e6:
        return f"{x / 1e6:.2f} ms"
    if x >= 1e3:
        return f"{x / 1e3:.2f} us"
    return f"{x:.1f} ns"


def gbench(path):
    ctx, runs = load(path)
    print(f"machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz, "
          f"load average {['%.2f' % x for x in ctx.get('load_avg', [])]}, "
          f"library build {ctx.get('library_build_type')}; date {ctx.get('date')}")
    reps = sorted({len(v) for v in runs.values()})
    print(f"repetitions per benchmark: {reps}; figures are CPU time (thread was on a core); "
          "'wall' is real time, which on a shared machine includes time spent preempted.\n")

    # 1. Distance queries.
    shapes = ["sphere", "cylinder", "hemisphere"]
    kinds = [("closed_form/double", "closed form, double"), ("closed_form/float", "closed form, float"),
             ("fcl_routines/double", "closest_surface_point_fcl, double"),
             ("plain_fcl/double", "plain fcl::distance, double")]
    print("### Distance query (ns per query, CPU: median [worst of the repetitions])\n")
    print("| shape | " + " | ".join(k[1] for k in kinds) + " | fcl routines / closed | plain FCL / closed |")
    print("|---" * (len(kinds) + 3) + "|")
    for s in shapes:
        cells, meds = [], {}
        for k, _ in kinds:
            bs = runs.get(f"distance/{k}/{s}")
            if not bs:
                cells.append("-")
                continue
            m, w, _ = med_max(bs, "cpu_time")
            meds[k] = m
            cells.append(f"{m:.1f} [{w:.1f}]")
        c = meds.get("closed_form/double")
        r1 = f"{meds['fcl_routines/double'] / c:.1f}x" if c and "fcl_routines/double" in meds else "-"
        r2 = f"{meds['plain_fcl/double'] / c:.1f}x" if c and "plain_fcl/double" in meds else "-"
        print(f"| {s} | " + " | ".join(cells) + f" | {r1} | {r2} |")
    print()

    # 2. Controller step.
    ctl = {}
    for name, bs in runs.items():
        m = re.match(r"controller_step/A4/double/k:(\d+)/m:(\d+)$", name)
        if m:
            ctl[(int(m.group(1)), int(m.group(2)))] = bs
    if ctl:
        ks = sorted({k for k, _ in ctl})
        ms = sorted({m for _, m in ctl})
        print("### Controller::step, A4, double (ns per step, CPU: median [worst])\n")
        print("| k neighbours | " + " | ".join(f"m = {m}" for m in ms) + " |")
        print("|---" * (len(ms) + 1) + "|")
        for k in ks:
            cells = []
            for m in ms:
                if (k, m) in ctl:
                    md, w, _ = med_max(ctl[(k, m)], "cpu_time")
                    cells.append(f"{md:.0f} [{w:.0f}]")
                else:
                    cells.append("-")
            print(f"| {k} | " + " | ".join(cells) + " |")
        print()

    # 2b. Controller step as a UAV in a swarm computes it: k linked among s sensed.
    sensed = {}
    for name, bs in runs.items():
        m = re.match(r"controller_step_sensed/A4/double/k:(\d+)/s:(\d+)/m:(\d+)$", name)
        if m:
            sensed[tuple(int(g) for g in m.groups())] = bs
    if sensed:
        ms = sorted({m for _, _, m in sensed})
        print("### Controller::step, A4, double, k linked among s sensed UAVs "
              "(ns per step, CPU: median [worst])\n")
        print("| k linked | s sensed | " + " | ".join(f"m = {m}" for m in ms) + " |")
        print("|---" * (len(ms) + 2) + "|")
        for k, s_ in sorted({(k, s_) for k, s_, _ in sensed}):
            cells = []
            for m in ms:
                if (k, s_, m) in sensed:
                    md, w, _ = med_max(sensed[(k, s_, m)], "cpu_time")
                    cells.append(f"{md:.0f} [{w:.0f}]")
                else:
                    cells.append("-")
            print(f"| {k} | {s_} | " + " | ".join(cells) + " |")
        print()

    # 3. Simulator step.
    sim = {}
    for name, bs in runs.items():
        m = re.match(r"simulator_step/double/N:(\d+)/M:(\d+)/threads:(\d+)/broadphase:(\d)"
                     r"/metrics:(\d)(/real_time)?$", name)
        if m:
            sim[tuple(int(g) for g in m.groups()[:5])] = bs
    if sim:
        print("### Simulator::step, double, 1 body per (50 m)^3 (wall time)\n")
        print("| N | M | threads | broadphase | metrics | per step, wall median [worst] | "
              "agent-steps/s median [worst] |")
        print("|---|---|---|---|---|---|---|")
        med = {}
        for key in sorted(sim, key=lambda t: (-t[3], -t[4], t[0], t[1], t[2])):
            bs = sim[key]
            md, w, _ = med_max(bs, "real_time")
            rates = [key[0] / (to_ns(b, "real_time") * 1e-9) for b in bs]  # N per step time
            med[key] = md
            print(f"| {key[0]} | {key[1]} | {key[2]} | {'on' if key[3] else 'all pairs'} | "
                  f"{'on' if key[4] else 'off'} | "
                  f"{fmt_ns(md)} [{fmt_ns(w)}] | {statistics.median(rates):.3g} [{min(rates):.3g}] |")
        print()
        # Growth in M at fixed N (sub-linear is what the broadphase promises).
        for metrics in (1, 0):
            print(f"Growth with M at fixed N (broadphase, 1 thread, metrics {'on' if metrics else 'off'}):"
                  " step time ratio to M = 8\n")
            for n in sorted({k[0] for k in sim}):
                base = med.get((n, 8, 1, 1, metrics))
                if not base:
                    continue
                cells = [f"M = {m}: x{med[(n, m, 1, 1, metrics)] / base:.2f}" for m in (1000, 10000)
                         if (n, m, 1, 1, metrics) in med]
                print(f"- N = {n}: " + ", ".join(cells))
            print()
        print("Thread speed-up (1 -> 2 threads, broadphase):\n")
        for n, m_ in sorted({(k[0], k[1]) for k in sim}):
            if (n, m_, 1, 1, 1) in med and (n, m_, 2, 1, 1) in med:
                print(f"- N = {n}, M = {m_}: x{med[(n, m_, 1, 1, 1)] / med[(n, m_, 2, 1, 1)]:.2f}")
        print()
        print("Broadphase speed-up over all pairs (1 thread):\n")
        for n, m_ in sorted({(k[0], k[1]) for k in sim}):
            if (n, m_, 1, 0, 1) in med and (n, m_, 1, 1, 1) in med:
                print(f"- N = {n}, M = {m_}: x{med[(n, m_, 1, 0, 1)] / med[(n, m_, 1, 1, 1)]:.1f}")
        print()


def process(n, cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)  # warm-up: page cache, binary
    wall, cpu = [], []
    for _ in range(n):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        t1 = time.perf_counter()
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall.append((t1 - t0) * 1e3)
        cpu.append((r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime) * 1e3)
    print(f"### Whole process: {' '.join(os.path.basename(c) if i == 0 else c for i, c in enumerate(cmd))}\n")
    print(f"{n} runs after 1 warm-up, load average {os.getloadavg()[0]:.2f}\n")
    print("| | median | worst | best |")
    print("|---|---|---|---|")
    print(f"| wall [ms] | {statistics.median(wall):.1f} | {max(wall):.1f} | {min(wall):.1f} |")
    print(f"| CPU user+sys [ms] | {statistics.median(cpu):.1f} | {max(cpu):.1f} | {min(cpu):.1f} |")
    print()


def wall_ms(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return (time.perf_counter() - t0) * 1e3


def pair(rounds, exe_a, exe_b, args):
    for exe in (exe_a, exe_b):  # warm-up: page cache, binaries
        wall_ms([exe] + args)
    a, b, ratio = [], [], []
    for _ in range(rounds):
        ma = statistics.median(wall_ms([exe_a] + args) for _ in range(7))
        mb = statistics.median(wall_ms([exe_b] + args) for _ in range(7))
        a.append(ma)
        b.append(mb)
        ratio.append(mb / ma)
    print(f"### Paired: {' '.join(args)}\n")
    print(f"{rounds} rounds of 7 runs each, alternating; load average {os.getloadavg()[0]:.2f}\n")
    print("| | A | B | B / A per round: median [min-max] |")
    print("|---|---|---|---|")
    print(f"| wall [ms], median of the rounds' medians | {statistics.median(a):.2f} | "
          f"{statistics.median(b):.2f} | {statistics.median(ratio):.3f} "
          f"[{min(ratio):.3f}-{max(ratio):.3f}] |")
    print(f"\nA = {exe_a}, B = {exe_b}\n")


def main(argv):
    if len(argv) >= 2 and argv[0] == "gbench":
        gbench(argv[1])
    elif len(argv) >= 4 and argv[0] == "process" and argv[2] == "--":
        process(int(argv[1]), argv[3:])
    elif len(argv) >= 5 and argv[0] == "pair" and argv[4] == "--":
        pair(int(argv[1]), argv[2], argv[3], argv[5:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
