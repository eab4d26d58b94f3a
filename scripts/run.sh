#!/usr/bin/env bash
# Build iapf_sim (Release, build/) and run it:  scripts/run.sh SCENARIO [iapf_sim args...]
# Works from any directory. Build output goes to stderr. Paths in the arguments are taken relative
# to the directory you call from; SCENARIO may also be given relative to the repository root.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

if [[ $# -lt 1 ]]; then
  echo "usage: scripts/run.sh SCENARIO [iapf_sim args...]" >&2
  exit 2
fi

(
  cd "$root"
  bash scripts/install-deps.sh
  if [[ -f build/CMakeCache.txt ]]; then
    cmake -S . -B build -DIAPF_BUILD_CLI=ON  # keep the existing cache (build type, tests...)
  else
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DIAPF_BUILD_CLI=ON
  fi
  cmake --build build --target iapf_sim -j"$(nproc)"
) >&2

if [[ ! -x "$root/build/iapf_sim" ]]; then
  echo "run.sh: $root/build/iapf_sim was not built (does src/cli have sources?)" >&2
  exit 1
fi

scenario="$1"
shift
if [[ ! -e "$scenario" && "$scenario" != /* && -e "$root/$scenario" ]]; then
  scenario="$root/$scenario"
fi
exec "$root/build/iapf_sim" "$scenario" "$@"
