#!/usr/bin/env python3
"""The communication experiments of docs/communication.md (issue 11, item 4): every number and
figure of that page comes from one command,

  python3 tools/comm_sweep.py --sim build/iapf_sim --out runs/comm --figures docs/figures \
      --missions 1000

Stages (all by default; `--only a,b` picks some):

  sweeps     the diamond and diamond_crossing under A4 and robust, one link parameter varied at a
             time around the target link of issue 11 (loss 0.3, bursts of mean 3, delay 0.2 s,
             10 Hz, unlimited range), `--seeds` channel seeds per point -> OUT/runs.csv,
             OUT/points.csv
  targets    the target link itself with `--target-seeds` seeds -> OUT/targets.csv
  consensus  the linear consensus part of Eq. 27 alone (no obstacles, gamma3 = 1e-12 (0 is
             rejected by the loader), perturbed
             starts, broadcast every step, uniform delay), the decay rate of max_velocity_error
             -> OUT/consensus.csv
  theory     critical delays and rightmost roots from the Laplacian of Eq. 42 -> OUT/theory.json
             (the rightmost roots need numpy; the closed forms do not)
  missions   tools/missions.py run --count N --seed 2026 under the target link (only with
             --missions N > 0) -> OUT/missions/table.md
  report     OUT/tables.md, and with matplotlib the figures communication_*.png in --figures

The sweeps, targets, consensus and missions stages use only the standard library; run them with
any python3. theory (rightmost roots) and the figures need numpy and matplotlib
(.venv/bin/python). `--quick`: 3 seeds, the diamond only, fewer points, shorter consensus runs.
"""

from __future__ import annotations

import argparse
import cmath
import functools
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from missions import wilson  # noqa: E402  (95 % Wilson interval, shared with the mission suite)
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")  # numpy's roots: one thread is faster here, and fair to sims

# The target link of issue 11: 30 % loss in bursts of mean 3, 0.2 s latency, 10 Hz.
BASE = {"loss": 0.3, "burst_length": 3.0, "delay": 0.2, "jitter": 0.0, "period": 0.1,
        "range": 0.0}
ALGORITHMS = ["A4", "robust"]
SCENARIOS = ["diamond", "diamond_crossing"]
# Runs stop 20 s (not 5 s) after every UAV arrived, so that a formation that closes up after
# the arrival is still seen (formation_recovery needs metrics.hold_time = 5 s after it).
COMMON_SET = ["stop.hold_time=20"]


def min_burst(loss: float, at_least: float) -> float:
    """The smallest mean burst length >= at_least that the channel allows at this loss rate
    (L >= loss / (1 - loss), docs/model.md), rounded up to 0.01."""
    need = loss / (1.0 - loss) if loss < 1 else float("inf")
    return max(at_least, math.ceil((need + 1e-6) * 100) / 100)


def sweep_points(quick: bool) -> list[tuple[str, float, dict]]:
    """(sweep name, x value, link) for every point of every sweep."""
    pts: list[tuple[str, float, dict]] = []
    losses = [0.0, 0.3, 0.6, 0.9] if quick else [i / 10 for i in range(10)] + [0.95, 0.99]
    for x in losses:
        pts.append(("loss_independent", x, dict(BASE, loss=x, burst_length=0.0)))
    for x in losses:
        pts.append(("loss_bursts", x, dict(BASE, loss=x, burst_length=min_burst(x, 3.0))))
    for x in ([1, 3, 10] if quick else [0, 1, 2, 3, 4, 5, 6, 8, 10]):
        pts.append(("burst_length", float(x), dict(BASE, burst_length=float(x))))
    for x in ([0.0, 0.5, 2.0] if quick else [0.0, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0,
                                                5.0, 10.0]):
        pts.append(("delay", x, dict(BASE, delay=x)))
    for x in ([0.05, 0.3, 1.0] if quick else [0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 2.0, 3.0,
                                                 5.0]):
        pts.append(("period", x, dict(BASE, period=x)))
    for x in ([0.0, 50.0, 30.0] if quick else [0.0, 150.0, 100.0, 80.0, 60.0, 50.0, 45.0, 40.0,
                                               35.0, 30.0, 20.0, 10.0]):
        pts.append(("range", x, dict(BASE, range=x)))
    return pts


def message_timeout(link: dict) -> float:
    """controller.message_timeout for a link: 1 s (issue 11), but never below delay + 2 periods,
    so that the timeout drops messages that are lost, not those that are merely late."""
    return max(1.0, link["delay"] + 2.0 * link["period"])


def link_sets(link: dict, seed: int) -> list[str]:
    s = [f"communication.{k}={v!r}" for k, v in link.items()]
    return s + [f"communication.seed={seed}", f"controller.message_timeout={message_timeout(link)!r}"]


# ----------------------------------------------------------------------------- running

def run_sim(sim: str, scenario: Path, algorithm: str, sets: list[str], extra: list[str] = (),
            keep_metrics: bool = False) -> dict:
    """One iapf_sim run; returns its summary.json (and metrics.csv rows when asked)."""
    with tempfile.TemporaryDirectory(prefix="comm_sweep_") as tmp:
        cmd = [sim, str(scenario), "--algorithm", algorithm, "--out", tmp, "--quiet",
               "--pairs", "none", "--threads", "1", *extra]
        for s in sets:
            cmd += ["--set", s]
        p = subprocess.run(cmd, capture_output=True, text=True)
        summ = Path(tmp) / "summary.json"
        if not summ.exists():
            return {"error": (p.stderr or p.stdout).strip()[:300] or f"exit {p.returncode}"}
        s = json.loads(summ.read_text())
        if keep_metrics:
            with open(Path(tmp) / "metrics.csv") as f:
                s["_metrics"] = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
        return s


RUN_FIELDS = ["sweep", "x", "scenario", "algorithm", "seed", "loss", "burst_length", "delay",
              "period", "range", "message_timeout", "status", "all_arrived", "arrived",
              "uav_collisions", "obstacle_collisions", "min_separation", "recovered",
              "recovery_after_encounter", "velocity_consensus_time", "final_formation_error",
              "trapped", "simulated_time"]


def run_row(sim: str, sweep: str, x: float, scen: str, alg: str, seed: int, link: dict) -> dict:
    s = run_sim(sim, ROOT / "scenarios" / f"{scen}.yaml", alg, COMMON_SET + link_sets(link, seed))
    row = {"sweep": sweep, "x": x, "scenario": scen, "algorithm": alg, "seed": seed,
           **{k: link[k] for k in ("loss", "burst_length", "delay", "period", "range")},
           "message_timeout": message_timeout(link)}
    if "error" in s:
        row["status"] = "error: " + s["error"].replace("\n", " ")
        return row
    arrived = sum(1 for u in s["uavs"] if u["arrived"])
    rec = s["formation_recovery"]
    row.update(status="ok", all_arrived=int(arrived == len(s["uavs"])), arrived=arrived,
               # at the samples and between them (each step's swept segment)
               uav_collisions=s["collisions"]["uav_uav"]["count"] +
               s["collisions"]["between_steps"]["uav_uav"]["count"],
               obstacle_collisions=s["collisions"]["uav_obstacle"]["count"] +
               s["collisions"]["between_steps"]["uav_obstacle"]["count"],
               min_separation=s["min_separation"]["distance"],
               recovered=int(rec["after_encounter"] is not None),
               recovery_after_encounter=rec["after_encounter"],
               velocity_consensus_time=s["velocity_consensus_time"],
               final_formation_error=s["final_formation_error"], trapped=int(bool(s["trapped"])),
               simulated_time=s["simulated_time"])
    return row


def run_many(jobs: list, n_jobs: int, label: str) -> list[dict]:
    t0 = time.time()
    out: list[dict] = []
    with ThreadPoolExecutor(max_workers=n_jobs) as ex:
        futs = [ex.submit(run_row, *j) for j in jobs]
        for i, f in enumerate(futs, 1):
            out.append(f.result())
            if i % 100 == 0 or i == len(futs):
                print(f"  {label}: {i}/{len(futs)} runs, {time.time() - t0:.0f} s", flush=True)
    return out


def write_csv(path: Path, rows: list[dict], fields: list[str]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})


def read_csv(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


# ----------------------------------------------------------------------------- statistics

def quantile(xs: list[float], q: float) -> float:
    """Linear-interpolation quantile; +inf entries allowed (a run that never got there)."""
    xs = sorted(xs)
    if not xs:
        return float("nan")
    pos = q * (len(xs) - 1)
    lo, hi = math.floor(pos), math.ceil(pos)
    if math.isinf(xs[hi]):
        return xs[hi] if pos > lo or math.isinf(xs[lo]) else xs[lo]
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def fnum(v: str) -> float:
    return float("inf") if v in ("", None) else float(v)


def aggregate(rows: list[dict]) -> list[dict]:
    """One row per (sweep, x, scenario, algorithm): counts, medians and quartiles over seeds."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["sweep"], float(r["x"]), r["scenario"], r["algorithm"]), []).append(r)
    out = []
    for (sweep, x, scen, alg), rs in groups.items():
        ok = [r for r in rs if r["status"] == "ok"]
        n = len(ok)
        arr = sum(int(r["all_arrived"]) for r in ok)
        col = sum(1 for r in ok if int(r["uav_collisions"]) + int(r["obstacle_collisions"]) > 0)
        rec = sum(int(r["recovered"]) for r in ok)
        sep = [float(r["min_separation"]) for r in ok]
        rt = [fnum(r["recovery_after_encounter"]) for r in ok]
        vc = [fnum(r["velocity_consensus_time"]) for r in ok]
        lo, hi = wilson(arr, n)
        out.append({"sweep": sweep, "x": x, "scenario": scen, "algorithm": alg, "n": n,
                    "errors": len(rs) - n, "arrived": arr, "arrived_lo": lo, "arrived_hi": hi,
                    "collided": col, "recovered": rec,
                    "sep_median": quantile(sep, .5), "sep_min": min(sep, default=float("nan")),
                    "sep_max": max(sep, default=float("nan")),
                    "rec_median": quantile(rt, .5), "rec_q1": quantile(rt, .25),
                    "rec_q3": quantile(rt, .75),
                    "vc_median": quantile(vc, .5), "vc_q1": quantile(vc, .25),
                    "vc_q3": quantile(vc, .75)})
    out.sort(key=lambda r: (r["sweep"], r["scenario"], r["algorithm"], r["x"]))
    return out


POINT_FIELDS = ["sweep", "x", "scenario", "algorithm", "n", "errors", "arrived", "arrived_lo",
                "arrived_hi", "collided", "recovered", "sep_median", "sep_min", "sep_max",
                "rec_median", "rec_q1", "rec_q3", "vc_median", "vc_q1", "vc_q3"]


# ----------------------------------------------------------------------------- consensus alone

# Perturbed starts of the diamond: a few metres and +-0.5 m/s off Table 2, so that every mode of
# the graph (the common one, the two of Laplacian eigenvalue 4 and the bipartite one of 8) is
# excited. Positions stay > 30 m apart, far outside the 5 m barrier of the inter-UAV field.
PERTURB = [((2.0, 0.0, 1.0), (4.0, -3.5, 0.3)),
           ((0.0, 2.0, -1.0), (3.0, -3.5, -0.3)),
           ((-2.0, 0.0, 0.0), (3.5, -3.0, 0.0)),
           ((0.0, -2.0, 1.0), (3.5, -4.0, 0.0))]
DIAMOND_STARTS = [(20.0, 480.0, 129.6), (5.9, 465.9, 95.0), (34.1, 494.1, 95.0),
                  (20.0, 480.0, 60.4)]


def consensus_cases(quick: bool) -> list[tuple[str, dict, list[float], float]]:
    """(case, gains, delays, duration). The paper's gains with the diamond's damping, without
    damping, and a stiff gamma1 whose critical delay lies inside 0-2 s (theory below)."""
    if quick:
        return [("paper_c1", {"gamma1": 0.001, "gamma2": 0.5, "c": 1.0, "scale": 1.0},
                 [0.0, 2.0], 400.0),
                ("stiff_c1", {"gamma1": 1.0, "gamma2": 0.5, "c": 1.0, "scale": 0.01},
                 [1.0, 2.0], 200.0)]
    return [
        ("paper_c1", {"gamma1": 0.001, "gamma2": 0.5, "c": 1.0, "scale": 1.0},
         [0.0, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0], 3000.0),
        ("paper_c0", {"gamma1": 0.001, "gamma2": 0.5, "c": 0.0, "scale": 1.0},
         [0.0, 2.0, 10.0, 20.0, 30.0, 40.0], 4000.0),
        # small perturbations (scale 0.01): the growth stays linear (e_v < 1 m/s) long enough
        # to be measured before the speed limit and the 5 m barrier take over
        ("stiff_c1", {"gamma1": 1.0, "gamma2": 0.5, "c": 1.0, "scale": 0.01},
         [0.0, 0.5, 1.0, 1.2, 1.3, 1.35, 1.4, 1.45, 1.5, 1.6, 1.8, 2.0], 400.0),
    ]


def decay_rate(metrics: list[dict], key: str = "max_velocity_error") -> tuple[float, float]:
    """Least-squares slope of ln e(t) over the second half of the run (1/s), restricted to
    samples with e between 1e-11 (round-off floor) and 1 m/s (still linear: far from the speed
    limit and the barrier), and the last value of e."""
    t_end = metrics[-1]["t"]
    pts = [(m["t"], math.log(m[key])) for m in metrics
           if m["t"] >= t_end / 2 and 1e-11 < m[key] < 1.0]
    if len(pts) < 5:  # decayed to round-off early (or blew up): use the whole run
        pts = [(m["t"], math.log(m[key])) for m in metrics if 1e-11 < m[key] < 1.0 and m["t"] > 5]
    if len(pts) < 5:
        return float("nan"), metrics[-1][key]
    n = len(pts)
    mt = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mt) ** 2 for p in pts)
    sxy = sum((p[0] - mt) * (p[1] - my) for p in pts)
    return sxy / sxx, metrics[-1][key]


def consensus_run(sim: str, case: str, g: dict, tau: float, duration: float) -> dict:
    sets = ["obstacles=[]", "stop.when_all_arrived=false",
            f"controller.gains.gamma1={g['gamma1']!r}", f"controller.gains.gamma2={g['gamma2']!r}",
            "controller.gains.gamma3=1e-12", f"controller.velocity_damping={g['c']!r}",
            "communication.period=0.05", f"communication.delay={tau!r}"]
    for i, ((dx, dy, dz), v) in enumerate(PERTURB):
        x0 = DIAMOND_STARTS[i]
        k = g["scale"]  # perturbation of Table 2's start (velocity 3.5, -3.5, 0 m/s)
        sets.append(f"uavs[{i}].position=[{x0[0] + k * dx!r},{x0[1] + k * dy!r},"
                    f"{x0[2] + k * dz!r}]")
        sets.append(f"uavs[{i}].velocity=[{3.5 + k * (v[0] - 3.5)!r},{-3.5 + k * (v[1] + 3.5)!r},"
                    f"{k * v[2]!r}]")
    s = run_sim(sim, ROOT / "scenarios" / "diamond.yaml", "A4", sets,
                ["--duration", str(duration), "--record-interval", "1"], keep_metrics=True)
    row = {"case": case, "gamma1": g["gamma1"], "gamma2": g["gamma2"], "damping": g["c"],
           "delay": tau, "duration": duration}
    if "error" in s:
        row["status"] = "error: " + s["error"]
        return row
    rate, last = decay_rate(s["_metrics"])
    row.update(status="ok", rate=rate, final_velocity_error=last,
               initial_velocity_error=s["_metrics"][1]["max_velocity_error"],
               final_formation_error=s["_metrics"][-1]["max_formation_error"],
               # decaying at the end (slope < 0) and smaller than at the start: a saturated,
               # nonlinear run can have a negative slope over its last half and still be far off
               converging=int(rate < 0 and last < s["_metrics"][1]["max_velocity_error"])
               if not math.isnan(rate) else 0)
    return row


CONS_FIELDS = ["case", "gamma1", "gamma2", "damping", "delay", "duration", "status", "rate",
               "initial_velocity_error", "final_velocity_error", "final_formation_error",
               "converging", "theory_rate"]


# ----------------------------------------------------------------------------- theory

def diamond_graph() -> tuple[list[list[float]], float]:
    """Eq. 42's adjacency (weights 2) and its degree (every UAV has degree 4: regular)."""
    a = [[0, 2, 2, 0], [2, 0, 0, 2], [2, 0, 0, 2], [0, 2, 2, 0]]
    deg = {sum(r) for r in a}
    assert len(deg) == 1, "the analysis below assumes a regular graph"
    return a, float(deg.pop())


def classic_critical_delay(lam: float, g1: float, g2: float) -> tuple[float, float]:
    """Both states delayed, no damping: s^2 + lam (g1 + g2 s) e^{-s tau} = 0 (Yu, Chen, Cao
    2010). Crossing at omega^4 = lam^2 (g1^2 + g2^2 omega^2), first at tau = atan(g2 w/g1)/w."""
    w2 = (lam ** 2 * g2 ** 2 + math.sqrt(lam ** 4 * g2 ** 4 + 4 * lam ** 2 * g1 ** 2)) / 2
    w = math.sqrt(w2)
    return math.atan(g2 * w / g1) / w, w


def crossings(p, q, ys: list[float]) -> list[tuple[float, float]]:
    """For a characteristic function p(s) + q(s) e^{-s tau}: the delays tau in (0, 200] at which
    a root sits at s = i w, for each crossing frequency w = sqrt(y)."""
    out = []
    for y in ys:
        if y <= 0:
            continue
        w = math.sqrt(y)
        z = -p(1j * w) / q(1j * w)  # = e^{-i w tau}, |z| = 1 at a crossing
        th = -cmath.phase(z)         # w tau = th + 2 pi k
        th = th % (2 * math.pi)
        k = 0
        while (th + 2 * math.pi * k) / w <= 200:
            tau = (th + 2 * math.pi * k) / w
            if tau > 0:
                out.append((tau, w))
            k += 1
    return sorted(out)


def own_current_modes(g1: float, g2: float, c: float, d: float, mus: list[float]) -> list[dict]:
    """The simulator's model: own state current, neighbours' messages delayed by tau,
      x_i'' = -c v_i - sum_j a_ij [g1 (x_i - x_j(t - tau)) + g2 (v_i - v_j(t - tau))].
    On a regular graph of degree d it splits along the eigenvectors of A (eigenvalue mu,
    Laplacian eigenvalue lam = d - mu) into
      s^2 + c s + (g1 + g2 s)(d - mu e^{-s tau}) = 0.
    |p(iw)| = |q(iw)| gives y = w^2 from y^2 + y [(c + d g2)^2 - 2 d g1 - mu^2 g2^2]
    + (d^2 - mu^2) g1^2 = 0."""
    res = []
    for mu in mus:
        b = (c + d * g2) ** 2 - 2 * d * g1 - mu * mu * g2 * g2
        cc = (d * d - mu * mu) * g1 * g1
        disc = b * b - 4 * cc
        ys = [] if disc < 0 else [(-b + math.sqrt(disc)) / 2, (-b - math.sqrt(disc)) / 2]
        ys = [y for y in ys if y > 1e-15]
        p = lambda s, mu=mu: s * s + c * s + d * (g1 + g2 * s)
        q = lambda s, mu=mu: -mu * (g1 + g2 * s)
        xs = crossings(p, q, ys)
        res.append({"mu": mu, "laplacian_eigenvalue": d - mu, "crossing_frequencies": [
            math.sqrt(y) for y in ys], "crossing_delays": [t for t, _ in xs[:4]]})
    return res


@functools.lru_cache(maxsize=None)
def discrete_rate(mu: float, d: float, g1: float, g2: float, c: float, k: int, dt: float,
                  own_current: bool = True) -> float:
    """Largest growth rate ln|z| / dt of one graph mode of the simulator's exact discrete loop:
    semi-implicit Euler (v+ = v + dt u, x+ = x + dt v+), the message of step n - k used at step
    n, u[n] = -a0 x[n] - b0 v[n] + a1 x[n-k] + b1 v[n-k]. Eliminating x (z-transform) gives
    z^k (z-1)^2 + dt b0 z^k (z-1) - dt b1 (z-1) + dt^2 a0 z^(k+1) - dt^2 a1 z = 0 (degree k+2).
    The translation root z = 1 of the common mode is left out. Needs numpy."""
    import numpy as np
    if own_current:
        a0, b0, a1, b1 = g1 * d, g2 * d + c, g1 * mu, g2 * mu
    else:  # both delayed: u = -c v - lam (g1 x[n-k] + g2 v[n-k])
        lam = d - mu
        a0, b0, a1, b1 = 0.0, c, -g1 * lam, -g2 * lam
    if k == 0 or (a1 == 0 and b1 == 0):  # no delayed term: the delay drops out
        a0, b0, a1, b1, k = a0 - a1, b0 - b1, 0.0, 0.0, 0
    poly = np.zeros(k + 3)  # coefficients, highest power first; index i <-> z^(k+2-i)
    def add(power: int, coef: float) -> None:
        poly[k + 2 - power] += coef
    add(k + 2, 1.0); add(k + 1, -2.0); add(k, 1.0)               # z^k (z-1)^2
    add(k + 1, dt * b0); add(k, -dt * b0)                         # dt b0 z^k (z-1)
    add(1, -dt * b1); add(0, dt * b1)                             # -dt b1 (z-1)
    add(k + 1, dt * dt * a0)                                      # dt^2 a0 z^(k+1)
    add(1, -dt * dt * a1)                                         # -dt^2 a1 z
    z = np.roots(poly)
    z = z[np.abs(z - 1) > 1e-6]
    z = z[np.abs(z) > 0]
    if z.size == 0:
        return float("-inf")
    return float(np.log(np.abs(z)).max() / dt)


def disagreement_rate(g: dict, tau: float, dt: float, d: float, mus: list[float],
                      own_current: bool = True) -> float:
    """Slowest decay (largest growth) over the modes that edge errors see (all but mu = d)."""
    k = int(round(tau / dt))
    return max(discrete_rate(mu, d, g["gamma1"], g["gamma2"], g["c"], k, dt, own_current)
               for mu in mus if abs(mu - d) > 1e-9)


def first_unstable_k(g: dict, dt: float, d: float, mus: list[float], own_current: bool,
                     k_max: int) -> int | None:
    """The smallest delay in steps at which a disagreement mode grows (bisection on a
    monotone-from-the-left scan: first coarse steps, then refined)."""
    step = max(1, k_max // 40)
    prev = 0
    for k in list(range(0, k_max + 1, step)) + [k_max]:
        if disagreement_rate(g, k * dt, dt, d, mus, own_current) > 0:
            for kk in range(prev, k + 1):
                if disagreement_rate(g, kk * dt, dt, d, mus, own_current) > 0:
                    return kk
            return k
        prev = k
    return None


def theory(out: Path, cases, quick: bool) -> dict:
    a, d = diamond_graph()
    dt = 0.05
    # A's eigenvalues for this graph (a 4-cycle, weights 2): 2 * 2 cos(2 pi k / 4) = 4, 0, 0, -4.
    mus = [2 * 2 * math.cos(2 * math.pi * k / 4) for k in range(4)]
    mus = [round(m, 12) + 0.0 for m in mus]
    lams = sorted(d - m for m in mus)
    res: dict = {"adjacency": a, "degree": d, "adjacency_eigenvalues": sorted(mus),
                 "laplacian_eigenvalues": lams, "dt": dt, "cases": {}}
    try:
        import numpy as np
        res["laplacian_eigenvalues_numpy"] = sorted(
            float(v) for v in np.linalg.eigvalsh(np.diag([sum(r) for r in a]) - np.array(a)))
        have_np = True
    except ImportError:
        have_np = False
    for case, g, delays, _ in cases:
        c = {"gains": g}
        lam_max = max(lams)
        tcl, wcl = classic_critical_delay(lam_max, g["gamma1"], g["gamma2"])
        c["classic_full_delay_no_damping"] = {"tau_star": tcl, "omega": wcl,
                                              "per_eigenvalue": {str(l): classic_critical_delay(
                                                  l, g["gamma1"], g["gamma2"])[0]
                                                  for l in lams if l > 0}}
        modes = own_current_modes(g["gamma1"], g["gamma2"], g["c"], d, sorted(set(mus)))
        c["own_current_modes"] = modes
        cds = [t for m in modes if abs(m["mu"] - d) > 1e-9 for t in m["crossing_delays"]]
        c["own_current_first_crossing"] = min(cds) if cds else None
        if have_np:
            c["rate_vs_delay"] = {}
            taus = sorted(set(delays))
            for tau in taus:
                c["rate_vs_delay"][repr(tau)] = {
                    "own_current": disagreement_rate(g, tau, dt, d, mus, True),
                    "both_delayed": disagreement_rate(g, tau, dt, d, mus, False)
                    if tau <= 3 else None}
            k_max = 60 if quick else 80
            kb = first_unstable_k(g, dt, d, mus, False, k_max)
            c["discrete_first_unstable_delay_both_delayed"] = None if kb is None else kb * dt
            if not quick and c["own_current_first_crossing"] is not None \
                    and c["own_current_first_crossing"] < 3:
                ko = first_unstable_k(g, dt, d, mus, True, 80)
                c["discrete_first_unstable_delay_own_current"] = None if ko is None else ko * dt
            # curves for the figure
            grid = [i * 0.05 for i in range(0, 61)] if g["gamma1"] >= 0.1 or quick else \
                [0, 0.5, 1, 2, 5, 10, 20, 30, 34, 35, 40]
            c["curve"] = [(t, disagreement_rate(g, t, dt, d, mus, True),
                           disagreement_rate(g, t, dt, d, mus, False) if t <= 3 else None)
                          for t in grid]
        res["cases"][case] = c
    (out / "theory.json").write_text(json.dumps(res, indent=1))
    return res


# ----------------------------------------------------------------------------- report

def fmt(v: float, nd: int = 1) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if math.isinf(v):
        return "never"
    return f"{v:.{nd}f}"


SWEEP_TITLES = {"loss_independent": ("loss rate (independent losses)", "loss"),
                "loss_bursts": ("loss rate (bursts of mean ≥ 3)", "loss"),
                "burst_length": ("mean burst length at 30 % loss (0 = independent)", "L"),
                "delay": ("delay [s]", "delay [s]"),
                "period": ("broadcast period [s]", "period [s]"),
                "range": ("radio range [m] (0 = unlimited)", "range [m]")}


def tables(points: list[dict], targets: list[dict] | None, cons: list[dict] | None,
           th: dict | None, missions_md: str | None) -> str:
    L = ["<!-- generated by tools/comm_sweep.py; do not edit by hand -->", ""]
    for sweep, (title, xl) in SWEEP_TITLES.items():
        ps = [p for p in points if p["sweep"] == sweep]
        if not ps:
            continue
        for scen in SCENARIOS:
            pss = [p for p in ps if p["scenario"] == scen]
            if not pss:
                continue
            n = pss[0]["n"]
            L.append(f"**{title}: {scen}** ({n} seeds per cell; cells: all-arrived k/n · "
                     "collided runs · min separation median [min] m · formation restored k/n, "
                     "median recovery after the last encounter s · median velocity-consensus "
                     "time s)")
            L.append("")
            L.append(f"| {xl} | " + " | ".join(ALGORITHMS) + " |")
            L.append("|---|" + "---|" * len(ALGORITHMS))
            for x in sorted({p["x"] for p in pss}):
                cells = []
                for alg in ALGORITHMS:
                    q = [p for p in pss if p["x"] == x and p["algorithm"] == alg]
                    if not q:
                        cells.append("")
                        continue
                    q = q[0]
                    cells.append(f"{q['arrived']}/{q['n']} · {q['collided']} · "
                                 f"{fmt(q['sep_median'])} [{fmt(q['sep_min'])}] · "
                                 f"{q['recovered']}/{q['n']}, {fmt(q['rec_median'])} · "
                                 f"{fmt(q['vc_median'])}")
                xs = f"{x:g}"
                L.append(f"| {xs} | " + " | ".join(cells) + " |")
            L.append("")
    if targets:
        L.append("**Targets of issue 11** (loss 0.3, bursts of mean 3, delay 0.2 s, 10 Hz, "
                 "message_timeout 1 s; seeds 1..n)")
        L.append("")
        L.append("| scenario | algorithm | runs | all arrived (95 % CI) | runs with a collision | "
                 "formation restored | min separation min / median m | "
                 "recovery after last encounter median [q1, q3] s |")
        L.append("|---|---|---|---|---|---|---|---|")
        for p in targets:
            L.append(f"| {p['scenario']} | {p['algorithm']} | {p['n']} | {p['arrived']}/{p['n']} "
                     f"[{100 * p['arrived_lo']:.0f}, {100 * p['arrived_hi']:.0f} %] | "
                     f"{p['collided']} | {p['recovered']}/{p['n']} | {fmt(p['sep_min'])} / "
                     f"{fmt(p['sep_median'])} | {fmt(p['rec_median'])} [{fmt(p['rec_q1'])}, "
                     f"{fmt(p['rec_q3'])}] |")
        L.append("")
    if cons:
        L.append("**Consensus alone** (no obstacles, gamma3 = 1e-12, broadcast every step, uniform "
                 "delay; rate = slope of ln max_velocity_error over the second half of the run, "
                 "1/s; theory = the rightmost root of the simulator's discrete loop, "
                 "disagreement modes only)")
        L.append("")
        L.append("| case | gamma1 | damping 1/s | delay s | duration s | simulated rate | "
                 "theory rate | final e_v m/s | converging |")
        L.append("|---|---|---|---|---|---|---|---|---|")
        for r in cons:
            tr = r.get("theory_rate")
            L.append(f"| {r['case']} | {r['gamma1']} | {r['damping']} | {r['delay']} | "
                     f"{r['duration']:g} | {float(r['rate']):.2e} | "
                     f"{'–' if tr in (None, '') else f'{float(tr):.2e}'} | "
                     f"{float(r['final_velocity_error']):.1e} | "
                     f"{'yes' if str(r['converging']) == '1' else 'no'} |")
        L.append("")
    if th:
        L.append("**Critical delays** (Laplacian eigenvalues "
                 f"{', '.join(f'{v:g}' for v in th['laplacian_eigenvalues'])})")
        L.append("")
        L.append("| case | classic, both delayed, no damping: tau* (closed form) | "
                 "both delayed, the case's damping (discrete loop) | own state current (closed form, "
                 "first crossing) | own state current (discrete loop) |")
        L.append("|---|---|---|---|---|")
        for case, c in th["cases"].items():
            L.append(f"| {case} | {c['classic_full_delay_no_damping']['tau_star']:.4f} s | "
                     f"{fmt(c.get('discrete_first_unstable_delay_both_delayed'), 2)} s | "
                     f"{fmt(c['own_current_first_crossing'], 3) if c['own_current_first_crossing'] else 'none (delay-independent)'} | "
                     f"{fmt(c.get('discrete_first_unstable_delay_own_current'), 2)} |")
        L.append("")
    if missions_md:
        L.append("**Mission suite under the target link** (tools/missions.py)")
        L.append("")
        L.append(missions_md.strip())
        L.append("")
    return "\n".join(L)


def figures(points: list[dict], cons: list[dict] | None, th: dict | None, figdir: Path) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: figures skipped (run with .venv/bin/python)")
        return
    figdir.mkdir(parents=True, exist_ok=True)
    colors = {"A4": "tab:red", "robust": "tab:blue"}
    marks = {"diamond": "o", "diamond_crossing": "s"}
    groups = [("loss", ["loss_independent", "loss_bursts"]), ("burst_length", ["burst_length"]),
              ("delay", ["delay"]), ("period", ["period"]), ("range", ["range"])]
    for name, sweeps in groups:
        ps = [p for p in points if p["sweep"] in sweeps]
        if not ps:
            continue
        fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
        for sweep in sweeps:
            ls = "--" if sweep == "loss_bursts" else "-"
            for alg in ALGORITHMS:
                for scen in SCENARIOS:
                    q = sorted([p for p in ps if p["sweep"] == sweep and p["algorithm"] == alg
                                and p["scenario"] == scen], key=lambda p: p["x"])
                    if not q:
                        continue
                    xs = [p["x"] if not (name == "range" and p["x"] == 0) else 200 for p in q]
                    lab = f"{alg}, {scen}" + (", bursts" if sweep == "loss_bursts" else
                                              ", independent" if sweep == "loss_independent"
                                              else "")
                    kw = dict(color=colors[alg], marker=marks[scen], ls=ls, ms=4, label=lab,
                              capsize=2, lw=1.2)
                    fr = [p["arrived"] / p["n"] for p in q]
                    axs[0, 0].errorbar(xs, fr, yerr=[[f - p["arrived_lo"] for f, p in zip(fr, q)],
                                                     [p["arrived_hi"] - f for f, p in zip(fr, q)]],
                                       **kw)
                    med = [p["sep_median"] for p in q]
                    axs[0, 1].errorbar(xs, med, yerr=[[m - p["sep_min"] for m, p in zip(med, q)],
                                                      [p["sep_max"] - m for m, p in zip(med, q)]],
                                       **kw)
                    for ax, k in ((axs[1, 0], "rec"), (axs[1, 1], "vc")):
                        pts = [(x, p[f"{k}_median"], p[f"{k}_q1"], p[f"{k}_q3"])
                               for x, p in zip(xs, q) if math.isfinite(p[f"{k}_median"])]
                        if not pts:
                            ax.plot([], [], **{k2: v for k2, v in kw.items() if k2 != "capsize"})
                            continue
                        cap = 300.0
                        ax.errorbar([t[0] for t in pts], [t[1] for t in pts],
                                    yerr=[[t[1] - t[2] for t in pts],
                                          [min(t[3], cap) - t[1] for t in pts]], **kw)
        axs[0, 0].set_ylabel("all UAVs arrived (fraction; 95 % Wilson)")
        axs[0, 0].set_ylim(-0.05, 1.05)
        axs[0, 1].set_ylabel("minimum separation [m] (median; bars min-max)")
        axs[0, 1].axhline(2.0, color="k", lw=0.8, ls=":")
        axs[1, 0].set_ylabel("formation recovery after last encounter [s]\n"
                             "(median, bars quartiles; never = inf)")
        axs[1, 1].set_ylabel("velocity-consensus time [s]\n(median, bars quartiles)")
        xl = {"loss": "loss rate (solid: independent, dashed: bursts of mean >= 3)",
              "burst_length": "mean burst length at 30 % loss (0 = independent)",
              "delay": "delay [s]", "period": "broadcast period [s]",
              "range": "radio range [m] (plotted at 200: unlimited)"}[name]
        for ax in axs.flat:
            ax.set_xlabel(xl)
            ax.grid(alpha=0.3)
        axs[0, 0].legend(fontsize=7, loc="lower left")
        fig.suptitle(f"Diamond scenarios under a lossy, delayed radio: {name} varied "
                     "(others: loss 0.3, bursts 3, delay 0.2 s, 10 Hz)")
        fig.tight_layout()
        fig.savefig(figdir / f"communication_{name}.png", dpi=110)
        plt.close(fig)
    if th and cons:
        cases = [c for c in th["cases"] if "curve" in th["cases"][c]]
        fig, axs = plt.subplots(1, len(cases), figsize=(5 * len(cases), 4.2), squeeze=False)
        for ax, case in zip(axs[0], cases):
            c = th["cases"][case]
            cur = c["curve"]
            ax.plot([t for t, _, _ in cur], [r for _, r, _ in cur], "k-",
                    label="theory, own state current (simulator)")
            bd = [(t, r) for t, _, r in cur if r is not None]
            if bd:
                ax.plot([t for t, _ in bd], [r for _, r in bd], "k:",
                        label="theory, both delayed (classic)")
            rs = [r for r in cons if r["case"] == case and r.get("status") == "ok"]
            ax.plot([float(r["delay"]) for r in rs], [float(r["rate"]) for r in rs], "o",
                    color="tab:red", label="simulation (slope of ln e_v)")
            ax.axhline(0, color="gray", lw=0.8)
            g = c["gains"]
            ax.set_title(f"{case}: gamma1={g['gamma1']}, gamma2={g['gamma2']}, damping={g['c']}",
                         fontsize=9)
            ax.set_xlabel("delay tau [s]")
            ax.set_ylabel("growth rate of the disagreement [1/s]")
            top = max([0.05] + [float(r["rate"]) for r in rs if math.isfinite(float(r["rate"]))])
            bot = min([r for _, r, _ in cur if math.isfinite(r)] +
                      [float(r["rate"]) for r in rs if math.isfinite(float(r["rate"]))])
            ax.set_ylim(bot * 1.2 if bot < 0 else -0.01, top * 1.3)
            if g["gamma1"] < 0.1:
                ax.set_yscale("symlog", linthresh=1e-5)
                ax.set_ylim(bot * 2, max(top, 1e-3) * 2)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(figdir / "communication_consensus_delay.png", dpi=110)
        plt.close(fig)


# ----------------------------------------------------------------------------- main

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default=shutil.which("iapf_sim") or str(ROOT / "build/iapf_sim"))
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--figures", type=Path, help="where the PNGs go (default OUT/figures)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seeds", type=int, help="channel seeds per point (10; quick 3)")
    ap.add_argument("--target-seeds", type=int, help="seeds of the target link (30; quick 3)")
    ap.add_argument("--max-points", type=int, default=0, help="keep the first N points of each "
                    "sweep (0 = all; for tests)")
    ap.add_argument("--scenarios", default=None, help="comma list (default both; quick diamond)")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--missions", type=int, default=0, help="run the mission suite with this "
                    "many missions (0: skip)")
    ap.add_argument("--only", default="sweeps,targets,consensus,theory,missions,report")
    a = ap.parse_args(argv)
    if not Path(a.sim).exists():
        print(f"comm_sweep: no simulator at {a.sim} (give --sim)", file=sys.stderr)
        return 2
    stages = set(a.only.split(","))
    a.out.mkdir(parents=True, exist_ok=True)
    seeds = a.seeds or (3 if a.quick else 10)
    tseeds = a.target_seeds or (3 if a.quick else 30)
    scens = a.scenarios.split(",") if a.scenarios else (["diamond"] if a.quick else SCENARIOS)
    t0 = time.time()

    if "sweeps" in stages:
        pts = sweep_points(a.quick)
        if a.max_points:
            kept: dict[str, int] = {}
            pts = [p for p in pts if kept.setdefault(p[0], 0) < a.max_points
                   and not kept.update({p[0]: kept[p[0]] + 1})]
        jobs = [(a.sim, sw, x, scen, alg, seed, link) for sw, x, link in pts for scen in scens
                for alg in ALGORITHMS for seed in range(1, seeds + 1)]
        print(f"sweeps: {len(pts)} points x {len(scens)} scenarios x {len(ALGORITHMS)} "
              f"algorithms x {seeds} seeds = {len(jobs)} runs")
        rows = run_many(jobs, a.jobs, "sweeps")
        write_csv(a.out / "runs.csv", rows, RUN_FIELDS)
        write_csv(a.out / "points.csv", aggregate(rows), POINT_FIELDS)
    if "targets" in stages:
        jobs = [(a.sim, "target", 0.3, scen, alg, seed, dict(BASE)) for scen in scens
                for alg in ALGORITHMS for seed in range(1, tseeds + 1)]
        rows = run_many(jobs, a.jobs, "targets")
        write_csv(a.out / "targets_runs.csv", rows, RUN_FIELDS)
        write_csv(a.out / "targets.csv", aggregate(rows), POINT_FIELDS)
    cases = consensus_cases(a.quick)
    if "consensus" in stages:
        jobs = [(a.sim, case, g, tau, dur) for case, g, taus, dur in cases for tau in taus]
        t1 = time.time()
        with ThreadPoolExecutor(max_workers=a.jobs) as ex:
            crows = list(ex.map(lambda j: consensus_run(*j), jobs))
        print(f"  consensus: {len(crows)} runs, {time.time() - t1:.0f} s")
        write_csv(a.out / "consensus.csv", crows, CONS_FIELDS)
    th = None
    if "theory" in stages:
        th = theory(a.out, cases, a.quick)
        if (a.out / "consensus.csv").exists() and "rate_vs_delay" in next(iter(
                th["cases"].values())):
            crows = read_csv(a.out / "consensus.csv")
            for r in crows:
                rv = th["cases"].get(r["case"], {}).get("rate_vs_delay", {})
                v = rv.get(repr(float(r["delay"])))
                r["theory_rate"] = v["own_current"] if v else ""
            write_csv(a.out / "consensus.csv", crows, CONS_FIELDS)
        print(f"  theory: done, {time.time() - t0:.0f} s")
    if "missions" in stages and a.missions > 0:
        link = [f"communication.{k}={v!r}" for k, v in BASE.items()]
        cmd = [sys.executable, str(ROOT / "tools/missions.py"), "run", "--count",
               str(a.missions), "--seed", "2026", "--algorithms", "robust,A4", "--sim", a.sim,
               "--out", str(a.out / "missions"), "--jobs", str(a.jobs)]
        for s in link + ["communication.seed=1", "controller.message_timeout=1"]:
            cmd += ["--set", s]
        print("missions:", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    if "report" in stages:
        points = [{k: (float(v) if k not in ("sweep", "scenario", "algorithm") else v)
                   for k, v in r.items()} for r in read_csv(a.out / "points.csv")] \
            if (a.out / "points.csv").exists() else []
        for p in points:
            for k in ("n", "errors", "arrived", "collided", "recovered"):
                p[k] = int(p[k])
        targets = None
        if (a.out / "targets.csv").exists():
            targets = [{k: (v if k in ("sweep", "scenario", "algorithm") else
                            (int(float(v)) if k in ("n", "errors", "arrived", "collided",
                                                    "recovered") else float(v)))
                        for k, v in r.items()} for r in read_csv(a.out / "targets.csv")]
        cons = read_csv(a.out / "consensus.csv") if (a.out / "consensus.csv").exists() else None
        if th is None and (a.out / "theory.json").exists():
            th = json.loads((a.out / "theory.json").read_text())
        mmd = (a.out / "missions/table.md").read_text() \
            if (a.out / "missions/table.md").exists() else None
        if cons is not None:
            for r in cons:
                r["duration"] = float(r["duration"])
        figures(points, cons, th, a.figures or (a.out / "figures"))
        (a.out / "tables.md").write_text(tables(points, targets, cons, th, mmd))
    print(f"comm_sweep: done in {time.time() - t0:.0f} s, results in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
