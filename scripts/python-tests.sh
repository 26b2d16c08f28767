#!/usr/bin/env bash
# The Python package's tests, as CI runs them (after `cargo test --release`, which builds the
# `ftauv` binary they compare against; build both from the same state of the tree, or the git
# commit each records, and so the bytes compared, may differ): a virtual environment in .venv, the abi3 wheel built by
# maturin into target/wheels and installed with its test extras (pytest, pandas,
# dask[distributed], nbclient, nbformat, ipykernel, matplotlib, mypy), then pytest on
# python/tests. The executed example notebook is kept in target/python-artifacts.
#
# Environment: VENV (default .venv), PYTHON (default python3); the environment itself is
# scripts/python-env.sh's.
#
# `scripts/python-tests.sh build` makes and installs the wheel only, `scripts/python-tests.sh
# test` runs the tests only (on the installed wheel); no argument does both (scripts/test.sh
# runs the tests beside the no-MuJoCo check: pytest keeps about one core busy).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
export VENV
part=${1:-all}
case "$part" in
  all | build | test) ;;
  *) echo "usage: scripts/python-tests.sh [build|test]" >&2; exit 2 ;;
esac
if [ "$part" != test ]; then
scripts/python-env.sh
rm -rf target/wheels
"$VENV/bin/maturin" build --release -m python/Cargo.toml -o target/wheels
wheel=$(ls target/wheels/ftauv-*.whl)
"$VENV/bin/python" -m pip install -q "${wheel}[test]"
# the wheel itself again, in case an older build of the same version is installed
"$VENV/bin/python" -m pip install -q --force-reinstall --no-deps "$wheel"
# the tests compare with the command line built from this same tree: the binary of
# `cargo test --release` (nothing is compiled when that has just run)
cargo test --release --no-run -q
fi
[ "$part" = build ] && exit 0
mkdir -p target/python-artifacts
FTAUV="$PWD/target/release/ftauv" FTAUV_ARTIFACTS="$PWD/target/python-artifacts" \
  "$VENV/bin/python" -m pytest -q -p no:cacheprovider python/tests
