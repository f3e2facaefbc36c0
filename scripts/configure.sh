#!/usr/bin/env bash
# Configures one of the project's build trees from its CMake preset (CMakePresets.json), which sets every
# option the scripts rely on, whatever an earlier configure left in the cache. Uses ccache when it is
# installed (CCACHE_BASEDIR makes a clone in another folder hit the same cache); works without it.
# Usage: scripts/configure.sh release|sanitize [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=$1
shift
cmake=(cmake)
# fmpy installs a newer cmake into .venv; the project's build uses the system CMake
[ -x /usr/bin/cmake ] && cmake=(/usr/bin/cmake)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="$PWD"
  # the tests' precompiled header (tests/CMakeLists.txt): ccache caches a unit compiled with one only under this
  # sloppiness (it hashes the precompiled header itself instead)
  launcher=("-DCMAKE_CXX_COMPILER_LAUNCHER=env;CCACHE_SLOPPINESS=pch_defines,time_macros;ccache")
else
  launcher=(-UCMAKE_CXX_COMPILER_LAUNCHER)
fi
"${cmake[@]}" --preset "$preset" "${launcher[@]}" "$@" >/dev/null
