#!/usr/bin/env bash
# The core on ARM ("Proof on ARM"): iapf::core cross-built and run under qemu.
#
#   scripts/test-arm.sh [aarch64|cortex-m7|all]     (default: all)
#
#   aarch64    the core's unit tests (tests/test_*.cpp, tests/fields/test_*.cpp) and the
#              controller's no-allocation proof (tests/no_alloc/no_alloc_core.cpp), cross-built
#              with cmake/toolchains/aarch64-linux-gnu.cmake (project tests/arm/) in
#              $IAPF_ARM_BUILD_DIR (default build-aarch64/), run under qemu-aarch64 by ctest.
#              The include path holds iapf's include/, Eigen and a directory with catch2/ only:
#              never /usr/include, so FCL cannot be reached (checked below).
#   cortex-m7  scripts/test-cortex-m7.sh: bare-metal Controller<float> on qemu's mps2-an500.
#
# Installs the toolchains first (scripts/install-arm.sh; IAPF_SKIP_DEPS=1: only check). Exit 77
# when they are missing and cannot be installed (ctest SKIP_RETURN_CODE), 1 on any failure.
# Environment: IAPF_ARM_JOBS (build and ctest parallelism, default every core: the host's ctest
# -j2 runs this next to other tests, but it is the longest of them), IAPF_ARM_BUILD_TYPE (default
# Release, as scripts/test.sh's host build), IAPF_ARM_TEST_ARGS (extra arguments for the Catch2
# runner, e.g. a test spec for a partial run: '~*brute-force*').
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
what=${1:-all}
case "$what" in
  aarch64 | cortex-m7 | all) ;;
  *)
    echo "usage: scripts/test-arm.sh [aarch64|cortex-m7|all]" >&2
    exit 2
    ;;
esac

install_rc=0
bash scripts/install-arm.sh || install_rc=$?
if [[ $install_rc -ne 0 ]]; then
  echo "test-arm: the ARM toolchains are not available: SKIP" >&2
  exit 77
fi

aarch64() {
  local build=${IAPF_ARM_BUILD_DIR:-build-aarch64}
  local cxx=aarch64-linux-gnu-g++
  local eigen=/usr/include/eigen3
  for tool in "$cxx" cmake ctest; do
    command -v "$tool" >/dev/null 2>&1 || { echo "test-arm: $tool not found: SKIP" >&2; return 77; }
  done
  command -v qemu-aarch64 >/dev/null 2>&1 || command -v qemu-aarch64-static >/dev/null 2>&1 ||
    { echo "test-arm: qemu-aarch64 not found: SKIP" >&2; return 77; }

  # The boundary: with the toolchain file's -isysroot, the compiler's search path has no
  # /usr/include (Debian's cross g++ searches it otherwise), and with the flags the tests use
  # (iapf include/, Eigen) FCL's header is not found. FCL is installed on this machine (the host
  # build needs it), so the second check is a real one.
  local isysroot=(-isysroot /usr/aarch64-linux-gnu)
  if "$cxx" "${isysroot[@]}" -xc++ -E -v /dev/null 2>&1 |
      sed -n '/#include <...> search starts here:/,/End of search list./p' | grep -qx ' /usr/include'; then
    echo "test-arm: $cxx searches /usr/include: the FCL boundary would not be proven" >&2
    return 1
  fi
  if echo '#include <fcl/fcl.h>' | "$cxx" "${isysroot[@]}" -std=c++17 -fsyntax-only -I"$root/include" \
      -isystem "$eigen" -xc++ - >/dev/null 2>&1; then
    echo "test-arm: <fcl/fcl.h> is reachable from the aarch64 build's include path" >&2
    return 1
  fi
  echo "== aarch64: FCL is not on the include path (iapf include/, $eigen, catch2 only)"

  local t0=$SECONDS
  cmake -S tests/arm -B "$build" -DIAPF_SOURCE_DIR="$root" \
    -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/aarch64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE="${IAPF_ARM_BUILD_TYPE:-Release}" -DIAPF_ARM_TEST_ARGS="${IAPF_ARM_TEST_ARGS:-}" \
    >/dev/null
  local jobs=${IAPF_ARM_JOBS:-$(nproc)}
  cmake --build "$build" -j"$jobs"
  local t1=$SECONDS
  echo "== aarch64: built in $((t1 - t0)) s"
  # Two cases (tests/arm/CMakeLists.txt): the obstacle geometry's and the others, side by side.
  ctest --test-dir "$build" --output-on-failure --no-tests=error -j"$jobs"
  echo "== aarch64: PASS (build $((t1 - t0)) s, tests under qemu $((SECONDS - t1)) s)"
}

rc=0
if [[ "$what" == aarch64 || "$what" == all ]]; then
  aarch64 || rc=$?
  [[ $rc -eq 0 ]] || { echo "test-arm: aarch64 FAILED ($rc)" >&2; exit "$rc"; }
fi
if [[ "$what" == cortex-m7 || "$what" == all ]]; then
  bash scripts/test-cortex-m7.sh || rc=$?
  [[ $rc -eq 0 ]] || { echo "test-arm: cortex-m7 FAILED ($rc)" >&2; exit "$rc"; }
fi
echo "test-arm: $what PASS"
