#!/usr/bin/env bash
# Create the Python environment for tools/plot_run.py, tools/reproduce.py and the iapf module:
#   .venv/ in the repository root, with the packages of tools/requirements.txt and
#   python/requirements.txt (numpy, pandas, Dask, nanobind, ...: docs/python.md).
# Idempotent: installs only what is missing and prints nothing but the last line when all is in
# place. The last line of stdout is always the venv's python (use it to run the tools).
#
#   scripts/setup-python.sh            # then: "$(scripts/setup-python.sh | tail -n1)" tools/...
#
# Environment: PYTHON=python3.X to choose the interpreter the venv is made from.
# On Debian, a python3 without the venv module gets python3-venv through apt-get (as root, or
# with sudo).
# Exit status: 0 ready; 77 the venv or the packages could not be installed (e.g. no network;
# the message says what failed); 1 any other error.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
reqs=("$root/tools/requirements.txt" "$root/python/requirements.txt")
vpy="$venv/bin/python"
python="${PYTHON:-python3}"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT

say() { echo "setup-python: $*" >&2; }
fail_install() {  # what failed; the captured output goes to stderr
  say "$1"
  sed 's/^/  | /' "$log" >&2
  say "the Python tools cannot be set up (exit 77)"
  exit 77
}

# Checks, without the network, that every pinned "name==version" of the requirements files is
# installed and that matplotlib imports with the headless backend.
satisfied() {
  "$vpy" - "${reqs[@]}" >/dev/null 2>&1 <<'PY'
import re, sys
from importlib import metadata
lines = [line for path in sys.argv[1:] for line in open(path)]
for line in lines:
    line = line.split("#", 1)[0].strip()
    if not line:
        continue
    m = re.fullmatch(r"([A-Za-z0-9_.\-]+)\s*==\s*([^\s;]+)", line)
    if not m:
        sys.exit(f"unsupported requirement line: {line}")
    if metadata.version(m.group(1)) != m.group(2):
        sys.exit(1)
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot, numpy  # noqa: E401,F401
PY
}

as_root() {
  if [[ "$(id -u)" == 0 ]]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else return 1
  fi
}

has_venv() { "$1" -c 'import venv, ensurepip' >/dev/null 2>&1; }

# 1. The venv (re-created when it is broken, e.g. its interpreter was removed).
if [[ -x "$vpy" ]] && ! "$vpy" -c 'import sys' >/dev/null 2>&1; then
  say "$venv is broken, re-creating it"
  rm -rf "$venv"
fi
if [[ ! -x "$vpy" ]]; then
  if ! command -v "$python" >/dev/null 2>&1; then
    say "no $python on PATH"
    exit 1
  fi
  if ! has_venv "$python"; then
    if command -v apt-get >/dev/null 2>&1 && command -v dpkg >/dev/null 2>&1; then
      say "$python has no venv module: installing python3-venv with apt-get"
      if ! { as_root apt-get update -qq && as_root env DEBIAN_FRONTEND=noninteractive \
               apt-get install -y -qq python3-venv; } >"$log" 2>&1; then
        fail_install "apt-get install python3-venv failed (not root and no sudo, or no network)"
      fi
      # Debian's python3-venv serves Debian's interpreter.
      has_venv "$python" || python=/usr/bin/python3
    fi
    has_venv "$python" || { say "$python has no venv/ensurepip module"; exit 77; }
  fi
  if ! "$python" -m venv "$venv" >"$log" 2>&1; then
    rm -rf "$venv"
    fail_install "$python -m venv $venv failed"
  fi
fi

# 2. The packages.
if ! satisfied; then
  say "installing tools/requirements.txt and python/requirements.txt into $venv"
  if ! "$vpy" -m pip install --disable-pip-version-check -q -r "${reqs[0]}" -r "${reqs[1]}" \
       >"$log" 2>&1; then
    fail_install "pip install -r tools/requirements.txt -r python/requirements.txt failed (is PyPI reachable?)"
  fi
  if ! satisfied; then
    "$vpy" -c 'import matplotlib.pyplot' >"$log" 2>&1 || true
    fail_install "the packages were installed but do not import"
  fi
fi

echo "$vpy"
