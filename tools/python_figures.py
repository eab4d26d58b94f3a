#!/usr/bin/env python3
"""The paper's Fig. 4-6 (§5.2) from Python: simulate with the iapf module, draw with plot_run.

    python_figures.py [SCENARIO] [--out DIR] [--algorithm A] [--set KEY.PATH=VALUE]...
                      [--format png|svg|pdf] [--dpi N]

No iapf_sim and no CSV files: iapf.load_scenario() and iapf.simulate() run the scenario
(default scenarios/diamond.yaml) in this process and tools/plot_run.py's figure code draws, into
--out (default out/python_figures):

  fig4_trajectories.png       3D trajectories with the obstacles to scale, and a top view
  fig5_relative_position.png  distance and height difference of every UAV pair vs t
  fig6_velocity.png           vx, vy, vz of every UAV vs t

the same figures as `iapf_sim SCENARIO --out D && plot_run.py D` (tests/python_module/
test_figures.py checks that they are pixel for pixel the same). Needs the iapf module
(pip install ., docs/python.md) and matplotlib. Exit 0 when written, 2 on a bad scenario or
option (the message names the file, line and key).
"""
import argparse
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import plot_run  # noqa: E402  (tools/plot_run.py: the figures)

FIGURES = ("fig4", "fig5", "fig6")


def figures(scenario, out_dir, algorithm=None, overrides=(), fmt="png", dpi=plot_run.DEFAULT_DPI):
    """Simulates `scenario` and writes Fig. 4-6 into out_dir; returns the paths."""
    import iapf
    sc = iapf.load_scenario(scenario, list(overrides), algorithm=algorithm)
    res = iapf.simulate(sc, pairs="all")
    rows = {t: res.table(t).to_dict("records") for t in iapf.TABLES}
    run = plot_run.Run.from_rows(str(scenario), res.summary, rows["trajectories"],
                                 rows["obstacles"], rows["metrics"], rows["pairs"])
    os.makedirs(out_dir, exist_ok=True)
    title = run.name()
    paths = []
    with plot_run.plt.rc_context({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10}):
        for key in FIGURES:
            path = os.path.join(out_dir, plot_run.file_name(key, fmt))
            plot_run.DRAW[key](run, title, path, dpi)
            paths.append(path)
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("scenario", nargs="?", default=str(HERE.parent / "scenarios" / "diamond.yaml"))
    ap.add_argument("--out", default="out/python_figures", metavar="DIR")
    ap.add_argument("--algorithm", metavar="A")
    ap.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                    help="override one scenario key, as iapf_sim --set (repeatable)")
    ap.add_argument("--format", default="png", choices=plot_run.FORMATS)
    ap.add_argument("--dpi", type=float, default=plot_run.DEFAULT_DPI)
    a = ap.parse_args(argv)
    try:
        import iapf
    except ImportError as e:
        print(f"python_figures: {e}: install the module (pip install ., docs/python.md)",
              file=sys.stderr)
        return 2
    try:
        paths = figures(a.scenario, a.out, a.algorithm, a.set, a.format, a.dpi)
    except iapf.ScenarioError as e:
        print(f"python_figures: {e}", file=sys.stderr)
        return 2
    except ValueError as e:  # a malformed --set
        print(f"python_figures: error: --set: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
