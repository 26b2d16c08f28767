#!/usr/bin/env bash
# Every test, as CI runs them (the README's test command, after its apt-get): the Rust tests
# (with cargo-nextest when it is installed: one process per test, the slow ones beside the rest;
# else `cargo test`), the doc tests, the Python package's (scripts/python-tests.sh), the build
# without MuJoCo type-checked with its tests, and the library's documentation without a warning.
# Prints how long each part took.
#
# The Python tests keep about one core busy and the Rust tests leave some of a core idle (tests
# that wait on a browser, a display or a signal), so the two run side by side; the wheel is built
# before (cargo allows one build at a time in a target directory), and the Python tests' output
# is printed when they are done.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
# the crate's build for the tests first (nothing when CI has just compiled it), then the wheel,
# which reuses it
cargo test --release --no-run
scripts/python-tests.sh build
t1=$(date +%s)
mkdir -p target
scripts/python-tests.sh test > target/python-tests.log 2>&1 &
py=$!
trap 'kill "$py" 2>/dev/null || true' EXIT
rust=0
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --release --no-fail-fast || rust=$?
  cargo test --release --doc || rust=$?
else
  cargo test --release || rust=$?
fi
t2=$(date +%s)
pytest=0
wait "$py" || pytest=$?
trap - EXIT
cat target/python-tests.log
t3=$(date +%s)
# the build without MuJoCo (`--no-default-features`): type-checked with its tests, so that it
# cannot break unnoticed (checking, not building: no second optimised build of the crate)
checked=0
cargo check --release --no-default-features --lib --bins --tests || checked=$?
# the library's documentation builds without a warning (broken links, private items); it reuses
# the dependencies' metadata of the check (their features are the same with and without tests)
if [ "$checked" -eq 0 ]; then
  RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --lib || checked=$?
fi
t4=$(date +%s)
echo "tests: wheel $((t1 - t0)) s, Rust $((t2 - t1)) s beside Python (done $((t3 - t1)) s), no-MuJoCo check and docs $((t4 - t3)) s"
if [ "$rust" -ne 0 ]; then echo "the Rust tests failed (exit $rust)" >&2; fi
if [ "$pytest" -ne 0 ]; then echo "the Python tests failed (exit $pytest)" >&2; fi
if [ "$checked" -ne 0 ]; then echo "the no-MuJoCo check or the docs failed (exit $checked)" >&2; fi
[ "$rust" -eq 0 ] && [ "$pytest" -eq 0 ] && [ "$checked" -eq 0 ]
