#!/usr/bin/env bash
# Every test, as CI runs them (the README's test command, after its apt-get): the Rust tests
# (with cargo-nextest when it is installed: one process per test, the slow ones beside the rest;
# else `cargo test`), the doc tests, the Python package's (scripts/python-tests.sh), the build
# without MuJoCo type-checked with its tests, and the library's documentation without a warning.
# Prints how long each part took.
#
# The Python tests keep about one core busy, so they run beside the no-MuJoCo check and the docs
# (their output is printed when both are done); the wheel is built before, as cargo allows one
# build at a time in a target directory.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --release --no-fail-fast
  cargo test --release --doc
else
  cargo test --release
fi
t1=$(date +%s)
scripts/python-tests.sh build
t2=$(date +%s)
mkdir -p target
scripts/python-tests.sh test > target/python-tests.log 2>&1 &
py=$!
trap 'kill "$py" 2>/dev/null || true' EXIT
# the build without MuJoCo (`--no-default-features`): type-checked with its tests, so that it
# cannot break unnoticed (checking, not building: no second optimised build of the crate)
checked=0
cargo check --release --no-default-features --lib --bins --tests || checked=$?
# the library's documentation builds without a warning (broken links, private items); it reuses
# the dependencies' metadata of the check (their features are the same with and without tests)
if [ "$checked" -eq 0 ]; then
  RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --lib || checked=$?
fi
pytest=0
wait "$py" || pytest=$?
cat target/python-tests.log
t3=$(date +%s)
echo "tests: Rust $((t1 - t0)) s, Python wheel $((t2 - t1)) s, Python tests beside the no-MuJoCo check and docs $((t3 - t2)) s"
if [ "$pytest" -ne 0 ]; then echo "the Python tests failed (exit $pytest)" >&2; fi
if [ "$checked" -ne 0 ]; then echo "the no-MuJoCo check or the docs failed (exit $checked)" >&2; fi
[ "$pytest" -eq 0 ] && [ "$checked" -eq 0 ]
