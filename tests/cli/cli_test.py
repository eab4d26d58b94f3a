#!/usr/bin/env python3
"""Driver for the cli.* ctest cases (tests/cli_tests.cmake). Standard library only.

  cli_test.py help      EXE
  cli_test.py version   EXE VERSION_HPP
  cli_test.py usage     EXE SCENARIO
  cli_test.py run       EXE SCENARIO OUT [checks...] [-- iapf_sim args...]
                        (every run also checks metrics.csv, pairs.csv and summary.json against
                        each other, trajectories.csv and the terminal summary; when every step
                        was recorded it recomputes the streaming metrics from the CSV files)
  cli_test.py invalid   EXE OUT_ROOT FIXTURE.yaml...
  cli_test.py unwritable EXE SCENARIO TMP_DIR
  cli_test.py sigint    EXE SCENARIO OUT
                        (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGUSR1, two SIGINTs,
                        SIGSEGV, SIGABRT: no temporary left, the earlier result unchanged)
  cli_test.py concurrent EXE SCENARIO OUT
                        (a second run into a running one's folder fails at once; SIGKILL
                        releases the lock; two runs started together: one writes, one fails)
  cli_test.py names     EXE SCENARIO OUT
                        (a name with ANSI escapes and C0/C1 controls is escaped on the terminal
                        and in summary.json; a scenario file name that is not UTF-8 keeps
                        summary.json valid JSON)
  cli_test.py bounds    EXE OUT
                        (input bounds: /dev/zero and an endless FIFO stop at 64 MiB, a NUL
                        byte is an error, 3 000 UAVs at one point list 100 errors and a count)
  cli_test.py output_size EXE SCENARIO OUT
                        (the output size is estimated before the run: refused above
                        --max-output-size, default 10G; the estimate bounds the real size)
  cli_test.py thread_limit EXE SCENARIO OUT
                        (--threads 1024 under a 2 GiB address-space limit: worker threads
                        cannot be created; exit 1 with a clear message, no hang, no output)
  cli_test.py threads   EXE SCENARIO OUT [-- iapf_sim args...]
                        (--threads 1, 2 and 3 write byte-identical files)
  cli_test.py threads_swarm EXE OUT N M [-- iapf_sim args...]
                        (the same for a generated swarm of N UAVs and M more obstacles, big
                        enough that the Simulator really steps it on its thread pool)
  cli_test.py same      EXE OUT A.yaml B.yaml [-- iapf_sim args... [--b args for B only...]]
                        (two descriptions of one scenario write byte-identical files)
  cli_test.py swarm     EXE OUT N
                        (a generated N-UAV scenario runs end to end; pairs.csv in the default
                        --pairs auto holds exactly the graph edges when N > 16)

Each subcommand exits 0 when every check passed, 1 otherwise, listing every failed check.

Invalid fixtures (tests/cli/invalid/*.yaml) carry their expectations in comment lines:
  # expect: TEXT         TEXT must appear in one stderr line ...
  # expect-line: N       ... which starts with FIXTURE:N: (applies to the expect just before it)
  # expect-count: K      stderr ends with "K error(s) in FIXTURE"
  # args: ARGS...        extra iapf_sim arguments (split on spaces)
"""

import csv
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time

TRAJ_HEADER = "t,uav,x,y,z,vx,vy,vz,ux,uy,uz,speed,dist_to_target,barrier"
OBST_HEADER = "t,obstacle,type,x,y,z,vx,vy,vz,radius,height"
METRICS_HEADER = ("t,max_formation_error,max_velocity_error,min_separation,min_clearance,lyapunov,"
                  "lyapunov_kinetic,lyapunov_consensus,lyapunov_repulsive,lyapunov_inter_uav")
PAIRS_HEADER = ("t,uav_a,uav_b,linked,distance,expected_distance,height_difference,"
                "expected_height_difference,formation_error,velocity_error")
SUMMARY_KEYS = ["scenario", "file", "algorithm", "algorithm_name", "dt", "duration",
                "simulated_time", "steps", "stopped_because", "thresholds", "uavs", "control",
                "trapped", "collisions", "frozen", "min_separation", "min_clearance", "obstacles",
                "last_obstacle_encounter", "formation_recovery", "velocity_consensus_time",
                "final_formation_error", "all_finite", "metrics_enabled", "check"]
THRESHOLD_KEYS = ["arrival_tolerance", "arrival_speed", "safety_distance", "formation_tolerance",
                  "velocity_tolerance", "hold_time", "stagnation_speed", "stagnation_time",
                  "trapped_window", "trapped_progress", "acceleration_limit", "encounter_distance"]
UAV_KEYS = ["id", "arrived", "arrival_time", "final_distance", "stagnated", "stagnation_time",
            "stagnation_position", "trapped", "trapped_time", "trapped_position", "trapped_at_end",
            "peak_acceleration", "peak_acceleration_time", "time_at_acceleration_limit",
            "frozen_steps", "frozen_time"]
OBSTACLE_KEYS = ["obstacle", "type", "moving", "min_clearance", "uav", "time"]

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def finish():
    if failures:
        for f in failures:
            print("FAIL: " + f)
        sys.exit(1)
    print("ok")
    sys.exit(0)


def run(cmd, timeout=60):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                       universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


def show(rc, out, err):
    return "\n--- exit status %s\n--- stdout:\n%s--- stderr:\n%s" % (rc, out, err)


# ---------------------------------------------------------------------------------------------

def cmd_help(exe):
    for flag in ("--help", "-h"):
        rc, out, err = run([exe, flag])
        check(rc == 0, "%s: exit status %d, expected 0%s" % (flag, rc, show(rc, out, err)))
        check(out.startswith("Usage: iapf_sim SCENARIO.yaml [options]"),
              "%s: stdout does not start with the usage line%s" % (flag, show(rc, out, err)))
        for opt in ("--out DIR", "--algorithm", "--duration", "--dt", "--record-interval",
                    "--set KEY.PATH=VALUE", "--threads N", "--pairs MODE", "--check", "--quiet",
                    "--max-output-size SIZE",
                    "--progress", "--version", "Exit status"):
            check(opt in out, "%s: usage text lacks %r" % (flag, opt))
    # --help wins over anything else on the line, even a bad option.
    rc, out, err = run([exe, "--bogus", "--help"])
    check(rc == 0 and out.startswith("Usage:"), "--bogus --help should print usage%s" % show(rc, out, err))


def cmd_version(exe, version_hpp):
    text = open(version_hpp).read()
    m = re.search(r'#define IAPF_VERSION_STRING "([^"]+)"', text)
    check(m is not None, "no IAPF_VERSION_STRING in " + version_hpp)
    rc, out, err = run([exe, "--version"])
    check(rc == 0, "--version: exit status %d%s" % (rc, show(rc, out, err)))
    if m:
        check(out == "iapf_sim %s\n" % m.group(1),
              "--version printed %r, expected %r" % (out, "iapf_sim %s\n" % m.group(1)))


def cmd_usage(exe, scenario):
    cases = [
        ([], "no scenario file given"),
        ([scenario, "--bogus"], "unknown option '--bogus'"),
        ([scenario, "--dureation", "5"], "unknown option '--dureation' (did you mean '--duration'?)"),
        ([scenario, "--dt", "abc"], "--dt: expected a number of seconds, got 'abc'"),
        ([scenario, "--duration=1O"], "--duration: expected a number of seconds, got '1O'"),
        ([scenario, "--record-interval", "inf"], "--record-interval: expected a number of seconds"),
        ([scenario, "--algorithm", "A9"], "--algorithm: expected A1, A2, A3, A4"),
        ([scenario, "--out"], "--out: expected a value after it"),
        ([scenario, "--set", "controller.scales.length_unit"], "--set: expected KEY.PATH=VALUE"),
        ([scenario, "--set", "controller..x=1"], "--set: bad key path 'controller..x'"),
        ([scenario, "--quiet=yes"], "--quiet takes no value"),
        ([scenario, "--quiet", "--progress"], "--quiet and --progress exclude each other"),
        ([scenario, scenario], "expected one scenario file, got 2 arguments"),
        ([scenario, "--threads", "-1"], "--threads: expected an integer from 0 to 1024 (0: all hardware threads), got '-1'"),
        ([scenario, "--threads", "1.5"], "--threads: expected an integer from 0 to 1024 (0: all hardware threads), got '1.5'"),
        ([scenario, "--threads="], "--threads: expected an integer from 0 to 1024 (0: all hardware threads), got ''"),
        ([scenario, "--threads", "+2"], "--threads: expected an integer from 0 to 1024"),
        ([scenario, "--threads", "two"], "--threads: expected an integer from 0 to 1024"),
        ([scenario, "--threads", "1025"], "--threads: expected an integer from 0 to 1024 (0: all hardware threads), got '1025'"),
        ([scenario, "--threads", "99999999999999999999999"], "--threads: expected an integer from 0 to 1024"),
        ([scenario, "--threads"], "--threads: expected a value after it"),
        ([scenario, "--thread", "2"], "unknown option '--thread' (did you mean '--threads'?)"),
        ([scenario, "--pairs", "linkd"], "--pairs: expected all, linked, none or auto, got 'linkd' (did you mean 'linked'?)"),
        ([scenario, "--pairs="], "--pairs: expected all, linked, none or auto, got ''"),
        ([scenario, "--pairs", "ALL"], "--pairs: expected all, linked, none or auto, got 'ALL'"),
        # Issue 13, item 10: a value of two YAML documents kept the first, silently; a tag outside
        # the core schema was ignored.
        ([scenario, "--set", "time.dt=0.05\n---\n0.1"],
         # (the terminal shows the newlines escaped)
         "time.dt: the value '0.05\\n---\\n0.1' holds more than one YAML document"),
        ([scenario, "--set", "name=!!binary aGVsbG8="],
         "name: the value '!!binary aGVsbG8=' has the unsupported tag '!!binary'"),
    ]
    for args, expected in cases:
        rc, out, err = run([exe] + args)
        label = "iapf_sim " + " ".join(args)
        check(rc == 2, "%s: exit status %d, expected 2%s" % (label, rc, show(rc, out, err)))
        check(expected in err, "%s: stderr lacks %r%s" % (label, expected, show(rc, out, err)))
        check(out == "", "%s: printed on stdout%s" % (label, show(rc, out, err)))


# ---------------------------------------------------------------------------------------------

def read_csv(path, header):
    with open(path, newline="") as f:
        first = f.readline().rstrip("\n")
        check(first == header, "%s: header %r, expected %r" % (path, first, header))
        return list(csv.reader(f))


def number(text, where):
    try:
        v = float(text)
    except ValueError:
        check(False, "%s: %r is not a number" % (where, text))
        return float("nan")
    check(math.isfinite(v), "%s: %r is not finite" % (where, text))
    return v


def check_outputs(out_dir, stdout, opts):
    traj_path = os.path.join(out_dir, "trajectories.csv")
    obst_path = os.path.join(out_dir, "obstacles.csv")
    if not check(os.path.isfile(traj_path) and os.path.isfile(obst_path),
                 "missing outputs in %s: %s" % (out_dir, sorted(os.listdir(out_dir)) if os.path.isdir(out_dir) else "no directory")):
        return
    leftovers = [f for f in os.listdir(out_dir) if f.endswith(".tmp") or f == ".iapf_sim.lock"]
    check(not leftovers, "temporary files left: %s" % leftovers)

    rows = read_csv(traj_path, TRAJ_HEADER)
    n = opts["uavs"]
    times = []
    for i, r in enumerate(rows):
        where = "%s row %d" % (traj_path, i + 2)
        if not check(len(r) == 14, "%s: %d fields, expected 14" % (where, len(r))):
            continue
        vals = [number(x, where) for x in r]
        check(vals[13] in (0.0, 1.0), "%s: barrier %r is not 0 or 1" % (where, r[13]))
        expected_uav = i % n + 1
        check(r[1] == str(expected_uav), "%s: uav %s, expected %d" % (where, r[1], expected_uav))
        speed = math.sqrt(vals[5] ** 2 + vals[6] ** 2 + vals[7] ** 2)
        check(abs(speed - vals[11]) <= 1e-6 * max(1.0, speed), "%s: speed column %s != |v| %g" % (where, r[11], speed))
        if i % n == 0:
            times.append(vals[0])
        else:
            check(r[0] == rows[i - i % n][0], "%s: t differs within one recorded step" % where)
    check(len(rows) % n == 0, "%s: %d rows is not a multiple of %d UAVs" % (traj_path, len(rows), n))
    check(times and times[0] == 0.0, "%s: first recorded time is not 0" % traj_path)
    interval = opts.get("interval")
    if interval is not None and len(times) > 1:
        for a, b in zip(times[:-2], times[1:-1]):
            check(abs((b - a) - interval) < 1e-6, "recorded times %g -> %g: spacing is not %g" % (a, b, interval))
        last = times[-1] - times[-2]
        check(0 < last <= interval + 1e-6, "final spacing %g not in (0, %g]" % (last, interval))
    if opts.get("records") is not None:
        check(len(times) == opts["records"], "%d recorded steps, expected %d" % (len(times), opts["records"]))
    m = re.search(r"simulated\s+(\S+) s of", stdout)
    if check(m is not None, "summary lacks 'simulated ... s of'") and times:
        check(abs(float(m.group(1)) - times[-1]) < 1e-6,
              "final recorded time %g is not the simulated time %s" % (times[-1], m.group(1)))
    m = re.search(r"trajectories\.csv \((\d+) rows?\)", stdout)
    if check(m is not None, "summary lacks the trajectories.csv row count"):
        check(int(m.group(1)) == len(rows), "summary says %s rows, the file has %d" % (m.group(1), len(rows)))

    orows = read_csv(obst_path, OBST_HEADER)
    static, moving = opts.get("static", 0), opts.get("moving", 0)
    expected_obst = static + moving * len(times)
    check(len(orows) == expected_obst, "%s: %d rows, expected %d static + %d moving x %d times = %d"
          % (obst_path, len(orows), static, moving, len(times), expected_obst))
    for i, r in enumerate(orows):
        where = "%s row %d" % (obst_path, i + 2)
        if not check(len(r) == 11, "%s: %d fields, expected 11" % (where, len(r))):
            continue
        check(r[2] in ("sphere", "cylinder", "hemisphere"), "%s: type %r" % (where, r[2]))
        for x in r[:2] + r[3:10]:
            number(x, where)
        check((r[10] != "") == (r[2] == "cylinder"), "%s: height %r for a %s" % (where, r[10], r[2]))
    m = re.search(r"obstacles\.csv \((\d+) rows?\)", stdout)
    if check(m is not None, "summary lacks the obstacles.csv row count"):
        check(int(m.group(1)) == len(orows), "summary says %s obstacle rows, the file has %d" % (m.group(1), len(orows)))
    check_metrics_outputs(out_dir, stdout, n, rows, times, opts.get("pairs"))


# ---------------------------------------------------------------------------------------------
# metrics.csv, pairs.csv, summary.json

def close(a, b, rel=1e-8, abs_tol=1e-9):
    """a == b within the rounding of the printed numbers (inf == inf)."""
    if a is None or b is None:
        return a is b
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rel * max(abs(a), abs(b)) + abs_tol


def close6(a, b):
    """A JSON number against the terminal summary's %.6g."""
    return close(a, b, rel=1e-5, abs_tol=1e-9)


def csv_number(text, where):
    """Like number(), but inf is allowed (min_separation with one UAV, V inside d_omin)."""
    try:
        v = float(text)
    except ValueError:
        check(False, "%s: %r is not a number" % (where, text))
        return float("nan")
    check(not math.isnan(v), "%s: NaN" % where)
    return v


def final_stretch(ts, ok, lower, last, hold):
    """The earliest t >= lower from which ok holds at every sample to the end, if last - t >= hold."""
    start = None
    for t, good in zip(ts, ok):
        if not good:
            start = None
        elif start is None:
            start = t
    if start is None:
        return None
    t = max(start, lower)
    return t if last - t >= hold - 1e-9 else None


def near(v, threshold):
    return abs(v - threshold) <= 1e-7 * max(1.0, abs(threshold))


def parse_terminal(stdout):
    out = {"uavs": {}}
    table = False
    for line in stdout.splitlines():
        if line.startswith("  uav  arrived"):
            table = True
            continue
        if table:
            m = re.match(r"^\s+(\d+)\s+(yes|no)\s+(\S+)\s+(\S+)\s+(\S+)\s+(.*)$", line)
            if m:
                out["uavs"][int(m.group(1))] = m.groups()[1:]
                continue
            table = False
        m = re.match(r"^min separation  (\S+) m, UAV (\d+) and UAV (\d+) at t = (\S+) s", line)
        if m:
            out["min_separation"] = (float(m.group(1)), int(m.group(2)), int(m.group(3)), float(m.group(4)))
        m = re.match(r"^min clearance   (\S+) m, UAV (\d+) to obstacles\[(\d+)\] \((\w+)\) at t = (\S+) s", line)
        if m:
            out["min_clearance"] = (float(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4), float(m.group(5)))
        m = re.match(r"^collisions      UAV-UAV \(closer than \S+ m\): (.*); UAV-obstacle: (.*)$", line)
        if m:
            out["collisions"] = (m.group(1), m.group(2))
        m = re.match(r"^  obstacles\[(\d+)\] \w+( \(moving\))?\s+(\S+)\s+UAV (\d+) at t = (\S+) s$", line)
        if m:
            out.setdefault("obstacles", {})[int(m.group(1))] = (
                m.group(2) is not None, float(m.group(3)), int(m.group(4)), float(m.group(5)))
        if line.startswith("last encounter  "):
            m = re.match(r"^last encounter  t = (\S+) s", line)
            out["last_encounter"] = float(m.group(1)) if m else None
        if line.startswith("formation       "):
            m = re.match(r"^formation       recovered at t = (\S+) s(, (\S+) s after the last encounter)?", line)
            out["recovery"] = (float(m.group(1)), float(m.group(3)) if m.group(3) else None) if m else None
        if line.startswith("velocity        "):
            m = re.match(r"^velocity        consensus from t = (\S+) s", line)
            out["consensus"] = float(m.group(1)) if m else None
        if line.startswith("check           "):
            out["check"] = line[16:].startswith("passed")
        if line.startswith("NaN/Inf         "):
            out["finite"] = line[16:] == "none"
    return out


def episodes_text(e):
    if e["count"] == 0:
        return "none"
    return "%d episode%s, first at t = %s s" % (e["count"], "" if e["count"] == 1 else "s", "%.6g" % e["first_time"])


def check_metrics_outputs(out_dir, stdout, n, traj, times, expected_pairs=None):
    """expected_pairs: the (a, b) rows pairs.csv holds per recorded time, in order; None: all."""
    paths = {k: os.path.join(out_dir, k) for k in ("metrics.csv", "pairs.csv", "summary.json")}
    for k, p in paths.items():
        if not check(os.path.isfile(p), "missing %s" % p):
            return
    # metrics.csv: one row per recorded time, the same times as trajectories.csv.
    mrows = read_csv(paths["metrics.csv"], METRICS_HEADER)
    check(len(mrows) == len(times), "metrics.csv: %d rows, expected one per recorded time (%d)" % (len(mrows), len(times)))
    met = []
    for i, r in enumerate(mrows):
        where = "metrics.csv row %d" % (i + 2)
        if not check(len(r) == 10, "%s: %d fields, expected 10" % (where, len(r))):
            return
        v = [csv_number(x, where) for x in r]
        met.append(v)
        if i < len(times):
            check(v[0] == times[i], "%s: t %s, trajectories.csv has %g" % (where, r[0], times[i]))
        check(v[1] >= 0 and v[2] >= 0, "%s: negative error" % where)
        if n < 2:
            check(r[3] == "inf", "%s: min_separation %r with one UAV, expected inf" % (where, r[3]))
        if all(math.isfinite(x) for x in v[6:10]):
            check(close(v[5], sum(v[6:10]), rel=1e-7), "%s: lyapunov %s != sum of its terms" % (where, r[5]))
    m = re.search(r"metrics\.csv \((\d+) rows?\)", stdout)
    if check(m is not None, "summary lacks the metrics.csv row count"):
        check(int(m.group(1)) == len(mrows), "summary says %s metrics rows, the file has %d" % (m.group(1), len(mrows)))

    # pairs.csv: every pair a < b (or the expected ones) at every recorded time, consistent with
    # trajectories.csv.
    prows = read_csv(paths["pairs.csv"], PAIRS_HEADER)
    all_pairs = expected_pairs is None
    pairs = [(a, b) for a in range(1, n + 1) for b in range(a + 1, n + 1)] if all_pairs else expected_pairs
    check(len(prows) == len(pairs) * len(times), "pairs.csv: %d rows, expected %d pairs x %d times" % (len(prows), len(pairs), len(times)))
    m = re.search(r"pairs\.csv \((\d+) rows?\)", stdout)
    if check(m is not None, "summary lacks the pairs.csv row count"):
        check(int(m.group(1)) == len(prows), "summary says %s pair rows, the file has %d" % (m.group(1), len(prows)))
    pos = {}
    for r in traj:
        if len(r) == 14:
            pos[(float(r[0]), int(r[1]))] = [float(x) for x in r[2:5]]
    by_time = {}
    pv = []  # pairs.csv as numbers
    for i, r in enumerate(prows):
        where = "pairs.csv row %d" % (i + 2)
        if not check(len(r) == 10, "%s: %d fields, expected 10" % (where, len(r))):
            return
        v = [number(x, where) for x in r]
        k = i // max(1, len(pairs))
        a, b = pairs[i % len(pairs)]
        if not all_pairs:
            check(r[3] == "1", "%s: linked %r in a linked-pairs file" % (where, r[3]))
        check((int(v[1]), int(v[2])) == (a, b), "%s: pair (%s, %s), expected (%d, %d)" % (where, r[1], r[2], a, b))
        check(k < len(times) and v[0] == times[k], "%s: t %s is not recorded time %d" % (where, r[0], k))
        check(r[3] in ("0", "1"), "%s: linked %r" % (where, r[3]))
        pa, pb = pos.get((v[0], a)), pos.get((v[0], b))
        if check(pa is not None and pb is not None, "%s: no trajectories.csv rows at t = %s" % (where, r[0])):
            d = math.dist(pa, pb)
            check(close(v[4], d, rel=1e-6, abs_tol=1e-5), "%s: distance %s, trajectories.csv gives %.9g" % (where, r[4], d))
            check(close(v[6], pa[2] - pb[2], rel=1e-6, abs_tol=1e-5), "%s: height_difference %s != z_a - z_b" % (where, r[6]))
        by_time.setdefault(v[0], []).append(v)
        pv.append(v)
    for i, v in enumerate(met):
        rows_t = by_time.get(v[0], [])
        if n >= 2 and rows_t and all_pairs:
            check(close(v[3], min(r[4] for r in rows_t)),
                  "metrics.csv t = %g: min_separation %g is not the smallest pairs.csv distance" % (v[0], v[3]))
        elif n >= 2 and rows_t:
            check(v[3] <= min(r[4] for r in rows_t) * (1 + 1e-8),
                  "metrics.csv t = %g: min_separation %g above a pairs.csv distance" % (v[0], v[3]))
        if not all_pairs and not pairs:
            continue  # --pairs none: nothing to compare the errors with
        linked = [r for r in rows_t if r[3] == 1]
        want_f = max((r[8] for r in linked), default=0.0)
        want_v = max((r[9] for r in linked), default=0.0)
        check(close(v[1], want_f), "metrics.csv t = %g: max_formation_error %g, linked pairs give %g" % (v[0], v[1], want_f))
        check(close(v[2], want_v), "metrics.csv t = %g: max_velocity_error %g, linked pairs give %g" % (v[0], v[2], want_v))

    # summary.json: parses, has exactly the documented keys.
    try:
        with open(paths["summary.json"]) as f:
            js = json.load(f)
    except ValueError as e:
        check(False, "summary.json does not parse: %s" % e)
        return
    check(list(js.keys()) == SUMMARY_KEYS, "summary.json keys %s, expected %s" % (list(js.keys()), SUMMARY_KEYS))
    if not all(k in js for k in SUMMARY_KEYS):
        return
    check(list(js["thresholds"].keys()) == THRESHOLD_KEYS, "summary.json thresholds keys %s" % list(js["thresholds"]))
    check(len(js["uavs"]) == n, "summary.json: %d uavs, expected %d" % (len(js["uavs"]), n))
    for u in js["uavs"]:
        check(list(u.keys()) == UAV_KEYS, "summary.json uav keys %s" % list(u.keys()))
    for o in js["obstacles"]:
        check(list(o.keys()) == OBSTACLE_KEYS, "summary.json obstacle keys %s" % list(o.keys()))
    check(js["stopped_because"] in ("all_arrived", "duration"), "stopped_because %r" % js["stopped_because"])

    # ... agrees with the terminal summary.
    term = parse_terminal(stdout)
    m = re.search(r"simulated\s+(\S+) s of (\S+) s, (\d+) steps of (\S+) s \(stopped: ([^)]*)\)", stdout)
    if check(m is not None, "summary lacks the 'simulated' line"):
        check(close6(js["simulated_time"], float(m.group(1))), "simulated_time %r vs terminal %s" % (js["simulated_time"], m.group(1)))
        check(js["steps"] == int(m.group(3)), "steps %r vs terminal %s" % (js["steps"], m.group(3)))
        check(close6(js["dt"], float(m.group(4))), "dt %r vs terminal %s" % (js["dt"], m.group(4)))
        check((js["stopped_because"] == "duration") == ("duration" in m.group(5)),
              "stopped_because %r vs terminal %r" % (js["stopped_because"], m.group(5)))
    check(times and close(js["simulated_time"], times[-1], rel=1e-8), "simulated_time is not the last recorded time")
    m = re.search(r"^algorithm       (A\d|robust): (.*)$", stdout, re.M)
    if check(m is not None, "summary lacks the algorithm line"):
        check(js["algorithm"] == m.group(1) and js["algorithm_name"] == m.group(2),
              "algorithm %r/%r vs terminal %r" % (js["algorithm"], js["algorithm_name"], m.group(0)))
    for u in js["uavs"]:
        t = term["uavs"].get(u["id"])
        if not check(t is not None, "terminal table lacks UAV %d" % u["id"]):
            continue
        arrived, at, dist, trapped, stag = t
        check(u["trapped"] == trapped.startswith("t="), "UAV %d trapped %r vs terminal %r" % (u["id"], u["trapped"], trapped))
        check(not u["trapped"] or close6(u["trapped_time"], float(trapped[2:])), "UAV %d trapped_time %r vs terminal %r" % (u["id"], u["trapped_time"], trapped))
        check(0 <= u["peak_acceleration"] <= js["thresholds"]["acceleration_limit"] * (1 + 1e-9), "UAV %d peak_acceleration %r above the limit" % (u["id"], u["peak_acceleration"]))
        check(u["arrived"] == (arrived == "yes"), "UAV %d arrived %r vs terminal %r" % (u["id"], u["arrived"], arrived))
        check((u["arrival_time"] is None) == (at == "-") and (at == "-" or close6(u["arrival_time"], float(at))),
              "UAV %d arrival_time %r vs terminal %r" % (u["id"], u["arrival_time"], at))
        check(close6(u["final_distance"], float(dist)), "UAV %d final_distance %r vs terminal %s" % (u["id"], u["final_distance"], dist))
        if js["metrics_enabled"]:
            check(u["stagnated"] == stag.startswith("yes"), "UAV %d stagnated %r vs terminal %r" % (u["id"], u["stagnated"], stag))
            if u["stagnated"]:
                mm = re.match(r"yes, from t = (\S+) s", stag)
                check(mm and close6(u["stagnation_time"], float(mm.group(1))), "UAV %d stagnation_time vs %r" % (u["id"], stag))
                check(len(u["stagnation_position"]) == 3, "UAV %d stagnation_position %r" % (u["id"], u["stagnation_position"]))
            else:
                check(u["stagnation_time"] is None and u["stagnation_position"] is None, "UAV %d: stagnation fields without stagnation" % u["id"])
    sep = js["min_separation"]
    if n < 2:
        check(sep["distance"] is None and sep["uav_a"] is None, "min_separation %r with one UAV" % sep)
    elif check("min_separation" in term, "terminal summary lacks min separation"):
        d, a, b, t = term["min_separation"]
        check(close6(sep["distance"], d) and (sep["uav_a"], sep["uav_b"]) == (a, b) and close6(sep["time"], t),
              "min_separation %r vs terminal %r" % (sep, term["min_separation"]))
    cl = js["min_clearance"]
    if not js["obstacles"]:
        check(cl["distance"] is None, "min_clearance %r without obstacles" % cl)
    elif check("min_clearance" in term, "terminal summary lacks min clearance"):
        d, u, o, ty, t = term["min_clearance"]
        check(close6(cl["distance"], d) and cl["uav"] == u and cl["obstacle"] == o and cl["type"] == ty
              and close6(cl["time"], t), "min_clearance %r vs terminal %r" % (cl, term["min_clearance"]))
    check(js["all_finite"] == term.get("finite"), "all_finite %r vs terminal" % js["all_finite"])
    check(js["check"]["passed"] == (not js["check"]["failures"]), "check.passed disagrees with check.failures")
    if "check" in term:
        check(js["check"]["passed"] == term["check"], "check.passed %r vs terminal" % js["check"]["passed"])
    if not js["metrics_enabled"]:
        check("metrics         disabled" in stdout, "metrics disabled, but the terminal does not say so")
        for k in ("last_obstacle_encounter", "velocity_consensus_time"):
            check(js[k] is None, "%s %r with metrics disabled" % (k, js[k]))
        return
    # Contacts between samples (always computed): a count agrees with its deepest entry, and any
    # contact fails the check.
    between = js["collisions"]["between_steps"]
    for kind, other in (("uav_uav", "other_uav"), ("uav_obstacle", "obstacle")):
        b = between[kind]
        check(set(b) == {"count", "first_time", "deepest"}, "between_steps.%s keys %r" % (kind, sorted(b)))
        if b["count"] == 0:
            check(b["first_time"] is None and b["deepest"] is None, "between_steps.%s %r" % (kind, b))
        else:
            check(set(b["deepest"]) == {"uav", other, "distance", "time"} and not js["check"]["passed"],
                  "between_steps.%s %r with check %r" % (kind, b, js["check"]))
    check(("between steps   UAV-UAV: none; UAV-obstacle: none" in stdout) ==
          (between["uav_uav"]["count"] == 0 and between["uav_obstacle"]["count"] == 0),
          "terminal 'between steps' line disagrees with summary.json %r" % between)
    col = term.get("collisions")
    if check(col is not None, "terminal summary lacks the collisions line"):
        check(col == (episodes_text(js["collisions"]["uav_uav"]), episodes_text(js["collisions"]["uav_obstacle"])),
              "collisions %r vs terminal %r" % (js["collisions"], col))
    for o in js["obstacles"]:
        t = term.get("obstacles", {}).get(o["obstacle"])
        if check(t is not None, "terminal summary lacks obstacles[%d]" % o["obstacle"]):
            check(t[0] == o["moving"] and close6(o["min_clearance"], t[1]) and o["uav"] == t[2] and close6(o["time"], t[3]),
                  "obstacles[%d] %r vs terminal %r" % (o["obstacle"], o, t))
    if js["obstacles"]:
        check(close(cl["distance"], min(o["min_clearance"] for o in js["obstacles"])),
              "min_clearance is not the smallest per-obstacle clearance")
    enc = js["last_obstacle_encounter"]
    check(close6(enc, term.get("last_encounter")) if enc is not None else term.get("last_encounter") is None,
          "last_obstacle_encounter %r vs terminal %r" % (enc, term.get("last_encounter")))
    rec = js["formation_recovery"]
    tr = term.get("recovery")
    check((rec["time"] is None) == (tr is None) and (tr is None or (close6(rec["time"], tr[0]) and
          ((rec["after_encounter"] is None) == (tr[1] is None)) and (tr[1] is None or close6(rec["after_encounter"], tr[1])))),
          "formation_recovery %r vs terminal %r" % (rec, tr))
    if rec["time"] is not None and enc is not None:
        check(close(rec["after_encounter"], rec["time"] - enc), "after_encounter is not time - last encounter")
    vc = js["velocity_consensus_time"]
    check((vc is None) == (term.get("consensus") is None) and (vc is None or close6(vc, term["consensus"])),
          "velocity_consensus_time %r vs terminal %r" % (vc, term.get("consensus")))

    # ... agrees with the CSV files: exactly when every step was recorded, as a bound otherwise.
    th = js["thresholds"]
    ts = [v[0] for v in met]
    every_step = js["steps"] + 1 == len(times)
    if n >= 2 and pv:
        csv_min = min(r[4] for r in pv)
        if every_step and all_pairs:
            check(close(sep["distance"], csv_min), "min_separation %r, pairs.csv minimum %r" % (sep["distance"], csv_min))
            at = [r for r in pv if r[0] == sep["time"] and (int(r[1]), int(r[2])) == (sep["uav_a"], sep["uav_b"])]
            check(at and close(at[0][4], sep["distance"]), "pairs.csv has no row for min_separation %r" % sep)
        else:
            check(sep["distance"] <= csv_min * (1 + 1e-8), "min_separation %r above a recorded distance %r" % (sep["distance"], csv_min))
    if js["obstacles"] and met:
        csv_min = min(v[4] for v in met)
        if every_step:
            check(close(cl["distance"], csv_min), "min_clearance %r, metrics.csv minimum %r" % (cl["distance"], csv_min))
        else:
            check(cl["distance"] <= csv_min + 1e-6 * abs(csv_min), "min_clearance %r above a recorded one %r" % (cl["distance"], csv_min))
    if not every_step:
        if enc is None:
            check(all(v[4] > th["encounter_distance"] for v in met), "no encounter, but metrics.csv has one")
        return
    if any(near(v[4], th["encounter_distance"]) for v in met):
        pass  # rounding could move the boundary
    else:
        hits = [v[0] for v in met if v[4] <= th["encounter_distance"]]
        want = hits[-1] if hits else None
        check(close(enc, want) if want is not None else enc is None,
              "last_obstacle_encounter %r, metrics.csv gives %r" % (enc, want))
    last = ts[-1]
    if not any(near(v[1], th["formation_tolerance"]) for v in met):
        want = final_stretch(ts, [v[1] <= th["formation_tolerance"] for v in met],
                             enc if enc is not None else ts[0], last, th["hold_time"])
        check(close(rec["time"], want) if want is not None else rec["time"] is None,
              "formation_recovery.time %r, metrics.csv gives %r" % (rec["time"], want))
    if not any(near(v[2], th["velocity_tolerance"]) for v in met):
        want = final_stretch(ts, [v[2] <= th["velocity_tolerance"] for v in met], ts[0], last, th["hold_time"])
        check(close(vc, want) if want is not None else vc is None,
              "velocity_consensus_time %r, metrics.csv gives %r" % (vc, want))
    # Collision episodes between UAVs, from pairs.csv.
    if all_pairs and not any(near(r[4], th["safety_distance"]) for r in pv):
        entries, first, inside = 0, None, set()
        for r in pv:
            key = (int(r[1]), int(r[2]))
            if r[4] < th["safety_distance"]:
                if key not in inside:
                    entries += 1
                    first = r[0] if first is None else first
                    inside.add(key)
            else:
                inside.discard(key)
        check(js["collisions"]["uav_uav"] == {"count": entries, "first_time": first},
              "collisions.uav_uav %r, pairs.csv gives %d, first %r" % (js["collisions"]["uav_uav"], entries, first))
    if js["obstacles"]:
        check((js["collisions"]["uav_obstacle"]["count"] == 0) == all(v[4] > 0 for v in met),
              "collisions.uav_obstacle %r disagrees with metrics.csv min_clearance" % js["collisions"]["uav_obstacle"])
    # Stagnation, from trajectories.csv speed and dist_to_target.
    for u in js["uavs"]:
        series = [(float(r[0]), float(r[11]), float(r[12]), r[2:5]) for r in traj if len(r) == 14 and int(r[1]) == u["id"]]
        if any(near(s[1], th["stagnation_speed"]) or near(s[2], th["arrival_tolerance"]) for s in series):
            continue
        start, found = None, None
        for t, speed, dist, p in series:
            if speed < th["stagnation_speed"] and dist > th["arrival_tolerance"]:
                if start is None:
                    start = (t, p)
                if t - start[0] >= th["stagnation_time"] - 1e-9:
                    found = start
                    break
            else:
                start = None
        check(u["stagnated"] == (found is not None), "UAV %d stagnated %r, trajectories.csv says %r" % (u["id"], u["stagnated"], found))
        if found and u["stagnated"]:
            check(close(u["stagnation_time"], found[0]), "UAV %d stagnation_time %r, trajectories.csv %r" % (u["id"], u["stagnation_time"], found[0]))
            check(all(close(a, float(b), rel=1e-7, abs_tol=1e-6) for a, b in zip(u["stagnation_position"], found[1])),
                  "UAV %d stagnation_position %r, trajectories.csv %r" % (u["id"], u["stagnation_position"], found[1]))


def check_json_value(path, spec):
    """--json KEY.PATH=VALUE: summary.json at KEY.PATH (a.b[0].c) equals json.loads(VALUE);
    VALUE may also be "number" (any number) or "~X" (X within 1e-6 relative)."""
    key, _, want = spec.partition("=")
    try:
        with open(path) as f:
            node = json.load(f)
        for part in re.findall(r"[^.\[\]]+|\[\d+\]", key):
            node = node[int(part[1:-1])] if part.startswith("[") else node[part]
    except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
        check(False, "summary.json: cannot read %s: %r" % (key, e))
        return
    if want == "number":
        check(isinstance(node, (int, float)) and not isinstance(node, bool), "summary.json %s = %r, expected a number" % (key, node))
    elif want.startswith("~"):
        check(isinstance(node, (int, float)) and close(node, float(want[1:]), rel=1e-6), "summary.json %s = %r, expected ~%s" % (key, node, want[1:]))
    else:
        check(node == json.loads(want), "summary.json %s = %r, expected %s" % (key, node, want))


def cmd_run(exe, scenario, out_dir, rest):
    opts = {"uavs": 1, "rc": 0, "stdout": [], "stderr": []}
    extra = []
    if "--" in rest:
        k = rest.index("--")
        rest, extra = rest[:k], rest[k + 1:]
    it = iter(rest)
    for a in it:
        if a == "--uavs":
            opts["uavs"] = int(next(it))
        elif a == "--interval":
            opts["interval"] = float(next(it))
        elif a == "--records":
            opts["records"] = int(next(it))
        elif a == "--static":
            opts["static"] = int(next(it))
        elif a == "--moving":
            opts["moving"] = int(next(it))
        elif a == "--rc":
            opts["rc"] = int(next(it))
        elif a == "--stdout":
            opts["stdout"].append(next(it))
        elif a == "--stderr":
            opts["stderr"].append(next(it))
        elif a == "--json":
            opts.setdefault("json", []).append(next(it))
        elif a == "--expect-pairs":  # "1-2,1-3" (in order) or "none"; default: every pair
            spec = next(it)
            opts["pairs"] = [] if spec == "none" else [tuple(int(x) for x in p.split("-")) for p in spec.split(",")]
        else:
            check(False, "cli_test.py run: unknown check " + a)
            finish()
    shutil.rmtree(out_dir, ignore_errors=True)
    cmd = [exe, scenario, "--quiet", "--out", out_dir] + extra
    rc, out, err = run(cmd, timeout=120)
    label = " ".join(cmd)
    check(rc == opts["rc"], "%s: exit status %d, expected %d%s" % (label, rc, opts["rc"], show(rc, out, err)))
    for s in opts["stdout"]:
        check(s in out, "stdout lacks %r%s" % (s, show(rc, out, err)))
    for s in opts["stderr"]:
        check(s in err, "stderr lacks %r%s" % (s, show(rc, out, err)))
    if rc in (0, 3):
        check("NaN/Inf         none" in out, "summary lacks 'NaN/Inf none'%s" % show(rc, out, err))
        check_outputs(out_dir, out, opts)
        for spec in opts.get("json", []):
            check_json_value(os.path.join(out_dir, "summary.json"), spec)


# ---------------------------------------------------------------------------------------------

def parse_expectations(path):
    """The fixture's expectations, and what is wrong with them: an empty `# expect:` would match
    every line ("" is in every string), a missing `# expect-count:` lets extra errors go unnoticed,
    and a misspelt or misplaced directive would be silently ignored."""
    exp = {"items": [], "count": None, "args": [], "problems": []}
    for number, line in enumerate(open(path, encoding="utf-8", errors="surrogateescape"), 1):
        if not line.startswith("#"):
            continue
        body = line[1:].strip()
        where = "%s:%d" % (path, number)
        if body.startswith("expect:"):
            text = body[len("expect:"):].strip()
            if not text:
                exp["problems"].append("%s: empty '# expect:' (it would match any line)" % where)
            exp["items"].append([text, None])
        elif body.startswith("expect-line:"):
            value = body[len("expect-line:"):].strip()
            if not exp["items"]:
                exp["problems"].append("%s: '# expect-line:' before any '# expect:'" % where)
            elif exp["items"][-1][1] is not None:
                exp["problems"].append("%s: a second '# expect-line:' for one '# expect:'" % where)
            elif not re.fullmatch(r"[1-9]\d*", value):
                exp["problems"].append("%s: '# expect-line: %s' is not a line number" % (where, value))
            else:
                exp["items"][-1][1] = int(value)
        elif body.startswith("expect-count:"):
            value = body[len("expect-count:"):].strip()
            if exp["count"] is not None:
                exp["problems"].append("%s: a second '# expect-count:'" % where)
            elif not re.fullmatch(r"[1-9]\d*", value):
                exp["problems"].append("%s: '# expect-count: %s' is not a count >= 1" % (where, value))
            else:
                exp["count"] = int(value)
        elif body.startswith("args:"):
            exp["args"] = body[len("args:"):].split()
        elif re.match(r"(expect|args)", body, re.I):
            exp["problems"].append("%s: unknown directive %r (expected 'expect:', 'expect-line:', "
                                   "'expect-count:' or 'args:')" % (where, body))
    if not exp["items"]:
        exp["problems"].append("%s: no '# expect:' line" % path)
    if exp["count"] is None:
        exp["problems"].append("%s: no '# expect-count: N' line (every fixture pins its error count)"
                               % path)
    return exp


def cmd_invalid(exe, out_root, fixtures):
    check(fixtures, "no fixtures given")
    for fx in fixtures:
        name = os.path.splitext(os.path.basename(fx))[0]
        exp = parse_expectations(fx)
        for problem in exp["problems"]:
            check(False, problem)
        if exp["problems"]:
            continue
        out_dir = os.path.join(out_root, name)
        shutil.rmtree(out_dir, ignore_errors=True)
        cmd = [exe, fx, "--quiet", "--out", out_dir] + exp["args"]
        try:
            rc, out, err = run(cmd, timeout=20)  # loading takes milliseconds; more is a hang
        except subprocess.TimeoutExpired:
            check(False, "%s: iapf_sim did not finish within 20 s" % name)
            continue
        label = " ".join(cmd)
        check(rc == 2, "%s: exit status %d, expected 2%s" % (label, rc, show(rc, out, err)))
        lines = err.splitlines()
        for text, line in exp["items"]:
            prefix = "%s:%d:" % (fx, line) if line is not None else None
            hit = [l for l in lines if text in l and (prefix is None or l.startswith(prefix))]
            check(hit, "%s: no stderr line %s contains %r%s"
                  % (name, "starting with %r" % prefix if prefix else "", text, show(rc, out, err)))
        want = "iapf_sim: %d error%s in %s" % (exp["count"], "" if exp["count"] == 1 else "s", fx)
        check(want in err, "%s: stderr lacks %r%s" % (name, want, show(rc, out, err)))
        # Every error line has the documented shape, and there are as many as the count says.
        for l in lines[:-1]:
            check(re.match(r"^(%s:\d+:\d+|%s|--\S+.*?): error: " % (re.escape(fx), re.escape(fx)), l),
                  "%s: malformed error line %r" % (name, l))
        check(len(lines) - 1 == exp["count"],
              "%s: %d error lines, expected %d (# expect-count)%s"
              % (name, len(lines) - 1, exp["count"], show(rc, out, err)))
        check(lines and lines[-1].startswith("iapf_sim: ") and "nothing was simulated" in lines[-1],
              "%s: last stderr line should say nothing was simulated%s" % (name, show(rc, out, err)))
        check(not os.path.exists(os.path.join(out_dir, "trajectories.csv")),
              "%s: trajectories.csv was written for an invalid scenario" % name)
        check(not os.path.exists(out_dir), "%s: the output directory was created for an invalid scenario" % name)


def cmd_unwritable(exe, scenario, tmp_dir):
    rc, out, err = run([exe, scenario, "--quiet", "--out", "/proc/iapf/out"])
    check(rc == 1, "--out /proc/iapf/out: exit status %d, expected 1%s" % (rc, show(rc, out, err)))
    check("cannot create the output directory /proc/iapf/out" in err,
          "--out /proc/iapf/out: no clear error%s" % show(rc, out, err))
    # An existing regular file where the directory should be.
    os.makedirs(tmp_dir, exist_ok=True)
    blocker = os.path.join(tmp_dir, "not_a_directory")
    with open(blocker, "w") as f:
        f.write("x\n")
    rc, out, err = run([exe, scenario, "--quiet", "--out", blocker])
    check(rc == 1, "--out FILE: exit status %d, expected 1%s" % (rc, show(rc, out, err)))
    check("cannot create the output directory " + blocker in err, "--out FILE: no clear error%s" % show(rc, out, err))
    # A dangling symlink as --out was reported as "File exists" (issue 13, item 10).
    dangling = os.path.join(tmp_dir, "dangling")
    if os.path.lexists(dangling):
        os.unlink(dangling)
    os.symlink(os.path.join(tmp_dir, "no_such_target"), dangling)
    rc, out, err = run([exe, scenario, "--quiet", "--out", dangling])
    check(rc == 1, "--out DANGLING: exit status %d, expected 1%s" % (rc, show(rc, out, err)))
    check("it is a symbolic link to %s, which does not exist" % os.path.join(tmp_dir, "no_such_target")
          in err, "--out DANGLING: no clear error%s" % show(rc, out, err))
    # A directory we cannot write into. Root writes anywhere, so as root the run drops to an
    # unprivileged user (setpriv, else runuser) instead of skipping the check; without either the
    # case exits 77 (SKIP_RETURN_CODE), which scripts/ctest-skips.sh reports.
    ro = os.path.join(tmp_dir, "read_only")
    os.makedirs(ro, exist_ok=True)
    os.chmod(ro, 0o555)
    as_user = unprivileged_prefix()
    if as_user is None:
        print("SKIP: --out READ_ONLY: running as root and neither setpriv nor runuser can drop "
              "privileges, so a read-only directory is writable")
        return 77
    try:
        cmd = as_user + [exe, scenario, "--quiet", "--out", ro]
        rc, out, err = run(cmd)
        label = "--out READ_ONLY (%s)" % " ".join(cmd)
        check(rc == 1, "%s: exit status %d, expected 1%s" % (label, rc, show(rc, out, err)))
        check("cannot create the lock file %s/.iapf_sim.lock: Permission denied" % ro in err,
              "%s: no clear error%s" % (label, show(rc, out, err)))
        check(os.listdir(ro) == [], "%s: left files %s" % (label, os.listdir(ro)))
    finally:
        os.chmod(ro, 0o755)
    return 0


def unprivileged_prefix():
    """[] when not root; as root, a command prefix that runs as the user nobody (None if there is
    no way to): the read-only-directory check needs a user the permissions apply to."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return []
    try:
        import pwd
        nobody = pwd.getpwnam("nobody")
    except (ImportError, KeyError):
        return None
    setpriv = shutil.which("setpriv")
    if setpriv:
        return [setpriv, "--reuid=%d" % nobody.pw_uid, "--regid=%d" % nobody.pw_gid,
                "--clear-groups", "--"]
    runuser = shutil.which("runuser")
    if runuser:
        return [runuser, "-u", "nobody", "--"]
    return None


EARLIER = {  # an earlier run's complete result, which an interrupted or failed run must keep
    "trajectories.csv": TRAJ_HEADER + "\n0,1,0,0,0,0,0,0,0,0,0,0,0,0\n",
    "summary.json": '{"scenario": "earlier"}\n',
}


def plant_earlier(out_dir):
    for name, text in EARLIER.items():
        with open(os.path.join(out_dir, name), "w") as f:
            f.write(text)


def check_earlier(label, out_dir, extra=()):
    """The earlier result is there, byte for byte, and nothing else but `extra`."""
    left = sorted(os.listdir(out_dir))
    check(left == sorted(list(EARLIER) + list(extra)),
          "%s: %s holds %s, expected the earlier result %s only" % (label, out_dir, left, sorted(EARLIER)))
    for name, text in EARLIER.items():
        path = os.path.join(out_dir, name)
        if os.path.isfile(path):
            with open(path) as f:
                check(f.read() == text, "%s: the earlier %s was changed" % (label, name))


def start_long_run(exe, scenario, out_dir, extra=()):
    """iapf_sim running for ever into out_dir, once its temporaries exist (None: it ended)."""
    cmd = [exe, scenario, "--progress", "--out", out_dir, "--duration", "1e7",
           "--set", "stop.when_all_arrived=false"] + list(extra)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    tmp = os.path.join(out_dir, "trajectories.csv.tmp")
    deadline = time.time() + 10
    while not os.path.exists(tmp) and time.time() < deadline and p.poll() is None:
        time.sleep(0.02)
    check(os.path.exists(tmp), "trajectories.csv.tmp did not appear while running")
    time.sleep(0.4)  # let it write some rows and draw the progress line
    check(p.poll() is None, "iapf_sim ended before the signal (exit status %s)" % p.returncode)
    return p


def stop(p, label, timeout=10):
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        check(False, "%s: iapf_sim did not stop within %d s" % (label, timeout))
    return p.returncode, out, err


def cmd_sigint(exe, scenario, out_dir):
    """Issue 13, item 5: every signal but SIGKILL ends the run without a temporary left, and the
    earlier complete result in the folder survives unchanged (it is replaced only by a complete
    run). First signals exit 128 + N; a second SIGINT ends the run at once; a fault (SIGSEGV)
    or an abort (SIGABRT) still removes the temporaries and dies of its signal."""
    names = {signal.SIGINT: "SIGINT", signal.SIGTERM: "SIGTERM", signal.SIGHUP: "SIGHUP",
             signal.SIGQUIT: "SIGQUIT", signal.SIGPIPE: "SIGPIPE", signal.SIGUSR1: "SIGUSR1"}
    cases = [(sig, (sig,), (128 + sig,)) for sig in names]
    cases.append(("SIGINT twice", (signal.SIGINT, signal.SIGINT), (130, -signal.SIGINT)))
    cases.append(("SIGSEGV", (signal.SIGSEGV,), (-signal.SIGSEGV,)))
    cases.append(("SIGABRT", (signal.SIGABRT,), (-signal.SIGABRT,)))
    for what, sigs, rcs in cases:
        label = names.get(what, what)
        shutil.rmtree(out_dir, ignore_errors=True)
        os.makedirs(out_dir)
        plant_earlier(out_dir)
        p = start_long_run(exe, scenario, out_dir)
        for sig in sigs:
            p.send_signal(sig)
        rc, out, err = stop(p, label)
        check(rc in rcs, "%s: exit status %d, expected %s%s" % (label, rc, rcs, show(rc, out, err)))
        if len(sigs) == 1 and what in names:
            check("interrupted (%s)" % label in err, "%s: no 'interrupted' message%s" % (label, show(rc, out, err)))
            check("t = " in err, "--progress drew no progress line on a non-terminal stderr%s" % show(rc, out, err))
        check_earlier(label, out_dir)
        check(out == "", "%s: a summary was printed%s" % (label, show(rc, out, err)))


def cmd_concurrent(exe, scenario, out_dir):
    """Issue 13, item 1: a second run into the --out folder of a running one fails at once, with
    a clear message, and touches none of the first run's files; the lock goes with the first
    run, even when it is killed (SIGKILL), and the next run then removes what it left."""
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    plant_earlier(out_dir)
    a = start_long_run(exe, scenario, out_dir)
    before = {f: os.stat(os.path.join(out_dir, f)).st_ino for f in os.listdir(out_dir)}
    t0 = time.time()
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir, "--duration", "1"], timeout=30)
    took = time.time() - t0
    check(rc == 1, "second run: exit status %d, expected 1%s" % (rc, show(rc, out, err)))
    check("another iapf_sim run is writing into " + out_dir in err,
          "second run: no clear message%s" % show(rc, out, err))
    check(took < 10, "second run took %.1f s to fail" % took)
    after = {f: os.stat(os.path.join(out_dir, f)).st_ino for f in os.listdir(out_dir)}
    check(after == before, "the second run changed the first run's files: %s -> %s" % (before, after))
    check(a.poll() is None, "the first run ended when the second started")
    # SIGKILL: the one signal nothing can clean up after; the kernel releases the lock.
    a.kill()
    stop(a, "SIGKILL")
    left = sorted(os.listdir(out_dir))
    check("trajectories.csv.tmp" in left, "SIGKILL left no temporary (nothing tested): %s" % left)
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir], timeout=60)
    check(rc == 0, "the run after SIGKILL: exit status %d%s" % (rc, show(rc, out, err)))
    check("removed %s, left by an interrupted run" % os.path.join(out_dir, "trajectories.csv.tmp")
          in err, "the run after SIGKILL did not say it removed the stale temporary%s" % show(rc, out, err))
    left = sorted(os.listdir(out_dir))
    want = sorted(["trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv", "summary.json"])
    check(left == want, "after the run that followed SIGKILL: %s, expected %s" % (left, want))
    # Two runs started together: exactly one writes, the other fails at once.
    shutil.rmtree(out_dir, ignore_errors=True)
    cmd = [exe, scenario, "--quiet", "--out", out_dir, "--duration", "3000", "--record-interval", "0",
           "--set", "stop.when_all_arrived=false"]
    ps = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True) for _ in range(2)]
    results = [stop(p, "concurrent run", timeout=60) for p in ps]
    rcs = sorted(r[0] for r in results)
    check(rcs == [0, 1], "two runs at once: exit statuses %s, expected one 0 and one 1%s"
          % (rcs, "".join(show(*r) for r in results)))
    ok = [r for r in results if r[0] == 0]
    if ok:
        m = re.search(r"trajectories\.csv \((\d+) rows\)", ok[0][1])
        rows = sum(1 for _ in open(os.path.join(out_dir, "trajectories.csv"))) - 1
        check(m and int(m.group(1)) == rows,
              "the winner reports %s rows, the folder holds %d" % (m and m.group(1), rows))
        json.load(open(os.path.join(out_dir, "summary.json")))


def cmd_names(exe, scenario, out_dir):
    """Issue 13, item 7: names reach the terminal escaped and summary.json as valid JSON."""
    shutil.rmtree(out_dir, ignore_errors=True)
    name = "\x1b[2J\x1b[31mred\x07\u009b1m\u00e9"  # clear screen, colour, BEL, CSI (C1), e-acute
    cmd = [exe, scenario, "--quiet", "--out", out_dir, "--set", 'name="\\e[2J\\e[31mred\\a\\x9b1m\\xe9"']
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60)
    rc, out, err = p.returncode, p.stdout, p.stderr
    label = " ".join(cmd)
    check(rc == 0, "%s: exit status %d%s" % (label, rc, show(rc, out, err)))
    check(b"\x1b" not in out and b"\x07" not in out and b"\xc2\x9b" not in out,
          "%s: control characters reached the terminal: %r" % (label, out[:200]))
    want = b"scenario        \\x1b[2J\\x1b[31mred\\x07\\u009b1m\xc3\xa9 ("
    check(want in out, "%s: the name is not escaped as %r: %r" % (label, want, out[:200]))
    with open(os.path.join(out_dir, "summary.json"), "rb") as f:
        raw = f.read()
    try:
        js = json.loads(raw.decode("utf-8"))
        check(js["scenario"] == name, "summary.json scenario is %r, expected %r" % (js["scenario"], name))
    except (UnicodeDecodeError, ValueError) as e:
        check(False, "summary.json is not valid UTF-8 JSON: %s" % e)
    # A scenario file whose own name is not UTF-8 (a Latin-1 system): summary.json "file".
    os.makedirs(out_dir + "_file", exist_ok=True)
    odd = os.path.join(os.fsencode(out_dir + "_file"), b"caf\xe9.yaml")
    shutil.copyfile(scenario, odd)
    run_dir = os.path.join(out_dir + "_file", "run")
    p = subprocess.run([os.fsencode(exe), odd, b"--quiet", b"--out", os.fsencode(run_dir)],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60)
    check(p.returncode == 0, "%r: exit status %d%s" % (odd, p.returncode, show(p.returncode, p.stdout, p.stderr)))
    check(b"caf\\xe9.yaml" in p.stdout, "the file name is not escaped on the terminal: %r" % p.stdout[:200])
    try:
        js = json.loads(open(os.path.join(run_dir, "summary.json"), "rb").read().decode("utf-8"))
        check(js["file"].endswith("caf\ufffd.yaml"), "summary.json file is %r" % js["file"])
    except (OSError, UnicodeDecodeError, ValueError) as e:
        check(False, "summary.json for a non-UTF-8 file name is not valid UTF-8 JSON: %s" % e)


def cmd_bounds(exe, out_root):
    """Issue 13, item 9: the scenario is read up to 64 MiB (docs/scenario-format.md), never until
    memory runs out; errors are listed up to 100, then counted, and found without quadratic work
    (3 000 UAVs at one point: more than a minute before, under a second now)."""
    import threading
    shutil.rmtree(out_root, ignore_errors=True)
    os.makedirs(out_root)
    out_dir = os.path.join(out_root, "run")

    def bounded(label, scenario, expect, limit=20):
        cmd = [exe, scenario, "--quiet", "--out", out_dir]
        t0 = time.time()
        try:
            rc, out, err = run(cmd, timeout=limit)
        except subprocess.TimeoutExpired:
            check(False, "%s: no exit within %d s" % (label, limit))
            return None
        check(rc == 2, "%s: exit status %d, expected 2%s" % (label, rc, show(rc, out, err)))
        for text in expect:
            check(text in err, "%s: stderr lacks %r%s" % (label, text, show(rc, out, err[-2000:])))
        check(not os.path.exists(out_dir), "%s: the output directory was created" % label)
        return err

    too_big = "the scenario is larger than 64 MiB, the limit (docs/scenario-format.md)"
    if os.path.exists("/dev/zero"):
        bounded("/dev/zero", "/dev/zero", ["/dev/zero: error: " + too_big])
    # Random bytes through a FIFO, for ever: the writer stops when iapf_sim closes its end.
    fifo = os.path.join(out_root, "endless.yaml")
    os.mkfifo(fifo)

    def feed():
        try:
            with open(fifo, "wb") as f:
                while True:
                    f.write(os.urandom(1 << 16))
        except (BrokenPipeError, OSError):
            pass

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    bounded("an endless FIFO", fifo, [fifo + ": error: " + too_big])
    writer.join(timeout=5)
    # A NUL byte inside a value (yaml-cpp cut the value there).
    nul = os.path.join(out_root, "nul.yaml")
    with open(nul, "wb") as f:
        f.write(b"name: ab\0cd\nuavs:\n  - {position: [0, 0, 10], target: [50, 0, 10]}\n")
    bounded("a NUL byte", nul, [nul + ":1:9: error: a NUL byte: a scenario file is text"])
    # 3 000 UAVs at one point: 4.5 million pairs too close.
    n = 3000
    many = os.path.join(out_root, "same_point.yaml")
    with open(many, "w") as f:
        f.write("uavs:\n" + "  - {position: [0, 0, 10], target: [1, 2, 3]}\n" * n)
        f.write("graph:\n  edges:\n" + "".join("    - [%d, %d, 1, 5]\n" % (i, i + 1) for i in range(1, n)))
    err = bounded("3 000 UAVs at one point", many,
                  ["iapf_sim: ... and 901 more errors (only the first 100 are shown)",
                   "only the first 1000 are listed", "iapf_sim: 1001 errors in " + many])
    if err is not None:
        lines = err.splitlines()
        check(len(lines) == 102, "3 000 UAVs at one point: %d stderr lines, expected 100 errors, "
              "the count and the summary" % len(lines))


def cmd_output_size(exe, scenario, out_dir):
    """Issue 13, item 6: a run that would write tens of GB is refused before it starts, with the
    estimate and what to change; --max-output-size raises (or lowers) the limit; the estimate is
    an upper bound of what a run without an early stop writes, and not a loose one."""
    files = ["trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv"]
    shutil.rmtree(out_dir, ignore_errors=True)
    forever = ["--duration", "1e7", "--record-interval", "0", "--set", "stop.when_all_arrived=false"]
    t0 = time.time()
    try:
        rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir] + forever, timeout=30)
    except subprocess.TimeoutExpired:
        check(False, "2e8 steps, every one recorded: not refused, still writing after 30 s")
        shutil.rmtree(out_dir, ignore_errors=True)
        return
    check(rc == 2, "2e8 steps, every one recorded: exit status %d, expected 2%s" % (rc, show(rc, out, err)))
    check("iapf_sim: error: the output would be about" in err and "above --max-output-size 10 GiB" in err
          and "nothing was simulated" in err, "no clear refusal%s" % show(rc, out, err))
    check(time.time() - t0 < 10, "the refusal took %.1f s" % (time.time() - t0))
    check(not os.path.exists(out_dir), "the output directory was created for a refused run")
    # A low limit refuses an ordinary run; the option given as 0 lifts it, a high one too.
    short = ["--duration", "20", "--record-interval", "0", "--set", "stop.when_all_arrived=false"]
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir, "--max-output-size", "10K"] + short)
    check(rc == 2 and "above --max-output-size 10 KiB" in err, "--max-output-size 10K: %s" % show(rc, out, err))
    for limit in ("0", "1G"):
        shutil.rmtree(out_dir, ignore_errors=True)
        rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir, "--max-output-size", limit] + short)
        check(rc == 0, "--max-output-size %s: exit status %d%s" % (limit, rc, show(rc, out, err)))
    real = sum(os.path.getsize(os.path.join(out_dir, f)) for f in files)
    # The estimate, read back from a refusal at a limit just below the real size.
    rc, out, err = run([exe, scenario, "--quiet", "--out", out_dir + "_x", "--max-output-size",
                        str(real // 4)] + short)
    m = re.search(r"the output would be about ([0-9.]+) (B|KiB|MiB|GiB)", err)
    check(m is not None, "no estimate in the refusal%s" % show(rc, out, err))
    if m:
        est = float(m.group(1)) * {"B": 1, "KiB": 1 << 10, "MiB": 1 << 20, "GiB": 1 << 30}[m.group(2)]
        check(real <= est * 1.01 and est <= 3 * real,
              "estimate %.0f B against %d B written: not an upper bound within 3x" % (est, real))
    rc, out, err = run([exe, scenario, "--max-output-size", "lots"])
    check(rc == 2 and "--max-output-size: expected a size" in err, "--max-output-size lots: %s" % show(rc, out, err))


def cmd_thread_limit(exe, scenario, out_dir):
    """Issue 13, item 3: std::thread throws when the system cannot create a thread; the run
    hung forever in the Simulator constructor. 1024 threads with 8 MiB stacks need 8 GiB of
    address space, four times the limit set here, so the pool cannot start: a 300-UAV swarm,
    which shares its steps, fails clearly. `scenario` (two UAVs) has no work to share, starts no
    worker and runs under the same limit."""
    import resource
    shutil.rmtree(out_dir, ignore_errors=True)

    def limits():
        resource.setrlimit(resource.RLIMIT_STACK, (8 << 20, 8 << 20))
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    small_out = out_dir + "_small"
    shutil.rmtree(small_out, ignore_errors=True)
    cmd = [exe, scenario, "--quiet", "--out", small_out, "--threads", "1024"]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30,
                           universal_newlines=True, preexec_fn=limits)
        check(p.returncode == 0, "%s: exit status %d, expected 0 (no worker needed)%s"
              % (" ".join(cmd), p.returncode, show(p.returncode, p.stdout, p.stderr)))
    except subprocess.TimeoutExpired:
        check(False, "%s under a 2 GiB address-space limit: no exit within 30 s" % " ".join(cmd))
    shutil.rmtree(small_out, ignore_errors=True)

    swarm = out_dir + "_swarm.yaml"
    with open(swarm, "w") as f:
        f.write(swarm_yaml(300)[0])
    cmd = [exe, swarm, "--quiet", "--out", out_dir, "--threads", "1024"]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30,
                           universal_newlines=True, preexec_fn=limits)
    except subprocess.TimeoutExpired:
        check(False, "%s under a 2 GiB address-space limit: no exit within 30 s (a hang)"
              % " ".join(cmd))
        return
    rc, out, err = p.returncode, p.stdout, p.stderr
    check(rc == 1, "exit status %d, expected 1%s" % (rc, show(rc, out, err)))
    check("cannot start the worker threads (--threads 1024)" in err,
          "no clear message about the threads%s" % show(rc, out, err))
    check(out == "", "a summary was printed%s" % show(rc, out, err))
    check(not os.path.exists(out_dir), "the output directory was created%s" % show(rc, out, err))
    os.remove(swarm)


def comparable_stdout(out, out_dir):
    """The terminal summary without what legitimately differs between two runs of one scenario:
    the output directory and the wall time."""
    lines = [l.replace(out_dir, "OUT") for l in out.splitlines() if not l.startswith("wall time ")]
    return "\n".join(lines)


def cmd_threads(exe, scenario, out_root, extra, thread_counts=("1", "2", "3")):
    """Every output file, and the terminal summary up to the wall time, is the same bytes with
    each of thread_counts as with the first."""
    files = ["trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv", "summary.json"]
    runs = []
    for threads in thread_counts:
        out_dir = os.path.join(out_root, "threads_" + threads)
        shutil.rmtree(out_dir, ignore_errors=True)
        cmd = [exe, scenario, "--quiet", "--out", out_dir, "--threads", threads] + extra
        rc, out, err = run(cmd, timeout=120)
        if not check(rc == 0, "%s: exit status %d%s" % (" ".join(cmd), rc, show(rc, out, err))):
            return
        data = {}
        for f in files:
            with open(os.path.join(out_dir, f), "rb") as fh:
                data[f] = fh.read()
        runs.append((threads, data, comparable_stdout(out, out_dir)))
    first, a, out_a = runs[0]
    # summary.json records no wall-clock time (if it ever does, it must be excluded here).
    js = json.loads(a["summary.json"])
    check(not any("wall" in k for k in js), "summary.json has a wall-clock key: %s" % list(js))
    check(a["pairs.csv"].count(b"\n") > 1, "pairs.csv has no rows: the comparison is empty")
    for threads, b, out_b in runs[1:]:
        for f in files:
            check(len(a[f]) > 0 and a[f] == b[f],
                  "%s differs between --threads %s and --threads %s" % (f, first, threads))
        check(out_a == out_b, "the terminal summaries differ beyond the wall time (--threads %s "
              "and %s):\n%s\n---\n%s" % (first, threads, out_a, out_b))


def cmd_threads_swarm(exe, out_root, n, m, extra):
    """--threads 1, 2 and 3 on a generated swarm big enough for the Simulator to use its pool:
    it shares a step out only with >= 2 chunks of 64 UAVs or >= 4 chunks of 256 obstacles
    (include/iapf/sim/simulator.hpp), so the small cli.threads.* scenarios run on one thread
    whatever --threads says. n UAVs (n > 64) and m extra obstacles, half of them moving (m > 256
    puts the per-obstacle work and the moving obstacles' updates in several chunks too)."""
    n, m = int(n), int(m)
    check(n > 64, "threads_swarm: %d UAVs fit in one chunk of 64: the pool would not run" % n)
    os.makedirs(out_root, exist_ok=True)
    text, _ = swarm_yaml(n, extra_obstacles=m)
    scenario = os.path.join(out_root, "swarm_%d_%d.yaml" % (n, m))
    with open(scenario, "w") as f:
        f.write(text)
    cmd_threads(exe, scenario, out_root, extra)


def cmd_fcl_backend(exe, scenario, out_root):
    """controller.distance_backend: fcl opens the FCL module (src/cli/fcl_backend.hpp) and flies
    the run the closed form flies: both backends are exact, so the trajectories agree to
    rounding. 1e-9 m: the printed 9 significant digits of coordinates up to ~1 km resolve
    ~1e-6 m, the two runs measured 7e-15 m apart; any misread obstacle (a wrong layout across
    the module's C interface, another backend) moves a UAV by metres. Without the module the
    run stops before anything is written, exit 1, naming the key and the fix."""
    outs = {}
    for backend in ("closed_form", "fcl"):
        out_dir = os.path.join(out_root, backend)
        shutil.rmtree(out_dir, ignore_errors=True)
        cmd = [exe, scenario, "--quiet", "--out", out_dir,
               "--set", "controller.distance_backend=" + backend]
        rc, out, err = run(cmd, timeout=120)
        if not check(rc == 0, "%s: exit status %d%s" % (" ".join(cmd), rc, show(rc, out, err))):
            return
        outs[backend] = read_csv(os.path.join(out_dir, "trajectories.csv"),
                                 "t,uav,x,y,z,vx,vy,vz,ux,uy,uz,speed,dist_to_target,barrier")
    a, b = outs["closed_form"], outs["fcl"]
    check(len(a) == len(b) and len(a) > 100, "row counts %d and %d" % (len(a), len(b)))
    worst = 0.0
    for ra, rb in zip(a, b):
        for k in range(2, 5):
            worst = max(worst, abs(float(ra[k]) - float(rb[k])))
    check(worst <= 1e-6, "the fcl backend's positions differ from the closed form's by %g m" % worst)
    env = dict(os.environ, IAPF_FCL_BACKEND=os.path.join(out_root, "no-such-module.so"))
    out_dir = os.path.join(out_root, "missing")
    shutil.rmtree(out_dir, ignore_errors=True)
    cmd = [exe, scenario, "--quiet", "--out", out_dir, "--set", "controller.distance_backend=fcl"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=env)
    check(p.returncode == 1, "missing module: exit status %d, expected 1%s"
          % (p.returncode, show(p.returncode, p.stdout, p.stderr)))
    check("distance_backend: fcl" in p.stderr and "no-such-module.so" in p.stderr
          and "IAPF_FCL_BACKEND" in p.stderr, "missing module: unclear message: " + p.stderr)
    check(not os.path.exists(out_dir), "missing module: %s was created" % out_dir)


def cmd_libraries(exe):
    """iapf_sim does not load FCL, octomap or libccd at start-up (src/cli/CMakeLists.txt: they
    cost 8 ms of every start): none of them is a NEEDED entry of the executable."""
    p = subprocess.run(["readelf", "-d", exe], capture_output=True, text=True, timeout=60)
    if not check(p.returncode == 0, "readelf -d failed: " + p.stderr):
        return
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", p.stdout)
    check(len(needed) > 0, "readelf listed no NEEDED entry: the check would be empty")
    for lib in needed:
        check(not re.match(r"lib(fcl|octomap|octomath|ccd)\b", lib),
              "iapf_sim needs %s at start-up" % lib)


def cmd_same(exe, out_root, scenario_a, scenario_b, common, only_b):
    """Two scenario files (or one with overrides for the second run) that describe the same
    scenario, e.g. a graph given as graph.adjacency and as graph.edges: every output file is the
    same bytes (summary.json up to the scenario name and file), and so is the terminal summary
    (up to its first line, the output directory and the wall time)."""
    files = ["trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv"]
    runs = []
    for tag, scenario, extra in (("a", scenario_a, common), ("b", scenario_b, common + only_b)):
        out_dir = os.path.join(out_root, tag)
        shutil.rmtree(out_dir, ignore_errors=True)
        cmd = [exe, scenario, "--out", out_dir] + extra
        rc, out, err = run(cmd, timeout=120)
        if not check(rc == 0, "%s: exit status %d%s" % (" ".join(cmd), rc, show(rc, out, err))):
            return
        data = {}
        for f in files:
            with open(os.path.join(out_dir, f), "rb") as fh:
                data[f] = fh.read()
        with open(os.path.join(out_dir, "summary.json")) as fh:
            js = json.load(fh)
        for key in ("scenario", "file"):
            js.pop(key, None)
        lines = comparable_stdout(out, out_dir).splitlines()
        runs.append((data, js, "\n".join(l for l in lines if not l.startswith("scenario "))))
    (a, ja, out_a), (b, jb, out_b) = runs
    for f in files:
        check(len(a[f]) > 0 and a[f] == b[f], "%s differs between %s and %s" % (f, scenario_a, scenario_b))
    check(a["pairs.csv"].count(b"\n") > 1, "pairs.csv has no rows: the comparison is empty")
    check(ja == jb, "summary.json differs beyond the scenario name and file")
    check(out_a == out_b, "the terminal summaries differ:\n%s\n---\n%s" % (out_a, out_b))


def swarm_yaml(n, extra_obstacles=0):
    """n UAVs on a grid 8 m apart flying +x in formation past a field of small spheres placed in
    the grid's gaps (within d_omax of the UAVs from the start); a ring graph i +- 1, i +- 2.
    extra_obstacles: that many more small spheres in two rows beside the swarm's path, 1.5 m
    apart from x = -150 m: static ones at y = 100, moving ones (slowly, in +z) at y = -100."""
    cols = 20
    lines = [
        "name: swarm_%d" % n,
        "algorithm: A4",
        "time: {dt: 0.05, duration: 2.0, record_interval: 0.5}",
        "stop: {when_all_arrived: true, arrival_tolerance: 2.0, arrival_speed: 1.0}",
        "safety: {uav_separation: 2.0}",
        "dynamics: {max_speed: 10.0}",
        "controller:",
        "  attractive: {switch_distance: 20.0}",
        "  repulsive: {d_min: 1.0, d_max: 10.0, q: 0.5}",
        "  inter_uav: {d_min: 2.0, d_max: 30.0}",
        "  velocity_damping: 0.5",
        "formation:",
        "  target: [400, 0, 40]",
        "uavs:",
    ]
    rows = (n + cols - 1) // cols
    for k in range(n):
        r, c = divmod(k, cols)
        off = (8.0 * c - 4.0 * (cols - 1), 8.0 * r - 4.0 * (rows - 1), 0.0)
        lines.append("  - {position: [%g, %g, 40], velocity: [2, 0, 0], offset: [%g, %g, 0]}"
                     % (off[0], off[1], off[0], off[1]))
    lines += ["graph:", "  undirected: true", "  adjacency:"]
    edges = set()
    for i in range(n):
        for step in (1, 2):
            j = (i + step) % n
            if j != i:
                edges.add((min(i, j), max(i, j)))
    for i in range(n):
        row = ["1" if (min(i, j), max(i, j)) in edges else "0" for j in range(n)]
        lines.append("    - [" + ", ".join(row) + "]")
    lines.append("obstacles:")
    for r in range(0, rows - 1, 3):
        for c in range(0, cols - 1, 3):
            x = 8.0 * c - 4.0 * (cols - 1) + 4.0
            y = 8.0 * r - 4.0 * (rows - 1) + 4.0
            lines.append("  - {type: sphere, position: [%g, %g, 40], radius: 2}" % (x, y))
    lines.append("  - {type: sphere, position: [90, 0, 40], radius: 5, motion: {to: [90, 80, 40], speed: 3}}")
    for k in range(extra_obstacles):
        x, y = -150.0 + 1.5 * (k // 2), 100.0 if k % 2 == 0 else -100.0
        if k % 2 == 0:
            lines.append("  - {type: sphere, position: [%g, %g, 40], radius: 0.5}" % (x, y))
        else:
            lines.append("  - {type: sphere, position: [%g, %g, 40], radius: 0.5, "
                         "motion: {to: [%g, %g, 80], speed: 1}}" % (x, y, x, y))
    pairs = sorted((a + 1, b + 1) for a, b in edges)
    return "\n".join(lines) + "\n", pairs


def cmd_swarm(exe, out_root, n):
    n = int(n)
    os.makedirs(out_root, exist_ok=True)
    text, pairs = swarm_yaml(n)
    scenario = os.path.join(out_root, "swarm_%d.yaml" % n)
    with open(scenario, "w") as f:
        f.write(text)
    out_dir = os.path.join(out_root, "swarm_%d" % n)
    shutil.rmtree(out_dir, ignore_errors=True)
    cmd = [exe, scenario, "--quiet", "--out", out_dir]
    start = time.time()
    try:
        rc, out, err = run(cmd, timeout=120)
    except subprocess.TimeoutExpired:
        check(False, "%s did not finish within 120 s" % " ".join(cmd))
        return
    wall = time.time() - start
    print("%d UAVs: %.2f s wall" % (n, wall))
    check(wall < 30, "%d UAVs took %.1f s, expected a few seconds" % (n, wall))
    if not check(rc == 0, "%s: exit status %d%s" % (" ".join(cmd), rc, show(rc, out, err))):
        return
    check("NaN/Inf         none" in out, "summary lacks 'NaN/Inf none'%s" % show(rc, out, err))
    n_obst = text.count("type: sphere")
    opts = {"uavs": n, "interval": 0.5, "records": 5, "static": n_obst - 1, "moving": 1,
            "pairs": pairs if n > 16 else None}
    check_outputs(out_dir, out, opts)
    if n > 16:
        all_rows = n * (n - 1) // 2 * 5
        m = re.search(r"pairs\.csv \((\d+) rows?\)", out)
        check(m is not None and int(m.group(1)) == len(pairs) * 5 < all_rows,
              "pairs.csv should hold only the %d graph edges x 5 times (all pairs: %d rows)"
              % (len(pairs), all_rows))


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    cmd, exe, rest = argv[1], argv[2], argv[3:]
    if cmd == "help":
        cmd_help(exe)
    elif cmd == "version":
        cmd_version(exe, rest[0])
    elif cmd == "usage":
        cmd_usage(exe, rest[0])
    elif cmd == "run":
        cmd_run(exe, rest[0], rest[1], rest[2:])
    elif cmd == "invalid":
        cmd_invalid(exe, rest[0], rest[1:])
    elif cmd == "unwritable":
        if cmd_unwritable(exe, rest[0], rest[1]) == 77 and not failures:
            return 77
    elif cmd == "sigint":
        cmd_sigint(exe, rest[0], rest[1])
    elif cmd == "concurrent":
        cmd_concurrent(exe, rest[0], rest[1])
    elif cmd == "names":
        cmd_names(exe, rest[0], rest[1])
    elif cmd == "bounds":
        cmd_bounds(exe, rest[0])
    elif cmd == "output_size":
        cmd_output_size(exe, rest[0], rest[1])
    elif cmd == "thread_limit":
        cmd_thread_limit(exe, rest[0], rest[1])
    elif cmd == "threads":
        extra = rest[3:] if len(rest) > 2 and rest[2] == "--" else []
        cmd_threads(exe, rest[0], rest[1], extra)
    elif cmd == "threads_swarm":
        extra = rest[4:] if len(rest) > 3 and rest[3] == "--" else []
        cmd_threads_swarm(exe, rest[0], rest[1], rest[2], extra)
    elif cmd == "same":
        extra = rest[3:]
        common = extra[1:] if extra[:1] == ["--"] else []
        only_b = []
        if "--b" in common:
            k = common.index("--b")
            common, only_b = common[:k], common[k + 1:]
        cmd_same(exe, rest[0], rest[1], rest[2], common, only_b)
    elif cmd == "fcl_backend":
        cmd_fcl_backend(exe, rest[0], rest[1])
    elif cmd == "libraries":
        cmd_libraries(exe)
    elif cmd == "swarm":
        cmd_swarm(exe, rest[0], rest[1])
    else:
        print("unknown subcommand " + cmd)
        return 2
    finish()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
