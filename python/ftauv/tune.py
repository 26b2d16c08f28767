"""Tune a scheme's gains over Monte Carlo draws and judge them on held-out draws.

``python -m ftauv.tune --spec tunes/paper-ft-output.toml --out results/tune-ft-output`` or
``ftauv.tune.tune(spec, out)``.  A spec names a base sweep (its scenario, plant and distributions,
the file ``ftauv sweep`` reads), one scheme, its free gains with bounds (linear or log scale) and
fixed ones, an objective over the training draws, the optimizer and its budget, the training and
held-out draws and a seed (field by field: ``docs/src/guides/tuning.md``).

- **Trials are sweeps**: trial ``i`` writes the base scenario with its gains and a sweep spec of
  the training draws into ``out/trials/NNNN/``, and runs that sweep (Rust threads); its objective
  is computed from the sweep's ``runs.csv``.
- **Optimizer**: optuna's ``CmaEsSampler`` (CMA-ES, Hansen's; the ``cmaes`` package; trial 0 is the
  base scenario's gains, clipped into the bounds), or
  ``TPESampler`` / ``RandomSampler``, seeded by the spec.  The study lives in ``out/optuna.db``
  (SQLite), so an interrupted tuning run resumes where it stopped (``--resume``); a trial that
  was running when it stopped is marked failed and run again.  A different spec cannot resume
  into the directory (its SHA-256 is in ``spec.sha256`` and ``tune.json``).
- **Objective** (minimised) = ``statistic(metric over draws) + sum_k w_k mean(column_k)`` with
  ``statistic`` one of ``mean``, ``pNN`` (the NN-th percentile) or ``cvarNN`` (the mean of the
  worst ``100 - NN`` %, Rockafellar and Uryasev 2000); with ``optimizer = "nsga2"`` (optuna's
  NSGA-II, Deb et al. 2002) a second objective, the mean of ``objective.pareto``'s column, and the
  report gives the Pareto front, each member also held out; an empty cell (a run that did not settle,
  or failed) counts as ``penalty``.  An optional constraint "``column <= max`` in at least
  ``share`` of the draws" adds ``constraint_weight * (share - achieved)`` where it is not met.
- **Theorems** (``theorems = "keep"``, for ``ft-output`` and ``ft-state``): a free ``k1 .. k4``
  is searched as its ratio (``low >= 1``) to its lower bound of Theorems 1, 2 and 4 at the other
  gains (``ftauv gains``; Theorem 4 for output feedback, 1 for state feedback, 2 for the
  rotation), so every trial satisfies them; a trial that still falls short (a fixed ``k`` below
  the bound its free observer gains give) is not run and scores ``penalty`` times one plus its
  relative shortfall. With ``"free"`` (the default) the gains are searched as given and the
  shortfalls are recorded per trial, so a reader sees what the theory costs.
- **Held out**: the best gains and the base scenario's own gains run on the held-out draws (the
  base sweep's distributions under another master seed, so no draw is shared with training);
  the report gives both objectives and the paired per-draw difference of the metric with a
  bootstrap 95 % interval.

Outputs: ``tune.json`` (every trial: gains, objective, its terms, state; the best; the held-out
comparison; what produced it), ``best.toml`` (the scenario with the tuned gains: ``ftauv run
--scenario best.toml``), ``trials.csv``, ``report.md``, ``report.html`` (the same, one page with the
plot embedded: the crate's report page, :func:`report_html`) and ``convergence.png`` (with matplotlib).  :mod:`ftauv.fair` tunes several schemes
with one budget and compares them on held-out draws.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import hashlib
import json
import math
import os
import shutil
import sys
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple

from . import _native
from ._objects import Scenario, Vehicle
from ._run import RunError
from ._run import run as _run_once
from ._run import schemes as _schemes
from ._sweep import sweep as _sweep

#: The schemes' gain sections in a scenario (``scheme.<section>.<gain>``).
SECTIONS = ("finite-time", "backstepping", "pid")
#: The schemes whose gains the theorems bound, and whether each is output feedback (Theorem 4
#: for ``k1, k2``) or state feedback (Theorem 1); both take Theorem 2 for ``k3, k4``.
THEOREM_SCHEMES = {"ft-output": True, "ft-state": False}
#: The gains the theorems bound, in the order their bounds depend on each other (``k2``'s on
#: ``k1``, ``k4``'s on ``k3``; all on the observer gains).
K_GAINS = tuple(f"scheme.finite-time.{k}" for k in ("k1", "k2", "k3", "k4"))


class TuneError(ValueError):
    """A spec or an output directory that cannot be used, naming the field or the file."""


def _toml_load(path: Path) -> Dict[str, Any]:
    try:
        import tomllib
    except ImportError as e:  # pragma: no cover - Python < 3.11
        raise ImportError("ftauv.tune reads TOML with tomllib (Python 3.11 or later)") from e
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise TuneError(f"{path}: no such file") from None
    except tomllib.TOMLDecodeError as e:
        raise TuneError(f"{path}: {e}") from None


def _toml_dump(d: Dict[str, Any]) -> str:
    try:
        import tomli_w
    except ImportError as e:
        raise ImportError("ftauv.tune writes sweep specs with tomli-w: pip install 'ftauv[tune]'") from e
    return tomli_w.dumps(d)


@dataclass
class Gain:
    """A free gain: ``path`` (``scheme.finite-time.k2``), bounds, and whether it is searched on a
    log scale."""

    path: str
    low: float
    high: float
    log: bool = False


@dataclass
class Objective:
    """What a trial minimises (module text)."""

    metric: str = "tail20_mean.e_r"
    statistic: str = "mean"
    penalty: float = 1.0e3
    weights: Dict[str, float] = field(default_factory=dict)
    constraint: Optional[Tuple[str, float, float]] = None  # (column, max, share)
    constraint_weight: float = 1.0e3
    #: A second objective (``nsga2``): the mean of this column over the draws.
    pareto: Optional[str] = None

    def columns(self) -> List[str]:
        cols = [self.metric, *self.weights, *([self.pareto] if self.pareto else [])]
        if self.constraint:
            cols.append(self.constraint[0])
        return cols

    def column(self, rows: Sequence[Dict[str, str]], col: str) -> List[float]:
        """``col``'s values over ``rows``, an empty or non-finite cell counting ``penalty``."""
        out = []
        for r in rows:
            v = r[col]
            x = float(v) if v not in ("", None) else math.nan
            out.append(x if math.isfinite(x) else self.penalty)
        return out

    def evaluate(self, rows: Sequence[Dict[str, str]]) -> Dict[str, Any]:
        """The objective and its terms over ``rows`` (one scheme's rows of a ``runs.csv``)."""
        if not rows:
            raise TuneError("no rows to evaluate")
        missing = [c for c in self.columns() if c not in rows[0]]
        if missing:
            raise TuneError(f"runs.csv has no column {missing[0]!r} (the objective's); columns: {', '.join(rows[0])}")

        def values(col: str) -> List[float]:
            return self.column(rows, col)

        main = statistic(values(self.metric), self.statistic)
        terms = {k: w * sum(values(k)) / len(rows) for k, w in self.weights.items()}
        value = main + sum(terms.values())
        out: Dict[str, Any] = {"objective": value, "statistic": main, "terms": terms}
        if self.pareto:
            out["second"] = sum(values(self.pareto)) / len(rows)
        if self.constraint:
            col, cmax, share = self.constraint
            ok = sum(1 for r in rows if r[col] not in ("", None) and float(r[col]) <= cmax) / len(rows)
            out["constraint_share"] = ok
            out["feasible"] = ok >= share
            if ok < share:
                out["objective"] = value + self.constraint_weight * (share - ok)
        return out


#: The columns every trial's and every held-out sweep's summary gives (``metrics_of``):
#: (``runs.csv`` column, label, unit).
SUMMARY = (
    ("tail20_mean.e_r", "mean tail e_r", "m"),
    ("saturated_fraction.force", "force saturated", ""),
    ("saturated_fraction.moment", "moment saturated", ""),
    ("roughness.force.tv_per_s_tail", "tail TV force", "N/s"),
)
#: The settle time's column (empty where a run does not settle).
SETTLE = "settle_s.e_r<0.05"


def metrics_of(rows: Sequence[Dict[str, str]]) -> Dict[str, Any]:
    """Rows' summary: how many runs, failed and settled (a non-empty settle time), and the
    mean of each ``SUMMARY`` column over the rows that have it (``None`` where none has)."""

    def mean(col: str) -> Optional[float]:
        x = [float(r[col]) for r in rows if r.get(col) not in ("", None) and math.isfinite(float(r[col]))]
        return sum(x) / len(x) if x else None

    return {
        "runs": len(rows),
        "failed": sum(1 for r in rows if r.get("status") != "ok"),
        "settled": sum(1 for r in rows if r.get(SETTLE) not in ("", None)),
        "means": {c: mean(c) for c, _, _ in SUMMARY},
    }


def statistic(x: Sequence[float], name: str) -> float:
    """``mean``, ``pNN`` (NN-th percentile, linear interpolation) or ``cvarNN`` (mean of the
    values at or above the NN-th percentile's rank: the worst ``100 - NN`` %) of ``x``."""
    v = sorted(x)
    n = len(v)
    if name == "mean":
        return sum(v) / n
    if name.startswith("cvar"):
        q = _level(name, 4)
        k = min(int(math.floor(q / 100.0 * n)), n - 1)
        tail = v[k:]
        return sum(tail) / len(tail)
    if name.startswith("p"):
        q = _level(name, 1)
        pos = q / 100.0 * (n - 1)
        lo = int(math.floor(pos))
        hi = min(lo + 1, n - 1)
        return v[lo] + (v[hi] - v[lo]) * (pos - lo)
    raise TuneError(f"objective.statistic = {name!r}: one of mean, pNN (e.g. p90), cvarNN (e.g. cvar90)")


def _level(name: str, skip: int) -> float:
    try:
        q = float(name[skip:])
    except ValueError:
        raise TuneError(f"objective.statistic = {name!r}: the level after {name[:skip]!r} must be a number") from None
    if not 0.0 < q < 100.0:
        raise TuneError(f"objective.statistic = {name!r}: the level must lie in (0, 100)")
    return q


@dataclass
class TuneSpec:
    """A tuning spec, checked (module text; ``docs/src/guides/tuning.md``)."""

    path: Path
    name: str
    sweep: Path
    scheme: str
    gains: List[Gain]
    fixed: Dict[str, Any]
    objective: Objective
    optimizer: str
    trials: int
    seed: int
    train_draws: int
    train_seed: int
    heldout_draws: int
    heldout_seed: int
    sha256: str
    theorems: str = "free"

    @staticmethod
    def load(path: Any) -> "TuneSpec":
        """The spec in the file ``path``, checked."""
        p = Path(path)
        return TuneSpec.from_dict(p, _toml_load(p), p.read_bytes())

    @staticmethod
    def from_dict(p: Path, d: Dict[str, Any], identity: bytes) -> "TuneSpec":
        """The spec of the fields ``d`` (read from ``p``, whose folder paths are relative to),
        checked; ``identity``: the bytes that, with the base sweep's, name this tuning run
        (its SHA-256)."""
        known = {"name", "sweep", "scheme", "trials", "optimizer", "seed", "draws", "objective", "constraint", "gains", "fixed", "theorems"}
        for k in d:
            if k not in known:
                raise TuneError(f"{p}: unknown field {k!r} (fields: {', '.join(sorted(known))})")
        for k in ("sweep", "scheme", "gains"):
            if k not in d:
                raise TuneError(f"{p}: `{k}` is required")
        sweep = (p.parent / d["sweep"]).resolve()
        base = _toml_load(sweep)
        scheme = str(d["scheme"])
        if scheme not in _schemes():
            raise TuneError(f"{p}: scheme = {scheme!r} is not a registered scheme ({', '.join(_schemes())})")
        gains = []
        for g, b in d["gains"].items():
            if not isinstance(b, dict) or not {"low", "high"} <= set(b) or set(b) - {"low", "high", "log"}:
                raise TuneError(f"{p}: gains.{g!r} must be {{ low = .., high = .., log = true|false }}")
            lo, hi, log = float(b["low"]), float(b["high"]), bool(b.get("log", False))
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or (log and lo <= 0.0):
                raise TuneError(f"{p}: gains.{g!r}: need low < high (both finite; positive on a log scale), got {lo}, {hi}")
            gains.append(Gain(_gain_path(p, g), lo, hi, log))
        fixed = {_gain_path(p, k): v for k, v in d.get("fixed", {}).items()}
        o = dict(d.get("objective", {}))
        obj = Objective(
            metric=str(o.pop("metric", "tail20_mean.e_r")),
            statistic=str(o.pop("statistic", "mean")),
            penalty=float(o.pop("penalty", 1.0e3)),
            weights={str(k): float(v) for k, v in o.pop("weights", {}).items()},
            pareto=(str(o.pop("pareto")) if "pareto" in o else None),
        )
        statistic([1.0, 2.0], obj.statistic)  # checks the name
        if o:
            raise TuneError(f"{p}: objective has unknown fields {sorted(o)} (metric, statistic, penalty, weights, pareto)")
        if "constraint" in d:
            c = d["constraint"]
            try:
                obj.constraint = (str(c["column"]), float(c["max"]), float(c["share"]))
                obj.constraint_weight = float(c.get("weight", 1.0e3))
            except (KeyError, TypeError, ValueError):
                raise TuneError(f"{p}: constraint = {{ column = .., max = .., share = .., weight = .. }}") from None
            if not 0.0 < obj.constraint[2] <= 1.0:
                raise TuneError(f"{p}: constraint.share must lie in (0, 1]")
        draws = d.get("draws", {})
        train_seed = int(draws.get("train_seed", base.get("seed", 1)))
        heldout_seed = int(draws.get("heldout_seed", train_seed + 1))
        if heldout_seed == train_seed:
            raise TuneError(f"{p}: draws.heldout_seed = train_seed = {train_seed}: the held-out draws would be the training ones")
        theorems = str(d.get("theorems", "free"))
        if theorems not in ("free", "keep"):
            raise TuneError(f"{p}: theorems = {theorems!r}: \"keep\" (gains inside Theorems 1, 2 and 4's bounds) or \"free\"")
        if theorems == "keep" and scheme not in THEOREM_SCHEMES:
            raise TuneError(f"{p}: theorems = \"keep\" applies to {' and '.join(THEOREM_SCHEMES)} (the theorems' schemes), not {scheme}")
        if theorems == "keep":
            for g in gains:
                if g.path in K_GAINS and g.low < 1.0:
                    raise TuneError(
                        f"{p}: gains.{g.path}: with theorems = \"keep\" its bounds are ratios to its theorem's lower bound (low >= 1), got low = {g.low}"
                    )
        optimizer = str(d.get("optimizer", "cmaes"))
        if optimizer not in ("cmaes", "tpe", "random", "nsga2"):
            raise TuneError(f"{p}: optimizer = {optimizer!r}: one of cmaes, tpe, random, nsga2")
        if (optimizer == "nsga2") != (obj.pareto is not None):
            raise TuneError(f"{p}: optimizer = \"nsga2\" and objective.pareto (the second objective's column) go together")
        if optimizer == "cmaes" and len(gains) < 2:
            raise TuneError(f"{p}: CMA-ES needs at least two free gains (optuna's falls back to random search for one): use tpe or random")
        counts = {"trials": d.get("trials", 30), "draws.train": draws.get("train", 16), "draws.heldout": draws.get("heldout", 64)}
        for k, v in counts.items():
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise TuneError(f"{p}: {k} = {v!r} must be a positive integer")
        return TuneSpec(
            path=p.resolve(),
            name=str(d.get("name", p.stem)),
            sweep=sweep,
            scheme=scheme,
            gains=gains,
            fixed=fixed,
            objective=obj,
            optimizer=optimizer,
            trials=int(counts["trials"]),
            seed=int(d.get("seed", 1)),
            train_draws=int(counts["draws.train"]),
            train_seed=train_seed,
            heldout_draws=int(counts["draws.heldout"]),
            heldout_seed=heldout_seed,
            sha256=hashlib.sha256(identity + sweep.read_bytes()).hexdigest(),
            theorems=theorems,
        )

    @cached_property
    def base_sweep(self) -> Dict[str, Any]:
        """The base sweep spec's fields, read once."""
        return _toml_load(self.sweep)

    @cached_property
    def _base_toml(self) -> str:
        return str(_native.sweep_info(str(self.sweep))["base_scenario"])

    def base_scenario(self) -> Scenario:
        """The scenario every draw of the base sweep starts from: its scenario (a preset or a file
        relative to the sweep spec) with its ``[base]`` changes (duration, step, control rate
        and law, limits), as ``ftauv sweep`` sets it up; a fresh copy each call."""
        return Scenario.from_toml(self._base_toml)

    def rerun(self, scenario: Path) -> Tuple[List[str], Dict[str, Any]]:
        """``ftauv run``'s arguments, and :func:`ftauv.run`'s keywords, that fly ``scenario``
        with this scheme on the base sweep's plant (and model, coupling)."""
        d = self.base_sweep
        plant = str(d.get("plant", "analytic"))
        argv = ["run", "--scenario", str(scenario), "--scheme", self.scheme, "--plant", plant]
        kw: Dict[str, Any] = {"plant": plant, "scheme": self.scheme}
        if "model" in d:
            kw["model"] = str((self.sweep.parent / d["model"]).resolve())
            argv += ["--model", kw["model"]]
        if "coupling" in d:
            kw["coupling"] = str(d["coupling"])
            argv += ["--coupling", kw["coupling"]]
        return argv, kw

    def scenario_with(self, values: Dict[str, float]) -> Scenario:
        """The base scenario with the fixed gains and ``values`` (a vector gain takes the value in
        every component)."""
        s = self.base_scenario()
        for k, v in {**self.fixed, **values}.items():
            old = s[k]
            s[k] = [v] * len(old) if isinstance(old, list) and not isinstance(v, list) else v
        return s

    def gains_of(self, params: Dict[str, float]) -> Dict[str, float]:
        """The gains a trial's ``params`` stand for: themselves, except with ``theorems = "keep"``,
        where a free ``k1 .. k4`` is a ratio to its theorem's bound at the other gains (set in
        the order ``k1, k2, k3, k4``, each bound evaluated with the gains set before it)."""
        if self.theorems != "keep":
            return dict(params)
        gains = {k: v for k, v in params.items() if k not in K_GAINS}
        s = self.scenario_with(gains)
        for k in K_GAINS:
            if k in params:
                bound = dict(self.bounds(s))[k.rsplit(".", 1)[1]]
                s[k] = gains[k] = params[k] * bound
        return {k: gains[k] for k in params}

    @cached_property
    def vehicle(self) -> Any:
        """The nominal vehicle for the theorems: the base sweep's model file's (read once), else
        Kambara's."""
        d = self.base_sweep
        return Vehicle.from_model(self.sweep.parent / d["model"])._native if "model" in d else None

    def bounds(self, scenario: Scenario) -> List[Tuple[str, float]]:
        """``k1 .. k4``'s lower bounds at ``scenario``'s gains (``ftauv gains``)."""
        return list(_native.theorem_bounds(scenario._native, self.vehicle, THEOREM_SCHEMES[self.scheme]))

    def shortfalls(self, scenario: Scenario) -> Optional[List[Dict[str, Any]]]:
        """The finite-time gains of ``scenario`` below the theorems' bounds (``ftauv gains``),
        for the theorems' schemes (``None`` for the others); the nominal vehicle is the base
        sweep's model file's, else Kambara's."""
        if self.scheme not in THEOREM_SCHEMES:
            return None
        rows = _native.theorem_shortfalls(scenario._native, self.vehicle, THEOREM_SCHEMES[self.scheme])
        return [{"gain": g, "value": v, "bound": b, "theorem": t} for g, v, b, t in rows]

    def sweep_spec(self, draws: int, seed: int, name: str, schemes: Optional[Sequence[str]] = None, analysis: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
        """The base sweep for this scheme alone (or ``schemes``), ``draws`` draws of ``seed``,
        without the base's ``[analysis]`` (the claims compare two schemes; a trial runs one)
        unless ``analysis`` is given; its scenario is set where it is run (``_run_sweep``)."""
        d = dict(self.base_sweep)
        d.update(name=name, schemes=list(schemes or [self.scheme]), draws=draws, seed=seed)
        if "model" in d:
            d["model"] = str((self.sweep.parent / d["model"]).resolve())
        d.pop("analysis", None)
        if analysis:
            d["analysis"] = dict(analysis)
        return d


def _gain_path(spec: Path, g: str) -> str:
    full = g if g.startswith("scheme.") else f"scheme.{g}"
    parts = full.split(".")
    if len(parts) != 3 or parts[1] not in SECTIONS:
        raise TuneError(f"{spec}: gain {g!r}: name it as SECTION.GAIN with SECTION one of {', '.join(SECTIONS)} (e.g. finite-time.k2)")
    try:
        Scenario.preset("paper")[full]
    except ValueError:
        raise TuneError(f"{spec}: gain {g!r}: the scenario has no field {full}") from None
    return full


def _sampler(spec: TuneSpec) -> Any:
    import optuna

    if spec.optimizer == "cmaes":
        # the first trial is the base gains (enqueued), which fixes the search space
        return optuna.samplers.CmaEsSampler(seed=spec.seed, n_startup_trials=1, warn_independent_sampling=False)
    if spec.optimizer == "tpe":
        return optuna.samplers.TPESampler(seed=spec.seed)
    if spec.optimizer == "nsga2":
        # generations of 8: a budget of tens of trials is a few generations
        return optuna.samplers.NSGAIISampler(seed=spec.seed, population_size=8)
    return optuna.samplers.RandomSampler(seed=spec.seed)


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".partial")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


@dataclass
class Engine:
    """Where a trial's sweep runs: on ``threads`` Rust threads here (default one per core), or,
    with ``executor`` (any ``concurrent.futures.Executor``: a Dask
    ``distributed.Client(...).get_executor()``, a ``ProcessPoolExecutor``), in ``shards`` parts
    (default ``min(draws, 16)``) on ``worker_threads`` threads each, merged here
    (:func:`ftauv.sweep`); either way the sweep's directory holds the same bytes."""

    threads: Optional[int] = None
    executor: Optional[Any] = None
    shards: Optional[int] = None
    worker_threads: Optional[int] = 1

    def sweep(self, spec: Path, out: Path, resume: bool) -> None:
        if self.executor is None:
            _sweep(spec, out=out, threads=self.threads, resume=resume)
            return
        if out.exists():  # rows of an interrupted local sweep: a sharded sweep runs them all again
            shutil.rmtree(out)
        _sweep(spec, out=out, executor=self.executor, shards=self.shards, worker_threads=self.worker_threads)


def claim(out: Path, stamp: str, sha256: str, resume: bool, what: str) -> None:
    """Take ``out`` for a run (a ``what``) of the spec whose SHA-256 is ``sha256``: an empty or
    new directory, or with ``resume`` one that holds such a run of this very spec (its ``stamp``
    file says so); else ``TuneError``. The stamp is written."""
    path = out / stamp
    if out.exists() and any(out.iterdir()):
        if not resume:
            raise TuneError(f"{out} is not empty: give another --out, or --resume to continue the {what} in it")
        if not path.exists() or path.read_text().strip() != sha256:
            raise TuneError(f"{out}: not a {what} of this spec (its {stamp} differs or is missing): nothing resumed")
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(sha256 + "\n")


def _run_sweep(where: Path, scenario: Scenario, fields: Dict[str, Any], engine: Engine) -> List[Dict[str, str]]:
    """The sweep of ``fields`` (``TuneSpec.sweep_spec``) on ``scenario``, in ``where``: its
    rows, run by ``engine`` (or resumed, or read back when it finished) there."""
    where.mkdir(parents=True, exist_ok=True)
    out = where / "sweep"
    text = scenario.to_toml()
    saved = where / "scenario.toml"
    if saved.exists() and saved.read_text(encoding="utf-8") != text and out.exists():
        # another scenario's sweep (a run stopped between trials): not this one's rows
        shutil.rmtree(out)
    saved.write_text(text, encoding="utf-8")
    (where / "sweep.toml").write_text(_toml_dump({**fields, "scenario": str(saved.resolve())}), encoding="utf-8")
    if (out / "manifest.json").exists():
        return _sweep_rows(out)
    engine.sweep(where / "sweep.toml", out, resume=(out / "sweep.json").exists())
    return _sweep_rows(out)


def _sweep_rows(out: Path) -> List[Dict[str, str]]:
    with open(out / "runs.csv", newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _paired(a: Sequence[float], b: Sequence[float], seed: int, n_boot: int = 2000) -> Dict[str, float]:
    """Mean of ``a - b`` per draw and its percentile bootstrap 95 % interval."""
    import random

    d = [x - y for x, y in zip(a, b)]
    rng = random.Random(seed)
    means = sorted(sum(rng.choice(d) for _ in d) / len(d) for _ in range(n_boot))
    return {"mean": sum(d) / len(d), "lo": means[int(0.025 * n_boot)], "hi": means[int(0.975 * n_boot) - 1], "draws": len(d)}


def tune(spec_path: Any, out: Any, resume: bool = False, threads: Optional[int] = None, engine: Optional[Engine] = None) -> Dict[str, Any]:
    """Run the tuning of ``spec_path`` (a spec file, or a :class:`TuneSpec`) into ``out`` (module
    text) and return ``tune.json``'s content.  The trials' sweeps run on ``threads`` Rust
    threads, or as ``engine`` says (:class:`Engine`: sharded on an executor such as Dask's); the
    trials run one after another (CMA-ES's next trial depends on the last), each trial's draws
    in parallel.  ``resume=True`` continues the study in ``out`` (same spec), else ``out`` must not
    hold a tuning run."""
    import optuna

    spec = spec_path if isinstance(spec_path, TuneSpec) else TuneSpec.load(spec_path)
    engine = engine or Engine(threads=threads)
    out = Path(out)
    db = out / "optuna.db"
    claim(out, "spec.sha256", spec.sha256, resume, "tuning run")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name=spec.name,
        storage=f"sqlite:///{db}",
        sampler=_sampler(spec),
        directions=["minimize"] * (2 if spec.objective.pareto else 1),
        load_if_exists=True,
    )
    # a trial running when the last run stopped: failed, and its number's directory run again
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(t.number, state=optuna.trial.TrialState.FAIL)
    trials_dir = out / "trials"
    if not study.trials:
        # trial 0: the base scenario's gains (clipped into the bounds), the reference point
        base = spec.scenario_with({})
        bounds = dict(spec.bounds(base)) if spec.theorems == "keep" else {}
        first = {}
        for g in spec.gains:
            v = base[g.path]
            v = float(v[0] if isinstance(v, list) else v)
            if g.path in K_GAINS and bounds:
                v = v / bounds[g.path.rsplit(".", 1)[1]]  # the base gain's ratio to its bound
            first[g.path] = min(max(v, g.low), g.high)
        study.enqueue_trial(first)

    def objective(trial: "optuna.trial.Trial") -> Any:
        params = {g.path: trial.suggest_float(g.path, g.low, g.high, log=g.log) for g in spec.gains}
        values = spec.gains_of(params)
        trial.set_user_attr("gains", values)
        scenario = spec.scenario_with(values)
        short = spec.shortfalls(scenario)
        if short is not None:
            trial.set_user_attr("theorem_shortfalls", short)
        if spec.theorems == "keep" and short:
            # outside the theorems' bounds: not run; the penalty grows with the relative shortfall
            value = spec.objective.penalty * (1.0 + sum((x["bound"] - x["value"]) / x["bound"] for x in short))
            trial.set_user_attr("skipped", "below the theorems' bounds")
            return (value, math.inf) if spec.objective.pareto else value
        where = trials_dir / f"{trial.number:04d}"
        rows = _run_sweep(where, scenario, spec.sweep_spec(spec.train_draws, spec.train_seed, f"{spec.name}-{where.name}"), engine)
        ev = spec.objective.evaluate(rows)
        for k, v in ev.items():
            trial.set_user_attr(k, v)
        trial.set_user_attr("metrics", metrics_of(rows))
        if spec.objective.pareto:
            return float(ev["objective"]), float(ev["second"])
        return float(ev["objective"])

    done = len([t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE])
    if done < spec.trials:
        study.optimize(objective, n_trials=spec.trials - done)
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    best = min(complete, key=lambda t: (t.values[0], t.number))
    # the Pareto front (nsga2): the trials no other trial beats in both objectives
    front = sorted(study.best_trials, key=lambda t: t.values[0]) if spec.objective.pareto else []
    best_gains = dict(best.user_attrs.get("gains", best.params))
    best_scenario = spec.scenario_with(best_gains)
    best_scenario.save(out / "best.toml")
    nominal = _nominal(spec, out / "best.toml")
    # held out: the tuned gains and the base scenario's own, on draws no trial saw
    held = {k: spec.sweep_spec(spec.heldout_draws, spec.heldout_seed, f"{spec.name}-{k}") for k in ("tuned", "base")}
    tuned_rows = _run_sweep(out / "heldout" / "tuned", best_scenario, held["tuned"], engine)
    base_rows = _run_sweep(out / "heldout" / "base", spec.base_scenario(), held["base"], engine)
    # every member of the front held out too (the best, the front's lowest first objective, is
    # the tuned sweep above): which trade-offs survive draws no trial saw
    front_heldout = {}
    for t in front:
        if t.number == best.number:
            rows = tuned_rows
        else:
            name = f"front-{t.number:04d}"
            member = dict(t.user_attrs.get("gains", t.params))
            rows = _run_sweep(out / "heldout" / name, spec.scenario_with(member), spec.sweep_spec(spec.heldout_draws, spec.heldout_seed, f"{spec.name}-{name}"), engine)
        ev = spec.objective.evaluate(rows)
        front_heldout[t.number] = {"objective": ev["objective"], "second": ev["second"]}

    heldout = {
        "draws": spec.heldout_draws,
        "seed": spec.heldout_seed,
        "tuned": {**spec.objective.evaluate(tuned_rows), "metrics": metrics_of(tuned_rows)},
        "base": {**spec.objective.evaluate(base_rows), "metrics": metrics_of(base_rows)},
        "paired_difference": _paired(
            spec.objective.column(tuned_rows, spec.objective.metric), spec.objective.column(base_rows, spec.objective.metric), spec.seed
        ),
    }
    record = {
        "name": spec.name,
        "spec": str(spec.path),
        "spec_sha256": spec.sha256,
        "scheme": spec.scheme,
        "optimizer": spec.optimizer,
        "seed": spec.seed,
        "train": {"draws": spec.train_draws, "seed": spec.train_seed},
        "objective": {
            "metric": spec.objective.metric,
            "statistic": spec.objective.statistic,
            "penalty": spec.objective.penalty,
            "weights": spec.objective.weights,
            "pareto": spec.objective.pareto,
        },
        "gains": [{"path": g.path, "low": g.low, "high": g.high, "log": g.log} for g in spec.gains],
        "base_gains": {g.path: spec.base_scenario()[g.path] for g in spec.gains},
        "trials": [
            {"number": t.number, "state": t.state.name, "params": dict(t.params), "objective": None if t.values is None else t.values[0], **dict(t.user_attrs)}
            for t in study.trials
        ],
        "theorems": spec.theorems,
        "best": {
            "number": best.number,
            "params": dict(best.params),
            "gains": best_gains,
            "objective": best.values[0],
            "theorem_shortfalls": spec.shortfalls(best_scenario),
            # best.toml itself, flown once (no draw): what `rerun` prints, to the bit
            "nominal": nominal,
        },
        "heldout": heldout,
        "pareto": [
            {
                "number": t.number,
                "gains": dict(t.user_attrs.get("gains", t.params)),
                "objective": t.values[0],
                "second": t.values[1],
                "heldout": front_heldout[t.number],
            }
            for t in front
        ],
        "provenance": {"ftauv_git": _native.GIT, "optuna": optuna.__version__, "python": sys.version.split()[0]},
    }
    _write_atomic(out / "tune.json", json.dumps(record, indent=2, sort_keys=False) + "\n")
    _write_trials_csv(out / "trials.csv", spec, study.trials)
    _convergence_plot(out / "convergence.png", {spec.scheme: [(t.number, float(t.values[0])) for t in complete if t.values is not None]})
    report = _report(record)
    _write_atomic(out / "report.md", report)
    _write_atomic(out / "report.html", report_html(report, f"Tuning {spec.scheme}: {spec.name}", [("Objective per trial on the training draws", out / "convergence.png")]))
    return record


def _nominal(spec: TuneSpec, best: Path) -> Dict[str, Any]:
    """``best`` flown once as ``ftauv run`` flies it (the command, in ``rerun``): its summary
    without the provenance (which names the command), or the failure."""
    argv, kw = spec.rerun(best)
    rec: Dict[str, Any] = {"rerun": "ftauv " + " ".join(argv) + " --out DIR"}
    try:
        summary = dict(_run_once(Scenario.from_file(best), **kw).summary or {})
    except RunError as e:
        return {**rec, "failed": str(e)}
    summary.pop("provenance", None)
    return {**rec, "summary": summary}


def report_html(markdown: str, title: str, figures: Sequence[Tuple[str, Path]]) -> str:
    """``report.html``: the page the crate writes beside its reports (``_native.report_page``:
    the markdown as HTML), ``figures`` (caption, PNG file; a missing file is left out) embedded
    after the text as ``data:`` URIs, so the page stands alone."""
    import base64

    shown = [f"![{c}](data:image/png;base64,{base64.b64encode(p.read_bytes()).decode('ascii')})\n\n*{c}*" for c, p in figures if p.exists()]
    return str(_native.report_page(title, "\n\n".join([markdown, *shown]) + "\n", f"ftauv {_native.GIT}"))


def _write_trials_csv(path: Path, spec: TuneSpec, trials: Sequence[Any]) -> None:
    tmp = path.with_name(path.name + ".partial")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["number", "state", "objective", *[g.path for g in spec.gains], "settled", *[c for c, _, _ in SUMMARY]])
        for t in trials:
            gains = t.user_attrs.get("gains", t.params)
            m = t.user_attrs.get("metrics", {})
            means = m.get("means", {})
            w.writerow(
                [t.number, t.state.name, "" if t.values is None else repr(t.values[0]), *[repr(gains.get(g.path, "")) for g in spec.gains]]
                + [m.get("settled", ""), *["" if means.get(c) is None else repr(means[c]) for c, _, _ in SUMMARY]]
            )
    os.replace(tmp, path)


def _convergence_plot(path: Path, series: Dict[str, Sequence[Tuple[int, float]]]) -> None:
    """Objective per trial (one series: its trials and the best so far; several: each one's best
    so far), into ``path``; nothing without matplotlib (the reports say the plot is optional)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 3.5))
    low = math.inf
    for label, points in series.items():
        xs = [n for n, _ in points]
        ys = [v for _, v in points]
        best = [min(ys[: i + 1]) for i in range(len(ys))]
        low = min(low, *ys)
        if len(series) == 1:
            ax.plot(xs, ys, "o", ms=3, label="trial")
            ax.plot(xs, best, "-", label="best so far")
        else:
            ax.plot(xs, best, "-", label=f"{label}: best so far")
    ax.set_xlabel("trial")
    ax.set_ylabel("objective (training draws)")
    ax.set_yscale("log" if low > 0 else "linear")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120, metadata={"Software": None})
    plt.close(fig)


def _report(r: Dict[str, Any]) -> str:
    h = r["heldout"]
    pd = h["paired_difference"]
    lines = [
        f"# Tuning `{r['scheme']}`: {r['name']}",
        "",
        f"{len(r['trials'])} trials of {r['optimizer']} (seed {r['seed']}) on {r['train']['draws']} training draws "
        f"(seed {r['train']['seed']}); objective: {r['objective']['statistic']} of `{r['objective']['metric']}`"
        + (f" plus weighted means of {', '.join(r['objective']['weights'])}" if r["objective"]["weights"] else "")
        + f"; an empty cell counts {r['objective']['penalty']}.",
        "",
        "| gain | bounds | base | tuned |",
        "|---|---|---|---|",
    ]
    for g in r["gains"]:
        lines.append(
            f"| `{g['path']}` | [{g['low']:g}, {g['high']:g}]{' log' if g['log'] else ''} | {r['base_gains'][g['path']]} | {r['best']['gains'][g['path']]:.6g} |"
        )
    lines += [
        "",
        f"Best trial {r['best']['number']}: objective {r['best']['objective']:.6g} on the training draws.",
        "",
        _theorems_line(r),
        "",
        *_pareto_lines(r),
        f"## Held out: {h['draws']} draws (seed {h['seed']}), none of them a training draw",
        "",
        "| gains | objective | statistic | settled | " + " | ".join(f"{lab}{f' ({u})' if u else ''}" for _, lab, u in SUMMARY) + " |",
        "|---|---|---|---|" + "---|" * len(SUMMARY),
        *[
            f"| {label} | {h[k]['objective']:.6g} | {h[k]['statistic']:.6g} | {h[k]['metrics']['settled']} of {h[k]['metrics']['runs']} | "
            + " | ".join("-" if h[k]["metrics"]["means"][c] is None else f"{h[k]['metrics']['means'][c]:.4g}" for c, _, _ in SUMMARY)
            + " |"
            for k, label in (("tuned", "tuned"), ("base", "base scenario's"))
        ],
        "",
        f"Paired per draw, `{r['objective']['metric']}` tuned minus base: mean {pd['mean']:.4g}, bootstrap 95 % interval "
        f"[{pd['lo']:.4g}, {pd['hi']:.4g}] over {pd['draws']} draws.",
        "",
        _nominal_line(r["best"]["nominal"]),
        "",
        "Convergence: `convergence.png` (with matplotlib); every number above is in `tune.json` and `trials.csv`.",
        "",
        f"Produced by ftauv {r['provenance']['ftauv_git']}, optuna {r['provenance']['optuna']}, from `{r['spec']}` (SHA-256 {r['spec_sha256']}).",
        "",
    ]
    return "\n".join(lines)


def _nominal_line(n: Dict[str, Any]) -> str:
    if "failed" in n:
        return f"`best.toml` flown once, without a draw (`{n['rerun']}`): failed: {n['failed']}."
    tail = n["summary"].get("tail20_mean", {}).get("e_r")
    return f"`best.toml` flown once, without a draw (`{n['rerun']}`, which writes the same summary): tail mean e_r {tail:.6g} m."


def _pareto_lines(r: Dict[str, Any]) -> List[str]:
    if not r["pareto"]:
        return []
    second = r["objective"]["pareto"]
    lines = [
        f"## Pareto front: the objective against the mean `{second}`, on the training draws and held out",
        "",
        f"The trials no other trial beats in both on the training draws; each one also run on the {r['heldout']['draws']} held-out draws "
        "(**dominated** where another member beats it in both there).",
        "",
        f"| trial | objective | {second} | held out: objective | held out: {second} | gains |",
        "|---|---|---|---|---|---|",
    ]
    held = {t["number"]: (t["heldout"]["objective"], t["heldout"]["second"]) for t in r["pareto"]}
    for t in r["pareto"]:
        a, b = held[t["number"]]
        beaten = any(c <= a and d <= b and (c, d) != (a, b) for c, d in held.values())
        gains = ", ".join(f"{k.rsplit('.', 1)[1]} {v:.4g}" for k, v in t["gains"].items())
        lines.append(f"| {t['number']} | {t['objective']:.4g} | {t['second']:.4g} | {a:.4g} | {b:.4g}{' **dominated**' if beaten else ''} | {gains} |")
    return lines + [""]


def _theorems_line(r: Dict[str, Any]) -> str:
    short = r["best"].get("theorem_shortfalls")
    if short is None:
        return "The theorems bound no gain of this scheme."
    mode = "kept inside" if r["theorems"] == "keep" else "free to leave"
    if not short:
        return f"Theorems 1, 2 and 4 (gains {mode} their bounds): the tuned gains satisfy them."
    below = ", ".join(f"{x['gain']} = {x['value']:.4g} below {x['bound']:.4g} ({x['theorem']})" for x in short)
    return f"Theorems 1, 2 and 4 (gains {mode} their bounds): the tuned gains do not satisfy them: {below}."


def engine_arguments(ap: argparse.ArgumentParser) -> None:
    """The command lines' options of where the sweeps run (:func:`engine_of`)."""
    ap.add_argument("--threads", type=int, default=None, help="Rust threads per sweep (default: one per core)")
    ap.add_argument(
        "--dask",
        metavar="ADDRESS",
        default=None,
        help="shard every sweep on a Dask cluster: a scheduler's address (tcp://host:8786), or 'local' for a local cluster of one single-threaded worker per core",
    )
    ap.add_argument("--shards", type=int, default=None, help="with --dask: parts per sweep (default: min(draws, 16))")


@contextlib.contextmanager
def engine_of(a: argparse.Namespace) -> Iterator[Engine]:
    """The :class:`Engine` of the parsed options (a Dask client closed on leaving)."""
    if a.dask is None:
        if a.shards is not None:
            raise TuneError("--shards goes with --dask (a local sweep runs on threads)")
        yield Engine(threads=a.threads)
        return
    try:
        import importlib

        distributed: Any = importlib.import_module("distributed")  # untyped: held as Any
    except ImportError:
        raise TuneError("--dask needs dask's distributed: pip install 'dask[distributed]'") from None
    if a.dask == "local":
        cluster = distributed.LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True)
        client = distributed.Client(cluster)
    else:
        cluster, client = None, distributed.Client(a.dask)
    try:
        yield Engine(executor=client.get_executor(), shards=a.shards, worker_threads=a.threads or 1)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def command(
    ap: argparse.ArgumentParser, argv: Optional[Sequence[str]], go: Callable[[argparse.Namespace, Engine], Dict[str, Any]], interrupted: str
) -> Tuple[int, Optional[Dict[str, Any]], argparse.Namespace]:
    """A command line's run: ``--spec``, ``--out``, ``--resume`` and the engine's options added
    to ``ap``, ``go(args, engine)`` called; the exit code (0; 2 for a spec, a directory or a
    sweep the toolkit refuses, naming the cause; 130 for Ctrl-C, with ``interrupted``), the
    result and the arguments."""
    ap.add_argument("--spec", required=True, help="the spec (TOML)")
    ap.add_argument("--out", required=True, help="the output directory (must be empty unless --resume)")
    ap.add_argument("--resume", action="store_true", help="continue the run in --out (same spec)")
    engine_arguments(ap)
    a = ap.parse_args(argv)
    try:
        with engine_of(a) as engine:
            return 0, go(a, engine), a
    except (TuneError, ValueError) as e:  # ValueError: a sweep or a scenario refused by the toolkit
        print(f"error: {e}", file=sys.stderr)
        return 2, None, a
    except KeyboardInterrupt:
        print(f"interrupted: {interrupted}; continue with --resume", file=sys.stderr)
        return 130, None, a


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ftauv.tune", description="Tune a scheme's gains over Monte Carlo draws (module text).")
    code, r, a = command(ap, argv, lambda a, e: tune(a.spec, a.out, resume=a.resume, engine=e), "the finished trials are kept")
    if r is not None:
        print(f"best trial {r['best']['number']}: objective {r['best']['objective']:.6g}; wrote {a.out}/tune.json, best.toml, report.md, report.html")
    return code


if __name__ == "__main__":
    sys.exit(main())
