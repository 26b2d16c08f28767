#!/usr/bin/env python3
"""How long a tuning run takes against what the sweep engine's throughput predicts (issue 29
item 8), each beside the plain C plant-only reference measured in the same sitting.

    .venv/bin/python scripts/tune-speed.py [--trials 200] [--draws 64] [--spec tunes/paper-ft-output.toml] [--out DIR]

1. The C reference (``benches/c_reference/fossen_rk4.c``, ``gcc -O2``): the seconds of 1e5 plant
   steps, what one 100 s run of the plant alone costs.
2. The sweep engine: one sweep of the tuning's base sweep, its scheme alone, ``--draws`` draws
   on every core, timed ``--repeats`` times alternated with the C reference (median), with the
   tuning's gains as in trial 0.
3. The prediction: ``trials + 2`` such sweeps (the trials, then the best and the base gains on the
   held-out draws, of the same size here), nothing else.
4. The tuning itself (``python -m ftauv.tune`` of ``--spec`` with ``trials`` and both draw counts
   set to the arguments), timed whole.

Prints a table and writes ``speed.json`` into ``--out`` (default a fresh ``results/tune-speed``)
with the machine, the build and every time. The per-run cost is also given per core, as a ratio
to the C reference's 1e5 steps (these machines' speed drifts 2-4x between days; ratios measured
in one sitting do not).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STEPS = 100_000


def c_reference(work: Path) -> Path:
    exe = work / "fossen_rk4"
    subprocess.run(["gcc", "-O2", "-o", str(exe), str(REPO / "benches/c_reference/fossen_rk4.c"), "-lm"], check=True)
    return exe


def c_seconds(exe: Path) -> float:
    out = subprocess.run([str(exe), str(STEPS), "1"], check=True, capture_output=True, text=True).stdout
    m = re.search(r"step of \(24\)-\(25\): ([0-9.eE+-]+) ns", out)
    if not m:
        raise SystemExit(f"the C reference printed {out!r}")
    return float(m.group(1)) * 1e-9 * STEPS


def main() -> int:
    import tomli_w

    from ftauv import _native
    from ftauv import tune as ft

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spec", default=str(REPO / "tunes/paper-ft-output.toml"))
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--draws", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default=str(REPO / "results/tune-speed"))
    a = ap.parse_args()
    out = Path(a.out)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    base = ft.TuneSpec.load(a.spec)
    fields = ft._toml_load(Path(a.spec))
    fields.update(sweep=str(base.sweep), trials=a.trials, draws={"train": a.draws, "heldout": a.draws, "train_seed": base.train_seed, "heldout_seed": base.heldout_seed})
    spec_path = out / "spec.toml"
    spec_path.write_text(tomli_w.dumps(fields))
    spec = ft.TuneSpec.load(spec_path)
    cores = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        exe = c_reference(work)
        c_times, sweep_times = [], []
        first = spec.scenario_with({})
        for i in range(a.repeats):
            c_times.append(c_seconds(exe))
            t0 = time.perf_counter()
            ft._run_sweep(work / f"s{i}", first, spec.sweep_spec(a.draws, spec.train_seed, f"speed-{i}"), ft.Engine())
            sweep_times.append(time.perf_counter() - t0)
    c = statistics.median(c_times)
    one = statistics.median(sweep_times)
    predicted = (a.trials + 2) * one
    t0 = time.perf_counter()
    ft.tune(spec, out / "tuning")
    actual = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        c_after = c_seconds(c_reference(Path(tmp)))
    runs = (a.trials + 2) * a.draws
    record = {
        "what": "a tuning run (trials x draws paper-length runs, then the best and the base gains on as many held-out draws) against the prediction (trials + 2) x one sweep of the same draws, beside the C plant-only reference (1e5 steps)",
        "spec": str(Path(a.spec).resolve()),
        "trials": a.trials,
        "draws": a.draws,
        "runs": runs,
        "cores": cores,
        "machine": platform.processor() or platform.machine(),
        "ftauv_git": _native.GIT,
        "c_reference_s": {"before": c_times, "after": c_after},
        "one_sweep_s": sweep_times,
        "predicted_s": predicted,
        "actual_s": actual,
        "actual_over_predicted": actual / predicted,
        "run_per_core_over_c": one * cores / a.draws / c,
        "tuning_run_per_core_over_c": actual * cores / runs / c,
        "command": " ".join([sys.executable, *sys.argv]),
    }
    (out / "speed.json").write_text(json.dumps(record, indent=2) + "\n")
    print(f"C reference, 1e5 plant steps: {c * 1e3:.2f} ms (median of {len(c_times)}; {c_after * 1e3:.2f} ms after the tuning)")
    print(f"one sweep of {a.draws} draws on {cores} cores: {one:.2f} s (median of {len(sweep_times)}): {one * cores / a.draws / c:.1f}x the C reference per run and core")
    print(f"prediction, {a.trials} + 2 sweeps: {predicted:.0f} s for {runs} runs")
    print(f"the tuning run: {actual:.0f} s ({actual / predicted:.3f} of the prediction; {actual * cores / runs / c:.1f}x the C reference per run and core)")
    print(f"wrote {out / 'speed.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
