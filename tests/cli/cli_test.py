#!/usr/bin/env python3
"""Driver for the cli.* ctest cases (tests/cli_tests.cmake). Standard library only.

  cli_test.py help      EXE
  cli_test.py version   EXE VERSION_HPP
  cli_test.py usage     EXE SCENARIO
  cli_test.py run       EXE SCENARIO OUT [checks...] [-- iapf_sim args...]
  cli_test.py invalid   EXE OUT_ROOT FIXTURE.yaml...
  cli_test.py unwritable EXE SCENARIO TMP_DIR
  cli_test.py sigint    EXE SCENARIO OUT

Each subcommand exits 0 when every check passed, 1 otherwise, listing every failed check.

Invalid fixtures (tests/cli/invalid/*.yaml) carry their expectations in comment lines:
  # expect: TEXT         TEXT must appear in one stderr line ...
  # expect-line: N       ... which starts with FIXTURE:N: (applies to the expect just before it)
  # expect-count: K      stderr ends with "K error(s) in FIXTURE"
  # args: ARGS...        extra iapf_sim arguments (split on spaces)
"""

import csv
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
                    "--set KEY.PATH=VALUE", "--check", "--quiet", "--progress", "--version",
                    "Exit status"):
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
    leftovers = [f for f in os.listdir(out_dir) if f.endswith(".tmp")]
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


# ---------------------------------------------------------------------------------------------

def parse_expectations(path):
    exp = {"items": [], "count": None, "args": []}
    for line in open(path):
        if not line.startswith("#"):
            continue
        body = line[1:].strip()
        if body.startswith("expect:"):
            exp["items"].append([body[len("expect:"):].strip(), None])
        elif body.startswith("expect-line:"):
            if exp["items"]:
                exp["items"][-1][1] = int(body[len("expect-line:"):])
        elif body.startswith("expect-count:"):
            exp["count"] = int(body[len("expect-count:"):])
        elif body.startswith("args:"):
            exp["args"] = body[len("args:"):].split()
    return exp


def cmd_invalid(exe, out_root, fixtures):
    check(fixtures, "no fixtures given")
    for fx in fixtures:
        name = os.path.splitext(os.path.basename(fx))[0]
        exp = parse_expectations(fx)
        if not check(exp["items"] or exp["count"], "%s: no '# expect:' line" % fx):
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
        if exp["count"] is not None:
            want = "iapf_sim: %d error%s in %s" % (exp["count"], "" if exp["count"] == 1 else "s", fx)
            check(want in err, "%s: stderr lacks %r%s" % (name, want, show(rc, out, err)))
        # Every error line has the documented shape.
        for l in lines[:-1]:
            check(re.match(r"^(%s:\d+:\d+|%s|--\S+.*?): error: " % (re.escape(fx), re.escape(fx)), l),
                  "%s: malformed error line %r" % (name, l))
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
    # A directory we cannot write into (skipped as root, who can write anywhere).
    if hasattr(os, "geteuid") and os.geteuid() != 0:
        ro = os.path.join(tmp_dir, "read_only")
        os.makedirs(ro, exist_ok=True)
        os.chmod(ro, 0o555)
        try:
            rc, out, err = run([exe, scenario, "--quiet", "--out", ro])
            check(rc == 1, "--out READ_ONLY: exit status %d, expected 1%s" % (rc, show(rc, out, err)))
            check("trajectories.csv.tmp" in err, "--out READ_ONLY: no clear error%s" % show(rc, out, err))
            check(os.listdir(ro) == [], "--out READ_ONLY: left files %s" % os.listdir(ro))
        finally:
            os.chmod(ro, 0o755)


def cmd_sigint(exe, scenario, out_dir):
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    stale = os.path.join(out_dir, "trajectories.csv")
    with open(stale, "w") as f:  # an earlier run's result must not survive a failed run
        f.write(TRAJ_HEADER + "\n0,1,0,0,0,0,0,0,0,0,0,0,0,0\n")
    cmd = [exe, scenario, "--progress", "--out", out_dir, "--duration", "1e7",
           "--set", "stop.when_all_arrived=false"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    tmp = os.path.join(out_dir, "trajectories.csv.tmp")
    deadline = time.time() + 10
    while not os.path.exists(tmp) and time.time() < deadline and p.poll() is None:
        time.sleep(0.02)
    check(os.path.exists(tmp), "trajectories.csv.tmp did not appear while running")
    time.sleep(0.5)  # let it write some rows and draw the progress line
    check(p.poll() is None, "iapf_sim ended before the signal (exit status %s)" % p.returncode)
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        check(False, "iapf_sim did not stop within 10 s of SIGINT")
    rc = p.returncode
    check(rc == 130, "exit status %d after SIGINT, expected 130%s" % (rc, show(rc, out, err)))
    check("interrupted (SIGINT)" in err, "no 'interrupted' message%s" % show(rc, out, err))
    check("t = " in err, "--progress drew no progress line on a non-terminal stderr%s" % show(rc, out, err))
    left = sorted(os.listdir(out_dir))
    check(left == [], "files left in %s after SIGINT: %s" % (out_dir, left))
    check(out == "", "a summary was printed after SIGINT%s" % show(rc, out, err))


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
        cmd_unwritable(exe, rest[0], rest[1])
    elif cmd == "sigint":
        cmd_sigint(exe, rest[0], rest[1])
    else:
        print("unknown subcommand " + cmd)
        return 2
    finish()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
