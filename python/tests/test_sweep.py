"""Sweeps from Python: locally on Rust threads, and shard by shard on executors, each equal to
the command line's sweep byte for byte; bad specs and arguments; Ctrl-C and resume."""

from __future__ import annotations

import json
import os
import signal
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import pytest

import ftauv
from conftest import assert_same_dirs, cli, write_spec


def test_a_local_sweep_equals_the_command_lines(tmp_path, cli_sweep):
    seen = []
    res = ftauv.sweep(cli_sweep["spec"], out=tmp_path / "py", threads=2, progress=lambda n, total: seen.append((n, total)))
    assert_same_dirs(tmp_path / "py", cli_sweep["out"])
    assert res.aggregate == json.loads((cli_sweep["out"] / "aggregate.json").read_text())
    assert seen[-1] == (24, 24) and all(t == 24 for _, t in seen)
    assert [c["claim"] for c in res.claims()] and len(res.runs()) == 24
    pd = pytest.importorskip("pandas")
    df = res.to_pandas()
    assert len(df) == 24 and set(df["scheme"]) == {"ft-output", "backstepping"}
    # numbers parsed exactly: a row's drawn value is the float its text says
    first = res.runs()[0]
    col = next(c for c in df.columns if c.startswith("d_"))
    assert df[col][0] == float(first[col])


def test_logs_of_chosen_draws_and_the_same_rows(tmp_path, cli_sweep):
    res = ftauv.sweep(cli_sweep["spec"], out=tmp_path / "logs", log_draws=[3, 5])
    assert (res.out / "runs.csv").read_bytes() == (cli_sweep["out"] / "runs.csv").read_bytes()
    for d in (3, 5):
        for scheme in ("ft-output", "backstepping"):
            assert (res.out / "logs" / f"draw-{d}" / scheme / "timeseries.csv").exists()
    with pytest.raises(ValueError, match="--log-draws 99"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "bad", log_draws=[99])


def test_a_bad_lane_width_is_refused(tmp_path, cli_sweep, monkeypatch):
    # as the command line refuses it (exit 2): FTAUV_LANES is 4, 8 or unset, never ignored
    monkeypatch.setenv("FTAUV_LANES", "5")
    with pytest.raises(ValueError, match='FTAUV_LANES="5"'):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "bad")
    assert not (tmp_path / "bad").exists()
    with ThreadPoolExecutor(1) as ex, pytest.raises(ValueError, match="lane width must be 4 or 8"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "bad-shards", executor=ex, shards=2)


def test_a_process_pool_gives_the_command_lines_bytes(tmp_path, cli_sweep):
    with ProcessPoolExecutor(2) as ex:
        done = []
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "pool", executor=ex, shards=5, progress=lambda k, n: done.append(k))
    assert_same_dirs(tmp_path / "pool", cli_sweep["out"])
    assert done == [1, 2, 3, 4, 5]


@pytest.mark.parametrize("shards", [1, 12])
def test_any_shard_count_on_threads_gives_the_same_bytes(tmp_path, cli_sweep, shards):
    with ThreadPoolExecutor(3) as ex:
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "t", executor=ex, shards=shards)
    assert_same_dirs(tmp_path / "t", cli_sweep["out"])


def test_a_worker_of_another_sweep_is_refused(tmp_path, cli_sweep):
    from ftauv import _native

    other = write_spec(tmp_path, draws=12, text=open(cli_sweep["spec"]).read().replace("seed = 7", "seed = 8"))
    src = _native.sweep_info(str(other))["source"]
    parts = [_native.sweep_shard(src, k, 2, 1) for k in (1, 2)]
    with pytest.raises(ValueError, match="not of this sweep"):
        _native.sweep_merge(str(cli_sweep["spec"]), str(tmp_path / "m"), parts)
    mine = _native.sweep_info(str(cli_sweep["spec"]))["source"]
    one = _native.sweep_shard(mine, 1, 2, 1)
    with pytest.raises(ValueError, match="missing"):
        _native.sweep_merge(str(cli_sweep["spec"]), str(tmp_path / "m"), [one])
    with pytest.raises(ValueError, match="twice"):
        _native.sweep_merge(str(cli_sweep["spec"]), str(tmp_path / "m"), [one, one])


def test_bad_specs_and_arguments(tmp_path, cli_sweep):
    bad = write_spec(tmp_path, draws=0)
    with pytest.raises(ValueError, match="draws"):
        ftauv.sweep(bad, out=tmp_path / "x")
    typo = write_spec(tmp_path, text=open(cli_sweep["spec"]).read().replace("relative = 0.03", "relativ = 0.03"))
    with pytest.raises(ValueError, match="relativ"):
        ftauv.sweep(typo, out=tmp_path / "x")
    with pytest.raises(ValueError, match="none.toml: no such file"):
        ftauv.sweep(tmp_path / "none.toml", out=tmp_path / "x")
    with ThreadPoolExecutor(1) as ex:
        with pytest.raises(ValueError, match="shards"):
            ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", executor=ex, shards=13)
        with pytest.raises(ValueError, match="resume"):
            ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", executor=ex, resume=True)
    with pytest.raises(TypeError, match="Executor"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", executor=object())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="threads"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", threads=0)
    with pytest.raises(ValueError, match="threads = -1 must be at least 1"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", threads=-1)
    with pytest.raises(ValueError, match="--threads 100000 must lie in"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", threads=100_000)
    with pytest.raises(TypeError, match="threads must be an int"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", threads="2")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="worker_threads = -3"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", worker_threads=-3)
    with pytest.raises(TypeError, match="progress must be callable"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", progress=5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"log_draws\[\] = -1"):
        ftauv.sweep(cli_sweep["spec"], out=tmp_path / "x", log_draws=[-1])
    # a resume of another command's result: refused, and the result left as it was
    run_dir = tmp_path / "a-run"
    cli("run", "--duration", "1", "--out", str(run_dir))
    before = sorted(p.name for p in run_dir.iterdir())
    with pytest.raises(ValueError, match="holds another command's complete result"):
        ftauv.sweep(cli_sweep["spec"], out=run_dir, resume=True)
    assert sorted(p.name for p in run_dir.iterdir()) == before
    f = tmp_path / "a-file"
    f.write_text("")
    with pytest.raises(OSError, match="not a directory"):
        ftauv.sweep(cli_sweep["spec"], out=f)


def test_ctrl_c_keeps_the_finished_rows_and_resume_completes_them(tmp_path):
    # a SIGINT once the first rows are written (sent from the progress callback, so that it
    # lands while the sweep runs, however fast the machine): KeyboardInterrupt, the finished
    # rows kept, no manifest; resume=True completes it into what an uninterrupted sweep writes
    from conftest import SPEC

    # runs long enough that the block after the first (16 units) outlasts the 50 ms in which the
    # interrupt is seen, at any lane width (eight-lane batches made 20 s runs finish within it)
    spec = write_spec(tmp_path, draws=40, text=SPEC.replace("duration_s = 5.0", "duration_s = 100.0"))
    out = tmp_path / "out"
    seen = []

    def progress(n: int, total: int) -> None:
        seen.append(n)
        if n > 0 and len(seen) < 100:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        ftauv.sweep(spec, out=out, threads=2, progress=progress)
    kept = (out / "runs.csv").read_text().count("\n") - 1
    assert 0 < kept < 80, kept
    assert not (out / "manifest.json").exists() and (out / "failure.json").exists()
    ftauv.sweep(spec, out=out, threads=2, resume=True)
    whole = tmp_path / "whole"
    ftauv.sweep(spec, out=whole, threads=1)
    assert_same_dirs(out, whole)


def test_a_spec_with_a_scenario_file_on_a_process_pool(tmp_path):
    # the workers get the scenario file's text with the spec's (they need not see the file)
    from conftest import SPEC, cli

    base = ftauv.Scenario.preset("paper-disturbed")
    base.name = "my-base"
    (tmp_path / "cases").mkdir()
    base.save(tmp_path / "cases" / "base.toml")
    text = SPEC.replace('scenario = "paper"', 'scenario = "cases/base.toml"').replace("[disturbance]\nscale = [0.0, 1.0]\nphase_s = [0.0, 6.283185307179586]\n", "")
    spec = write_spec(tmp_path, draws=4, text=text)
    cli("sweep", "--spec", str(spec), "--out", str(tmp_path / "cli"))
    with ProcessPoolExecutor(2) as ex:
        ftauv.sweep(spec, out=tmp_path / "pool", executor=ex, shards=2)
    assert_same_dirs(tmp_path / "pool", tmp_path / "cli")
    assert '"name": "my-base"' in (tmp_path / "pool" / "sweep.json").read_text()
