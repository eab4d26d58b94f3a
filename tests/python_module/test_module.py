"""iapf from Python against iapf_sim: the same tables, summary and errors; the controllers."""
import csv
import json
import math
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import iapf
from conftest import run_cli


def csv_text(v):
    """A value as iapf_sim writes it: 9 significant digits (std::to_chars general, like %.9g),
    integers as integers, an empty field for a NaN height."""
    if isinstance(v, (str,)):
        return v
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    f = float(v)
    if math.isnan(f):
        return "nan"
    return "%.9g" % f


def assert_table_equals_csv(result, table, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = result.columns[table]
    assert list(cols) == header, f"{table}: columns differ from {path}'s header"
    assert list(result.table(table).columns) == header
    n = len(cols[header[0]])
    assert n == len(body), f"{table}: {n} rows in Python, {len(body)} in {path}"
    assert n > 0
    for c, name in enumerate(header):
        mine = [csv_text(v) for v in cols[name]]
        theirs = [r[c] for r in body]
        if table == "obstacles" and name == "height":
            mine = ["" if m == "nan" else m for m in mine]
        bad = [k for k in range(n) if mine[k] != theirs[k]]
        assert not bad, (f"{table}.{name}: row {bad[0]}: Python {mine[bad[0]]!r}, "
                         f"CSV {theirs[bad[0]]!r} ({len(bad)} rows differ)")


CASES = {
    "diamond": ("scenarios/diamond.yaml", {}, [], {}),
    "crossing_robust_linked": (
        "scenarios/diamond_crossing.yaml",
        {"controller.velocity_damping": 0.5, "time.record_interval": 0.25},
        ["--set", "controller.velocity_damping=0.5", "--set", "time.record_interval=0.25",
         "--algorithm", "robust", "--pairs", "linked"],
        {"algorithm": "robust", "pairs": "linked"}),
    "diamond_radio": (
        "scenarios/diamond.yaml",
        {"communication": {"delay": 0.1, "loss": 0.2, "seed": 7}, "time.duration": 40},
        ["--set", "communication={delay: 0.1, loss: 0.2, seed: 7}", "--duration", "40",
         "--threads", "2"],
        {"threads": 2}),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_tables_and_summary_equal_the_cli(case, root, iapf_sim, tmp_path):
    file, overrides, cli_args, opts = CASES[case]
    scenario = root / file
    p = run_cli(iapf_sim, scenario, tmp_path, *cli_args)
    assert p.returncode == 0, p.stderr
    sc = iapf.load_scenario(scenario, overrides, algorithm=opts.get("algorithm"))
    res = iapf.simulate(sc, threads=opts.get("threads", 1), pairs=opts.get("pairs", "auto"))
    for table in iapf.TABLES:
        assert_table_equals_csv(res, table, tmp_path / f"{table}.csv")
    with open(tmp_path / "summary.json") as f:
        assert res.summary == json.load(f)
    assert res.records == len(res.times)
    assert res.positions.shape == (res.records, sc.uav_count, 3)
    k = res.records // 2
    row = res.trajectories[(res.trajectories.t == res.times[k]) & (res.trajectories.uav == 2)]
    assert np.array_equal(res.positions[k, 1], row[["x", "y", "z"]].to_numpy()[0])


def cli_errors(stderr):
    return [line for line in stderr.splitlines() if not line.startswith("iapf_sim: ")]


def test_every_invalid_fixture_gives_the_cli_errors(root, iapf_sim, tmp_path):
    fixtures = sorted((root / "tests/cli/invalid").glob("*.yaml"))
    assert len(fixtures) >= 50
    compared = 0
    for f in fixtures:
        p = run_cli(iapf_sim, f, tmp_path / f.stem, "--duration", "0.1")
        if p.returncode == 0:  # invalid only with the CLI options its test adds: valid here too
            iapf.load_scenario(f, duration=0.1)
            continue
        assert p.returncode == 2, f"{f.name}: iapf_sim exit {p.returncode}"
        compared += 1
        with pytest.raises(iapf.ScenarioError) as info:
            iapf.load_scenario(f, duration=0.1)
        e = info.value
        expected = cli_errors(p.stderr)
        assert [str(d) for d in e.errors[:100]] == expected, f.name
        assert e.file == e.errors[0].source and e.path == e.errors[0].path
        assert isinstance(e, ValueError)
    assert compared >= 0.9 * len(fixtures)


def test_override_errors_name_the_override_like_the_cli(root, iapf_sim, tmp_path):
    scenario = root / "scenarios/diamond.yaml"
    p = run_cli(iapf_sim, scenario, tmp_path, "--set", "time.dt=-1", "--set",
                "controller.repulsive.d_mni=3", "--algorithm", "A9")
    assert p.returncode == 2
    # the CLI refuses --algorithm A9 before loading; the scenario's errors without it:
    p = run_cli(iapf_sim, scenario, tmp_path, "--set", "time.dt=-1", "--set",
                "controller.repulsive.d_mni=3")
    with pytest.raises(iapf.ScenarioError) as info:
        iapf.load_scenario(scenario, ["time.dt=-1", "controller.repulsive.d_mni=3"])
    assert [str(d) for d in info.value.errors] == cli_errors(p.stderr)
    with pytest.raises(iapf.ScenarioError) as info:
        iapf.load_scenario(scenario, {"time.dt": -1.0})
    d = info.value.errors[0]
    assert (d.source, d.line, d.path) == ("--set time.dt=-1.0", 0, "time.dt")
    assert "must be" in d.message
    with pytest.raises(iapf.ScenarioError) as info:
        iapf.load_scenario(scenario, algorithm="A9")
    assert info.value.path == "algorithm" and "expected A1, A2" in info.value.message


def test_file_line_and_key_path(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(Path(iapf.__file__).resolve().parents[0].joinpath("__init__.py").read_text()
                   [:0] + "name: x\ntime:\n  dt: 0.05\n  duration: -3\nuavs: []\n")
    with pytest.raises(iapf.ScenarioError) as info:
        iapf.load_scenario(bad)
    paths = {(d.path, d.line) for d in info.value.errors}
    assert ("time.duration", 4) in paths
    assert all(d.source == str(bad) for d in info.value.errors)
    with pytest.raises(iapf.ScenarioError) as info:
        iapf.load_scenario(tmp_path / "missing.yaml")
    assert "cannot" in info.value.message or "No such" in info.value.message


def test_bad_arguments_are_clear_errors(root):
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml", {"time.duration": 1})
    with pytest.raises(ValueError, match="pairs: expected"):
        iapf.simulate(sc, pairs="some")
    with pytest.raises(ValueError, match="unknown table 'trajectory'"):
        iapf.simulate(sc, tables=["trajectory"])
    with pytest.raises(ValueError, match="threads"):
        iapf.simulate(sc, threads=-1)
    with pytest.raises(ValueError, match="KEY.PATH=VALUE|key"):
        iapf.load_scenario(root / "scenarios/diamond.yaml", ["time.dt"])
    with pytest.raises(TypeError, match="cannot write"):
        iapf.load_scenario(root / "scenarios/diamond.yaml", {"time.dt": object()})
    with pytest.raises(IndexError, match="from 1 to 4"):
        sc.controller(5)
    with pytest.raises(TypeError, match="float64 or float32"):
        sc.controller(1, dtype="int32")
    r = iapf.simulate(sc, tables=["metrics"])
    with pytest.raises(KeyError, match="not recorded"):
        r.trajectories


def test_simulate_releases_the_gil(root):
    # dt 0.001 s: ~80 000 steps, ~0.15 s on this VM (dt 0.005 s took 48 ms once the diamond's
    # step got faster, too short to tell a released GIL from a held one).
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml", {"time.dt": 0.001})
    ticks = 0
    done = threading.Event()

    def work():
        iapf.simulate(sc, threads=1, tables=[])
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.05, "the run was too short to tell"
    # With the GIL held for the whole run, the loop above could not tick until it ended.
    assert ticks >= 0.25 * elapsed / 0.0011, f"{ticks} ticks in {elapsed:.3f} s"


def test_keyboard_interrupt_stops_a_run(root):
    """Ctrl-C during simulate(): _thread.interrupt_main() trips the same flag as SIGINT."""
    import _thread
    # The whole 300 s at dt 0.0005 s (600 000 steps, ~1 s here): stopping at arrival, the run
    # ended before the timer once the diamond's step got faster (0.27 s).
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml",
                            {"time.dt": 0.0005, "time.duration": 300,
                             "stop.when_all_arrived": False})
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        iapf.simulate(sc, threads=1, tables=[])
    timer.join()
    assert time.perf_counter() - start < 2.0


# ---- controllers -----------------------------------------------------------------------------

def step_inputs(res, sc_file, k, dtype):
    """UAV inputs at record k, rebuilt from a run's full-precision columns: what the simulator
    gave each controller (ideal radio, no sensing noise, every other UAV sensed)."""
    tr = res.columns["trajectories"]
    n = res.scenario.uav_count
    rows = slice(k * n, (k + 1) * n)
    t = tr["t"][k * n]
    pos = np.stack([tr["x"][rows], tr["y"][rows], tr["z"][rows]], axis=1)
    vel = np.stack([tr["vx"][rows], tr["vy"][rows], tr["vz"][rows]], axis=1)
    ob = res.columns["obstacles"]
    latest = {}
    for i in range(len(ob["t"])):
        if ob["t"][i] <= t + 1e-12:
            latest[int(ob["obstacle"][i])] = i
    obstacles = np.array([[iapf.OBSTACLE_SHAPES[ob["type"][i]], ob["x"][i], ob["y"][i], ob["z"][i],
                           ob["radius"][i], 1.0 if math.isnan(ob["height"][i]) else ob["height"][i],
                           ob["vx"][i], ob["vy"][i], ob["vz"][i], 0.0]
                          for _, i in sorted(latest.items())], dtype=dtype)
    return t, pos, vel, obstacles


def offsets_of(sc):
    """Each UAV's formation offset and expected velocity, as its messages carry them."""
    return [np.concatenate([u["formation_offset"], u["expected_velocity"]]) for u in sc.uavs]


def controller_step(ctl, t, pos, vel, obstacles, offsets, dtype, uav):
    n = len(pos)
    msgs = np.array([[j + 1, t, *pos[j], *vel[j], *offsets[j]]
                     for j in range(n) if j + 1 in ctl.neighbours], dtype=dtype)
    sensed = np.array([[j + 1, *pos[j], *vel[j], 1] for j in range(n) if j != uav - 1],
                      dtype=dtype)
    state = np.concatenate([pos[uav - 1], vel[uav - 1]]).astype(dtype)
    return ctl.step(dtype(t), state, msgs.reshape(-1, 14), sensed, obstacles)


def test_controller_step_equals_the_simulators(root):
    """Controller64.step on the state the simulator had gives exactly the u it recorded."""
    file = root / "scenarios/diamond.yaml"
    sc = iapf.load_scenario(file, {"time.duration": 60})
    res = iapf.simulate(sc, threads=1)
    offsets = offsets_of(sc)
    ctls = [sc.controller(i + 1) for i in range(sc.uav_count)]
    tr = res.columns["trajectories"]
    checked = 0
    for k in range(0, res.records - 1, 7):
        t, pos, vel, obstacles = step_inputs(res, file, k, np.float64)
        for i, ctl in enumerate(ctls):
            u = controller_step(ctl, t, pos, vel, obstacles, offsets, np.float64, i + 1)
            row = k * sc.uav_count + i
            recorded = np.array([tr["ux"][row], tr["uy"][row], tr["uz"][row]])
            assert np.array_equal(u, recorded), (t, i + 1, u, recorded)
            checked += 1
    assert checked >= 4 * 15


def test_float_and_double_controllers_agree(root):
    file = root / "scenarios/diamond.yaml"
    sc = iapf.load_scenario(file, {"time.duration": 60})
    res = iapf.simulate(sc, threads=1)
    offsets = offsets_of(sc)
    tr = res.columns["trajectories"]
    worst = 0.0
    for uav in range(1, sc.uav_count + 1):
        c64, c32 = sc.controller(uav), sc.controller(uav, dtype=np.float32)
        assert c32.dtype == np.float32 and c32.neighbours == c64.neighbours
        for k in range(0, res.records - 1, 5):
            if tr["barrier"][k * sc.uav_count + uav - 1]:
                continue  # a +inf region: both push with max_acceleration, direction may differ
            t, pos, vel, obst = step_inputs(res, file, k, np.float64)
            u64 = controller_step(c64, t, pos, vel, obst, offsets, np.float64, uav)
            u32 = controller_step(c32, t, pos, vel, obst.astype(np.float32), offsets, np.float32,
                                  uav)
            assert u32.dtype == np.float32 and u64.dtype == np.float64
            # float32 rounding of positions ~600 m is ~3e-5 m; the fields' gradients amplify it
            err = np.linalg.norm(u32 - u64) / max(1.0, np.linalg.norm(u64))
            worst = max(worst, err)
    assert worst < 1e-3, worst


def test_controller_buffers_and_out(root):
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml")
    c = sc.controller(1)
    state = np.array([20.0, 480.0, 129.6, 3.5, -3.5, 0.0])
    u = c.step(0.0, state)
    out = np.zeros(3)
    assert c.step(0.0, state, out=out) is None
    assert np.array_equal(out, u) and np.all(np.isfinite(u))
    d = c.last_output()
    assert d["messages_used"] == 0 and d["isolated"] is True  # UAV 1 has links, got nothing
    with pytest.raises(ValueError, match=r"messages: expected an array of shape \(k, 14\)"):
        c.step(0.0, state, np.zeros((1, 13)))
    with pytest.raises(ValueError, match="shape code"):
        c.step(0.0, state, obstacles=np.array([[7.0, 0, 0, 0, 1, 1, 0, 0, 0, 0]]))
    # An id that has no int (NaN, infinite, beyond int's range) is an error, in both dtypes and
    # on both paths (a plain array; a list), before anything reaches the controller.
    for dtype in (np.float64, np.float32):
        cd = sc.controller(1, dtype=dtype)
        for bad in (np.nan, np.inf, -np.inf, 3e9, -3e9):
            msg = np.zeros((1, 14), dtype=dtype)
            msg[0, 0] = bad
            with pytest.raises(ValueError, match=r"messages\[0\]\[0\]: expected a UAV id"):
                cd.step(0.0, state.astype(dtype), msg)
            sen = np.zeros((2, 8), dtype=dtype)
            sen[:, 0] = [2, bad]
            with pytest.raises(ValueError, match=r"sensed\[1\]\[0\]: expected a UAV id"):
                cd.step(0.0, state.astype(dtype), None, sen)
            with pytest.raises(ValueError, match=r"sensed\[1\]\[0\]: expected a UAV id"):
                cd.step(0.0, list(state), None, sen.tolist())
        ok = np.zeros((1, 8), dtype=dtype)
        ok[0, 0] = -1  # "not identified" stays valid
        assert np.all(np.isfinite(cd.step(0.0, state.astype(dtype), None, ok)))
    assert c.time_steps(0.0, state, n=1000) > 0
    # other dtypes, orders and sequences are converted; the result is the same
    wide = np.zeros((6, 2))
    wide[:, 0] = state
    assert np.array_equal(c.step(0.0, wide[:, 0]), u)          # a strided view
    assert np.array_equal(c.step(0.0, list(state)), u)         # a list
    c32 = sc.controller(1, dtype=np.float32)
    assert np.array_equal(c32.step(0.0, state), c32.step(0.0, state.astype(np.float32)))
    with pytest.raises(ValueError, match=r"state: expected an array of shape \(6,\)"):
        c.step(0.0, state[:5])
    with pytest.raises(TypeError, match="out: expected a writable"):
        c.step(0.0, state, out=np.zeros(3, dtype=np.float32))
    with pytest.raises(TypeError, match="state"):
        c.step(0.0, None)


def test_step_buffers_equal_step(root):
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml")
    uavs = sc.uavs
    for dtype in (np.float64, np.float32):
        c = sc.controller(1, dtype=dtype)
        msgs = np.array([[u["id"], 0.0, *u["position"], *u["velocity"], *u["formation_offset"],
                          *u["expected_velocity"]] for u in uavs if u["id"] in c.neighbours],
                        dtype=dtype)
        sensed = np.array([[u["id"], *u["position"], *u["velocity"], 1] for u in uavs[1:]],
                          dtype=dtype)
        obst = np.array([[0, 135.0, 365.0, 95.0, 20.0, 1.0, 0, 0, 0, 0]], dtype=dtype)
        state = np.concatenate([uavs[0]["position"], uavs[0]["velocity"]]).astype(dtype)
        expected = c.step(0.0, state, msgs, sensed, obst)
        c.reserve(messages=4, sensed=4, obstacles=2)
        c.state[:] = state
        c.messages[:2] = msgs
        c.sensed[:3] = sensed
        c.obstacles[:1] = obst
        u = c.step_buffers(0.0, 2, 3, 1)
        assert u is c.u and u.dtype == dtype
        assert np.array_equal(u, expected)
        assert c.last_output()["messages_used"] == 2
        # fewer rows read: a different input, a different command
        assert not np.array_equal(c.step_buffers(0.0, 0, 0, 0), expected)
        with pytest.raises(ValueError, match="reserve"):
            c.step_buffers(0.0, 5, 0, 0)


def step_arrays(sc, c, dtype):
    """UAV 1's inputs of the diamond at t = 0 (2 messages, 3 sensed, 2 obstacles), C order."""
    uavs = sc.uavs
    msgs = np.array([[u["id"], 0.0, *u["position"], *u["velocity"], *u["formation_offset"],
                      *u["expected_velocity"]] for u in uavs if u["id"] in c.neighbours],
                    dtype=dtype)
    sensed = np.array([[u["id"], *u["position"], *u["velocity"], 1] for u in uavs[1:]],
                      dtype=dtype)
    obst = np.array([[0, 135.0, 365.0, 95.0, 20.0, 1.0, 0, 0, 0, 0],
                     [1, 60.0, 420.0, 0.0, 15.0, 150.0, 0, 0, 0, 0]], dtype=dtype)
    state = np.concatenate([uavs[0]["position"], uavs[0]["velocity"]]).astype(dtype)
    return state, msgs, sensed, obst


class _Sub(np.ndarray):
    pass


def test_step_fast_path_equals_the_general_path(root):
    """step() reads plain numpy arrays of its dtype (C order, aligned, native byte order) in
    place (numpy's C API, the fast path) and everything else through the buffer protocol or a
    conversion (the general path): the same u either way, the inputs untouched and not leaked,
    and a new array every call."""
    import sys
    sc = iapf.load_scenario(root / "scenarios/diamond.yaml")
    for dtype in (np.float64, np.float32):
        c = sc.controller(1, dtype=dtype)
        state, msgs, sensed, obst = step_arrays(sc, c, dtype)
        keep = [a.copy() for a in (state, msgs, sensed, obst)]
        refs = [sys.getrefcount(a) for a in (state, msgs, sensed, obst)]
        u = c.step(0.0, state, msgs, sensed, obst)
        assert u.dtype == dtype and u.shape == (3,) and u.flags.c_contiguous
        assert u.flags.writeable and u.flags.owndata and u.base is None
        assert sys.getrefcount(u) == 2  # only `u` holds it
        assert np.all(np.isfinite(u)) and np.any(u != 0)
        others = dtype is np.float64 and np.float32 or np.float64

        def unaligned(a):
            raw = np.zeros(a.nbytes + 1, dtype=np.uint8)
            v = raw[1:].view(a.dtype).reshape(a.shape)
            v[...] = a
            assert not v.flags.aligned
            return v

        def readonly(a):
            a = a.copy()
            a.flags.writeable = False
            return a

        variants = {
            "lists": lambda a: a.tolist(),
            "Fortran order": np.asfortranarray,
            "strided views": lambda a: np.repeat(a, 2, axis=-1)[..., ::2],
            "byte-swapped": lambda a: a.astype(a.dtype.newbyteorder()),
            "a subclass": lambda a: a.view(_Sub),
            "unaligned": unaligned,
            "read-only": readonly,
            "the other dtype": lambda a: a.astype(others),
        }
        for name, f in variants.items():
            args = [f(a) for a in (state, msgs, sensed, obst)]
            # converted to the controller's dtype: what the fast path gets from that conversion
            want = c.step(0.0, *[np.asarray(a, dtype) for a in args])
            assert np.array_equal(c.step(0.0, *args), want), (dtype, name)
            if name != "the other dtype" or dtype is np.float32:  # float64 -> float32 is exact
                assert np.array_equal(want, u), (dtype, name)
        # one argument off the fast path: the call takes the general one, same result
        assert np.array_equal(c.step(0.0, state, msgs.tolist(), sensed, obst), u)
        assert np.array_equal(c.step(0.0, state, msgs, sensed, np.asfortranarray(obst)), u)
        # no rows: None, an empty (0, cols) array, an empty (0,) array or list all mean none
        empty = c.step(0.0, state)
        for none in (np.zeros((0, 14), dtype), np.zeros(0, dtype), []):
            assert np.array_equal(c.step(0.0, state, none), empty)
        assert np.array_equal(c.step(0.0, state, sensed=np.zeros((0, 8), dtype)), empty)
        # out=: a C-contiguous writable array of the dtype, positional or keyword
        out = np.full(3, np.nan, dtype)
        assert c.step(0.0, state, msgs, sensed, obst, out) is None
        assert np.array_equal(out, u)
        out[:] = np.nan
        assert c.step(0.0, state, msgs, sensed, obst, out=out) is None
        assert np.array_equal(out, u)
        for bad in (readonly(out), np.zeros(6, dtype)[::2], np.zeros(3, others),
                    np.zeros(4, dtype), out.astype(out.dtype.newbyteorder()), [0.0, 0.0, 0.0]):
            with pytest.raises(TypeError, match="out: expected a writable"):
                c.step(0.0, state, msgs, sensed, obst, out=bad)
        # the general path's errors, for arrays that pass every fast check but the shape
        with pytest.raises(ValueError, match=r"sensed: expected an array of shape \(k, 8\)"):
            c.step(0.0, state, msgs, np.zeros((3, 9), dtype), obst)
        with pytest.raises(ValueError, match=r"state: expected an array of shape \(6,\)"):
            c.step(0.0, np.zeros((1, 6), dtype))
        with pytest.raises(ValueError, match="shape code"):
            c.step(0.0, state, obstacles=np.array([[3, 0, 0, 0, 1, 1, 0, 0, 0, 0]], dtype))
        # a new array every call, the inputs neither changed nor leaked
        results = [c.step(0.0, state, msgs, sensed, obst) for _ in range(100)]
        assert len({id(r) for r in results}) == 100
        assert all(np.array_equal(r, u) for r in results)
        results[0][:] = 0
        assert np.array_equal(c.step(0.0, state, msgs, sensed, obst), u)
        assert all(np.array_equal(x, k) for x, k in zip((state, msgs, sensed, obst), keep))
        assert [sys.getrefcount(x) for x in (state, msgs, sensed, obst)] == refs


def test_stubs_and_docstrings():
    pkg = Path(iapf.__file__).parent
    stub = (pkg / "_core.pyi").read_text()
    for name in ("class Controller64", "class Controller32", "def load(", "def run(",
                 "def step("):
        assert name in stub, name
    assert "One control step" in stub
    for obj in (iapf.load_scenario, iapf.simulate, iapf.Controller, iapf.RunResult,
                iapf.ScenarioError):
        assert obj.__doc__ and len(obj.__doc__) > 40
