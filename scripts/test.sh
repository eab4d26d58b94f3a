#!/usr/bin/env bash
# Configure, build and run every test (unit, CLI, install + consumer).
#
#   scripts/test.sh                  Release build in build/
#   scripts/test.sh --sanitize       ASan + UBSan build in build-asan/ (also: IAPF_TEST_SANITIZE=1)
#   scripts/test.sh [--sanitize] -R cli     further arguments go to ctest
#
# Environment: IAPF_CMAKE_ARGS (extra configure arguments, word-split), CTEST_PARALLEL_LEVEL,
# IAPF_TEST_OPT (the test programs' and the benchmarks' optimisation flags in the Release build,
# default -O1; empty: -O3 like everything else),
# IAPF_SKIP_DEPS=1, IAPF_TEST_PYTHON=0 (no Python module, no .venv/), IAPF_CCACHE=0 (no
# compiler cache), IAPF_ASAN_FLAGS (sanitizer build's optimisation/debug flags, default
# "-O1 -g1"), IAPF_ASAN_CXX (sanitizer build's compiler, default clang++-14, installed here).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

sanitize="${IAPF_TEST_SANITIZE:-0}"
if [[ "${1:-}" == "--sanitize" ]]; then
  sanitize=1
  shift
fi

bash scripts/install-deps.sh

# The sanitizer build's compiler (IAPF_ASAN_CXX, default clang++-14, Debian 12's clang-14 with its
# sanitizer runtimes in libclang-rt-14-dev): it compiles that build in less than half of GCC's
# time (docs/performance.md, "The test command's time"). Installed when missing if it can be (as
# root or with sudo); GCC when clang cannot build a sanitized program.
asan_cxx="${IAPF_ASAN_CXX:-clang++-14}"
if [[ "$sanitize" == 1 && "$asan_cxx" == clang++-14 ]]; then
  bash scripts/install-deps.sh clang-14 libclang-rt-14-dev ||
    echo "test.sh: clang-14 could not be installed (see above)" >&2
fi

# Every core for ctest too (the suite passes with -j$(nproc)); CTEST_PARALLEL_LEVEL overrides.
export CTEST_PARALLEL_LEVEL="${CTEST_PARALLEL_LEVEL:-$(nproc)}"

# shellcheck disable=SC2206  # word splitting of IAPF_CMAKE_ARGS is intended
extra=(${IAPF_CMAKE_ARGS:-})
if [[ "$sanitize" == 1 ]]; then
  build_dir=build-asan
  # Debug = assertions on (Eigen's index and no-malloc checks), but at -O1 -g1: line tables are
  # enough for ASan's stack traces and compile in half the time of -O2 -g. The unit tests in
  # unity batches, as in the Release build (tests/CMakeLists.txt): 322 s instead of 448 s for
  # this build on 2 cores (docs/performance.md, "The test command's time").
  # (Explicit, so that a build-asan/ configured before session 8 with OFF follows too.)
  cfg=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=${IAPF_ASAN_FLAGS:--O1 -g1}"
       -DIAPF_SANITIZE=ON -DIAPF_TEST_UNITY_BUILD=ON)
  if echo 'int main() { return 0; }' |
      "$asan_cxx" -x c++ -fsanitize=address,undefined - -o /dev/null >/dev/null 2>&1; then
    asan_path="$(command -v "$asan_cxx")"
  else
    echo "test.sh: $asan_cxx cannot build a sanitized program: the sanitizer build uses c++" >&2
    asan_path="$(command -v c++)"
  fi
  # A tree configured with another compiler is configured afresh (CMake keeps the first one).
  if [[ -f "$build_dir/CMakeCache.txt" ]] &&
      ! grep -qx "CMAKE_CXX_COMPILER:[A-Z]*=$asan_path" "$build_dir/CMakeCache.txt"; then
    echo "test.sh: $build_dir/ was configured with another compiler: configuring it afresh" >&2
    rm -rf "$build_dir/CMakeCache.txt" "$build_dir/CMakeFiles"
  fi
  cfg+=("-DCMAKE_CXX_COMPILER=$asan_path")
  export ASAN_OPTIONS="${ASAN_OPTIONS:-strict_string_checks=1:detect_stack_use_after_return=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
else
  build_dir=build
  # The benchmarks too: ctest runs them once, briefly (bench.smoke), so they cannot rot. The test
  # programs and the benchmarks at -O1 (IAPF_TEST_OPT): they compile in ~60 % of the time and
  # nothing here measures them; iapf_sim, which the cli.* tests run, and the Python module stay -O3
  # (docs/performance.md, "The test command's time"). scripts/bench*.sh measure at -O3.
  cfg=(-DCMAKE_BUILD_TYPE=Release -DIAPF_SANITIZE=OFF -DIAPF_BUILD_BENCH=ON
       "-DIAPF_TEST_OPT=${IAPF_TEST_OPT--O1}" "-DIAPF_BENCH_OPT=${IAPF_TEST_OPT--O1}")
fi

# The Python module (python/, docs/python.md) is built in the same tree, with the .venv/ that
# scripts/setup-python.sh makes (nanobind, numpy, pandas, Dask): the python.module tests import
# it from <build>/python. Offline (exit 77), the tree is built without it and they are skipped.
# Not in the sanitizer build: python3 cannot load an ASan-instrumented module.
if [[ "$sanitize" == 0 && "${IAPF_TEST_PYTHON:-1}" == 1 ]]; then
  if venv_python="$(bash scripts/setup-python.sh | tail -n1)"; then
    cfg+=(-DIAPF_BUILD_PYTHON=ON "-DPython_EXECUTABLE=$venv_python")
  else
    echo "test.sh: no Python environment: building without the Python module" >&2
    cfg+=(-DIAPF_BUILD_PYTHON=OFF)
  fi
fi

# ccache (scripts/install-deps.sh): python.pip_install's `pip install .` then compiles nothing
# this tree has compiled already (the same sources and flags), and a re-run of this script
# recompiles only what changed. IAPF_CCACHE=0: without it.
if [[ "${IAPF_CCACHE:-1}" == 1 ]] && command -v ccache >/dev/null 2>&1; then
  cfg+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

cmake -S . -B "$build_dir" "${cfg[@]}" -DIAPF_BUILD_TESTS=ON -DIAPF_BUILD_CLI=ON "${extra[@]}"
cmake --build "$build_dir" -j"$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure --no-tests=error "$@"
