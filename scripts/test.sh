#!/usr/bin/env bash
# What CI runs (.ci/run). Installs what is missing, builds everything with warnings as errors, and runs the
# default suite through ctest (Release); then the memory / C-boundary / CLI subset again under AddressSanitizer
# + UndefinedBehaviorSanitizer at -O1 (the tests labelled `sanitize`). Every option comes from the presets in
# CMakePresets.json, so an earlier `scripts/run.sh` (or any other configure of build/) cannot change what runs,
# and a run that executes no test fails. GYRO_SANITIZE=0 skips the sanitizer pass.
# Opt-in: ctest --test-dir build -L slow;  scripts/configure.sh bench && cmake --build build-bench && ctest --preset bench
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc)
cmake=cmake
[ -x /usr/bin/cmake ] && cmake=/usr/bin/cmake
ctest=ctest
[ -x /usr/bin/ctest ] && ctest=/usr/bin/ctest
scripts/configure.sh release
"$cmake" --build build -j "$jobs"
"$ctest" --test-dir build -LE "slow|bench" --no-tests=error --output-on-failure -j "$jobs"
if [ "${GYRO_SANITIZE:-1}" != "0" ]; then
  scripts/configure.sh sanitize
  "$cmake" --build build-sanitize -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$ctest" --test-dir build-sanitize -L sanitize -LE "slow|bench" --no-tests=error --output-on-failure -j "$jobs"
fi
