#!/usr/bin/env bash
# Every test, as CI runs them (the README's test command, after its apt-get): the Rust tests
# (with cargo-nextest when it is installed: one process per test, the slow ones beside the rest;
# else `cargo test`), the doc tests, the Python package's (scripts/python-tests.sh), the build
# without MuJoCo type-checked with its tests, and the library's documentation without a warning.
# Prints how long each part took.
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
scripts/python-tests.sh
t2=$(date +%s)
# the build without MuJoCo (`--no-default-features`): type-checked with its tests, so that it
# cannot break unnoticed (checking, not building: no second optimised build of the crate)
cargo check --release --no-default-features --lib --bins --tests
# the library's documentation builds without a warning (broken links, private items)
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --lib
t3=$(date +%s)
echo "tests: Rust $((t1 - t0)) s, Python package (venv, wheel, tests) $((t2 - t1)) s, no-MuJoCo check and docs $((t3 - t2)) s"
