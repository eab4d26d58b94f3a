#!/usr/bin/env bash
# Benchmarks (docs/performance.md). One command, from any directory:
#
#   scripts/bench.sh            full run: 9 repetitions of every benchmark, 20 iapf_sim runs;
#                               prints markdown tables (median and worst), ~5 min on 2 cores
#   scripts/bench.sh --smoke    every benchmark once, very briefly (--benchmark_min_time=0.01),
#                               and 2 iapf_sim runs: proves they all work, timings meaningless
#
# Installs the build dependencies incl. libbenchmark-dev (scripts/install-deps.sh) when missing;
# configures build-bench/ (Release, -DIAPF_BUILD_BENCH=ON, no tests), builds iapf_bench and
# iapf_sim. Raw Google Benchmark JSON: build-bench/bench.json; scaling plot
# (bench/plot_scaling.py): build-bench/scaling.png.
# Extra arguments after the mode go to iapf_bench, e.g. --benchmark_filter=controller.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-bench"
mode=full
if [[ "${1:-}" == "--smoke" ]]; then
  mode=smoke
  shift
elif [[ "${1:-}" == "-h" || "${1:-}" == "--help" ]]; then
  sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
  exit 0
fi

# --- dependencies ---------------------------------------------------------------------------
bash "$root/scripts/install-deps.sh" >&2  # libbenchmark-dev is one of them

# --- build ------------------------------------------------------------------------------------
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DIAPF_BUILD_BENCH=ON \
      -DIAPF_BUILD_TESTS=OFF -DIAPF_BUILD_CLI=ON -DIAPF_INSTALL=OFF >&2
cmake --build "$build" --target iapf_bench -j"$(nproc)" >&2
have_sim=1
if ! cmake --build "$build" --target iapf_sim -j"$(nproc)" >&2; then
  echo "bench: iapf_sim did not build; the whole-process timing is skipped" >&2
  have_sim=0
fi

# --- run --------------------------------------------------------------------------------------
echo "## iapf benchmarks ($mode), $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo
json="$build/bench.json"
if [[ $mode == smoke ]]; then
  gb=(--benchmark_min_time=0.01)
  runs=2
else
  gb=(--benchmark_repetitions=9 --benchmark_report_aggregates_only=false --benchmark_min_time=0.2)
  runs=20
fi
"$build/bench/iapf_bench" "${gb[@]}" --benchmark_out="$json" --benchmark_out_format=json "$@" >&2
python3 "$root/bench/bench_report.py" gbench "$json"
# The scaling plot (docs/performance.md) needs matplotlib: the tools' venv, when it can be made.
if vpy="$(bash "$root/scripts/setup-python.sh" 2>/dev/null | tail -n1)" && [[ -x "$vpy" ]]; then
  "$vpy" "$root/bench/plot_scaling.py" "$json" "$build/scaling.png" >&2 || true
else
  echo "bench: no Python venv with matplotlib (scripts/setup-python.sh): scaling plot skipped" >&2
fi

status=0
if [[ $have_sim == 1 ]]; then
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
  python3 "$root/bench/bench_report.py" process "$runs" -- \
    "$build/iapf_sim" "$root/scenarios/diamond.yaml" --quiet --out "$out"
else
  echo "### Whole process: SKIPPED (iapf_sim did not build)"
  status=1
fi
exit $status
