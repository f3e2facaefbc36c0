#!/bin/sh
# venv_python.sh PYTHON SCRIPT ARGS...: runs a test script with the project's .venv python, and fails (never
# skips) with what to do when that python is not there.
py=$1
shift
if [ ! -x "$py" ]; then
  echo "$py is missing: run scripts/setup.sh (it creates .venv with fmpy, which the FMU tests need)" >&2
  exit 1
fi
exec "$py" "$@"
