"""The co-simulation stepped from Python, one control period at a time: :class:`Sim`.

>>> sim = ftauv.Sim(scenario)                      # sampled control: the action is held a period
>>> obs, info = sim.reset()
>>> while not (info["terminated"] or info["truncated"]):
...     obs, info = sim.step(my_policy(obs))       # a body wrench (N, N m), before saturation
>>> sim.write("results/stepped")                   # what `ftauv run` writes, for render and reports

- A stepped run is the toolkit's own closed loop, run on a thread of its own with a scheme whose
  command is the caller's action: the same sensors (or navigation filter), saturation, thrusters,
  current and disturbance as a run of the scenario, the same log, summary and files (tested
  against ``ftauv.run`` of the Python controller that returns the same wrench).
- ``obs``: what a scheme sees at the sample: ``t``, ``y`` (:class:`ftauv.Measurement`: the
  sensors' values or the filter's estimate) and ``target`` (:class:`ftauv.Target`: the desired
  motion). ``info``: ``t``, ``state`` (the plant's true state, a :class:`ftauv.Measurement`),
  the reference's ``r_d`` and ``q_d`` at ``t``, ``e_r`` (the true position error, m),
  ``terminated`` (the run failed: diverged, or the plant
  failed; ``error`` says why), ``truncated`` (the scenario's duration is reached: the last
  observation is the final instant's), ``error``.
- :meth:`Sim.from_sweep` makes a simulation of a sweep's base scenario and plant, and
  ``reset(draw=i)`` flies draw ``i`` of its distributions (parameters, initial state,
  disturbance, noise, current), the draw's values in ``info["draw"]``.
- The thread holds no GIL; ``step`` releases it while the loop runs. A simulation reset, closed
  or collected ends its run in progress (a failed run, "closed before the end").
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._controller import Measurement, _nominal, _unpack, _wrench
from ._objects import PathLike, Scenario, Vehicle


def _state(v: np.ndarray) -> Measurement:
    return Measurement(r=v[0:3], q=v[3:7], v=v[7:10], w=v[10:13])


class Sim:
    """A scenario's closed loop, stepped (module text). ``plant``, ``model``, ``coupling`` and
    ``vehicle`` as for :func:`ftauv.run`; the scenario must have sampled control."""

    def __init__(
        self,
        scenario: Optional[Scenario] = None,
        plant: str = "analytic",
        model: Optional[PathLike] = None,
        coupling: Optional[str] = None,
        vehicle: Optional[Vehicle] = None,
    ) -> None:
        s = scenario if scenario is not None else Scenario.preset("paper")
        if not isinstance(s, Scenario):
            raise TypeError(f"scenario must be an ftauv.Scenario, not {type(s).__name__}")
        if vehicle is not None and not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle must be an ftauv.Vehicle, not {type(vehicle).__name__}")
        self.scenario = s
        self._native = _native.Sim(s._native, plant, None if model is None else os.fspath(model), coupling, None if vehicle is None else vehicle._native)
        self._sweep: Optional[str] = None
        self._draw: Optional[List[Tuple[str, str]]] = None

    @staticmethod
    def from_sweep(spec: PathLike) -> "Sim":
        """A simulation of the sweep ``spec``'s base scenario (its ``[base]`` changes applied) on
        its plant, whose ``reset(draw=i)`` flies draw ``i``."""
        import tomllib

        path = os.fspath(spec)
        info = _native.sweep_info(path)
        with open(path, "rb") as f:
            d = tomllib.load(f)
        here = os.path.dirname(os.path.abspath(path))
        model = os.path.join(here, d["model"]) if "model" in d else None
        sim = Sim(Scenario.from_toml(info["base_scenario"]), plant=str(info["plant"]), model=model, coupling=d.get("coupling"))
        sim._sweep = path
        return sim

    @property
    def dt(self) -> float:
        """The plant step (s)."""
        return float(self._native.periods[0])

    @property
    def period(self) -> float:
        """The control period (s): how long an action is held."""
        return float(self._native.periods[1])

    @property
    def limits(self) -> Tuple[Optional[float], Optional[float]]:
        """The force (N) and moment (N m) limits per axis (``None``: unlimited)."""
        f, m = self._native.limits
        return f, m

    @property
    def nominal(self) -> Dict[str, Any]:
        """The nominal vehicle (the model the schemes use)."""
        return _nominal(dict(self._native.nominal))

    def reset(self, seed: Optional[int] = None, draw: Optional[int] = None) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        """Start a run (ending one in progress): the scenario, or with ``draw`` draw ``draw`` of
        the sweep (:meth:`from_sweep`); ``seed`` sets the sensors' noise stream
        (``[sensors] seed``). Returns the first sample's ``(obs, info)``."""
        s = self.scenario
        self._draw = None
        if draw is not None:
            if self._sweep is None:
                raise ValueError("reset(draw=...) needs a simulation made by Sim.from_sweep(spec)")
            if isinstance(draw, bool) or not isinstance(draw, int) or draw < 0:
                raise ValueError(f"draw must be a draw id (an int >= 0), not {draw!r}")
            native, values = _native.sweep_draw(self._sweep, draw)
            s = Scenario(native)
            self._draw = list(values)
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
                raise ValueError(f"seed must be an int in [0, 2^64), not {seed!r}")
            s = Scenario.from_toml(s.to_toml())
            s["sensors.seed"] = seed
        return self._split(self._native.reset(s._native))

    def step(self, action: Any) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        """Hold ``action`` (6 numbers: force N, moment N m, body frame, before the scenario's
        limits) for one control period: the next sample's ``(obs, info)``. ``RuntimeError``
        after the run has ended (call :meth:`reset`); ``ValueError`` for an action that is not
        6 finite numbers."""
        return self._split(self._native.step(_wrench(action, "the action").tolist()))

    def close(self) -> None:
        """End a run in progress (it becomes a failed run, "closed before the end")."""
        self._native.close()

    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        """The last run's summary (``summary.json``), once it ended at its duration."""
        s = self._native.summary
        return None if s is None else dict(s)

    def write(self, out: PathLike) -> None:
        """Write the last run into ``out`` as ``ftauv run`` writes a run (``timeseries.csv``,
        ``scenario.toml``, ``summary.json``, ``manifest.json``; a failed run: its trajectory and
        ``failure.json``), so that ``ftauv render`` and the reports read it."""
        self._native.write(os.fspath(out))

    def _split(self, ev: Dict[str, Any]) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        info: Dict[str, Any] = {"terminated": bool(ev["terminated"]), "truncated": bool(ev["truncated"]), "error": ev.get("error")}
        if self._draw is not None:
            info["draw"] = dict(self._draw)
        if ev["values"] is None:
            return {}, {**info, "t": None, "state": None, "r_d": None, "q_d": None, "e_r": None}
        t, y, target = _unpack(ev["values"])
        state = _state(np.asarray(ev["truth"], dtype=float))
        info.update(t=t, state=state, r_d=target.r_d, q_d=target.q_d, e_r=float(np.linalg.norm(state.r - target.r_d)))
        return {"t": t, "y": y, "target": target}, info

    def __enter__(self) -> "Sim":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


__all__: Sequence[str] = ["Sim"]
