#!/bin/sh
# run_pytest.sh PYTHON SOURCE_DIR WORK_DIR [GYRO_CLI]: ctest's Python tests (python/tests/CMakeLists.txt), run in
# WORK_DIR with GYRO_CLI set. Fails (never skips) when the venv's python is missing.
#   GYRO_PYTHON_PACKAGE set: pytest imports the package gyro from that folder (the Release build's own, staged in
#     the build tree); nothing is installed.
#   unset: builds and installs the package from SOURCE_DIR (pip install ., the venv's nanobind and
#     scikit-build-core, no build isolation, so no network) into WORK_DIR/site, a build-local target that leaves
#     .venv as it is, and pytest imports it from there.
# GYRO_PYTEST_MARK selects the tests by marker ("not slow": the default run; "slow"); GYRO_PYTEST_FILES, the test
# files of python/tests to run (default: all of them).
set -eu
py=$1
src=$2
work=$3
cli=${4:-}
if [ ! -x "$py" ]; then
  echo "$py is missing: run scripts/setup.sh (it creates .venv with numpy, scipy, pytest, nanobind and" \
       "scikit-build-core, which the Python tests need)" >&2
  exit 1
fi
mkdir -p "$work"
site=${GYRO_PYTHON_PACKAGE:-}
if [ -z "$site" ]; then
  site=$work/site
  # the extension compiles the CLI's subcommands: with ccache, a rebuild after a clean one hits the cache
  # (CCACHE_BASEDIR: the paths below the source folder are the same relative ones) (sloppiness: the bindings'
  # translation units use a precompiled header, which ccache caches only so)
  if command -v ccache >/dev/null 2>&1; then
    export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$src"
    export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}"
  fi
  "$py" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --upgrade \
    --target "$site" --config-settings=build-dir="$work/build" "$src"
fi
export PYTHONPATH="$site${PYTHONPATH:+:$PYTHONPATH}"
if [ -n "$cli" ]; then export GYRO_CLI="$cli"; fi
tests=""
for f in ${GYRO_PYTEST_FILES:-}; do tests="$tests $src/python/tests/$f"; done
cd "$work"
# shellcheck disable=SC2086 (the file names are words)
exec "$py" -m pytest -q -p no:cacheprovider -m "${GYRO_PYTEST_MARK:-not slow}" ${tests:-"$src/python/tests"}
