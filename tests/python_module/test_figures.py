"""tools/python_figures.py: Fig. 4-6 from Python are the figures plot_run.py draws from the
CLI's CSV files, pixel for pixel."""
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, run_cli

matplotlib = pytest.importorskip("matplotlib")
import matplotlib.image  # noqa: E402

TOOL = ROOT / "tools" / "python_figures.py"
NAMES = ("fig4_trajectories.png", "fig5_relative_position.png", "fig6_velocity.png")


def test_python_figures_equal_plot_run_on_the_cli_output(tmp_path, iapf_sim):
    scenario = ROOT / "scenarios" / "diamond_crossing.yaml"
    p = run_cli(iapf_sim, scenario, tmp_path / "cli", "--pairs", "all")
    assert p.returncode == 0, p.stderr
    p = subprocess.run([sys.executable, str(ROOT / "tools" / "plot_run.py"), str(tmp_path / "cli"),
                        "--out", str(tmp_path / "csv_figs"), "--only", "fig4,fig5,fig6"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    p = subprocess.run([sys.executable, str(TOOL), str(scenario), "--out", str(tmp_path / "py")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == [str(tmp_path / "py" / n) for n in NAMES]
    for name in NAMES:
        mine = matplotlib.image.imread(tmp_path / "py" / name)
        theirs = matplotlib.image.imread(tmp_path / "csv_figs" / name)
        assert mine.shape == theirs.shape and mine.shape[0] > 300
        assert mine.std() > 0.05, f"{name} is blank"
        differ = np.any(mine != theirs, axis=-1).mean()
        # The CSV has 9 significant digits, Python full doubles: a line may move by a pixel.
        assert differ < 0.002, f"{name}: {differ:.2%} of the pixels differ"


def test_python_figures_bad_input(tmp_path):
    p = subprocess.run([sys.executable, str(TOOL), str(ROOT / "scenarios" / "diamond.yaml"),
                        "--set", "time.dt=-1", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "--set time.dt=-1: error: time.dt: must be" in p.stderr
    assert not list(tmp_path.iterdir())
