"""pytest fixtures of the iapf module's tests (ctest: python.*, tests/cmake/python_module.cmake).

Environment: IAPF_SIM, the iapf_sim binary to compare with (default <repo>/build/iapf_sim);
PYTHONPATH must reach the package (ctest sets <build>/python, or it is pip-installed).
"""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def iapf_sim() -> str:
    sim = os.environ.get("IAPF_SIM") or str(ROOT / "build" / "iapf_sim")
    if not os.access(sim, os.X_OK):
        pytest.fail(f"no iapf_sim at {sim} (set IAPF_SIM)")
    return sim


def run_cli(sim, scenario, out, *args):
    """iapf_sim SCENARIO --out OUT ARGS...; returns the CompletedProcess."""
    return subprocess.run([sim, str(scenario), "--out", str(out), "--quiet", *map(str, args)],
                          capture_output=True, text=True, timeout=300)
