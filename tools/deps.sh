#!/usr/bin/env bash
# deps.sh [--cross] - install what hilkit needs on Debian or Ubuntu (idempotent; apt is skipped
# entirely when everything is present). --cross adds the ARM cross compilers, newlib and QEMU
# for the target presets (aarch64-linux, armhf-linux, cortex-m4f, cortex-m0, cortex-m0-double).
# chromium: headless, for the test of hilkit replay report (tests/p_replay_py).
# Root or a user with sudo; the machine's apt configuration is never written (tools/hk_apt.sh),
# and a deb-src file an earlier hilkit wrote there is removed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/hk_apt.sh"
step="deps.sh${1:+ $1}"
hk_apt_init "$step"
pkgs=(cmake ninja-build gcc g++ pkg-config libcmocka-dev libeigen3-dev liblcm-dev liblcm-bin iproute2 can-utils chromium)
if [ "${1:-}" = --cross ]; then
  pkgs+=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross gcc-arm-linux-gnueabihf libc6-dev-armhf-cross
    gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-user qemu-system-arm xz-utils)
fi
hk_apt_install "${pkgs[@]}" || { echo "$step: then rerun: bash tools/deps.sh${1:+ $1}" >&2; exit 1; }
