"""Shared set-up of the Python package's tests: the repository, the `ftauv` command-line
binary the package is checked against (``$FTAUV``, else ``target/release/ftauv``, which
``cargo test --release`` and ``cargo build --release`` build), and a small sweep spec."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def ftauv_bin() -> Path:
    p = Path(os.environ.get("FTAUV", REPO / "target" / "release" / "ftauv"))
    if not p.exists():
        pytest.fail(f"the ftauv binary is not at {p}: build it (cargo build --release) or set FTAUV", pytrace=False)
    return p


def cli(*args: str, cwd: Path = REPO, check: bool = True) -> subprocess.CompletedProcess:
    """Run the ftauv command line; fail the test with its stderr if it fails."""
    r = subprocess.run([str(ftauv_bin()), *args], cwd=cwd, capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        pytest.fail(f"ftauv {' '.join(args)} exited {r.returncode}:\n{r.stderr}", pytrace=False)
    return r


#: A short sweep: 5 s runs (1 kHz explicit control), every kind of draw the paper scenario has.
SPEC = """name = "py"
scenario = "paper"
schemes = ["ft-output", "backstepping"]
draws = {draws}
seed = 7
[base]
duration_s = 5.0
control = 1000.0
discretization = "explicit"
limit_force_n = 1000.0
[parameters]
distribution = "uniform"
relative = 0.03
[initial]
position_m = [0.5, 0.5, 0.5]
attitude_deg = [10.0, 10.0, 20.0]
velocity_mps = [0.1, 0.1, 0.1]
angular_velocity_radps = [0.05, 0.05, 0.05]
[disturbance]
scale = [0.0, 1.0]
phase_s = [0.0, 6.283185307179586]
[analysis]
claims_scheme = "ft-output"
claims_baseline = "backstepping"
bootstrap = 200
"""


def small_sweep(name: str, schemes: str, draws: int, seed: int, duration_s: float, control: "float | None" = None, position_m: float = 0.5) -> str:
    """A short sweep spec of the paper's scenario at 1000 N: ``draws`` draws of ``seed``, the
    initial position drawn within ``position_m`` of the scenario's (``schemes``: the TOML list's
    items, e.g. ``'"pid", "backstepping"'``)."""
    rate = "" if control is None else f"control = {control!r}\n"
    return (
        f'name = "{name}"\nscenario = "paper"\nschemes = [{schemes}]\ndraws = {draws}\nseed = {seed}\n'
        f"[base]\nduration_s = {duration_s!r}\n{rate}limit_force_n = 1000.0\n"
        f"[initial]\nposition_m = [{position_m!r}, {position_m!r}, {position_m!r}]\n"
    )


class Pd:
    """`examples/own_scheme.rs`'s `MyPd`, line for line, as a Python controller
    (`ftauv.register_controller`): a PD on position and attitude of the measured state with the
    reference's velocity fed forward."""

    def reset(self, nominal):
        self.m1, self.m2 = nominal["m1"], nominal["m2"]

    def command(self, t, y, target):
        kp, kd = 3.0, 3.0
        a = -(y.r - target.r_d) * kp - (target.rot @ y.v - target.r_d_dot) * kd
        s = -1.0 if target.e_q[0] < 0.0 else 1.0
        return np.concatenate([self.m1 * (target.rot.T @ a), -self.m2 * (target.e_q[1:] * (8.0 * s) + y.w * 4.0)])


def write_spec(dir: Path, draws: int = 12, text: str = SPEC) -> Path:
    p = dir / "spec.toml"
    p.write_text(text.format(draws=draws), encoding="utf-8")
    return p


def files(d: Path) -> Dict[str, bytes]:
    """Every file under ``d`` but ``manifest.json`` (which records the command), by relative path."""
    return {
        str(p.relative_to(d)): p.read_bytes()
        for p in sorted(d.rglob("*"))
        if p.is_file() and p.name not in ("manifest.json", ".ftauv.lock")
    }


def assert_same_dirs(a: Path, b: Path) -> None:
    fa, fb = files(a), files(b)
    assert sorted(fa) == sorted(fb), (sorted(fa), sorted(fb))
    differ: List[str] = [k for k in fa if fa[k] != fb[k]]
    assert not differ, f"these files differ between {a} and {b}: {differ}"


@pytest.fixture(scope="session")
def cli_sweep(tmp_path_factory: pytest.TempPathFactory) -> Dict[str, Path]:
    """The CLI's sweep of the 12-draw spec: {"spec": path, "out": its output directory}."""
    d = tmp_path_factory.mktemp("cli-sweep")
    spec = write_spec(d)
    out = d / "out"
    cli("sweep", "--spec", str(spec), "--out", str(out))
    return {"spec": spec, "out": out}
