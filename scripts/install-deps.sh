#!/usr/bin/env bash
# Install the Debian packages iapf needs, only those missing. Idempotent; silent when all present.
#   scripts/install-deps.sh [PACKAGE ...]     further packages a caller needs (e.g. test.sh's
#                                             sanitizer build: clang-14 and its runtimes)
# Set IAPF_SKIP_DEPS=1 to skip (e.g. a machine whose packages are managed elsewhere).
set -euo pipefail

packages=(
  build-essential
  cmake
  libeigen3-dev
  libfcl-dev
  libccd-dev
  libyaml-cpp-dev
  catch2
  libbenchmark-dev
  python3-venv
  python3-dev
  ccache
  python3-jsonschema
  python3-yaml
  "$@"
)

if [[ "${IAPF_SKIP_DEPS:-0}" == 1 ]]; then
  exit 0
fi

if ! command -v dpkg >/dev/null 2>&1; then
  echo "install-deps: no dpkg (not Debian/Ubuntu); install by hand: ${packages[*]}" >&2
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and not root, and no sudo." >&2
  echo "install-deps: as root run: apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
