"""iapf from Python: scenarios, simulation runs, per-UAV controllers (docs/python.md).

    import iapf
    sc = iapf.load_scenario("scenarios/diamond.yaml", {"time.duration": 60}, algorithm="A4")
    run = iapf.simulate(sc)                  # the GIL is released while it runs
    run.trajectories                         # pandas DataFrame, the columns of trajectories.csv
    run.summary["min_separation"]            # summary.json as a dict
    ctl = sc.controller(1, dtype="float32")  # UAV 1's on-board controller
    u = ctl.step(0.0, state, messages, sensed, obstacles)

Scenario files are read by iapf_sim's own loader (the same checks, the same messages); a bad
file or override raises ScenarioError, whose `errors` carry the file, line, column and key path
of every problem. Sweeps over parameters, algorithms, seeds and missions on Dask:
`python -m iapf.sweep SPEC.yaml` (iapf.sweep).
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence, Union

import numpy as np

from . import _core

__version__: str = _core.__version__

__all__ = [
    "ALGORITHMS", "TABLES", "Diagnostic", "ScenarioError", "Scenario", "RunResult", "Controller",
    "load_scenario", "simulate", "yaml_value", "__version__",
]

#: What --algorithm (and the `algorithm` argument) accepts.
ALGORITHMS = ("A1", "A2", "A3", "A4", "classic_apf", "iapf", "ref27", "iapf_consensus", "robust")
#: The tables of a run, as iapf_sim's CSV files are named (without .csv).
TABLES = ("trajectories", "obstacles", "metrics", "pairs")

#: Columns of the arrays Controller.step() takes (docs/python.md).
MESSAGE_COLUMNS = ("sender", "stamp", "x", "y", "z", "vx", "vy", "vz", "ox", "oy", "oz",
                   "evx", "evy", "evz")
SENSED_COLUMNS = ("id", "x", "y", "z", "vx", "vy", "vz", "velocity_known")
OBSTACLE_COLUMNS = ("shape", "x", "y", "z", "radius", "height", "vx", "vy", "vz", "unused")
OBSTACLE_SHAPES = {"sphere": 0, "cylinder": 1, "hemisphere": 2}


@dataclass(frozen=True)
class Diagnostic:
    """One problem in a scenario: where it came from and what was expected.

    `source` is the file name as given, or the override that set the value (e.g.
    "--set time.dt=-1"); `line` and `column` are 1-based (0 for an override); `path` is the key
    path ("obstacles[2].radius"; empty for a file-level problem). str() is iapf_sim's line,
    ``FILE:LINE:COL: error: KEY.PATH: MESSAGE``.
    """

    source: str
    line: int
    column: int
    path: str
    message: str
    formatted: str

    def __str__(self) -> str:
        return self.formatted


class ScenarioError(ValueError):
    """A scenario file or an override is invalid: every problem, as iapf_sim reports them.

    Attributes: `errors` (list of Diagnostic, in file order), and `file`, `line`, `path`,
    `message` of the first one.
    """

    def __init__(self, file: str, errors: Sequence[Diagnostic]):
        self.errors = list(errors)
        first = self.errors[0]
        self.file, self.line, self.column = first.source, first.line, first.column
        self.path, self.message = first.path, first.message
        n = len(self.errors)
        lines = [str(e) for e in self.errors[:100]]
        if n > 100:
            lines.append(f"... and {n - 100} more errors")
        super().__init__(f"{n} error{'s' if n != 1 else ''} in {file}:\n" + "\n".join(lines))


def yaml_value(v: Any) -> str:
    """A Python value as YAML flow text for an override: numbers (inf and nan too), bools,
    None, strings (as YAML text, like the value of --set: "[1, 2, 3]" is a list), and lists,
    tuples, numpy arrays and dicts of those."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if math.isnan(f):
            return ".nan"
        if math.isinf(f):
            return ".inf" if f > 0 else "-.inf"
        return repr(f)
    if isinstance(v, str):
        return v
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{k}: {yaml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(yaml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write a {type(v).__name__} as a scenario value: {v!r}")


Overrides = Union[Mapping[str, Any], Iterable[str], None]


def _override_list(overrides: Overrides) -> list[tuple[str, str, str, bool]]:
    out = []
    if overrides is None:
        return out
    if isinstance(overrides, str):
        overrides = [overrides]
    if isinstance(overrides, Mapping):
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise TypeError(f"override keys are key paths (str), got {key!r}")
            path, _ = _core.parse_override(f"{key}=0")  # checks the path's syntax only
            text = yaml_value(value)
            out.append((path, text, f"--set {key}={text}", True))
    else:
        for item in overrides:
            if not isinstance(item, str):
                raise TypeError(f"overrides: expected 'KEY.PATH=VALUE' strings or a mapping, "
                                f"got {item!r}")
            path, text = _core.parse_override(item)
            out.append((path, text, f"--set {item}", True))
    return out


class Scenario:
    """A validated scenario: what iapf_sim would simulate. Make one with load_scenario()."""

    def __init__(self, core: "_core.Scenario", overrides: list[tuple[str, str, str, bool]]):
        self._core = core
        self._overrides = overrides

    name = property(lambda self: self._core.name, doc="The scenario's `name`.")
    file = property(lambda self: self._core.file, doc="The file it was read from.")
    uav_count = property(lambda self: self._core.uav_count, doc="Number of UAVs.")
    obstacle_count = property(lambda self: self._core.obstacle_count, doc="Number of obstacles.")
    dt = property(lambda self: self._core.dt, doc="time.dt [s].")
    duration = property(lambda self: self._core.duration, doc="time.duration [s].")
    record_interval = property(lambda self: self._core.record_interval,
                               doc="time.record_interval [s] (0: every step).")
    algorithm = property(lambda self: self._core.algorithm, doc="The algorithm (A1..A4, robust).")

    @property
    def uavs(self) -> list[dict]:
        """Every UAV: id (1-based), position and velocity at t = 0, target, formation_offset,
        expected_velocity (numpy arrays of 3)."""
        return _core.uavs(self._core)

    @property
    def overrides(self) -> dict[str, str]:
        """The overrides applied, {key path: YAML text}, in order."""
        return {p: v for p, v, _, _ in self._overrides}

    def controller(self, uav: int, dtype: Any = "float64") -> "Controller":
        """UAV `uav`'s (1-based id) on-board controller, in float64 or float32."""
        return Controller(self, uav, dtype)

    def simulate(self, **kwargs: Any) -> "RunResult":
        """simulate(self, **kwargs)."""
        return simulate(self, **kwargs)

    def __repr__(self) -> str:
        return (f"<iapf.Scenario {self.name!r} from {self.file!r}: {self.uav_count} UAVs, "
                f"{self.obstacle_count} obstacles, {self.algorithm}, dt {self.dt} s, "
                f"duration {self.duration} s>")


def load_scenario(file: Union[str, os.PathLike], overrides: Overrides = None, *,
                  algorithm: str | None = None, duration: float | None = None,
                  dt: float | None = None, record_interval: float | None = None) -> Scenario:
    """Reads, overrides and validates a scenario file exactly as iapf_sim does.

    overrides: {key path: value} (values as Python objects: 10, [0, 0, 10], "barrier", inf) or
    iapf_sim --set strings ("time.dt=0.01"). algorithm, duration, dt, record_interval: like the
    CLI's options of those names, applied after the overrides.
    Raises ScenarioError (every problem, with file, line and key path) when anything is
    invalid, ValueError for a malformed key path, TypeError for a value that has no YAML form.
    """
    file = os.fspath(file)
    ov = _override_list(overrides)
    if algorithm is not None:
        ov.append(("algorithm", str(algorithm), f"--algorithm {algorithm}", False))
    for key, name, value in (("time.duration", "--duration", duration), ("time.dt", "--dt", dt),
                             ("time.record_interval", "--record-interval", record_interval)):
        if value is not None:
            text = yaml_value(value)
            ov.append((key, text, f"{name} {text}", True))
    core, errors = _core.load(file, ov)
    if core is None:
        raise ScenarioError(file, [Diagnostic(*e) for e in errors])
    return Scenario(core, ov)


class RunResult:
    """One run: the four tables (numpy columns; DataFrames with the CSV's column names), the
    summary (summary.json as a dict) and the run's counts."""

    def __init__(self, scenario: Scenario, raw: dict):
        self.scenario = scenario
        #: {table: {column: numpy array (float64, int64) or list of str}}, CSV column order.
        self.columns: dict[str, dict[str, Any]] = raw["tables"]
        #: summary.json of the run, as a dict (docs/metrics.md).
        self.summary: dict = json.loads(raw["summary_json"])
        self.summary_json: str = raw["summary_json"]
        self.records: int = raw["records"]
        self.steps: int = raw["steps"]
        #: What iapf_sim --check would report (empty: the check passes).
        self.check_failures: list[str] = list(raw["check_failures"])
        #: Seconds spent simulating and recording (not loading).
        self.wall_seconds: float = raw["wall_seconds"]
        self._frames: dict[str, Any] = {}

    def table(self, name: str):
        """The table `name` (trajectories, obstacles, metrics, pairs) as a pandas DataFrame."""
        if name not in TABLES:
            raise KeyError(f"no table {name!r}; expected one of {', '.join(TABLES)}")
        if name not in self.columns:
            raise KeyError(f"table {name!r} was not recorded (simulate(..., tables=...))")
        if name not in self._frames:
            import pandas as pd
            self._frames[name] = pd.DataFrame(self.columns[name])
        return self._frames[name]

    trajectories = property(lambda self: self.table("trajectories"),
                            doc="trajectories.csv as a DataFrame.")
    obstacles = property(lambda self: self.table("obstacles"), doc="obstacles.csv as a DataFrame.")
    metrics = property(lambda self: self.table("metrics"), doc="metrics.csv as a DataFrame.")
    pairs = property(lambda self: self.table("pairs"), doc="pairs.csv as a DataFrame.")

    def _per_uav(self, cols: Sequence[str]) -> np.ndarray:
        c = self.columns["trajectories"]
        n = self.scenario.uav_count
        data = np.stack([c[k] for k in cols], axis=1)
        return data.reshape(len(c["t"]) // n, n, len(cols))

    @property
    def times(self) -> np.ndarray:
        """The recorded times [s], shape (records,)."""
        return self.columns["trajectories"]["t"][:: self.scenario.uav_count].copy()

    @property
    def positions(self) -> np.ndarray:
        """Positions [m], shape (records, uavs, 3): positions[k, i] is UAV i + 1 at times[k]."""
        return self._per_uav(("x", "y", "z"))

    @property
    def velocities(self) -> np.ndarray:
        """Velocities [m/s], shape (records, uavs, 3)."""
        return self._per_uav(("vx", "vy", "vz"))

    @property
    def controls(self) -> np.ndarray:
        """Control inputs u [m/s^2], shape (records, uavs, 3)."""
        return self._per_uav(("ux", "uy", "uz"))

    def __repr__(self) -> str:
        return (f"<iapf.RunResult {self.scenario.name!r}: {self.steps} steps, {self.records} "
                f"records, {self.wall_seconds:.3g} s>")


def simulate(scenario: Scenario, *, threads: int = 0, pairs: str = "auto",
             tables: Iterable[str] = TABLES) -> RunResult:
    """Runs the scenario to its end (every UAV arrived, or time.duration) and records what
    iapf_sim writes: the rows of `tables` at t = 0, every time.record_interval and at the last
    step, and the summary. The GIL is released meanwhile (other Python threads run); Ctrl-C
    stops it with KeyboardInterrupt.

    threads: as iapf_sim --threads (0: all hardware threads; results are identical whatever
    the number). pairs: as --pairs (all, linked, none, auto). tables: which tables to keep
    (fewer is faster; the summary is always computed).
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate() needs an iapf.Scenario (from load_scenario()), got "
                        f"{type(scenario).__name__}")
    if isinstance(tables, str):
        tables = [tables]
    if not isinstance(threads, (int, np.integer)) or isinstance(threads, bool) or \
            not 0 <= threads <= 1024:
        raise ValueError(f"threads: expected an integer from 0 to 1024 (0: all hardware "
                         f"threads), got {threads!r}")
    raw = _core.run(scenario._core, int(threads), pairs, list(tables), scenario.file)
    return RunResult(scenario, raw)


class Controller:
    """One UAV's on-board controller (iapf::Controller) in float64 or float32.

    step(t, state, messages=None, sensed=None, obstacles=None, out=None) -> u [m/s^2]:
      state      [x, y, z, vx, vy, vz] (6,)
      messages   (k, 14): MESSAGE_COLUMNS, one row per neighbour message received
      sensed     (m, 8): SENSED_COLUMNS, one row per UAV sensed on board
      obstacles  (o, 10): OBSTACLE_COLUMNS (shape codes: OBSTACLE_SHAPES)
      out        optional array (3,) of the controller's dtype: u is written there, None returned
    step_buffers(t, messages=0, sensed=0, obstacles=0) -> u: the same on buffers the controller
    owns (reserve(k, m, o), then write into .state, .messages[:k], .sensed[:m], .obstacles[:o]):
    no conversion and no allocation; returns .u, the same array every call.
    Arrays of the controller's dtype (and C order) are used without a copy. The robust
    algorithm keeps its escape memory between steps (reset() clears it), as on board.
    """

    def __init__(self, scenario: Scenario, uav: int, dtype: Any = "float64"):
        dt = np.dtype(dtype)
        if dt == np.float64:
            self._c = _core.Controller64(scenario._core, int(uav))
        elif dt == np.float32:
            self._c = _core.Controller32(scenario._core, int(uav))
        else:
            raise TypeError(f"dtype: expected float64 or float32, got {dt}")
        self.dtype = dt
        #: step(t, state, messages=None, sensed=None, obstacles=None, out=None): the C++ object's
        #: bound method (no Python layer in between).
        self.step = self._c.step
        #: step_buffers(t, messages=0, sensed=0, obstacles=0): step() on the in-place buffers
        #: (state, messages, sensed, obstacles; u written into `u`): the fastest call.
        self.step_buffers = self._c.step_buffers

    def reserve(self, messages: int = 0, sensed: int = 0, obstacles: int = 0) -> None:
        """Allocates the in-place buffers for up to this many rows (see step_buffers)."""
        self._c.reserve(messages, sensed, obstacles)

    state = property(lambda self: self._c.state, doc="In-place buffer (6,): x, y, z, vx, vy, vz.")
    u = property(lambda self: self._c.u, doc="In-place buffer (3,) that step_buffers() fills.")
    messages = property(lambda self: self._c.messages, doc="In-place buffer (k, 14).")
    sensed = property(lambda self: self._c.sensed, doc="In-place buffer (m, 8).")
    obstacles = property(lambda self: self._c.obstacles, doc="In-place buffer (o, 10).")

    def last_output(self) -> dict:
        """The last step's parts (consensus, attractive, repulsive, inter_uav), flags and
        message counts."""
        return self._c.last_output()

    def reset(self) -> None:
        """Forgets the robust algorithm's escape memory."""
        self._c.reset()

    def time_steps(self, *args: Any, **kwargs: Any) -> float:
        """Seconds per step of n steps inside C++ (the benchmark reference)."""
        return self._c.time_steps(*args, **kwargs)

    id = property(lambda self: self._c.id, doc="The UAV id (1-based).")
    neighbours = property(lambda self: self._c.neighbours, doc="Ids it receives from.")
    algorithm = property(lambda self: self._c.algorithm, doc="The algorithm's name.")
    max_acceleration = property(lambda self: self._c.max_acceleration,
                                doc="The output's magnitude limit [m/s^2].")

    def __repr__(self) -> str:
        return f"<iapf.Controller UAV {self.id}, {self.algorithm}, {self.dtype}>"
