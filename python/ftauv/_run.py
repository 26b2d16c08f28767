"""One closed-loop run: :func:`run` and its :class:`RunResult`."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _native
from ._objects import PathLike, Scenario, Vehicle


class RunError(RuntimeError):
    """A run that failed (it diverged, or the plant failed).  ``result`` holds the trajectory
    up to the failure (its ``summary`` is ``None``)."""

    def __init__(self, message: str, result: "RunResult") -> None:
        super().__init__(message)
        self.result = result


class RunResult:
    """A run's summary and time series.

    - ``summary``: what ``summary.json`` holds (settle times, tail errors, peaks, saturation,
      feasibility, the run's configuration and provenance), as a dict;
    - ``columns``: the time series' column names (``timeseries.csv``'s header: ``t``, ``r_x``
      ..., ``e_r_norm``, ``tau_cmd_1`` ...; see the crate's ``log`` module for units and frames);
    - ``data``: a ``(samples, columns)`` float64 array, every ``output.decimation``-th sample and
      the last: the values of ``timeseries.csv`` to the bit;
    - ``series``: a dict of the columns as 1-D arrays (views into ``data``);
    - :meth:`to_pandas`: a DataFrame (needs pandas).
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.summary: Optional[Dict[str, Any]] = raw["summary"]
        self.error: Optional[str] = raw["error"]
        self.columns: List[str] = list(raw["columns"])
        n, m = int(raw["rows"]), len(self.columns)
        self.data: np.ndarray = np.frombuffer(raw["data"], dtype="<f8").reshape(n, m) if m else np.zeros((0, 0))
        self.series: Dict[str, np.ndarray] = {c: self.data[:, j] for j, c in enumerate(self.columns)}

    def __getitem__(self, column: str) -> np.ndarray:
        try:
            return self.series[column]
        except KeyError:
            raise KeyError(f"no column {column!r}; the columns are {', '.join(self.columns)}") from None

    @property
    def t(self) -> np.ndarray:
        """Time (s)."""
        return self.series["t"]

    def to_pandas(self) -> Any:
        """The time series as a ``pandas.DataFrame`` indexed by nothing (``t`` is a column)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("RunResult.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self.data, columns=self.columns)

    def __repr__(self) -> str:
        what = "failed" if self.error else "ok"
        return f"RunResult({what}, {self.data.shape[0]} samples x {len(self.columns)} columns)"


def run(
    scenario: Optional[Scenario] = None,
    plant: str = "analytic",
    scheme: str = "ft-output",
    model: Optional[PathLike] = None,
    coupling: Optional[str] = None,
    vehicle: Optional[Vehicle] = None,
) -> RunResult:
    """Run ``scheme`` in ``scenario`` (default: the ``paper`` preset) on ``plant``.

    - ``plant``: ``"analytic"`` (RK4 of (24)-(25)) or ``"mujoco"`` (needs ``model``, an MJCF
      file such as ``models/kambara.xml``); ``coupling``: ``"callback"`` (default) or ``"xfrc"``;
    - ``scheme``: a registered name (:func:`schemes`): ``ft-output`` (46)-(47), ``ft-state``,
      ``backstepping`` (48)-(50), ...;
    - ``vehicle``: the nominal vehicle of the analytic plant (default Kambara, or the model's).

    The GIL is released while it runs, so runs in Python threads go in parallel (and a Ctrl-C
    takes effect when the run has ended: a 100 s paper run takes a fifth of a second).  Raises
    ``ValueError`` for a run that cannot be set up (naming the cause) and :class:`RunError` for
    one that fails (with the trajectory up to the failure).  The summary and series equal what
    ``ftauv run`` writes for the same inputs (``summary.json`` aside from its command line).
    """
    s = scenario if scenario is not None else Scenario.preset("paper")
    if not isinstance(s, Scenario):
        raise TypeError(f"scenario must be an ftauv.Scenario, not {type(s).__name__}")
    if vehicle is not None and not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be an ftauv.Vehicle, not {type(vehicle).__name__}")
    raw = _native.run(
        s._native,
        plant=plant,
        scheme=scheme,
        model=None if model is None else os.fspath(model),
        coupling=coupling,
        vehicle=None if vehicle is None else vehicle._native,
    )
    result = RunResult(raw)
    if result.error is not None:
        raise RunError(result.error, result)
    return result


def schemes() -> List[str]:
    """The registered schemes' names."""
    return list(_native.schemes())
