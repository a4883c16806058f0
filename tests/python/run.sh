#!/usr/bin/env bash
# Builds NylonLine.fmu and Parachute.fmu and runs the Python tests: the FMU through fmpy, fmutool and
# libcosimpy, and the parachute system (SSP) in both masters (tests/python/test_system.py).
# The venv lives in target/fmu-venv (or $FMU_VENV); packages are pinned in tests/python/requirements.txt.
#   bash tests/python/run.sh [PYTEST ARGS]    build, install, test
#   bash tests/python/run.sh --setup          build and install only (tests/run, before the suites
#                                             that share the FMUs and the venv run side by side)
set -euo pipefail
cd "$(dirname "$0")/../.."
./fmu-build
cargo build --release --quiet --example fmu_droptest_ref
venv="${FMU_VENV:-target/fmu-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/python/requirements.txt
if [ "${1:-}" = "--setup" ]; then exit 0; fi
export PATH="$PWD/$venv/bin:$PATH"
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider tests/python "$@"
