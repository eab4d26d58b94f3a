#!/usr/bin/env bash
# Install the Debian packages of the ARM proof (scripts/test-arm.sh), only those missing.
# Idempotent; silent when all are present.
#   g++-aarch64-linux-gnu            aarch64 Linux cross compiler (+ its libc/libstdc++ sysroot
#                                    in /usr/aarch64-linux-gnu, used by qemu-aarch64 -L)
#   gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib, libnewlib-arm-none-eabi
#                                    bare-metal Cortex-M compiler, C++ library, newlib (rdimon)
#   qemu-user                        qemu-aarch64 (runs the aarch64 tests)
#   qemu-system-arm                  qemu-system-arm -M mps2-an500 (Cortex-M7 board)
# Exit status: 0 installed or already present; 77 (ctest's SKIP) when it cannot install (not
# Debian, not root and no sudo, or apt-get failed, e.g. offline). IAPF_SKIP_DEPS=1: only check.
set -uo pipefail

packages=(
  g++-aarch64-linux-gnu
  gcc-arm-none-eabi
  libstdc++-arm-none-eabi-newlib
  libnewlib-arm-none-eabi
  qemu-user
  qemu-system-arm
)

missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
else
  echo "install-arm: no dpkg (not Debian/Ubuntu); install by hand: ${packages[*]}" >&2
  exit 77
fi

[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ "${IAPF_SKIP_DEPS:-0}" == 1 ]]; then
  echo "install-arm: missing ${missing[*]} (IAPF_SKIP_DEPS=1: not installing)" >&2
  exit 77
fi

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo=(sudo -n)
else
  echo "install-arm: missing ${missing[*]}, not root and no password-less sudo." >&2
  echo "install-arm: as root run: apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 77
fi

echo "install-arm: installing ${missing[*]}" >&2
if ! "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq; then
  echo "install-arm: apt-get update failed" >&2
  exit 77
fi
if ! "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
  echo "install-arm: apt-get install ${missing[*]} failed" >&2
  exit 77
fi
exit 0
