#!/usr/bin/env python3
"""Regenerate docs/reproduction.md and its figures in docs/figures/: the paper's §5.2 claims,
tested on ensembles.

    scripts/setup-python.sh                      # once: .venv with matplotlib
    .venv/bin/python tools/reproduce.py [--sim PATH]

Runs the unperturbed scenarios/diamond.yaml, diamond_crossing.yaml and diamond_literal.yaml
under A1-A4 for the figures (run directories under out/reproduce/, not kept in git), then the
ensembles of tools/ensemble.py (every scenario from --seeds perturbed starts at dt = 0.01, 0.025
and 0.05 s, fixed-length runs, A1-A4 and a3_static_repulsion; also the two chosen scenarios
without their acceleration limit) and the paired A1-A4 ranking on --missions random missions of
tools/missions.py, with and without the 2 g limit. Draws the figures with tools/plot_run.py into
docs/figures/ (replacing only the PNGs this tool writes: names starting with diamond_ or
ensemble_), and writes docs/reproduction.md: one section per claim of §5.2 with the shares and
distributions over the ensembles, a verdict from the rules stated in the report, the ranking, and
a Discussion section copied from docs/reproduction_discussion.md when that file exists. The
output depends only on the simulator's results: the same build gives the same report, byte for
byte. About 25 minutes on 2 cores with the defaults.

--sim PATH: the iapf_sim binary (default build/iapf_sim). --docs DIR: write DIR/reproduction.md
and DIR/figures/ instead of docs/ (for tests). --reuse: take the ensembles from RUNS/*.csv of an
earlier run. Exit 0 on success, 1 when a simulation or a plot failed, 2 on a missing iapf_sim or
Python package.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV_PYTHON = os.path.join(ROOT, ".venv", "bin", "python")


def _ensure_matplotlib():
    """Re-run under .venv/bin/python when this interpreter lacks matplotlib."""
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    # (compare prefixes, not executables: a venv's python is a symlink to its base interpreter)
    if (os.access(VENV_PYTHON, os.X_OK)
            and os.path.realpath(sys.prefix) != os.path.realpath(os.path.join(ROOT, ".venv"))
            and not os.environ.get("IAPF_REPRODUCE_REEXEC")):
        os.environ["IAPF_REPRODUCE_REEXEC"] = "1"
        os.execv(VENV_PYTHON, [VENV_PYTHON, os.path.abspath(__file__), *sys.argv[1:]])
    sys.exit("reproduce: matplotlib is missing: run scripts/setup-python.sh, then "
             ".venv/bin/python tools/reproduce.py")


if __name__ == "__main__":
    _ensure_matplotlib()

import argparse  # noqa: E402
import concurrent.futures  # noqa: E402
import csv  # noqa: E402
import glob  # noqa: E402
import math  # noqa: E402
import subprocess  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "tools"))
import compare  # noqa: E402
import ensemble  # noqa: E402
import missions  # noqa: E402
import plot_run  # noqa: E402
from plot_run import np, plt  # noqa: E402

COMMAND = ".venv/bin/python tools/reproduce.py"
SCENARIOS = [("diamond", "scenarios/diamond.yaml"),
             ("diamond_crossing", "scenarios/diamond_crossing.yaml"),
             ("diamond_literal", "scenarios/diamond_literal.yaml")]
ALL = list(plot_run.FIGURES)
FIGURE_PLAN = {
    "diamond": {"A1": ["fig4"], "A2": ALL, "A3": ALL, "A4": ALL},
    "diamond_crossing": {"A1": ["fig4"], "A2": ALL, "A3": ALL, "A4": ALL},
    "diamond_literal": {"A1": ["fig4"], "A2": ["fig4"], "A3": ["fig4"], "A4": ["fig4"]},
}
SHORT = {"diamond": "diamond", "diamond_crossing": "crossing", "diamond_literal": "literal"}

# The rules' constants (stated in the report).
FIRST_SPHERE = ensemble.FIRST_SPHERE  # obstacles[4]: Table 1's sphere 1, (135, 365, 95)
STAGNATION_RADIUS = ensemble.STAGNATION_RADIUS  # m: "near the first sphere"
A3_CLAIM_T, A4_CLAIM_T, BAND = 100.0, 80.0, 10.0  # s: "about the 100th / 80th second" +- BAND
FLUCTUATION = 1.0         # m/s: velocity change caused by the moving obstacle that counts
WINDOW_TAIL = ensemble.WINDOW_TAIL  # s: the moving-obstacle window extends this long after it
#                                     leaves


# ---- reading results ----------------------------------------------------------------------------

class Result:
    def __init__(self, scenario, algorithm, run_dir, summary):
        self.scenario, self.algorithm, self.dir, self.s = scenario, algorithm, run_dir, summary
        self._run = None

    @property
    def run(self):
        if self._run is None:
            self._run = plot_run.Run(self.dir)
        return self._run

    def uavs(self):
        return self.s.get("uavs") or []

    def all_arrived(self):
        return bool(self.uavs()) and all(u.get("arrived") for u in self.uavs())

    def arrived(self):
        return f"{sum(1 for u in self.uavs() if u.get('arrived'))}/{len(self.uavs())}"

    def recovery(self):
        return compare.num((self.s.get("formation_recovery") or {}).get("time"))

    def recovery_after(self):
        return compare.num((self.s.get("formation_recovery") or {}).get("after_encounter"))

    def consensus(self):
        return compare.num(self.s.get("velocity_consensus_time"))

    def collisions(self, kind):
        return int(((self.s.get("collisions") or {}).get(kind) or {}).get("count") or 0)

    def moving_clearance(self):
        return compare.moving_clearance(self.s)

    def static_clearance(self):
        return compare.static_clearance(self.s)

    def obstacle_centre(self, index):
        for ob in self.run.static + [o[0] for o in self.run.moving.values()]:
            if ob["obstacle"] == index:
                return np.array(ob["c"], dtype=float)
        return None

    def stagnations(self):
        """[(uav id, stagnation time, position or None)]"""
        out = []
        for u in self.uavs():
            if u.get("stagnated"):
                p = u.get("stagnation_position")
                out.append((u.get("id"), compare.num(u.get("stagnation_time")),
                            np.array(p, dtype=float) if isinstance(p, list) else None))
        return out

    def threshold(self, key, default=None):
        v = (self.s.get("thresholds") or {}).get(key)
        return v if isinstance(v, (int, float)) and not isinstance(v, bool) else default


def f(v, digits=2, none="never"):
    return compare.fmt(v, none, digits)


def in_band(t, centre):
    return t is not None and abs(t - centre) <= BAND


# ---- figures made here ----------------------------------------------------------------------

def convergence_figure(res, scenario, path):
    algs = [a for a in ("A2", "A3", "A4") if (scenario, a) in res]
    fig, axes = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    colours = {"A2": "tab:orange", "A3": "tab:blue", "A4": "tab:green"}
    for ax, key, tol_key, label, when in (
            (axes[0], "max_formation_error", "formation_tolerance",
             "max formation error $\\|\\hat x_i - \\hat x_j\\|$ [m]", "recovery"),
            (axes[1], "max_velocity_error", "velocity_tolerance",
             "max velocity error $\\|\\hat v_i - \\hat v_j\\|$ [m/s]", "consensus")):
        for a in algs:
            r = res[(scenario, a)]
            m = r.run.metrics
            y = np.where(m[key] > 0, m[key], np.nan)
            t_mark = r.recovery() if when == "recovery" else r.consensus()
            ax.plot(m["t"], y, color=colours[a], lw=1.6,
                    label=f"{a}: within tolerance from {f(t_mark, 1)} s")
            if t_mark is not None:
                ax.axvline(t_mark, color=colours[a], ls=":", lw=1.2)
        tol = res[(scenario, algs[0])].threshold(tol_key)
        if tol:
            ax.axhline(tol, color="k", ls="--", lw=1, label=f"tolerance ({tol:g})")
        for tc, lab in ((A4_CLAIM_T, "paper: A4 ~80 s"), (A3_CLAIM_T, "paper: A3 ~100 s")):
            ax.axvspan(tc - BAND, tc + BAND, color="0.5", alpha=0.08)
            ax.axvline(tc, color="0.4", lw=0.8)
            ax.annotate(lab, (tc, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -12),
                        textcoords="offset points", fontsize=8, color="0.3")
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    axes[1].set_xlabel("t [s]")
    fig.suptitle(f"{scenario}: formation and velocity convergence of A2, A3, A4 "
                 f"(grey bands: the paper's times +- {BAND:g} s)", fontsize=12)
    fig.tight_layout()
    plot_run.save(fig, path)


def moving_effect_figure(res, effects, path):
    fig, axes = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    colours = {"A2": "tab:orange", "A3": "tab:blue", "A4": "tab:green"}
    for a in ("A2", "A3", "A4"):
        eff = effects.get(a)
        cross = res.get(("diamond_crossing", a))
        if cross is None:
            continue
        for k in sorted(cross.run.moving):
            t, clear = cross.run.moving_clearance(k)
            axes[0].plot(t, clear, color=colours[a], lw=1.5,
                         label=f"{a}: min {f(cross.moving_clearance())} m")
        if eff:
            t, dev = eff["series"]
            axes[1].plot(t, dev, color=colours[a], lw=1.5,
                         label=f"{a}: peak {eff['peak']:.2f} m/s in the window")
            axes[1].axvspan(*eff["window"], color=colours[a], alpha=0.07)
    enc = next((r.threshold("encounter_distance") for k, r in res.items()
                if k[0] == "diamond_crossing"), None)
    clear = [np.asarray(ln.get_ydata(), dtype=float) for ln in axes[0].get_lines()]
    plot_run.clearance_axis(axes[0], np.concatenate(clear) if clear else np.zeros(1),
                            "moving sphere: clearance\nto the nearest UAV [m]")
    if enc:
        axes[0].axhline(enc, color="k", ls="--", lw=1, label=f"encounter distance ({enc:g} m)")
    axes[1].axhline(FLUCTUATION, color="k", ls="--", lw=1,
                    label=f"rule threshold ({FLUCTUATION:g} m/s)")
    axes[1].set_ylabel("max over UAVs of\n$\\|v_{crossing}(t) - v_{diamond}(t)\\|$ [m/s]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    fig.suptitle("diamond_crossing vs diamond: the moving sphere's effect on the velocities "
                 "(shaded: rule window)", fontsize=12)
    fig.tight_layout()
    plot_run.save(fig, path)


# ---- the report ---------------------------------------------------------------------------------

def img(name, alt):
    return f"![{alt}](figures/{name})"


def fig_name(scenario, alg, key):
    return f"{scenario}_{alg}_{plot_run.FILE_NAMES[key]}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(["---"] * len(header)) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


# ---- the ensembles ----------------------------------------------------------------------------

HOLDS, FAILS = 0.9, 0.1  # a condition holds for an ensemble in >= 90 % of its runs, fails in <= 10 %
SETS = [  # (set, its diamond scenario, its crossing scenario or None, description)
    ("chosen", "diamond", "diamond_crossing", "the shipped diamond.yaml / diamond_crossing.yaml "
     "(|u| <= 2 g)"),
    ("unbounded", "diamond_unbounded", "diamond_crossing_unbounded", "the same without the "
     "acceleration limit (1e6 m/s²)"),
    ("literal", "diamond_literal", None, "diamond_literal.yaml"),
]
PAPER_ALGS = ("A1", "A2", "A3", "A4")
ENSEMBLE_ALGS = PAPER_ALGS + ("a3_static_repulsion",)
# Fixed-length mission runs too: a run that stops at arrival ends before a slow formation has
# settled, which would count against the consensus algorithms.
RANKING_FIXED = ["--set", "stop.when_all_arrived=false"]
RANKING_SETTINGS = [("2 g", RANKING_FIXED + ["--set", "controller.max_acceleration=19.6"]),
                    ("unbounded", RANKING_FIXED)]


class Ensemble:
    """The ensemble's rows, indexed by (scenario, algorithm, dt, seed)."""

    def __init__(self, rows):
        self.rows = [r for r in rows if r.get("status") == "ok"]
        self.failed = [r for r in rows if r.get("status") != "ok"]
        self.by = {(r["scenario"], r["algorithm"], r["dt"], r["seed"]): r for r in self.rows}
        self.dts = sorted({r["dt"] for r in self.rows})
        self.seeds = sorted({r["seed"] for r in self.rows})

    def keys(self, dt=None):
        return [(d, k) for d in self.dts if dt is None or d == dt for k in self.seeds]

    def get(self, sc, alg, d, k):
        return self.by.get((sc, alg, d, k))

    def values(self, sc, alg, field, dt=None):
        return [r[field] for d, k in self.keys(dt) if (r := self.get(sc, alg, d, k))]


def status(k, n):
    if n == 0:
        return None
    p = k / n
    return "holds" if p >= HOLDS else "fails" if p <= FAILS else "mixed"


def evaluate(ens, cond, dt=None):
    """(k, n): the runs (dt, seed) for which cond(d, k) is True, of those where it is defined."""
    k = n = 0
    for d, s in ens.keys(dt):
        v = cond(d, s)
        if v is None:
            continue
        n += 1
        k += bool(v)
    return k, n


def verdict_of(statuses):
    st = [s for s in statuses if s is not None]
    if not st:
        return "not testable"
    if all(s == "holds" for s in st):
        return "reproduced"
    if all(s == "fails" for s in st):
        return "refuted"
    return "partly reproduced"


def tnum(v):
    return math.inf if v is None else v


def claim_block(ens, conds, sets):
    """conds: [(label, fn(set_tuple) -> cond(d, k) or None)]. Table of shares per set and dt,
    the per-set statuses, and the verdict per set."""
    header = ["set", "dt [s]"] + [c[0] for c in conds]
    rows, verdicts = [], {}
    for st in sets:
        fns = [c[1](st) for c in conds]
        for dt in [None] + ens.dts:
            cells = []
            for fn in fns:
                if fn is None:
                    cells.append("n/a")
                    continue
                k, n = evaluate(ens, fn, dt)
                cells.append(ensemble.share(k, n) if n else "n/a")
            rows.append([st[0] if dt is None else "", "all" if dt is None else f"{dt:g}"] + cells)
        verdicts[st[0]] = [status(*evaluate(ens, fn)) if fn else None for fn in fns]
    return table(header, rows), verdicts


def status_lines(conds, statuses):
    out = []
    for (label, _), s in zip(conds, statuses):
        out.append(f"- {label}: **{s or 'n/a'}**")
    return out


def dist_table(ens, scs, algs, fields):
    """Rows 'scenario algorithm' with median [5 %, 95 %] of each field over all dt and seeds."""
    header = ["scenario", "algorithm", "runs"] + [f[1] for f in fields]
    rows = []
    for sc in scs:
        for a in algs:
            vals = ens.values(sc, a, "status")
            if not vals:
                continue
            cells = [ensemble.spread(ens.values(sc, a, f[0]), f[2] if len(f) > 2 else 2)
                     for f in fields]
            rows.append([sc, a, len(vals)] + cells)
    return table(header, rows)


def ensemble_figure(ens, path):
    """Formation-recovery and velocity-consensus times of every run, per algorithm and set."""
    sets = [("chosen", "diamond"), ("unbounded", "diamond_unbounded"),
            ("literal", "diamond_literal")]
    algs = ("A2", "A3", "A4")
    colours = {"A2": "tab:orange", "A3": "tab:blue", "A4": "tab:green"}
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5), sharey=True)
    top = ensemble.DURATION + 10
    rng = np.random.default_rng(15)
    for ax, field, title in ((axes[0], "recovery", "formation recovered at t [s]"),
                             (axes[1], "consensus", "velocity consensus at t [s]")):
        ticks, labels = [], []
        for i, (st, sc) in enumerate(sets):
            for j, a in enumerate(algs):
                x0 = i * (len(algs) + 1) + j
                v = np.array([top if x is None else x for x in ens.values(sc, a, field)], float)
                if not len(v):
                    continue
                ax.scatter(x0 + rng.uniform(-0.3, 0.3, len(v)), v, s=6, alpha=0.5,
                           color=colours[a], label=a if i == 0 else None)
                ticks.append(x0)
                labels.append(f"{a}\n{st}")
        for tc in (A4_CLAIM_T, A3_CLAIM_T):
            ax.axhspan(tc - BAND, tc + BAND, color="0.5", alpha=0.12)
        ax.axhline(top, color="k", lw=0.6, ls=":")
        ax.set_xticks(ticks)
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_title(title, fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylabel("t [s]  (dotted line: never within the run)")
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle(f"diamond ensembles ({len(ens.seeds)} perturbed starts x dt in "
                 f"{{{', '.join(f'{d:g}' for d in ens.dts)}}} s, {ensemble.DURATION:g} s runs); "
                 "grey bands: the paper's 80 s and 100 s +- 10 s", fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, path)


def literal_figure(ens, path):
    """Minimum UAV-UAV separation of every literal run, per algorithm and dt."""
    fig, ax = plt.subplots(figsize=(12, 4.5))
    rng = np.random.default_rng(16)
    ticks, labels = [], []
    for i, a in enumerate(PAPER_ALGS):
        for j, d in enumerate(ens.dts):
            x0 = i * (len(ens.dts) + 1) + j
            v = np.array(ens.values("diamond_literal", a, "min_separation", d), float)
            if not len(v):
                continue
            ax.scatter(x0 + rng.uniform(-0.3, 0.3, len(v)), v, s=7, alpha=0.6)
            ticks.append(x0)
            labels.append(f"{a}\ndt {d:g}")
    ax.axhline(2.0, color="r", lw=1, ls="--", label="safety distance 2 m")
    ax.set_yscale("log")
    ax.set_xticks(ticks)
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("min separation over the run [m]")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("diamond_literal: minimum separation of every perturbed run", fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, path)


# ---- the random missions: the paper's ranking --------------------------------------------------

RANK_MEASURES = [  # (field, label, higher is better)
    ("arrived", "every UAV arrived", True),
    ("uav_collision", "UAV-UAV collision", False),
    ("obstacle_collision", "inside an obstacle", False),
    ("formation_restored", "formation restored at the end", True),
]


def ranking_tables(rows, setting):
    ok = [r for r in rows if r.get("status") == "ok" and r.get("setting") == setting]
    by = {}
    for r in ok:
        by.setdefault(r["algorithm"], {})[r["mission"]] = r
    algs = [a for a in PAPER_ALGS if a in by]
    missions_all = sorted(set.intersection(*(set(by[a]) for a in algs)), key=int) if algs else []
    L = []
    head = ["algorithm", "missions"] + [m[1] for m in RANK_MEASURES] + \
        ["arrival time [s], median [5 %, 95 %] (arrived)"]
    rows_t = []
    for a in algs:
        rs = [by[a][m] for m in missions_all]
        cells = [ensemble.share(sum(int(r[f]) for r in rs), len(rs)) for f, _, _ in RANK_MEASURES]
        at = [float(r["arrival_time"]) for r in rs if str(r["arrived"]) == "1"]
        rows_t.append([a, len(rs)] + cells + [ensemble.spread(at, 1)])
    L += table(head, rows_t) + [""]
    head = ["A4 - X, paired over missions"] + [m[1] for m in RANK_MEASURES] + \
        ["arrival time A4 - X [s] (both arrived)"]
    rows_p, calls = [], {}
    for x in [a for a in algs if a != "A4"]:
        cells = []
        for f, label, better in RANK_MEASURES:
            pairs = [(int(by["A4"][m][f]), int(by[x][m][f])) for m in missions_all]
            mean, lo, hi = ensemble.bootstrap_mean_diff(pairs)
            good = lo > 0 if better else hi < 0
            bad = hi < 0 if better else lo > 0
            calls[(x, f)] = "A4 better" if good else "A4 worse" if bad else "not resolved"
            cells.append(f"{100 * mean:+.1f} pp [{100 * lo:+.1f}, {100 * hi:+.1f}]: "
                         f"{calls[(x, f)]}")
        pairs = [(float(by["A4"][m]["arrival_time"]), float(by[x][m]["arrival_time"]))
                 for m in missions_all if str(by["A4"][m]["arrived"]) == "1"
                 and str(by[x][m]["arrived"]) == "1"]
        mean, lo, hi = ensemble.bootstrap_mean_diff(pairs)
        cells.append(f"{mean:+.1f} [{lo:+.1f}, {hi:+.1f}] (n = {len(pairs)})" if pairs else "-")
        rows_p.append([f"X = {x}"] + cells)
    L += table(head, rows_p) + [""]
    return L, calls, len(missions_all)


# ---- the report ---------------------------------------------------------------------------------

def write_report(res, ens, ranking, rank_meta, effects, figures, docs_dir, sim_version, cfg):
    R = lambda sc, a: res[(sc, a)]  # noqa: E731
    d1 = R("diamond", "A1")
    sphere = d1.obstacle_centre(FIRST_SPHERE)
    sphere_txt = "(" + ", ".join(f"{x:g}" for x in sphere) + ")" if sphere is not None else "?"
    th = d1.s.get("thresholds") or {}
    n_seeds, dts = len(ens.seeds), ens.dts
    dts_txt = ", ".join(f"{d:g}" for d in dts)
    L = []
    L += ["# Reproduction of the paper's §5.2 (generated)", "",
          "<!-- Generated by tools/reproduce.py: do not edit. Hand-written analysis goes into "
          "docs/reproduction_discussion.md, which is copied into the Discussion section. -->", "",
          "This page is generated. To regenerate it and every figure it links in "
          "`docs/figures/` (about 25 minutes on 2 cores):", "",
          "```sh", "scripts/setup-python.sh        # once: .venv/ with matplotlib",
          f"{COMMAND}   # [--sim build/iapf_sim]", "```", "",
          f"Simulator: `{sim_version}`. Each claim of §5.2 of the paper "
          "(`shared/paper/iapf-consensus-formation.txt`) is quoted briefly, then tested with the "
          "rule written under it, **on ensembles, not single runs**: every scenario is run from "
          f"{n_seeds} seeded perturbations of the start positions (each coordinate of each UAV's "
          f"start moved by N(0, {ensemble.SIGMA:g}² m²), `tools/ensemble.py`) at each of dt = "
          f"{dts_txt} s, i.e. {n_seeds * len(dts)} runs per scenario and algorithm, each of fixed "
          f"length {ensemble.DURATION:g} s (`stop.when_all_arrived: false`: no stop at arrival, so "
          "a convergence at the 80th or 100th second can be seen). The same seed moves the "
          "starts of every scenario and algorithm alike, so runs with the same (dt, seed) are "
          "paired.", "",
          "A rule's condition **holds** for an ensemble when it is true in at least "
          f"{100 * HOLDS:.0f} % of its runs, **fails** when in at most {100 * FAILS:.0f} %, and is "
          "**mixed** otherwise; a claim is **reproduced** when every condition holds, "
          "**refuted** when every condition fails, and **partly reproduced** otherwise "
          "(a condition a scenario cannot test is n/a). Tables give shares as "
          "`k/n = p % [95 % Wilson interval]` and quantities as `median [5 %, 95 %]` over the "
          "runs ('never': not within the run, counted as later than any time). The verdict of "
          "each claim is on the shipped scenarios (set *chosen*); the same rule on the other two "
          "sets is given under it.", ""]
    L += ["## Scenarios and algorithms", "",
          "* **chosen**: [`scenarios/diamond.yaml`](../scenarios/diamond.yaml), §5.1 as printed "
          "(Tables 1-2, Eq. 42-43, the gains) with the sizes the paper omits chosen and the "
          "model deviations of [docs/model.md](model.md) (field length unit 10 m, velocity "
          "damping, Eq. 22's attraction zero at `d_uij`, a barrier below `d_umin`, repulsion "
          "between unlinked UAVs) without which the UAVs never settle at their targets, and the "
          "vehicle limit |u| <= 2 g (19.6 m/s², docs/model.md, 'Vehicle limits'); with "
          "[`scenarios/diamond_crossing.yaml`](../scenarios/diamond_crossing.yaml), the same but "
          "with the moving sphere on x - y = 100, crossing the route at about (300, 200, 95) "
          "when the formation is there. The paper's sphere moves along x + y = 145 while the "
          "formation flies along x + y = 500: it never comes near a UAV (closest approach in the "
          f"unperturbed diamond.yaml run: {f(R('diamond', 'A4').moving_clearance())} m under "
          "A4), so every claim about dynamic obstacles is tested on the crossing scenario.",
          "* **unbounded**: the same two files with `controller.max_acceleration` set back to "
          "the library's 1e6 m/s² (the paper has no limit): what the realistic limit changes.",
          "* **literal**: [`scenarios/diamond_literal.yaml`](../scenarios/diamond_literal.yaml), "
          "diamond.yaml with the model deviations 4, 5, 8, 9 and 10 of docs/model.md set back to "
          "the printed text and no acceleration limit. It keeps the choices the paper does not "
          "make (obstacle sizes, `d_omin`, `d_omax`, `d_umin`, `d_umax`, `v_max`, dt) and "
          "deviations 1-3, 6-7 and 11-17 (most have no computable literal reading; for 6 it "
          "keeps the closest surface point as `x_op`). It has no crossing variant, so the "
          "moving-obstacle conditions are n/a there.", "",
          "Algorithms: A1-A4 of §5.2 (`controller.hpp`; A3 is ref. [27] as the paper describes "
          "it: the inter-UAV field without `a_ij`, Eq. 18 without `v_o`, and **no repulsion from "
          "moving obstacles**, since \"the dynamic obstacles are not considered in the repulsive "
          "potential field function\"), and `a3_static_repulsion` (ours: A3 repelling the moving "
          "sphere like a static one, which was this project's A3 before; shown beside A3).", "",
          "The times come from `summary.json` (definitions in [docs/metrics.md](metrics.md)): "
          "*formation recovered at t* is the first time after the last obstacle encounter (a "
          f"UAV within {th.get('encounter_distance', '?')} m of an obstacle surface) from which "
          "the largest formation error over the graph edges stays within "
          f"{th.get('formation_tolerance', '?')} m to the end of the run; *velocity consensus* "
          "the first time from which the largest velocity error over the edges stays within "
          f"{th.get('velocity_tolerance', '?')} m/s; both only count when that lasted at least "
          f"{th.get('hold_time', '?')} s. The paper reads its times off plots ('begin to "
          "converge'); ours are when the error is within tolerance for good, which is later. A "
          f"UAV *stagnated* when it moved slower than {th.get('stagnation_speed', '?')} m/s "
          f"while away from its target for {th.get('stagnation_time', '?')} s. *Arrived*: "
          "within the arrival tolerance and slow at the end of the run. Table 2's targets are "
          "the formation itself (to 0.1 m), so a formation that has arrived is recovered.", ""]
    if ens.failed:
        L += [f"**{len(ens.failed)} runs failed** and are left out: "
              + ", ".join(f"{r['scenario']} {r['algorithm']} dt {r['dt']:g} seed {r['seed']}"
                          for r in ens.failed[:10]), ""]

    L += ["## Ensemble results", "",
          "Over all dt and seeds of each scenario; the per-dt shares are in the claims' tables.",
          ""]
    all_sc = ["diamond", "diamond_crossing", "diamond_unbounded", "diamond_crossing_unbounded",
              "diamond_literal"]
    rows = []
    for sc in all_sc:
        for a in ENSEMBLE_ALGS:
            rs = [r for d, k in ens.keys() if (r := ens.get(sc, a, d, k))]
            if not rs:
                continue
            n = len(rs)
            rows.append([sc, a, n, ensemble.share(sum(r["arrived"] == 1 for r in rs), n),
                         ensemble.share(sum(r["uav_collision"] == 1 for r in rs), n),
                         ensemble.share(sum(r["obstacle_collision"] == 1 for r in rs), n),
                         ensemble.spread([r["min_separation"] for r in rs]),
                         ensemble.spread([r["min_clearance_static"] for r in rs]),
                         ensemble.spread([r["min_clearance_moving"] for r in rs]),
                         ensemble.spread([r["recovery"] for r in rs], 1),
                         ensemble.spread([r["consensus"] for r in rs], 1),
                         ensemble.spread([r["time_at_limit"] for r in rs], 1)])
    L += table(["scenario", "algorithm", "runs", "every UAV arrived", "UAV-UAV collision "
                "(< 2 m)", "UAV-obstacle collision", "min separation [m]",
                "min clearance static [m]", "min clearance moving [m]",
                "formation recovered at t [s]", "velocity consensus at t [s]",
                "longest time at the |u| limit [s]"], rows) + [""]
    L += [img("ensemble_convergence_times.png", "ensemble convergence times"), "",
          img("ensemble_literal_separation.png", "literal ensemble separation"), ""]

    verdicts = []
    CH, UB, LI = SETS

    def runs(sc, a):
        return lambda d, k: ens.get(sc, a, d, k)

    def per_run(sc, a, pred):
        def fn(d, k):
            r = ens.get(sc, a, d, k)
            return None if r is None else pred(r)
        return fn

    def both(f1, f2):
        def fn(d, k):
            a, b = f1(d, k), f2(d, k)
            return None if a is None or b is None else (a and b)
        return fn

    def close(sets_verdicts, n, what, conds, extra=""):
        v = verdict_of(sets_verdicts["chosen"])
        verdicts.append((n, what, v, verdict_of(sets_verdicts["unbounded"]),
                         verdict_of(sets_verdicts["literal"])))
        return (status_lines(conds, sets_verdicts["chosen"])
                + ["", f"**Verdict: {v}** (chosen). Unbounded: "
                   f"**{verdict_of(sets_verdicts['unbounded'])}**; literal: "
                   f"**{verdict_of(sets_verdicts['literal'])}**." + extra, ""])

    # -- claim 1 ------------------------------------------------------------------------------
    L += ["## Claim 1: A1 (traditional APF) stagnates near the first sphere", "",
          "> \"[the UAVs] stagnate near the first sphere obstacle on the left when the diamond "
          "formation is flying under the action of the algorithm A1. A complete and feasible "
          "trajectory from the starting point to the target point was not planned\" (Fig. 4a)", "",
          f"**Rule** (per run of the diamond scenario of each set): some UAV stagnated within "
          f"{STAGNATION_RADIUS:g} m of obstacle {FIRST_SPHERE} (Table 1's first sphere, "
          f"{sphere_txt}), and not every UAV arrived.", ""]
    conds = [(f"stagnated within {STAGNATION_RADIUS:g} m of the first sphere",
              lambda st: per_run(st[1], "A1", lambda r: r["stagnated_near_sphere"] == 1)),
             ("not every UAV arrived", lambda st: per_run(st[1], "A1", lambda r: r["arrived"] == 0))]
    tb, sv = claim_block(ens, conds, SETS)
    L += tb + [""] + dist_table(ens, ["diamond", "diamond_unbounded", "diamond_literal"], ["A1"],
                                [("n_arrived", "UAVs arrived (of 4)", 0),
                                 ("min_clearance_static", "min clearance static [m]"),
                                 ("time_at_limit", "longest time at the |u| limit [s]", 1)]) + [""]
    L += close(sv, "1", "A1 stagnates near the first sphere, never arrives", conds)
    L += [img(fig_name("diamond", "A1", "fig4"), "diamond A1 trajectories"), "",
          img(fig_name("diamond_literal", "A1", "fig4"), "diamond_literal A1 trajectories"), ""]

    # -- claim 2 ------------------------------------------------------------------------------
    def later_than(sc, a, b, field):
        def fn(d, k):
            ra, rb = ens.get(sc, a, d, k), ens.get(sc, b, d, k)
            if ra is None or rb is None:
                return None
            return ra[field] is None or tnum(ra[field]) > tnum(rb[field])
        return fn

    L += ["## Claim 2: A2 (IAPF alone) reaches the targets but does not restore the formation", "",
          "> \"the four UAVs can not only avoid static obstacles but also dynamic obstacles. "
          "Finally, all UAVs can reach the target position [...] However, [they] did not quickly "
          "recover the expected formation after avoiding obstacles\" (Fig. 4b); \"The velocity "
          "components under the algorithm A2 do not completely converge\" (Fig. 6)", "",
          "**Rule** (per run, A4 paired by dt and seed): on the diamond scenario every UAV "
          "arrives, and A2's formation recovery and its velocity consensus are never reached or "
          "later than A4's; on the crossing scenario no UAV-obstacle collision (the moving "
          "sphere included).", ""]
    conds = [("every UAV arrives", lambda st: per_run(st[1], "A2", lambda r: r["arrived"] == 1)),
             ("formation recovery never, or later than A4's",
              lambda st: later_than(st[1], "A2", "A4", "recovery")),
             ("velocity consensus never, or later than A4's",
              lambda st: later_than(st[1], "A2", "A4", "consensus")),
             ("no UAV-obstacle collision (crossing)",
              lambda st: per_run(st[2], "A2", lambda r: r["obstacle_collision"] == 0)
              if st[2] else None)]
    tb, sv = claim_block(ens, conds, SETS)
    L += tb + [""] + dist_table(ens, ["diamond", "diamond_unbounded", "diamond_literal"],
                                ["A2", "A4"],
                                [("recovery", "formation recovered at t [s]", 1),
                                 ("recovery_after", "after last encounter [s]", 1),
                                 ("consensus", "velocity consensus [s]", 1),
                                 ("final_formation_error", "final formation error [m]")]) + [""]
    L += close(sv, "2", "A2 reaches the targets, no formation recovery", conds)
    L += [img(fig_name("diamond", "A2", "fig4"), "diamond A2 trajectories"), "",
          img(fig_name("diamond", "A2", "fig5"), "diamond A2 relative position"), "",
          img("diamond_convergence_A2-A4.png", "diamond convergence"), ""]

    # -- claim 3 ------------------------------------------------------------------------------
    def band(sc, a, field, centre):
        return per_run(sc, a, lambda r: in_band(r[field], centre))

    def c3(alg):
        return [("no collision with a static obstacle",
                 lambda st: per_run(st[1], alg, lambda r: (r["min_clearance_static"] or 0) > 0)),
                ("a UAV inside the moving sphere (crossing, clearance <= 0)",
                 lambda st: per_run(st[2], alg, lambda r: r["min_clearance_moving"] is not None
                                    and r["min_clearance_moving"] <= 0) if st[2] else None),
                ("every UAV arrives", lambda st: per_run(st[1], alg, lambda r: r["arrived"] == 1)),
                (f"formation recovery at t = {A3_CLAIM_T:g} +- {BAND:g} s",
                 lambda st: band(st[1], alg, "recovery", A3_CLAIM_T)),
                (f"velocity consensus at t = {A3_CLAIM_T:g} +- {BAND:g} s",
                 lambda st: band(st[1], alg, "consensus", A3_CLAIM_T))]
    L += ["## Claim 3: A3 (ref. [27]) avoids the static obstacles, passes through the moving "
          "one, converges at about 100 s", "",
          "> \"the four UAVs can avoid static obstacles, but the UAV4 directly passes through the "
          "dynamic obstacles [...] Although all UAVs can eventually reach the target position\" "
          "(Fig. 4c); \"begin to converge to the expected value at about the 100th second after "
          "obstacle avoidance under the algorithm A3\" (Fig. 5); \"The velocity component under "
          "the algorithm A3 starts to converge approximately at the 100th second\" (Fig. 6)", "",
          "**Rule** (per run): on the diamond scenario min clearance to every static obstacle "
          f"> 0, every UAV arrives, formation recovery and velocity consensus both at t = "
          f"{A3_CLAIM_T:g} +- {BAND:g} s; on the crossing scenario some UAV is inside the moving "
          "sphere at some step (min clearance <= 0).", ""]
    conds = c3("A3")
    tb, sv = claim_block(ens, conds, SETS)
    tbs, svs = claim_block(ens, c3("a3_static_repulsion"), SETS[:2])
    L += tb + [""] + dist_table(ens, ["diamond_crossing", "diamond_crossing_unbounded"],
                                ["A3", "a3_static_repulsion", "A4"],
                                [("min_clearance_moving", "min clearance moving [m]"),
                                 ("obstacle_collision", "in an obstacle (0/1)", 0)]) + [""]
    L += dist_table(ens, ["diamond", "diamond_unbounded", "diamond_literal"], ["A3"],
                    [("recovery", "formation recovered at t [s]", 1),
                     ("recovery_after", "after last encounter [s]", 1),
                     ("consensus", "velocity consensus [s]", 1)]) + [""]
    L += close(sv, "3", "A3 avoids static, hits the moving sphere, converges ~100 s", conds)
    L += ["The same rule for `a3_static_repulsion` (ours, the earlier reading of ref. [27]):", ""]
    L += tbs + ["", f"Verdict for a3_static_repulsion: chosen **{verdict_of(svs['chosen'])}**, "
                f"unbounded **{verdict_of(svs['unbounded'])}**.", ""]
    L += [img(fig_name("diamond_crossing", "A3", "fig4"), "diamond_crossing A3 trajectories"), "",
          img(fig_name("diamond", "A3", "fig5"), "diamond A3 relative position"), "",
          img(fig_name("diamond", "A3", "fig6"), "diamond A3 velocity"), ""]

    # -- claim 4 ------------------------------------------------------------------------------
    def pair_pred(st, pred):
        f1 = per_run(st[1], "A4", pred)
        return both(f1, per_run(st[2], "A4", pred)) if st[2] else f1
    L += ["## Claim 4: A4 (Eq. 27) avoids every obstacle without collisions and converges at "
          "about 80 s", "",
          "> \"All four UAVs can safely evade static and dynamic obstacles. The UAVs can quickly "
          "return to the expected formation [...] the UAVs reach the target point smoothly "
          "without collisions between UAVs\" (Fig. 4d); \"begin to converge to the expected "
          "value at about the 80th second after obstacle avoidance under the algorithm A4\" "
          "(Fig. 5, and Fig. 6 for the velocities)", "",
          "**Rule** (per (dt, seed): the diamond run and the crossing run): no UAV-UAV collision "
          "(closer than 2 m), no UAV-obstacle collision, every UAV arrives, in both; min "
          "clearance to the moving sphere > 0 (crossing); on the diamond scenario formation "
          f"recovery and velocity consensus both at t = {A4_CLAIM_T:g} +- {BAND:g} s.", ""]
    conds = [("no UAV-UAV collision", lambda st: pair_pred(st, lambda r: r["uav_collision"] == 0)),
             ("no UAV-obstacle collision",
              lambda st: pair_pred(st, lambda r: r["obstacle_collision"] == 0)),
             ("the moving sphere avoided (crossing)",
              lambda st: per_run(st[2], "A4", lambda r: (r["min_clearance_moving"] or 0) > 0)
              if st[2] else None),
             ("every UAV arrives", lambda st: pair_pred(st, lambda r: r["arrived"] == 1)),
             (f"formation recovery at t = {A4_CLAIM_T:g} +- {BAND:g} s",
              lambda st: band(st[1], "A4", "recovery", A4_CLAIM_T)),
             (f"velocity consensus at t = {A4_CLAIM_T:g} +- {BAND:g} s",
              lambda st: band(st[1], "A4", "consensus", A4_CLAIM_T))]
    tb, sv = claim_block(ens, conds, SETS)
    L += tb + [""] + dist_table(ens, ["diamond", "diamond_crossing", "diamond_unbounded",
                                      "diamond_crossing_unbounded", "diamond_literal"], ["A4"],
                                [("min_separation", "min separation [m]"),
                                 ("recovery", "formation recovered at t [s]", 1),
                                 ("consensus", "velocity consensus [s]", 1),
                                 ("final_formation_error", "final formation error [m]"),
                                 ("time_at_limit", "longest time at the |u| limit [s]", 1)]) + [""]
    L += close(sv, "4", "A4 avoids all obstacles, no collisions, converges ~80 s", conds)
    L += [img(fig_name("diamond", "A4", "fig4"), "diamond A4 trajectories"), "",
          img(fig_name("diamond_crossing", "A4", "fig4"), "diamond_crossing A4 trajectories"), "",
          img(fig_name("diamond", "A4", "fig5"), "diamond A4 relative position"), "",
          img(fig_name("diamond", "A4", "fig6"), "diamond A4 velocity"), "",
          img(fig_name("diamond", "A4", "metrics"), "diamond A4 metrics"), ""]

    # -- claim 5 ------------------------------------------------------------------------------
    def earlier(sc, field):
        def fn(d, k):
            r4, r3 = ens.get(sc, "A4", d, k), ens.get(sc, "A3", d, k)
            if r4 is None or r3 is None:
                return None
            return tnum(r4[field]) < tnum(r3[field])
        return fn
    L += ["## Claim 5: A4 converges faster than A3", "",
          "> \"the algorithm in this paper converges faster than the algorithm in [27]\" "
          "(Fig. 6; Fig. 5: \"the introduction of communication weights in the potential field "
          "function between UAVs can speed up the convergence\")", "",
          "**Rule** (per (dt, seed), A4 and A3 from the same starts, on the diamond scenario): "
          "A4's formation recovery and its velocity consensus are both earlier than A3's "
          "('never' counts as infinitely late; never for both is not earlier).", ""]
    conds = [("A4's formation recovery earlier", lambda st: earlier(st[1], "recovery")),
             ("A4's velocity consensus earlier", lambda st: earlier(st[1], "consensus"))]
    tb, sv = claim_block(ens, conds, SETS)
    rows = []
    for sc in ("diamond", "diamond_crossing", "diamond_unbounded", "diamond_crossing_unbounded",
               "diamond_literal"):
        cells = []
        for field in ("recovery", "consensus"):
            pairs = [(r4[field], r3[field]) for d, k in ens.keys()
                     if (r4 := ens.get(sc, "A4", d, k)) and (r3 := ens.get(sc, "A3", d, k))
                     and r4[field] is not None and r3[field] is not None]
            n_all = len([1 for d, k in ens.keys() if ens.get(sc, "A4", d, k)])
            m, lo, hi = ensemble.bootstrap_mean_diff(pairs)
            cells.append(f"{m:+.2f} [{lo:+.2f}, {hi:+.2f}] (n = {len(pairs)} of {n_all})"
                         if pairs else f"- (n = 0 of {n_all})")
        rows.append([sc] + cells)
    L += tb + ["", "Mean paired difference A4 - A3 (negative: A4 earlier) over the runs where "
               "both converged, with its 95 % bootstrap interval:", ""]
    L += table(["scenario", "formation recovery A4 - A3 [s]", "velocity consensus A4 - A3 [s]"],
               rows) + [""]
    L += close(sv, "5", "A4 converges faster than A3", conds)
    L += [img("diamond_convergence_A2-A4.png", "diamond convergence"), ""]

    # -- claim 6 ------------------------------------------------------------------------------
    def vc(st, alg, pred):
        return per_run(st[2], alg, lambda r: None if r["velocity_change"] is None
                       else pred(r["velocity_change"])) if st[2] else None

    def a4_largest(st):
        if not st[2]:
            return None

        def fn(d, k):
            v = [ens.get(st[2], a, d, k) for a in ("A2", "A3", "A4")]
            if any(r is None or r["velocity_change"] is None for r in v):
                return None
            return v[2]["velocity_change"] > max(v[0]["velocity_change"], v[1]["velocity_change"])
        return fn
    L += ["## Claim 6: A2's and A4's velocities fluctuate when the moving obstacle is near, A3's "
          "do not (Fig. 6)", "",
          "> \"the velocity curves under algorithms A2 and A4 fluctuate when the dynamic obstacle "
          "moves near the UAV, and the velocity change under this algorithm [A4] is more severe "
          "than other algorithms [...] However, the velocity curve under the algorithm A3 does "
          "not show a certain degree of fluctuation\" (Fig. 6)", "",
          "The crossing scenario differs from the diamond only in the moving sphere's path, and "
          "the fields are zero beyond their range, so the two runs of the same (algorithm, dt, "
          "seed) are identical until the sphere comes near: the difference of their velocities "
          "is the sphere's effect. The *velocity change* is the largest "
          "`||v_crossing(t) - v_diamond(t)||` over the UAVs and the window from the first "
          "recorded time the moving sphere is within the encounter distance of a UAV to "
          f"{WINDOW_TAIL:g} s after the last (before the window it is "
          + ensemble.spread([r["velocity_change_before"] for r in ens.rows
                             if r["velocity_change_before"] is not None], 3)
          + " m/s over all runs).", "",
          f"**Rule** (per run of the crossing scenario): A2 and A4 fluctuate: change >= "
          f"{FLUCTUATION:g} m/s (10 % of v_max); A3 does not: change < {FLUCTUATION:g} m/s; and "
          "A4's change is the largest of the three (paired).", ""]
    conds = [("A2's velocities fluctuate", lambda st: vc(st, "A2", lambda x: x >= FLUCTUATION)),
             ("A4's velocities fluctuate", lambda st: vc(st, "A4", lambda x: x >= FLUCTUATION)),
             ("A3's velocities do not", lambda st: vc(st, "A3", lambda x: x < FLUCTUATION)),
             ("A4's change is the largest", a4_largest)]
    tb, sv = claim_block(ens, conds, SETS[:2])
    sv["literal"] = [None] * len(conds)
    L += tb + [""] + dist_table(ens, ["diamond_crossing", "diamond_crossing_unbounded"],
                                ["A2", "A3", "a3_static_repulsion", "A4"],
                                [("velocity_change", "velocity change [m/s]")]) + [""]
    L += close(sv, "6", "Fig. 6: A2, A4 fluctuate near the moving obstacle, A3 does not", conds,
               " (not testable on the literal set: its moving sphere never comes near)")
    L += [img("diamond_crossing_moving_obstacle_effect.png", "moving obstacle effect"), ""]
    for a in ("A2", "A3", "A4"):
        L += [img(fig_name("diamond_crossing", a, "fig6"), f"diamond_crossing {a} velocity"), ""]

    # -- the ranking on random missions -----------------------------------------------------------
    L += ["## The paper's ranking of A1-A4 across random missions", "",
          "§5.2 ranks the four algorithms: A1 does not reach the targets, A2 reaches them but does "
          "not restore the formation, A3 restores it slowly and does not avoid moving obstacles, "
          "A4 does everything. Tested on the random missions of `tools/missions.py` "
          f"(missions 0-{rank_meta['count'] - 1} of seed {rank_meta['seed']}: 3-25 UAVs, 0-30 "
          "static and 0-3 moving obstacles, the envelope of docs/robustness.md; runs of the "
          "mission's fixed duration, route / v_max x 3 + 60 s, no stop at arrival), every "
          "mission under all four algorithms, so the comparison is paired. The first table per setting gives each algorithm's shares (Wilson 95 %); the "
          "second the paired difference A4 - X of each share in percentage points and of the "
          "arrival time, with a 95 % bootstrap interval over the missions (2000 resamples): "
          "*A4 better* / *A4 worse* when the interval excludes 0, *not resolved* otherwise "
          "(arrival time: positive when A4 arrives later). *Every UAV arrived*: at the end of "
          "the run; *formation restored*: the largest formation error over the edges at the end "
          "is within the tolerance (2 m).", ""]
    rank_calls = {}
    for setting, _ in RANKING_SETTINGS:
        tl, calls, n = ranking_tables(ranking, setting)
        rank_calls[setting] = calls
        L += [f"### Missions, |u| {'<= 2 g (as the shipped scenarios)' if setting == '2 g' else 'unbounded (1e6 m/s², as the paper and docs/robustness.md)'}",
              ""] + tl
    L += ["## Verdicts", ""] + table(
        ["claim", "what", "chosen (2 g)", "unbounded", "literal"],
        [[n, w, f"**{v}**", f"{u}", f"{li}"] for n, w, v, u, li in verdicts]) + [""]

    L += ["## Discussion", ""]
    disc = os.path.join(ROOT, "docs", "reproduction_discussion.md")
    if os.path.isfile(disc):
        with open(disc) as fh:
            L += [fh.read().rstrip("\n"), ""]
    else:
        L += ["*(No discussion yet: it is read from `docs/reproduction_discussion.md`, which "
              "regeneration never overwrites.)*", ""]

    L += ["## The unperturbed runs", "",
          f"The figures above are of the unperturbed runs (the scenario files as they are, their "
          f"dt, {ensemble.DURATION:g} s, no stop at arrival); their numbers:", ""]
    for sc, path in SCENARIOS:
        rows = [compare.row_values(R(sc, a).s) for a in compare.ALGORITHMS
                if (sc, a) in res]
        L += [f"### {sc} (`{path}`)", "", compare.format_table(rows, markdown=True), ""]
    L += ["## All figures", "",
          "Per run: `fig4_trajectories` (3D and top view, obstacles to scale; the moving sphere "
          "and the UAVs at the same few times), `fig5_relative_position` (every pair's distance "
          "and height difference, expected values dashed), `fig6_velocity` (velocity "
          "components), `metrics` (formation and velocity errors, separation, clearance, "
          "Lyapunov function).", ""]
    rows = []
    for sc, _ in SCENARIOS:
        for a in compare.ALGORITHMS:
            names = [n for n in figures if n.startswith(f"{sc}_{a}_")]
            if names:
                rows.append([f"{sc} {a}", " ".join(
                    f"[{n[len(sc) + len(a) + 2:-4]}](figures/{n})" for n in names)])
    rows.append(["comparisons", " ".join(f"[{n[:-4]}](figures/{n})" for n in figures
                                         if not any(n.startswith(f"{sc}_A") for sc, _ in
                                                    SCENARIOS))])
    L += table(["run", "figures"], rows) + [""]

    text = "\n".join(L)
    with open(os.path.join(docs_dir, "reproduction.md"), "w") as fh:
        fh.write(text)
    return verdicts


def _plot_job(job):
    return plot_run.plot(*job)


# PNGs in docs/figures/ that this tool writes (and so may replace); every other file there is
# left alone (docs/figures/performance_scaling.png belongs to docs/performance.md).
OWN_PREFIXES = ("diamond_", "ensemble_")


def main(argv=None):
    doc_head, doc_rest = __doc__.split("\n\n", 1)
    ap = argparse.ArgumentParser(description=doc_head, epilog=doc_rest,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", metavar="PATH", help="iapf_sim binary (default: build/iapf_sim)")
    ap.add_argument("--docs", metavar="DIR", default=os.path.join(ROOT, "docs"),
                    help="where reproduction.md and figures/ go (default: docs/)")
    ap.add_argument("--runs", metavar="DIR", default=os.path.join(ROOT, "out", "reproduce"),
                    help="run directories and the ensemble CSVs (default: out/reproduce/)")
    ap.add_argument("--seeds", type=int, default=ensemble.SEEDS,
                    help=f"perturbed starts per scenario, algorithm and dt (default "
                         f"{ensemble.SEEDS})")
    ap.add_argument("--missions", type=int, default=300,
                    help="random missions for the ranking (default 300)")
    ap.add_argument("--mission-seed", type=int, default=2026)
    ap.add_argument("--reuse", action="store_true",
                    help="read RUNS/ensemble.csv and RUNS/ranking.csv from an earlier run "
                         "instead of running the ensembles again")
    ap.add_argument("--jobs", type=int, default=0, help="parallel iapf_sim runs (default: cores)")
    args = ap.parse_args(argv)
    try:
        sim = compare.resolve_sim(args.sim)
    except compare.CompareError as e:
        print(f"reproduce: error: {e}", file=sys.stderr)
        return 2
    version = subprocess.run([sim, "--version"], stdout=subprocess.PIPE, text=True).stdout.strip()

    # The unperturbed runs, for the figures: fixed length, like the ensembles.
    fixed = ["--set", "stop.when_all_arrived=false", "--duration", repr(ensemble.DURATION)]
    res = {}
    for sc, path in SCENARIOS:
        results = compare.run_all(os.path.join(ROOT, path), sim, os.path.join(args.runs, sc),
                                  compare.ALGORITHMS, extra=fixed)
        for a, run_dir, summary, failure in results:
            if failure:
                print(f"reproduce: {sc} {a}: {failure}", file=sys.stderr)
                return 1
            res[(sc, a)] = Result(sc, a, run_dir, summary)

    os.makedirs(args.runs, exist_ok=True)
    ens_csv = os.path.join(args.runs, "ensemble.csv")
    rank_csv = os.path.join(args.runs, "ranking.csv")
    if args.reuse and os.path.isfile(ens_csv) and os.path.isfile(rank_csv):
        ens_rows = ensemble.read_csv(ens_csv)
        with open(rank_csv) as fh:
            rank_rows = list(csv.DictReader(fh))
    else:
        print(f"reproduce: ensembles, {args.seeds} seeds", file=sys.stderr)
        ens_rows = ensemble.run_ensemble(sim, seeds=args.seeds, jobs=args.jobs)
        ensemble.write_csv(ens_rows, ens_csv)
        ens_rows = ensemble.read_csv(ens_csv)  # the same numbers as a reused file
        rank_rows = []
        for setting, extra in RANKING_SETTINGS:
            print(f"reproduce: ranking, {args.missions} missions, {setting}", file=sys.stderr)
            for r in ensemble.run_missions(sim, args.missions, args.mission_seed, PAPER_ALGS,
                                           extra, jobs=args.jobs):
                r["setting"] = setting
                rank_rows.append(r)
        fields = ["setting"] + missions.RESULT_FIELDS
        with open(rank_csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
            w.writeheader()
            w.writerows(rank_rows)
        with open(rank_csv) as fh:
            rank_rows = list(csv.DictReader(fh))
    ens = Ensemble(ens_rows)
    rank_meta = {"count": len({r["mission"] for r in rank_rows}) or args.missions,
                 "seed": args.mission_seed}

    fig_dir = os.path.join(args.docs, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    for old in glob.glob(os.path.join(fig_dir, "*.png")):
        if os.path.basename(old).startswith(OWN_PREFIXES):
            os.remove(old)
    jobs = [(res[(sc, a)].dir, fig_dir, None, f"{sc}_{a}_", keys)
            for sc, _ in SCENARIOS for a, keys in FIGURE_PLAN[sc].items()]
    try:
        # One process per core: each figure depends only on its run, so the order is irrelevant
        # and the files are the same as drawn one by one.
        workers = max(1, min(len(jobs), os.cpu_count() or 1))
        print(f"reproduce: drawing the figures of {len(jobs)} runs ({workers} processes)",
              file=sys.stderr)
        if workers > 1:
            with concurrent.futures.ProcessPoolExecutor(workers) as pool:
                list(pool.map(_plot_job, jobs))
        else:
            for job in jobs:
                _plot_job(job)
        effects = {a: ensemble.moving_effect(res[("diamond_crossing", a)].run,
                                             res[("diamond", a)].run)
                   for a in ("A2", "A3", "A4")}
        convergence_figure(res, "diamond", os.path.join(fig_dir, "diamond_convergence_A2-A4.png"))
        moving_effect_figure(res, effects, os.path.join(
            fig_dir, "diamond_crossing_moving_obstacle_effect.png"))
        ensemble_figure(ens, os.path.join(fig_dir, "ensemble_convergence_times.png"))
        literal_figure(ens, os.path.join(fig_dir, "ensemble_literal_separation.png"))
    except plot_run.InputError as e:
        print(f"reproduce: error: {e}", file=sys.stderr)
        return 1
    figures = sorted(os.path.basename(p) for p in glob.glob(os.path.join(fig_dir, "*.png"))
                     if os.path.basename(p).startswith(OWN_PREFIXES))
    verdicts = write_report(res, ens, rank_rows, rank_meta, effects, figures, args.docs,
                            version, args)
    print(f"reproduce: wrote {os.path.relpath(os.path.join(args.docs, 'reproduction.md'))} and "
          f"{len(figures)} figures", file=sys.stderr)
    for n, w, v, u, li in verdicts:
        print(f"claim {n}: {v} (unbounded: {u}, literal: {li}): {w}")
    return 1 if ens.failed else 0


if __name__ == "__main__":
    sys.exit(main())
