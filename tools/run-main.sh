#!/usr/bin/env bash
# run-main.sh - build hilkit (double preset) and run the main job: the servo plant (DC motor,
# gear, elastic shaft, load with LuGre friction, encoder) for 2 s of simulated time with its
# default method, trajectory to servo.csv. HK_PLANT picks another plant (hilkit list); extra
# arguments go to `hilkit run`, e.g. HK_PLANT=induction_drive tools/run-main.sh --t 5.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset double >/dev/null
cmake --build --preset double --target hilkit
plant=${HK_PLANT:-servo}
./build/double/tools/hilkit/hilkit run "$plant" --every 10 --out "$plant.csv" "$@"
echo "wrote $plant.csv ($(wc -l <"$plant.csv") lines); last row:"
tail -n 1 "$plant.csv"
