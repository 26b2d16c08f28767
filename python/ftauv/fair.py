"""A fair comparison: every scheme tuned with the same budget on the same training draws, then
all of them judged together on held-out draws, beside the paper's gains.

``python -m ftauv.fair --spec tunes/paper-fair.toml --out results/fair-paper`` or
``ftauv.fair.fair(spec, out)``.  A fair spec is a tuning spec (:mod:`ftauv.tune`) whose shared
fields (base sweep, optimizer, trials, seed, draws, objective, constraint) hold for every scheme,
and whose ``[schemes.NAME]`` tables give each scheme's own free gains (``gains``), fixed gains
(``fixed``) and ``theorems`` switch; ``[analysis]`` names the scheme and the baseline of the
paper's two claims (default: the base sweep's, else ``ft-output`` against ``backstepping``).
Field by field: ``docs/src/guides/tuning.md``.

1. **Equal budgets**: each scheme is tuned by :func:`ftauv.tune.tune` into ``out/tuned/NAME/``
   with the same optimizer, trials, seed, training draws and objective, which the spec's shape
   guarantees (there is one of each).
2. **Held out, together**: two sweeps of every scheme on the same held-out draws (the tunings'
   held-out seed, so no draw is a training draw) with ``ftauv sweep``'s paired statistics:
   ``out/heldout/base/`` on the base scenario's gains and ``out/heldout/tuned/`` on one scenario
   holding every scheme's tuned gains (``best.toml``).  A scheme's tuned gains must not be read
   by another scheme of the comparison (``ft-output`` and ``ft-state`` share ``finite-time``), or
   one scenario could not hold both: such a spec is refused.
3. **The paper's claims** ("settles sooner", "smaller tail error": the share of held-out draws
   where each holds, Wilson 95 % intervals) and the paired difference of the tail error with its
   bootstrap interval, with the base (paper's) gains and with every scheme tuned; the tail
   error's paired difference for every pair of schemes; per scheme, tuned minus base paired per
   draw.

Outputs: ``fair.json`` (everything the report shows, and what produced it), ``best.toml``,
``report.md``, ``report.html`` and ``convergence.png`` (each scheme's best objective so far).
An interrupted run resumes with ``--resume`` (each tuning and each sweep where it stopped);
``fair.json`` is written last, so a directory without it holds no finished comparison.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from . import _native
from ._sweep import load as _load_sweep
from .tune import (
    SECTIONS,
    SETTLE,
    SUMMARY,
    Engine,
    TuneError,
    TuneSpec,
    _convergence_plot,
    _paired,
    _run_sweep,
    _toml_load,
    _write_atomic,
    claim,
    command,
    metrics_of,
    report_html,
    tune,
)

#: The gain sections (``scheme.<section>.*``) each built-in scheme reads; a scheme not listed
#: is taken to read every section.
READS = {
    "ft-output": {"finite-time"},
    "ft-state": {"finite-time"},
    "ft-state-differentiated": {"finite-time"},
    "backstepping": {"backstepping"},
    "ft-observer-backstepping": {"finite-time", "backstepping"},
    "passive-observer-ft": {"finite-time", "backstepping"},
    "pid": {"pid"},
}
#: A ``[schemes.NAME]`` table's fields.
SCHEME_FIELDS = ("gains", "fixed", "theorems")
TAIL = "tail20_mean.e_r"


@dataclass
class FairSpec:
    """A fair spec, checked: one :class:`ftauv.tune.TuneSpec` per scheme, in the spec's order."""

    path: Path
    name: str
    specs: Dict[str, TuneSpec]
    claims: Optional[Dict[str, str]]
    bootstrap: Optional[int]
    sha256: str

    @staticmethod
    def load(path: Any) -> "FairSpec":
        p = Path(path)
        d = _toml_load(p)
        raw = p.read_bytes()
        for k in ("gains", "fixed", "theorems", "scheme"):
            if k in d:
                raise TuneError(f"{p}: `{k}` belongs in each [schemes.NAME] table of a fair spec (one per scheme), not at the top")
        table = d.pop("schemes", None)
        if not isinstance(table, dict) or len(table) < 2:
            raise TuneError(f"{p}: a fair spec needs [schemes.NAME] tables for at least two schemes")
        analysis = dict(d.pop("analysis", {}))
        unknown = set(analysis) - {"claims_scheme", "claims_baseline", "bootstrap"}
        if unknown:
            raise TuneError(f"{p}: analysis has unknown fields {sorted(unknown)} (claims_scheme, claims_baseline, bootstrap)")
        name = str(d.get("name", p.stem))
        specs: Dict[str, TuneSpec] = {}
        for key, own in table.items():
            if not isinstance(own, dict):
                raise TuneError(f"{p}: schemes.{key} must be a table of {', '.join(SCHEME_FIELDS)}")
            extra = set(own) - set(SCHEME_FIELDS)
            if extra:
                raise TuneError(f"{p}: schemes.{key} has unknown fields {sorted(extra)} ({', '.join(SCHEME_FIELDS)})")
            fields = {**d, **own, "scheme": key, "name": f"{name}-{key}"}
            try:
                specs[key] = TuneSpec.from_dict(p, fields, raw + b"\0" + key.encode())
            except TuneError as e:
                raise TuneError(f"{e} (in schemes.{key})") from None
        for a, sa in specs.items():
            sets = {path.split(".")[1] for path in [*sa.fixed, *(g.path for g in sa.gains)]}
            for b in specs:
                shared = sets & READS.get(b, set(SECTIONS)) if b != a else set()
                if shared:
                    raise TuneError(
                        f"{p}: schemes.{a} sets {', '.join(sorted(shared))} gains, which {b} also reads: one scenario cannot hold both "
                        "tunings; compare them in two fair specs"
                    )
        first = next(iter(specs.values()))
        base = dict(first.base_sweep.get("analysis", {}))
        cs = str(analysis.get("claims_scheme", base.get("claims_scheme", "ft-output")))
        cb = str(analysis.get("claims_baseline", base.get("claims_baseline", "backstepping")))
        for f, v in (("claims_scheme", cs), ("claims_baseline", cb)):
            if f in analysis and v not in specs:
                raise TuneError(f"{p}: analysis.{f} = {v!r} is not one of the schemes ({', '.join(specs)})")
        claims = {"claims_scheme": cs, "claims_baseline": cb} if cs in specs and cb in specs and cs != cb else None
        boot = analysis.get("bootstrap", base.get("bootstrap"))
        return FairSpec(
            path=p.resolve(),
            name=name,
            specs=specs,
            claims=claims,
            bootstrap=None if boot is None else int(boot),
            sha256=hashlib.sha256(raw + first.sweep.read_bytes()).hexdigest(),
        )

    @property
    def first(self) -> TuneSpec:
        return next(iter(self.specs.values()))

    def analysis(self) -> Dict[str, Any]:
        a: Dict[str, Any] = dict(self.claims or {})
        if self.bootstrap is not None:
            a["bootstrap"] = self.bootstrap
        return a


def _at_edge(spec: TuneSpec, params: Dict[str, float], within: float = 0.01) -> List[str]:
    """The free gains whose searched value lies within ``within`` of the box's width from an
    end (the box, not the objective, may have stopped them)."""
    out = []
    for g in spec.gains:
        x = params[g.path]
        lo, hi, v = (math.log(g.low), math.log(g.high), math.log(x)) if g.log else (g.low, g.high, x)
        if min(v - lo, hi - v) <= within * (hi - lo):
            out.append(g.path)
    return out


def _rows_of(rows: Sequence[Dict[str, str]], scheme: str) -> List[Dict[str, str]]:
    return [r for r in rows if r["scheme"] == scheme]


def _summary(spec: TuneSpec, rows: Sequence[Dict[str, str]], agg: Dict[str, Any]) -> Dict[str, Any]:
    """One scheme's held-out rows: its objective (and terms), the means of ``SUMMARY``'s columns
    over the draws that have them, and its settled share from the sweep's aggregate."""
    s = next(x for x in agg["schemes"] if x["scheme"] == spec.scheme)
    return {
        "objective": spec.objective.evaluate(rows),
        "means": metrics_of(rows)["means"],
        "settled": s["settled"],
        "failed": s["failed"],
    }


def _claims_pair(agg: Dict[str, Any], claims: Optional[Dict[str, str]]) -> List[Dict[str, Any]]:
    """The aggregate's paired differences of the claims' scheme minus baseline (tail error and
    settle time)."""
    if not claims:
        return []
    a, b = claims["claims_scheme"], claims["claims_baseline"]
    return [p for p in agg["paired"] if p["a"] == a and p["b"] == b and p["metric"] in (TAIL, SETTLE)]


def fair(spec_path: Any, out: Any, resume: bool = False, threads: Optional[int] = None, engine: Optional[Engine] = None) -> Dict[str, Any]:
    """Run the fair comparison of ``spec_path`` into ``out`` (module text) and return
    ``fair.json``'s content; the sweeps run on ``threads`` Rust threads, or as ``engine`` says
    (:class:`ftauv.tune.Engine`)."""
    spec = spec_path if isinstance(spec_path, FairSpec) else FairSpec.load(spec_path)
    engine = engine or Engine(threads=threads)
    out = Path(out)
    claim(out, "fair.sha256", spec.sha256, resume, "comparison")
    (out / "fair.json").unlink(missing_ok=True)  # written again at the end
    tunings: Dict[str, Dict[str, Any]] = {}
    for key, ts in spec.specs.items():
        where = out / "tuned" / key
        print(f"tuning {key}: {ts.trials} trials of {ts.train_draws} draws into {where}", file=sys.stderr, flush=True)
        tunings[key] = tune(ts, where, resume=where.exists() and any(where.iterdir()), engine=engine)
    first = spec.first
    schemes = list(spec.specs)
    tuned = first.base_scenario()
    for key, ts in spec.specs.items():
        own = ts.scenario_with(tunings[key]["best"]["gains"])
        for path in [*ts.fixed, *(g.path for g in ts.gains)]:
            tuned[path] = own[path]
    tuned.save(out / "best.toml")
    base = first.base_scenario()
    rows: Dict[str, List[Dict[str, str]]] = {}
    aggs: Dict[str, Dict[str, Any]] = {}
    for which, scenario in (("base", base), ("tuned", tuned)):
        where = out / "heldout" / which
        fields = first.sweep_spec(first.heldout_draws, first.heldout_seed, f"{spec.name}-{which}", schemes=schemes, analysis=spec.analysis())
        print(f"held out, {which} gains: {first.heldout_draws} draws of {len(schemes)} schemes into {where}", file=sys.stderr, flush=True)
        rows[which] = _run_sweep(where, scenario, fields, engine)
        aggs[which] = _load_sweep(where / "sweep").aggregate or {}
    per_scheme: Dict[str, Any] = {}
    for key, ts in spec.specs.items():
        p, t = _rows_of(rows["base"], key), _rows_of(rows["tuned"], key)
        if [r["draw"] for r in p] != [r["draw"] for r in t]:
            raise TuneError(f"{out}/heldout: the two held-out sweeps do not hold the same draws of {key}")
        col = ts.objective.metric
        per_scheme[key] = {
            "tuning": f"tuned/{key}",
            "theorems": ts.theorems,
            "free": [{"path": g.path, "low": g.low, "high": g.high, "log": g.log} for g in ts.gains],
            "fixed": dict(ts.fixed),
            "base_gains": tunings[key]["base_gains"],
            "tuned_gains": tunings[key]["best"]["gains"],
            # as searched (a ratio to its theorem's bound with theorems = "keep"), and the free
            # gains the optimizer left within 1 % of an end of its box (log scale where searched so)
            "tuned_params": tunings[key]["best"]["params"],
            "at_box_edge": _at_edge(ts, tunings[key]["best"]["params"]),
            "best_trial": tunings[key]["best"]["number"],
            # trial 0 is the base gains, clipped into the bounds
            "training_objective": {"trial0": tunings[key]["trials"][0]["objective"], "tuned": tunings[key]["best"]["objective"]},
            "theorem_shortfalls": tunings[key]["best"]["theorem_shortfalls"],
            "heldout": {"base": _summary(ts, p, aggs["base"]), "tuned": _summary(ts, t, aggs["tuned"])},
            "tuned_minus_base": {"metric": col, **_paired(ts.objective.column(t, col), ts.objective.column(p, col), ts.seed)},
        }
    record = {
        "name": spec.name,
        "spec": str(spec.path),
        "spec_sha256": spec.sha256,
        "schemes": schemes,
        "budget": {
            "optimizer": first.optimizer,
            "trials": first.trials,
            "seed": first.seed,
            "train": {"draws": first.train_draws, "seed": first.train_seed},
        },
        "objective": {
            "metric": first.objective.metric,
            "statistic": first.objective.statistic,
            "penalty": first.objective.penalty,
            "weights": first.objective.weights,
            "constraint": first.objective.constraint,
        },
        "heldout": {"draws": first.heldout_draws, "seed": first.heldout_seed, "sweeps": {"base": "heldout/base/sweep", "tuned": "heldout/tuned/sweep"}},
        "per_scheme": per_scheme,
        "claims": {which: aggs[which].get("claims", []) for which in ("base", "tuned")},
        "claims_paired": {which: _claims_pair(aggs[which], spec.claims) for which in ("base", "tuned")},
        "claims_pair": spec.claims,
        "paired": {which: [p for p in aggs[which].get("paired", []) if p["metric"] == TAIL] for which in ("base", "tuned")},
        "provenance": {"ftauv_git": _native.GIT, **{k: v for k, v in tunings[schemes[0]]["provenance"].items() if k != "ftauv_git"}},
    }
    _convergence_plot(
        out / "convergence.png",
        {k: [(t["number"], float(t["objective"])) for t in tunings[k]["trials"] if t["state"] == "COMPLETE"] for k in schemes},
    )
    report = _report(record)
    _write_atomic(out / "report.md", report)
    _write_atomic(out / "report.html", report_html(report, f"Fair comparison: {spec.name}", [("Best objective so far per scheme (training draws)", out / "convergence.png")]))
    _write_atomic(out / "fair.json", json.dumps(record, indent=2) + "\n")
    return record


def _g(x: Optional[float]) -> str:
    return "-" if x is None else f"{x:.4g}"


def _share(s: Dict[str, Any]) -> str:
    iv = s.get("interval")
    return f"{100 * s['share']:.1f} % [{100 * iv[0]:.1f}, {100 * iv[1]:.1f}]" if iv else f"{100 * s['share']:.1f} %"


def _estimate(e: Optional[Dict[str, Any]]) -> str:
    if not e:
        return "-"
    iv = e.get("interval")
    return f"{e['value']:.4g} [{iv[0]:.4g}, {iv[1]:.4g}]" if iv else f"{e['value']:.4g}"


def _report(r: Dict[str, Any]) -> str:
    b, h, o = r["budget"], r["heldout"], r["objective"]
    lines = [
        f"# Fair comparison: {r['name']}",
        "",
        f"Every scheme ({', '.join(r['schemes'])}) tuned by {b['optimizer']} (seed {b['seed']}) with {b['trials']} trials on the "
        f"same {b['train']['draws']} training draws (seed {b['train']['seed']}), trial 0 its base gains; objective: "
        f"{o['statistic']} of `{o['metric']}`" + (f" plus weighted means of {', '.join(o['weights'])}" if o["weights"] else "") + "; "
        f"judged on {h['draws']} held-out draws (seed {h['seed']}), none of them a training draw.",
        "",
        "## Gains",
        "",
        "Base: the base scenario's gains (Table I and II of the paper for its schemes, the toolkit's defaults for the others). "
        "Searched: the tuned value as the optimizer saw it, a ratio to the gain's theorem bound where the theorems are kept; "
        "**edge**: within 1 % of an end of its box, which may have stopped it.",
        "",
        "| scheme | gain | bounds | base | tuned | searched |",
        "|---|---|---|---|---|---|",
    ]
    for k, s in r["per_scheme"].items():
        for g in s["free"]:
            base = s["base_gains"][g["path"]]
            edge = " **edge**" if g["path"] in s["at_box_edge"] else ""
            lines.append(
                f"| {k} | `{g['path']}` | [{g['low']:g}, {g['high']:g}]{' log' if g['log'] else ''} | {base} | "
                f"{s['tuned_gains'][g['path']]:.6g} | {s['tuned_params'][g['path']]:.4g}{edge} |"
            )
    lines += ["", "Theorems 1, 2 and 4 (`ftauv gains`) for the tuned gains:", ""]
    for k, s in r["per_scheme"].items():
        short = s["theorem_shortfalls"]
        if short is None:
            continue
        mode = "kept inside their bounds" if s["theorems"] == "keep" else "free to leave them"
        what = "satisfied" if not short else "not satisfied: " + ", ".join(f"{x['gain']} = {x['value']:.4g} below {x['bound']:.4g}" for x in short)
        lines.append(f"- {k} ({mode}): {what}.")
    lines += [
        "",
        f"## Held out: {h['draws']} draws of every scheme, with the base gains and tuned",
        "",
        "| scheme | gains | objective | settled | " + " | ".join(f"{lab}{f' ({u})' if u else ''}" for _, lab, u in SUMMARY) + " |",
        "|---|---|---|---|" + "---|" * len(SUMMARY),
    ]
    for k, s in r["per_scheme"].items():
        for which in ("base", "tuned"):
            x = s["heldout"][which]
            lines.append(
                f"| {k} | {which} | {x['objective']['objective']:.4g} | {_share(x['settled'])} | " + " | ".join(_g(x["means"][c]) for c, _, _ in SUMMARY) + " |"
            )
    lines += ["", "Tuned minus base, paired per held-out draw (mean, bootstrap 95 % interval):", ""]
    for k, s in r["per_scheme"].items():
        d = s["tuned_minus_base"]
        lines.append(f"- {k}: `{d['metric']}` {d['mean']:.4g} [{d['lo']:.4g}, {d['hi']:.4g}] over {d['draws']} draws.")
    lines += ["", "## The paper's claims on the held-out draws", ""]
    pair = r["claims_pair"]
    if not pair:
        lines += ["The comparison does not hold both the claims' scheme and baseline.", ""]
    else:
        lines += ["| claim | base (paper's) gains | every scheme tuned |", "|---|---|---|"]
        for cp, ct in zip(r["claims"]["base"], r["claims"]["tuned"]):
            lines.append(f"| {cp['claim']} | {_share(cp['holds'])} | {_share(ct['holds'])} |")
        lines += [
            "",
            f"Paired per draw, {pair['claims_scheme']} minus {pair['claims_baseline']} (mean, bootstrap 95 % interval; the draws where both have it):",
            "",
            "| metric | base (paper's) gains | every scheme tuned |",
            "|---|---|---|",
        ]
        for pp, pt in zip(r["claims_paired"]["base"], r["claims_paired"]["tuned"]):
            lines.append(f"| `{pp['metric']}` | {_estimate(pp['mean'])} ({pp['n']} draws) | {_estimate(pt['mean'])} ({pt['n']} draws) |")
        lines.append("")
    lines += [
        f"## Every pair, `{TAIL}` (the mean of a - b per held-out draw, bootstrap 95 % interval; share of draws where a is lower)",
        "",
        "| a | b | base gains | every scheme tuned |",
        "|---|---|---|---|",
    ]
    for pp, pt in zip(r["paired"]["base"], r["paired"]["tuned"]):
        lines.append(f"| {pp['a']} | {pp['b']} | {_estimate(pp['mean'])}; {_share(pp['a_smaller'])} | {_estimate(pt['mean'])}; {_share(pt['a_smaller'])} |")
    lines += [
        "",
        "Convergence: `convergence.png`; each tuning's trials: `tuned/NAME/report.md`; the held-out sweeps: "
        "`heldout/base/sweep/`, `heldout/tuned/sweep/` (their `report.md` and `aggregate.json`); every number above is in "
        "`fair.json`; `best.toml` holds every scheme's tuned gains (`ftauv run --scenario best.toml --scheme NAME`).",
        "",
        f"Produced by ftauv {r['provenance']['ftauv_git']}, optuna {r['provenance'].get('optuna')}, from `{r['spec']}` (SHA-256 {r['spec_sha256']}).",
        "",
    ]
    return "\n".join(lines)


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m ftauv.fair", description="Tune every scheme with one budget and compare them on held-out draws (module text)."
    )
    code, r, a = command(ap, argv, lambda a, e: fair(a.spec, a.out, resume=a.resume, engine=e), "the finished trials and sweeps are kept")
    if r is not None:
        for c in r["claims"]["tuned"]:
            print(f"tuned: {c['claim']}: {_share(c['holds'])}")
        print(f"wrote {a.out}/fair.json, best.toml, report.md, report.html")
    return code


__all__ = ["FairSpec", "fair", "main", "READS"]

if __name__ == "__main__":
    sys.exit(main())
