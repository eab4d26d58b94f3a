#!/ usr / bin / env python3
"""Scaling plot for docs/performance.md from iapf_bench's JSON (simulator_step rows).

  plot_scaling.py BENCH.json OUT.png

Left: wall time per simulator step against M (obstacles) for each N, broadphase, 1 thread, with
the all-pairs reference where measured. Right: agent-steps per second against N for M = 1000,
1 and 2 threads. Medians of the repetitions;
error bars span best to worst.
"""
import json
import re
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PATTERN = re.compile(r"simulator_step/double/N:(\d+)/M:(\d+)/threads:(\d+)/broadphase:(\d)"
                     r"/metrics:(\d)")


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        m = PATTERN.match(b["run_name"])
        if not m:
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        key = tuple(int(g) for g in m.groups())
        # real_time is per iteration (one step of N UAVs): N agent-steps per real_time.
        runs.setdefault(key, []).append((b["real_time"] * scale, key[0]))
    return runs


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    runs = load(argv[0])
    if not runs:
        sys.exit(f"plot_scaling.py: no simulator_step rows in {argv[0]}")
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    for n in sorted({k[0] for k in runs}):
        for bp, metrics, style, tag in ((1, 1, "-o", ""), (1, 0, ":s", ", metrics off"),
                                        (0, 1, "--x", ", all pairs")):
            pts = sorted((k[1], [t for t, _ in v]) for k, v in runs.items()
                         if k[0] == n and k[2] == 1 and k[3] == bp and k[4] == metrics)
            if not pts:
                continue
            ms = [m for m, _ in pts]
            med = [statistics.median(t) * 1e3 for _, t in pts]
            lo = [med[i] - min(t) * 1e3 for i, (_, t) in enumerate(pts)]
            hi = [max(t) * 1e3 - med[i] for i, (_, t) in enumerate(pts)]
            left.errorbar(ms, med, yerr=[lo, hi], fmt=style, capsize=2,
                          label=f"N = {n}{tag}")
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("M obstacles")
    left.set_ylabel("wall time per step [ms]")
    left.set_title("step time vs M (1 thread)")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=7)

    for threads, style in ((1, "-o"), (2, "-s")):
        pts = sorted((k[0], v) for k, v in runs.items()
                     if k[1] == 1000 and k[2] == threads and k[3] == 1 and k[4] == 1)
        if not pts:
            continue
        ns = [n for n, _ in pts]
        rates = [statistics.median(a / t for t, a in v) for _, v in pts]
        right.plot(ns, rates, style, label=f"{threads} thread{'s' if threads > 1 else ''}")
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("N UAVs (M = 1000)")
    right.set_ylabel("agent-steps / s")
    right.set_title("throughput vs N (broadphase)")
    right.grid(True, which="both", alpha=0.3)
    right.legend(fontsize=8)
    fig.suptitle("iapf Simulator<double>::step, 1 body per (50 m)^3", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[1], dpi=110)
    print(f"plot_scaling.py: wrote {argv[1]}")


if __name__ == "__main__":
    main(sys.argv[1:])
