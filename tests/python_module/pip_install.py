"""python.pip_install: `pip install .` builds and installs the module; the installed copy passes
the CLI comparison tests.

    pip_install.py SOURCE_DIR TARGET_DIR BUILD_DIR [--launcher L] [--generator G] [--cxx C]

Runs `pip install SOURCE_DIR --target TARGET_DIR` without build isolation (the .venv/ has
scikit-build-core and nanobind) and with scikit-build-core's build folder BUILD_DIR, kept between
runs so that a second install recompiles only what changed. --launcher, --generator and --cxx
are the CMake tree's CMAKE_CXX_COMPILER_LAUNCHER (ccache with scripts/test.sh), generator and
compiler: with the same ones, the pip build's compile commands are the tree's, so that ccache
serves every source the tree has compiled already (a different generator or compiler path
misses the cache). Then checks the installed files and
runs tests/python_module/test_module.py's diamond and stub tests against TARGET_DIR.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("src", type=Path)
    ap.add_argument("target", type=Path)
    ap.add_argument("build", type=Path)
    ap.add_argument("--launcher", default="")
    ap.add_argument("--generator", default="")
    ap.add_argument("--cxx", default="")
    a = ap.parse_args()
    src, target, build = a.src, a.target, a.build
    shutil.rmtree(target, ignore_errors=True)
    cmd = [sys.executable, "-m", "pip", "install", "--disable-pip-version-check", "-q",
           "--no-build-isolation", "--no-deps", "--target", str(target),
           f"--config-settings=build-dir={build}"]
    if a.launcher:
        cmd.append(f"--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER={a.launcher}")
    if a.cxx:
        cmd.append(f"--config-settings=cmake.define.CMAKE_CXX_COMPILER={a.cxx}")
    cmd.append(str(src))
    env = dict(os.environ)
    if a.generator:
        env["CMAKE_GENERATOR"] = a.generator  # scikit-build-core's choice otherwise: Ninja
    print("+", " ".join(cmd), flush=True)
    start = time.perf_counter()
    if subprocess.run(cmd, env=env).returncode != 0:
        print("pip_install: pip install failed", file=sys.stderr)
        return 1
    print(f"pip_install: pip install took {time.perf_counter() - start:.1f} s", flush=True)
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
