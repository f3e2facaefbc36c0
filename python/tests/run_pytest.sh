#!/bin/sh
# run_pytest.sh PYTHON SOURCE_DIR WORK_DIR [GYRO_CLI]: ctest's Python tests (python/tests/CMakeLists.txt).
# Builds and installs the package from SOURCE_DIR (pip install ., the venv's nanobind and scikit-build-core, no
# build isolation, so no network) into WORK_DIR/site, a build-local target that leaves .venv as it is, then runs
# pytest on python/tests with that site first on the path and GYRO_CLI set. Fails (never skips) when the venv's
# python is missing. GYRO_PYTEST_MARK selects the tests by marker ("not slow": the default run; "slow").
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
# the extension compiles the CLI's subcommands: with ccache, a second work folder (the slow test's) or a rebuild
# after a clean one hits the cache (CCACHE_BASEDIR: the paths below the source folder are the same relative ones)
# (sloppiness: the bindings' translation units use a precompiled header, which ccache caches only so)
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$src"
  export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}"
fi
"$py" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --upgrade \
  --target "$work/site" --config-settings=build-dir="$work/build" "$src"
export PYTHONPATH="$work/site${PYTHONPATH:+:$PYTHONPATH}"
if [ -n "$cli" ]; then export GYRO_CLI="$cli"; fi
cd "$work"
exec "$py" -m pytest -q -p no:cacheprovider -m "${GYRO_PYTEST_MARK:-not slow}" "$src/python/tests"
