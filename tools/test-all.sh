#!/usr/bin/env bash
# test-all.sh - install dependencies, then build and run every test in the four presets:
# double, float, fixed (Q15.16), sanitize (double with ASan + UBSan) and sanitize-fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
start=$(date +%s)
for p in double float fixed sanitize sanitize-fixed; do
  echo "=== preset $p ==="
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p"
  ctest --preset "$p"
done
echo "all five presets passed in $(( $(date +%s) - start )) s"
