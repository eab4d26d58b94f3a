#!/usr/bin/env bash
# Long fuzzing for maintainers (CI runs scripts/fuzz.sh for 20 s per target; this is for hours).
# Builds the targets as scripts/fuzz.sh does, fuzzes each one on every core for the given time,
# keeps what it found in a corpus that persists between runs, then minimises that corpus
# (libFuzzer -merge=1) so that the next run starts from the smallest set with the same coverage.
#
#   scripts/fuzz-long.sh [MINUTES]      minutes per target (default 60)
#
# Environment: IAPF_FUZZ_BUILD (default build-fuzz/), IAPF_FUZZ_JOBS (default: nproc),
# IAPF_FUZZ_KEEP (the persistent corpus, default $IAPF_FUZZ_BUILD/kept). Exit 1 when any target
# found a crash, hang, leak or sanitizer report: the inputs are in $IAPF_FUZZ_BUILD/artifacts/,
# and each belongs, once fixed, in fuzz/corpus/<target>/ as a regression seed.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
minutes="${1:-60}"
if ! [[ "$minutes" =~ ^[0-9]+$ ]] || [[ "$minutes" -eq 0 ]]; then
  echo "fuzz-long: error: MINUTES must be a whole number > 0, got '$minutes'" >&2
  exit 2
fi
export IAPF_FUZZ_BUILD="${IAPF_FUZZ_BUILD:-$root/build-fuzz}"
export IAPF_FUZZ_JOBS="${IAPF_FUZZ_JOBS:-$(nproc)}"
keep="${IAPF_FUZZ_KEEP:-$IAPF_FUZZ_BUILD/kept}"

# Start from what earlier long runs kept: fuzz.sh writes new inputs to $build/corpus/<target>.
for target in scenario_loader control_step; do
  mkdir -p "$keep/$target" "$IAPF_FUZZ_BUILD/corpus/$target"
  cp -n "$keep/$target"/* "$IAPF_FUZZ_BUILD/corpus/$target"/ 2>/dev/null || true
done

status=0
bash scripts/fuzz.sh $((minutes * 60)) || status=$?

# Minimise: the smallest subset of everything seen with the same coverage, back into $keep.
for target in scenario_loader control_step; do
  exe="$IAPF_FUZZ_BUILD/fuzz_$target"
  [[ -x "$exe" ]] || continue
  merged="$keep/$target.new"
  rm -rf "$merged"
  mkdir -p "$merged"
  "$exe" -merge=1 -timeout=10 -rss_limit_mb=2048 "$merged" "$IAPF_FUZZ_BUILD/corpus/$target" \
    "$keep/$target" >/dev/null 2>&1 || true
  if [[ -n "$(ls -A "$merged")" ]]; then
    rm -rf "$keep/$target"
    mv "$merged" "$keep/$target"
  else
    rm -rf "$merged"
  fi
  echo "fuzz-long: $target: $(ls "$keep/$target" | wc -l) inputs kept in $keep/$target"
done
if [[ $status -ne 0 ]]; then
  echo "fuzz-long: FAILED: see $IAPF_FUZZ_BUILD/artifacts/" >&2
fi
exit $status
