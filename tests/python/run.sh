#!/usr/bin/env bash
# Builds NylonLine.fmu and Parachute.fmu and runs the Python tests: the FMU through fmpy, fmutool and
# libcosimpy, and the parachute system (SSP) in both masters (tests/python/test_system.py).
# The venv lives in target/fmu-venv (or $FMU_VENV); packages are pinned in tests/python/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
./fmu-build
cargo build --release --quiet --example fmu_droptest_ref
venv="${FMU_VENV:-target/fmu-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/python/requirements.txt
export PATH="$PWD/$venv/bin:$PATH"
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider tests/python "$@"
