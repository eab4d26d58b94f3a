#!/usr/bin/env python3
"""python.compare: tools/compare.py prints one table whose 4 rows agree with the summary.json
files, and fails (only) when a simulation fails.

    test_compare.py IAPF_SIM OUT_DIR

Standard library only (compare.py needs no matplotlib). The scenario is scenarios/diamond.yaml cut
to 20 s (`-- --duration 20`), so no UAV arrives: compare must still exit 0.
"""
import json
import math
import os
import subprocess
import sys

from venv_python import ROOT, Checks

COMPARE = os.path.join(ROOT, "tools", "compare.py")
SCENARIO = os.path.join(ROOT, "scenarios", "diamond.yaml")
ALGS = ["A1", "A2", "A3", "A4"]


def close(cell, value, what, c):
    """cell: the table's text; value: the summary's number (None: never/n/a)."""
    if value is None:
        return c.check(cell in ("never", "n/a", "no moving"), f"{what}: {cell!r} for null")
    try:
        x = float(cell)
    except ValueError:
        return c.check(False, f"{what}: {cell!r} is not a number (summary: {value})")
    return c.check(abs(x - value) <= 0.0051, f"{what}: table {x} vs summary.json {value}")


def num(v):
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def main():
    sim, out = sys.argv[1], sys.argv[2]
    c = Checks("test_compare")
    cmd = [sys.executable, COMPARE, SCENARIO, "--sim", sim, "--out", out, "--markdown", "--",
           "--duration", "20", "--record-interval", "0.5"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    print(p.stdout)
    c.check(p.returncode == 0, f"compare exit {p.returncode} (stderr: {p.stderr.strip()[-300:]})")
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("|")]
    c.check(len(lines) == 6, f"markdown table: header, separator and 4 rows ({len(lines)} lines)")
    header = [x.strip() for x in lines[0].strip("|").split("|")] if lines else []
    rows = [[x.strip() for x in ln.strip("|").split("|")] for ln in lines[2:]]
    c.check([r[0] for r in rows] == ALGS, f"rows are A1..A4: {[r[0] for r in rows]}")
    col = {h: i for i, h in enumerate(header)}
    for r in rows:
        a = r[0]
        try:
            with open(os.path.join(out, a, "summary.json")) as fh:
                s = json.load(fh)
        except (OSError, ValueError) as e:
            c.check(False, f"{a}: summary.json: {e}")
            continue
        c.check(s.get("algorithm") == a, f"{a}: summary.json algorithm {s.get('algorithm')}")
        g = lambda name: r[col[name]] if name in col and col[name] < len(r) else "?"  # noqa
        uavs = s["uavs"]
        c.check(g("arrived") == f"{sum(u['arrived'] for u in uavs)}/{len(uavs)}",
                f"{a}: arrived {g('arrived')}")
        c.check(g("stagnated") == str(sum(bool(u["stagnated"]) for u in uavs)),
                f"{a}: stagnated {g('stagnated')}")
        col_s = s["collisions"]
        bs = col_s["between_steps"]
        c.check(g("collisions UAV-UAV / UAV-obstacle") ==
                f"{col_s['uav_uav']['count'] + bs['uav_uav']['count']} / "
                f"{col_s['uav_obstacle']['count'] + bs['uav_obstacle']['count']}",
                f"{a}: collisions {g('collisions UAV-UAV / UAV-obstacle')}")
        c.check(g("trapped") == str(sum(bool(u["trapped"]) for u in uavs)),
                f"{a}: trapped {g('trapped')}")
        close(g("min separation [m]"), num(s["min_separation"]["distance"]),
              f"{a}: min separation", c)
        close(g("min clearance [m]"), num(s["min_clearance"]["distance"]),
              f"{a}: min clearance", c)
        moving = [o["min_clearance"] for o in s["obstacles"] if o["moving"]]
        close(g("min clearance to moving obstacles [m]"), min(moving) if moving else None,
              f"{a}: min clearance moving", c)
        fr = s["formation_recovery"]
        close(g("formation recovered at t [s]"), num(fr["time"]), f"{a}: recovery time", c)
        after = g("formation recovery after last encounter [s]")
        if num(fr["after_encounter"]) is None and num(fr["time"]) is not None:
            c.check(after == "no encounter", f"{a}: recovery after encounter {after!r}")
        else:
            close(after, num(fr["after_encounter"]), f"{a}: recovery after encounter", c)
        close(g("velocity consensus time [s]"), num(s["velocity_consensus_time"]),
              f"{a}: velocity consensus", c)
        close(g("simulated time [s]"), num(s["simulated_time"]), f"{a}: simulated time", c)
        c.check(abs(s["simulated_time"] - 20.0) < 1e-6, f"{a}: simulated 20 s")

    # Plain text: one table, 4 data rows after the dashes.
    p = subprocess.run(cmd[:cmd.index("--markdown")] + cmd[cmd.index("--markdown") + 1:],
                       capture_output=True, text=True)
    c.check(p.returncode == 0, f"plain compare exit {p.returncode}")
    text = p.stdout.splitlines()
    dash = next((i for i, ln in enumerate(text) if ln.startswith("---")), None)
    data = text[dash + 1:] if dash is not None else []
    c.check([ln.split()[0] for ln in data if ln.strip()] == ALGS,
            f"plain table has rows A1..A4: {data}")

    # A simulation that fails (exit 2: bad --dt) makes compare fail; a missing --sim is exit 2.
    p = subprocess.run([sys.executable, COMPARE, SCENARIO, "--sim", sim, "--out",
                        os.path.join(out, "bad"), "--algorithms", "A4", "--", "--dt", "-1"],
                       capture_output=True, text=True)
    c.check(p.returncode == 1, f"failing simulation: compare exit {p.returncode} == 1")
    c.check("FAILED" in p.stdout and "exit 2" in p.stdout,
            f"failing simulation: reported in the table: {p.stdout!r}")
    p = subprocess.run([sys.executable, COMPARE, SCENARIO, "--sim", os.path.join(out, "nope")],
                       capture_output=True, text=True)
    c.check(p.returncode == 2 and "--sim" in p.stderr, f"missing --sim: exit {p.returncode}")
    return c.report()


if __name__ == "__main__":
    sys.exit(main())
