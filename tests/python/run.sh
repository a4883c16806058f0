#!/usr/bin/env bash
# Builds NylonLine.fmu and Parachute.fmu and runs the Python tests: the FMU through fmpy, fmutool and
# libcosimpy, and the parachute system (SSP) in both masters (tests/python/test_system.py).
# The venv lives in target/fmu-venv (or $FMU_VENV); packages are pinned in tests/python/requirements.txt.
#   bash tests/python/run.sh [PYTEST ARGS]    install, build, test
#   bash tests/python/run.sh --venv           the venv only (tests/run makes it while it lints)
set -euo pipefail
cd "$(dirname "$0")/../.."
venv="${FMU_VENV:-target/fmu-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/python/requirements.txt
if [ "${1:-}" = "--venv" ]; then exit 0; fi
./fmu-build
cargo build --release --quiet --example fmu_droptest_ref
export PATH="$PWD/$venv/bin:$PATH"
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider tests/python "$@"
