"""The stubs: ``ftauv._native.pyi`` matches the built module (mypy's stubtest), and typical
use type-checks under ``mypy --strict``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mypy")
HERE = Path(__file__).parent


def test_the_native_stubs_match_the_module():
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "ftauv._native"], capture_output=True, text=True, cwd=HERE)
    assert r.returncode == 0, r.stdout + r.stderr


def test_typical_use_type_checks_strictly():
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir=/dev/null", str(HERE / "typed_usage.py")],
        capture_output=True,
        text=True,
        cwd=HERE,
    )
    assert r.returncode == 0, r.stdout + r.stderr
