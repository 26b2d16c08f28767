"""One run from Python: its summary and time series against the command line's files, to the
bit; failures, bad input, the MuJoCo plant, other vehicles, and the GIL released."""

from __future__ import annotations

import csv
import json
import threading
import time

import numpy as np
import pytest

import ftauv
from conftest import REPO, cli


def short(name: str = "paper", seconds: float = 10.0) -> ftauv.Scenario:
    s = ftauv.Scenario.preset(name)
    s.duration_s = seconds
    return s


def cli_run(tmp_path, s: ftauv.Scenario, *args: str):
    sc = tmp_path / "scenario.toml"
    s.save(sc)
    out = tmp_path / "cli"
    cli("run", "--scenario", str(sc), "--out", str(out), *args)
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    return summary, rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def without_command(summary: dict) -> dict:
    d = json.loads(json.dumps(summary))
    d["provenance"].pop("command")
    return d


@pytest.mark.parametrize("scheme", ["ft-output", "backstepping"])
def test_a_run_equals_the_command_lines_to_the_bit(tmp_path, scheme):
    s = short("paper-disturbed")
    s.output.decimation = 7
    r = ftauv.run(s, scheme=scheme)
    summary, header, data = cli_run(tmp_path, s, "--scheme", scheme)
    assert r.columns == header
    assert r.data.shape == data.shape == (10000 // 7 + 2, len(header))
    assert np.array_equal(r.data, data, equal_nan=True)
    assert without_command(r.summary) == without_command(summary)
    assert r.summary["scheme"] == scheme and r.summary["scenario"] == "paper-disturbed"


def test_series_and_dataframe():
    r = ftauv.run(short(seconds=5.0))
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(5.0, abs=1e-12)
    assert np.all(np.diff(r.t) > 0)
    # the position error starts at 9.9 m (Sec. V's initial state) and falls fast
    assert r["e_r_norm"][0] > 9.0 and r["e_r_norm"][-1] < 0.25 * r["e_r_norm"][0]
    assert r.series["e_r_norm"].base is not None  # a view, no copy
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == r.columns and len(df) == len(r.t)


def test_a_diverging_run_raises_run_error_with_its_trajectory():
    s = short(seconds=2.0)
    s["scheme.finite-time.k2"] = 1e12
    s.update({"limits.force_n": None, "limits.moment_nm": None, "output.decimation": 1})
    with pytest.raises(ftauv.RunError, match="diverged") as e:
        ftauv.run(s)
    part = e.value.result
    assert part.summary is None and 1 <= part.data.shape[0] < 2001
    assert np.all(np.isfinite(part.t))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"scheme": "ft-outptu"}, "ft-outptu"),
        ({"plant": "gazebo"}, "plant `gazebo`"),
        ({"plant": "mujoco"}, "model"),
        ({"model": "/no/such/model.xml"}, "model.xml"),
        ({"coupling": "glue"}, "coupling"),
        ({"coupling": "xfrc"}, "coupling applies to the MuJoCo plant only"),
        ({"coupling": "callback"}, "coupling applies to the MuJoCo plant only"),
    ],
)
def test_bad_arguments_are_value_errors_naming_the_cause(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ftauv.run(short(seconds=1.0), **kwargs)


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError):
        ftauv.run("paper")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        ftauv.run(short(), vehicle="kambara")  # type: ignore[arg-type]


@pytest.mark.skipif(not ftauv.MUJOCO, reason="built without the MuJoCo plant")
def test_the_mujoco_plant_equals_the_command_line_and_the_analytic_plant(tmp_path):
    s = short(seconds=2.0)
    model = REPO / "models" / "kambara.xml"
    r = ftauv.run(s, plant="mujoco", model=model)
    summary, header, data = cli_run(tmp_path, s, "--plant", "mujoco", "--model", str(model))
    assert np.array_equal(r.data, data, equal_nan=True)
    assert without_command(r.summary) == without_command(summary)
    a = ftauv.run(s)
    # the two plants agree on the tracking error (tests/studies/compare.rs states the tolerances)
    assert np.max(np.abs(r["e_r_norm"] - a["e_r_norm"])) < 1e-3


def test_another_vehicle_is_the_nominal_model(tmp_path):
    s = short(seconds=2.0)
    b = ftauv.Vehicle.from_file(REPO / "vehicles" / "bluerov2-heavy.toml")
    r = ftauv.run(s, vehicle=b)
    sc = tmp_path / "s.toml"
    s.save(sc)
    cli("run", "--scenario", str(sc), "--vehicle", str(REPO / "vehicles" / "bluerov2-heavy.toml"), "--out", str(tmp_path / "o"))
    with open(tmp_path / "o" / "timeseries.csv", newline="") as f:
        data = np.array([[float(x) for x in row] for row in list(csv.reader(f))[1:]])
    assert np.array_equal(r.data, data, equal_nan=True)
    assert not np.array_equal(r.data, ftauv.run(s).data, equal_nan=True)


def test_the_gil_is_released_while_a_run_runs():
    s = short(seconds=100.0)
    done = threading.Event()
    result = {}

    def work():
        result["r"] = ftauv.run(s)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    # while the run holds no GIL this thread keeps running Python: it counts to many thousands
    # (with the GIL held for the whole run it would count to about nothing until the run ends)
    ticks, t0 = 0, time.perf_counter()
    while not done.is_set():
        ticks += 1
    elapsed = time.perf_counter() - t0
    t.join()
    assert elapsed > 0.02, "the run was too short to tell"
    assert ticks > 10000, f"{ticks} loop iterations in {elapsed:.3f} s while the run ran"
    # and runs in threads give what runs one after another give
    from concurrent.futures import ThreadPoolExecutor

    scenarios = [short(seconds=3.0) for _ in range(4)]
    for i, sc in enumerate(scenarios):
        sc.disturbance.enabled = True
        sc.disturbance.scale = 0.25 * i
    with ThreadPoolExecutor(4) as ex:
        par = list(ex.map(ftauv.run, scenarios))
    seq = [ftauv.run(sc) for sc in scenarios]
    assert all(np.array_equal(a.data, b.data, equal_nan=True) for a, b in zip(par, seq))


def test_runs_in_worker_processes_pickle_both_ways():
    # scenarios go to the workers as their TOML, results come back as numpy arrays and dicts
    from concurrent.futures import ProcessPoolExecutor

    scenarios = [short(seconds=2.0), short("paper-disturbed", seconds=2.0)]
    with ProcessPoolExecutor(2) as ex:
        remote = list(ex.map(ftauv.run, scenarios))
    for r, s in zip(remote, scenarios):
        here = ftauv.run(s)
        assert np.array_equal(r.data, here.data, equal_nan=True) and r.columns == here.columns
        assert r.summary["scenario"] == here.summary["scenario"]
