#!/usr/bin/env bash
# The Python package's virtual environment (VENV, default .venv): pip, maturin, and every
# requirement of the package and of its `test` extra, read from python/pyproject.toml. The
# package itself is installed later, from the wheel (scripts/python-tests.sh). Safe to run
# again; CI runs it while the crate compiles.
#
# Environment: VENV (default .venv), PYTHON (default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
PYTHON=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --upgrade pip
mapfile -t reqs < <("$VENV/bin/python" - <<'PY'
import tomllib
with open("python/pyproject.toml", "rb") as f:
    p = tomllib.load(f)
print(*p["build-system"]["requires"], sep="\n")
print(*p["project"]["dependencies"], sep="\n")
print(*p["project"]["optional-dependencies"]["test"], sep="\n")
PY
)
"$VENV/bin/python" -m pip install -q "${reqs[@]}"
