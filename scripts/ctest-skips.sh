#!/usr/bin/env bash
# Which tests the last ctest run skipped, by name and count; exit 1 when one of them may not be.
#
#   scripts/ctest-skips.sh BUILD_DIR [--allow LABEL[,LABEL...]]... [--allow-test REGEX]...
#                          [--junit FILE]
#
# ctest shows a test that exits with its SKIP_RETURN_CODE (77 here: cli.output.*, python.*,
# cli.unwritable_out) or matches its SKIP_REGULAR_EXPRESSION as "Skipped" and still exits 0, and
# Testing/Temporary/LastTest.log records it as passed. So the run must write a JUnit report:
#
#   ctest --test-dir BUILD_DIR --output-junit ctest-junit.xml ...   (CMake >= 3.21)
#
# (a relative path is relative to BUILD_DIR; scripts/test.sh passes extra arguments to ctest).
# This script reads BUILD_DIR/ctest-junit.xml (or --junit FILE) and the tests' labels
# (ctest --show-only=json-v1), and prints every skipped or disabled test with its labels and
# reason. It exits 1 when any of them is not allowed: by a label in the allow list (--allow,
# repeatable or comma-separated) or by its name (--allow-test, a Python regular expression that
# must match the whole name; repeatable), and 2 on a usage error or a missing or unreadable
# report. Tests that the run did not select (-R/-E/-L/-LE) are counted, not listed.
set -euo pipefail

usage() {
  sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[[ $# -ge 1 ]] || usage
build_dir="$1"
shift
allow=""
allow_tests=()
junit=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --allow) [[ $# -ge 2 ]] || usage; allow="${allow:+$allow,}$2"; shift 2 ;;
    --allow=*) allow="${allow:+$allow,}${1#--allow=}"; shift ;;
    --allow-test) [[ $# -ge 2 ]] || usage; allow_tests+=("$2"); shift 2 ;;
    --allow-test=*) allow_tests+=("${1#--allow-test=}"); shift ;;
    --junit) [[ $# -ge 2 ]] || usage; junit="$2"; shift 2 ;;
    --junit=*) junit="${1#--junit=}"; shift ;;
    -h|--help) usage ;;
    *) echo "ctest-skips: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ -d "$build_dir" ]] || { echo "ctest-skips: no build directory $build_dir" >&2; exit 2; }
junit="${junit:-$build_dir/ctest-junit.xml}"
if [[ ! -f "$junit" ]]; then
  echo "ctest-skips: no JUnit report $junit: run ctest with --output-junit ctest-junit.xml" >&2
  exit 2
fi

labels_json="$(mktemp)"
trap 'rm -f "$labels_json"' EXIT
ctest --test-dir "$build_dir" --show-only=json-v1 >"$labels_json" || {
  echo "ctest-skips: ctest --test-dir $build_dir --show-only=json-v1 failed" >&2
  exit 2
}

python3 - "$junit" "$labels_json" "$allow" ${allow_tests[@]+"${allow_tests[@]}"} <<'PYTHON'
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

junit, labels_json, allow = sys.argv[1], sys.argv[2], {a for a in sys.argv[3].split(",") if a}
allow_tests = [re.compile(r) for r in sys.argv[4:]]
try:
    root = ET.parse(junit).getroot()
except (OSError, ET.ParseError) as e:
    print("ctest-skips: cannot read %s: %s" % (junit, e), file=sys.stderr)
    sys.exit(2)

labels = {}
for t in json.load(open(labels_json)).get("tests", []):
    for p in t.get("properties", []):
        if p.get("name") == "LABELS":
            labels[t["name"]] = list(p.get("value", []))
    labels.setdefault(t["name"], [])

cases = root.iter("testcase")
ran, skipped = 0, []
for c in cases:
    name, status = c.get("name"), c.get("status")
    skip = c.find("skipped")
    if status == "disabled":
        skipped.append((name, "disabled (DISABLED property)"))
    elif status == "notrun" and skip is not None and \
            skip.get("message", "").startswith(("SKIP_RETURN_CODE", "SKIP_REGULAR_EXPRESSION")):
        skipped.append((name, skip.get("message")))
    else:  # run (passed or failed), or not run for a failure ctest already counts
        ran += 1
selected = ran + len(skipped)
not_selected = len(labels) - selected

bad = []
print("ctest-skips: %d of %d selected tests skipped (%s); %d tests of %s not selected by the run"
      % (len(skipped), selected, junit, max(not_selected, 0), os.path.dirname(junit) or "."))
for name, why in skipped:
    ls = labels.get(name, [])
    ok = bool(allow.intersection(ls)) or any(r.fullmatch(name) for r in allow_tests)
    if not ok:
        bad.append(name)
    print("  %-8s %s  [labels: %s]  %s" % ("allowed" if ok else "SKIPPED", name,
                                            ",".join(ls) or "none", why))
if bad:
    print("ctest-skips: %d skipped test%s not allowed (labels {%s}, names %s): %s"
          % (len(bad), "" if len(bad) == 1 else "s", ",".join(sorted(allow)),
             "|".join(r.pattern for r in allow_tests) or "none", " ".join(bad)))
    sys.exit(1)
sys.exit(0)
PYTHON
