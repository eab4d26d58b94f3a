#!/usr/bin/env python3
"""Independent check of an iapf_sim run from its CSV files alone (standard library only).

Reads DIR/trajectories.csv and DIR/obstacles.csv and verifies, with its own closed-form obstacle
distances (not the library's):
  * no NaN or Inf anywhere;
  * every UAV's last recorded distance to its target is within --arrival-tolerance;
  * no two UAVs are ever closer than --separation (at every recorded time);
  * no UAV is ever inside an obstacle (signed distance > 0 at every recorded time), moving ones
    at their recorded positions.
Record every step (iapf_sim --record-interval 0) for the checks to cover the whole run.
Exit 0 when all hold, 1 otherwise, 2 on unreadable input.
"""
import argparse
import collections
import csv
import math
import sys


def sphere(p, c, r):
    return math.dist(p, c) - r


def cylinder(p, base, r, h):
    dr = math.hypot(p[0] - base[0], p[1] - base[1]) - r
    dz = max(base[2] - p[2], p[2] - (base[2] + h))
    if dr <= 0 and dz <= 0:
        return max(dr, dz)
    return math.hypot(max(dr, 0.0), max(dz, 0.0))


def hemisphere(p, base, r):
    rho = math.hypot(p[0] - base[0], p[1] - base[1])
    below = base[2] - p[2]
    if below > 0:  # under the base plane: nearest point on the base disk or its rim
        return below if rho <= r else math.hypot(rho - r, below)
    d = math.dist(p, base)
    return d - r if d > r else -min(r - d, -below)


def signed_distance(p, ob):
    kind, c, r, h = ob
    if kind == "sphere":
        return sphere(p, c, r)
    if kind == "cylinder":
        return cylinder(p, c, r, h)
    if kind == "hemisphere":
        return hemisphere(p, c, r)
    raise ValueError(f"unknown obstacle type {kind!r}")


def finite_row(row, names):
    for n in names:
        v = float(row[n])
        if not math.isfinite(v):
            return n
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--arrival-tolerance", type=float, required=True, help="m")
    ap.add_argument("--separation", type=float, required=True, help="minimum UAV distance, m")
    args = ap.parse_args()
    try:
        with open(f"{args.run_dir}/trajectories.csv", newline="") as f:
            traj = list(csv.DictReader(f))
        with open(f"{args.run_dir}/obstacles.csv", newline="") as f:
            obst = list(csv.DictReader(f))
    except OSError as e:
        print(f"check_run: {e}", file=sys.stderr)
        return 2
    if not traj:
        print("check_run: trajectories.csv has no rows", file=sys.stderr)
        return 2

    failures = []
    numeric = ["t", "x", "y", "z", "vx", "vy", "vz", "ux", "uy", "uz"]
    by_time = collections.OrderedDict()
    last = {}
    for row in traj:
        bad = finite_row(row, numeric)
        if bad:
            failures.append(f"non-finite {bad} at t={row['t']} uav {row['uav']}")
        p = (float(row["x"]), float(row["y"]), float(row["z"]))
        by_time.setdefault(row["t"], []).append((row["uav"], p))
        last[row["uav"]] = row

    # Obstacles: static ones appear at t=0 only; moving ones at every recorded time.
    static, moving = {}, collections.defaultdict(dict)
    rows_per_obstacle = collections.Counter(r["obstacle"] for r in obst)
    for r in obst:
        ob = (r["type"], (float(r["x"]), float(r["y"]), float(r["z"])), float(r["radius"]),
              float(r["height"] or 0))
        if rows_per_obstacle[r["obstacle"]] == 1:
            static[r["obstacle"]] = ob
        else:
            moving[r["t"]][r["obstacle"]] = ob

    for uav, row in sorted(last.items()):
        d = float(row["dist_to_target"])
        if not d <= args.arrival_tolerance:
            failures.append(f"uav {uav} ends {d:.3f} m from its target (tolerance {args.arrival_tolerance} m)")

    min_sep, min_clear = math.inf, math.inf
    for t, uavs in by_time.items():
        for i in range(len(uavs)):
            for j in range(i + 1, len(uavs)):
                d = math.dist(uavs[i][1], uavs[j][1])
                if d < min_sep:
                    min_sep, sep_at = d, (t, uavs[i][0], uavs[j][0])
        obstacles = dict(static)
        if moving:
            if t not in moving:
                failures.append(f"obstacles.csv has no moving-obstacle row at t={t}")
            obstacles.update(moving.get(t, {}))
        for uav, p in uavs:
            for name, ob in obstacles.items():
                d = signed_distance(p, ob)
                if d < min_clear:
                    min_clear, clear_at = d, (t, uav, name)
    if min_sep < args.separation:
        failures.append(f"uavs {sep_at[1]} and {sep_at[2]} are {min_sep:.3f} m apart at t={sep_at[0]} "
                        f"(minimum {args.separation} m)")
    if min_clear <= 0:
        failures.append(f"uav {clear_at[1]} is inside obstacle {clear_at[2]} at t={clear_at[0]} "
                        f"(signed distance {min_clear:.3f} m)")
    print(f"check_run: {len(by_time)} recorded times, {len(last)} UAVs, min separation {min_sep:.3f} m, "
          f"min clearance {min_clear:.3f} m")
    for msg in failures:
        print(f"check_run: FAIL: {msg}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
