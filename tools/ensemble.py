#!/usr/bin/env python3
"""Ensembles of the paper's diamond scenarios: seeded perturbations of the starts, three time
steps, runs of fixed length; and the paired A1-A4 comparison on the random missions of
tools/missions.py. The statistics (quantiles, Wilson and bootstrap intervals) that
tools/reproduce.py puts into docs/reproduction.md.

    .venv/bin/python tools/ensemble.py --sim build/iapf_sim --out out/reproduce/ensemble.csv

writes one CSV row per run (reproduce.py does this itself; the command is for looking at the
raw rows). Every run is `iapf_sim --threads 1`, as many at a time as there are cores; a row
depends only on (scenario, variant, algorithm, dt, seed), so the CSV is the same whatever the
order in which the runs finish (it is sorted before it is written).

The perturbation: every coordinate of every UAV's start position is moved by an independent
N(0, SIGMA^2) draw, SIGMA = 0.5 m (the hover-position error of a GNSS-positioned multirotor is of
this order), from random.Random("iapf-ensemble/<seed>"). The same seed moves the starts of every
scenario, algorithm and dt alike, so runs with the same seed are paired: diamond and
diamond_crossing (which differ only in the moving sphere's path) start from the same points, and
A3 and A4 fly from the same starts.
"""

from __future__ import annotations

import csv
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import compare  # noqa: E402
import missions  # noqa: E402

SIGMA = 0.5            # m: standard deviation of each start coordinate's perturbation
DTS = (0.01, 0.025, 0.05)
DURATION = 200.0       # s: fixed run length (no stop at arrival); the paper's times are 80 and 100 s
RECORD_INTERVAL = 0.5  # s
SEEDS = 50
ALGORITHMS = ("A1", "A2", "A3", "A4", "a3_static_repulsion")
FIRST_SPHERE = 4       # obstacles[4]: Table 1's sphere 1, (135, 365, 95)
STAGNATION_RADIUS = 60.0
WINDOW_TAIL = 5.0      # s: the moving-obstacle window extends this long after it leaves

# (name, file, extra iapf_sim arguments). diamond/diamond_crossing are paired per seed.
VARIANTS = {
    "literal": [("diamond_literal", "scenarios/diamond_literal.yaml", [])],
    "chosen": [("diamond", "scenarios/diamond.yaml", []),
               ("diamond_crossing", "scenarios/diamond_crossing.yaml", [])],
    # the chosen scenarios without their vehicle limit (the library's 1e6 m/s^2 stand-in for
    # the paper's unbounded u): what the 2 g limit of issue 11 changes
    "unbounded": [("diamond_unbounded", "scenarios/diamond.yaml",
                   ["--set", "controller.max_acceleration=1e6"]),
                  ("diamond_crossing_unbounded", "scenarios/diamond_crossing.yaml",
                   ["--set", "controller.max_acceleration=1e6"])],
}

FIELDS = ["scenario", "algorithm", "dt", "seed", "status", "n_uavs", "n_arrived", "arrived",
          "stagnated", "stagnated_near_sphere", "uav_collision", "obstacle_collision",
          "min_separation", "min_clearance_static", "min_clearance_moving", "recovery",
          "recovery_after", "consensus", "final_formation_error", "peak_acceleration",
          "time_at_limit", "velocity_change", "velocity_change_before"]


# ----------------------------------------------------------------------------- perturbation

def start_positions(path):
    """The UAVs' start positions of a scenario file (read with PyYAML)."""
    import yaml
    with open(os.path.join(ROOT, path)) as f:
        sc = yaml.safe_load(f)
    return [list(map(float, u["position"])) for u in sc["uavs"]], sc


def perturbed(starts, seed):
    rng = random.Random(f"iapf-ensemble/{seed}")
    return [[x + rng.gauss(0.0, SIGMA) for x in p] for p in starts]


def start_args(starts):
    out = []
    for k, p in enumerate(starts):
        out += ["--set", f"uavs[{k}].position=[{p[0]!r},{p[1]!r},{p[2]!r}]"]
    return out


# ----------------------------------------------------------------------------- one run

def measures(s, sphere_centre):
    """One CSV row's numbers from a summary.json."""
    uavs = s.get("uavs") or []
    col = s.get("collisions") or {}
    rec = s.get("formation_recovery") or {}
    near = 0
    for u in uavs:
        p = u.get("stagnation_position")
        if u.get("stagnated") and isinstance(p, list) and sphere_centre is not None:
            if math.dist(p, sphere_centre) <= STAGNATION_RADIUS:
                near = 1
    n_arr = sum(1 for u in uavs if u.get("arrived"))
    sep = (s.get("min_separation") or {}).get("distance")
    ctl = s.get("control") or {}
    return {
        "status": "ok", "n_uavs": len(uavs), "n_arrived": n_arr,
        "arrived": int(bool(uavs) and n_arr == len(uavs)),
        "stagnated": int(any(u.get("stagnated") for u in uavs)),
        "stagnated_near_sphere": near,
        "uav_collision": int(((col.get("uav_uav") or {}).get("count") or 0) > 0),
        "obstacle_collision": int(((col.get("uav_obstacle") or {}).get("count") or 0) > 0),
        "min_separation": sep,
        "min_clearance_static": compare.static_clearance(s),
        "min_clearance_moving": compare.moving_clearance(s),
        "recovery": compare.num(rec.get("time")),
        "recovery_after": compare.num(rec.get("after_encounter")),
        "consensus": compare.num(s.get("velocity_consensus_time")),
        "final_formation_error": compare.num(s.get("final_formation_error")),
        "peak_acceleration": ctl.get("peak_acceleration"),
        "time_at_limit": ctl.get("max_time_at_limit"),
    }


def moving_effect(cross, base):
    """How much the moving obstacle changed the velocities, from two plot_run.Run objects of
    runs that differ only in the moving obstacle's path (diamond_crossing and diamond, same
    starts, algorithm and dt): before it comes within the encounter distance of a UAV both are
    identical. Returns dict(window=(t0, t1), peak, time, uav, series=(t, dev), before) or None
    when the moving obstacle never comes within the encounter distance."""
    import numpy as np
    intervals = cross.moving_near_intervals()
    if not intervals:
        return None
    t0 = intervals[0][0]
    t1 = intervals[-1][1] + WINDOW_TAIL
    common = sorted(set(cross.uavs) & set(base.uavs))
    tc = cross.traj[common[0]]["t"]
    t_end = min(min(cross.traj[u]["t"][-1] for u in common),
                min(base.traj[u]["t"][-1] for u in common))
    t = tc[tc <= t_end]
    dev = np.zeros(len(t))
    who = np.zeros(len(t), dtype=int)
    for u in common:
        d = np.sqrt(sum((np.interp(t, cross.traj[u]["t"], cross.traj[u][c])
                         - np.interp(t, base.traj[u]["t"], base.traj[u][c])) ** 2
                        for c in ("vx", "vy", "vz")))
        who = np.where(d > dev, u, who)
        dev = np.maximum(dev, d)
    inside = (t >= t0) & (t <= t1)
    if not inside.any():
        return None
    i = int(np.argmax(np.where(inside, dev, -1.0)))
    before = dev[t < t0]
    return {"window": (float(t0), float(min(t1, t_end))), "peak": float(dev[i]),
            "time": float(t[i]), "uav": int(who[i]), "series": (t, dev),
            "before": float(before.max()) if len(before) else 0.0}


def run_job(sim, variant, algorithm, dt, seed, tmp):
    """All scenarios of `variant` for one (algorithm, dt, seed): a list of CSV rows."""
    import plot_run
    rows, dirs = [], []
    for name, path, extra in VARIANTS[variant]:
        starts, sc = start_positions(path)
        obs = sc.get("obstacles") or []
        centre = obs[FIRST_SPHERE]["position"] if len(obs) > FIRST_SPHERE else None
        out = os.path.join(tmp, f"{name}-{algorithm}-{dt}-{seed}")
        cmd = [sim, os.path.join(ROOT, path), "--algorithm", algorithm, "--out", out, "--quiet",
               "--threads", "1", "--pairs", "none", "--dt", repr(dt), "--duration",
               repr(DURATION), "--record-interval", repr(RECORD_INTERVAL),
               "--set", "stop.when_all_arrived=false", *extra,
               *start_args(perturbed(starts, seed))]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        row = {"scenario": name, "algorithm": algorithm, "dt": dt, "seed": seed}
        summary = os.path.join(out, "summary.json")
        if proc.returncode != 0 or not os.path.exists(summary):
            row["status"] = f"error {proc.returncode}: {proc.stderr.strip()[:200]}"
        else:
            with open(summary) as f:
                row.update(measures(json.load(f), centre))
        rows.append(row)
        dirs.append(out)
    if len(rows) == 2 and all(r["status"] == "ok" for r in rows):
        eff = moving_effect(plot_run.Run(dirs[1]), plot_run.Run(dirs[0]))
        if eff:
            rows[1]["velocity_change"] = round(eff["peak"], 6)
            rows[1]["velocity_change_before"] = round(eff["before"], 6)
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
    return rows


def run_ensemble(sim, variants=("literal", "chosen", "unbounded"), algorithms=ALGORITHMS,
                 dts=DTS, seeds=SEEDS, jobs=0, log=sys.stderr):
    """Every run; returns the rows sorted by (scenario, algorithm, dt, seed)."""
    todo = [(v, a, dt, k) for v in variants for a in algorithms for dt in dts
            for k in range(seeds)]
    jobs = jobs or os.cpu_count() or 1
    rows = []
    with tempfile.TemporaryDirectory(prefix="iapf-ensemble-") as tmp, ThreadPoolExecutor(jobs) as ex:
        futs = [ex.submit(run_job, sim, *t, tmp) for t in todo]
        for i, fut in enumerate(futs, 1):
            rows += fut.result()
            if log and (i % 100 == 0 or i == len(futs)):
                print(f"\rensemble: {i}/{len(futs)} jobs", end="", file=log, flush=True)
    if log:
        print(file=log)
    rows.sort(key=lambda r: (r["scenario"], r["algorithm"], r["dt"], r["seed"]))
    return rows


def write_csv(rows, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in FIELDS})


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["dt"] = float(r["dt"])
        r["seed"] = int(r["seed"])
        for k in FIELDS[5:]:
            v = r.get(k, "")
            r[k] = None if v in ("", None) else float(v)
    return rows


# ----------------------------------------------------------------------------- missions

def run_missions(sim, count, seed, algorithms, extra=(), jobs=0, log=sys.stderr):
    """tools/missions.py's missions 0..count-1 of `seed` under every algorithm: its rows."""
    ms = [missions.mission(k, seed) for k in range(count)]
    jobs = jobs or os.cpu_count() or 1
    rows = []
    with tempfile.TemporaryDirectory(prefix="iapf-ranking-") as tmp, ThreadPoolExecutor(jobs) as ex:
        futs = [ex.submit(missions.run_one, sim, m, a, __import__("pathlib").Path(tmp),
                          list(extra)) for m in ms for a in algorithms]
        for i, fut in enumerate(futs, 1):
            rows.append(fut.result())
            if log and (i % 50 == 0 or i == len(futs)):
                print(f"\rranking: {i}/{len(futs)} runs", end="", file=log, flush=True)
    if log:
        print(file=log)
    rows.sort(key=lambda r: (int(r["mission"]), r["algorithm"]))
    return rows


# ----------------------------------------------------------------------------- statistics

wilson = missions.wilson


def quantile(xs, q):
    """Linear-interpolation quantile of a sorted list; +inf entries count as the largest."""
    n = len(xs)
    if n == 0:
        return float("nan")
    pos = q * (n - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    a, b = xs[lo], xs[hi]
    if math.isinf(a) or math.isinf(b):
        return b if pos - lo > 0 else a
    return a + (b - a) * (pos - lo)


def spread(values, digits=2, never="never"):
    """'median [5 %, 95 %]' of values, None counting as +inf (printed as `never`)."""
    xs = sorted(math.inf if v is None else float(v) for v in values)
    if not xs:
        return "-"

    def f(x):
        return never if math.isinf(x) else f"{x:.{digits}f}"
    return f"{f(quantile(xs, 0.5))} [{f(quantile(xs, 0.05))}, {f(quantile(xs, 0.95))}]"


def share(k, n):
    """'k/n = p % [lo, hi]' with the 95 % Wilson interval."""
    if n == 0:
        return "-"
    lo, hi = wilson(k, n)
    return f"{k}/{n} = {100 * k / n:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def bootstrap_mean_diff(pairs, reps=2000, seed=15):
    """Mean of a - b over paired (a, b) and its 95 % percentile bootstrap interval."""
    if not pairs:
        return (float("nan"),) * 3
    rng = random.Random(seed)
    d = [a - b for a, b in pairs]
    n = len(d)
    means = sorted(sum(d[rng.randrange(n)] for _ in range(n)) / n for _ in range(reps))
    return (sum(d) / n, means[int(0.025 * reps)], means[int(0.975 * reps) - 1])


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sim", help="iapf_sim binary (default: build/iapf_sim)")
    ap.add_argument("--out", required=True, help="CSV file to write")
    ap.add_argument("--seeds", type=int, default=SEEDS)
    ap.add_argument("--variants", default="literal,chosen,unbounded")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS))
    a = ap.parse_args(argv)
    try:
        sim = compare.resolve_sim(a.sim)
    except compare.CompareError as e:
        print(f"ensemble: error: {e}", file=sys.stderr)
        return 2
    rows = run_ensemble(sim, a.variants.split(","), a.algorithms.split(","), seeds=a.seeds)
    write_csv(rows, a.out)
    bad = [r for r in rows if r.get("status") != "ok"]
    print(f"ensemble: {len(rows)} runs, {len(bad)} failed -> {a.out}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
