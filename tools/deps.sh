#!/usr/bin/env bash
# deps.sh [--cross] - install what hilkit needs on Debian or Ubuntu (idempotent; apt is skipped
# entirely when everything is present). --cross adds the ARM cross compilers, newlib and QEMU
# for the target presets (aarch64-linux, armhf-linux, cortex-m4f, cortex-m0, cortex-m0-double).
# chromium: headless, for the test of hilkit replay report (tests/p_replay_py).
set -euo pipefail
pkgs=(cmake ninja-build gcc g++ pkg-config libcmocka-dev libeigen3-dev liblcm-dev liblcm-bin iproute2 can-utils chromium)
if [ "${1:-}" = --cross ]; then
  pkgs+=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross gcc-arm-linux-gnueabihf libc6-dev-armhf-cross
    gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-user qemu-system-arm xz-utils)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if ! command -v apt-get >/dev/null; then
  echo "deps.sh: missing ${missing[*]} and no apt-get here: install them by hand" >&2
  exit 1
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "deps.sh: installing ${missing[*]}" >&2
$sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
