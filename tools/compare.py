#!/usr/bin/env python3
"""Run one scenario under each algorithm of §5.2 and print one comparison table.

    compare.py SCENARIO [--sim PATH] [--out DIR] [--algorithms A1,A2,A3,A4[,robust]] [--plots]
               [--markdown] [-- IAPF_SIM_ARGS...]

For every algorithm Ak it runs `iapf_sim SCENARIO --algorithm Ak --out DIR/Ak --quiet [ARGS]`
(ARGS: everything after `--`, e.g. `-- --duration 20`), reads DIR/Ak/summary.json and prints one
row: arrivals, stagnated UAVs, collision episodes, minimum separation and clearances, formation
recovery, velocity consensus and simulated time. Times are in s, distances in m, "never" means the
run ended without it (see the summary's thresholds). --plots also draws each run's figures with
tools/plot_run.py (needs the .venv from scripts/setup-python.sh).

Standard library only. Exit status: 0 when every simulation completed (a UAV that does not arrive
is a result, not a failure); 1 when a simulation failed (iapf_sim exit 1 or 2), its summary is
missing or unreadable, or a plot failed; 2 on a bad command line or a missing iapf_sim.
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SIM = os.path.join(ROOT, "build", "iapf_sim")
ALGORITHMS = ("A1", "A2", "A3", "A4")  # the default: the paper's four
KNOWN = ALGORITHMS + ("robust",)         # robust: ours, beyond the paper (docs/model.md)
BUILD_HINT = ("cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && "
              "cmake --build build --target iapf_sim")

# (key, plain-text header (lines split at "|"), markdown header)
COLUMNS = [
    ("algorithm", "algo-|rithm", "algorithm"),
    ("arrived", "arrived|", "arrived"),
    ("stagnated", "stag-|nated", "stagnated"),
    ("trapped", "trap-|ped", "trapped"),
    ("collisions", "collisions|uav/obst", "collisions UAV-UAV / UAV-obstacle"),
    ("min_separation", "min sep|[m]", "min separation [m]"),
    ("min_clearance", "min clear|[m]", "min clearance [m]"),
    ("min_clearance_moving", "min clear|moving [m]", "min clearance to moving obstacles [m]"),
    ("recovery_time", "formation|recovered [s]", "formation recovered at t [s]"),
    ("recovery_after", "recovery after|encounter [s]",
     "formation recovery after last encounter [s]"),
    ("consensus", "velocity|consensus [s]", "velocity consensus time [s]"),
    ("simulated", "simulated|[s]", "simulated time [s]"),
]


class CompareError(Exception):
    pass


def num(v):
    """A finite JSON number, or None (null, missing, inf/nan, or a non-number)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    return float(v) if math.isfinite(v) else None


def fmt(v, never="never", digits=2):
    if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    x = num(v)
    return never if x is None else f"{x:.{digits}f}"


def moving_clearance(summary):
    """Smallest min_clearance over the moving obstacles, or None without moving obstacles."""
    vals = [o.get("min_clearance") for o in summary.get("obstacles") or [] if o.get("moving")]
    vals = [v for v in vals if isinstance(v, (int, float))]
    return min(vals) if vals else None


def static_clearance(summary):
    vals = [o.get("min_clearance") for o in summary.get("obstacles") or [] if not o.get("moving")]
    vals = [v for v in vals if isinstance(v, (int, float))]
    return min(vals) if vals else None


def collisions(col, kind):
    """Episodes at the samples plus contacts between them, or '?' when the metrics were off."""
    sampled = (col.get(kind) or {}).get("count")
    if sampled is None:
        return "?"
    between = ((col.get("between_steps") or {}).get(kind) or {}).get("count", 0)
    return str(sampled + between)


def row_values(summary):
    """The table row of one summary.json, as strings keyed like COLUMNS."""
    uavs = summary.get("uavs") or []
    col = summary.get("collisions") or {}
    rec = summary.get("formation_recovery") or {}
    mov = moving_clearance(summary)
    return {
        "algorithm": str(summary.get("algorithm")),
        "arrived": f"{sum(1 for u in uavs if u.get('arrived'))}/{len(uavs)}",
        "stagnated": str(sum(1 for u in uavs if u.get("stagnated"))),
        # at the samples plus between them (each step's swept segment)
        "collisions": f"{collisions(col, 'uav_uav')} / {collisions(col, 'uav_obstacle')}",
        "trapped": str(sum(1 for u in uavs if u.get("trapped"))),
        "min_separation": fmt((summary.get("min_separation") or {}).get("distance"), "n/a"),
        "min_clearance": fmt((summary.get("min_clearance") or {}).get("distance"), "n/a"),
        "min_clearance_moving": fmt(mov, "n/a") if mov is not None else "no moving",
        "recovery_time": fmt(rec.get("time")),
        "recovery_after": (fmt(rec.get("after_encounter")) if num(rec.get("after_encounter"))
                           is not None else ("no encounter" if num(rec.get("time")) is not None
                                             else "never")),
        "consensus": fmt(summary.get("velocity_consensus_time")),
        "simulated": fmt(summary.get("simulated_time"), "?"),
    }


def format_table(rows, markdown=False):
    """rows: list of dicts from row_values(), or {"algorithm", "failed": message}. Failed rows
    show FAILED; their messages follow the table."""
    cells, notes = [], []
    for r in rows:
        if "failed" in r:
            cells.append([r["algorithm"], "FAILED"] + ["-"] * (len(COLUMNS) - 2))
            notes.append(f"{r['algorithm']}: {r['failed']}")
        else:
            cells.append([r[k] for k, _, _ in COLUMNS])
    if markdown:
        head = [m for _, _, m in COLUMNS]
        lines = ["| " + " | ".join(head) + " |",
                 "|" + "|".join(["---"] + ["--:"] * (len(head) - 1)) + "|"]
        lines += ["| " + " | ".join(c) + " |" for c in cells]
    else:
        heads = [h.split("|") for _, h, _ in COLUMNS]
        depth = max(len(h) for h in heads)
        heads = [h + [""] * (depth - len(h)) for h in heads]
        widths = [max(max(len(x) for x in heads[i]), *(len(c[i]) for c in cells))
                  for i in range(len(COLUMNS))]

        def line(c):
            return "  ".join(c[i].ljust(widths[i]) if i == 0 else c[i].rjust(widths[i])
                             for i in range(len(c))).rstrip()
        lines = [line([h[k] for h in heads]) for k in range(depth)]
        lines.append("  ".join("-" * w for w in widths))
        lines += [line(c) for c in cells]
    return "\n".join(lines + ([""] + notes if notes else []))


def resolve_sim(sim):
    path = sim or DEFAULT_SIM
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        if sim:
            raise CompareError(f"--sim {sim}: not an executable file")
        raise CompareError(f"{os.path.relpath(DEFAULT_SIM, os.getcwd())} not found: build it "
                           f"(in {ROOT}) with\n  {BUILD_HINT}\nor pass --sim PATH")
    return os.path.abspath(path)


def run_one(sim, scenario, algorithm, run_dir, extra=()):
    """Runs iapf_sim once; returns (summary dict, None) or (None, failure message)."""
    cmd = [sim, scenario, "--algorithm", algorithm, "--out", run_dir, "--quiet", *extra]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        sys.stderr.write(proc.stderr)
        return None, f"iapf_sim failed (exit {proc.returncode})"
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path) as f:
            return json.load(f), None
    except OSError:
        return None, f"{path} is missing (an iapf_sim without summary.json? rebuild it)"
    except ValueError as e:
        return None, f"{path}: invalid JSON: {e}"


def run_all(scenario, sim, out_dir, algorithms=ALGORITHMS, extra=(), log=sys.stderr):
    """[(algorithm, run_dir, summary or None, failure or None)] in the order of `algorithms`."""
    results = []
    for a in algorithms:
        run_dir = os.path.join(out_dir, a)
        if log:
            print(f"compare: {os.path.basename(scenario)} {a} -> {run_dir}", file=log)
        summary, failure = run_one(sim, scenario, a, run_dir, extra)
        if failure and log:
            print(f"compare: {a}: {failure}", file=log)
        results.append((a, run_dir, summary, failure))
    return results


def plot_python():
    """An interpreter with matplotlib: this one, or the repository's .venv."""
    try:
        import matplotlib  # noqa: F401
        return sys.executable
    except ImportError:
        pass
    venv = os.path.join(ROOT, ".venv", "bin", "python")
    if os.access(venv, os.X_OK):
        return venv
    raise CompareError("--plots needs matplotlib: run scripts/setup-python.sh first")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    doc_head, doc_rest = __doc__.split("\n\n", 1)
    ap = argparse.ArgumentParser(description=doc_head, epilog=doc_rest,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    ap.add_argument("--sim", metavar="PATH", help="iapf_sim binary (default: build/iapf_sim "
                                                  "in the repository)")
    ap.add_argument("--out", metavar="DIR", help="run directories DIR/Ak (default: "
                                                 "out/compare/<scenario> in the repository)")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS), metavar="LIST",
                    help="comma-separated subset of A1,A2,A3,A4,robust (default: the paper's four)")
    ap.add_argument("--plots", action="store_true", help="also run tools/plot_run.py on each run")
    ap.add_argument("--markdown", action="store_true", help="print a GitHub markdown table")
    args = ap.parse_args(argv)

    algorithms = [a.strip() if a.strip() == "robust" else a.strip().upper()
                  for a in args.algorithms.split(",") if a.strip()]
    bad = [a for a in algorithms if a not in KNOWN]
    if bad or not algorithms:
        ap.error(f"--algorithms: expected a list of A1,A2,A3,A4,robust, got {args.algorithms!r}")
    if not os.path.isfile(args.scenario):
        ap.error(f"{args.scenario}: no such file")
    try:
        sim = resolve_sim(args.sim)
        py = plot_python() if args.plots else None
    except CompareError as e:
        print(f"compare: error: {e}", file=sys.stderr)
        return 2
    stem = os.path.splitext(os.path.basename(args.scenario))[0]
    out_dir = args.out or os.path.join(ROOT, "out", "compare", stem)

    results = run_all(os.path.abspath(args.scenario), sim, out_dir, algorithms, extra)
    failed = False
    rows = []
    for a, run_dir, summary, failure in results:
        if failure:
            failed = True
            rows.append({"algorithm": a, "failed": failure})
            continue
        rows.append(row_values(summary))
        if py:
            proc = subprocess.run([py, os.path.join(ROOT, "tools", "plot_run.py"), run_dir],
                                  stdout=subprocess.DEVNULL)
            if proc.returncode != 0:
                print(f"compare: {a}: plot_run.py failed (exit {proc.returncode})",
                      file=sys.stderr)
                failed = True
            else:
                print(f"compare: {a}: figures in {run_dir}", file=sys.stderr)
    print(format_table(rows, args.markdown))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
