#!/usr/bin/env python3
"""1 000 diamond runs through python -m iapf.sweep on a local Dask cluster of 1 and 2 workers.

    PYTHONPATH=build/python .venv/bin/python bench/python_sweep.py [--runs 1000] [--repeat 3]
                                                                   [--workers 1,2]

Each round runs the same spec (scenarios/diamond.yaml to arrival, seeds 0..runs-1 written into
sensing.seed: distinct runs, equal physics) with --fresh on each worker count, alternating the
counts so that a change in the machine's load hits both. Reported per worker count: the median
of the compute time (first submit to last result) and of the total (cluster start included),
and the ratio of the medians against 1 worker; the CPU seconds of the worker processes and of
this process (client and scheduler), which bound the speed-up on an idle machine. Prints the
load average before and after (the machine is shared: read the ratios with it).
"""
import argparse
import os
import resource
import statistics
import sys
import tempfile
from pathlib import Path

from iapf import sweep

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--workers", default="1,2")
    a = ap.parse_args(argv)
    counts = [int(w) for w in a.workers.split(",")]
    load = [os.getloadavg()]
    with tempfile.TemporaryDirectory() as tmp:
        spec_file = Path(tmp) / "bench.yaml"
        spec_file.write_text(f"scenario: {ROOT / 'scenarios' / 'diamond.yaml'}\n"
                             f"seeds: {{count: {a.runs}}}\nseed_keys: [sensing.seed]\nout: out\n")
        spec = sweep.load_spec(spec_file)
        times = {w: {"compute": [], "total": [], "client_cpu": [], "worker_cpu": []}
                 for w in counts}
        for r in range(a.repeat):
            for w in counts:
                self0 = resource.getrusage(resource.RUSAGE_SELF)
                kids0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                s = sweep.run_sweep(spec, workers=w, fresh=True, progress=False,
                                    log=open(os.devnull, "w"))
                self1 = resource.getrusage(resource.RUSAGE_SELF)
                kids1 = resource.getrusage(resource.RUSAGE_CHILDREN)  # the workers, reaped
                cpu = lambda a, b: (b.ru_utime - a.ru_utime) + (b.ru_stime - a.ru_stime)  # noqa
                times[w]["client_cpu"].append(cpu(self0, self1))
                times[w]["worker_cpu"].append(cpu(kids0, kids1))
                assert s["ran"] == a.runs and s["failed"] == 0 and s["workers"] == w, s
                times[w]["compute"].append(s["compute_seconds"])
                times[w]["total"].append(s["compute_seconds"] + s["start_seconds"])
                print(f"round {r + 1}, {w} worker(s): compute {s['compute_seconds']:.2f} s, "
                      f"start {s['start_seconds']:.2f} s, load {os.getloadavg()[0]:.2f}",
                      file=sys.stderr)
    load.append(os.getloadavg())
    base = statistics.median(times[counts[0]]["compute"])
    base_total = statistics.median(times[counts[0]]["total"])
    print(f"| workers | compute (median of {a.repeat}) | runs/s | speed-up | total incl. "
          f"cluster start | speed-up | worker CPU | client + scheduler CPU |")
    print("|---|---|---|---|---|---|---|---|")
    for w in counts:
        c = statistics.median(times[w]["compute"])
        t = statistics.median(times[w]["total"])
        wc = statistics.median(times[w]["worker_cpu"])
        cc = statistics.median(times[w]["client_cpu"])
        print(f"| {w} | {c:.2f} s | {a.runs / c:.0f} | {base / c:.2f}x | {t:.2f} s | "
              f"{base_total / t:.2f}x | {wc:.1f} s | {cc:.1f} s |")
    print(f"\nload average (1, 5, 15 min) before: {' '.join(f'{x:.2f}' for x in load[0])}; "
          f"after: {' '.join(f'{x:.2f}' for x in load[1])}; {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
