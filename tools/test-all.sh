#!/usr/bin/env bash
# test-all.sh - install dependencies, then build and run every test: on the host in the double,
# float, fixed (Q15.16), sanitize (double, ASan + UBSan) and sanitize-fixed presets, then on the
# targets under emulation: aarch64-linux and armhf-linux (qemu-user), cortex-m4f (float),
# cortex-m0 (fixed) and cortex-m0-double (qemu-system-arm, MPS2 boards).
# A target whose compiler or emulator cannot be installed is reported as SKIPPED with the
# reason; under CI=true that is a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
bash tools/pyenv.sh >/dev/null # LCM's Python bindings for the Python controller and log tests
start=$(date +%s)
host=(double float fixed sanitize sanitize-fixed)
targets=(aarch64-linux armhf-linux cortex-m4f cortex-m0 cortex-m0-double)
run() {
  local p=$1 t0
  t0=$(date +%s)
  echo "=== preset $p ==="
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p"
  ctest --preset "$p"
  echo "=== preset $p passed in $(( $(date +%s) - t0 )) s"
}
for p in "${host[@]}"; do run "$p"; done
skipped=()
bash tools/deps.sh --cross || true
need() { command -v "$1" >/dev/null || { skipped+=("$2: $1 not installed"); return 1; }; }
for p in "${targets[@]}"; do
  case $p in
    aarch64-linux) need aarch64-linux-gnu-gcc "$p" && need qemu-aarch64 "$p" || continue
      # arm64 liblcm for the LCM port (build/sysroot-arm64); without it the preset runs without
      # LCM, which ports/lcm refuses under CI=true
      bash tools/sysroot-arm64.sh || echo "test-all.sh: no arm64 liblcm: $p without the LCM port" >&2 ;;
    armhf-linux) need arm-linux-gnueabihf-gcc "$p" && need qemu-arm "$p" || continue ;;
    cortex-*) need arm-none-eabi-gcc "$p" && need qemu-system-arm "$p" || continue ;;
  esac
  [ -n "$(cmake --list-presets 2>/dev/null | grep "\"$p\"")" ] || { skipped+=("$p: no such preset"); continue; }
  run "$p"
done
for s in "${skipped[@]}"; do echo "SKIPPED $s"; done
if [ ${#skipped[@]} -gt 0 ] && [ "${CI:-}" = true ]; then
  echo "test-all.sh: ${#skipped[@]} target(s) skipped under CI=true: failing" >&2
  exit 1
fi
echo "all presets passed in $(( $(date +%s) - start )) s"
