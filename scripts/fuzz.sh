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

# Every source compiled to its own object, on every core (one clang per target took ~150 s of
# one core's time on a slow VM), then each target linked. The flags go through a response file,
# quoted, so that xargs can hand them to each compile.
ncpu="$(nproc)"
mkdir -p "$build/obj"
rsp="$build/flags.rsp"
: >"$rsp"
for a in "${common[@]}"; do
  a=${a//\\/\\\\}
  printf '"%s"\n' "${a//\"/\\\"}" >>"$rsp"
done
object_of() { local b; b=$(basename "$1"); echo "$build/obj/${b%.cpp}.o"; }
sources=("$root/fuzz/fuzz_scenario_loader.cpp" "$root/fuzz/fuzz_control_step.cpp"
         "${loader_sources[@]}")
echo "fuzz: compiling ${#sources[@]} sources on $ncpu cores"
for src in "${sources[@]}"; do printf '%s\0%s\0' "$src" "$(object_of "$src")"; done |
  xargs -0 -n 2 -P "$ncpu" sh -c 'exec "$0" @"$1" -c "$2" -o "$3"' "$cxx" "$rsp" ||
  { echo "fuzz: error: a fuzz target's source did not compile" >&2; exit 2; }
loader_objects=()
for src in "${loader_sources[@]}"; do loader_objects+=("$(object_of "$src")"); done
echo "fuzz: linking fuzz_scenario_loader, fuzz_control_step"
"$cxx" "${common[@]}" "$(object_of "$root/fuzz/fuzz_scenario_loader.cpp")" "${loader_objects[@]}" \
  -lyaml-cpp "${libs[@]}" -o "$build/fuzz_scenario_loader"
"$cxx" "${common[@]}" "$(object_of "$root/fuzz/fuzz_control_step.cpp")" "${libs[@]}" \
  -o "$build/fuzz_control_step"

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

# One fuzzing process per target (IAPF_FUZZ_JOBS=1, CI's case): the targets side by side, each
# into its own log, printed when both have ended. Several per target (scripts/fuzz-long.sh: every
# core each): one target after the other, streamed, as libFuzzer's workers write fuzz-N.log in
# the current directory.
run_target() {  # target
  local target=$1 work="$build/corpus/$1" seeds_var="seeds_${1}[@]"
  local seeds=("${!seeds_var}")
  mkdir -p "$work"
  echo "fuzz: running fuzz_$target for ${seconds}s from $(find "${seeds[@]}" -maxdepth 1 -type f |
    wc -l) seed files in ${#seeds[@]} directories"
  # ASan: leaks count; UBSan: print the report and stop at the first.
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:${ASAN_OPTIONS:-}" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}" \
    "$build/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=8192 -print_final_stats=1 "${parallel[@]}" \
      -artifact_prefix="$build/artifacts/$target-" \
      "$work" "${seeds[@]}"
}
targets=(scenario_loader control_step)
status=0
failed() {
  echo "fuzz: FAILED: fuzz_$1 found a problem; inputs in $build/artifacts/" >&2
  status=1
}
if [[ "$jobs" -eq 1 ]]; then
  pids=()
  for target in "${targets[@]}"; do
    run_target "$target" >"$build/fuzz_$target.log" 2>&1 &
    pids+=($!)
  done
  for k in "${!targets[@]}"; do
    target=${targets[$k]}
    rc=0
    wait "${pids[$k]}" || rc=$?
    echo "== fuzz_$target (exit $rc), $build/fuzz_$target.log:"
    cat "$build/fuzz_$target.log"
    [[ $rc -eq 0 ]] || failed "$target"
  done
else
  for target in "${targets[@]}"; do
    run_target "$target" || failed "$target"
  done
fi
if [[ $status -eq 0 ]]; then
  echo "fuzz: ok: no crash, hang or sanitizer report in ${seconds}s per target"
fi
exit $status
