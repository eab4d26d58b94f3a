#!/usr/bin/env python3
"""Markdown tables from scripts/bench-swarm.sh's JSON lines (iapf_swarm_bench, rvo2_swarm).

  swarm_report.py FILE.jsonl

Every repetition line carries a label "IMPL#ROUND" (IMPL: iapf, rvo2-default, rvo2-lto); the
programs of one round ran one after another, so a round pairs them. Figures: medians over the
rounds, [min-max], and the median of the per-round ratios (paired: each ratio compares runs made
seconds apart, so slow phases of a shared machine cancel out). Standard library only.
"""
import json
import statistics
import sys
from collections import defaultdict

# Issue 12's swarm targets (the controller target comes from iapf_bench, not from here).
TARGET_RATE_1E4 = 3e6     # N = M = 10^4, 2 threads, agent-steps/s
TARGET_VS_RVO2 = 5.0      # ... and >= 5x RVO2-3D's LTO build in the same run
TARGET_RATE_1E5 = 1.5e6   # N = M = 10^5
TARGET_MEMORY_1E5 = 2048  # MB
TARGET_THREADS = 1.8      # 1 -> 2 threads


def load(path):
    reps, worlds, meta = [], {}, {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line.startswith("{"):
                continue
            d = json.loads(line)
            kind = d.get("kind")
            if kind == "rep":
                impl, _, rnd = d["label"].partition("#")
                d["impl_label"] = impl
                d["round"] = int(rnd) if rnd.isdigit() else 0
                reps.append(d)
            elif kind == "world":
                worlds[(d["n"], d["m"])] = d
            elif kind == "meta":
                meta.update(d)
    return reps, worlds, meta


def fmt(x):
    return "-" if x is None else f"{x:.3g}"


def med_range(v):
    if not v:
        return "-"
    return f"{statistics.median(v):.3g} [{min(v):.3g}-{max(v):.3g}]"


def ratio_range(v):
    if not v:
        return "-"
    return f"{statistics.median(v):.3g}x [{min(v):.3g}-{max(v):.3g}]"


def paired_ratio(a, b):
    """The per-round ratios a / b, over the rounds both have."""
    rounds = sorted(set(a) & set(b))
    r = [a[k] / b[k] for k in rounds if b[k] > 0]
    return r


def main(path):
    reps, worlds, meta = load(path)
    if not reps:
        sys.exit(f"swarm_report: no repetitions in {path}")
    # rate[(n, m, threads, impl)][round] = agent-steps/s
    rate = defaultdict(dict)
    cpu = defaultdict(list)
    peak = defaultdict(list)
    for d in reps:
        key = (d["n"], d["m"], d["threads"], d["impl_label"])
        rate[key][d["round"]] = d["agent_steps_per_s"]
        cpu[key].append(d["cpu_us_per_agent_step"])
        peak[key].append(d["peak_rss_mb"])
    impls = ["iapf", "rvo2-default", "rvo2-lto"]
    have_rvo2 = any(k[3].startswith("rvo2") for k in rate)

    print(f"### Swarm benchmark ({meta.get('mode', '?')}), {meta.get('date', '?')}\n")
    print(f"Machine: {meta.get('cpus', '?')} CPUs, {meta.get('cpu', '?')}; load average "
          f"{meta.get('load_start', '?')} at the start, {meta.get('load_end', '?')} at the end. "
          f"iapf {meta.get('iapf_commit', '?')}; "
          + (f"RVO2-3D {meta.get('rvo2_commit', '?')} (no obstacles: it has none)."
             if have_rvo2 else "RVO2-3D not run (no --rvo2-dir).") + "\n")
    print("Each cell: median over the rounds [min-max]; every round builds fresh simulators in "
          "fresh processes. Ratios: median of the per-round ratios [min-max]. CPU: all threads.\n")
    head = ["N", "M", "threads", "iapf agent-steps/s", "iapf CPU µs/agent-step", "iapf peak RSS MB"]
    if have_rvo2:
        head += ["RVO2 default agent-steps/s", "RVO2 LTO agent-steps/s", "RVO2 LTO CPU µs/agent-step",
                 "iapf / RVO2 LTO", "iapf / RVO2 default"]
    head += ["sensed", "linked fraction", "obstacles in range"]
    print("| " + " | ".join(head) + " |")
    print("|---" * len(head) + "|")
    cases = sorted({k[:3] for k in rate})
    for n, m, t in cases:
        k = {i: (n, m, t, i) for i in impls}
        row = [f"{n}", f"{m}", f"{t}", med_range(list(rate[k['iapf']].values())),
               med_range(cpu[k["iapf"]]), f"{max(peak[k['iapf']]):.0f}" if peak[k["iapf"]] else "-"]
        if have_rvo2:
            r_lto = paired_ratio(rate[k["iapf"]], rate[k["rvo2-lto"]])
            r_def = paired_ratio(rate[k["iapf"]], rate[k["rvo2-default"]])
            row += [med_range(list(rate[k["rvo2-default"]].values())),
                    med_range(list(rate[k["rvo2-lto"]].values())), med_range(cpu[k["rvo2-lto"]]),
                    ratio_range(r_lto), ratio_range(r_def)]
        w = worlds.get((n, m), {})
        row += [fmt(w.get("sensed_mean")), fmt(w.get("link_fraction")),
                fmt(w.get("obstacles_in_range_mean"))]
        print("| " + " | ".join(row) + " |")
    print()

    # Thread speed-up, paired by round.
    lines = []
    for n, m in sorted({c[:2] for c in cases}):
        for impl in impls:
            one, two = rate.get((n, m, 1, impl)), rate.get((n, m, 2, impl))
            if one and two:
                r = paired_ratio(two, one)
                if r:
                    lines.append(f"- {impl}, N = {n}, M = {m}: {ratio_range(r)}")
    if lines:
        print("Thread speed-up, 1 -> 2 threads (agent-steps/s ratio, paired by round):\n")
        print("\n".join(lines) + "\n")

    # The targets, where this run has the workload.
    verdict = lambda ok: "met" if ok else "**missed**"
    out = []
    r4 = rate.get((10000, 10000, 2, "iapf"))
    if r4:
        v = statistics.median(r4.values())
        out.append(f"| N = M = 10^4, 2 threads: >= 3e6 agent-steps/s | {v:.3g} | "
                   f"{verdict(v >= TARGET_RATE_1E4)} |")
        lto = rate.get((10000, 10000, 2, "rvo2-lto"))
        if lto:
            r = statistics.median(paired_ratio(r4, lto))
            out.append(f"| ... and >= 5x RVO2-3D LTO in the same run | {r:.3g}x | "
                       f"{verdict(r >= TARGET_VS_RVO2)} |")
    r5 = rate.get((100000, 100000, 2, "iapf"))
    if r5:
        v = statistics.median(r5.values())
        mem = max(peak[(100000, 100000, 2, "iapf")])
        out.append(f"| N = M = 10^5: >= 1.5e6 agent-steps/s | {v:.3g} | "
                   f"{verdict(v >= TARGET_RATE_1E5)} |")
        out.append(f"| N = M = 10^5: memory <= 2 GB (peak RSS) | {mem:.0f} MB | "
                   f"{verdict(mem <= TARGET_MEMORY_1E5)} |")
    one, two = rate.get((10000, 10000, 1, "iapf")), rate.get((10000, 10000, 2, "iapf"))
    if one and two:
        r = statistics.median(paired_ratio(two, one))
        out.append(f"| 1 -> 2 threads >= 1.8x (N = M = 10^4) | {r:.3g}x | "
                   f"{verdict(r >= TARGET_THREADS)} |")
    if out:
        print("Issue 12's swarm targets (medians):\n")
        print("| target | measured | verdict |")
        print("|---|---|---|")
        print("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
