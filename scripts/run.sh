#!/usr/bin/env bash
# The main job: install what is missing, build gyro, and run the default scenario — the Cardan gyro on
# the rotating Earth (1000 rev/s rotor, latitude 60°, compensating push) — directly for the first
# [seconds] (default 600) into earth.csv, then one sidereal day of the released gyro with the marked-point
# averaging driver into earth-day-marked.csv; each prints a summary (also as JSON).
# It builds only the CLI, in the same tree and with the same options as scripts/test.sh, so either may run first.
# Usage: scripts/run.sh [seconds]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake=cmake
[ -x /usr/bin/cmake ] && cmake=/usr/bin/cmake
scripts/configure.sh release
"$cmake" --build build --target gyro_cli
build/apps/gyro cardan --scenario earth --t-end "${1:-600}" --dt-out 1 --out earth.csv --summary earth-summary.json
build/apps/gyro cardan --scenario earth --driver averaged --t-end 86164 --out earth-day-marked.csv \
  --marks earth-day-marks.csv --summary earth-day-summary.json
echo "wrote earth.csv, earth-summary.json, earth-day-marked.csv, earth-day-marks.csv, earth-day-summary.json"
