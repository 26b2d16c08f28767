"""Monte Carlo sweeps: :func:`sweep`, locally on Rust threads or shard by shard on any
``concurrent.futures.Executor`` (a ``ProcessPoolExecutor``, a Dask
``distributed.Client(...).get_executor()``, a Ray adapter), merged into exactly what
``ftauv sweep`` writes."""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import Executor, Future
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

from . import _native
from ._objects import PathLike


def _shard(source: str, k: int, n: int, threads: Optional[int]) -> Tuple[str, bytes]:
    """Shard ``k/n`` of the sweep ``source``, run where this is called (a worker):
    ``(sweep.json, runs.csv)``.  A module-level function, so executors pickle it by name."""
    return _native.sweep_shard(source, k, n, threads)


def _count(name: str, value: Any, low: int = 1, optional: bool = True) -> Optional[int]:
    """``value`` as an int of at least ``low`` (``None`` passes where ``optional``), or a
    ``TypeError``/``ValueError`` naming the parameter."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"{name} must be an int, not {type(value).__name__} {value!r}")
    if value < low:
        raise ValueError(f"{name} = {value} must be at least {low}")
    return int(value)


class SweepResult:
    """A finished sweep's directory: ``out`` (``runs.csv``, ``aggregate.json``, ``report.md``,
    the figures, ``sweep.json``, ``manifest.json``), ``aggregate`` (``aggregate.json``'s
    content), :meth:`runs` (the rows as dicts) and :meth:`to_pandas`."""

    def __init__(self, out: Path, aggregate: Optional[Dict[str, Any]]) -> None:
        self.out = out
        self.aggregate = aggregate

    @property
    def runs_csv(self) -> Path:
        """``runs.csv``: one row per (draw, scheme)."""
        return self.out / "runs.csv"

    def runs(self) -> List[Dict[str, str]]:
        """The rows of ``runs.csv`` as dicts of strings (numbers as written, to the bit)."""
        with open(self.runs_csv, newline="", encoding="utf-8") as f:
            return list(csv.DictReader(f))

    def to_pandas(self) -> Any:
        """``runs.csv`` as a ``pandas.DataFrame`` (numbers parsed exactly; an empty cell, a
        failed run's metric, is NaN)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("SweepResult.to_pandas needs pandas: pip install pandas") from e
        # pandas 3 parses floats exactly by default; older ones need round_trip
        exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
        return pd.read_csv(self.runs_csv, keep_default_na=False, na_values=[""], **exact)

    def claims(self) -> List[Dict[str, Any]]:
        """The paper's claims as "holds in X % of draws [interval]" (``aggregate["claims"]``)."""
        return list((self.aggregate or {}).get("claims", []))

    def __repr__(self) -> str:
        return f"SweepResult({str(self.out)!r})"


def sweep_info(spec: PathLike) -> Dict[str, Any]:
    """The sweep of ``spec``, checked and set up: ``name``, ``draws``, ``schemes``, ``plant``,
    ``config_sha256`` and ``base_scenario`` (the TOML of the scenario every draw starts from: the
    spec's scenario with its ``[base]`` changes).  ``ValueError`` names a bad field."""
    d = dict(_native.sweep_info(os.fspath(spec)))
    d.pop("source", None)
    return d


def sweep(
    spec: PathLike,
    out: Optional[PathLike] = None,
    executor: Optional[Executor] = None,
    shards: Optional[int] = None,
    threads: Optional[int] = None,
    worker_threads: Optional[int] = 1,
    resume: bool = False,
    progress: Optional[Callable[[int, int], None]] = None,
    log_draws: Sequence[int] = (),
) -> SweepResult:
    """Run the sweep of the spec file ``spec`` (``sweeps/paper-robustness.toml``) into ``out``
    (default ``results/sweep-<name>``) and return its :class:`SweepResult`.

    - Without ``executor``: on ``threads`` Rust threads (default one per core), as
      ``ftauv sweep`` does: rows stream into ``runs.csv``; ``resume=True`` completes an
      interrupted sweep; Ctrl-C (``KeyboardInterrupt``) stops it keeping every finished row.
      ``progress(rows_done, rows_total)`` is called as rows are written; ``log_draws`` keeps
      the whole log of those draws (at most 100) in ``out/logs/draw-<I>/<scheme>/``.
    - With ``executor`` (any ``concurrent.futures.Executor``): the draws are split into
      ``shards`` parts (default ``min(draws, 16)``); each is submitted as one task that runs it
      on ``worker_threads`` threads where the executor runs it and returns its rows; the rows
      are checked (each shard of this very sweep, same spec, model and ftauv build) and merged
      here.  ``progress(shards_done, shards)`` is called as shards come back.

    Either way the directory holds, byte for byte, what ``ftauv sweep --spec SPEC`` writes
    (``manifest.json`` aside: it records the command).  The workers need ``ftauv`` installed
    (the same build) and, for a MuJoCo sweep, the model file at the same path.
    """
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable as progress(done, total), not {type(progress).__name__}")
    threads = _count("threads", threads)
    worker_threads = _count("worker_threads", worker_threads)
    shards = _count("shards", shards)
    if isinstance(log_draws, (str, bytes)):
        raise TypeError("log_draws must be a sequence of draw ids (ints), not a string")
    log_draws = [_count("log_draws[]", d, low=0, optional=False) for d in log_draws]  # type: ignore[misc]
    spec = os.fspath(spec)
    info = _native.sweep_info(spec)
    out_path = Path(out) if out is not None else Path("results") / f"sweep-{info['name']}"
    if executor is None:
        if shards is not None:
            raise ValueError("shards: only with an executor (a local sweep runs on threads)")
        _native.sweep_local(
            spec, os.fspath(out_path), threads=threads, resume=resume, log_draws=list(log_draws), progress=progress
        )
        return load(out_path)
    if resume:
        raise ValueError("resume: only for a local sweep (with an executor, every shard runs again)")
    if log_draws:
        raise ValueError("log_draws: only for a local sweep (a worker returns its rows, not its logs)")
    if not hasattr(executor, "submit"):
        raise TypeError(f"executor must be a concurrent.futures.Executor (with submit), not {type(executor).__name__}")
    n = int(shards) if shards is not None else min(int(info["draws"]), 16)
    if not 1 <= n <= int(info["draws"]):
        raise ValueError(f"shards = {shards}: must lie in [1, {info['draws']}] (the sweep's draws)")
    source = info["source"]
    futures: List[Future] = [executor.submit(_shard, source, k, n, worker_threads) for k in range(1, n + 1)]
    results: List[Tuple[str, bytes]] = []
    try:
        for i, f in enumerate(futures):
            json_text, rows = f.result()
            results.append((str(json_text), bytes(rows)))
            if progress is not None:
                progress(i + 1, n)
    except BaseException:
        for f in futures:
            f.cancel()
        raise
    _native.sweep_merge(spec, os.fspath(out_path), results)
    return load(out_path)


def load(out: PathLike) -> SweepResult:
    """A finished sweep's directory (``aggregate.json`` read if it is there)."""
    p = Path(out)
    agg_path = p / "aggregate.json"
    agg = json.loads(agg_path.read_text(encoding="utf-8")) if agg_path.exists() else None
    return SweepResult(p, agg)


__all__: Iterable[str] = ["sweep", "sweep_info", "load", "SweepResult"]
