"""python -m iapf.sweep: a 2-worker local cluster on loopback, resume, missions, plots, bad
specs."""
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import iapf
from iapf import sweep


def write_spec(tmp_path, text, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


GRID_SPEC = """\
    scenario: {root}/scenarios/diamond.yaml
    algorithms: [A4, robust]
    seeds: {{count: 2, start: 5}}
    seed_keys: [sensing.seed]
    set: {{time.duration: 20, sensing.position_noise: 0.2}}
    grid:
      controller.velocity_damping: [0.5, 1.0]
    trajectories: true
    out: out
    plot: {{metric: min_separation.distance, parameter: controller.velocity_damping}}
"""


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory, root):
    tmp = tmp_path_factory.mktemp("grid")
    spec = write_spec(tmp, GRID_SPEC.format(root=root))
    status = sweep.main([str(spec), "--workers", "2", "--batch", "1", "--quiet"])
    return spec, tmp / "out", status


def test_sweep_on_two_local_workers(grid_run, root):
    spec, out, status = grid_run
    assert status == 0
    df = pd.read_parquet(out / "results.parquet")
    assert len(df) == 2 * 2 * 2
    assert set(df.status) == {"ok"}
    assert df.run_id.is_unique
    # every combination once
    combos = set(zip(df.algorithm, df.seed, df["param:controller.velocity_damping"]))
    assert combos == {(a, s, d) for a in ("A4", "robust") for s in (5, 6) for d in (0.5, 1.0)}
    # two worker processes, on the loopback interface
    assert df.worker.nunique() == 2
    assert all(w.startswith("tcp://127.0.0.1:") for w in df.worker)
    assert (df.wall_seconds > 0).all()
    # each row is the run it names: the same as simulating it here
    for _, r in df.iloc[[0, 5]].iterrows():
        damping = r["param:controller.velocity_damping"]
        sc = iapf.load_scenario(root / "scenarios/diamond.yaml",
                                {"time.duration": 20, "sensing.position_noise": 0.2,
                                 "controller.velocity_damping": damping,
                                 "sensing.seed": int(r.seed)}, algorithm=r.algorithm)
        res = iapf.simulate(sc, threads=1)
        assert r["min_separation.distance"] == res.summary["min_separation"]["distance"]
        assert r["steps"] == res.steps
        assert r["arrived_count"] == sum(u["arrived"] for u in res.summary["uavs"])
        traj = pd.read_parquet(out / "trajectories" / f"{r.run_id}.parquet")
        pd.testing.assert_frame_equal(traj, res.trajectories)
    # the seeds reach the scenario: noisy runs with different seeds differ
    a = df[(df.algorithm == "A4") & (df["param:controller.velocity_damping"] == 1.0)]
    assert a["min_separation.distance"].nunique() == 2
    png = out / "plot_min_separation.distance_vs_controller.velocity_damping.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (out / "parts").exists()


def test_resume_skips_finished_runs(grid_run, capsys):
    spec, out, _ = grid_run
    before = pd.read_parquet(out / "results.parquet")
    # nothing to do: the rows (and their wall times) stay as they were
    assert sweep.main([str(spec), "--workers", "1", "--quiet"]) == 0
    assert "8 already finished, 0 to run" in capsys.readouterr().err
    again = pd.read_parquet(out / "results.parquet")
    pd.testing.assert_frame_equal(before, again)
    # an interrupted sweep: only 3 rows were written; the other 5 run, the 3 are kept
    sweep._write_parquet(before.iloc[:3], out / "results.parquet")
    assert sweep.main([str(spec), "--workers", "2", "--quiet"]) == 0
    assert "3 already finished, 5 to run" in capsys.readouterr().err
    after = pd.read_parquet(out / "results.parquet")
    assert len(after) == 8 and set(after.run_id) == set(before.run_id)
    kept = after.set_index("run_id").loc[before.run_id[:3], "wall_seconds"]
    assert np.array_equal(kept.to_numpy(), before.wall_seconds[:3].to_numpy())
    # a failed run is run again; parts/ from a killed sweep are read too
    failed = before.iloc[3:4].copy()
    failed["status"] = "error"
    sweep._write_parquet(pd.concat([before.iloc[:3], failed]), out / "results.parquet")
    (out / "parts").mkdir()
    sweep._write_parquet(before.iloc[4:], out / "parts" / "part-000000.parquet")
    assert sweep.main([str(spec), "--workers", "1", "--quiet"]) == 0
    assert "7 already finished, 1 to run" in capsys.readouterr().err
    # --fresh: everything again
    assert sweep.main([str(spec), "--workers", "2", "--fresh", "--quiet"]) == 0
    assert "0 already finished, 8 to run" in capsys.readouterr().err


def test_existing_scheduler_and_missions(tmp_path, root):
    from dask.distributed import LocalCluster
    spec = write_spec(tmp_path, """\
        missions: {count: 2, seed: 11, envelope: {max_obstacles: 4, max_moving: 1}}
        algorithms: [robust]
        sample:
          count: 2
          seed: 1
          keys:
            controller.robust.cruise_speed: {uniform: [6.0, 9.0]}
        set: {time.duration: 15}
        out: m
    """)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        assert sweep.main([str(spec), "--scheduler", cluster.scheduler_address, "--quiet"]) == 0
    df = pd.read_parquet(tmp_path / "m" / "results.parquet")
    assert len(df) == 4 and set(df.status) == {"ok"}
    assert sorted(set(df["mission.mission"])) == [0, 1]
    speeds = df["param:controller.robust.cruise_speed"]
    assert speeds.nunique() == 2 and speeds.between(6.0, 9.0).all()
    assert (df["mission.n"] == df["uav_count"]).all()
    assert len(list((tmp_path / "m" / "missions").glob("mission-11-*.json"))) == 2
    # the same spec expands to the same runs (seeded sample, deterministic missions)
    assert [t.run_id for t in sweep.load_spec(spec).tasks] == \
        [t.run_id for t in sweep.load_spec(spec).tasks]


BAD_SPECS = [
    ("scenario: {root}/scenarios/diamond.yaml\nalgoritms: [A4]\n", 2, "algoritms",
     "unknown key (did you mean 'algorithms'?)"),
    ("scenario: {root}/scenarios/diamond.yaml\nalgorithms: [A4, A5]\n", 2, "algorithms[1]",
     "expected one of A1"),
    ("scenario: {root}/scenarios/nope.yaml\n", 1, "scenario", "no such file"),
    ("algorithms: [A4]\n", 1, "scenario", "expected exactly one of `scenario`"),
    ("scenario: {root}/scenarios/diamond.yaml\ngrid:\n  controller.velocity_damping: 0.5\n", 3,
     "grid.controller.velocity_damping", "expected a non-empty list of values, got the number"),
    ("scenario: {root}/scenarios/diamond.yaml\ngrid:\n  controller.velocity_damping: [1, -1]\n", 3,
     "grid.controller.velocity_damping",
     "controller.velocity_damping=-1, seed 0 has an invalid scenario: --set "
     "controller.velocity_damping=-1: error: controller.velocity_damping: must be"),
    ("scenario: {root}/scenarios/diamond.yaml\ngrid:\n  controler.gains.gamma1: [1]\n", 3,
     "grid.controler.gains.gamma1", "unknown key"),
    ("scenario: {root}/scenarios/diamond.yaml\nseeds: {{count: 0}}\n", 2, "seeds.count",
     "expected an integer >= 1, got the number 0"),
    ("scenario: {root}/scenarios/diamond.yaml\nsample:\n  count: 3\n  seed: 1\n  keys:\n"
     "    controller.velocity_damping: {{normal: [0, 1]}}\n", 6,
     "sample.keys.controller.velocity_damping", "expected one of {{uniform: [lo, hi]}}"),
    ("scenario: {root}/scenarios/diamond.yaml\nsample:\n  count: 3\n  seed: 1\n  keys:\n"
     "    controller.velocity_damping: {{uniform: [2, 1]}}\n", 6,
     "sample.keys.controller.velocity_damping.uniform", "expected lo <= hi"),
    ("scenario: {root}/scenarios/diamond.yaml\ngrid: {{a.b: [1]}}\nplot: {{metric: x, "
     "parameter: c}}\n", 3, "plot[0].parameter", "expected a swept key"),
    ("missions: {{count: 2, envelope: {{max_obstacle: 3}}}}\n", 1,
     "missions.envelope.max_obstacle", "unknown key (expected max_obstacles"),
    ("scenario: [1, 2\n", 2, "", "not valid YAML"),
    ("- 1\n- 2\n", 1, "", "expected a map of sweep settings"),
]


@pytest.mark.parametrize("k", range(len(BAD_SPECS)))
def test_bad_specs_are_clear_errors(k, tmp_path, root, capsys):
    text, line, key, message = BAD_SPECS[k]
    spec = write_spec(tmp_path, text.format(root=root))
    assert sweep.main([str(spec), "--workers", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    where = f"{spec}:{line}" if line else f"{spec}"
    prefix = f"iapf.sweep: {where}: error: {key}: " if key else f"iapf.sweep: {where}: error: "
    assert err.startswith(prefix), err
    assert message.format() in err, err
    assert not (tmp_path / "runs" / "spec" / "results.parquet").exists()
    assert not (tmp_path / "runs" / "spec" / "parts").exists()


def test_plot_command(grid_run, tmp_path, capsys):
    _, out, _ = grid_run
    target = tmp_path / "p.png"
    assert sweep.main(["plot", str(out), "steps", "controller.velocity_damping", "--out",
                       str(target)]) == 0
    assert target.stat().st_size > 10_000
    assert sweep.main(["plot", str(out), "min_separaton.distance",
                       "controller.velocity_damping"]) == 2
    assert "did you mean min_separation.distance" in capsys.readouterr().err
    assert sweep.main(["plot", str(out), "steps", "controller.gains.gamma1"]) == 2
    assert "swept: controller.velocity_damping" in capsys.readouterr().err
    assert sweep.main(["plot", str(tmp_path), "steps", "x"]) == 2


def test_unreachable_scheduler_is_a_clear_error(tmp_path, root, capsys):
    import socket
    with socket.socket() as s:  # a free port with nothing listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec = write_spec(tmp_path, f"scenario: {root}/scenarios/diamond.yaml\nout: o\n")
    assert sweep.main([str(spec), "--scheduler", f"tcp://127.0.0.1:{port}", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert f"cannot run on the scheduler at tcp://127.0.0.1:{port}" in err, err
    assert not (tmp_path / "o" / "results.parquet").exists()
    assert not (tmp_path / "o" / "parts").exists()


def test_the_documented_spec(root):
    """docs/python.md's spec is examples/sweep.yaml, and it expands as the docs say."""
    import re
    import yaml
    doc = (root / "docs" / "python.md").read_text()
    block = re.search(r"```yaml\n# SPEC.yaml.*?\n(.*?)```", doc, re.S).group(1)
    example = root / "examples" / "sweep.yaml"
    assert yaml.safe_load(block) == yaml.safe_load(example.read_text())
    spec = sweep.load_spec(example)
    assert len(spec.tasks) == 3 * 20 * 2 * 5
    assert {t.algorithm for t in spec.tasks} == {"A4", "robust"}
    delays = {t.params["communication.delay"] for t in spec.tasks}
    assert len(delays) == 20 and all(0.0 <= d <= 0.3 for d in delays)
    assert spec.plots == [("min_separation.distance", "controller.velocity_damping")]
    assert not spec.out.exists()  # loading a spec writes nothing
