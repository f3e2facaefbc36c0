#!/usr/bin/env bash
# Installs the Debian packages gyro needs, if any is missing (run as root, or with sudo available).
# Usage: scripts/setup.sh [bench]   (bench: also the benchmarks' peers, scripts/requirements-bench.txt)
set -euo pipefail
with_bench=0
if [ "${1:-}" = bench ]; then with_bench=1; fi
packages=(cmake ninja-build g++ libeigen3-dev libsundials-dev catch2 libcli11-dev libtomlplusplus-dev libboost-dev
          libgeographiclib-dev  # the WGS-84 tests' reference (tests/models/earth_test.cpp)
          clang-14 libclang-rt-14-dev libomp-14-dev)  # the sanitizer build (clang; SUNDIALS wants OpenMP) and its fuzzers
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
apt_updated=0
apt_install() {
  echo "setup: installing $*" >&2
  if [ "$apt_updated" -eq 0 ]; then $SUDO apt-get update -qq; apt_updated=1; fi
  $SUDO apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}
if [ ${#missing[@]} -ne 0 ]; then apt_install "${missing[@]}"; fi

# The Python test tools (scripts/requirements.txt: fmpy, which also carries the FMI 2.0 headers fmu/ is
# compiled against) in the project's own .venv. A venv that cannot be created because ensurepip is missing
# (Debian's python3 without python3-venv) gets the package, and the system python3 is used for it.
cd "$(dirname "$0")/.."
venv=.venv
requirements=scripts/requirements.txt
if [ ! -x "$venv/bin/python" ]; then
  rm -rf "$venv"
  if ! python3 -m venv "$venv" >/dev/null 2>&1; then
    rm -rf "$venv"
    dpkg-query -W -f='${Status}' python3-venv 2>/dev/null | grep -q "install ok installed" || apt_install python3-venv
    /usr/bin/python3 -m venv "$venv"
  fi
fi
# pip runs only when a pinned requirement is not what .venv holds (a stamp of the requirements file)
stamp=$venv/.requirements.installed
if ! cmp -s "$requirements" "$stamp"; then
  echo "setup: installing the Python requirements into $venv" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$requirements"
  cp "$requirements" "$stamp"
fi
# the benchmarks' peers (heyoka), only when asked for: the default setup and test run do not need them
bench_requirements=scripts/requirements-bench.txt
bench_stamp=$venv/.requirements-bench.installed
if [ "$with_bench" -eq 1 ] && ! cmp -s "$bench_requirements" "$bench_stamp"; then
  echo "setup: installing the benchmark peers into $venv" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$bench_requirements"
  cp "$bench_requirements" "$bench_stamp"
fi
