"""Monte-Carlo and grid sweeps of iapf runs on Dask distributed (docs/python.md, "Sweeps").

    python -m iapf.sweep SPEC.yaml [--out DIR] [--scheduler ADDRESS | --workers N]
                                   [--batch N] [--fresh] [--progress | --quiet]
    python -m iapf.sweep plot DIR METRIC PARAMETER [--by COLUMN] [--out FILE.png]

SPEC.yaml (paths relative to the spec's folder; every key but one of scenario/missions optional):

    scenario: ../scenarios/diamond.yaml     # or: missions: {count: 20, seed: 2026, envelope: {}}
    algorithms: [A4, robust]                # default: the scenario's own
    seeds: {count: 5, start: 0}             # or a list; default [0]
    seed_keys: [communication.seed]         # scenario keys each seed is written into
    set: {time.duration: 120}               # overrides applied to every run
    grid:                                   # every combination of these values
      controller.velocity_damping: [0.5, 1.0, 2.0]
    sample:                                 # and/or: `count` random points, seeded
      count: 10
      seed: 7
      keys:
        communication.loss: {uniform: [0.0, 0.3]}      # also log_uniform, integer, choice
    trajectories: false                     # true: DIR/trajectories/RUN_ID.parquet per run
    out: ../runs/damping                    # default: runs/<spec name> beside the spec
    plot: [{metric: min_separation.distance, parameter: controller.velocity_damping}]

Runs = (scenario or each mission) x grid points x sample points x algorithms x seeds. Each
finished run is one row of DIR/results.parquet (run_id, status, the parameters as param:KEY,
algorithm, seed, mission facts, summary metrics flattened with '.', wall_seconds). Rows are
written every few seconds to DIR/parts/ as they arrive, so an interrupted sweep loses at most
the runs in flight; run again and the finished runs (status ok) are skipped (--fresh: start
over). Every run's scenario is loaded and validated before anything is submitted: a bad spec or a
parameter value that makes the scenario invalid is an error naming the spec file, the key and
what was expected, with exit code 2, and nothing runs.

Exit status: 0 every run finished, 1 some run failed (its row has status error), 2 bad spec or
command line, 130 interrupted.
"""
from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import logging
import math
import os
import random
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

SPEC_KEYS = ("scenario", "missions", "algorithms", "seeds", "seed_keys", "set", "grid", "sample",
             "trajectories", "out", "plot", "threads")
DISTRIBUTIONS = ("uniform", "log_uniform", "integer", "choice")
EXIT_OK, EXIT_FAILED, EXIT_BAD_SPEC, EXIT_INTERRUPTED = 0, 1, 2, 130


class SpecError(Exception):
    """A problem with a sweep spec: str() is `FILE:LINE: error: KEY: what was expected`."""

    def __init__(self, file: str, line: int | None, key: str, message: str):
        self.file, self.line, self.key, self.message = file, line, key, message
        where = f"{file}:{line}" if line else file
        super().__init__(f"{where}: error: {key}: {message}" if key else
                         f"{where}: error: {message}")


# ---- reading YAML with line numbers ---------------------------------------------------------

def _compose(path: Path) -> tuple[Any, dict[str, int]]:
    """The spec as Python values, and the 1-based line of every key path in it."""
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(str(path), None, "", f"cannot read it: {e.strerror}") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise SpecError(str(path), mark.line + 1 if mark else None, "",
                        f"not valid YAML: {getattr(e, 'problem', e)}") from None
    lines: dict[str, int] = {}

    def walk(n, p):
        lines.setdefault(p, n.start_mark.line + 1)
        if isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                key = k.value if isinstance(k, yaml.ScalarNode) else str(k)
                child = f"{p}.{key}" if p else key
                lines[child] = k.start_mark.line + 1
                walk(v, child)
        elif isinstance(n, yaml.SequenceNode):
            for i, v in enumerate(n.value):
                walk(v, f"{p}[{i}]")

    if node is not None:
        walk(node, "")
    data = yaml.safe_load(text)
    return data, lines


def _describe(v: Any) -> str:
    if isinstance(v, bool):
        return f"the boolean {str(v).lower()}"
    if isinstance(v, (int, float)):
        return f"the number {v!r}"
    if isinstance(v, str):
        return f"the string {v!r}"
    if v is None:
        return "nothing (null)"
    if isinstance(v, list):
        return f"a list of {len(v)} item{'s' if len(v) != 1 else ''}"
    if isinstance(v, dict):
        return "a map"
    return type(v).__name__


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


# ---- the spec -------------------------------------------------------------------------------

@dataclass
class Task:
    """One run: what a worker needs (plain data, pickled to it)."""
    run_id: str
    scenario: str                      # a scenario file (a mission's is written to DIR/missions)
    overrides: list[tuple[str, Any]]   # applied in order: set, grid, sample, seed keys
    algorithm: str | None
    seed: int
    params: dict[str, Any]             # the swept keys and their values
    mission: dict[str, Any] = field(default_factory=dict)
    trajectories: bool = False
    threads: int = 1


@dataclass
class Spec:
    file: Path
    out: Path
    tasks: list[Task]
    plots: list[tuple[str, str]]
    trajectories: bool


def _seeds(value: Any, where) -> list[int]:
    if value is None:
        return [0]
    if isinstance(value, list):
        if not value:
            raise where("seeds", "expected at least one seed, got an empty list")
        for i, s in enumerate(value):
            if not (isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2 ** 53):
                raise where(f"seeds[{i}]", f"expected an integer from 0 to 2^53, got "
                                           f"{_describe(s)}")
        if len(set(value)) != len(value):
            raise where("seeds", "a seed is listed twice")
        return list(value)
    if isinstance(value, dict):
        unknown = set(value) - {"count", "start"}
        if unknown:
            raise where(f"seeds.{sorted(unknown)[0]}", "unknown key (expected count, start)")
        count, start = value.get("count"), value.get("start", 0)
        if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
            raise where("seeds.count", f"expected an integer >= 1, got {_describe(count)}")
        if not (isinstance(start, int) and not isinstance(start, bool) and start >= 0):
            raise where("seeds.start", f"expected an integer >= 0, got {_describe(start)}")
        return list(range(start, start + count))
    raise where("seeds", f"expected a list of integers or {{count: N, start: S}}, got "
                         f"{_describe(value)}")


def _key_path(key: Any, where, at: str) -> str:
    from . import _core
    if not isinstance(key, str):
        raise where(at, f"expected a scenario key path such as controller.velocity_damping, "
                        f"got {_describe(key)}")
    try:
        _core.parse_override(f"{key}=0")
    except ValueError as e:
        raise where(at, f"not a scenario key path: {e}") from None
    return key


def _sample_points(value: Any, where) -> list[dict[str, Any]]:
    if not isinstance(value, dict):
        raise where("sample", f"expected a map with count, seed and keys, got {_describe(value)}")
    unknown = set(value) - {"count", "seed", "keys"}
    if unknown:
        raise where(f"sample.{sorted(unknown)[0]}", "unknown key (expected count, seed, keys)")
    count, seed, keys = value.get("count"), value.get("seed"), value.get("keys")
    if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
        raise where("sample.count", f"expected an integer >= 1, got {_describe(count)}")
    if not (isinstance(seed, int) and not isinstance(seed, bool)):
        raise where("sample.seed", f"expected an integer (the sample is reproducible from it), "
                                   f"got {_describe(seed)}")
    if not isinstance(keys, dict) or not keys:
        raise where("sample.keys", f"expected a map of scenario keys to distributions, got "
                                   f"{_describe(keys)}")
    dists = []
    for key, d in keys.items():
        at = f"sample.keys.{key}"
        _key_path(key, where, at)
        if not (isinstance(d, dict) and len(d) == 1 and next(iter(d)) in DISTRIBUTIONS):
            raise where(at, "expected one of {uniform: [lo, hi]}, {log_uniform: [lo, hi]}, "
                            "{integer: [lo, hi]} or {choice: [v1, v2, ...]}, got "
                            + _describe(d))
        kind, args = next(iter(d.items()))
        if kind == "choice":
            if not (isinstance(args, list) and args):
                raise where(f"{at}.choice", f"expected a non-empty list, got {_describe(args)}")
        else:
            if not (isinstance(args, list) and len(args) == 2 and all(map(_is_number, args))):
                raise where(f"{at}.{kind}", f"expected [lo, hi], two numbers, got "
                                            f"{_describe(args)}")
            lo, hi = args
            if not lo <= hi:
                raise where(f"{at}.{kind}", f"expected lo <= hi, got [{lo}, {hi}]")
            if kind == "log_uniform" and not lo > 0:
                raise where(f"{at}.{kind}", f"expected lo > 0 for a log-uniform draw, got {lo}")
            if kind == "integer" and not (float(lo).is_integer() and float(hi).is_integer()):
                raise where(f"{at}.{kind}", f"expected two integers, got [{lo}, {hi}]")
        dists.append((key, kind, args))
    rng = random.Random(f"iapf-sweep/{seed}")
    points = []
    for _ in range(count):
        p = {}
        for key, kind, args in dists:
            if kind == "uniform":
                p[key] = rng.uniform(*args)
            elif kind == "log_uniform":
                p[key] = math.exp(rng.uniform(math.log(args[0]), math.log(args[1])))
            elif kind == "integer":
                p[key] = rng.randint(int(args[0]), int(args[1]))
            else:
                p[key] = rng.choice(args)
        points.append(p)
    return points


def _run_id(parts: dict) -> str:
    return hashlib.sha1(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:16]


def load_spec(path: str | os.PathLike, out: str | None = None) -> Spec:
    """Reads and checks a sweep spec and expands it into tasks. Every task's scenario is
    loaded and validated here. Raises SpecError."""
    from . import ALGORITHMS, ScenarioError, load_scenario

    path = Path(path)
    data, lines = _compose(path)
    file = str(path)

    def where(key: str, message: str) -> SpecError:
        k = key  # the line of the key, else of its nearest ancestor in the file
        while k and k not in lines:
            k = re.sub(r"(\[\d+\]|\.[^.\[]*)$", "", k) if re.search(r"[.\[]", k) else ""
        return SpecError(file, lines.get(k) or 1, key, message)

    if not isinstance(data, dict):
        raise SpecError(file, 1, "", f"expected a map of sweep settings ({', '.join(SPEC_KEYS)}),"
                                     f" got {_describe(data)}")
    for key in data:
        if key not in SPEC_KEYS:
            import difflib
            near = difflib.get_close_matches(str(key), SPEC_KEYS, 1)
            raise where(str(key), "unknown key" + (f" (did you mean '{near[0]}'?)" if near else
                                                   f" (expected {', '.join(SPEC_KEYS)})"))
    base = path.parent
    has_sc, has_mi = "scenario" in data, "missions" in data
    if has_sc == has_mi:
        raise SpecError(file, 1, "scenario", "expected exactly one of `scenario` (a scenario "
                                             "file) and `missions` (generated missions)")
    sources: list[tuple[str, dict]] = []  # (scenario file, mission facts)
    missions_to_write: list[tuple[Path, str]] = []
    out_dir = Path(out) if out else None
    if out_dir is None:
        o = data.get("out")
        if o is not None and not isinstance(o, str):
            raise where("out", f"expected a folder name, got {_describe(o)}")
        out_dir = base / o if o else base / "runs" / path.stem
    if has_sc:
        sc = data["scenario"]
        if not isinstance(sc, str):
            raise where("scenario", f"expected a scenario file name, got {_describe(sc)}")
        sc_path = (base / sc).resolve()
        if not sc_path.is_file():
            raise where("scenario", f"no such file: {sc_path}")
        sources.append((str(sc_path), {}))
    else:
        from . import _missions
        mi = data["missions"]
        if not isinstance(mi, dict):
            raise where("missions", f"expected {{count: N, seed: S, envelope: {{...}}}}, got "
                                    f"{_describe(mi)}")
        unknown = set(mi) - {"count", "seed", "envelope", "first"}
        if unknown:
            raise where(f"missions.{sorted(unknown)[0]}",
                        "unknown key (expected count, seed, first, envelope)")
        count, seed, first = mi.get("count"), mi.get("seed", 2026), mi.get("first", 0)
        env = mi.get("envelope") or {}
        if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
            raise where("missions.count", f"expected an integer >= 1, got {_describe(count)}")
        if not (isinstance(seed, int) and not isinstance(seed, bool)):
            raise where("missions.seed", f"expected an integer, got {_describe(seed)}")
        if not (isinstance(first, int) and not isinstance(first, bool) and first >= 0):
            raise where("missions.first", f"expected an integer >= 0, got {_describe(first)}")
        if not isinstance(env, dict):
            raise where("missions.envelope", f"expected a map, got {_describe(env)}")
        for k, v in env.items():
            if k not in _missions.ENVELOPE:
                raise where(f"missions.envelope.{k}",
                            f"unknown key (expected {', '.join(_missions.ENVELOPE)})")
            if not _is_number(v) or v < 0:
                raise where(f"missions.envelope.{k}", f"expected a number >= 0, got "
                                                      f"{_describe(v)}")
        mdir = out_dir / "missions"  # written below, once every other key has been checked
        for index in range(first, first + count):
            m = _missions.mission(index, seed, env)
            p = mdir / f"mission-{seed}-{index}.json"
            missions_to_write.append((p, json.dumps(m["scenario"], indent=1)))
            sources.append((str(p.resolve()), {f"mission.{k}": v for k, v in m["facts"].items()}))

    algs = data.get("algorithms")
    if algs is None:
        algs = [None]
    else:
        if not isinstance(algs, list) or not algs:
            raise where("algorithms", f"expected a list of algorithms ({', '.join(ALGORITHMS)}), "
                                      f"got {_describe(algs)}")
        for i, a in enumerate(algs):
            if a not in ALGORITHMS:
                import difflib
                near = difflib.get_close_matches(str(a), ALGORITHMS, 1)
                raise where(f"algorithms[{i}]", f"expected one of {', '.join(ALGORITHMS)}, got "
                                                f"{_describe(a)}" +
                            (f" (did you mean '{near[0]}'?)" if near else ""))
    seeds = _seeds(data.get("seeds"), where)
    seed_keys = data.get("seed_keys") or []
    if not isinstance(seed_keys, list):
        raise where("seed_keys", f"expected a list of scenario keys, got {_describe(seed_keys)}")
    for i, k in enumerate(seed_keys):
        _key_path(k, where, f"seed_keys[{i}]")
    fixed = data.get("set") or {}
    if not isinstance(fixed, dict):
        raise where("set", f"expected a map of scenario keys to values, got {_describe(fixed)}")
    for k in fixed:
        _key_path(k, where, f"set.{k}")
    grid = data.get("grid") or {}
    if not isinstance(grid, dict):
        raise where("grid", f"expected a map of scenario keys to lists of values, got "
                            f"{_describe(grid)}")
    for k, vs in grid.items():
        _key_path(k, where, f"grid.{k}")
        if not isinstance(vs, list) or not vs:
            raise where(f"grid.{k}", f"expected a non-empty list of values, got {_describe(vs)}")
    grid_points = [dict(zip(grid, combo)) for combo in itertools.product(*grid.values())] \
        if grid else [{}]
    sample_points = _sample_points(data["sample"], where) if "sample" in data else [{}]
    trajectories = data.get("trajectories", False)
    if not isinstance(trajectories, bool):
        raise where("trajectories", f"expected true or false, got {_describe(trajectories)}")
    threads = data.get("threads", 1)
    if not (isinstance(threads, int) and not isinstance(threads, bool) and 0 <= threads <= 1024):
        raise where("threads", f"expected an integer from 0 to 1024 (threads per run), got "
                               f"{_describe(threads)}")
    plots = []
    plot_spec = data.get("plot") or []
    if isinstance(plot_spec, dict):
        plot_spec = [plot_spec]
    if not isinstance(plot_spec, list):
        raise where("plot", f"expected a list of {{metric: M, parameter: P}}, got "
                            f"{_describe(plot_spec)}")
    for i, p in enumerate(plot_spec):
        if not (isinstance(p, dict) and set(p) == {"metric", "parameter"} and
                all(isinstance(x, str) for x in p.values())):
            raise where(f"plot[{i}]", f"expected {{metric: NAME, parameter: KEY}}, got "
                                      f"{_describe(p)}")
        swept = set(grid) | set(((data.get("sample") or {}).get("keys") or {}))
        if p["parameter"] not in swept:
            raise where(f"plot[{i}].parameter", f"expected a swept key (in grid or sample.keys: "
                                                f"{', '.join(sorted(swept)) or 'none'}), got "
                                                f"{p['parameter']!r}")
        plots.append((p["metric"], p["parameter"]))

    for p, text in missions_to_write:  # the generated scenarios, needed to validate the runs
        p.parent.mkdir(parents=True, exist_ok=True)
        if not p.exists() or p.read_text() != text:
            tmp = p.with_suffix(".json.tmp")
            tmp.write_text(text)
            os.replace(tmp, p)
    tasks: list[Task] = []
    checked: dict[tuple, None] = {}
    for (sc_file, facts), gp, sp, alg, seed in itertools.product(
            sources, grid_points, sample_points, algs, seeds):
        params = {**gp, **sp}
        overrides = list(fixed.items()) + list(params.items()) + [(k, seed) for k in seed_keys]
        ident = {"scenario": sc_file, "overrides": overrides, "algorithm": alg, "seed": seed}
        task = Task(_run_id(ident), sc_file, overrides, alg, seed, params, facts, trajectories,
                    threads)
        # Validated once per scenario, point and algorithm: a seed (an integer in [0, 2^53),
        # checked above) cannot make a scenario invalid that another seed keeps valid.
        key = (sc_file, json.dumps(list(fixed.items()) + list(params.items()), default=str), alg)
        if key not in checked:
            checked[key] = None
            try:
                load_scenario(sc_file, dict(overrides), algorithm=alg)
            except ScenarioError as e:
                sample_keys = (data.get("sample") or {}).get("keys") or {}
                def owner(keys):  # the spec key that set the value the error is about
                    return next((k for k in keys if k == e.path or k.startswith(e.path + ".")
                                 or k.startswith(e.path + "[") or e.path.startswith(k + ".")
                                 or e.path.startswith(k + "[")), None)
                origin = "scenario"
                for section, keys in (("grid", grid), ("sample.keys", sample_keys),
                                      ("set", fixed), ("seed_keys", seed_keys)):
                    k = owner(keys)
                    if k is not None:
                        origin = "seed_keys" if section == "seed_keys" else f"{section}.{k}"
                        break
                shown = ", ".join(f"{k}={v!r}" for k, v in params.items()) or "no swept value"
                more = f" (and {len(e.errors) - 1} more)" if len(e.errors) > 1 else ""
                raise where(origin, f"the run with {shown}"
                                    f"{f', algorithm {alg}' if alg else ''}, seed {seed} has an "
                                    f"invalid scenario: {e.errors[0]}{more}") from None
        tasks.append(task)
    ids = [t.run_id for t in tasks]
    if len(set(ids)) != len(ids):
        raise SpecError(file, None, "", "two runs of the spec are identical (a value is listed "
                                        "twice in `grid`, or the sample repeats a point)")
    return Spec(path, out_dir, tasks, plots, trajectories)


# ---- one run, on a worker -------------------------------------------------------------------

def _flatten(d: dict, prefix: str = "") -> dict[str, Any]:
    out = {}
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, name + "."))
        elif isinstance(v, list):
            continue  # per-UAV and per-obstacle lists: summarised below
        else:
            out[name] = v
    return out


SKIPPED_SUMMARY = ("scenario", "file", "algorithm_name", "check.failures")


def summary_row(summary: dict) -> dict[str, Any]:
    """The metrics of one run's summary.json as flat columns (docs/python.md lists them)."""
    row = {k: v for k, v in _flatten(summary).items() if k not in SKIPPED_SUMMARY}
    uavs = summary.get("uavs") or []
    arrivals = [u.get("arrival_time") for u in uavs]
    row["arrived_count"] = sum(a is not None for a in arrivals)
    row["arrived_all"] = bool(uavs) and all(a is not None for a in arrivals)
    row["arrival_time_max"] = max(arrivals) if row["arrived_all"] else None
    row["uav_count"] = len(uavs)
    return row


def run_task(task: Task) -> dict[str, Any]:
    """Runs one task; returns its row (and its trajectories' columns under '_trajectories')."""
    from . import load_scenario, simulate
    t0 = time.perf_counter()
    row: dict[str, Any] = {"run_id": task.run_id, "scenario_file": task.scenario,
                           "algorithm": task.algorithm, "seed": task.seed}
    row.update({f"param:{k}": v for k, v in task.params.items()})
    row.update(task.mission)
    try:
        sc = load_scenario(task.scenario, dict(task.overrides), algorithm=task.algorithm)
        res = simulate(sc, threads=task.threads,
                       tables=["trajectories"] if task.trajectories else [])
        row.update(summary_row(res.summary))
        row["algorithm"] = sc.algorithm
        row["status"] = "ok"
        row["error"] = None
        if task.trajectories:
            row["_trajectories"] = res.columns["trajectories"]
    except Exception as e:  # noqa: BLE001 - a failed run is a row, not a failed sweep
        row["status"] = "error"
        row["error"] = f"{type(e).__name__}: {e}"[:2000]
    row["wall_seconds"] = time.perf_counter() - t0
    try:
        from dask.distributed import get_worker
        row["worker"] = get_worker().address
    except (ImportError, ValueError):
        row["worker"] = None  # called outside a Dask worker
    return row


def run_batch(tasks: list[Task]) -> list[dict[str, Any]]:
    """Several tasks in one Dask task (fewer round trips for short runs)."""
    return [run_task(t) for t in tasks]


# ---- results --------------------------------------------------------------------------------

def _frame(rows: list[dict]):
    import pandas as pd
    df = pd.DataFrame(rows)
    for c in df.columns:  # a column of mixed kinds (e.g. a grid of numbers and names) as text
        if df[c].dtype == object:
            kinds = {type(v) for v in df[c] if v is not None and not (isinstance(v, float) and
                                                                     math.isnan(v))}
            if len(kinds) > 1 and not kinds <= {int, float}:
                df[c] = df[c].map(lambda v: None if v is None else str(v))
    return df


def _write_parquet(df, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)


def read_results(out: Path):
    """Every row in DIR/results.parquet and DIR/parts/, the newest row of each run_id."""
    import pandas as pd
    frames = []
    if (out / "results.parquet").exists():
        frames.append(pd.read_parquet(out / "results.parquet"))
    parts = sorted((out / "parts").glob("part-*.parquet")) if (out / "parts").is_dir() else []
    frames += [pd.read_parquet(p) for p in parts]
    frames = [f for f in frames if len(f)]
    if not frames:
        return pd.DataFrame({"run_id": pd.Series(dtype=str), "status": pd.Series(dtype=str)})
    df = pd.concat(frames, ignore_index=True)
    return df.drop_duplicates("run_id", keep="last").reset_index(drop=True)


class _Writer:
    """Collects rows and writes them to DIR/parts/ every `interval` seconds and at the end."""

    def __init__(self, out: Path, interval: float = 5.0):
        self.out, self.interval = out, interval
        self.parts = out / "parts"  # made by the first flush that has rows
        self.pending: list[dict] = []
        self.last = time.monotonic()
        existing = [int(p.stem.split("-")[1]) for p in self.parts.glob("part-*.parquet")
                    if p.stem.split("-")[1].isdigit()] if self.parts.is_dir() else []
        self.next = max(existing, default=-1) + 1

    def add(self, row: dict) -> None:
        traj = row.pop("_trajectories", None)
        if traj is not None:
            tdir = self.out / "trajectories"
            tdir.mkdir(exist_ok=True)
            import pandas as pd
            _write_parquet(pd.DataFrame(traj), tdir / f"{row['run_id']}.parquet")
        self.pending.append(row)
        if time.monotonic() - self.last >= self.interval:
            self.flush()

    def flush(self) -> None:
        self.last = time.monotonic()
        if not self.pending:
            return
        self.parts.mkdir(parents=True, exist_ok=True)
        _write_parquet(_frame(self.pending), self.parts / f"part-{self.next:06d}.parquet")
        self.next += 1
        self.pending = []

    def consolidate(self) -> None:
        """results.parquet = everything; the parts are then removed."""
        self.flush()
        df = read_results(self.out)
        _write_parquet(_frame(df.to_dict("records")), self.out / "results.parquet")
        if not self.parts.is_dir():
            return
        for p in self.parts.glob("part-*.parquet"):
            p.unlink()
        try:
            self.parts.rmdir()
        except OSError:
            pass  # not empty: something else is in there


# ---- running on Dask ------------------------------------------------------------------------

def _client(scheduler: str | None, workers: int):
    from dask.distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler, timeout="5s"), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None,
                           silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def run_sweep(spec: Spec, *, scheduler: str | None = None, workers: int | None = None,
              batch: int | None = None, fresh: bool = False, progress: bool | None = None,
              log=None) -> dict[str, int]:
    """Runs the spec's tasks that have not finished yet; returns the counts {"ran", "skipped",
    "failed", "workers"} and the seconds to start the cluster and to compute (submit to last
    result: "start_seconds", "compute_seconds").
    log: where the messages and the progress bar go (default sys.stderr)."""
    log = log or sys.stderr
    out = spec.out
    out.mkdir(parents=True, exist_ok=True)
    if fresh:
        old = [out / "results.parquet"]
        if (out / "parts").is_dir():
            old += list((out / "parts").glob("*.parquet"))
        for p in old:
            p.unlink(missing_ok=True)
    done = read_results(out)
    finished = set(done.loc[done["status"] == "ok", "run_id"]) if len(done) else set()
    todo = [t for t in spec.tasks if t.run_id not in finished]
    skipped = len(spec.tasks) - len(todo)
    stats = {"ran": 0, "skipped": skipped, "failed": 0, "workers": 0, "start_seconds": 0.0,
             "compute_seconds": 0.0}
    print(f"iapf.sweep: {len(spec.tasks)} runs, {skipped} already finished, {len(todo)} to run; "
          f"results in {out}", file=log)
    writer = _Writer(out)
    try:
        _run_todo(todo, writer, stats, scheduler, workers, batch, progress, log)
    except BaseException:
        writer.flush()  # an interrupt or a lost cluster: keep the rows that did arrive
        raise
    writer.consolidate()
    return stats


def _run_todo(todo, writer, stats, scheduler, workers, batch, progress, log):
    """Submits `todo` in batches and hands every row to `writer` as it arrives."""
    from dask.distributed import as_completed
    if todo:
        workers = workers or os.cpu_count() or 1
        t_start = time.perf_counter()
        client, cluster = _client(scheduler, workers)
        try:
            n_workers = len(client.scheduler_info()["workers"]) or workers
            stats["workers"] = n_workers
            t_compute = time.perf_counter()
            stats["start_seconds"] = t_compute - t_start
            size = batch or max(1, min(16, len(todo) // (n_workers * 8)))
            chunks = [todo[i:i + size] for i in range(0, len(todo), size)]
            futures = client.map(run_batch, chunks, pure=False)
            from tqdm import tqdm
            show = progress if progress is not None else log.isatty()
            bar = tqdm(total=len(todo), unit="run", disable=not show, file=log,
                       dynamic_ncols=True)
            try:
                for fut in as_completed(futures):
                    for row in fut.result():
                        stats["ran"] += 1
                        if row["status"] != "ok":
                            stats["failed"] += 1
                        writer.add(row)
                        bar.update(1)
                    bar.set_postfix(failed=stats["failed"], refresh=False)
            finally:
                bar.close()
            stats["compute_seconds"] = time.perf_counter() - t_compute
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


# ---- plot -----------------------------------------------------------------------------------

def plot(results, metric: str, parameter: str, path: Path, by: str | None = "algorithm"):
    """metric (median, 25-75 % band over seeds and other keys) against a parameter, one line per
    value of `by`. `parameter` is a swept key (param:KEY) or any column."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    df = results[results["status"] == "ok"] if "status" in results else results
    col = parameter if parameter in df.columns else f"param:{parameter}"
    swept = sorted(c[6:] for c in df.columns if c.startswith("param:"))
    if col not in df.columns:
        raise KeyError(f"no parameter {parameter!r} in the results (swept: "
                       f"{', '.join(swept) or 'none'})")
    if metric not in df.columns:
        import difflib
        near = difflib.get_close_matches(metric, list(df.columns), 3)
        raise KeyError(f"no metric {metric!r} in the results" +
                       (f" (did you mean {', '.join(near)}?)" if near else ""))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    groups = [(None, df)] if not by or by not in df.columns else \
        [(k, g) for k, g in df.groupby(by, dropna=False)]
    for key, g in groups:
        xs, med, lo, hi = [], [], [], []
        for x, gg in g.groupby(col):
            y = np.asarray(gg[metric].astype(float))
            y = y[np.isfinite(y)]
            if not len(y):
                continue
            xs.append(x)
            q = np.percentile(y, [25, 50, 75])
            lo.append(q[0]), med.append(q[1]), hi.append(q[2])
        if not xs:
            continue
        line, = ax.plot(xs, med, marker="o", label=str(key) if key is not None else metric)
        ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2)
    ax.set_xlabel(parameter)
    ax.set_ylabel(metric)
    ax.set_title(f"{metric} vs {parameter} (median, 25-75 %)")
    ax.grid(alpha=0.3)
    if by and by in df.columns:
        ax.legend(title=by)
    fig.tight_layout()
    path = Path(path)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)
    return path


def _safe(s: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in s)


# ---- command line ---------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "plot":
        p = argparse.ArgumentParser(prog="python -m iapf.sweep plot",
                                    description="Plot a metric of a sweep against a parameter.")
        p.add_argument("dir", help="the sweep's output folder (with results.parquet)")
        p.add_argument("metric", help="a results column, e.g. min_separation.distance")
        p.add_argument("parameter", help="a swept key (e.g. controller.velocity_damping)")
        p.add_argument("--by", default="algorithm", help="one line per value of this column")
        p.add_argument("--out", help="the PNG (default DIR/plot_METRIC_vs_PARAMETER.png)")
        a = p.parse_args(argv[1:])
        d = Path(a.dir)
        res = read_results(d)
        if not len(res):
            print(f"iapf.sweep: error: {d}: no results (results.parquet or parts/)",
                  file=sys.stderr)
            return EXIT_BAD_SPEC
        target = Path(a.out) if a.out else d / f"plot_{_safe(a.metric)}_vs_{_safe(a.parameter)}.png"
        try:
            plot(res, a.metric, a.parameter, target, a.by)
        except KeyError as e:
            print(f"iapf.sweep: error: {e.args[0]}", file=sys.stderr)
            return EXIT_BAD_SPEC
        print(target)
        return EXIT_OK

    p = argparse.ArgumentParser(prog="python -m iapf.sweep", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="The spec's format: docs/python.md, or this module's "
                                       "docstring.")
    p.add_argument("spec", help="the sweep spec (YAML)")
    p.add_argument("--out", help="output folder (default: the spec's `out`)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:PORT)")
    g.add_argument("--workers", type=int, help="local cluster size (default: all cores)")
    p.add_argument("--batch", type=int, help="runs per Dask task (default: automatic)")
    p.add_argument("--fresh", action="store_true", help="forget earlier results, run everything")
    q = p.add_mutually_exclusive_group()
    q.add_argument("--progress", action="store_true", default=None,
                   help="progress bar even when stderr is not a terminal")
    q.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error(f"--workers: expected an integer >= 1, got {a.workers}")
    if a.batch is not None and a.batch < 1:
        p.error(f"--batch: expected an integer >= 1, got {a.batch}")
    try:
        spec = load_spec(a.spec, a.out)
    except SpecError as e:
        print(f"iapf.sweep: {e}", file=sys.stderr)
        return EXIT_BAD_SPEC
    progress = False if a.quiet else a.progress
    t0 = time.perf_counter()
    try:
        stats = run_sweep(spec, scheduler=a.scheduler, workers=a.workers, batch=a.batch,
                          fresh=a.fresh, progress=progress)
    except KeyboardInterrupt:
        print("iapf.sweep: interrupted; the finished runs are kept (run again to resume)",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    except (OSError, TimeoutError) as e:  # no scheduler at --scheduler, a cluster that died
        where = f"the scheduler at {a.scheduler}" if a.scheduler else "the local cluster"
        print(f"iapf.sweep: error: cannot run on {where}: {e}; the finished runs are kept",
              file=sys.stderr)
        return EXIT_FAILED
    wall = time.perf_counter() - t0
    print(f"iapf.sweep: {stats['ran']} runs in {wall:.1f} s ({stats['failed']} failed, "
          f"{stats['skipped']} skipped as finished); {spec.out / 'results.parquet'}",
          file=sys.stderr)
    if spec.plots:
        res = read_results(spec.out)
        for metric, param in spec.plots:
            target = spec.out / f"plot_{_safe(metric)}_vs_{_safe(param)}.png"
            try:
                plot(res, metric, param, target)
                print(f"iapf.sweep: wrote {target}", file=sys.stderr)
            except KeyError as e:
                print(f"iapf.sweep: error: {spec.file}: plot: {e.args[0]}", file=sys.stderr)
                return EXIT_BAD_SPEC
    return EXIT_FAILED if stats["failed"] else EXIT_OK


if __name__ == "__main__":
    # Run the module's own copy, not this __main__ one: Dask pickles run_batch and Task by
    # reference to iapf.sweep, which the workers import.
    from iapf.sweep import main as _main
    sys.exit(_main())
