#!/usr/bin/env bash
# run-main.sh - build hilkit (double preset) and run the main job: the servo4 plant for 2 s of
# simulated time with its default method, trajectory to servo4.csv. Extra arguments go to
# `hilkit run`, e.g. tools/run-main.sh --method rosenbrock2 --t 5.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset double >/dev/null
cmake --build --preset double --target hilkit
./build/double/tools/hilkit/hilkit run servo4 --out servo4.csv "$@"
echo "wrote servo4.csv ($(wc -l <servo4.csv) lines); last row:"
tail -n 1 servo4.csv
