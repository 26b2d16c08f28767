"""A sweep on a real distributed engine: a Dask LocalCluster with two worker processes, through
``Client.get_executor()``, equals the command line's sweep byte for byte."""

from __future__ import annotations

import pytest

import ftauv
from conftest import assert_same_dirs

distributed = pytest.importorskip("distributed")


def test_a_dask_local_cluster_gives_the_command_lines_bytes(tmp_path, cli_sweep):
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        res = ftauv.sweep(cli_sweep["spec"], out=tmp_path / "dask", executor=client.get_executor(), shards=6)
        # the shards ran in the workers' processes, not here
        pids = set(client.run(lambda: __import__("os").getpid()).values())
        assert len(pids) == 2 and __import__("os").getpid() not in pids
    assert_same_dirs(tmp_path / "dask", cli_sweep["out"])
    assert res.aggregate is not None and res.aggregate["schemes"]
