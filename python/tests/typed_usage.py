"""Typical use of the package, type-checked by ``mypy --strict`` in test_types.py (not run)."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from typing import Any, Dict, List, Optional

import numpy as np

import ftauv


def settle_times(seconds: float) -> Dict[str, Any]:
    s: ftauv.Scenario = ftauv.Scenario.preset("paper")
    s.duration_s = seconds
    s.disturbance.enabled = True
    s.update({"disturbance.scale": 0.5})
    out: Dict[str, Any] = {}
    for scheme in ftauv.schemes():
        r: ftauv.RunResult = ftauv.run(s, scheme=scheme)
        e: np.ndarray = r["e_r_norm"]
        summary: Optional[Dict[str, Any]] = r.summary
        out[scheme] = (summary or {}).get("settle_s"), float(e[-1])
    return out


def a_sweep(spec: str) -> List[Dict[str, str]]:
    with ProcessPoolExecutor(2) as ex:
        res: ftauv.SweepResult = ftauv.sweep(spec, out="results/typed", executor=ex, shards=4)
    v: ftauv.Vehicle = ftauv.Vehicle.kambara()
    mass: List[float] = v.m1
    assert mass
    return res.runs()
