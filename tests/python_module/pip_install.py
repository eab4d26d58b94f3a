"""python.pip_install: `pip install .` builds and installs the module; the installed copy passes
the CLI comparison tests.

    pip_install.py SOURCE_DIR TARGET_DIR BUILD_DIR [COMPILER_LAUNCHER]

Runs `pip install SOURCE_DIR --target TARGET_DIR` without build isolation (the .venv/ has
scikit-build-core and nanobind) and with scikit-build-core's build folder BUILD_DIR, kept between
runs so that a second install recompiles only what changed; COMPILER_LAUNCHER (the CMake tree's
CMAKE_CXX_COMPILER_LAUNCHER, ccache with scripts/test.sh) is passed on, so that the sources the
tree has compiled already come from the cache. Then checks the installed files and
runs tests/python_module/test_module.py's diamond and stub tests against TARGET_DIR.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path


def main() -> int:
    src, target, build = map(Path, sys.argv[1:4])
    launcher = sys.argv[4] if len(sys.argv) > 4 else ""
    shutil.rmtree(target, ignore_errors=True)
    cmd = [sys.executable, "-m", "pip", "install", "--disable-pip-version-check", "-q",
           "--no-build-isolation", "--no-deps", "--target", str(target),
           f"--config-settings=build-dir={build}", str(src)]
    if launcher:
        cmd.insert(-1, f"--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER={launcher}")
    print("+", " ".join(cmd), flush=True)
    if subprocess.run(cmd).returncode != 0:
        print("pip_install: pip install failed", file=sys.stderr)
        return 1
    pkg = target / "iapf"
    expected = ["__init__.py", "sweep.py", "_missions.py", "_core.pyi", "py.typed"]
    missing = [f for f in expected if not (pkg / f).is_file()]
    if not list(pkg.glob("_core*.so")):
        missing.append("_core*.so")
    if missing:
        print(f"pip_install: {pkg} lacks {', '.join(missing)}", file=sys.stderr)
        return 1
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(target),
                                                       str(src / "tests" / "python_module")]))
    check = subprocess.run([sys.executable, "-c", "import iapf, sys; print(iapf.__file__)"],
                           env=env, capture_output=True, text=True)
    if not check.stdout.strip().startswith(str(pkg)):
        print(f"pip_install: import iapf found {check.stdout.strip() or check.stderr}, not {pkg}",
              file=sys.stderr)
        return 1
    tests = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
             str(src / "tests" / "python_module" / "test_module.py"),
             "-k", "tables_and_summary or stubs or controller_step_equals"]
    print("+", " ".join(tests), flush=True)
    return subprocess.run(tests, env=env).returncode


if __name__ == "__main__":
    sys.exit(main())
