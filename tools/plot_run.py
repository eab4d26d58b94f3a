#!/usr/bin/env python3
"""Draw the paper's figures (§5.2, Fig. 4-6) and a metrics overview from one iapf_sim run.

    plot_run.py RUN_DIR [--out DIR] [--title T] [--prefix P] [--only fig4,fig5,fig6,metrics]
                [--format png|svg|pdf] [--dpi N]

Reads RUN_DIR/{trajectories,obstacles,metrics,pairs}.csv and RUN_DIR/summary.json (all written by
iapf_sim) and writes, into --out (default RUN_DIR):

  fig4_trajectories.png       3D trajectories with the obstacles to scale, and a top view
  fig5_relative_position.png  distance and height difference of every UAV pair vs t, expected dashed
  fig6_velocity.png           vx, vy, vz of every UAV vs t
  metrics.png                 formation / velocity error, separation, clearance, V(t)

each name preceded by --prefix (e.g. "diamond_A4_"). --format svg or pdf writes vector figures
(same names, .svg / .pdf; the 3D surfaces are vector polygons too); --dpi sets the PNG resolution
(default 100, i.e. 1600 px wide for fig4) and that of the few rasterised parts of a PDF/SVG.
Times in labels and legends are rounded to 0.1 s. Needs matplotlib (scripts/setup-python.sh makes
.venv/ with it). Headless: the Agg backend. Exit 0 when every figure was written, 2 on missing or
unreadable input (the message names the file).
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch
except ImportError as e:  # pragma: no cover - depends on the environment
    sys.exit(f"plot_run: {e}: run scripts/setup-python.sh and use the python it prints "
             f"(.venv/bin/python)")

FIGURES = ("fig4", "fig5", "fig6", "metrics")
FILE_NAMES = {"fig4": "fig4_trajectories.png", "fig5": "fig5_relative_position.png",
              "fig6": "fig6_velocity.png", "metrics": "metrics.png"}
FORMATS = ("png", "svg", "pdf")
DEFAULT_DPI = 100


def file_name(key, fmt="png"):
    """FILE_NAMES[key] with the extension of `fmt`."""
    return os.path.splitext(FILE_NAMES[key])[0] + "." + fmt


def fmt_time(t):
    """A time for a label or legend: rounded to 0.1 s (the summary's times have the step's
    digits, e.g. 75.15, and recorded times may carry float noise)."""
    return f"{t:.1f}"


# The columns each file must have (iapf_sim's run directory format, README.md).
COLUMNS = {
    "trajectories.csv": ["t", "uav", "x", "y", "z", "vx", "vy", "vz", "ux", "uy", "uz", "speed",
                         "dist_to_target", "barrier"],
    "obstacles.csv": ["t", "obstacle", "type", "x", "y", "z", "vx", "vy", "vz", "radius", "height"],
    "metrics.csv": ["t", "max_formation_error", "max_velocity_error", "min_separation",
                    "min_clearance", "lyapunov", "lyapunov_kinetic", "lyapunov_consensus",
                    "lyapunov_repulsive", "lyapunov_inter_uav"],
    "pairs.csv": ["t", "uav_a", "uav_b", "linked", "distance", "expected_distance",
                  "height_difference", "expected_height_difference", "formation_error",
                  "velocity_error"],
}
REQUIRED_FILES = ("trajectories.csv", "obstacles.csv", "metrics.csv", "pairs.csv", "summary.json")

UAV_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
               "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]
PAIR_COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d",
                "#666666", "#1f78b4", "#b2df8a"]
STATIC_COLOUR = "#7f8c9a"
MOVING_COLOUR = "#d62728"
NEAR_DISTANCE_DEFAULT = 20.0  # m: the shipped scenarios' repulsive range d_omax


class InputError(Exception):
    pass


def _float(s):
    return float(s) if s not in ("", None) else math.nan


def read_csv(path):
    name = os.path.basename(path)
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames or []
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from None
    missing = [c for c in COLUMNS.get(name, []) if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
    return rows


class Run:
    """Everything plot_run needs from one run directory, as numpy arrays."""

    def __init__(self, run_dir):
        self.dir = run_dir
        if not os.path.isdir(run_dir):
            raise InputError(f"{run_dir} is not a directory")
        missing = [f for f in REQUIRED_FILES if not os.path.isfile(os.path.join(run_dir, f))]
        if missing:
            raise InputError(
                f"{run_dir}: missing {', '.join(missing)} (written by iapf_sim: rebuild it and "
                f"run again if it is an old binary)")
        p = lambda f: os.path.join(run_dir, f)  # noqa: E731
        try:
            with open(p("summary.json")) as f:
                self.summary = json.load(f)
        except (OSError, ValueError) as e:
            raise InputError(f"cannot read {p('summary.json')}: {e}") from None

        self._load(read_csv(p("trajectories.csv")), read_csv(p("obstacles.csv")),
                   read_csv(p("metrics.csv")), read_csv(p("pairs.csv")),
                   p("trajectories.csv"))

    @classmethod
    def from_rows(cls, name, summary, trajectories, obstacles, metrics, pairs):
        """A run from its tables as rows (dicts of column -> value, numbers or CSV text), e.g.
        from the Python module: iapf.RunResult.table(...).to_dict("records")
        (tools/python_figures.py)."""
        run = cls.__new__(cls)
        run.dir = name
        run.summary = summary
        run._load(trajectories, obstacles, metrics, pairs, f"{name}: trajectories")
        return run

    def _load(self, rows, orows, mrows, prows, traj_name):
        if not rows:
            raise InputError(f"{traj_name} has no rows")
        self.traj = {}
        by_uav = {}
        for r in rows:
            by_uav.setdefault(int(r["uav"]), []).append(r)
        for uav, rs in sorted(by_uav.items()):
            self.traj[uav] = {k: np.array([_float(r[k]) for r in rs])
                              for k in ("t", "x", "y", "z", "vx", "vy", "vz", "dist_to_target")}
        self.uavs = sorted(self.traj)

        self.static, self.moving = [], {}
        counts = {}
        for r in orows:
            counts[r["obstacle"]] = counts.get(r["obstacle"], 0) + 1
        for r in orows:
            ob = {"obstacle": int(r["obstacle"]), "type": r["type"], "t": _float(r["t"]),
                  "c": (_float(r["x"]), _float(r["y"]), _float(r["z"])),
                  "v": (_float(r["vx"]), _float(r["vy"]), _float(r["vz"])),
                  "radius": _float(r["radius"]), "height": _float(r["height"])}
            if counts[r["obstacle"]] == 1:
                self.static.append(ob)
            else:
                self.moving.setdefault(ob["obstacle"], []).append(ob)
        for k in self.moving:
            self.moving[k].sort(key=lambda o: o["t"])

        self.metrics = {k: np.array([_float(r[k]) for r in mrows]) for k in COLUMNS["metrics.csv"]}

        self.pairs = {}
        for r in prows:
            key = (int(r["uav_a"]), int(r["uav_b"]))
            linked = str(r["linked"]).strip() in ("1", "true", "True")
            d = self.pairs.setdefault(key, {"linked": linked, "rows": []})
            d["rows"].append(r)
        for key, d in self.pairs.items():
            rs = d.pop("rows")
            for k in COLUMNS["pairs.csv"][4:]:
                d[k] = np.array([_float(r[k]) for r in rs])
            d["t"] = np.array([_float(r["t"]) for r in rs])

    # -- derived quantities -----------------------------------------------------------------
    def name(self):
        s = self.summary
        alg = s.get("algorithm") or "?"
        alg_name = s.get("algorithm_name")
        return f"{s.get('scenario') or os.path.basename(os.path.abspath(self.dir))}, " \
               f"{alg}" + (f" ({alg_name})" if alg_name else "")

    def uav_at(self, uav, t):
        tr = self.traj[uav]
        i = int(np.argmin(np.abs(tr["t"] - t)))
        return np.array([tr["x"][i], tr["y"][i], tr["z"][i]])

    def moving_track(self, k):
        obs = self.moving[k]
        return (np.array([o["t"] for o in obs]), np.array([o["c"] for o in obs]),
                np.array([o["v"] for o in obs]), obs[0])

    def moving_clearance(self, k):
        """Per recorded time of obstacle k: the smallest UAV-to-surface distance (spheres exact,
        other shapes by their bounding radius, which only matters for shading)."""
        t, c, _, ob = self.moving_track(k)
        best = np.full(len(t), np.inf)
        for uav in self.uavs:
            tr = self.traj[uav]
            pos = np.stack([np.interp(t, tr["t"], tr[a]) for a in "xyz"], axis=1)
            centre = c.copy()
            if ob["type"] == "cylinder" and math.isfinite(ob["height"]):
                centre[:, 2] += 0.5 * ob["height"]
            best = np.minimum(best, np.linalg.norm(pos - centre, axis=1) - ob["radius"])
        return t, best

    def near_distance(self):
        th = self.summary.get("thresholds") or {}
        for key in ("encounter_distance", "obstacle_encounter_distance", "near_distance",
                    "d_omax", "repulsive_range"):
            v = th.get(key)
            if isinstance(v, (int, float)) and v > 0:
                return float(v)
        return NEAR_DISTANCE_DEFAULT

    def moving_near_intervals(self):
        """[(t0, t1)] where some moving obstacle is within near_distance() of a UAV."""
        out = []
        d = self.near_distance()
        for k in sorted(self.moving):
            t, clear = self.moving_clearance(k)
            near = clear < d
            i = 0
            while i < len(t):
                if near[i]:
                    j = i
                    while j + 1 < len(t) and near[j + 1]:
                        j += 1
                    out.append((t[max(i - 1, 0)], t[min(j + 1, len(t) - 1)]))
                    i = j + 1
                else:
                    i += 1
        return out


# ---- geometry ---------------------------------------------------------------------------------

def sphere_mesh(c, r, n=24, dome=False):
    u = np.linspace(0, 2 * np.pi, n)
    v = np.linspace(0, np.pi / 2 if dome else np.pi, n // 2 + 1)
    x = c[0] + r * np.outer(np.cos(u), np.sin(v))
    y = c[1] + r * np.outer(np.sin(u), np.sin(v))
    z = c[2] + r * np.outer(np.ones_like(u), np.cos(v))
    return x, y, z


def cylinder_mesh(c, r, h, n=24):
    u = np.linspace(0, 2 * np.pi, n)
    z = np.array([c[2], c[2] + h])
    x = c[0] + r * np.outer(np.cos(u), np.ones(2))
    y = c[1] + r * np.outer(np.sin(u), np.ones(2))
    return x, y, np.outer(np.ones_like(u), z)


def draw_obstacle_3d(ax, ob, c, colour, alpha, n=24):
    r = ob["radius"]
    kw = dict(color=colour, alpha=alpha, linewidth=0, shade=True, antialiased=True)
    if ob["type"] == "sphere":
        ax.plot_surface(*sphere_mesh(c, r, n), **kw)
    elif ob["type"] == "hemisphere":
        ax.plot_surface(*sphere_mesh(c, r, n, dome=True), **kw)
    elif ob["type"] == "cylinder":
        h = ob["height"]
        ax.plot_surface(*cylinder_mesh(c, r, h, n), **kw)
        rr = np.linspace(0, r, 2)
        u = np.linspace(0, 2 * np.pi, n)
        ax.plot_surface(c[0] + np.outer(np.cos(u), rr), c[1] + np.outer(np.sin(u), rr),
                        np.full((n, 2), c[2] + h), **kw)
    else:
        raise InputError(f"obstacles.csv: unknown obstacle type {ob['type']!r}")


def obstacle_extent(ob, c):
    r = ob["radius"]
    top = c[2] + (ob["height"] if ob["type"] == "cylinder" else r)
    bottom = c[2] - r if ob["type"] == "sphere" else c[2]
    return (c[0] - r, c[0] + r), (c[1] - r, c[1] + r), (bottom, top)


# ---- figures ----------------------------------------------------------------------------------

def snapshot_times(run):
    """A few times at which to show the moving obstacles' bodies and the UAVs: spread over the
    obstacles' motion, one of them the closest approach to a UAV."""
    t_end = max(float(run.traj[u]["t"][-1]) for u in run.uavs)
    if not run.moving:
        return list(np.linspace(0, t_end, 4)[1:])
    starts, stops, closest = [], [], (math.inf, None)
    for k in sorted(run.moving):
        t, _, v, _ = run.moving_track(k)
        speed = np.linalg.norm(v, axis=1)
        moving = np.nonzero(speed > 1e-9)[0]
        if len(moving):
            starts.append(t[moving[0]])
            stops.append(t[min(moving[-1] + 1, len(t) - 1)])
        tc, clear = run.moving_clearance(k)
        i = int(np.argmin(clear))
        if clear[i] < closest[0]:
            closest = (clear[i], tc[i])
    t0 = min(starts) if starts else 0.0
    t1 = min(max(stops) if stops else t_end, t_end)
    times = list(np.linspace(t0, t1, 4))
    if closest[1] is not None:
        j = int(np.argmin([abs(x - closest[1]) for x in times]))
        times[j] = closest[1]
    # snap to recorded times, drop duplicates
    rec = run.traj[run.uavs[0]]["t"]
    out = sorted({float(rec[int(np.argmin(np.abs(rec - x)))]) for x in times})
    return out


def fig4(run, title, path, dpi=DEFAULT_DPI):
    fig = plt.figure(figsize=(16, 8.2))
    ax = fig.add_axes([-0.03, 0.06, 0.64, 0.9], projection="3d")
    ax2 = fig.add_axes([0.60, 0.14, 0.37, 0.74])

    lo = np.array([np.inf] * 3)
    hi = -lo
    for uav in run.uavs:
        tr = run.traj[uav]
        pts = np.stack([tr["x"], tr["y"], tr["z"]], axis=1)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if len(pts):
            lo, hi = np.minimum(lo, pts.min(0)), np.maximum(hi, pts.max(0))

    # static obstacles
    for ob in run.static:
        draw_obstacle_3d(ax, ob, ob["c"], STATIC_COLOUR, 0.35)
        ex = obstacle_extent(ob, ob["c"])
        lo = np.minimum(lo, [e[0] for e in ex])
        hi = np.maximum(hi, [e[1] for e in ex])
        ax2.add_patch(Circle(ob["c"][:2], ob["radius"], facecolor=STATIC_COLOUR, alpha=0.35,
                             edgecolor="#4a5561", lw=1))
    footprints = {}
    for ob in run.static:  # stacked obstacles (same x, y) share one label
        footprints.setdefault((round(ob["c"][0], 1), round(ob["c"][1], 1)), []).append(
            str(ob["obstacle"]))
    for xy, names in footprints.items():
        ax2.annotate("/".join(names), xy, ha="center", va="center", fontsize=9,
                     color="#1f2933", fontweight="bold")

    snaps = snapshot_times(run)
    snap_alpha = np.linspace(0.25, 0.6, max(len(snaps), 1))
    # moving obstacles: path, body at the snapshot times
    for k in sorted(run.moving):
        t, c, _, ob = run.moving_track(k)
        ax.plot(c[:, 0], c[:, 1], c[:, 2], color=MOVING_COLOUR, lw=2, ls="--")
        ax2.plot(c[:, 0], c[:, 1], color=MOVING_COLOUR, lw=2, ls="--")
        ax2.annotate("", xy=c[-1, :2], xytext=c[max(len(c) - 4, 0), :2],
                     arrowprops=dict(arrowstyle="-|>", color=MOVING_COLOUR, lw=2))
        for s, a in zip(snaps, snap_alpha):
            i = int(np.argmin(np.abs(t - s)))
            draw_obstacle_3d(ax, ob, c[i], MOVING_COLOUR, a, n=16)
            ax2.add_patch(Circle(c[i, :2], ob["radius"], facecolor=MOVING_COLOUR, alpha=a * 0.6,
                                 edgecolor=MOVING_COLOUR, lw=1))
            ax2.annotate(f"t={fmt_time(s)} s", c[i, :2] + ob["radius"] * 0.75, fontsize=8,
                         color=MOVING_COLOUR)
            ex = obstacle_extent(ob, c[i])
            lo = np.minimum(lo, [e[0] for e in ex])
            hi = np.maximum(hi, [e[1] for e in ex])
        ax2.annotate(f"{k} (moving)", c[0, :2], xytext=(4, -12), textcoords="offset points",
                     fontsize=9, color=MOVING_COLOUR, fontweight="bold")

    # trajectories, starts, targets
    for i, uav in enumerate(run.uavs):
        tr = run.traj[uav]
        col = UAV_COLOURS[(uav - 1) % len(UAV_COLOURS)]
        ax.plot(tr["x"], tr["y"], tr["z"], color=col, lw=1.8, label=f"UAV {uav}")
        # top view: earlier UAVs wider, so that one flying right above another stays visible
        ax2.plot(tr["x"], tr["y"], color=col, lw=overlap_width(i, len(run.uavs)))
        ax.scatter(tr["x"][0], tr["y"][0], tr["z"][0], color=col, marker="o", s=40,
                   edgecolor="k", depthshade=False)
        ax2.plot(tr["x"][0], tr["y"][0], "o", color=col, mec="k", ms=6)
    targets = target_positions(run)
    for uav, tgt in targets.items():
        col = UAV_COLOURS[(uav - 1) % len(UAV_COLOURS)]
        ax.scatter(*tgt, color=col, marker="*", s=160, edgecolor="k", depthshade=False)
        ax2.plot(tgt[0], tgt[1], "*", color=col, mec="k", ms=12)
        lo, hi = np.minimum(lo, tgt), np.maximum(hi, tgt)

    # UAVs (and their formation links) at the snapshot times
    links = [k for k, d in run.pairs.items() if d["linked"]]
    for s in snaps:
        pos = {u: run.uav_at(u, s) for u in run.uavs}
        for a, b in links:
            seg = np.stack([pos[a], pos[b]])
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="k", lw=0.8, alpha=0.7)
            ax2.plot(seg[:, 0], seg[:, 1], color="k", lw=0.6, alpha=0.6)
        for u, p in pos.items():
            col = UAV_COLOURS[(u - 1) % len(UAV_COLOURS)]
            ax.scatter(*p, color=col, marker="D", s=22, edgecolor="k", linewidth=0.5,
                       depthshade=False)
            ax2.plot(p[0], p[1], "D", color=col, mec="k", mew=0.5, ms=4)
        if run.moving:
            top = max(pos.values(), key=lambda q: q[2])
            ax.text(top[0], top[1], top[2] + 8, f"t={fmt_time(s)} s", fontsize=7)

    # equal scale on all axes
    lo = np.floor(np.minimum(lo, [np.inf, np.inf, 0.0]) / 10) * 10
    hi = np.ceil(hi / 10) * 10
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo), zoom=0.98)
    ax.view_init(elev=28, azim=-125)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel("z [m]", rotation=90)
    ax.text2D(0.08, 0.9, "3D view, equal scale on all axes", transform=ax.transAxes, fontsize=11)

    ax2.set_xlim(lo[0] - 5, hi[0] + 5)
    ax2.set_ylim(lo[1] - 5, hi[1] + 5)
    ax2.set_aspect("equal")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.grid(True, alpha=0.3)
    ax2.set_title("top view (numbers: obstacle index)", fontsize=11)

    handles = [Line2D([], [], color=UAV_COLOURS[(u - 1) % len(UAV_COLOURS)], lw=2,
                      label=f"UAV {u}") for u in run.uavs]
    handles += [Line2D([], [], ls="", marker="o", color="w", mec="k", label="start"),
                Line2D([], [], ls="", marker="*", color="w", mec="k", ms=12, label="target"),
                Line2D([], [], ls="", marker="D", color="w", mec="k", ms=5,
                       label="UAVs at " + ", ".join(fmt_time(s) for s in snaps) + " s"),
                Patch(facecolor=STATIC_COLOUR, alpha=0.5, label="static obstacle")]
    if run.moving:
        handles += [Patch(facecolor=MOVING_COLOUR, alpha=0.5, label="moving obstacle at the same times"),
                    Line2D([], [], color=MOVING_COLOUR, ls="--", lw=2, label="moving obstacle path")]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=9,
               frameon=False)
    fig.suptitle(f"{title}: formation trajectories (cf. paper Fig. 4)", fontsize=13)
    save(fig, path, dpi)


def overlap_width(i, n, thin=1.2, step=0.7):
    """Line width of the i-th of n curves drawn in order: decreasing, so that curves lying on top
    of each other all show."""
    return thin + step * (n - 1 - i)


def target_positions(run):
    """{uav: target xyz}. The run directory does not store the targets, but trajectories.csv has
    dist_to_target at every row: the target is the point at those distances from the recorded
    positions (trilateration, exact up to the CSV's rounding). Where the trajectory is planar or
    straight the mirror images fit as well; the one nearest the last position is taken (a UAV
    heads for its target). A UAV whose fit leaves more than 1 m of residual gets no marker."""
    out = {}
    for u in run.summary.get("uavs") or []:  # a summary.json that lists targets wins
        t = u.get("target")
        if isinstance(t, list) and len(t) == 3 and u.get("id") in run.traj:
            out[u["id"]] = np.array(t, dtype=float)
    for uav in run.uavs:
        if uav in out:
            continue
        tr = run.traj[uav]
        P = np.stack([tr["x"], tr["y"], tr["z"]], axis=1)
        d = tr["dist_to_target"]
        ok = np.all(np.isfinite(P), axis=1) & np.isfinite(d)
        P, d = P[ok], d[ok]
        if len(P) < 2:
            continue
        mean = P.mean(axis=0)
        _, sv, vt = np.linalg.svd(P - mean)
        # rank of the trajectory: directions with under 1 mm rms spread count as flat
        r = int(np.sum(sv > 1e-3 * math.sqrt(len(P))))
        B, N = vt[:r].T, vt[r:].T
        # |P_i - T|^2 - |P_0 - T|^2 = d_i^2 - d_0^2 is linear in T and blind to N.
        A = 2.0 * (P[1:] - P[0]) @ B
        b = (np.sum(P[1:] ** 2, axis=1) - np.sum(P[0] ** 2) - d[1:] ** 2 + d[0] ** 2
             - 2.0 * (P[1:] - P[0]) @ mean)
        y = np.linalg.lstsq(A, b, rcond=None)[0] if r else np.zeros(0)
        T = mean + B @ y
        if N.shape[1]:
            h2 = d[0] ** 2 - np.sum((P[0] - T) ** 2)
            h = math.sqrt(h2) if h2 > 0 else 0.0
            toward = N.T @ (P[-1] - T)
            n = np.linalg.norm(toward)
            dirn = toward / n if n > 1e-9 else np.eye(N.shape[1])[0]
            T = T + h * (N @ dirn)
        if np.max(np.abs(np.linalg.norm(P - T, axis=1) - d)) < 1.0:
            out[uav] = T
    return out


def time_markers(ax, run, which, label=True):
    """Vertical lines at the summary's key times."""
    s = run.summary
    items = []
    if "encounter" in which and isinstance(s.get("last_obstacle_encounter"), (int, float)):
        items.append((s["last_obstacle_encounter"], "#555555", ":", "last obstacle encounter"))
    fr = s.get("formation_recovery") or {}
    if "recovery" in which and isinstance(fr.get("time"), (int, float)):
        items.append((fr["time"], "tab:green", "-.", "formation recovered"))
    if "consensus" in which and isinstance(s.get("velocity_consensus_time"), (int, float)):
        items.append((s["velocity_consensus_time"], "tab:purple", "-.", "velocity consensus"))
    for t, col, ls, lab in items:
        ax.axvline(t, color=col, ls=ls, lw=1.3,
                   label=f"{lab} ({fmt_time(t)} s)" if label else None)


def shade_moving(ax, run, label=True):
    first = True
    for t0, t1 in run.moving_near_intervals():
        ax.axvspan(t0, t1, color=MOVING_COLOUR, alpha=0.12, lw=0,
                   label=(f"moving obstacle within {run.near_distance():g} m of a UAV"
                          if first and label else None))
        first = False


def fig5(run, title, path, dpi=DEFAULT_DPI):
    fig, axes = plt.subplots(2, 1, figsize=(12, 8.5), sharex=True)
    for panel, (ax, key, ekey, ylabel) in enumerate(zip(
            axes, ("distance", "height_difference"),
            ("expected_distance", "expected_height_difference"),
            ("relative distance $\\|x_i - x_j\\|$ [m]", "relative height $z_i - z_j$ [m]"))):
        expected = {}
        pairs = sorted(run.pairs.items(), key=lambda kv: (not kv[1]["linked"], kv[0]))
        n_linked = sum(1 for _, d in pairs if d["linked"])
        for n, ((a, b), d) in enumerate(pairs):
            col = PAIR_COLOURS[n % len(PAIR_COLOURS)]
            lab = f"UAV {a}-{b}" + ("" if d["linked"] else " (not linked)")
            # linked pairs wider, decreasing: pairs that coincide by symmetry all show
            ax.plot(d["t"], d[key], color=col,
                    lw=overlap_width(n, n_linked, 1.3, 0.6) if d["linked"] else 1.0,
                    ls="-" if d["linked"] else (0, (4, 1.5)), alpha=1.0 if d["linked"] else 0.85,
                    label=lab)
            e = float(np.nanmedian(d[ekey]))
            expected.setdefault(round(e, 3), []).append(f"{a}-{b}")
        for e, names in sorted(expected.items()):
            ax.axhline(e, color="k", ls="--", lw=1.0, alpha=0.75)
            ax.annotate(f"expected {e:.1f} m ({', '.join(names)})", (1.0, e),
                        xycoords=("axes fraction", "data"), xytext=(-4, 3),
                        textcoords="offset points", ha="right", va="bottom", fontsize=8)
        shade_moving(ax, run, label=(panel == 0))
        time_markers(ax, run, ("encounter", "recovery"), label=(panel == 0))
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(Line2D([], [], color="k", ls="--", lw=1))
    labels.append("expected (Eq. 43 offsets)")
    axes[0].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    axes[1].set_xlabel("t [s]")
    fig.suptitle(f"{title}: relative position of the UAV pairs (cf. paper Fig. 5)", fontsize=13)
    fig.tight_layout()
    save(fig, path, dpi)


def fig6(run, title, path, dpi=DEFAULT_DPI):
    fig, axes = plt.subplots(3, 1, figsize=(12, 9.5), sharex=True)
    for panel, (ax, comp) in enumerate(zip(axes, ("vx", "vy", "vz"))):
        for i, uav in enumerate(run.uavs):
            tr = run.traj[uav]
            ax.plot(tr["t"], tr[comp], color=UAV_COLOURS[(uav - 1) % len(UAV_COLOURS)],
                    lw=overlap_width(i, len(run.uavs), 1.1, 0.6), label=f"UAV {uav}")
        shade_moving(ax, run, label=(panel == 0))
        time_markers(ax, run, ("encounter", "consensus"), label=(panel == 0))
        ax.set_ylabel(f"${comp[0]}_{comp[1]}$ [m/s]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{title}: velocity components (cf. paper Fig. 6)", fontsize=13)
    fig.tight_layout()
    save(fig, path, dpi)


def fig_metrics(run, title, path, dpi=DEFAULT_DPI):
    m = run.metrics
    t = m["t"]
    fig, axes = plt.subplots(5, 1, figsize=(12, 13), sharex=True)
    th = run.summary.get("thresholds") or {}

    def threshold_line(ax, keys, label):
        for k in keys:
            v = th.get(k)
            if isinstance(v, (int, float)) and math.isfinite(v):
                ax.axhline(v, color="k", ls="--", lw=1, label=f"{label} ({v:g})")
                return

    def positive(y):  # for log axes: zeros and non-finite values are gaps
        y = y.copy()
        y[~(np.isfinite(y) & (y > 0))] = np.nan
        return y

    ax = axes[0]
    ax.plot(t, positive(m["max_formation_error"]), color="tab:blue", lw=1.5,
            label="max over linked pairs")
    threshold_line(ax, ("formation_tolerance", "formation_error"), "formation tolerance")
    time_markers(ax, run, ("encounter", "recovery"))
    ax.set_yscale("log")
    ax.set_ylabel("formation error (log)\n$\\|\\hat x_i - \\hat x_j\\|$ [m]")

    ax = axes[1]
    ax.plot(t, positive(m["max_velocity_error"]), color="tab:purple", lw=1.5,
            label="max over linked pairs")
    threshold_line(ax, ("velocity_tolerance", "velocity_error"), "velocity tolerance")
    time_markers(ax, run, ("consensus",))
    ax.set_yscale("log")
    ax.set_ylabel("velocity error (log)\n$\\|\\hat v_i - \\hat v_j\\|$ [m/s]")

    ax = axes[2]
    ax.plot(t, m["min_separation"], color="tab:orange", lw=1.5, label="closest UAV pair")
    threshold_line(ax, ("uav_separation", "safety_distance", "separation"), "safety separation")
    ax.set_ylabel("min separation [m]")

    ax = axes[3]
    ax.plot(t, m["min_clearance"], color="tab:brown", lw=1.5, label="closest UAV-obstacle")
    shade_moving(ax, run)
    clearance_axis(ax, m["min_clearance"], "min clearance [m]")

    ax = axes[4]
    comps = [("lyapunov", "V total", "k", 2.0), ("lyapunov_kinetic", "kinetic", "tab:blue", 1.1),
             ("lyapunov_consensus", "consensus", "tab:green", 1.1),
             ("lyapunov_repulsive", "repulsive", "tab:red", 1.1),
             ("lyapunov_inter_uav", "inter-UAV", "tab:orange", 1.1)]
    inf_t = t[np.isinf(m["lyapunov"])]
    for key, lab, col, lw in comps:
        y = m[key].copy()
        ok = np.isfinite(y) & (y > 0)
        if not ok.any():
            continue
        y[~ok] = np.nan
        ax.plot(t, y, color=col, lw=lw, label=lab)
    if len(inf_t):
        for x in inf_t:
            ax.axvline(x, color="tab:red", alpha=0.25, lw=0.8)
        ax.plot([], [], color="tab:red", alpha=0.5, label=f"V = +inf ({len(inf_t)} rows)")
    ax.set_yscale("log")
    ax.set_ylabel("Lyapunov V(t) (Eq. 38)\n(log, positive values)")
    ax.set_xlabel("t [s]")

    for ax in axes:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    fig.suptitle(f"{title}: run metrics", fontsize=13)
    fig.tight_layout()
    save(fig, path, dpi)


def clearance_axis(ax, y, label):
    """Log axis when every clearance is positive, else symlog (linear within 1 m of 0)."""
    finite = y[np.isfinite(y)]
    if len(finite) and finite.min() > 0:
        ax.set_yscale("log")
        ax.set_ylabel(label + "\n(log)")
    else:
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylabel(label + "\n(linear within 1 m of 0)")
        ax.axhline(0, color="k", lw=1, label="surface (inside below 0)")


# Metadata that would make the bytes depend on the date or the matplotlib version, per format.
_NO_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None},
                "pdf": {"Creator": None, "Producer": None, "CreationDate": None}}


def save(fig, path, dpi=DEFAULT_DPI):
    """Writes fig in the format of path's extension (png, svg or pdf). The same input gives the
    same bytes whatever the date or the patch version (no date or software metadata; fixed SVG
    ids)."""
    fmt = os.path.splitext(path)[1].lstrip(".").lower() or "png"
    with plt.rc_context({"svg.hashsalt": "iapf", "pdf.compression": 6}):
        fig.savefig(path, dpi=dpi, format=fmt, metadata=_NO_METADATA.get(fmt))
    plt.close(fig)


DRAW = {"fig4": fig4, "fig5": fig5, "fig6": fig6, "metrics": fig_metrics}


def plot(run_dir, out_dir=None, title=None, prefix="", only=FIGURES, fmt="png", dpi=DEFAULT_DPI):
    """Writes the figures in `only` as `fmt` (png, svg, pdf); returns their paths. Raises
    InputError on bad input."""
    if fmt not in FORMATS:
        raise InputError(f"unknown format {fmt!r}; choose from {', '.join(FORMATS)}")
    run = Run(run_dir)
    out_dir = out_dir or run_dir
    os.makedirs(out_dir, exist_ok=True)
    title = title or run.name()
    paths = []
    with plt.rc_context({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10}):
        for key in only:
            path = os.path.join(out_dir, prefix + file_name(key, fmt))
            DRAW[key](run, title, path, dpi)
            paths.append(path)
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("run_dir", metavar="RUN_DIR", help="directory written by iapf_sim --out")
    ap.add_argument("--out", metavar="DIR", help="where to write the figures (default: RUN_DIR)")
    ap.add_argument("--title", metavar="T", help="figure title (default: scenario, algorithm)")
    ap.add_argument("--prefix", default="", metavar="P", help="prefix of every file name")
    ap.add_argument("--only", default=",".join(FIGURES), metavar="LIST",
                    help=f"comma-separated subset of {','.join(FIGURES)} (default: all)")
    ap.add_argument("--format", default="png", choices=FORMATS,
                    help="png (default), or svg / pdf for vector figures")
    ap.add_argument("--dpi", type=float, default=DEFAULT_DPI, metavar="N",
                    help=f"resolution of PNGs (and of rasterised parts of SVG/PDF), "
                         f"default {DEFAULT_DPI}")
    args = ap.parse_args(argv)
    if not (math.isfinite(args.dpi) and 10 <= args.dpi <= 1200):
        ap.error(f"--dpi: {args.dpi:g} is not between 10 and 1200")
    only = [s.strip() for s in args.only.split(",") if s.strip()]
    bad = [s for s in only if s not in FIGURES]
    if bad:
        ap.error(f"--only: unknown figure(s) {', '.join(bad)}; choose from {', '.join(FIGURES)}")
    try:
        paths = plot(args.run_dir, args.out, args.title, args.prefix, only, args.format,
                     args.dpi)
    except InputError as e:
        print(f"plot_run: error: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
