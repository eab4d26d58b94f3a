#!/usr/bin/env bash
# Build and run the libFuzzer targets in fuzz/ for a bounded time each:
#   fuzz_scenario_loader  the CLI's YAML loader (src/cli/*.cpp without main.cpp) on arbitrary bytes
#   fuzz_control_step     bytes -> controller parameters and inputs -> Controller::step()
# with -fsanitize=fuzzer,address,undefined. Any crash, sanitizer report, leak, failed invariant
# or hang (-timeout=10 s per input) fails the script (exit 1).
#
#   scripts/fuzz.sh [SECONDS]       seconds per target (default 60)
#
# Environment: IAPF_FUZZ_BUILD (build dir, default build-fuzz/), IAPF_FUZZ_JOBS (parallel
# fuzzing processes per target, default 1). Needs clang++-14 and libFuzzer (Debian: clang-14,
# libfuzzer-14-dev, and on Debian 12 libclang-rt-14-dev), installed here with apt-get when
# missing and running as root. The seed corpora are only read: fuzz/corpus/<target>/, and for
# the loader also every shipped scenario, the CLI test scenarios and the invalid fixtures of
# tests/cli/invalid/ (each a different way to be wrong, so mutations start next to the error
# paths). New inputs go to <build>/corpus/<target>/ and crashing inputs to <build>/artifacts/
# (rerun one with: <build>/fuzz_<target> <artifact>). For hours of fuzzing on every core, with
# the corpus kept and minimised between runs: scripts/fuzz-long.sh.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
seconds="${1:-60}"
build="${IAPF_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${IAPF_FUZZ_JOBS:-1}"
cxx="${IAPF_FUZZ_CXX:-clang++-14}"

have_toolchain() {
  command -v "$cxx" >/dev/null 2>&1 || return 1
  # libFuzzer's runtime ships separately on Debian (libfuzzer-14-dev).
  echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' |
    "$cxx" -x c++ -fsanitize=fuzzer - -o /dev/null >/dev/null 2>&1
}

if ! have_toolchain; then
  if [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq
    pkgs=(clang-14 libfuzzer-14-dev)
    # Debian 12 ships the sanitizer and fuzzer runtimes (libclang_rt.*.a) separately; older
    # releases have them in libclang-common-14-dev, a dependency of clang-14.
    if apt-cache show libclang-rt-14-dev >/dev/null 2>&1; then
      pkgs+=(libclang-rt-14-dev)
    fi
    echo "fuzz: installing ${pkgs[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${pkgs[@]}"
  fi
  if ! have_toolchain; then
    echo "fuzz: error: $cxx with -fsanitize=fuzzer is not available (apt-get install clang-14" \
         "libfuzzer-14-dev libclang-rt-14-dev)" >&2
    exit 2
  fi
fi

mkdir -p "$build/artifacts"
# shellcheck disable=SC2207
deps=($(pkg-config --cflags-only-I eigen3 2>/dev/null || echo -I/usr/include/eigen3))
san=(-fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
common=(-std=c++17 -O1 -g "${san[@]}" -I"$root/include" "${deps[@]}")
libs=(-lfcl -lccd -loctomap -loctomath -lm)

loader_sources=()
for f in "$root"/src/cli/*.cpp; do
  case "$(basename "$f")" in
    main.cpp | csv_writer.cpp | fcl_backend.cpp | progress.cpp | recorder.cpp | rows.cpp | summary.cpp | \
      summary_json.cpp) ;;
    *) loader_sources+=("$f") ;;
  esac
done

build_one() {  # name, sources..., -- extra link args
  local name=$1
  shift
  echo "fuzz: building $name"
  "$cxx" "${common[@]}" "$@" -o "$build/$name"
}

build_one fuzz_scenario_loader "$root/fuzz/fuzz_scenario_loader.cpp" "${loader_sources[@]}" \
  -lyaml-cpp "${libs[@]}"
build_one fuzz_control_step "$root/fuzz/fuzz_control_step.cpp" "${libs[@]}"

parallel=()
if [[ "$jobs" -gt 1 ]]; then
  parallel=(-jobs="$jobs" -workers="$jobs")  # logs in fuzz-N.log of the current directory
fi

# The seed directories of each target (the first argument after the options is where libFuzzer
# writes; the others are read only).
seeds_scenario_loader=("$root/fuzz/corpus/scenario_loader" "$root/scenarios"
                       "$root/tests/cli/scenarios" "$root/tests/cli/invalid")
seeds_control_step=("$root/fuzz/corpus/control_step")
for d in "${seeds_scenario_loader[@]}"; do
  [[ -d "$d" ]] || { echo "fuzz: error: seed directory $d is missing" >&2; exit 2; }
done

status=0
for target in scenario_loader control_step; do
  work="$build/corpus/$target"
  mkdir -p "$work"
  seeds_var="seeds_${target}[@]"
  seeds=("${!seeds_var}")
  echo "fuzz: running fuzz_$target for ${seconds}s from $(find "${seeds[@]}" -maxdepth 1 -type f |
    wc -l) seed files in ${#seeds[@]} directories"
  # ASan: leaks count; UBSan: print the report and stop at the first.
  if ! ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:${ASAN_OPTIONS:-}" \
       UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}" \
       "$build/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
         -max_len=8192 -print_final_stats=1 "${parallel[@]}" \
         -artifact_prefix="$build/artifacts/$target-" \
         "$work" "${seeds[@]}"; then
    echo "fuzz: FAILED: fuzz_$target found a problem; inputs in $build/artifacts/" >&2
    status=1
  fi
done
if [[ $status -eq 0 ]]; then
  echo "fuzz: ok: no crash, hang or sanitizer report in ${seconds}s per target"
fi
exit $status
