#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors, and runs the default test
# suite through ctest; then the same suite under AddressSanitizer + UndefinedBehaviorSanitizer.
# GYRO_SANITIZE=0 skips the sanitizer pass. Slow cases and benchmarks (labels slow, bench) are skipped:
#   ctest --test-dir build -L slow     ctest --test-dir build -L bench
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGYRO_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build -LE "slow|bench" --output-on-failure -j "$jobs"
if [ "${GYRO_SANITIZE:-1}" != "0" ]; then
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGYRO_WERROR=ON -DGYRO_SANITIZE=ON \
    -DGYRO_BUILD_BENCH=OFF >/dev/null
  cmake --build build-sanitize -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-sanitize -LE "slow|bench" --output-on-failure -j "$jobs"
fi
