#!/usr/bin/env bash
# The main job: install what is missing, build gyro, and run the default scenario — the Cardan gyro
# on the rotating Earth (1000 rev/s rotor, latitude 60°) — writing earth.csv (trajectory) and
# earth-marks.csv (marked points), and printing a summary. Usage: scripts/run.sh [seconds, default 600]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGYRO_BUILD_TESTS=OFF -DGYRO_BUILD_BENCH=OFF >/dev/null
cmake --build build --target gyro_cli
build/apps/gyro cardan --scenario earth --t-end "${1:-600}" --dt-out 1 --out earth.csv --marks earth-marks.csv \
  --summary earth-summary.json
echo "wrote earth.csv, earth-marks.csv, earth-summary.json"
