#!/usr/bin/env bash
# Deliberately broken builds that the test suite must catch (issue 17, "Tests that fail for the
# reason they name"). Each mutation is a sed edit of one file (a header, a fixture, a driver) in a
# COPY of the source tree; the affected target is rebuilt there, only the tests meant to catch the
# mutation run, and they must FAIL. The working tree is never modified.
#
#   scripts/mutation-check.sh [--list] [--only REGEX] [--fresh]
#
#   --list        print the mutations and exit
#   --only REGEX  run only the mutations whose id matches REGEX (grep -E), e.g. --only '^3'
#   --fresh       delete the work directory first (otherwise reruns are incremental)
#
# Environment: IAPF_MUTATION_DIR (work directory; default ${TMPDIR:-/tmp}/iapf-mutation-$UID),
# IAPF_MUTATION_JOBS (build parallelism, default 1), IAPF_CMAKE_ARGS (extra configure arguments).
#
# First every check runs on the unmutated copy and must PASS (a check that fails anyway proves
# nothing); then each mutation is applied, checked and reverted. The table at the end says, per
# mutation, which tests caught it. Exit status 0 only if every mutation was applied and caught;
# 1 if any survived, did not apply (the sed matched nothing: the source moved on, update the
# table below), failed to build where a build was expected, or its check failed unmutated.
#
# Kinds of check:
#   catch PROBE TAG  the Catch2 tests of TAG in PROBE, a test program of one test source built
#                    with the flags of the real test executable (see probes.cmake below), so
#                    that a mutation rebuilds one translation unit, not the whole test target
#   ctest REGEX      ctest -R REGEX (every selected test must pass unmutated)
#   ctest-skips R    ctest -R R, then scripts/ctest-skips.sh must exit 1 (a skip is reported)
#   ndebug           every translation unit of tests/no_alloc/ compiled with -DNDEBUG (after the
#                    target's -UNDEBUG) must fail to compile (#error)
#   nopython         a fresh configure with python3 hidden must fail
set -uo pipefail

SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${IAPF_MUTATION_DIR:-${TMPDIR:-/tmp}/iapf-mutation-$(id -u)}"
JOBS="${IAPF_MUTATION_JOBS:-1}"
TREE="$WORK/src"
BUILD="$WORK/build"
LOGS="$WORK/logs"
only=""
list=0
fresh=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --list) list=1; shift ;;
    --only) only="$2"; shift 2 ;;
    --only=*) only="${1#--only=}"; shift ;;
    --fresh) fresh=1; shift ;;
    -h|--help) sed -n '2,30p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "mutation-check: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

# ---------------------------------------------------------------------------------------------
# The mutations. Fields, separated by ' ;; ':
#   id ;; issue item ;; what the bug is ;; file (relative to the tree) ;; build target ("-" none)
#   ;; check kind ;; check argument ;; sed expression [;; more sed expressions]
# Every sed expression must change the file (applied one by one, each checked).
MUTATIONS=(
# 1. Potentials (tests/fields/test_potential_values.cpp). The issue's example: a scale shared by
#    a potential and its force, which the gradient tests cannot see.
"1a ;; 1 ;; Eq. 16 and Eq. 17 both scaled by 2 ;; include/iapf/fields/repulsive.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* beta \* k \* k \* std::pow\(r, p\.q\);/return S(1) * beta * k * k * std::pow(r, p.q);/ ;; s/return bounded\(Vec3<S>\(\(beta \* k\) \*/return bounded(Vec3<S>((S(2) * beta * k) */"
"1b ;; 1 ;; Eq. 18 ignores the obstacle speed ;; include/iapf/fields/repulsive.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/capped_exp\(moving \? v_o - rho : -rho, exponent_cap\)/capped_exp(moving ? -rho : -rho, exponent_cap)/"
"1c ;; 1 ;; Eq. 12 and Eq. 13 both scaled by 2 ;; include/iapf/fields/attractive.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* alpha \* \(x - target\)\.squaredNorm\(\);/return alpha * (x - target).squaredNorm();/ ;; s/Vec3<S>\(-alpha \* e\)/Vec3<S>(-S(2) * alpha * e)/"
"1d ;; 1 ;; Eq. 21 and 22, attraction branch, both scaled by 2 ;; include/iapf/fields/inter_uav.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* weight \* gain \* m \* m;/return weight * gain * m * m;/ ;; s/f = \(-weight \* gain\) \* diff;/f = (-S(2) * weight * gain) * diff;/ ;; s/f = \(-weight \* gain \* \(d - expected_distance\) \/ d\) \* diff;/f = (-S(2) * weight * gain * (d - expected_distance) \/ d) * diff;/"
"1e ;; 1 ;; Eq. 21 and 22, repulsion branch, both scaled by 2 ;; include/iapf/fields/inter_uav.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* weight \* gain \* k \* k;/return weight * gain * k * k;/ ;; s/f = \(weight \* gain \* inv_d \* inv_d/f = (S(2) * weight * gain * inv_d * inv_d/"
"1f ;; 1 ;; Eq. 6 and Eq. 7 both scaled by 2 ;; include/iapf/fields/classic_apf.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* p\.attractive_gain \* \(x - target\)\.squaredNorm\(\);/return p.attractive_gain * (x - target).squaredNorm();/ ;; s/Vec3<S>\(-p\.attractive_gain \* \(x - target\)\)/Vec3<S>(-S(2) * p.attractive_gain * (x - target))/"
"1g ;; 1 ;; Eq. 8 and Eq. 9 both scaled by 2 ;; include/iapf/fields/classic_apf.hpp ;; probe_potential_values ;; catch ;; probe_potential_values [potential] ;; s/return S\(0\.5\) \* p\.repulsive_gain \* k \* k;/return p.repulsive_gain * k * k;/ ;; s/const S magnitude = p\.repulsive_gain \//const S magnitude = S(2) * p.repulsive_gain \//"
# 2. V(t) of Eq. 38 (tests/sim/test_lyapunov.cpp): the issue's three, and the other factors.
"2a ;; 2 ;; V: gamma3 dropped from the repulsive term ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/v\.repulsive \+= g3 \* repulsive_potential/v.repulsive += repulsive_potential/"
"2b ;; 2 ;; V: gamma3 dropped from the inter-UAV term ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/v\.inter_uav \+= S\(0\.5\) \* g3 \* inter_uav_potential/v.inter_uav += S(0.5) * inter_uav_potential/"
"2c ;; 2 ;; V: beta of Eq. 18 set to 1 ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/repulsive_potential\(d, \(xs - ts\)\.norm\(\), beta, rep\)/repulsive_potential(d, (xs - ts).norm(), S(1) + S(0) * beta, rep)/"
"2d ;; 2 ;; V: the 1/2 of the inter-UAV term set to 2 ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/v\.inter_uav \+= S\(0\.5\) \* g3/v.inter_uav += S(2) * g3/"
"2e ;; 2 ;; V: alpha and beta of Eq. 23 swapped ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/const S gain = d > dij \? inter_uav_attraction_gain/const S gain = d > dij ? inter_uav_repulsion_gain/"
"2f ;; 2 ;; V: gamma1 dropped from the consensus term ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/S\(0\.25\) \* p\.gains\.gamma1 \* a_ij/S(0.25) * a_ij/"
"2g ;; 2 ;; V: the 1/2 of the kinetic term dropped ;; include/iapf/sim/metrics.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/v\.kinetic \+= S\(0\.5\) \* vh\.squaredNorm\(\)/v.kinetic += vh.squaredNorm()/"
"2h ;; 2 ;; Simulator::lyapunov culls obstacles within d_omax ;; include/iapf/sim/simulator.hpp ;; probe_lyapunov ;; catch ;; probe_lyapunov [lyapunov] ;; s/const S reach = sc_\.controller\.repulsive\.d_max;/const S reach = sc_.controller.repulsive.d_max \/ S(4);/"
# 3. The thread pool really runs in cli.threads.swarm_300 (the other cli.threads.* cannot see it).
"3a ;; 3 ;; the pool's workers skip the chunks they take ;; include/iapf/sim/thread_pool.hpp ;; iapf_sim ;; ctest ;; ^cli\.threads\. ;; s/      call_\(job_, c, worker\);/      if (worker == 0) call_(job_, c, worker);/"
"3b ;; 3 ;; a worker thread writes wrong controls ;; include/iapf/sim/simulator.hpp ;; iapf_sim ;; ctest ;; ^cli\.threads\. ;; s/outputs_\[i\] = control\(i, w, c\);/outputs_[i] = control(i, w, c); if (worker != 0) outputs_[i].acceleration *= S(1.0001);/"
# 4. The no-allocation proofs refuse to build under NDEBUG.
"4a ;; 4 ;; no_alloc built with -DNDEBUG ;; - ;; - ;; ndebug ;; tests/no_alloc"
# 5. bench.smoke fails on SkipWithError, on a filter that matches nothing and when the swarm
#    benchmark fails.
"5a ;; 5 ;; a benchmark's set-up check fails (SkipWithError) ;; bench/bench_controller.cpp ;; iapf_bench ;; ctest ;; ^bench\.smoke$ ;; s/check\.messages_used != static_cast<unsigned>\(k\)\)/check.messages_used == static_cast<unsigned>(k))/"
"5b ;; 5 ;; bench.smoke's filter matches no benchmark ;; bench/CMakeLists.txt ;; iapf_bench ;; ctest ;; ^bench\.smoke$ ;; s/--benchmark_filter=-\(N:10000\|M:10000\)/--benchmark_filter=NoSuchBenchmark/"
"5c ;; 5 ;; the swarm benchmark exits 1 (a state it calls non-finite) ;; bench/swarm_bench.cpp ;; iapf_swarm_bench ;; ctest ;; ^bench\.smoke$ ;; s/    if \(!finite\) \{/    if (finite) {/"
# 6. Invalid fixtures: empty expectations rejected, error counts pinned. (6c adds a distinct
#    message: the loader drops exact duplicates, so a plain repeat would change nothing.)
"6a ;; 6 ;; an empty '# expect:' in a fixture ;; tests/cli/invalid/dt_zero.yaml ;; - ;; ctest ;; ^cli\.invalid\.dt_zero$ ;; s/^# expect: .*/# expect:/"
"6b ;; 6 ;; a fixture without '# expect-count:' ;; tests/cli/invalid/dt_zero.yaml ;; - ;; ctest ;; ^cli\.invalid\.dt_zero$ ;; /^# expect-count:/d"
"6c ;; 6 ;; validation adds a second error to every 'must be > 0' ;; include/iapf/validation.hpp ;; iapf_sim ;; ctest ;; ^cli\.invalid\.(dt_zero|gamma_zero|max_speed_zero|cylinder_zero_height)$ ;; s/add\(path, \"must be finite and > 0, got \" \+ format_value\(v\)\);/{ add(path, \"must be finite and > 0, got \" + format_value(v)); add(path, \"must be finite and >= 0, got \" + format_value(v)); }/"
# 7. Skips are loud: counted and failed by ctest-skips.sh; no silent loss of the cli.* tests; the
#    read-only-directory check runs as root too.
"7a ;; 7 ;; a test exits 77 (skipped) ;; tests/cli/cli_test.py ;; - ;; ctest-skips ;; ^cli\.unwritable_out$ ;; s/^def unprivileged_prefix\(\):$/def unprivileged_prefix():\n    return None/"
"7b ;; 7 ;; no python3, and tests/CMakeLists.txt does not stop for it ;; tests/CMakeLists.txt ;; - ;; nopython ;; cli.* tests need python3 ;; s/message\(SEND_ERROR \"iapf: the tests need python3/message(STATUS \"iapf: the tests need python3/"
"7c ;; 7 ;; the read-only-directory check expects a wrong message ;; tests/cli/cli_test.py ;; - ;; ctest ;; ^cli\.unwritable_out$ ;; s/check\(\"trajectories\.csv\.tmp\" in err, \"%s: no clear error/check(\"no such message\" in err, \"%s: no clear error/"
)

field() { # field N LINE: the N-th ' ;; '-separated field (1-based), trimmed
  awk -v n="$1" 'BEGIN { FS = " ;; " } { print $n }' <<<"$2"
}
nfields() { awk 'BEGIN { FS = " ;; " } { print NF }' <<<"$1"; }

selected=()
for m in "${MUTATIONS[@]}"; do
  id="$(field 1 "$m")"
  if [[ -z "$only" ]] || grep -Eq -- "$only" <<<"$id"; then selected+=("$m"); fi
done
if [[ $list == 1 ]]; then
  for m in "${selected[@]}"; do
    printf '%-4s item %s  %-58s %s\n' "$(field 1 "$m")" "$(field 2 "$m")" "$(field 3 "$m")" \
      "$(field 4 "$m")"
  done
  exit 0
fi
[[ ${#selected[@]} -gt 0 ]] || { echo "mutation-check: no mutation matches '$only'" >&2; exit 2; }

# ---------------------------------------------------------------------------------------------
# The copy. Files are copied only when their content differs (a fresh mtime, so the build redoes
# what depends on them); files gone from the source are removed. tests/CMakeLists.txt gets one
# line more: the probe programs.
[[ $fresh == 1 ]] && rm -rf "$WORK"
mkdir -p "$TREE" "$BUILD" "$LOGS"
cat >"$WORK/probes.cmake" <<'CMAKE'
# Test programs of one test source each, with every setting of the real test executable: a
# mutation then rebuilds one translation unit instead of the whole test target.
function(iapf_mutation_probe name like source)
  add_executable(${name} $<TARGET_OBJECTS:iapf_catch_main> "${CMAKE_CURRENT_SOURCE_DIR}/${source}")
  foreach(p COMPILE_OPTIONS COMPILE_DEFINITIONS INCLUDE_DIRECTORIES LINK_LIBRARIES LINK_OPTIONS
            COMPILE_FEATURES CXX_STANDARD CXX_STANDARD_REQUIRED CXX_EXTENSIONS)
    get_target_property(v ${like} ${p})
    if(v)
      set_property(TARGET ${name} PROPERTY ${p} "${v}")
    endif()
  endforeach()
endfunction()
iapf_mutation_probe(probe_potential_values iapf_core_tests fields/test_potential_values.cpp)
iapf_mutation_probe(probe_lyapunov iapf_sim_tests sim/test_lyapunov.cpp)
CMAKE
(cd "$SRC" && git ls-files -z --cached --others --exclude-standard) >"$WORK/files" || exit 2
python3 - "$SRC" "$TREE" "$WORK/probes.cmake" "$WORK/files" <<'PYTHON' || exit 2
import os, sys
src, tree, probes, files = sys.argv[1:5]
names = [n for n in open(files, "rb").read().decode().split("\0") if n]
keep = set()
for n in names:
    s = os.path.join(src, n)
    if not os.path.isfile(s) or os.path.islink(s):
        continue
    keep.add(n)
    data = open(s, "rb").read()
    if n == "tests/CMakeLists.txt":
        data += b'\ninclude("%s")  # scripts/mutation-check.sh\n' % probes.encode()
    d = os.path.join(tree, n)
    if os.path.isfile(d) and open(d, "rb").read() == data:
        continue
    os.makedirs(os.path.dirname(d), exist_ok=True)
    with open(d, "wb") as f:
        f.write(data)
    os.chmod(d, os.stat(s).st_mode & 0o777)
for root, dirs, files in os.walk(tree):
    for f in files:
        rel = os.path.relpath(os.path.join(root, f), tree)
        if rel not in keep:
            os.remove(os.path.join(root, f))
PYTHON

log() { printf 'mutation-check: %s\n' "$*"; }

# shellcheck disable=SC2206  # word splitting of IAPF_CMAKE_ARGS is intended
extra=(${IAPF_CMAKE_ARGS:-})
log "tree copied to $TREE; configuring $BUILD"
if ! cmake -S "$TREE" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DIAPF_BUILD_TESTS=ON \
     -DIAPF_BUILD_CLI=ON -DIAPF_BUILD_BENCH=ON -DCMAKE_EXPORT_COMPILE_COMMANDS=ON "${extra[@]}" \
     >"$LOGS/configure.log" 2>&1; then
  log "configuring the unmutated copy failed: $LOGS/configure.log"
  tail -20 "$LOGS/configure.log"
  exit 1
fi

build() { # build TARGET LOG
  [[ "$1" == "-" ]] && return 0
  cmake --build "$BUILD" --target "$1" -j "$JOBS" >"$2" 2>&1
}

# Names of the failed test cases in a JUnit report (ctest's or Catch2's).
failed_names() {
  python3 - "$1" <<'PYTHON'
import sys, xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except Exception as e:
    print("(no report: %s)" % e)
    sys.exit(0)
failed = [c for c in root.iter("testcase")
          if c.find("failure") is not None or c.find("error") is not None or c.get("status") == "fail"]
# Catch2 names a section "TEST_CASE/SECTION": one entry per test case, with its failed sections.
count = {}
for c in failed:
    name = c.get("name")
    if (c.get("classname") or "").endswith(".global"):
        name = name.split("/")[0]
    count[name] = count.get(name, 0) + 1
print("; ".join('"%s"%s' % (n, " (%d sections)" % k if k > 1 else "") for n, k in count.items())
      or "(none named)")
PYTHON
}

# run_check KIND ARG LOGBASE: 0 = the check passed, 1 = it failed (prints what failed), 2 = the
# check itself is broken (prints why).
run_check() {
  local kind="$1" arg="$2" base="$3"
  case "$kind" in
    catch)
      local probe="${arg%% *}" tag="${arg#* }"
      local exe
      exe="$(find "$BUILD" -name "$probe" -type f -perm -u+x | head -1)"
      [[ -n "$exe" ]] || { echo "(no program $probe)"; return 2; }
      "$exe" "$tag" -r junit -o "$base.xml" >"$base.out" 2>&1
      local rc=$?
      [[ $rc == 0 ]] && return 0
      failed_names "$base.xml"
      return 1 ;;
    ctest)
      ctest --test-dir "$BUILD" -R "$arg" --no-tests=error --output-junit "$base.xml" \
            --output-on-failure >"$base.out" 2>&1
      local rc=$?
      [[ $rc == 0 ]] && return 0
      failed_names "$base.xml"
      return 1 ;;
    ctest-skips)
      ctest --test-dir "$BUILD" -R "$arg" --no-tests=error --output-junit "$base.xml" \
            >"$base.out" 2>&1 || { echo "ctest failed (not a skip): $(failed_names "$base.xml")"; return 2; }
      bash "$SRC/scripts/ctest-skips.sh" "$BUILD" --junit "$base.xml" >>"$base.out" 2>&1
      local rc=$?
      [[ $rc == 0 ]] && return 0
      [[ $rc == 1 ]] || { echo "scripts/ctest-skips.sh exited $rc (see $base.out)"; return 2; }
      echo "scripts/ctest-skips.sh (exit 1): $(grep -E '^  SKIPPED' "$base.out" | awk '{print $2}' | paste -sd, -)"
      return 1 ;;
    ndebug)
      python3 - "$BUILD/compile_commands.json" "$arg" "$base" <<'PYTHON'
import json, shlex, subprocess, sys
db, under, base = sys.argv[1:4]
units = [u for u in json.load(open(db)) if ("/" + under + "/") in u["file"]]
if not units:
    print("(no translation unit under %s in compile_commands.json)" % under)
    sys.exit(2)
failed, built = [], []
with open(base + ".out", "w") as log:
    for u in units:
        cmd = u.get("arguments") or shlex.split(u["command"])
        cmd = [c for c in cmd] + ["-DNDEBUG", "-fsyntax-only"]
        p = subprocess.run(cmd, cwd=u["directory"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True)
        log.write("$ %s\n%s\n" % (" ".join(cmd), p.stdout))
        name = u["file"].split("/" + under + "/")[-1]
        (failed if p.returncode != 0 and "#error" in p.stdout else built).append(name)
# The check "passes" (the mutation survives) if any unit compiled under NDEBUG.
if built:
    print("compiled under NDEBUG: " + ", ".join(built))
    sys.exit(0)
print("#error in " + ", ".join("tests/%s/%s" % (under.split("/")[-1], f) for f in failed))
sys.exit(1)
PYTHON
      return $? ;;
    nopython)
      rm -rf "$WORK/build-nopython"
      cmake -S "$TREE" -B "$WORK/build-nopython" -G Ninja -DIAPF_BUILD_TESTS=ON -DIAPF_BUILD_CLI=ON \
            -DIAPF_BUILD_BENCH=OFF -DIAPF_INSTALL=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Python3=TRUE \
            "${extra[@]}" >"$base.out" 2>&1
      local rc=$?
      [[ $rc == 0 ]] && return 0
      if grep -qF -- "$arg" "$base.out"; then
        echo "configure error '$arg' (tests/cli_tests.cmake)"
        return 1
      fi
      echo "configure failed, but not with '$arg' (see $base.out)"
      return 2 ;;
  esac
  echo "(unknown check kind $kind)"
  return 1
}

# ---------------------------------------------------------------------------------------------
# Unmutated: build every target the mutations need, and run every check: each must pass (the
# ndebug check "passes" here with NDEBUG left out: the sources must compile as they are).
needs() { # needs MUTATION: the targets its build and its check need
  local t
  t="$(field 5 "$1")"
  [[ "$t" != "-" ]] && echo "$t"
  [[ "$(field 7 "$1")" == *cli* && "$t" != iapf_sim ]] && echo iapf_sim  # cli.* run iapf_sim
  return 0
}
targets=()
for m in "${selected[@]}"; do
  for t in $(needs "$m"); do
    [[ " ${targets[*]} " != *" $t "* ]] && targets+=("$t")
  done
done
broken_targets=" "
for t in "${targets[@]}"; do
  log "building $t (unmutated)"
  if ! build "$t" "$LOGS/build-$t.log"; then
    log "building $t failed on the unmutated copy ($LOGS/build-$t.log):"
    grep -m3 -E "error|FAILED" "$LOGS/build-$t.log" | cut -c1-300
    broken_targets+="$t "
  fi
done

declare -A baseline
for m in "${selected[@]}"; do
  kind="$(field 6 "$m")"
  arg="$(field 7 "$m")"
  key="$kind $arg"
  [[ -n "${baseline[$key]:-}" ]] && continue
  broken=""
  for t in $(needs "$m"); do
    [[ "$broken_targets" == *" $t "* ]] && broken="$t"
  done
  [[ -n "$broken" ]] && continue  # reported per mutation
  case "$kind" in
    ndebug) baseline[$key]=ok; continue ;;      # the build above compiled them without NDEBUG
    nopython) baseline[$key]=ok; continue ;;    # the configure above found python3
  esac
  log "unmutated check: $key"
  if out="$(run_check "$kind" "$arg" "$LOGS/baseline-$(tr -c 'A-Za-z0-9_' '_' <<<"$key")")"; then
    baseline[$key]=ok
  else
    baseline[$key]="fails unmutated: $out"
    log "  fails unmutated: $out"
  fi
done

# ---------------------------------------------------------------------------------------------
results=()
bad=0
for m in "${selected[@]}"; do
  id="$(field 1 "$m")"; item="$(field 2 "$m")"; what="$(field 3 "$m")"; file="$(field 4 "$m")"
  target="$(field 5 "$m")"; kind="$(field 6 "$m")"; arg="$(field 7 "$m")"
  base="$LOGS/$id"
  status=""; caught=""
  broken=""
  for t in $(needs "$m"); do
    [[ "$broken_targets" == *" $t "* ]] && broken="$t"
  done
  if [[ -n "$broken" ]]; then
    status="INVALID"; caught="$broken does not build unmutated: $LOGS/build-$broken.log"
  elif [[ "${baseline["$kind $arg"]}" != ok ]]; then
    status="INVALID"; caught="${baseline["$kind $arg"]}"
  elif [[ "$file" != "-" ]]; then
    path="$TREE/$file"
    cp "$path" "$WORK/original"
    n="$(nfields "$m")"
    for ((k = 8; k <= n; k++)); do
      expr="$(field "$k" "$m")"
      cp "$path" "$WORK/before"
      sed -E -i -e "$expr" "$path"
      if cmp -s "$path" "$WORK/before"; then
        status="NOT APPLIED"; caught="sed expression $((k - 7)) matched nothing in $file"
        break
      fi
    done
    diff -u "$WORK/original" "$path" >"$base.diff"
  fi
  if [[ -z "$status" ]]; then
    log "$id: $what ($file)"
    if ! build "$target" "$base.build.log"; then
      status="NO BUILD"; caught="the mutated copy does not build: $base.build.log"
    else
      caught="$(run_check "$kind" "$arg" "$base")"
      case $? in
        0) status="SURVIVED"; caught="${caught:-every check passed}" ;;
        1) status="caught" ;;
        *) status="BROKEN" ;;
      esac
    fi
  fi
  if [[ "$file" != "-" && -f "$WORK/original" ]]; then
    cp "$WORK/original" "$TREE/$file"  # a fresh mtime: the next build undoes the mutation
    rm -f "$WORK/original"
  fi
  [[ "$status" == caught ]] || bad=1
  log "  $status: $caught"
  results+=("$id|$item|$what|$status|$caught")
done

echo
printf '%-4s %-4s %-58s %-11s %s\n' "id" "item" "mutation" "result" "caught by"
printf '%-4s %-4s %-58s %-11s %s\n' "----" "----" "--------" "------" "---------"
for r in "${results[@]}"; do
  IFS='|' read -r id item what status caught <<<"$r"
  printf '%-4s %-4s %-58s %-11s %s\n' "$id" "$item" "$what" "$status" "$caught"
done
echo
if [[ $bad == 0 ]]; then
  log "all ${#results[@]} mutations caught (logs: $LOGS)"
else
  log "some mutations were not caught, or the check is broken (logs: $LOGS)"
fi
exit $bad
