"""`ftauv.tune`: trials are sweeps of the training draws, the objective is recomputed from their
rows, the best gains are judged on disjoint held-out draws, and a run resumes (or refuses to)."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ftauv
from conftest import cli, small_sweep
from ftauv import tune as ft

SWEEP = small_sweep("tiny", '"ft-output"', draws=4, seed=1, duration_s=8.0)

TUNE = """name = "tiny-ft-output"
sweep = "sweep.toml"
scheme = "ft-output"
trials = {trials}
optimizer = "cmaes"
seed = 3
[draws]
train = 4
heldout = 5
[objective]
metric = "tail20_mean.e_r"
statistic = "cvar75"
[objective.weights]
"saturated_fraction.force" = 0.5
[gains]
"finite-time.k2" = {{ low = 60.0, high = 400.0, log = true }}
"finite-time.l1" = {{ low = 1.0, high = 10.0, log = true }}
[fixed]
"finite-time.l2" = 1.5
"""


def spec(tmp: Path, trials: int = 4, text: str = TUNE) -> Path:
    (tmp / "sweep.toml").write_text(SWEEP)
    p = tmp / "tune.toml"
    p.write_text(text.format(trials=trials))
    return p


def rows(path: Path) -> list:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_trials_are_sweeps_and_the_best_is_judged_on_held_out_draws(tmp_path):
    out = tmp_path / "out"
    r = ft.tune(spec(tmp_path), out)
    trials = [t for t in r["trials"] if t["state"] == "COMPLETE"]
    assert len(trials) == 4
    # trial 0 is the base scenario's gains
    assert trials[0]["gains"] == {"scheme.finite-time.k2": 240.0121, "scheme.finite-time.l1": 5.0}
    for t in trials:
        assert 60.0 <= t["gains"]["scheme.finite-time.k2"] <= 400.0 and 1.0 <= t["gains"]["scheme.finite-time.l1"] <= 10.0
        # the objective, recomputed from the trial's own runs.csv: the mean of the worst 25 % of
        # the tail error (one of four draws) plus 0.5 x the mean force saturation
        rs = rows(out / "trials" / f"{t['number']:04d}" / "sweep" / "runs.csv")
        assert [int(x["draw"]) for x in rs] == [0, 1, 2, 3]
        e = np.sort([float(x["tail20_mean.e_r"]) for x in rs])
        sat = np.mean([float(x["saturated_fraction.force"]) for x in rs])
        assert t["objective"] == pytest.approx(e[3:].mean() + 0.5 * sat, rel=1e-12)
        # and its metrics: the runs, the settled ones, the means of the summary's columns
        m = t["metrics"]
        assert (m["runs"], m["failed"], m["settled"]) == (4, 0, sum(x["settle_s.e_r<0.05"] != "" for x in rs))
        assert m["means"]["tail20_mean.e_r"] == pytest.approx(e.mean(), rel=1e-12)
        assert m["means"]["saturated_fraction.force"] == pytest.approx(sat, rel=1e-12)
        # the trial's scenario holds its gains and the fixed one
        s = ftauv.Scenario.from_file(out / "trials" / f"{t['number']:04d}" / "scenario.toml")
        assert s["scheme.finite-time.k2"] == t["gains"]["scheme.finite-time.k2"]
        assert s["scheme.finite-time.l2"] == 1.5
    best = min(trials, key=lambda t: t["objective"])
    assert r["best"]["number"] == best["number"]
    b = ftauv.Scenario.from_file(out / "best.toml")
    assert b["scheme.finite-time.l1"] == best["gains"]["scheme.finite-time.l1"]
    # held out: another master seed, the base scenario's own gains beside the tuned ones
    h = r["heldout"]
    assert h["seed"] != r["train"]["seed"]
    tuned = rows(out / "heldout" / "tuned" / "sweep" / "runs.csv")
    base = rows(out / "heldout" / "base" / "sweep" / "runs.csv")
    assert len(tuned) == len(base) == 5
    assert ftauv.Scenario.from_file(out / "heldout" / "base" / "scenario.toml")["scheme.finite-time.l2"] == 2.0
    # the same draws for both (the paired comparison), none of them a training draw
    train_r0 = {x["r0_x"] for t in trials for x in rows(out / "trials" / f"{t['number']:04d}" / "sweep" / "runs.csv")}
    assert [x["r0_x"] for x in tuned] == [x["r0_x"] for x in base]
    assert not train_r0 & {x["r0_x"] for x in tuned}
    d = np.array([float(a["tail20_mean.e_r"]) - float(c["tail20_mean.e_r"]) for a, c in zip(tuned, base)])
    assert h["paired_difference"]["mean"] == pytest.approx(d.mean(), rel=1e-12)
    assert h["paired_difference"]["lo"] <= d.mean() <= h["paired_difference"]["hi"]
    # every output is there; tune.json is what was returned
    for f in ("tune.json", "best.toml", "trials.csv", "report.md", "report.html", "convergence.png"):
        assert (out / f).exists(), f
    assert json.loads((out / "tune.json").read_text()) == json.loads(json.dumps(r))
    # trials.csv: a row per trial, its gains and metrics as tune.json has them
    table = rows(out / "trials.csv")
    assert [int(x["number"]) for x in table] == [t["number"] for t in r["trials"]]
    for x, t in zip(table, r["trials"]):
        assert float(x["objective"]) == t["objective"] and float(x["tail20_mean.e_r"]) == t["metrics"]["means"]["tail20_mean.e_r"]
    # best.toml is the scenario the trials started from (the sweep's [base] applied: 8 s, 1000 N),
    # and `ftauv run` flies it to the very summary tune.json records
    assert (b.duration_s, b["limits.force_n"]) == (8.0, 1000.0)
    nominal = r["best"]["nominal"]
    assert nominal["rerun"].startswith(f"ftauv run --scenario {out / 'best.toml'} --scheme ft-output --plant analytic")
    cli(*nominal["rerun"].split()[1:-1], str(tmp_path / "rerun"))
    written = json.loads((tmp_path / "rerun" / "summary.json").read_text())
    written.pop("provenance")
    assert written == nominal["summary"]


def test_the_same_spec_gives_the_same_trials(tmp_path):
    a = ft.tune(spec(tmp_path, trials=3), tmp_path / "a")
    b = ft.tune(spec(tmp_path, trials=3), tmp_path / "b")
    key = lambda r: [(t["gains"], t["objective"]) for t in r["trials"]]  # noqa: E731
    assert key(a) == key(b)


def test_a_run_resumes_only_into_its_own_directory(tmp_path):
    import optuna

    out = tmp_path / "out"
    p = spec(tmp_path, trials=3)
    first = ft.tune(p, out)
    with pytest.raises(ft.TuneError, match="not empty"):
        ft.tune(p, out)
    # a trial left running (as after a kill) is marked failed; the finished ones are kept
    study = optuna.load_study(study_name="tiny-ft-output", storage=f"sqlite:///{out / 'optuna.db'}")
    study.ask()
    again = ft.tune(p, out, resume=True)
    done = [t for t in again["trials"] if t["state"] == "COMPLETE"]
    assert [(t["gains"], t["objective"]) for t in done] == [(t["gains"], t["objective"]) for t in first["trials"]]
    assert [t["state"] for t in again["trials"]].count("FAIL") == 1
    # another spec does not resume into it
    other = spec(tmp_path, trials=4)
    with pytest.raises(ft.TuneError, match="not a tuning run of this spec"):
        ft.tune(other, out, resume=True)


@pytest.mark.parametrize(
    "change, message",
    [
        (('"finite-time.l1"', '"finite-time.nope"'), "no field scheme.finite-time.nope"),
        (('"finite-time.l1"', '"observer.l1"'), "SECTION.GAIN"),
        (('statistic = "cvar75"', 'statistic = "median"'), "one of mean"),
        (("heldout = 5", "heldout = 5\nheldout_seed = 1"), "would be the training ones"),
        (("low = 1.0, high = 10.0", "low = 10.0, high = 1.0"), "low < high"),
        (('scheme = "ft-output"', 'scheme = "ft-nope"'), "not a registered scheme"),
    ],
)
def test_bad_specs_are_named_and_the_command_exits_2(tmp_path, change, message):
    p = spec(tmp_path, text=TUNE.replace(*change))
    with pytest.raises(ft.TuneError, match=message):
        ft.TuneSpec.load(p)
    r = subprocess.run(
        [sys.executable, "-m", "ftauv.tune", "--spec", str(p), "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 2 and message.split()[0] in r.stderr, r.stderr
    assert not (tmp_path / "out" / "tune.json").exists()


def test_statistics_match_numpy():
    x = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6, 5.3, 5.8]
    assert ft.statistic(x, "mean") == pytest.approx(np.mean(x))
    assert ft.statistic(x, "p90") == pytest.approx(np.percentile(x, 90))
    assert ft.statistic(x, "cvar75") == pytest.approx(np.mean(np.sort(x)[6:]))


def test_a_trial_directory_never_gives_another_scenarios_rows(tmp_path):
    # a directory holding a finished sweep of other gains (a run stopped between trials) is run
    # again, not read
    s = ft.TuneSpec.load(spec(tmp_path))
    where = tmp_path / "t"
    fields = s.sweep_spec(2, 1, "t")
    a = ft._run_sweep(where, s.scenario_with({"scheme.finite-time.k2": 100.0}), fields, ft.Engine(threads=1))
    b = ft._run_sweep(where, s.scenario_with({"scheme.finite-time.k2": 300.0}), fields, ft.Engine(threads=1))
    assert [r["tail20_mean.e_r"] for r in a] != [r["tail20_mean.e_r"] for r in b]
    assert ftauv.Scenario.from_file(where / "scenario.toml")["scheme.finite-time.k2"] == 300.0
    # the same scenario again reads the finished sweep
    c = ft._run_sweep(where, s.scenario_with({"scheme.finite-time.k2": 300.0}), fields, ft.Engine(threads=1))
    assert c == b


def test_the_theorems_switch_keeps_the_gains_inside_their_bounds(tmp_path):
    # the paper's Table I gains sit on Theorem 4's bounds (k1, k2) and at 1.1 x Theorem 2's
    # (k3, k4): nothing falls short; k2 = 100 falls short of Theorem 4 at k1 = 7.8759
    from ftauv import _native

    s = ftauv.Scenario.preset("paper")
    assert _native.theorem_shortfalls(s._native) == []
    s["scheme.finite-time.k2"] = 100.0
    (g, v, b, thm), = _native.theorem_shortfalls(s._native)
    assert (g, v, thm) == ("k2", 100.0, "Theorem 4") and b == pytest.approx(240.0126, abs=1e-3)
    # state feedback: Theorem 1's k2 bound at the chosen k1 (76.3 at its own k1 bound, 240.012 here)
    (g, v, b, thm), = _native.theorem_shortfalls(s._native, output_feedback=False)
    assert (g, thm) == ("k2", "Theorem 1") and b == pytest.approx(240.0123, abs=1e-3)
    # with "keep", k1 and k2 are searched as ratios to their bounds (k2's at the trial's k1):
    # every trial satisfies the theorems and runs, and its gains are the ratios times the bounds
    # (recomputed here at the trial's own scenario)
    text = (
        TUNE.replace('optimizer = "cmaes"', 'optimizer = "cmaes"\ntheorems = "keep"')
        .replace('"finite-time.k2" = {{ low = 60.0, high = 400.0, log = true }}', '"finite-time.k2" = {{ low = 1.0, high = 3.0, log = true }}')
        .replace('"finite-time.l1" = {{ low = 1.0, high = 10.0, log = true }}', '"finite-time.k1" = {{ low = 1.0, high = 3.0, log = true }}')
    )
    r = ft.tune(spec(tmp_path, trials=6, text=text), tmp_path / "keep")
    for t in r["trials"]:
        assert t["state"] == "COMPLETE" and t["theorem_shortfalls"] == [] and "skipped" not in t, t
        sc = ftauv.Scenario.from_file(tmp_path / "keep" / "trials" / f"{t['number']:04d}" / "scenario.toml")
        b = dict(_native.theorem_bounds(sc._native))
        assert sc["scheme.finite-time.k1"] == pytest.approx(t["params"]["scheme.finite-time.k1"] * b["k1"], rel=1e-12)
        assert sc["scheme.finite-time.k2"] == pytest.approx(t["params"]["scheme.finite-time.k2"] * b["k2"], rel=1e-12)
    assert r["best"]["theorem_shortfalls"] == []
    assert "satisfy them" in (tmp_path / "keep" / "report.md").read_text()
    # a ratio below 1 is refused
    with pytest.raises(ft.TuneError, match="ratios to its theorem"):
        ft.TuneSpec.load(spec(tmp_path, text=text.replace("low = 1.0, high = 3.0", "low = 0.5, high = 3.0", 1)))
    # a scheme the theorems do not bound cannot keep them
    with pytest.raises(ft.TuneError, match="applies to ft-output and ft-state"):
        ft.TuneSpec.load(spec(tmp_path, text=text.replace('scheme = "ft-output"', 'scheme = "pid"').replace("finite-time.", "pid.kp_").replace("pid.kp_k2", "pid.kp").replace("pid.kp_k1", "pid.kd").replace("pid.kp_l2", "pid.ki")))


def test_nsga2_reports_the_pareto_front_of_two_objectives(tmp_path):
    text = TUNE.replace('optimizer = "cmaes"', 'optimizer = "nsga2"').replace(
        'statistic = "cvar75"', 'statistic = "cvar75"\npareto = "roughness.force.tv_per_s_tail"'
    )
    out = tmp_path / "out"
    r = ft.tune(spec(tmp_path, trials=6, text=text), out)
    done = [t for t in r["trials"] if t["state"] == "COMPLETE"]
    assert len(done) == 6
    for t in done:
        rs = rows(out / "trials" / f"{t['number']:04d}" / "sweep" / "runs.csv")
        assert t["second"] == pytest.approx(np.mean([float(x["roughness.force.tv_per_s_tail"]) for x in rs]), rel=1e-12)
    # the front: exactly the trials no other trial beats (or equals) in both objectives
    pts = {t["number"]: (t["objective"], t["second"]) for t in done}
    dominated = {n for n, (a, b) in pts.items() if any(c <= a and d <= b and (c, d) != (a, b) for c, d in pts.values())}
    assert {p["number"] for p in r["pareto"]} == set(pts) - dominated
    # every member held out, on the held-out draws (the best's are the tuned sweep's)
    for p in r["pareto"]:
        where = "tuned" if p["number"] == r["best"]["number"] else f"front-{p['number']:04d}"
        rs = rows(out / "heldout" / where / "sweep" / "runs.csv")
        assert len(rs) == 5
        assert p["heldout"]["second"] == pytest.approx(np.mean([float(x["roughness.force.tv_per_s_tail"]) for x in rs]), rel=1e-12)
        if p["number"] == r["best"]["number"]:
            assert p["heldout"]["objective"] == r["heldout"]["tuned"]["objective"]
    assert "Pareto front" in (out / "report.md").read_text()
    # nsga2 needs the second objective, and the second objective needs nsga2
    with pytest.raises(ft.TuneError, match="go together"):
        ft.TuneSpec.load(spec(tmp_path, text=text.replace('optimizer = "nsga2"', 'optimizer = "tpe"')))


def test_trials_sharded_on_an_executor_are_the_local_trials(tmp_path):
    # each trial's draws split in shards on worker processes (as on a Dask cluster) give the
    # same rows, so the same trials, the same best and the same held-out numbers
    from concurrent.futures import ProcessPoolExecutor

    local = ft.tune(spec(tmp_path, trials=3), tmp_path / "a")
    with ProcessPoolExecutor(2) as ex:
        sharded = ft.tune(spec(tmp_path, trials=3), tmp_path / "b", engine=ft.Engine(executor=ex, shards=3))
    key = lambda r: (  # noqa: E731
        [(t["gains"], t["objective"]) for t in r["trials"]],
        {k: v for k, v in r["best"].items() if k != "nominal"},
        r["best"]["nominal"]["summary"],
        r["heldout"],
    )
    assert key(local) == key(sharded)
    for t in ("0000", "0002"):
        a = (tmp_path / "a" / "trials" / t / "sweep" / "runs.csv").read_bytes()
        assert a == (tmp_path / "b" / "trials" / t / "sweep" / "runs.csv").read_bytes()


def test_the_command_shards_on_a_local_dask_cluster(tmp_path):
    pytest.importorskip("distributed")
    p = spec(tmp_path, trials=2)
    bad = subprocess.run([sys.executable, "-m", "ftauv.tune", "--spec", str(p), "--out", str(tmp_path / "x"), "--shards", "2"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--shards goes with --dask" in bad.stderr
    run = subprocess.run(
        [sys.executable, "-m", "ftauv.tune", "--spec", str(p), "--out", str(tmp_path / "d"), "--dask", "local", "--shards", "2"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    local = ft.tune(p, tmp_path / "l")
    dask = json.loads((tmp_path / "d" / "tune.json").read_text())
    assert [t["objective"] for t in dask["trials"]] == [t["objective"] for t in local["trials"]]


def test_the_optimizer_improves_on_a_deliberately_bad_start(tmp_path):
    # a base scenario with feedback far too weak (k1 = 0.1, k2 = 2 against Table I's 7.9 and 240:
    # a tail error of 1.6 m): trial 0 is that start; twelve CMA-ES trials in a wide box find gains
    # with a tenth of its objective (the mean tail error), and the gain holds on held-out draws
    bad = ftauv.Scenario.preset("paper")
    bad["scheme.finite-time.k1"] = 0.1
    bad["scheme.finite-time.k2"] = 2.0
    bad.save(tmp_path / "bad.toml")
    # 30 s runs: the tail (the last 20 s) is past the transient
    (tmp_path / "sweep.toml").write_text(SWEEP.replace('scenario = "paper"', 'scenario = "bad.toml"').replace("duration_s = 8.0", "duration_s = 30.0"))
    text = TUNE.format(trials=12).split("[objective]")[0] + """[objective]
metric = "tail20_mean.e_r"
statistic = "mean"
[gains]
"finite-time.k1" = { low = 0.05, high = 30.0, log = true }
"finite-time.k2" = { low = 1.0, high = 600.0, log = true }
"""
    (tmp_path / "tune.toml").write_text(text)
    r = ft.tune(tmp_path / "tune.toml", tmp_path / "out")
    start = r["trials"][0]
    assert start["gains"] == {"scheme.finite-time.k1": 0.1, "scheme.finite-time.k2": 2.0}
    assert start["objective"] > 1.0
    assert r["best"]["objective"] < 0.1 * start["objective"]
    assert r["heldout"]["tuned"]["objective"] < 0.1 * r["heldout"]["base"]["objective"]
