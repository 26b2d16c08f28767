"""Your controller as a scheme: :func:`register_controller` makes a Python object with
``reset(nominal)`` and ``command(t, y, target)`` a registered scheme, which :func:`ftauv.run` and
:func:`ftauv.sweep` (local) run like the built-in ones, on either plant.

>>> class Pd:
...     def reset(self, nominal):
...         self.m1, self.m2 = nominal["m1"], nominal["m2"]
...     def command(self, t, y, target):
...         a = -3.0 * (y.r - target.r_d) - 3.0 * (target.rot @ y.v - target.r_d_dot)
...         s = -1.0 if target.e_q[0] < 0.0 else 1.0
...         return np.concatenate([self.m1 * (target.rot.T @ a), -self.m2 * (8.0 * s * target.e_q[1:] + 4.0 * y.w)])
>>> ftauv.register_controller("py-pd", Pd)
>>> ftauv.run(scenario, scheme="py-pd")

- ``factory()`` makes one controller per run (a class, or any callable), so the runs of a sweep
  never share one; ``reset(nominal)`` is called once before the run with the nominal vehicle the
  schemes use (a dict: ``m1``, ``m2`` (the diagonals of M1, M2), ``d1_lin``, ``d1_quad``,
  ``d2_lin``, ``d2_quad`` as numpy arrays, ``weight``, ``buoyancy``, ``r_g``, ``r_b``).
- ``command(t, y, target)`` is called at every control sample (sampled control) or at every
  integrator stage (continuous control, so at stage times, not only in order) and returns the
  wrench before saturation: 6 numbers, force (N) then moment (N m), body frame. ``y``
  (:class:`Measurement`) is what the scheme measures (the sensors' values, or the navigation
  filter's estimate: the full state, as ``ft-state`` and ``pid`` read it); ``target``
  (:class:`Target`) the desired motion at ``t`` as the built-in schemes see it.
- An exception in ``reset`` or ``command``, or a wrench that is not 6 finite numbers, ends the
  run as a failure (:class:`ftauv.RunError`, or a failed row of a sweep) whose message is the
  exception with its traceback (on one line); the log up to that step is kept.
- Each call takes the GIL: a Python controller is much slower than a Rust scheme (tens of
  microseconds a call: a 100 s run at 1 kHz takes seconds), and the threads of a sweep take
  turns at it. A sweep with an executor runs its shards in other processes, where the scheme is
  not registered: sweep a Python controller locally.

Frames and units are the paper's: NED inertial frame, body frame x forward, z down; quaternions
``[eta, eps1, eps2, eps3]`` (scalar first) from body to NED.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, Sequence, Tuple

import numpy as np

from . import _native


@dataclass(frozen=True)
class Measurement:
    """What the scheme measures at ``t``: ``r`` (m, NED), ``q`` (``[eta, eps]``, body to NED),
    ``v`` (m/s, body), ``w`` (rad/s, body)."""

    r: np.ndarray
    q: np.ndarray
    v: np.ndarray
    w: np.ndarray


@dataclass(frozen=True)
class Target:
    """The desired motion at ``t`` (the reference sample, and what the schemes derive from it
    with the measured attitude and rate): ``r_d``, ``r_d_dot``, ``r_d_ddot`` (NED, m, m/s,
    m/s^2), ``q_d`` (``[eta, eps]``), ``w_dd``, ``w_dd_dot`` (the desired frame's angular velocity
    and its derivative, in that frame), ``rot`` (``R(q)`` of the measured attitude, 3 x 3, body
    to NED), ``e_q`` (the attitude error ``q_d_bar (x) q``, (28)), ``v_d`` (``R^T r_d_dot``,
    body, (26)), ``omega_d`` and ``omega_d_dot`` (body, (26), (31))."""

    t: float
    r_d: np.ndarray
    r_d_dot: np.ndarray
    r_d_ddot: np.ndarray
    q_d: np.ndarray
    w_dd: np.ndarray
    w_dd_dot: np.ndarray
    rot: np.ndarray
    e_q: np.ndarray
    v_d: np.ndarray
    omega_d: np.ndarray
    omega_d_dot: np.ndarray


#: The layout of the values the native scheme hands over (``python/src/controller.rs``).
_FIELDS = (
    ("r_d", 3),
    ("r_d_dot", 3),
    ("r_d_ddot", 3),
    ("q_d", 4),
    ("w_dd", 3),
    ("w_dd_dot", 3),
    ("rot", 9),
    ("e_q", 4),
    ("v_d", 3),
    ("omega_d", 3),
    ("omega_d_dot", 3),
)


def _unpack(values: Sequence[float]) -> Tuple[float, Measurement, Target]:
    """``t``, the measurement and the desired motion of the flat values the native side hands
    over (``python/src/controller.rs``)."""
    v = np.asarray(values, dtype=float)
    y = Measurement(r=v[1:4], q=v[4:8], v=v[8:11], w=v[11:14])
    parts: Dict[str, Any] = {}
    i = 14
    for name, n in _FIELDS:
        parts[name] = v[i : i + n].reshape(3, 3) if name == "rot" else v[i : i + n]
        i += n
    return float(v[0]), y, Target(t=float(v[0]), **parts)


def _nominal(d: Dict[str, Any]) -> Dict[str, Any]:
    """The nominal vehicle as the native side gives it (a dict of lists and floats), its vectors
    as numpy arrays."""
    return {k: np.asarray(v, dtype=float) if isinstance(v, list) else v for k, v in d.items()}


def _wrench(value: Any, what: str) -> np.ndarray:
    """``value`` as a wrench (6 finite floats: force N, moment N m, body frame), or a
    ``ValueError`` saying what ``what`` is instead."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} is {type(value).__name__}, not 6 numbers (force N, moment N m, body frame)") from None
    if a.shape != (6,):
        raise ValueError(f"{what} has shape {a.shape}, not (6,) (force N, moment N m, body frame)")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} is not finite: {a.tolist()}")
    return a


class _Adapter:
    """One run's controller, between the native scheme (flat tuples of floats) and the user's
    object (numpy arrays, checked wrench)."""

    def __init__(self, controller: Any) -> None:
        if not callable(getattr(controller, "command", None)):
            raise TypeError(f"the factory made {type(controller).__name__!r}, which has no command(t, y, target) method")
        self.controller = controller

    def reset(self, nominal: Dict[str, Any]) -> None:
        reset = getattr(self.controller, "reset", None)
        if reset is not None:
            reset(_nominal(nominal))

    def command(self, values: Sequence[float]) -> Tuple[float, ...]:
        return tuple(_wrench(self.controller.command(*_unpack(values)), "the wrench command returned").tolist())


def register_controller(name: str, factory: Callable[[], Any], about: str = "") -> None:
    """Register the controllers ``factory()`` makes as the scheme ``name`` (lowercase letters,
    digits, ``-``), for every later run and local sweep in this process (module text).
    ``ValueError`` for a name that is taken or malformed."""
    if not callable(factory):
        raise TypeError(f"factory must be callable (a class, or a function making a controller), not {type(factory).__name__}")
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, not {type(name).__name__}")
    text = about or f"a Python controller ({getattr(factory, '__qualname__', type(factory).__name__)})"
    _native.register_controller(name, text, lambda: _Adapter(factory()))


__all__ = ["register_controller", "Measurement", "Target"]
