#!/usr/bin/env python3
"""Interactive 3D replay of one iapf_sim run: one self-contained HTML file for any browser.

    replay.py RUN_DIR [--out FILE.html] [--scenario FILE.yaml] [--max-frames N]
              [--trail-points N] [--tail S] [--tail-points N] [--segments N] [--title T]

Reads RUN_DIR/{trajectories,obstacles,metrics,pairs}.csv and RUN_DIR/summary.json (written by
iapf_sim) and writes --out (default RUN_DIR/replay.html): plotly.js and every number are inside
the file, so it opens offline, from a file:// URL, and needs nothing else.

What it shows (docs/replay.md):
  3D view   equal scale on all axes. Obstacles as meshes to scale: spheres, vertical cylinders
            standing on their base, hemispheres as domes on the ground; moving ones move, their
            path dashed. Each UAV's whole path (faint), its last --tail seconds (bright), its
            position, start (o) and target (diamond: from --scenario, else trilaterated from
            dist_to_target); the communication links at the current time (black lines, from
            pairs.csv's linked rows, else from the graph of --scenario); stagnation points (x)
  right     formation error, minimum separation and minimum clearance against t (metrics.csv),
            a cursor at the current time and the current values in the titles
  bottom    timeline of summary.json's events (obstacle encounters and closest approaches,
            formation recovery, velocity consensus, arrivals, stagnation, collisions, minimum
            separation / clearance), the time slider, play at 1x-50x (simulated s per s), pause

Size and decimation: plotly.js is ~4.8 MB. The animation has at most --max-frames frames
(default 200) at recorded times spread evenly over the run, the first and last included; a frame
holds only what moves: each UAV's bright tail (at most --tail-points, default 20, over the last
--tail s, default 15) and position, the links, the moving obstacles' meshes, the cursors. The
faint whole paths have at most --trail-points points per UAV (default 400). A point costs 16
bytes (base64 float32): a frame is ~16 B x (UAVs x (tail points + 2) + 3 x links + moving
obstacle vertices) + ~1.5 kB. Measured: the diamond 6.1 MB (166 frames), 25 UAVs for 300 s
9.5 MB (200 frames). The slider and the play buttons step through the frames; hover and the
metric curves use every recorded row.

URL parameters (after '#'): #t=SECONDS shows the frame nearest that time, #frame=K the K-th
frame (0-based). The <body> element's data-replay-frame and data-replay-time attributes tell
which frame is shown (set once it is drawn).
Clicking on the timeline or a metric plot jumps to the nearest frame.

Needs plotly and numpy (scripts/setup-python.sh puts them in .venv/), and PyYAML only with
--scenario. Exit 0 when the file was written, 2 on missing or unreadable input (the message
names the file).
"""
import argparse
import base64
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
try:
    import numpy as np
    import plotly
    import plotly.graph_objects as go
    import plotly.io as pio
    import plot_run  # the run directory reader shared with the static figures
    from plot_run import InputError, Run
except ImportError as e:  # pragma: no cover - depends on the environment
    sys.exit(f"replay: {e}: run scripts/setup-python.sh and use the python it prints "
             f"(.venv/bin/python)")

MAX_FRAMES = 200
TRAIL_POINTS = 400
TAIL_SECONDS = 15.0
TAIL_POINTS = 20
SEGMENTS = 32
SPEEDS = (1, 5, 20, 50)          # simulated seconds per second of the play buttons
MIN_FRAME_MS = 20

# Colours: the UAVs as in plot_run's figures; the obstacles in hues no UAV colour uses, so that
# they stay recognisable (and testable) under the 3D shading.
UAV_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
               "#7f7f7f", "#bcbd22", "#17becf"]
STATIC_COLOUR = "#7a8aa6"       # slate: hue 218 deg, low saturation
MOVING_COLOUR = "#5940c0"       # indigo: hue 252 deg
LINK_COLOUR = "#222222"
EVENT_COLOURS = {"obstacle": "#b15928", "formation": "#1a9850", "consensus": "#7b3294",
                 "arrival": "#2166ac", "stagnation": "#d7191c", "collision": "#d7191c",
                 "closest": "#636363"}
PANEL_BG = "#fbfbfb"


# ---- geometry ---------------------------------------------------------------------------------

def grid_mesh(X, Y, Z):
    """Vertices and triangles of a parametric (u, v) grid of points."""
    nu, nv = X.shape
    verts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    idx = np.arange(nu * nv).reshape(nu, nv)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return verts, tris


def merge(*meshes):
    verts, tris, n = [], [], 0
    for v, t in meshes:
        verts.append(v)
        tris.append(t + n)
        n += len(v)
    return np.concatenate(verts), np.concatenate(tris)


def disc(cx, cy, z, r, u):
    rr = np.array([0.0, r])
    return grid_mesh(cx + np.outer(np.cos(u), rr), cy + np.outer(np.sin(u), rr),
                     np.full((len(u), 2), z))


def obstacle_mesh(kind, radius, height, n=SEGMENTS):
    """Mesh of one obstacle around its reference point (0, 0, 0), to scale: a sphere centred
    there, a vertical cylinder standing on it (its base centre) up to `height`, a hemisphere
    (dome) whose flat side lies on it."""
    u = np.linspace(0.0, 2.0 * np.pi, n + 1)
    r = radius
    if kind in ("sphere", "hemisphere"):
        rings = n // 2 if kind == "sphere" else n // 4
        v = np.linspace(0.0, np.pi if kind == "sphere" else np.pi / 2, rings + 1)
        shell = grid_mesh(r * np.outer(np.cos(u), np.sin(v)), r * np.outer(np.sin(u), np.sin(v)),
                          r * np.outer(np.ones_like(u), np.cos(v)))
        return shell if kind == "sphere" else merge(shell, disc(0, 0, 0, r, u))
    if kind == "cylinder":
        h = height
        side = grid_mesh(r * np.outer(np.cos(u), [1, 1]), r * np.outer(np.sin(u), [1, 1]),
                         np.outer(np.ones_like(u), [0.0, h]))
        return merge(side, disc(0, 0, 0, r, u), disc(0, 0, h, r, u))
    raise InputError(f"obstacles.csv: unknown obstacle type {kind!r}")


def mesh_trace(V, T, colour, opacity, **kw):
    """A Mesh3d of vertices V (n x 3) and triangles T (m x 3), softly lit."""
    T = np.asarray(T, dtype=np.int32)
    return go.Mesh3d(x=f32(V[:, 0]), y=f32(V[:, 1]), z=f32(V[:, 2]), i=T[:, 0], j=T[:, 1],
                     k=T[:, 2], color=colour, opacity=opacity, flatshading=False,
                     lighting=dict(ambient=0.65, diffuse=0.6, specular=0.05, roughness=0.9), **kw)


def obstacle_extent(ob, c):
    ex = plot_run.obstacle_extent(ob, c)
    return np.array([e[0] for e in ex]), np.array([e[1] for e in ex])


def f32(a):
    """Arrays go into the file as base64 float32 (plotly.js typed arrays, which plotly.py makes
    of numpy arrays): about 5.3 bytes a number; float32 keeps 0.1 mm at 1 km. NaN is a gap."""
    return np.asarray(a, dtype=np.float32)


def typed(a):
    """The typed-array form plotly.py gives a numpy array ({"dtype", "bdata"}), for the frames,
    which are written as plain dicts."""
    a = np.ascontiguousarray(a, dtype=np.float32)
    return {"dtype": "f4", "bdata": base64.b64encode(a.tobytes()).decode("ascii")}


def xyz(P, kind):
    P = np.asarray(P, dtype=float).reshape(-1, 3)
    return {"type": kind, "x": typed(P[:, 0]), "y": typed(P[:, 1]), "z": typed(P[:, 2])}


# ---- inputs -----------------------------------------------------------------------------------

def finite_or_none(v):
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def fmt_t(t):
    return f"{t:.1f} s"


def fmt_m(v, unit="m"):
    return "n/a" if v is None or not math.isfinite(v) else f"{v:.2f} {unit}"


def scenario_graph(path):
    """(links, targets) from a scenario file: links {(a, b)} with a < b, 1-based, where a_ab > 0
    or a_ba > 0 (the definition of pairs.csv's `linked`); targets {id: xyz}."""
    try:
        import yaml
    except ImportError:
        raise InputError("--scenario needs PyYAML (scripts/setup-python.sh installs it)") from None
    try:
        with open(path) as fh:
            doc = yaml.safe_load(fh)
    except (OSError, yaml.YAMLError) as e:
        raise InputError(f"cannot read {path}: {e}") from None
    if not isinstance(doc, dict):
        raise InputError(f"{path}: not a scenario (no mapping at the top)")
    uavs = doc.get("uavs") or []
    targets = {}
    for k, u in enumerate(uavs):
        if isinstance(u, dict) and isinstance(u.get("target"), list) and len(u["target"]) == 3:
            targets[int(u.get("id", k + 1))] = np.array(u["target"], dtype=float)
    graph = doc.get("graph") or {}
    links = set()
    if isinstance(graph.get("adjacency"), list):
        for i, row in enumerate(graph["adjacency"]):
            for j, w in enumerate(row or []):
                if i != j and isinstance(w, (int, float)) and w > 0:
                    links.add((min(i, j) + 1, max(i, j) + 1))
    for e in graph.get("edges") or []:
        if isinstance(e, list) and len(e) >= 2 and (len(e) < 3 or e[2] > 0):
            a, b = int(e[0]), int(e[1])
            links.add((min(a, b), max(a, b)))
    return links, targets


def place_labels(events, t0, t1, width_px=1250.0, char_px=6.0, gap_px=9.0):
    """Text and side ("middle right" / "middle left") of each event's label on the timeline, so
    that labels on one row neither overlap each other nor the markers: right of the marker if
    there is room, else left, else no label (the hover still tells); placed by priority, then
    time. Widths are estimated from the character count on a timeline of ~width_px pixels."""
    per_px = (t1 - t0) / width_px if t1 > t0 else 1.0
    taken = {}   # row -> [(a, b)] intervals in seconds
    for t, row, *_ in events:
        taken.setdefault(row, []).append((t - gap_px * per_px, t + gap_px * per_px))
    texts, sides = [""] * len(events), ["middle right"] * len(events)
    for n in sorted(range(len(events)), key=lambda n: (events[n][6], events[n][0])):
        t, row, _, _, label, _, _ = events[n]
        side = "middle right"
        if label:
            w = (len(label) * char_px + gap_px) * per_px
            for cand, a, b in (("middle right", t + gap_px * per_px, t + gap_px * per_px + w),
                               ("middle left", t - gap_px * per_px - w, t - gap_px * per_px)):
                if a >= t0 - 0.02 * (t1 - t0) and b <= t1 + 0.02 * (t1 - t0) and not any(
                        a < y and x < b for x, y in taken[row]):
                    side = cand
                    taken[row].append((a, b))
                    break
            else:
                label = ""
        texts[n], sides[n] = label, side
    return texts, sides


def frame_indices(n, max_frames):
    if n <= max_frames:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, max_frames)).astype(int))


def subsample(n, k):
    """At most k indices of 0..n-1, evenly spread, the first and the last included."""
    return frame_indices(n, max(k, 2))


class Replay:
    def __init__(self, run, args):
        self.run, self.args = run, args
        s = run.summary
        self.uavs = run.uavs
        t0 = run.traj[self.uavs[0]]["t"]
        self.t = t0
        # positions on the common recorded times (rows of every UAV share them)
        self.pos = {}
        for u in self.uavs:
            tr = run.traj[u]
            P = np.stack([tr["x"], tr["y"], tr["z"]], axis=1)
            if len(tr["t"]) != len(t0) or np.any(tr["t"] != t0):
                P = np.stack([np.interp(t0, tr["t"], P[:, a]) for a in range(3)], axis=1)
            self.pos[u] = P
        self.frames = frame_indices(len(t0), args.max_frames)
        self.ft = t0[self.frames]

        self.links = sorted(k for k, d in run.pairs.items() if d["linked"])
        self.links_from = "pairs.csv (linked rows)"
        self.targets = {}
        if args.scenario:
            links, self.targets = scenario_graph(args.scenario)
            if not self.links:
                self.links = sorted(e for e in links if e[0] in self.pos and e[1] in self.pos)
                self.links_from = f"the graph of {os.path.basename(args.scenario)}"
        if not self.links:
            self.links_from = ("none: pairs.csv has no linked rows (run with --pairs all, linked "
                               "or auto) and no --scenario was given")
        for u, tgt in plot_run.target_positions(run).items():
            self.targets.setdefault(u, tgt)

        th = s.get("thresholds") or {}
        self.enc = finite_or_none(th.get("encounter_distance")) or run.near_distance()
        self.tol = finite_or_none(th.get("formation_tolerance"))
        self.safety = finite_or_none(th.get("safety_distance"))
        self.colour = {u: UAV_COLOURS[(u - 1) % len(UAV_COLOURS)] for u in self.uavs}

        # moving obstacles: centres on the common times
        self.moving = {}
        for k in sorted(run.moving):
            tk, c, _, ob = run.moving_track(k)
            C = np.stack([np.interp(t0, tk, c[:, a]) for a in range(3)], axis=1)
            self.moving[k] = (ob, C)

        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for P in self.pos.values():
            ok = P[np.all(np.isfinite(P), axis=1)]
            if len(ok):
                lo, hi = np.minimum(lo, ok.min(0)), np.maximum(hi, ok.max(0))
        for ob in run.static:
            a, b = obstacle_extent(ob, ob["c"])
            lo, hi = np.minimum(lo, a), np.maximum(hi, b)
        for ob, C in self.moving.values():
            for c in (C.min(0), C.max(0)):
                a, b = obstacle_extent(ob, c)
                lo, hi = np.minimum(lo, a), np.maximum(hi, b)
        for tgt in self.targets.values():
            lo, hi = np.minimum(lo, tgt), np.maximum(hi, tgt)
        if not np.all(np.isfinite(lo)):
            raise InputError(f"{run.dir}: no finite position to show")
        lo = np.floor(np.minimum(lo, [np.inf, np.inf, 0.0]) / 10) * 10 - 10 * (hi - lo < 1)
        hi = np.ceil(hi / 10) * 10 + 10 * (hi - lo < 1)
        self.lo, self.hi = lo, hi

    # -- dynamic pieces, one per frame ------------------------------------------------------
    def tail(self, u, i):
        t, P = self.t, self.pos[u]
        j0 = int(np.searchsorted(t, t[i] - self.args.tail, side="left"))
        k = max(min(self.args.tail_points, i - j0 + 1), 1)
        idx = np.unique(np.round(np.linspace(j0, i, k)).astype(int))
        return P[idx]

    def link_xyz(self, i):
        pts = []
        nan = np.full(3, np.nan)
        for a, b in self.links:
            pts += [self.pos[a][i], self.pos[b][i], nan]
        P = np.array(pts) if pts else np.zeros((0, 3))
        return P

    def metric_at(self, key, i):
        m = self.run.metrics
        mt = m["t"]
        j = int(np.argmin(np.abs(mt - self.t[i]))) if len(mt) else None
        return (float(m[key][j]) if j is not None else math.nan), j

    def panel_titles(self, i):
        fe, _ = self.metric_at("max_formation_error", i)
        sep, _ = self.metric_at("min_separation", i)
        clr, _ = self.metric_at("min_clearance", i)
        warn, bad, ok = "#e08214", "#d7191c", "#222222"
        fe_c = ok if self.tol is None or not (fe > self.tol) else warn
        sep_c = bad if self.safety is not None and sep < self.safety else ok
        clr_c = bad if clr <= 0 else (warn if clr <= self.enc else ok)
        tol = f" (tolerance {self.tol:g} m)" if self.tol is not None else ""
        safety = f" (safety {self.safety:g} m)" if self.safety is not None else ""
        return [
            (f"<b>t = {self.t[i]:.1f} s</b> of {self.t[-1]:.1f} s", "#111111", 15),
            (f"formation error <b>{fmt_m(fe)}</b>{tol}", fe_c, 12),
            (f"min separation <b>{fmt_m(sep)}</b>{safety}", sep_c, 12),
            (f"min clearance <b>{fmt_m(clr)}</b> (encounter <= {self.enc:g} m)", clr_c, 12),
        ]

    # -- the figure ------------------------------------------------------------------------
    def build(self):
        run, args = self.run, self.args
        fig = go.Figure()
        dyn = []  # indices of the traces every frame rewrites, in order
        i0 = int(self.frames[0])

        def add(trace, dynamic=False):
            fig.add_trace(trace)
            if dynamic:
                dyn.append(len(fig.data) - 1)
            return len(fig.data) - 1

        # static obstacles
        first = True
        for ob in run.static:
            V, T = obstacle_mesh(ob["type"], ob["radius"], ob["height"], args.segments)
            V = V + np.array(ob["c"])
            size = (f"r = {ob['radius']:g} m" + (f", h = {ob['height']:g} m"
                                                 if ob["type"] == "cylinder" else ""))
            add(mesh_trace(V, T, STATIC_COLOUR, 0.55, name="static obstacles",
                           legendgroup="static", showlegend=first,
                           hovertemplate=(f"obstacle {ob['obstacle']}: {ob['type']}, {size}"
                                          "<extra></extra>")))
            first = False
        # moving obstacles: path (static) and body (dynamic)
        self.moving_mesh = {}
        for n, (k, (ob, C)) in enumerate(self.moving.items()):
            V, T = obstacle_mesh(ob["type"], ob["radius"], ob["height"], max(args.segments // 2, 8))
            self.moving_mesh[k] = V
            add(go.Scatter3d(x=f32(C[:, 0]), y=f32(C[:, 1]), z=f32(C[:, 2]), mode="lines",
                             line=dict(color=MOVING_COLOUR, width=3, dash="dash"),
                             name="moving obstacle path", legendgroup="moving",
                             showlegend=(n == 0), hoverinfo="skip"))
        for n, (k, (ob, C)) in enumerate(self.moving.items()):
            V = self.moving_mesh[k] + C[i0]
            _, T = obstacle_mesh(ob["type"], ob["radius"], ob["height"], max(args.segments // 2, 8))
            add(mesh_trace(V, T, MOVING_COLOUR, 0.75, name="moving obstacles",
                           legendgroup="moving", showlegend=(n == 0),
                           hovertemplate=(f"obstacle {k} (moving {ob['type']}, "
                                          f"r = {ob['radius']:g} m)<extra></extra>")), True)

        many = len(self.uavs) > 12
        # whole paths (faint), subsampled
        for n, u in enumerate(self.uavs):
            P = self.pos[u]
            idx = subsample(len(P), args.trail_points)
            add(go.Scatter3d(x=f32(P[idx, 0]), y=f32(P[idx, 1]), z=f32(P[idx, 2]), mode="lines",
                             line=dict(color=self.colour[u], width=2), opacity=0.35,
                             name=f"UAV {u}", legendgroup=("uavs" if many else f"uav{u}"),
                             showlegend=False,
                             customdata=f32(self.t[idx]),
                             hovertemplate=(f"UAV {u}<br>t = %{{customdata:.1f}} s<br>"
                                            "(%{x:.1f}, %{y:.1f}, %{z:.1f}) m<extra></extra>")))
        # starts and targets
        S = np.array([self.pos[u][0] for u in self.uavs])
        add(go.Scatter3d(x=f32(S[:, 0]), y=f32(S[:, 1]), z=f32(S[:, 2]), mode="markers",
                         marker=dict(size=4, color=[self.colour[u] for u in self.uavs],
                                     symbol="circle-open", line=dict(width=2)),
                         name="start", text=[f"UAV {u} start" for u in self.uavs],
                         hovertemplate="%{text}<extra></extra>"))
        if self.targets:
            tu = [u for u in self.uavs if u in self.targets]
            G = np.array([self.targets[u] for u in tu])
            add(go.Scatter3d(x=f32(G[:, 0]), y=f32(G[:, 1]), z=f32(G[:, 2]), mode="markers",
                             marker=dict(size=5, color=[self.colour[u] for u in tu],
                                         symbol="diamond", line=dict(color="#000", width=1)),
                             name="target", text=[f"UAV {u} target" for u in tu],
                             hovertemplate="%{text}<extra></extra>"))
        stag = [u for u in run.summary.get("uavs") or []
                if u.get("stagnated") and isinstance(u.get("stagnation_position"), list)]
        if stag:
            Q = np.array([u["stagnation_position"] for u in stag], dtype=float)
            add(go.Scatter3d(x=f32(Q[:, 0]), y=f32(Q[:, 1]), z=f32(Q[:, 2]), mode="markers",
                             marker=dict(size=8, color=EVENT_COLOURS["stagnation"],
                                         symbol="cross"),
                             name="stagnated (trapped)",
                             text=[f"UAV {u['id']} stagnated from t = "
                                   f"{u['stagnation_time']:.1f} s" for u in stag],
                             hovertemplate="%{text}<extra></extra>"))
        # dynamic: tails, links, UAV positions
        for n, u in enumerate(self.uavs):
            P = self.tail(u, i0)
            add(go.Scatter3d(x=f32(P[:, 0]), y=f32(P[:, 1]), z=f32(P[:, 2]), mode="lines",
                             line=dict(color=self.colour[u], width=6),
                             name=(f"UAVs ({len(self.uavs)})" if many else f"UAV {u}"),
                             legendgroup=("uavs" if many else f"uav{u}"),
                             showlegend=(not many or n == 0), hoverinfo="skip"), True)
        L = self.link_xyz(i0)
        add(go.Scatter3d(x=f32(L[:, 0]), y=f32(L[:, 1]), z=f32(L[:, 2]), mode="lines",
                         line=dict(color=LINK_COLOUR, width=3), connectgaps=False,
                         name="communication links", hoverinfo="skip"), True)
        X = np.array([self.pos[u][i0] for u in self.uavs])
        add(go.Scatter3d(x=f32(X[:, 0]), y=f32(X[:, 1]), z=f32(X[:, 2]),
                         mode="markers" if many else "markers+text",
                         marker=dict(size=6, color=[self.colour[u] for u in self.uavs],
                                     line=dict(color="#000", width=1)),
                         text=[str(u) for u in self.uavs], textposition="top center",
                         textfont=dict(size=11),
                         name="UAVs now",
                         hovertemplate=("UAV %{text}<br>(%{x:.1f}, %{y:.1f}, %{z:.1f}) m"
                                        "<extra></extra>")), True)

        # metric panels
        m = run.metrics
        mt = m["t"]
        panels = [("max_formation_error", "x2", "y2", "log", self.tol, "tolerance"),
                  ("min_separation", "x3", "y3", "linear", self.safety, "safety"),
                  ("min_clearance", "x4", "y4", "linear", self.enc, "encounter distance")]
        self.cursor_range = {}
        for key, xa, ya, scale, ref, ref_name in panels:
            y = m[key].astype(float).copy()
            y[~np.isfinite(y)] = np.nan
            if scale == "log":
                y[~(y > 0)] = np.nan
            add(go.Scatter(x=f32(mt), y=f32(y), xaxis=xa, yaxis=ya, mode="lines",
                           line=dict(color="#333333", width=1.5), showlegend=False,
                           name=key, hovertemplate="t = %{x:.1f} s: %{y:.3g} m<extra></extra>"))
            fin = y[np.isfinite(y)]
            vals = list(fin) + ([ref] if ref is not None else [])
            if key == "min_clearance":
                vals.append(0.0)
            if scale == "log":
                vals = [v for v in vals if v > 0] or [1.0]
                r = [math.log10(min(vals)) - 0.15, math.log10(max(vals)) + 0.15]
                ylo, yhi = 10 ** r[0], 10 ** r[1]
            else:
                vals = vals or [0.0, 1.0]
                pad = 0.06 * (max(vals) - min(vals) or 1.0)
                r = [min(vals) - pad, max(vals) + pad]
                ylo, yhi = r
            self.cursor_range[key] = (xa, ya, scale, r, ylo, yhi)
            if ref is not None:
                add(go.Scatter(x=[mt[0], mt[-1]], y=[ref, ref], xaxis=xa, yaxis=ya, mode="lines",
                               line=dict(color="#888888", width=1, dash="dash"), showlegend=False,
                               hovertemplate=f"{ref_name} {ref:g} m<extra></extra>"))
            if key == "min_clearance":
                add(go.Scatter(x=[mt[0], mt[-1]], y=[0, 0], xaxis=xa, yaxis=ya, mode="lines",
                               line=dict(color=EVENT_COLOURS["collision"], width=1),
                               showlegend=False, hovertemplate="surface<extra></extra>"))
        for key, (xa, ya, scale, r, ylo, yhi) in self.cursor_range.items():
            add(self.cursor(key, i0), True)

        # timeline of events
        self.timeline_rows = self.events()
        for tr in self.timeline_rows:
            add(tr)
        add(self.timeline_cursor(i0), True)

        self.dynamic = dyn
        self.layout(fig)
        d = fig.to_dict()
        d["frames"] = [self.frame(k, int(i)) for k, i in enumerate(self.frames)]
        return d

    def cursor(self, key, i):
        xa, ya, scale, r, ylo, yhi = self.cursor_range[key]
        v, j = self.metric_at(key, i)
        t = self.t[i]
        y = v if math.isfinite(v) and (scale != "log" or v > 0) else None
        return go.Scatter(x=[t, t, None, t], y=[ylo, yhi, None, y], xaxis=xa, yaxis=ya,
                          mode="lines+markers", line=dict(color="#d7191c", width=1.5),
                          marker=dict(size=[0, 0, 0, 9], color="#d7191c"), showlegend=False,
                          hoverinfo="skip")

    def timeline_cursor(self, i):
        t = self.t[i]
        return go.Scatter(x=[t, t], y=[-0.6, len(ROWS) - 0.4], xaxis="x5", yaxis="y5",
                          mode="lines", line=dict(color="#d7191c", width=2), showlegend=False,
                          hoverinfo="skip")

    def events(self):
        """Static traces of the timeline: shaded intervals and event markers, rows ROWS."""
        s, m = self.run.summary, self.run.metrics
        traces = []
        mt = m["t"]

        def intervals(mask):
            out, i = [], 0
            while i < len(mask):
                if mask[i]:
                    j = i
                    while j + 1 < len(mask) and mask[j + 1]:
                        j += 1
                    out.append((mt[i], mt[j]))
                    i = j + 1
                else:
                    i += 1
            return out

        def band(spans, row, colour, name):
            xs, ys = [], []
            for a, b in spans:
                b = b if b > a else a + 0.5 * (mt[1] - mt[0] if len(mt) > 1 else 1.0)
                xs += [a, b, b, a, a, None]
                ys += [row - 0.3, row - 0.3, row + 0.3, row + 0.3, row - 0.3, None]
            if xs:
                traces.append(go.Scatter(x=xs, y=ys, xaxis="x5", yaxis="y5", fill="toself",
                                         mode="lines", line=dict(width=0), fillcolor=colour,
                                         showlegend=False, name=name,
                                         hovertemplate=f"{name}<extra></extra>"))

        events = []  # (t, row, symbol, colour, label shown, hover, label priority: 0 first)

        def ev(t, row, sym, col, label, hover, prio=1):
            if isinstance(t, (int, float)) and math.isfinite(t):
                events.append((float(t), row, sym, col, label, hover, prio))

        clr = m["min_clearance"].astype(float)
        band(intervals(np.isfinite(clr) & (clr <= self.enc)), 0, "rgba(177,89,40,0.25)",
             f"a UAV within {self.enc:g} m of an obstacle (encounter)")
        for o in s.get("obstacles") or []:
            d = finite_or_none(o.get("min_clearance"))
            if d is not None and d <= self.enc:
                ev(o.get("time"), 0, "triangle-down", EVENT_COLOURS["obstacle"], "",
                   f"obstacle {o.get('obstacle')} ({o.get('type')}"
                   f"{', moving' if o.get('moving') else ''}): closest {d:.2f} m, "
                   f"UAV {o.get('uav')}, t = {fmt_t(o.get('time'))}")
        t_enc = s.get("last_obstacle_encounter")
        ev(t_enc, 0, "line-ns", EVENT_COLOURS["obstacle"], "last encounter",
           f"last obstacle encounter, t = {fmt_t(t_enc or 0)}")

        fe = m["max_formation_error"].astype(float)
        if self.tol is not None:
            band(intervals(np.isfinite(fe) & (fe <= self.tol)), 1, "rgba(26,152,80,0.18)",
                 f"in formation (error <= {self.tol:g} m)")
        fr = s.get("formation_recovery") or {}
        if finite_or_none(fr.get("time")) is not None:
            after = finite_or_none(fr.get("after_encounter"))
            ev(fr["time"], 1, "star", EVENT_COLOURS["formation"], "formation recovered",
               f"formation recovered, t = {fmt_t(fr['time'])}"
               + (f", {after:.1f} s after the last encounter" if after is not None else ""), 0)
        ev(s.get("velocity_consensus_time"), 1, "diamond", EVENT_COLOURS["consensus"],
           "velocity consensus",
           f"velocity consensus from t = {fmt_t(s.get('velocity_consensus_time') or 0)}", 2)

        arrivals, stagnated = {}, {}
        for u in s.get("uavs") or []:
            if finite_or_none(u.get("arrival_time")) is not None:
                arrivals.setdefault(round(float(u["arrival_time"]), 6), []).append(u.get("id"))
            if u.get("stagnated") and finite_or_none(u.get("stagnation_time")) is not None:
                stagnated.setdefault(round(float(u["stagnation_time"]), 6), []).append(u.get("id"))
        for t, ids in sorted(stagnated.items()):
            names = ", ".join(str(i) for i in ids)
            ev(t, 2, "x", EVENT_COLOURS["stagnation"], f"UAV {names} trapped",
               f"UAV {names} stagnated (local minimum) from t = {fmt_t(t)}", 0)
        n_arrived = sum(len(ids) for ids in arrivals.values())
        n_uavs = len(s.get("uavs") or [])
        for n, (t, ids) in enumerate(sorted(arrivals.items())):
            names = ", ".join(str(i) for i in ids)
            label = ""
            if n == 0:  # one label for all: the markers may be close together
                last = max(arrivals)
                label = (f"{n_arrived} of {n_uavs} arrived" if n_arrived < n_uavs else
                         "all arrived") + (f", {t:.1f}-{last:.1f} s" if last > t else "")
            ev(t, 2, "circle", EVENT_COLOURS["arrival"], label,
               f"UAV {names} arrived (final stay within the tolerance), t = {fmt_t(t)}")

        col = s.get("collisions") or {}
        for key, what in (("uav_uav", "UAV-UAV"), ("uav_obstacle", "UAV-obstacle")):
            c = col.get(key) or {}
            if c.get("count"):
                ev(c.get("first_time"), 3, "x", EVENT_COLOURS["collision"], f"{what} collision",
                   f"{c['count']} {what} collision episode(s), first at "
                   f"t = {fmt_t(c.get('first_time') or 0)}", 0)
        ms = s.get("min_separation") or {}
        if finite_or_none(ms.get("distance")) is not None:
            ev(ms.get("time"), 3, "triangle-up", EVENT_COLOURS["closest"], "",
               f"min separation {ms['distance']:.2f} m, UAV {ms.get('uav_a')} and "
               f"{ms.get('uav_b')}, t = {fmt_t(ms.get('time') or 0)}")
        mc = s.get("min_clearance") or {}
        if finite_or_none(mc.get("distance")) is not None:
            ev(mc.get("time"), 3, "triangle-down", EVENT_COLOURS["closest"], "",
               f"min clearance {mc['distance']:.2f} m, UAV {mc.get('uav')} to obstacle "
               f"{mc.get('obstacle')} ({mc.get('type')}), t = {fmt_t(mc.get('time') or 0)}")

        events.sort(key=lambda e: (e[1], e[0]))
        texts, sides = place_labels(events, float(mt[0]) if len(mt) else 0.0,
                                    float(mt[-1]) if len(mt) else 1.0)
        if events:
            traces.append(go.Scatter(
                x=[e[0] for e in events], y=[e[1] for e in events], xaxis="x5", yaxis="y5",
                mode="markers+text", text=texts, textposition=sides,
                textfont=dict(size=10, color=[e[3] for e in events]),
                marker=dict(symbol=[e[2] for e in events], color=[e[3] for e in events], size=10,
                            line=dict(color=[e[3] for e in events], width=2)),
                hovertext=[e[5] for e in events], hovertemplate="%{hovertext}<extra></extra>",
                showlegend=False, name="events"))
        self.event_list = sorted(events)
        return traces

    def frame(self, k, i):
        """Frame k (recorded row i) as a plain dict: only the dynamic traces, in the order of
        self.dynamic, and the value titles. Not validated by plotly.py (200 frames of graph
        objects take ~15 s to validate); the initial traces of build() are, with the same keys."""
        data = []
        for kk, (ob, C) in self.moving.items():
            data.append(xyz(self.moving_mesh[kk] + C[i], "mesh3d"))
        for u in self.uavs:
            data.append(xyz(self.tail(u, i), "scatter3d"))
        data.append(xyz(self.link_xyz(i), "scatter3d"))
        data.append(xyz(np.array([self.pos[u][i] for u in self.uavs]), "scatter3d"))
        for key in self.cursor_range:
            c = self.cursor(key, i)
            data.append({"type": "scatter", "x": list(c.x), "y": list(c.y)})
        data.append({"type": "scatter", "x": list(self.timeline_cursor(i).x)})
        return {"name": str(k), "data": data, "traces": list(self.dynamic),
                "layout": {"annotations": self.annotations(i)}}

    def annotations(self, i):
        out = []
        for n, (text, colour, size) in enumerate(self.panel_titles(i)):
            if n == 0:
                out.append(dict(text=text, x=0.01, y=0.995, xref="paper", yref="paper",
                                xanchor="left", yanchor="top", showarrow=False,
                                font=dict(size=size, color=colour)))
            else:
                dom = PANEL_DOMAINS[n - 1]
                out.append(dict(text=text, x=PANEL_X[0], y=dom[1], xref="paper", yref="paper",
                                xanchor="left", yanchor="bottom", showarrow=False,
                                font=dict(size=size, color=colour)))
        return out

    def camera(self):
        """A view of the whole box from above one side: from a corner when x and y spans are
        alike, else across the long horizontal axis. plotly.js scales aspectmode='data' so that
        the product of the three aspect ratios is 1: the eye is scaled by the same factor."""
        r = np.maximum(self.hi - self.lo, 1e-9)
        scale = float(r.max() / np.cbrt(np.prod(r)))
        if r[0] > 2.0 * r[1]:
            eye = 0.8 * np.array([-0.3, -1.2, 0.55])
        elif r[1] > 2.0 * r[0]:
            eye = 0.8 * np.array([-1.2, -0.3, 0.55])
        else:
            eye = np.array([-0.85, -1.0, 0.55])
        eye *= scale
        return dict(eye=dict(zip("xyz", (round(float(v), 4) for v in eye))),
                    center=dict(x=0, y=0, z=round(-0.12 * float(r[2] / r.max()) * scale, 4)))

    def layout(self, fig):
        run, args = self.run, self.args
        lo, hi = self.lo, self.hi
        ax = dict(showbackground=True, backgroundcolor="#f4f4f4", gridcolor="#d9d9d9",
                  zerolinecolor="#bdbdbd", showspikes=False)
        title = args.title or run.name()
        frame_dt = (self.ft[-1] - self.ft[0]) / max(len(self.ft) - 1, 1)
        buttons = []
        for sp in SPEEDS:
            ms = max(MIN_FRAME_MS, int(round(1000.0 * frame_dt / sp)))
            buttons.append(dict(label=f"\u25b6 {sp}\u00d7", method="animate",
                                args=[None, dict(frame=dict(duration=ms, redraw=True),
                                                 transition=dict(duration=0), fromcurrent=True,
                                                 mode="immediate")]))
        buttons.append(dict(label="\u275a\u275a pause", method="animate",
                            args=[[None], dict(frame=dict(duration=0, redraw=False),
                                               transition=dict(duration=0), mode="immediate")]))
        steps = [dict(method="animate", label=f"{t:.1f}",
                      args=[[str(k)], dict(mode="immediate", frame=dict(duration=0, redraw=True),
                                           transition=dict(duration=0))])
                 for k, t in enumerate(self.ft)]
        t0, t1 = float(self.t[0]), float(self.t[-1])
        trange = [t0 - 0.01 * (t1 - t0), t1 + 0.01 * (t1 - t0)]
        metric_axes = {}
        for n, (key, (xa, ya, scale, r, _, _)) in enumerate(self.cursor_range.items()):
            xn, yn = "xaxis" + xa[1:], "yaxis" + ya[1:]
            metric_axes[xn] = dict(domain=PANEL_X, anchor=ya, range=trange, showgrid=True,
                                   gridcolor="#e5e5e5", zeroline=False, ticksuffix=" s",
                                   showticklabels=(n == 2), matches="x4" if xa != "x4" else None)
            metric_axes[yn] = dict(domain=PANEL_DOMAINS[n], anchor=xa, type=scale, range=r,
                                   showgrid=True, gridcolor="#e5e5e5", zeroline=False,
                                   ticksuffix=" m", tickfont=dict(size=10))
        fig.update_layout(
            title=dict(text=f"{title}: replay", x=0.5, xanchor="center", y=0.99, yanchor="top",
                       font=dict(size=15)),
            paper_bgcolor="white", plot_bgcolor=PANEL_BG, autosize=True,
            margin=dict(l=10, r=20, t=40, b=10),
            font=dict(family="DejaVu Sans, Arial, sans-serif", size=11, color="#222"),
            uirevision="replay",
            legend=dict(x=0.005, y=0.95, xanchor="left", yanchor="top",
                        title=dict(text=f"UAV trails: last {args.tail:g} s bright,<br>"
                                        "the whole path faint", font=dict(size=10)),
                        bgcolor="rgba(255,255,255,0.7)", font=dict(size=10), itemsizing="constant"),
            scene=dict(domain=dict(x=SCENE_X, y=SCENE_Y), aspectmode="data",
                       xaxis=dict(title="x [m]", range=[lo[0], hi[0]], **ax),
                       yaxis=dict(title="y [m]", range=[lo[1], hi[1]], **ax),
                       zaxis=dict(title="z [m]", range=[lo[2], hi[2]], **ax),
                       camera=self.camera(),
                       uirevision="camera"),
            xaxis5=dict(domain=TIMELINE_X, anchor="y5", range=trange, ticksuffix=" s",
                        showgrid=True, gridcolor="#e5e5e5", zeroline=False),
            yaxis5=dict(domain=TIMELINE_Y, anchor="x5", range=[len(ROWS) - 0.5, -0.5],
                        tickvals=list(range(len(ROWS))), ticktext=ROWS, zeroline=False,
                        showgrid=False, tickfont=dict(size=10), fixedrange=True),
            annotations=self.annotations(int(self.frames[0])),
            updatemenus=[dict(type="buttons", direction="left", showactive=False,
                              x=TIMELINE_X[0], xanchor="left", y=BUTTONS_Y, yanchor="top",
                              pad=dict(t=0, r=4), buttons=buttons, font=dict(size=11))],
            sliders=[dict(active=0, steps=steps, x=TIMELINE_X[0], len=TIMELINE_X[1] - TIMELINE_X[0],
                          y=SLIDER_Y, yanchor="bottom", pad=dict(t=0, b=0, l=0, r=0),
                          currentvalue=dict(visible=False),  # the title line shows t
                          font=dict(color="rgba(0,0,0,0)", size=8), ticklen=3,
                          minorticklen=0, tickcolor="#999", transition=dict(duration=0))],
            **metric_axes)
        return fig


ROWS = ["obstacles", "formation", "UAVs", "safety"]
SCENE_X, SCENE_Y = [0.12, 0.67], [0.26, 0.97]
PANEL_X = [0.71, 0.985]
PANEL_DOMAINS = [[0.76, 0.93], [0.525, 0.695], [0.29, 0.46]]
TIMELINE_X, TIMELINE_Y = [0.07, 0.985], [0.1, 0.205]
SLIDER_Y = 0.0
BUTTONS_Y = 0.25

# Glue run after the plot is drawn: URL hash (#t= / #frame=), click-to-seek on the timeline and
# metric plots, and the body's data-replay-frame attribute. {plot_id} is plotly.py's div id.
GLUE = """
(function () {
  var gd = document.getElementById('{plot_id}');
  var times = %(times)s;
  function nearest(t) {
    var best = 0;
    for (var k = 1; k < times.length; k++)
      if (Math.abs(times[k] - t) < Math.abs(times[best] - t)) best = k;
    return best;
  }
  function mark(k) {
    document.body.setAttribute('data-replay-frame', String(k));
    document.body.setAttribute('data-replay-time', String(times[+k]));
  }
  function show(k) {
    k = Math.max(0, Math.min(times.length - 1, k | 0));
    return Plotly.animate(gd, [String(k)], {mode: 'immediate', frame: {duration: 0, redraw: true},
                                            transition: {duration: 0}}).then(function () {
      mark(k);
    });
  }
  gd.on('plotly_animatingframe', function (e) { if (e && e.name !== undefined) mark(e.name); });
  function fromHash() {
    var p = new URLSearchParams(window.location.hash.replace(/^#/, ''));
    if (p.has('frame')) return show(parseInt(p.get('frame'), 10) || 0);
    if (p.has('t')) return show(nearest(parseFloat(p.get('t')) || 0));
    mark(0);
  }
  gd.on('plotly_click', function (e) {
    var pt = e && e.points && e.points[0];
    if (pt && pt.data && pt.data.type === 'scatter' && typeof pt.x === 'number')
      show(nearest(pt.x));
  });
  window.addEventListener('hashchange', fromHash);
  fromHash();
})();
"""

HEAD = """<head><meta charset="utf-8" />
<title>%(title)s</title>
<style>html, body { margin: 0; height: 100%%; overflow: hidden; background: #fff; }
#replay { width: 100vw; height: 100vh; }</style>
</head>"""


def write(fig, path, replay, title):
    glue = GLUE % {"times": json.dumps([round(float(t), 6) for t in replay.ft])}
    html = pio.to_html(fig, include_plotlyjs=True, full_html=True, div_id="replay", validate=False,
                       default_width="100%", default_height="100vh", post_script=glue,
                       config=dict(responsive=True, displaylogo=False, scrollZoom=True,
                                   toImageButtonOptions=dict(format="png", scale=2)),
                       auto_play=False)
    head = '<head><meta charset="utf-8" /></head>'
    esc = title.replace("&", "&amp;").replace("<", "&lt;")
    if head in html:
        html = html.replace(head, HEAD % {"title": esc}, 1)
    else:  # another plotly.py layout of the page: keep it, add the style
        html = html.replace("<head>", (HEAD % {"title": esc})[:-len("</head>")], 1)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(html)
    os.replace(tmp, path)
    return len(html.encode("utf-8"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("run_dir", metavar="RUN_DIR", help="directory written by iapf_sim --out")
    ap.add_argument("--out", metavar="FILE.html", help="output file (default RUN_DIR/replay.html)")
    ap.add_argument("--scenario", metavar="FILE.yaml",
                    help="the run's scenario: links when pairs.csv has no linked rows "
                         "(iapf_sim --pairs none), and the targets")
    ap.add_argument("--title", metavar="T", help="title (default: scenario, algorithm)")
    ap.add_argument("--max-frames", type=int, default=MAX_FRAMES, metavar="N",
                    help=f"at most N animation frames, evenly spread (default {MAX_FRAMES})")
    ap.add_argument("--trail-points", type=int, default=TRAIL_POINTS, metavar="N",
                    help=f"at most N points per UAV's whole path (default {TRAIL_POINTS})")
    ap.add_argument("--tail", type=float, default=TAIL_SECONDS, metavar="S",
                    help=f"bright trail over the last S seconds (default {TAIL_SECONDS:g})")
    ap.add_argument("--tail-points", type=int, default=TAIL_POINTS, metavar="N",
                    help=f"at most N points per bright trail and frame (default {TAIL_POINTS})")
    ap.add_argument("--segments", type=int, default=SEGMENTS, metavar="N",
                    help=f"obstacle mesh resolution around the axis (default {SEGMENTS})")
    args = ap.parse_args(argv)
    for name in ("max_frames", "trail_points", "tail_points"):
        if getattr(args, name) < 2:
            ap.error(f"--{name.replace('_', '-')} must be at least 2")
    if args.segments < 8:
        ap.error("--segments must be at least 8")
    if not (args.tail >= 0 and math.isfinite(args.tail)):
        ap.error("--tail must be a finite number >= 0")
    out = args.out or os.path.join(args.run_dir, "replay.html")
    try:
        run = Run(args.run_dir)
        rp = Replay(run, args)
        fig = rp.build()
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        size = write(fig, out, rp, args.title or run.name())
    except InputError as e:
        print(f"replay: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"replay: error: cannot write {out}: {e.strerror}", file=sys.stderr)
        return 1
    print(f"{out}: {size / 1e6:.2f} MB, {len(rp.frames)} frames of {len(rp.t)} recorded times, "
          f"{len(rp.uavs)} UAVs, {len(run.static)} static and {len(rp.moving)} moving obstacles, "
          f"links from {rp.links_from} (plotly {plotly.__version__})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
