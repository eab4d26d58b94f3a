#!/usr/bin/env python3
"""Regenerate docs/reproduction.md and docs/figures/*.png: the paper's §5.2 claims, tested.

    scripts/setup-python.sh                      # once: .venv with matplotlib
    .venv/bin/python tools/reproduce.py [--sim PATH]

Runs tools/compare.py's four algorithms on scenarios/diamond.yaml, diamond_crossing.yaml and
diamond_literal.yaml (run directories under out/reproduce/, not kept in git), draws the figures
with tools/plot_run.py into docs/figures/ (replacing every PNG there), and writes
docs/reproduction.md: the three comparison tables, one section per claim of §5.2 with the measured
numbers, the figures and a verdict from the rules stated in the report, and a Discussion section
copied from docs/reproduction_discussion.md when that file exists. The output depends only on the
simulator's results: the same build gives the same report, byte for byte.

--sim PATH: the iapf_sim binary (default build/iapf_sim). --docs DIR: write DIR/reproduction.md
and DIR/figures/ instead of docs/ (for tests). Exit 0 on success, 1 when a simulation or a plot
failed, 2 on a missing iapf_sim or Python package.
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
import glob  # noqa: E402
import math  # noqa: E402
import subprocess  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "tools"))
import compare  # noqa: E402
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
FIRST_SPHERE = 4          # obstacles[4]: Table 1's sphere 1, (135, 365, 95)
STAGNATION_RADIUS = 60.0  # m: "near the first sphere"
A3_CLAIM_T, A4_CLAIM_T, BAND = 100.0, 80.0, 10.0  # s: "about the 100th / 80th second" +- BAND
FLUCTUATION = 1.0         # m/s: velocity change caused by the moving obstacle that counts
WINDOW_TAIL = 5.0         # s: the moving-obstacle window extends this long after it leaves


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


def later(a, b):
    """a later than b, None meaning never (= +inf). Both never: not later."""
    a = math.inf if a is None else a
    b = math.inf if b is None else b
    return a > b


def in_band(t, centre):
    return t is not None and abs(t - centre) <= BAND


def final_distances(r):
    """'min-max' of the UAVs' final distances to their targets [m]."""
    d = [compare.num(u.get("final_distance")) for u in r.uavs()]
    d = [x for x in d if x is not None]
    if not d:
        return "?"
    return f"{min(d):.2f}" if max(d) - min(d) < 0.005 else f"{min(d):.2f}-{max(d):.2f}"


def stopped_early(res):
    """Which runs ended because every UAV arrived, in words."""
    done = {sc: [a for a in compare.ALGORITHMS if res[(sc, a)].s.get("stopped_because")
                 == "all_arrived"] for sc, _ in SCENARIOS}
    parts = []
    for sc, algs in done.items():
        if len(algs) == len(compare.ALGORITHMS):
            parts.append(f"every run of {sc}")
        elif algs:
            parts.append(f"{sc} {', '.join(algs)}")
    return "here " + (" and ".join(parts) if parts else "none of the runs")


def alt_reading(r, centre):
    """The other reading of 'at about the Nth second after obstacle avoidance'."""
    a = r.recovery_after()
    if a is None:
        return ("Read instead as N s *after* the last obstacle encounter, the formation is not "
                "recovered at all.")
    return (f"Read instead as {centre:g} s *after* the last obstacle encounter, the formation "
            f"recovers {a:.2f} s after it: {'within' if in_band(a, centre) else 'outside'} "
            f"the same +- {BAND:g} s band.")


# ---- the moving obstacle's effect on the velocities (Fig. 6 claim) --------------------------

def moving_effect(base, cross):
    """How much the moving obstacle changed the velocities: diamond and diamond_crossing differ
    only in that obstacle, so before it comes within the encounter distance both runs are
    identical. Returns dict(window=(t0, t1), peak, time, uav, series=(t, dev)) or None when the
    moving obstacle never comes within the encounter distance of a UAV."""
    rc, rb = cross.run, base.run
    intervals = rc.moving_near_intervals()
    if not intervals:
        return None
    t0 = intervals[0][0]
    t1 = intervals[-1][1] + WINDOW_TAIL
    common = sorted(set(rc.uavs) & set(rb.uavs))
    tc = rc.traj[common[0]]["t"]
    t_end = min(min(rc.traj[u]["t"][-1] for u in common), min(rb.traj[u]["t"][-1] for u in common))
    t = tc[tc <= t_end]
    dev = np.zeros(len(t))
    who = np.zeros(len(t), dtype=int)
    for u in common:
        d = np.sqrt(sum((np.interp(t, rc.traj[u]["t"], rc.traj[u][c])
                         - np.interp(t, rb.traj[u]["t"], rb.traj[u][c])) ** 2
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

def verdict(conds):
    vals = [c[1] for c in conds if c[1] is not None]
    if not vals:
        return "not testable"
    if all(vals):
        return "reproduced"
    if not any(vals):
        return "refuted"
    return "partly reproduced"


def cond_lines(conds):
    out = []
    for label, value, detail in conds:
        mark = "n/a" if value is None else ("holds" if value else "fails")
        out.append(f"- {label}: **{mark}** ({detail})")
    return out


def img(name, alt):
    return f"![{alt}](figures/{name})"


def fig_name(scenario, alg, key):
    return f"{scenario}_{alg}_{plot_run.FILE_NAMES[key]}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(["---"] * len(header)) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


def write_report(res, effects, figures, docs_dir, sim_version):
    R = lambda sc, a: res[(sc, a)]  # noqa: E731
    d1 = R("diamond", "A1")
    sphere = d1.obstacle_centre(FIRST_SPHERE)
    sphere_txt = "(" + ", ".join(f"{x:g}" for x in sphere) + ")" if sphere is not None else "?"
    th = d1.s.get("thresholds") or {}
    L = []
    L += ["# Reproduction of the paper's §5.2 (generated)", "",
          "<!-- Generated by tools/reproduce.py: do not edit. Hand-written analysis goes into "
          "docs/reproduction_discussion.md, which is copied into the Discussion section. -->", "",
          "This page is generated. To regenerate it and every figure in `docs/figures/`:", "",
          "```sh", "scripts/setup-python.sh        # once: .venv/ with matplotlib",
          f"{COMMAND}   # [--sim build/iapf_sim]", "```", "",
          f"Simulator: `{sim_version}`. Each claim of §5.2 of the paper "
          "(`shared/paper/iapf-consensus-formation.txt`) is quoted briefly, then tested against "
          "the runs' `summary.json` with the rule written under it. A rule's verdict is "
          "**reproduced** when all of its conditions hold, **refuted** when none does, and "
          "**partly reproduced** otherwise; a condition that a scenario cannot test is left out "
          "(n/a).", ""]
    L += ["## Scenarios", "",
          "* [`scenarios/diamond.yaml`](../scenarios/diamond.yaml): §5.1 as printed (Tables 1-2, "
          "Eq. 42-43, the gains), with the sizes the paper omits chosen and the five model "
          "deviations of [docs/model.md](model.md) (field length unit 10 m, velocity damping, "
          "Eq. 22's attraction zero at `d_uij`, a barrier below `d_umin`, repulsion between "
          "unlinked UAVs) without which the UAVs never settle at their targets.",
          "* [`scenarios/diamond_crossing.yaml`](../scenarios/diamond_crossing.yaml): the same, "
          "but the moving sphere travels along x - y = 100 and crosses the route at about "
          "(300, 200, 95) when the formation is there. The paper's sphere moves from "
          "(120, 25, 95) to (25, 120, 95), along x + y = 145, while the formation flies along "
          "x + y = 500: it never comes near a UAV (closest approach in diamond.yaml: "
          f"{f(R('diamond', 'A4').moving_clearance())} m under A4), so every claim about dynamic "
          "obstacles is tested on this scenario instead.",
          "* [`scenarios/diamond_literal.yaml`](../scenarios/diamond_literal.yaml): diamond.yaml "
          "with every deviation set back to the printed text (see [docs/model.md](model.md)); "
          "shown for comparison, not used for the verdicts.", "",
          "The times come from `summary.json` (definitions in "
          + ("[docs/metrics.md](metrics.md)" if os.path.isfile(os.path.join(ROOT, "docs",
                                                                             "metrics.md"))
             else "`include/iapf/metrics.hpp`")
          + "): *formation recovered at t* is the first time after "
          "the last obstacle encounter (a UAV within "
          f"{th.get('encounter_distance', '?')} m of an obstacle surface) from which the "
          "largest formation error over the graph edges stays within "
          f"{th.get('formation_tolerance', '?')} m to the end of the run; *velocity consensus* "
          "the first time from which the largest velocity error over the edges stays within "
          f"{th.get('velocity_tolerance', '?')} m/s; both only count when that lasted at least "
          f"{th.get('hold_time', '?')} s. A UAV *stagnated* when it moved slower than "
          f"{th.get('stagnation_speed', '?')} m/s away from its target for "
          f"{th.get('stagnation_time', '?')} s. 'never': not within the run. A run stops once "
          "all UAVs have arrived and stayed there (`stop.when_all_arrived`; "
          + stopped_early(res) + "), so its recovery and consensus times are at most its "
          f"simulated time minus {th.get('hold_time', '?')} s: a convergence 'at about the "
          "100th second' can only be seen in a run that lasts longer. Table 2's targets are "
          "the formation itself (to 0.1 m), so a formation that has arrived is recovered.", ""]

    L += ["## Measured results", ""]
    for sc, path in SCENARIOS:
        rows = [compare.row_values(R(sc, a).s) for a in compare.ALGORITHMS]
        L += [f"### {sc} (`{path}`)", "", compare.format_table(rows, markdown=True), ""]

    verdicts = []

    # -- claim 1: A1 ----------------------------------------------------------------------------
    def c1(sc):
        r = R(sc, "A1")
        near = []
        for uid, t, p in r.stagnations():
            c = r.obstacle_centre(FIRST_SPHERE)
            if p is not None and c is not None and np.linalg.norm(p - c) <= STAGNATION_RADIUS:
                near.append((uid, t, float(np.linalg.norm(p - c))))
        stag = ", ".join(f"UAV {u} at {f(t, 1)} s, {d:.1f} m from the sphere's centre"
                         for u, t, d in near) or "none"
        return [(f"a UAV stagnated within {STAGNATION_RADIUS:g} m of obstacle {FIRST_SPHERE}",
                 bool(near), f"{sc}: {stag}"),
                ("not every UAV arrived", not r.all_arrived(), f"{sc}: {r.arrived()} arrived")]

    L += ["## Claim 1: A1 (traditional APF) stagnates near the first sphere", "",
          "> \"[the UAVs] stagnate near the first sphere obstacle on the left when the diamond "
          "formation is flying under the action of the algorithm A1. A complete and feasible "
          "trajectory from the starting point to the target point was not planned\" (Fig. 4a)", "",
          f"**Rule** (diamond.yaml): reproduced iff some UAV stagnated within "
          f"{STAGNATION_RADIUS:g} m of obstacle {FIRST_SPHERE} (Table 1's first sphere, "
          f"{sphere_txt}) and not all UAVs arrived; refuted iff every UAV arrived (and none "
          "stagnated there).", ""]
    rows = []
    for sc, _ in SCENARIOS:
        r = R(sc, "A1")
        st = r.stagnations()
        rows.append([sc, r.arrived(), len(st),
                     "; ".join(f"UAV {u} at {f(t, 1)} s" for u, t, _ in st) or "-",
                     final_distances(r), f(r.static_clearance()), f(r.s.get("simulated_time"))])
    L += table(["A1 run", "arrived", "stagnated", "stagnation", "final distance to target "
                "[m]", "min clearance to static obstacles [m]", "simulated [s]"], rows) + [""]
    conds = c1("diamond")
    v = verdict(conds)
    verdicts.append(("1", "A1 stagnates near the first sphere, never arrives", v))
    note = []
    if d1.all_arrived():
        note.append("The classic APF of Eq. 6-10 (with the gains 1, 1 and d_o = 20 m that the "
                    "code chooses, the paper gives none) brings every UAV to its target on "
                    "diamond.yaml: it passes between the two cylinders, as the paper says, and "
                    "no local minimum appears at the first sphere.")
    lit = R("diamond_literal", "A1")
    if not lit.all_arrived() and not lit.stagnations():
        note.append("With the literal model the UAVs do not arrive either, but they do not "
                    "stagnate at the sphere: they reach the targets' neighbourhood and keep "
                    f"moving around them (final distances {final_distances(lit)} m), the "
                    "undamped oscillation of docs/model.md item 9.")
    L += cond_lines(conds) + ["", f"**Verdict: {v}.** " + " ".join(note),
          "", f"The same rule on diamond_literal.yaml: **{verdict(c1('diamond_literal'))}** "
          f"({lit.arrived()} arrived).", "",
          img(fig_name("diamond", "A1", "fig4"), "diamond A1 trajectories"), "",
          img(fig_name("diamond_literal", "A1", "fig4"), "diamond_literal A1 trajectories"), ""]

    # -- claim 2: A2 ----------------------------------------------------------------------------
    def c2(sc, with_moving=True):
        r, r4 = R(sc, "A2"), R(sc, "A4")
        conds = [("every UAV arrives", r.all_arrived(), f"{sc}: {r.arrived()}"),
                 ("formation recovery never, or later than A4's", r.recovery() is None
                  or later(r.recovery(), r4.recovery()),
                  f"{sc}: A2 {f(r.recovery())} s, A4 {f(r4.recovery())} s"),
                 ("velocity consensus never, or later than A4's", r.consensus() is None
                  or later(r.consensus(), r4.consensus()),
                  f"{sc}: A2 {f(r.consensus())} s, A4 {f(r4.consensus())} s")]
        rc = R("diamond_crossing", "A2")
        conds.append(("no UAV-obstacle collision, the moving sphere included (diamond_crossing)",
                      (rc.collisions("uav_obstacle") == 0) if with_moving else None,
                      f"diamond_crossing: {rc.collisions('uav_obstacle')} episodes, min clearance "
                      f"to the moving sphere {f(rc.moving_clearance())} m"
                      if with_moving else "the literal scenario's moving sphere stays far"))
        return conds

    L += ["## Claim 2: A2 (IAPF alone) reaches the targets but does not restore the formation", "",
          "> \"the four UAVs can not only avoid static obstacles but also dynamic obstacles. "
          "Finally, all UAVs can reach the target position [...] However, [they] did not quickly "
          "recover the expected formation after avoiding obstacles\" (Fig. 4b); \"The velocity "
          "components under the algorithm A2 do not completely converge\" (Fig. 6)", "",
          "**Rule**: on diamond.yaml every UAV arrives, and A2's formation recovery and its "
          "velocity consensus are never reached or later than A4's; on diamond_crossing.yaml no "
          "UAV-obstacle collision (the moving sphere included).", ""]
    rows = []
    for sc in ("diamond", "diamond_crossing", "diamond_literal"):
        for a in ("A2", "A4"):
            r = R(sc, a)
            rows.append([f"{sc} {a}", r.arrived(), f(r.recovery()), f(r.recovery_after()),
                         f(r.consensus()), f"{r.collisions('uav_obstacle')}",
                         f(r.moving_clearance())])
    L += table(["run", "arrived", "formation recovered at t [s]", "after last encounter [s]",
                "velocity consensus [s]", "UAV-obstacle collisions", "min clearance moving "
                "[m]"], rows) + [""]
    conds = c2("diamond")
    v = verdict(conds)
    verdicts.append(("2", "A2 reaches the targets, no formation recovery", v))
    r2, r4 = R("diamond", "A2"), R("diamond", "A4")
    note = []
    if not later(r2.recovery(), r4.recovery()) and r2.recovery() is not None:
        note.append(f"A2 restores the formation *earlier* than A4 ({f(r2.recovery())} s against "
                    f"{f(r4.recovery())} s) although it has no consensus term: in this model the "
                    "inter-UAV field (Eq. 21-24, with the attraction that vanishes at d_uij, "
                    "docs/model.md item 4) and the velocity damping (item 9) pull the formation "
                    "back by themselves.")
    if later(r2.consensus(), r4.consensus()):
        note.append(f"Its velocities agree later than A4's ({f(r2.consensus())} s against "
                    f"{f(r4.consensus())} s), in line with the paper's Fig. 6.")
    L += cond_lines(conds) + ["", f"**Verdict: {v}.** " + " ".join(note), "",
                              f"The same rule on diamond_literal.yaml (without the moving-obstacle "
                              f"condition): **{verdict(c2('diamond_literal', False))}**.", "",
                              img(fig_name("diamond", "A2", "fig4"), "diamond A2 trajectories"),
                              "", img(fig_name("diamond", "A2", "fig5"),
                                      "diamond A2 relative position"), "",
                              img("diamond_convergence_A2-A4.png", "diamond convergence"), ""]

    # -- claim 3: A3 ----------------------------------------------------------------------------
    def c3(sc, with_moving=True):
        r = R(sc, "A3")
        rc = R("diamond_crossing", "A3")
        return [
            ("no collision with a static obstacle (min clearance to static obstacles > 0)",
             (r.static_clearance() or 0) > 0, f"{sc}: {f(r.static_clearance())} m"),
            ("a UAV passes through the moving sphere on diamond_crossing (clearance <= 0)",
             (rc.moving_clearance() is not None and rc.moving_clearance() <= 0)
             if with_moving else None,
             f"diamond_crossing: min clearance {f(rc.moving_clearance())} m"
             if with_moving else "the literal scenario's moving sphere stays far"),
            ("every UAV arrives", r.all_arrived(), f"{sc}: {r.arrived()}"),
            (f"formation recovery at t = {A3_CLAIM_T:g} +- {BAND:g} s",
             in_band(r.recovery(), A3_CLAIM_T), f"{sc}: {f(r.recovery())} s"),
            (f"velocity consensus at t = {A3_CLAIM_T:g} +- {BAND:g} s",
             in_band(r.consensus(), A3_CLAIM_T), f"{sc}: {f(r.consensus())} s")]

    L += ["## Claim 3: A3 (ref. [27]) avoids the static obstacles, passes through the moving "
          "one, converges at about 100 s", "",
          "> \"the four UAVs can avoid static obstacles, but the UAV4 directly passes through the "
          "dynamic obstacles [...] Although all UAVs can eventually reach the target position\" "
          "(Fig. 4c); \"begin to converge to the expected value at about the 100th second after "
          "obstacle avoidance under the algorithm A3\" (Fig. 5); \"The velocity component under "
          "the algorithm A3 starts to converge approximately at the 100th second\" (Fig. 6)", "",
          "**Rule**: on diamond.yaml min clearance to every static obstacle > 0, every UAV "
          f"arrives, formation recovery and velocity consensus both at t = {A3_CLAIM_T:g} +- "
          f"{BAND:g} s (the paper reads its times off plots; ours are when the error is within "
          "tolerance for good, which is later than where a curve 'begins to converge'); on "
          "diamond_crossing.yaml some UAV is inside the moving sphere at some recorded time "
          "(its min clearance <= 0). A3 is this code's reading of ref. [27] "
          "([docs/model.md](model.md)): IAPF and consensus with unweighted inter-UAV field and "
          "a repulsive gain that ignores the obstacle's speed.", ""]
    rows = []
    for sc in ("diamond", "diamond_crossing", "diamond_literal"):
        r = R(sc, "A3")
        rows.append([f"{sc} A3", f(r.static_clearance()), f(r.moving_clearance()),
                     r.collisions("uav_obstacle"), r.arrived(), f(r.recovery()),
                     f(r.recovery_after()), f(r.consensus())])
    L += table(["run", "min clearance static [m]", "min clearance moving [m]",
                "UAV-obstacle collisions", "arrived", "formation recovered at t [s]",
                "after last encounter [s]", "velocity consensus [s]"], rows) + [""]
    conds = c3("diamond")
    v = verdict(conds)
    verdicts.append(("3", "A3 avoids static, hits the moving sphere, converges ~100 s", v))
    r3, r3c = R("diamond", "A3"), R("diamond_crossing", "A3")
    note = []
    if r3c.moving_clearance() is not None and r3c.moving_clearance() > 0:
        note.append(f"On diamond_crossing.yaml A3 keeps {f(r3c.moving_clearance())} m from the "
                    "moving sphere: this code's A3 drops only the obstacle-speed term of Eq. 18 "
                    "and still repels the moving sphere like a static one, whereas the paper "
                    "says that in [27] \"the dynamic obstacles are not considered in the "
                    "repulsive potential field function\". The collision the paper reports "
                    "needs an A3 that ignores moving obstacles altogether.")
    note.append(alt_reading(r3, A3_CLAIM_T))
    L += cond_lines(conds) + ["", f"**Verdict: {v}.** " + " ".join(note), "",
                              f"The same rule on diamond_literal.yaml (without the moving-obstacle "
                              f"condition): **{verdict(c3('diamond_literal', False))}**.", "",
                              img(fig_name("diamond_crossing", "A3", "fig4"),
                                  "diamond_crossing A3 trajectories"), "",
                              img(fig_name("diamond", "A3", "fig5"),
                                  "diamond A3 relative position"), "",
                              img(fig_name("diamond", "A3", "fig6"), "diamond A3 velocity"), ""]

    # -- claim 4: A4 ----------------------------------------------------------------------------
    def c4(sc, with_moving=True):
        r = R(sc, "A4")
        rc = R("diamond_crossing", "A4")
        scs = [sc] + (["diamond_crossing"] if with_moving else [])
        uu = {s: R(s, "A4").collisions("uav_uav") for s in scs}
        uo = {s: R(s, "A4").collisions("uav_obstacle") for s in scs}
        return [
            ("no UAV-UAV collision", all(v == 0 for v in uu.values()),
             ", ".join(f"{s}: {v}" for s, v in uu.items())),
            ("no UAV-obstacle collision", all(v == 0 for v in uo.values()),
             ", ".join(f"{s}: {v}" for s, v in uo.items())),
            ("the moving sphere avoided on diamond_crossing (min clearance > 0)",
             (rc.moving_clearance() is not None and rc.moving_clearance() > 0)
             if with_moving else None,
             f"diamond_crossing: {f(rc.moving_clearance())} m" if with_moving
             else "the literal scenario's moving sphere stays far"),
            ("every UAV arrives", all(R(s, "A4").all_arrived() for s in scs),
             ", ".join(f"{s}: {R(s, 'A4').arrived()}" for s in scs)),
            (f"formation recovery at t = {A4_CLAIM_T:g} +- {BAND:g} s",
             in_band(r.recovery(), A4_CLAIM_T), f"{sc}: {f(r.recovery())} s"),
            (f"velocity consensus at t = {A4_CLAIM_T:g} +- {BAND:g} s",
             in_band(r.consensus(), A4_CLAIM_T), f"{sc}: {f(r.consensus())} s")]

    L += ["## Claim 4: A4 (Eq. 27) avoids every obstacle without collisions and converges at "
          "about 80 s", "",
          "> \"All four UAVs can safely evade static and dynamic obstacles. The UAVs can quickly "
          "return to the expected formation [...] the UAVs reach the target point smoothly "
          "without collisions between UAVs\" (Fig. 4d); \"begin to converge to the expected value "
          "at about the 80th second after obstacle avoidance under the algorithm A4\" (Fig. 5, "
          "and Fig. 6 for the velocities)", "",
          "**Rule**: on diamond.yaml and diamond_crossing.yaml no UAV-UAV collision (closer than "
          f"{th.get('uav_separation', th.get('safety_distance', 'safety.uav_separation'))} m), "
          "no UAV-obstacle collision, min clearance to the moving sphere > 0 (crossing), every "
          f"UAV arrives; on diamond.yaml formation recovery and velocity consensus both at "
          f"t = {A4_CLAIM_T:g} +- {BAND:g} s.", ""]
    rows = []
    for sc in ("diamond", "diamond_crossing", "diamond_literal"):
        r = R(sc, "A4")
        rows.append([f"{sc} A4", r.collisions("uav_uav"), r.collisions("uav_obstacle"),
                     f(compare.num((r.s.get("min_separation") or {}).get("distance"))),
                     f(r.static_clearance()), f(r.moving_clearance()), r.arrived(),
                     f(r.recovery()), f(r.recovery_after()), f(r.consensus())])
    L += table(["run", "UAV-UAV collisions", "UAV-obstacle collisions", "min separation [m]",
                "min clearance static [m]", "min clearance moving [m]", "arrived",
                "formation recovered at t [s]", "after last encounter [s]",
                "velocity consensus [s]"], rows) + [""]
    conds = c4("diamond")
    v = verdict(conds)
    verdicts.append(("4", "A4 avoids all obstacles, no collisions, converges ~80 s", v))
    r4 = R("diamond", "A4")
    note = []
    early = [name for name, t in (("formation recovery", r4.recovery()),
                                  ("velocity consensus", r4.consensus()))
             if t is not None and t < A4_CLAIM_T - BAND]
    if early:
        note.append(f"The {' and '.join(early)} fail{'s' if len(early) == 1 else ''} by being "
                    f"*earlier* than the paper's ~{A4_CLAIM_T:g} s. The absolute times depend on "
                    "the tolerances above and on the scenario's choices (speed limit, field length "
                    "unit, damping), so they compare with the paper's only roughly; the order "
                    "between algorithms (claim 5) is the sharper test.")
    note.append(alt_reading(r4, A4_CLAIM_T))
    L += cond_lines(conds) + ["", f"**Verdict: {v}.** " + " ".join(note), "",
                              f"The same rule on diamond_literal.yaml alone (without the "
                              f"crossing scenario): **{verdict(c4('diamond_literal', False))}**.",
                              "", img(fig_name("diamond", "A4", "fig4"),
                                      "diamond A4 trajectories"), "",
                              img(fig_name("diamond_crossing", "A4", "fig4"),
                                  "diamond_crossing A4 trajectories"), "",
                              img(fig_name("diamond", "A4", "fig5"),
                                  "diamond A4 relative position"), "",
                              img(fig_name("diamond", "A4", "fig6"), "diamond A4 velocity"), "",
                              img(fig_name("diamond", "A4", "metrics"), "diamond A4 metrics"), ""]

    # -- claim 5: A4 faster than A3 ---------------------------------------------------------------
    def c5(sc):
        r3, r4 = R(sc, "A3"), R(sc, "A4")
        return [("A4's formation recovery earlier than A3's", later(r3.recovery(), r4.recovery()),
                 f"{sc}: A4 {f(r4.recovery())} s, A3 {f(r3.recovery())} s"),
                ("A4's velocity consensus earlier than A3's",
                 later(r3.consensus(), r4.consensus()),
                 f"{sc}: A4 {f(r4.consensus())} s, A3 {f(r3.consensus())} s")]

    L += ["## Claim 5: A4 converges faster than A3", "",
          "> \"the algorithm in this paper converges faster than the algorithm in [27]\" "
          "(Fig. 6; Fig. 5: \"the introduction of communication weights in the potential field "
          "function between UAVs can speed up the convergence\")", "",
          "**Rule** (diamond.yaml): A4's formation recovery time and velocity consensus time are "
          "both earlier than A3's ('never' counts as infinitely late; never for both is not "
          "earlier).", ""]
    rows = []
    for sc in ("diamond", "diamond_crossing", "diamond_literal"):
        r3, r4 = R(sc, "A3"), R(sc, "A4")
        rows.append([sc, f(r3.recovery()), f(r4.recovery()), f(r3.recovery_after()),
                     f(r4.recovery_after()), f(r3.consensus()), f(r4.consensus())])
    L += table(["scenario", "A3 formation recovered [s]", "A4 formation recovered [s]",
                "A3 after encounter [s]", "A4 after encounter [s]", "A3 velocity consensus [s]",
                "A4 velocity consensus [s]"], rows) + [""]
    conds = c5("diamond")
    v = verdict(conds)
    verdicts.append(("5", "A4 converges faster than A3", v))
    r3, r4 = R("diamond", "A3"), R("diamond", "A4")
    note = []
    if None not in (r3.recovery(), r4.recovery(), r3.consensus(), r4.consensus()):
        note.append(f"On diamond.yaml A4 recovers the formation {r4.recovery() - r3.recovery():+.2f}"
                    f" s and reaches velocity consensus {r4.consensus() - r3.consensus():+.2f} s "
                    "relative to A3 (negative: A4 earlier). In this code A3 and A4 differ only "
                    "in the inter-UAV field's weights (1 instead of a_ij = 2) and in the "
                    "obstacle-speed term of Eq. 18 (docs/model.md).")
    L += cond_lines(conds) + ["", f"**Verdict: {v}.** " + " ".join(note), "",
                              f"The same rule on diamond_crossing.yaml: "
                              f"**{verdict(c5('diamond_crossing'))}**; on diamond_literal.yaml: "
                              f"**{verdict(c5('diamond_literal'))}**.", "",
                              img("diamond_convergence_A2-A4.png", "diamond convergence"), ""]

    # -- claim 6: Fig. 6 fluctuations -------------------------------------------------------------
    L += ["## Claim 6: A2's and A4's velocities fluctuate when the moving obstacle is near, "
          "A3's do not (Fig. 6)", "",
          "> \"the velocity curves under algorithms A2 and A4 fluctuate when the dynamic obstacle "
          "moves near the UAV, and the velocity change under this algorithm [A4] is more severe "
          "than other algorithms [...] However, the velocity curve under the algorithm A3 does "
          "not show a certain degree of fluctuation\" (Fig. 6)", "",
          "This cannot be tested on diamond.yaml: there the moving sphere never comes within "
          "the encounter distance of a UAV (closest approach "
          + ", ".join(f"{a} {f(R('diamond', a).moving_clearance())} m" for a in ("A2", "A3", "A4"))
          + "), so no velocity curve can react to it. diamond_crossing.yaml differs from "
          "diamond.yaml only in the moving sphere's path, and the fields are zero beyond their "
          "range, so both runs of an algorithm are identical until the sphere comes near: the "
          "difference of their velocities is the sphere's effect.", "",
          "**Rule** (diamond_crossing.yaml against diamond.yaml, per algorithm): the *velocity "
          "change* is the largest `||v_crossing(t) - v_diamond(t)||` over the UAVs and the "
          "window from the first recorded time the moving sphere is within the encounter "
          f"distance of a UAV to {WINDOW_TAIL:g} s after the last. A2 and A4 fluctuate: change "
          f">= {FLUCTUATION:g} m/s (10 % of v_max); A3 does not: change < {FLUCTUATION:g} m/s; "
          "and A4's change is the largest of the three.", ""]
    rows = []
    for a in ("A2", "A3", "A4"):
        e = effects.get(a)
        rc = R("diamond_crossing", a)
        if e:
            rows.append([a, f"{e['window'][0]:.2f} - {e['window'][1]:.2f}", f"{e['before']:.3f}",
                         f"{e['peak']:.2f}", f"{e['time']:.2f}", f"UAV {e['uav']}",
                         f(rc.moving_clearance())])
        else:
            rows.append([a, "never near", "-", "-", "-", "-", f(rc.moving_clearance())])
    L += table(["algorithm", "window [s]", "change before the window [m/s]",
                "velocity change [m/s]", "at t [s]", "UAV", "min clearance moving [m]"],
               rows) + [""]
    pk = {a: (effects[a]["peak"] if effects.get(a) else None) for a in ("A2", "A3", "A4")}
    conds = [("A2's velocities fluctuate", None if pk["A2"] is None else pk["A2"] >= FLUCTUATION,
              f"{f(pk['A2'], 2, 'n/a')} m/s"),
             ("A4's velocities fluctuate", None if pk["A4"] is None else pk["A4"] >= FLUCTUATION,
              f"{f(pk['A4'], 2, 'n/a')} m/s"),
             ("A3's velocities do not", None if pk["A3"] is None else pk["A3"] < FLUCTUATION,
              f"{f(pk['A3'], 2, 'n/a')} m/s"),
             ("A4's change is the largest",
              None if None in pk.values() else pk["A4"] > max(pk["A2"], pk["A3"]),
              ", ".join(f"{a} {f(p, 2, 'n/a')}" for a, p in pk.items()))]
    v = verdict(conds)
    verdicts.append(("6", "Fig. 6: A2, A4 fluctuate near the moving obstacle, A3 does not", v))
    note = []
    if pk["A3"] is not None and pk["A3"] >= FLUCTUATION:
        smallest = None not in pk.values() and pk["A3"] < min(pk["A2"], pk["A4"])
        note.append(f"A3's velocities change by {pk['A3']:.2f} m/s because this A3 still "
                    "repels the moving sphere (claim 3)" + (
                        "; its change is the smallest of the three, consistent with a repulsive "
                        "gain that ignores the obstacle's speed." if smallest else "."))
    if None not in pk.values() and pk["A4"] <= max(pk["A2"], pk["A3"]):
        big = max(("A2", "A3"), key=lambda a: pk[a])
        note.append(f"{big}'s change ({pk[big]:.2f} m/s) exceeds A4's ({pk['A4']:.2f} m/s).")
    L += cond_lines(conds) + ["", f"**Verdict: {v}** (on diamond_crossing.yaml; not testable on "
                              "diamond.yaml). " + " ".join(note), "",
                              img("diamond_crossing_moving_obstacle_effect.png",
                                  "moving obstacle effect"), ""]
    for a in ("A2", "A3", "A4"):
        L += [img(fig_name("diamond_crossing", a, "fig6"), f"diamond_crossing {a} velocity"), ""]

    # -- summary, discussion, figure index --------------------------------------------------------
    L += ["## Verdicts", ""] + table(["claim", "what", "verdict"],
                                     [[n, w, f"**{v}**"] for n, w, v in verdicts]) + [""]
    L += ["## Discussion", ""]
    disc = os.path.join(ROOT, "docs", "reproduction_discussion.md")
    if os.path.isfile(disc):
        with open(disc) as fh:
            L += [fh.read().rstrip("\n"), ""]
    else:
        L += ["*(No discussion yet: it is read from `docs/reproduction_discussion.md`, which "
              "regeneration never overwrites.)*", ""]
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


def main(argv=None):
    doc_head, doc_rest = __doc__.split("\n\n", 1)
    ap = argparse.ArgumentParser(description=doc_head, epilog=doc_rest,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", metavar="PATH", help="iapf_sim binary (default: build/iapf_sim)")
    ap.add_argument("--docs", metavar="DIR", default=os.path.join(ROOT, "docs"),
                    help="where reproduction.md and figures/ go (default: docs/)")
    ap.add_argument("--runs", metavar="DIR", default=os.path.join(ROOT, "out", "reproduce"),
                    help="run directories (default: out/reproduce/)")
    args = ap.parse_args(argv)
    try:
        sim = compare.resolve_sim(args.sim)
    except compare.CompareError as e:
        print(f"reproduce: error: {e}", file=sys.stderr)
        return 2
    version = subprocess.run([sim, "--version"], stdout=subprocess.PIPE, text=True).stdout.strip()

    res = {}
    for sc, path in SCENARIOS:
        results = compare.run_all(os.path.join(ROOT, path), sim, os.path.join(args.runs, sc),
                                  compare.ALGORITHMS)
        for a, run_dir, summary, failure in results:
            if failure:
                print(f"reproduce: {sc} {a}: {failure}", file=sys.stderr)
                return 1
            res[(sc, a)] = Result(sc, a, run_dir, summary)

    fig_dir = os.path.join(args.docs, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    for old in glob.glob(os.path.join(fig_dir, "*.png")):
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
        effects = {a: moving_effect(res[("diamond", a)], res[("diamond_crossing", a)])
                   for a in ("A2", "A3", "A4")}
        convergence_figure(res, "diamond", os.path.join(fig_dir, "diamond_convergence_A2-A4.png"))
        moving_effect_figure(res, effects, os.path.join(
            fig_dir, "diamond_crossing_moving_obstacle_effect.png"))
    except plot_run.InputError as e:
        print(f"reproduce: error: {e}", file=sys.stderr)
        return 1
    figures = sorted(os.path.basename(p) for p in glob.glob(os.path.join(fig_dir, "*.png")))
    verdicts = write_report(res, effects, figures, args.docs, version)
    print(f"reproduce: wrote {os.path.relpath(os.path.join(args.docs, 'reproduction.md'))} and "
          f"{len(figures)} figures", file=sys.stderr)
    for n, w, v in verdicts:
        print(f"claim {n}: {v}: {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
