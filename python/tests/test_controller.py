"""Your controller as a scheme (`ftauv.register_controller`): a Python PD reproduces the Rust
PD of `examples/own_scheme.rs`, runs on both plants and in a sweep beside the built-in schemes,
and a controller that raises or returns no wrench ends its run with the reason."""

from __future__ import annotations

import csv
import re
import subprocess

import numpy as np
import pytest

import ftauv
from conftest import REPO, Pd, small_sweep


class Calls(Pd):
    """The PD, remembering when it was asked."""

    times: list = []

    def command(self, t, y, target):
        assert t == target.t
        Calls.times.append(t)
        return super().command(t, y, target)


class Raises(Pd):
    def command(self, t, y, target):
        if t >= 0.5:
            return 1 / 0
        return super().command(t, y, target)


class Short(Pd):
    def command(self, t, y, target):
        return super().command(t, y, target)[:5]


class NotFinite(Pd):
    def command(self, t, y, target):
        w = super().command(t, y, target)
        w[2] = np.nan if t > 0.2 else w[2]
        return w


class NoCommand:
    pass


def broken_factory():
    raise RuntimeError("no controller today")


NAMES = {
    "py-pd": Pd,
    "py-calls": Calls,
    "py-raises": Raises,
    "py-short": Short,
    "py-nan": NotFinite,
    "py-nocommand": NoCommand,
    "py-broken": broken_factory,
}


@pytest.fixture(scope="module", autouse=True)
def registered():
    for name, factory in NAMES.items():
        if name not in ftauv.schemes():
            ftauv.register_controller(name, factory)


def paper(duration=None, control=None):
    s = ftauv.Scenario.preset("paper")
    s["limits.force_n"] = 1000.0
    if duration is not None:
        s.duration_s = duration
    if control is not None:
        s["control"] = {"mode": "sampled", "rate_hz": control, "discretization": "implicit"}
    return s


def test_a_python_pd_reproduces_the_rust_one_of_the_example():
    exe = REPO / "target" / "release" / "examples" / "own_scheme"
    if not exe.exists():
        pytest.fail(f"{exe} is not built: cargo test --release --no-run builds the examples", pytrace=False)
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True, timeout=600).stdout
    rust = float(re.search(r"my-pd: tail mean \|e_r\| (\S+) m", out).group(1))
    py = ftauv.run(paper(), scheme="py-pd").summary["tail20_mean"]["e_r"]
    # the same law on the same plant: equal to rounding (numpy's and nalgebra's sums may add in
    # another order), over 10^5 continuous-control steps
    assert py == pytest.approx(rust, rel=1e-9)
    assert py != ftauv.run(paper(), scheme="ft-output").summary["tail20_mean"]["e_r"]


def test_sampled_control_asks_once_per_sample_in_order():
    Calls.times = []
    r = ftauv.run(paper(duration=1.0, control=100.0), scheme="py-calls")
    # 100 samples of 10 ms, then the final instant's evaluation
    assert Calls.times == pytest.approx([k * 0.01 for k in range(100)] + [1.0], abs=1e-12)
    assert r.summary["scheme"] == "py-calls"


def test_both_plants_fly_it_alike():
    if not ftauv.MUJOCO:
        pytest.skip("this build has no MuJoCo plant")
    s = paper(duration=5.0, control=1000.0)
    a = ftauv.run(s, scheme="py-pd").summary["tail20_mean"]["e_r"]
    m = ftauv.run(s, plant="mujoco", model=REPO / "models" / "kambara.xml", scheme="py-pd").summary["tail20_mean"]["e_r"]
    assert m == pytest.approx(a, rel=1e-5)


SWEEP = small_sweep("py-sweep", "{schemes}", draws=4, seed=3, duration_s=5.0, control=200.0)


def test_a_sweep_pairs_it_with_the_built_in_schemes(tmp_path):
    both = tmp_path / "both.toml"
    both.write_text(SWEEP.format(schemes='"py-pd", "backstepping"'))
    alone = tmp_path / "alone.toml"
    alone.write_text(SWEEP.format(schemes='"py-pd"'))
    a = ftauv.sweep(both, out=tmp_path / "a", threads=2)
    b = ftauv.sweep(alone, out=tmp_path / "b", threads=2)
    rows = a.runs()
    assert sorted({r["scheme"] for r in rows}) == ["backstepping", "py-pd"] and all(r["status"] == "ok" for r in rows)
    # the same draws, the same rows, whichever schemes run beside it and on however many threads
    assert [r for r in rows if r["scheme"] == "py-pd"] == b.runs()
    pair = [p for p in a.aggregate["paired"] if {p["a"], p["b"]} == {"py-pd", "backstepping"} and p["metric"] == "tail20_mean.e_r"]
    assert len(pair) == 1 and pair[0]["n"] == 4


@pytest.mark.parametrize(
    "scheme, message",
    [
        ("py-raises", r"at t = 0\.5 s: command raised: Traceback .*test_controller\.py.* in command .*ZeroDivisionError: division by zero"),
        ("py-short", r"command raised: .*ValueError: the wrench command returned has shape \(5,\), not \(6,\)"),
        ("py-nan", r"ValueError: the wrench command returned is not finite"),
        ("py-nocommand", r"at t = 0 s: making and resetting it raised: .*TypeError: the factory made 'NoCommand', which has no command"),
        ("py-broken", r"making and resetting it raised: .*RuntimeError: no controller today"),
    ],
)
def test_a_controller_that_fails_ends_its_run_with_the_reason(scheme, message):
    with pytest.raises(ftauv.RunError, match=message) as e:
        ftauv.run(paper(duration=2.0, control=100.0), scheme=scheme)
    assert "\n" not in str(e.value)
    # the log up to the failure is kept: the steps before it
    t = e.value.result["t"]
    if scheme == "py-raises":
        assert len(t) > 0 and t[-1] < 0.5


def test_a_failing_controller_is_a_failed_row_of_a_sweep(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(SWEEP.format(schemes='"py-raises", "pid"'))
    res = ftauv.sweep(spec, out=tmp_path / "o", threads=2)
    with open(res.runs_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    bad = [r for r in rows if r["scheme"] == "py-raises"]
    assert len(bad) == 4 and all(r["status"] != "ok" and "ZeroDivisionError" in r["failure"] for r in bad)
    assert all(r["status"] == "ok" for r in rows if r["scheme"] == "pid")


def test_registration_refuses_what_it_cannot_use():
    with pytest.raises(ValueError, match="already registered"):
        ftauv.register_controller("py-pd", Pd)
    with pytest.raises(ValueError, match="lowercase"):
        ftauv.register_controller("Py PD", Pd)
    with pytest.raises(TypeError, match="callable"):
        ftauv.register_controller("py-x", Pd())
    assert "py-pd" in ftauv.schemes()
