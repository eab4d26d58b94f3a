#!/usr/bin/env bash
# Install the browser of the browser tests (tests/python/test_replay.py renders tools/replay.py's
# HTML in headless Chromium and looks at the screenshots): Debian's `chromium`, and
# `fonts-dejavu-core` so that the page's text has a font.
# Idempotent: prints nothing but the last line when the browser is already there. The last line
# of stdout is always the browser's path.
#
#   scripts/install-browser.sh          # then: "$(scripts/install-browser.sh | tail -n1)" --headless ...
#
# Environment: CHROMIUM=/path/to/browser to use that browser instead (nothing is installed).
# Installs with apt-get, as root or with `sudo -n` (never asks for a password).
# Exit status: 0 ready; 77 the browser cannot be installed here (no apt-get, not root and no
# sudo, or no network: the message says what failed); 1 any other error.
set -euo pipefail

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
say() { echo "install-browser: $*" >&2; }

# The Debian wrapper /usr/bin/chromium prints a harmless shell warning on stderr: ignore stderr.
works() { "$1" --version >/dev/null 2>&1; }

find_browser() {
  local c p
  for c in chromium chromium-browser; do
    if p="$(command -v "$c" 2>/dev/null)" && works "$p"; then
      echo "$p"
      return 0
    fi
  done
  return 1
}

if [[ -n "${CHROMIUM:-}" ]]; then
  if works "$CHROMIUM"; then
    echo "$CHROMIUM"
    exit 0
  fi
  say "CHROMIUM=$CHROMIUM does not run"
  exit 1
fi

if p="$(find_browser)"; then
  echo "$p"
  exit 0
fi

as_root() {
  if [[ "$(id -u)" == 0 ]]; then "$@"
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then sudo -n "$@"
  else return 1
  fi
}

if ! command -v apt-get >/dev/null 2>&1; then
  say "no chromium on PATH and no apt-get to install it (set CHROMIUM=/path/to/chromium)"
  exit 77
fi
if [[ "$(id -u)" != 0 ]] && ! { command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; }; then
  say "no chromium, and apt-get needs root: run as root or with password-less sudo"
  exit 77
fi
say "installing chromium with apt-get"
if ! { as_root apt-get update -qq &&
       as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
         chromium fonts-dejavu-core; } >"$log" 2>&1; then
  say "apt-get install chromium failed (no network, or no such package here):"
  sed 's/^/  | /' "$log" >&2
  exit 77
fi
if p="$(find_browser)"; then
  echo "$p"
  exit 0
fi
say "chromium was installed but does not run:"
chromium --version >&2 || true
exit 77
