#!/usr/bin/env python3
"""Seeded random missions for iapf_sim, and the robustness table of docs/robustness.md.

  python3 tools/missions.py generate --count 1000 --seed 1 --out missions/
  python3 tools/missions.py run --count 1000 --seed 1 --algorithms A1,A2,A3,A4,robust \
      --sim build/iapf_sim --out runs/robustness
  python3 tools/missions.py table runs/robustness/results.csv [--by n,obstacles,graph]
  .venv/bin/python tools/missions.py plot runs/robustness/results.csv --out arrival.png

`run` generates the missions (the same as `generate` for the same --count/--seed), runs every
mission under every algorithm with `iapf_sim` on all cores (one process per run, --threads 1),
and writes one row per run to OUT/results.csv, then the table to OUT/table.md. A run that was
already recorded in results.csv is skipped (resume after an interruption).

The envelope (docs/robustness.md lists it too) is built from scenarios/diamond.yaml's parameters:
N in {3, 4, 6, 9, 12, 16, 25}; line, V, diamond, grid or ring formations with 20-40 m spacing;
300-800 m routes in any heading at 60-140 m altitude; 0-30 mixed static spheres, ground
cylinders and hemispheres of radius 5-40 m on and near the route; 0-3 moving spheres crossing
it; ring, nearest-neighbour or complete graphs; duration = route / v_max * 3 + 60 s.

Only the standard library: the scenarios are written as JSON, which is YAML.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

SIZES = [3, 4, 6, 9, 12, 16, 25]
FORMATIONS = ["line", "V", "diamond", "grid", "ring"]
GRAPHS = ["ring", "nearest", "complete"]
V_MAX = 10.0  # dynamics.max_speed of scenarios/diamond.yaml [m/s]
CLEAR_START = 10.0  # [m] obstacle surfaces stay this far from every start and target

RESULT_FIELDS = [
    "mission", "seed", "algorithm", "n", "formation", "graph", "obstacles", "moving",
    "route", "duration", "status", "arrived", "uav_collision", "obstacle_collision",
    "trapped", "arrival_time", "min_separation", "min_clearance", "formation_recovered",
    "recovery_after_encounter", "final_formation_error", "formation_restored",
    "peak_acceleration", "acceleration_limit",
    "time_at_limit", "simulated_time", "wall_seconds",
]


# ----------------------------------------------------------------------------- generation

def formation_offsets(kind: str, n: int, spacing: float) -> list[tuple[float, float, float]]:
    """Offsets in the formation frame: x along the route, y to the left, z up; centred."""
    pts: list[tuple[float, float, float]] = []
    if kind == "line":  # abreast, across the route
        pts = [(0.0, (k - (n - 1) / 2) * spacing, 0.0) for k in range(n)]
    elif kind == "V":
        pts = [(0.0, 0.0, 0.0)]
        for k in range(1, n):
            rank, side = (k + 1) // 2, 1 if k % 2 else -1
            pts.append((-rank * spacing * 0.7071, side * rank * spacing * 0.7071, 0.0))
    elif kind == "diamond":  # the paper's diamond, repeated in layers for n > 4
        base = [(0, 0, 0.866), (-0.3536, -0.3536, 0), (0.3536, 0.3536, 0), (0, 0, -0.866)]
        for k in range(n):
            layer, (a, b, c) = k // 4, base[k % 4]
            pts.append((a * spacing - 1.5 * layer * spacing, b * spacing, c * spacing))
    elif kind == "grid":
        cols = math.ceil(math.sqrt(n))
        pts = [(-(k // cols) * spacing, (k % cols) * spacing, 0.0) for k in range(n)]
    elif kind == "ring":
        radius = spacing / (2 * math.sin(math.pi / n)) if n > 1 else 0.0
        pts = [(0.0, radius * math.cos(2 * math.pi * k / n), radius * math.sin(2 * math.pi * k / n))
               for k in range(n)]
    cx = sum(p[0] for p in pts) / n
    cy = sum(p[1] for p in pts) / n
    cz = sum(p[2] for p in pts) / n
    return [(p[0] - cx, p[1] - cy, p[2] - cz) for p in pts]


def graph_edges(kind: str, offsets, rng: random.Random) -> list[list[float]]:
    n = len(offsets)
    pairs: set[tuple[int, int]] = set()
    if kind == "complete":
        pairs = {(i, j) for i in range(n) for j in range(i + 1, n)}
    elif kind == "ring":
        pairs = {tuple(sorted((i, (i + 1) % n))) for i in range(n) if n > 1}
        if n == 2:
            pairs = {(0, 1)}
    else:  # each UAV to its 2 nearest by offset, undirected, joined into one component
        for i in range(n):
            d = sorted((math.dist(offsets[i], offsets[j]), j) for j in range(n) if j != i)
            for _, j in d[:2]:
                pairs.add((min(i, j), max(i, j)))
        while True:  # connect the component of UAV 0 to the nearest UAV outside it
            comp, grow = {0}, True
            while grow:
                grow = False
                for i, j in pairs:
                    if (i in comp) != (j in comp):
                        comp |= {i, j}
                        grow = True
            if len(comp) == n:
                break
            _, i, j = min((math.dist(offsets[i], offsets[j]), i, j)
                          for i in comp for j in range(n) if j not in comp)
            pairs.add((min(i, j), max(i, j)))
    weight = rng.choice([1.0, 2.0])
    return [[i + 1, j + 1, weight] for i, j in sorted(pairs)]  # 1-based ids


def surface_distance(ob: dict, p) -> float:
    """Signed distance from p to an obstacle as the generator writes it (closed form)."""
    x, y, z = (p[k] - ob["position"][k] for k in range(3))
    r = ob["radius"]
    if ob["type"] == "sphere":
        return math.sqrt(x * x + y * y + z * z) - r
    if ob["type"] == "hemisphere":
        if z >= 0:
            return math.sqrt(x * x + y * y + z * z) - r
        rho = math.sqrt(x * x + y * y)
        return math.hypot(max(rho - r, 0.0), z)
    h = ob["height"]
    rho = math.sqrt(x * x + y * y)
    dr, dz = rho - r, max(-z, z - h, 0.0)
    if dr <= 0 and 0 <= z <= h:
        return max(dr, -z, z - h)
    return math.hypot(max(dr, 0.0), dz)


# The envelope's knobs; `run --envelope KEY=VALUE` changes them (a variant of the suite). With the
# defaults the missions are exactly issue 10's envelope.
ENVELOPE = {
    "max_obstacles": 30,     # static obstacles per mission, uniform in 0..this
    "max_moving": 3,         # moving spheres, uniform in 0..this
    "moving_speed": 6.0,     # [m/s] moving spheres' largest speed (uniform from 1)
    "lateral": 25.0,         # [m] obstacles' lateral spread beyond half the formation width
    "start_speed": 0.0,      # [m/s] the formation's initial speed along the route
    "min_radius": 5.0,       # [m] obstacle radii, uniform in [min_radius, max_radius]
    "max_radius": 40.0,
}


def mission(index: int, seed: int, envelope: dict | None = None) -> dict:
    """Mission `index` of the suite with base `seed`: a complete scenario (a dict) plus facts."""
    env = dict(ENVELOPE, **(envelope or {}))
    rng = random.Random(f"iapf-mission/{seed}/{index}")
    n = rng.choice(SIZES)
    kind = rng.choice(FORMATIONS)
    graph = rng.choice(GRAPHS)
    spacing = rng.uniform(20.0, 40.0)
    route = rng.uniform(300.0, 800.0)
    heading = rng.uniform(0.0, 2 * math.pi)
    altitude = rng.uniform(60.0, 140.0)
    climb = rng.uniform(-20.0, 20.0)
    fwd = (math.cos(heading), math.sin(heading), 0.0)
    left = (-math.sin(heading), math.cos(heading), 0.0)
    start_c = (rng.uniform(-200, 200), rng.uniform(-200, 200), altitude)
    goal_c = (start_c[0] + route * fwd[0], start_c[1] + route * fwd[1], altitude + climb)

    local = formation_offsets(kind, n, spacing)
    offsets = [tuple(a * fwd[k] + b * left[k] + (c if k == 2 else 0.0) for k in range(3))
               for a, b, c in local]
    starts = [tuple(start_c[k] + o[k] for k in range(3)) for o in offsets]
    targets = [tuple(goal_c[k] + o[k] for k in range(3)) for o in offsets]
    width = max((math.hypot(o[0], o[1]) for o in offsets), default=0.0)
    fixed = starts + targets

    def clear(ob: dict) -> bool:
        return all(surface_distance(ob, p) > CLEAR_START for p in fixed)

    obstacles: list[dict] = []
    count = rng.randint(0, int(env["max_obstacles"]))
    tries = 0
    while len(obstacles) < count and tries < 2000:
        tries += 1
        shape = rng.choice(["sphere", "cylinder", "hemisphere"])
        radius = rng.uniform(env["min_radius"], env["max_radius"])
        s = rng.uniform(0.0, 1.0) * route
        lateral = rng.gauss(0.0, width / 2 + env["lateral"])
        cx = start_c[0] + s * fwd[0] + lateral * left[0]
        cy = start_c[1] + s * fwd[1] + lateral * left[1]
        z_route = altitude + climb * s / route
        if shape == "sphere":
            ob = {"type": "sphere", "position": [cx, cy, z_route + rng.uniform(-30, 30)],
                  "radius": radius}
        elif shape == "cylinder":
            ob = {"type": "cylinder", "position": [cx, cy, 0.0], "radius": radius,
                  "height": rng.uniform(0.6, 2.5) * z_route}
        else:  # a dome on the ground; near the route only when it is large or the route is low
            ob = {"type": "hemisphere", "position": [cx, cy, 0.0],
                  "radius": rng.uniform(max(env["min_radius"], min(env["max_radius"], z_route - 40)),
                                        env["max_radius"])}
        if clear(ob):
            obstacles.append(ob)

    moving = rng.randint(0, int(env["max_moving"]))
    for _ in range(moving):
        for _attempt in range(100):
            radius = rng.uniform(5.0, 20.0)
            speed = rng.uniform(1.0, env["moving_speed"])
            s = rng.uniform(0.2, 0.8) * route
            t_pass = s / V_MAX  # when the formation gets there at cruise speed
            side = rng.choice([-1.0, 1.0])
            half = speed * t_pass * rng.uniform(0.6, 1.4)  # crosses about when the UAVs pass
            reach = max(half, width + radius + 40.0)
            z = altitude + climb * s / route + rng.uniform(-15, 15)
            c = (start_c[0] + s * fwd[0], start_c[1] + s * fwd[1])
            a = [c[0] - side * reach * left[0], c[1] - side * reach * left[1], z]
            b = [c[0] + side * (width + radius + 60.0) * left[0],
                 c[1] + side * (width + radius + 60.0) * left[1], z]
            ob = {"type": "sphere", "position": a, "radius": radius,
                  "motion": {"to": b, "speed": speed}}
            end = dict(ob, position=b)
            if clear(ob) and clear(end):
                obstacles.append(ob)
                break

    duration = route / V_MAX * 3 + 60.0
    v0 = [env["start_speed"] * fwd[0], env["start_speed"] * fwd[1], 0.0]
    uavs = [{"position": list(starts[k]), "velocity": list(v0),
             "target": list(targets[k]), "offset": list(offsets[k])} for k in range(n)]
    scenario = {
        "name": f"mission-{seed}-{index}",
        "algorithm": "A4",
        "time": {"dt": 0.05, "duration": round(duration, 3), "record_interval": 5.0},
        "stop": {"when_all_arrived": True, "arrival_tolerance": 2.0, "arrival_speed": 1.0,
                 "hold_time": 5.0},
        "safety": {"uav_separation": 2.0},
        "dynamics": {"max_speed": V_MAX},
        "controller": {
            "gains": {"gamma1": 0.001, "gamma2": 0.5, "gamma3": 1.0},
            "attractive": {"switch_distance": 40.0},
            "repulsive": {"d_min": 2.0, "d_max": 20.0, "q": 0.5},
            "inter_uav": {"d_min": 5.0, "d_max": 100.0, "attraction": "deviation",
                          "inner_region": "barrier"},
            "scales": {"length_unit": 10.0},
            "velocity_damping": 1.0,
            "unlinked": {"weight": 1.0, "distance": 10.0},
        },
        "uavs": uavs,
        "graph": {"undirected": True, "edges": graph_edges(graph, offsets, rng)} if n > 1 else
                 {"undirected": True, "edges": []},
        "obstacles": obstacles,
    }
    facts = {"mission": index, "seed": seed, "n": n, "formation": kind, "graph": graph,
             "obstacles": len(obstacles), "moving": sum("motion" in o for o in obstacles),
             "route": round(route, 1), "duration": round(duration, 3)}
    return {"scenario": scenario, "facts": facts}


# ----------------------------------------------------------------------------- running

def run_one(sim: str, m: dict, algorithm: str, workdir: Path, extra: list[str]) -> dict:
    sc, facts = m["scenario"], m["facts"]
    tag = f"{facts['mission']}-{algorithm}"
    path = workdir / f"{tag}.yaml"
    out = workdir / tag
    path.write_text(json.dumps(sc))
    t0 = time.perf_counter()
    proc = subprocess.run([sim, str(path), "--algorithm", algorithm, "--out", str(out), "--quiet",
                           "--threads", "1", "--pairs", "none", *extra],
                          capture_output=True, text=True)
    wall = time.perf_counter() - t0
    row = dict(facts, algorithm=algorithm, wall_seconds=round(wall, 3))
    summary = out / "summary.json"
    if proc.returncode != 0 or not summary.exists():
        row["status"] = f"error {proc.returncode}: {proc.stderr.strip()[:200]}"
        return row
    s = json.loads(summary.read_text())
    shutil.rmtree(out, ignore_errors=True)
    path.unlink(missing_ok=True)
    arrivals = [u["arrival_time"] for u in s["uavs"]]
    sep = s["min_separation"]["distance"]
    clr = s["min_clearance"]["distance"]
    rec = s.get("formation_recovery") or {}
    # A collision at a sample, or between two (each step's swept segment, issue 13).
    between = s["collisions"].get("between_steps") or {}
    row.update(
        status="ok",
        arrived=int(all(a is not None for a in arrivals)),
        uav_collision=int((sep is not None and sep < s["thresholds"]["safety_distance"]) or
                          (between.get("uav_uav") or {}).get("count", 0) > 0),
        obstacle_collision=int((clr is not None and clr <= 0) or
                               (between.get("uav_obstacle") or {}).get("count", 0) > 0),
        trapped=int(bool(s.get("trapped"))),
        arrival_time=max(arrivals) if all(a is not None for a in arrivals) else "",
        min_separation="" if sep is None else round(sep, 4),
        min_clearance="" if clr is None else round(clr, 4),
        formation_recovered=int(rec.get("time") is not None),
        recovery_after_encounter="" if rec.get("after_encounter") is None
        else rec["after_encounter"],
        final_formation_error=s.get("final_formation_error"),
        # restored: the formation error is within tolerance at the end (the CLI's "recovered
        # after the last encounter" cannot exist when a target lies inside an obstacle's band)
        formation_restored=int(s.get("final_formation_error") is not None and
                               s["final_formation_error"] <= s["thresholds"]["formation_tolerance"]),
        peak_acceleration=s["control"]["peak_acceleration"],
        acceleration_limit=s["control"]["acceleration_limit"],
        time_at_limit=s["control"]["max_time_at_limit"],
        simulated_time=s["simulated_time"],
    )
    return row


def done_keys(results: Path) -> set[tuple[str, str]]:
    if not results.exists():
        return set()
    with results.open() as f:
        return {(r["mission"], r["algorithm"]) for r in csv.DictReader(f) if r["status"] == "ok"}


def cmd_run(a) -> int:
    sim = a.sim or shutil.which("iapf_sim")
    if not sim or not os.access(sim, os.X_OK):
        print(f"missions.py: error: --sim: no iapf_sim executable at {sim!r}", file=sys.stderr)
        return 2
    algorithms = [x for x in a.algorithms.split(",") if x]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    results = out / "results.csv"
    done = done_keys(results)
    envelope = parse_envelope(a.envelope)
    missions = [mission(k, a.seed, envelope) for k in range(a.count)]
    todo = [(m, alg) for m in missions for alg in algorithms
            if (str(m["facts"]["mission"]), alg) not in done]
    fresh = not results.exists()
    jobs = a.jobs or os.cpu_count() or 1
    extra = [x for s in a.set for x in ("--set", s)]
    print(f"{len(todo)} runs to do ({len(done)} already in {results}), {jobs} at a time",
          file=sys.stderr)
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="iapf-missions-") as tmp, \
            results.open("a", newline="") as f, ThreadPoolExecutor(jobs) as pool:
        w = csv.DictWriter(f, fieldnames=RESULT_FIELDS, extrasaction="ignore")
        if fresh:
            w.writeheader()
        futures = [pool.submit(run_one, sim, m, alg, Path(tmp), extra) for m, alg in todo]
        for k, fut in enumerate(as_completed(futures), 1):
            w.writerow(fut.result())
            f.flush()
            if k % 20 == 0 or k == len(futures):
                el = time.time() - t0
                print(f"\r{k}/{len(futures)} runs, {el:.0f} s, ~{el / k * (len(futures) - k):.0f} s"
                      " left", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    table = make_table(results, a.by.split(",") if a.by else [])
    (out / "table.md").write_text(table)
    print(table)
    return 0


def parse_envelope(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        if key not in ENVELOPE or not value:
            raise SystemExit(f"missions.py: error: --envelope {item!r}: expected KEY=NUMBER with KEY "
                             f"one of {', '.join(ENVELOPE)}")
        try:
            out[key] = float(value)
        except ValueError:
            raise SystemExit(f"missions.py: error: --envelope {item!r}: {value!r} is not a number")
    return out


def cmd_generate(a) -> int:
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for k in range(a.count):
        m = mission(k, a.seed, parse_envelope(a.envelope))
        (out / f"{m['scenario']['name']}.yaml").write_text(json.dumps(m["scenario"], indent=1))
    print(f"wrote {a.count} missions to {out}")
    return 0


# ----------------------------------------------------------------------------- statistics

def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k / n."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def median_ci(xs: list[float]) -> tuple[float, float, float]:
    """Median with its 95 % distribution-free interval (order statistics, normal approx.)."""
    xs = sorted(xs)
    n = len(xs)
    if n == 0:
        return (float("nan"),) * 3
    med = xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
    h = 1.96 * math.sqrt(n) / 2
    lo, hi = max(0, int(math.floor(n / 2 - h))), min(n - 1, int(math.ceil(n / 2 + h)) - 1)
    return (med, xs[lo], xs[hi])


def pct(k: int, n: int) -> str:
    lo, hi = wilson(k, n)
    return f"{100 * k / n:.1f} [{100 * lo:.1f}, {100 * hi:.1f}]" if n else "-"


def make_table(results: Path, by: list[str]) -> str:
    with results.open() as f:
        rows = [r for r in csv.DictReader(f)]
    ok = [r for r in rows if r["status"] == "ok"]
    errors = len(rows) - len(ok)
    algs = sorted({r["algorithm"] for r in ok}, key=lambda s: (s != s.upper(), s))
    lines = []

    def block(title: str, subset: list[dict]) -> None:
        lines.append(f"\n{title}\n")
        lines.append("| algorithm | runs | arrived % | UAV-UAV collision % | in obstacle % | "
                     "trapped % | arrival time [s], median | formation restored % of arrived "
                     "| final formation error [m], median (max) | peak \\|u\\| [m/s²], median (max) |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|")
        for alg in algs:
            rs = [r for r in subset if r["algorithm"] == alg]
            n = len(rs)
            if n == 0:
                continue
            cnt = lambda key: sum(int(r[key]) for r in rs)
            arr = [r for r in rs if r["arrived"] == "1"]
            t = median_ci([float(r["arrival_time"]) for r in arr])
            peaks = [float(r["peak_acceleration"]) for r in rs]
            pk = median_ci(peaks)
            rec = sum(int(r["formation_restored"]) for r in arr)
            fe = [float(r["final_formation_error"]) for r in arr
                  if r["final_formation_error"] not in ("", "None")]
            fm = median_ci(fe)
            lines.append(
                f"| {alg} | {n} | {pct(cnt('arrived'), n)} | {pct(cnt('uav_collision'), n)} | "
                f"{pct(cnt('obstacle_collision'), n)} | {pct(cnt('trapped'), n)} | "
                f"{t[0]:.1f} [{t[1]:.1f}, {t[2]:.1f}] | {pct(rec, len(arr))} | "
                f"{fm[0]:.3g} ({max(fe, default=float('nan')):.3g}) | "
                f"{pk[0]:.3g} ({max(peaks):.3g}) |")

    missions = len({r["mission"] for r in ok})
    block(f"All {missions} missions (95 % intervals: Wilson for rates, order statistics for "
          "medians)", ok)
    for key in by:
        values = sorted({r[key] for r in ok}, key=lambda v: (len(v), v))
        if key == "obstacles":
            bins = [(0, 0), (1, 10), (11, 20), (21, 40)]
            for lo, hi in bins:
                sub = [r for r in ok if lo <= int(r["obstacles"]) <= hi]
                if sub:
                    block(f"obstacles {lo}-{hi}", sub)
            continue
        for v in values:
            block(f"{key} = {v}", [r for r in ok if r[key] == v])
    if errors:
        lines.append(f"\n{errors} runs ended with an error (see results.csv, column status).")
    return "\n".join(lines) + "\n"


def cmd_plot(a) -> int:
    """Arrival rate (with 95 % intervals) and arrival time by N, one line per algorithm."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("missions.py: error: plot needs matplotlib (bash scripts/setup-python.sh, then "
              ".venv/bin/python tools/missions.py plot ...)", file=sys.stderr)
        return 2
    with Path(a.results).open() as f:
        ok = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    algs = sorted({r["algorithm"] for r in ok}, key=lambda s: (s != s.upper(), s))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for alg in algs:
        xs, ys, lo, hi, ts = [], [], [], [], []
        for n in SIZES:
            rs = [r for r in ok if r["algorithm"] == alg and int(r["n"]) == n]
            if not rs:
                continue
            k = sum(int(r["arrived"]) for r in rs)
            w = wilson(k, len(rs))
            xs.append(n)
            ys.append(100 * k / len(rs))
            lo.append(max(0.0, 100 * (k / len(rs) - w[0])))
            hi.append(max(0.0, 100 * (w[1] - k / len(rs))))
            ts.append(median_ci([float(r["arrival_time"]) for r in rs if r["arrived"] == "1"])[0])
        ax1.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=alg)
        ax2.plot(xs, ts, marker="o", label=alg)
    ax1.set_xlabel("UAVs N")
    ax1.set_ylabel("missions arrived [%] (95 % Wilson interval)")
    ax1.set_xscale("log")
    ax1.set_xticks(SIZES, [str(n) for n in SIZES])
    ax1.grid(alpha=0.3)
    ax1.legend()
    ax2.set_xlabel("UAVs N")
    ax2.set_ylabel("median arrival time of the arrived [s]")
    ax2.set_xscale("log")
    ax2.set_xticks(SIZES, [str(n) for n in SIZES])
    ax2.grid(alpha=0.3)
    fig.suptitle(f"{len({r['mission'] for r in ok})} random missions ({Path(a.results).parent.name})")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")
    return 0


def pivot(results: Path, key: str, by: str) -> str:
    """Compact view: one row per value of `by`, one column per algorithm, cell = the rate of `key`
    in % with its 95 % interval."""
    with results.open() as f:
        ok = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    algs = sorted({r["algorithm"] for r in ok}, key=lambda s: (s != s.upper(), s))
    if by == "obstacles":
        groups = [(f"{lo}-{hi}", lambda r, lo=lo, hi=hi: lo <= int(r["obstacles"]) <= hi)
                  for lo, hi in [(0, 0), (1, 10), (11, 20), (21, 40)]]
    else:
        vals = sorted({r[by] for r in ok}, key=lambda v: (len(v), v))
        groups = [(v, lambda r, v=v: r[by] == v) for v in vals]
    lines = [f"| {by} | missions | " + " | ".join(algs) + " |",
             "|---|---|" + "---|" * len(algs)]
    for name, pred in groups:
        sub = [r for r in ok if pred(r)]
        if not sub:
            continue
        cells = []
        for alg in algs:
            rs = [r for r in sub if r["algorithm"] == alg]
            cells.append(pct(sum(int(r[key]) for r in rs), len(rs)) if rs else "-")
        lines.append(f"| {name} | {len({r['mission'] for r in sub})} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def paired(results: Path, a: str, b: str) -> str:
    """Arrival time of `a` over `b` on the missions both arrived: median ratio, 95 % interval."""
    with results.open() as f:
        ok = [r for r in csv.DictReader(f) if r["status"] == "ok" and r["arrived"] == "1"]
    ta = {r["mission"]: float(r["arrival_time"]) for r in ok if r["algorithm"] == a}
    tb = {r["mission"]: float(r["arrival_time"]) for r in ok if r["algorithm"] == b}
    both = sorted(set(ta) & set(tb))
    if not both:
        return f"no mission where both {a} and {b} arrived\n"
    m = median_ci([ta[k] / tb[k] for k in both])
    ma, mb = median_ci([ta[k] for k in both]), median_ci([tb[k] for k in both])
    return (f"On the {len(both)} missions where both arrived: median arrival time {a} "
            f"{ma[0]:.1f} s [{ma[1]:.1f}, {ma[2]:.1f}], {b} {mb[0]:.1f} s [{mb[1]:.1f}, {mb[2]:.1f}]; "
            f"median of the per-mission ratio {a}/{b} {m[0]:.3f} [{m[1]:.3f}, {m[2]:.3f}].\n")


# The variants scripts/robustness.sh runs (name: description), for `variants`.
VARIANTS = {
    "default": "the envelope",
    "dense": "0-45 static obstacles (--envelope max_obstacles=45)",
    "fast_movers": "0-5 moving spheres at 1-9 m/s (moving_speed=9, max_moving=5)",
    "flying_start": "start at 8 m/s along the route (start_speed=8)",
    "narrow": "obstacles closer to the route (lateral=10)",
    "small_obstacles": "radii 2-15 m (min_radius=2, max_radius=15)",
    "dt_0.1": "dt = 0.1 s (--set time.dt=0.1)",
    "dt_0.02": "dt = 0.02 s (--set time.dt=0.02)",
}


def cmd_variants(a) -> int:
    """One row per ROOT/variant_NAME/results.csv: robust's rates, A2's arrival, the paired ratio."""
    root = Path(a.root)
    out = ["| variant | missions | robust arrived % | robust UAV-UAV % | robust in obstacle % | "
           "robust trapped % | A2 arrived % | arrival time robust / A2 (median ratio, both "
           "arrived) |", "|---|---|---|---|---|---|---|---|"]
    for name, desc in VARIANTS.items():
        f = root / f"variant_{name}" / "results.csv"
        if not f.exists():
            continue
        with f.open() as fh:
            rs = [r for r in csv.DictReader(fh) if r["status"] == "ok"]
        rob = [r for r in rs if r["algorithm"] == "robust"]
        a2 = [r for r in rs if r["algorithm"] == "A2"]
        c = lambda rows, k: sum(int(r[k]) for r in rows)  # noqa: E731
        ta = {r["mission"]: float(r["arrival_time"]) for r in rob if r["arrived"] == "1"}
        tb = {r["mission"]: float(r["arrival_time"]) for r in a2 if r["arrived"] == "1"}
        both = set(ta) & set(tb)
        m = median_ci([ta[k] / tb[k] for k in both])
        out.append(f"| {desc} | {len(rob)} | {pct(c(rob, 'arrived'), len(rob))} | "
                   f"{pct(c(rob, 'uav_collision'), len(rob))} | "
                   f"{pct(c(rob, 'obstacle_collision'), len(rob))} | "
                   f"{pct(c(rob, 'trapped'), len(rob))} | {pct(c(a2, 'arrived'), len(a2))} | "
                   f"{m[0]:.3f} [{m[1]:.3f}, {m[2]:.3f}] |")
    print("\n".join(out))
    return 0


def cmd_table(a) -> int:
    if a.pivot:
        for by in (a.by.split(",") if a.by else []):
            print(pivot(Path(a.results), a.pivot, by))
    else:
        print(make_table(Path(a.results), a.by.split(",") if a.by else []))
    if a.paired:
        x, _, y = a.paired.partition(",")
        print(paired(Path(a.results), x, y))
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="write the missions as scenario files")
    g.add_argument("--count", type=int, default=1000)
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--out", required=True)
    g.add_argument("--envelope", action="append", default=[], metavar="KEY=VALUE",
                   help="change the envelope: " + ", ".join(f"{k} ({v})" for k, v in ENVELOPE.items()))
    r = sub.add_parser("run", help="run missions x algorithms, write results.csv and table.md")
    r.add_argument("--count", type=int, default=1000)
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--algorithms", default="A1,A2,A3,A4,robust")
    r.add_argument("--sim", help="path of iapf_sim (default: on PATH)")
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=0, help="parallel runs (default: all cores)")
    r.add_argument("--by", default="n,obstacles,graph", help="split the table by these columns")
    r.add_argument("--set", action="append", default=[], help="passed to iapf_sim --set")
    r.add_argument("--envelope", action="append", default=[], metavar="KEY=VALUE",
                   help="change the envelope: " + ", ".join(f"{k} ({v})" for k, v in ENVELOPE.items()))
    t = sub.add_parser("table", help="the table of a results.csv")
    t.add_argument("results")
    t.add_argument("--by", default="n,obstacles,graph")
    t.add_argument("--pivot", choices=["arrived", "uav_collision", "obstacle_collision", "trapped",
                                       "formation_restored"],
                   help="one compact table per --by column: this rate per algorithm")
    t.add_argument("--paired", metavar="A,B", help="arrival time of A over B, missions both arrived")
    pl = sub.add_parser("plot", help="arrival rate and time by N (needs matplotlib)")
    pl.add_argument("results")
    pl.add_argument("--out", required=True, help="image file, e.g. arrival.png")
    va = sub.add_parser("variants", help="the variants' table of scripts/robustness.sh")
    va.add_argument("root", help="OUT_DIR of scripts/robustness.sh")
    a = p.parse_args(argv)
    for name in ("count",):
        if getattr(a, name, 1) is not None and getattr(a, name, 1) < 1:
            p.error(f"--{name}: expected an integer >= 1")
    return {"generate": cmd_generate, "run": cmd_run, "table": cmd_table,
            "plot": cmd_plot, "variants": cmd_variants}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
