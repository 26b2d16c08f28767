"""`ftauv.Sim`: the closed loop stepped from Python is the toolkit's own run (the same summary as
`ftauv.run` of the same controller), on both plants, with sweep draws, and refuses what it
cannot use."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ftauv
from conftest import REPO, Pd, cli, small_sweep


@pytest.fixture(scope="module", autouse=True)
def registered():
    if "sim-pd" not in ftauv.schemes():
        ftauv.register_controller("sim-pd", Pd)


def sampled(duration=3.0, rate=100.0, preset="paper"):
    s = ftauv.Scenario.preset(preset)
    s.duration_s = duration
    s["limits.force_n"] = 1000.0
    s["control"] = {"mode": "sampled", "rate_hz": rate, "discretization": "implicit"}
    return s


def fly(sim, **reset):
    pd = Pd()
    pd.reset(sim.nominal)
    obs, info = sim.reset(**reset)
    seen = [(obs, info)]
    while not (info["terminated"] or info["truncated"]):
        obs, info = sim.step(pd.command(obs["t"], obs["y"], obs["target"]))
        seen.append((obs, info))
    return seen


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
def test_a_stepped_run_is_the_run_of_the_same_controller(plant, tmp_path):
    if plant == "mujoco" and not ftauv.MUJOCO:
        pytest.skip("this build has no MuJoCo plant")
    kw = {"plant": plant, "model": REPO / "models" / "kambara.xml"} if plant == "mujoco" else {}
    s = sampled()
    sim = ftauv.Sim(s, **kw)
    seen = fly(sim)
    # one observation per sample of 10 ms, then the final instant's (truncated)
    assert [round(o["t"], 9) for o, _ in seen] == [round(0.01 * k, 9) for k in range(301)]
    assert seen[-1][1]["truncated"] and not any(i["truncated"] for _, i in seen[:-1])
    ran = ftauv.run(s, scheme="sim-pd", **kw).summary
    got = sim.summary
    # the same run to the bit, but for the final instant's command, which a run evaluates once
    # more and a stepped run holds (the last action: no step follows it), so the roughness of the
    # commanded force differs in its last sample
    assert without(got, "scheme", "provenance", "roughness") == without(ran, "scheme", "provenance", "roughness")
    assert got["scheme"] == "python-step"
    # ideal sensors: the measurement is the true state; e_r is the true position error
    for o, i in seen:
        assert np.array_equal(o["y"].r, i["state"].r) and np.array_equal(o["y"].w, i["state"].w)
        assert i["e_r"] == pytest.approx(np.linalg.norm(i["state"].r - o["target"].r_d), rel=1e-15)
    # the stepped run written as ftauv run writes one
    sim.write(tmp_path / "out")
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["tail20_mean"] == got["tail20_mean"]
    assert (tmp_path / "out" / "timeseries.csv").exists() and (tmp_path / "out" / "manifest.json").exists()
    if plant == "analytic":
        # and ftauv render reads it as any run
        cli("render", "--run", str(tmp_path / "out"), "--out", str(tmp_path / "video"), "--size", "160x120", "--fps", "5", "--speed", "10")
        assert (tmp_path / "video" / "render.mp4").stat().st_size > 0
    with pytest.raises(RuntimeError, match="call reset"):
        sim.step(np.zeros(6))


def test_the_sensors_are_read_and_the_truth_is_in_info():
    s = sampled(duration=2.0, preset="paper-realistic")
    sim = ftauv.Sim(s)
    seen = fly(sim, seed=5)
    assert not np.array_equal(seen[50][0]["y"].r, seen[50][1]["state"].r)
    again = fly(sim, seed=5)
    other = fly(sim, seed=6)
    # the seed is the sensors' noise stream: the same seed, the same run
    assert np.array_equal(again[50][0]["y"].r, seen[50][0]["y"].r)
    assert not np.array_equal(other[50][0]["y"].r, seen[50][0]["y"].r)


SWEEP = small_sweep("sim-sweep", '"pid"', draws=8, seed=4, duration_s=1.0, control=100.0)


def test_a_sweep_draw_is_flown_with_its_values_in_info(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(SWEEP)
    sim = ftauv.Sim.from_sweep(spec)
    obs, info = sim.reset(draw=3)
    drawn, values = ftauv._native.sweep_draw(str(spec), 3)
    assert info["draw"] == dict(values)
    assert np.array_equal(info["state"].r, np.asarray(ftauv.Scenario(drawn)["initial.r"]))
    obs0, info0 = sim.reset(draw=0)
    assert not np.array_equal(info0["state"].r, info["state"].r)
    assert sim.period == 0.01 and sim.limits[0] == 1000.0
    with pytest.raises(ValueError, match="draws 0 to 7"):
        sim.reset(draw=8)
    with pytest.raises(ValueError, match="Sim.from_sweep"):
        ftauv.Sim(sampled()).reset(draw=1)


def test_bad_input_is_refused_naming_the_cause():
    with pytest.raises(ValueError, match="sampled control"):
        ftauv.Sim(ftauv.Scenario.preset("paper"))
    sim = ftauv.Sim(sampled(duration=0.5))
    with pytest.raises(RuntimeError, match="reset"):
        sim.step(np.zeros(6))
    sim.reset()
    for bad, why in [(np.zeros(5), "shape"), ([0.0] * 5 + [np.nan], "finite"), ("six", "6 numbers"), (np.zeros((2, 3)), "shape")]:
        with pytest.raises(ValueError, match=why):
            sim.step(bad)
    # still running after refused actions
    obs, info = sim.step(np.zeros(6))
    assert obs["t"] == pytest.approx(0.01)


def test_a_diverging_run_terminates_with_the_reason():
    s = sampled(duration=5.0)
    s["limits"] = {"force_n": 1.0e12, "moment_nm": 1.0e12, "mode": "per-axis"}
    sim = ftauv.Sim(s)
    sim.reset()
    info = {"terminated": False}
    n = 0
    while not info["terminated"]:
        obs, info = sim.step([1.0e11, 0.0, 0.0, 0.0, 1.0e11, 0.0])
        n += 1
        assert n < 500
    assert n == 1 and not info["truncated"] and info["state"] is None
    assert "diverged at t = 0.0010 s" in info["error"] and "limit 1.0e5" in info["error"]
    assert sim.summary is None


def test_closing_mid_run_ends_it_and_a_reset_starts_again(tmp_path):
    sim = ftauv.Sim(sampled(duration=2.0))
    sim.reset()
    for _ in range(10):
        sim.step(np.zeros(6))
    sim.close()
    sim.write(tmp_path / "closed")
    failure = json.loads((tmp_path / "closed" / "failure.json").read_text())
    assert "closed before the end" in json.dumps(failure)
    assert not (tmp_path / "closed" / "summary.json").exists()
    assert len(fly(sim)) == 201
    del sim  # collected mid-run: the thread ends too (else this test would hang at exit)
    s2 = ftauv.Sim(sampled(duration=2.0))
    s2.reset()
    s2.step(np.zeros(6))
    del s2
