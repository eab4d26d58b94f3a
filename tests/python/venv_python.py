"""Shared by the python.* ctest drivers: find an interpreter with matplotlib, or skip.

The drivers are started by CMake's Python3 (standard library only). Those that need matplotlib
call need_matplotlib(), which re-executes the driver under the repository's .venv/bin/python
(made by scripts/setup-python.sh, the python.setup test) or exits with SKIP_CODE when there is
no such environment (e.g. offline: pip could not install matplotlib).
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.path.join(ROOT, ".venv")
VENV_PYTHON = os.path.join(VENV, "bin", "python")
SKIP_CODE = 77  # SKIP_RETURN_CODE of the python.* tests


def has_matplotlib():
    try:
        import matplotlib  # noqa: F401
        return True
    except ImportError:
        return False


def need_matplotlib():
    if has_matplotlib():
        return
    in_venv = os.path.realpath(sys.prefix) == os.path.realpath(VENV)
    if os.access(VENV_PYTHON, os.X_OK) and not in_venv:
        os.execv(VENV_PYTHON, [VENV_PYTHON, os.path.abspath(sys.argv[0]), *sys.argv[1:]])
    print(f"SKIP: no matplotlib (no {VENV_PYTHON}, or it lacks matplotlib): "
          f"scripts/setup-python.sh could not install tools/requirements.txt (offline?)")
    sys.exit(SKIP_CODE)


class Checks:
    """Collects failures; report() prints them and returns the exit status."""

    def __init__(self, name):
        self.name, self.failures, self.count = name, [], 0

    def check(self, ok, what):
        self.count += 1
        if not ok:
            self.failures.append(what)
            print(f"FAIL: {what}")
        return ok

    def report(self):
        for f in self.failures:
            print(f"{self.name}: FAIL: {f}", file=sys.stderr)
        print(f"{self.name}: {self.count - len(self.failures)} of {self.count} checks passed")
        return 1 if self.failures else 0
