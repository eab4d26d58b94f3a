#!/usr/bin/env bash
# The swarm benchmarks of issue 12 (docs/performance.md, issue 12): iapf_swarm_bench and,
# when an RVO2-3D source tree is given, RVO2-3D's default and LTO builds on the same UAVs, run
# interleaved in one run, then a markdown table of medians and paired ratios.
#
#   scripts/bench-swarm.sh [--smoke] [--reps R] [--rvo2-dir DIR] [--out FILE]
#
#   --rvo2-dir DIR  an RVO2-3D source tree (github.com/snape/RVO2-3D; also IAPF_RVO2_DIR). Without
#                   it only iapf runs, and the report says so. Never needed by scripts/test.sh.
#   --reps R        rounds per workload (default 5; --smoke: 1). A round runs every program of
#                   the workload once, each in a fresh process (a fresh simulator), in an order
#                   that rotates from round to round; the report pairs the programs by round.
#   --smoke         tiny workloads, 2 steps: proves that everything builds and runs
#   --out FILE      the JSON lines (default <build>/swarm.jsonl); the table goes to stdout
#
# Workloads (issue 12): N = 10^3, M = 0 and 10^4; N = 10^4, M = 0; N = M = 10^4 on 1 and 2
# threads; N = M = 10^5 for iapf only (RVO2-3D would take minutes per step there), with its peak
# memory. 2 threads elsewhere. Metrics on (the CLI's default). RVO2-3D flies no obstacles.
#
# Environment: IAPF_BENCH_BUILD (build folder, default build-bench), IAPF_BENCH_JOBS (parallel
# compile jobs, default nproc), IAPF_SKIP_DEPS=1 (do not check the Debian packages).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${IAPF_BENCH_BUILD:-$root/build-bench}"
jobs="${IAPF_BENCH_JOBS:-$(nproc)}"
mode=full
reps=""
rvo2_dir="${IAPF_RVO2_DIR:-}"
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --smoke) mode=smoke ;;
    --reps)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] ||
        { echo "bench-swarm: --reps needs an integer >= 1" >&2; exit 2; }
      reps="$2"; shift ;;
    --rvo2-dir)
      [[ $# -ge 2 ]] || { echo "bench-swarm: --rvo2-dir needs a folder" >&2; exit 2; }
      rvo2_dir="$2"; shift ;;
    --out)
      [[ $# -ge 2 ]] || { echo "bench-swarm: --out needs a file" >&2; exit 2; }
      out="$2"; shift ;;
    -h|--help) sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench-swarm: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [[ -z "$reps" ]]; then
  if [[ $mode == smoke ]]; then reps=1; else reps=5; fi
fi
if [[ -n "$rvo2_dir" ]]; then
  if [[ ! -f "$rvo2_dir/src/RVOSimulator.cc" ]]; then
    echo "bench-swarm: $rvo2_dir is not an RVO2-3D source tree (no src/RVOSimulator.cc)" >&2
    exit 2
  fi
  rvo2_dir="$(cd "$rvo2_dir" && pwd)"
fi
out="${out:-$build/swarm.jsonl}"

# --- build ------------------------------------------------------------------------------------
bash "$root/scripts/install-deps.sh" >&2
cfg=(-DCMAKE_BUILD_TYPE=Release -DIAPF_BUILD_BENCH=ON -DIAPF_BUILD_TESTS=OFF -DIAPF_BUILD_CLI=OFF
     -DIAPF_INSTALL=OFF "-DIAPF_RVO2_DIR=$rvo2_dir")
if command -v ccache >/dev/null 2>&1; then cfg+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$build" "${cfg[@]}" >&2
targets=(iapf_swarm_bench)
[[ -n "$rvo2_dir" ]] && targets+=(rvo2_swarm_default rvo2_swarm_lto)
cmake --build "$build" --target "${targets[@]}" -j"$jobs" >&2
bench="$build/bench/iapf_swarm_bench"
rvo2_commit="not run"
if [[ -n "$rvo2_dir" ]]; then
  rvo2_commit="$(cat "$build/bench/rvo2/rvo2_commit.txt")"
  echo "bench-swarm: RVO2-3D from $rvo2_dir, commit $rvo2_commit" >&2
else
  echo "bench-swarm: no RVO2-3D source tree (--rvo2-dir or IAPF_RVO2_DIR): iapf only" >&2
fi

# --- workloads --------------------------------------------------------------------------------
# N M steps threads... rvo2(yes|no). Steps: ~0.5-4 s of timed work per iapf run here.
if [[ $mode == smoke ]]; then
  workloads=("200 0 2 2 yes" "200 400 2 2 yes" "300 300 2 1,2 yes" "500 500 2 2 no")
else
  workloads=("1000 0 100 2 yes" "1000 10000 100 2 yes" "10000 0 20 2 yes"
             "10000 10000 20 1,2 yes" "100000 100000 5 2 no")
fi

loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
iapf_commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [[ -n "$(git -C "$root" status --porcelain -- include bench 2>/dev/null)" ]]; then
  iapf_commit="$iapf_commit+changes"
fi
mkdir -p "$(dirname "$out")"
: > "$out"
log="$out.log"
: > "$log"
meta() {  # one "meta" line: the reporter reads the last value of each key
  printf '{"kind": "meta", "mode": "%s", "date": "%s", "cpus": %s, "cpu": "%s", "%s": "%s", "iapf_commit": "%s", "rvo2_commit": "%s"}\n' \
    "$mode" "$(date -u '+%Y-%m-%d %H:%M UTC')" "$(nproc)" \
    "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//; s/"//g')" \
    "$1" "$(loadavg)" "$iapf_commit" "$rvo2_commit" >> "$out"
}
meta load_start
echo "bench-swarm: $mode, $reps round(s) per workload, load average $(loadavg); JSON lines:" \
     "$out, log: $log" >&2

world="$(mktemp "${TMPDIR:-/tmp}/bench-swarm-world.XXXXXX")"
trap 'rm -f "$world"' EXIT
for w in "${workloads[@]}"; do
  read -r n m steps threads_list with_rvo2 <<< "$w"
  IFS=, read -r -a threads <<< "$threads_list"
  # The world once (its statistics line goes to the report), and the file RVO2-3D reads.
  "$bench" --n "$n" --m "$m" --reps 0 --export-world "$world" >> "$out" 2>> "$log"
  runs=()
  for t in "${threads[@]}"; do
    runs+=("iapf $t")
    if [[ -n "$rvo2_dir" && $with_rvo2 == yes ]]; then runs+=("rvo2-default $t" "rvo2-lto $t"); fi
  done
  echo "bench-swarm: N=$n M=$m steps=$steps: ${#runs[@]} programs x $reps rounds" >&2
  for ((r = 0; r < reps; r++)); do
    for ((j = 0; j < ${#runs[@]}; j++)); do
      read -r impl t <<< "${runs[$(((j + r) % ${#runs[@]}))]}"  # rotate the order each round
      case "$impl" in
        iapf) cmd=("$bench" --n "$n" --m "$m" --threads "$t" --reps 1 --steps "$steps") ;;
        *) cmd=(env "OMP_NUM_THREADS=$t" "$build/bench/rvo2/rvo2_swarm_${impl#rvo2-}"
                --world "$world" --reps 1 --steps "$steps") ;;
      esac
      # Only the repetition line goes into the results; the readable summaries into the log,
      # which is shown when a program fails.
      if ! "${cmd[@]}" --label "$impl#$r" 2>> "$log" | grep '"kind": "rep"' >> "$out"; then
        echo "bench-swarm: failed: ${cmd[*]}" >&2
        tail -n 20 "$log" >&2
        exit 1
      fi
    done
  done
done
meta load_end
python3 "$root/bench/swarm_report.py" "$out"
