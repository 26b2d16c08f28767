"""`ftauv.fair`: every scheme tuned with one budget on the same training draws, then judged
together on held-out draws; the comparison's numbers are the tunings' and the sweeps' own."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

import ftauv
from conftest import small_sweep
from ftauv import fair as ff
from ftauv import tune as ft

SWEEP = small_sweep("tiny", '"ft-output"', draws=4, seed=1, duration_s=8.0)

FAIR = """name = "tiny-fair"
sweep = "sweep.toml"
trials = 3
optimizer = "cmaes"
seed = 3
[draws]
train = 4
heldout = 5
[objective]
metric = "tail20_mean.e_r"
statistic = "mean"
[schemes.ft-output.gains]
"finite-time.k2" = { low = 60.0, high = 400.0, log = true }
"finite-time.l1" = { low = 1.0, high = 10.0, log = true }
[schemes.backstepping.gains]
"backstepping.k1" = { low = 1.0, high = 6.0, log = true }
"backstepping.k3" = { low = 5.0, high = 40.0, log = true }
"""


def spec(tmp: Path, text: str = FAIR) -> Path:
    (tmp / "sweep.toml").write_text(SWEEP)
    p = tmp / "fair.toml"
    p.write_text(text)
    return p


def rows(path: Path) -> list:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fair")
    out = tmp / "out"
    return tmp, out, ff.fair(spec(tmp), out)


def test_every_scheme_gets_the_same_budget_and_training_draws(done):
    tmp, out, r = done
    assert r["schemes"] == ["ft-output", "backstepping"]
    for k in r["schemes"]:
        t = json.loads((out / "tuned" / k / "tune.json").read_text())
        assert t["scheme"] == k and t["optimizer"] == "cmaes" and t["seed"] == 3
        assert len([x for x in t["trials"] if x["state"] == "COMPLETE"]) == 3
        assert t["train"] == {"draws": 4, "seed": 1}
        # every trial of every scheme ran the same draws
        for x in t["trials"]:
            rs = rows(out / "tuned" / k / "trials" / f"{x['number']:04d}" / "sweep" / "runs.csv")
            assert [(int(y["draw"]), y["seed"]) for y in rs] == [(i, s) for i, s in zip(range(4), [y["seed"] for y in rs])]
        assert t["heldout"]["seed"] == r["heldout"]["seed"] == 2
    seeds = {k: [y["seed"] for y in rows(out / "tuned" / k / "trials" / "0000" / "sweep" / "runs.csv")] for k in r["schemes"]}
    assert seeds["ft-output"] == seeds["backstepping"]


def test_the_held_out_comparison_reruns_each_tunings_held_out_rows(done):
    # the held-out sweep of every scheme together gives, per scheme, the very rows of that
    # scheme's own held-out runs (tuned and base gains): the draws and the gains are the same
    tmp, out, r = done
    for which in ("tuned", "base"):
        together = rows(out / "heldout" / which / "sweep" / "runs.csv")
        for k in r["schemes"]:
            mine = [x for x in together if x["scheme"] == k]
            alone = rows(out / "tuned" / k / "heldout" / which / "sweep" / "runs.csv")
            assert len(mine) == 5
            assert [{c: v for c, v in x.items()} for x in mine] == alone


def test_the_claims_are_recomputed_from_the_held_out_rows(done):
    tmp, out, r = done
    assert r["claims_pair"] == {"claims_scheme": "ft-output", "claims_baseline": "backstepping"}
    for which in ("base", "tuned"):
        rs = rows(out / "heldout" / which / "sweep" / "runs.csv")
        a = {x["draw"]: float(x["tail20_mean.e_r"]) for x in rs if x["scheme"] == "ft-output"}
        b = {x["draw"]: float(x["tail20_mean.e_r"]) for x in rs if x["scheme"] == "backstepping"}
        k = sum(a[d] < b[d] for d in a)
        tail = next(c for c in r["claims"][which] if "tail error" in c["claim"])
        assert (tail["holds"]["k"], tail["holds"]["n"]) == (k, 5)
        paired = next(p for p in r["claims_paired"][which] if p["metric"] == "tail20_mean.e_r")
        assert paired["mean"]["value"] == pytest.approx(sum(a[d] - b[d] for d in a) / 5, rel=1e-12)
    # the tuned-minus-base difference per scheme, and the held-out objective
    for k in r["schemes"]:
        s = r["per_scheme"][k]
        p = [float(x["tail20_mean.e_r"]) for x in rows(out / "heldout" / "base" / "sweep" / "runs.csv") if x["scheme"] == k]
        t = [float(x["tail20_mean.e_r"]) for x in rows(out / "heldout" / "tuned" / "sweep" / "runs.csv") if x["scheme"] == k]
        assert s["tuned_minus_base"]["mean"] == pytest.approx(sum(t) / 5 - sum(p) / 5, rel=1e-9, abs=1e-15)
        assert s["heldout"]["tuned"]["objective"]["objective"] == pytest.approx(sum(t) / 5, rel=1e-12)


def test_best_toml_holds_every_schemes_tuned_gains_and_reruns(done):
    tmp, out, r = done
    best = ftauv.Scenario.from_file(out / "best.toml")
    for k in r["schemes"]:
        for path, v in r["per_scheme"][k]["tuned_gains"].items():
            got = best[path]
            assert (got == v) if not isinstance(got, list) else all(g == v for g in got)
    html = (out / "report.html").read_text()
    md = (out / "report.md").read_text()
    assert html.startswith("<!DOCTYPE html>") and "data:image/png;base64," in html
    for line in md.splitlines():
        if line.startswith("| ft-output | tuned |"):
            assert line.split("|")[3].strip() in html  # the objective's cell
    assert "## The paper's claims" in md


def test_a_finished_comparison_resumes_to_the_same_numbers_and_refuses_another_spec(done, tmp_path):
    tmp, out, r = done
    again = ff.fair(spec(tmp), out, resume=True)
    assert again["per_scheme"] == r["per_scheme"] and again["claims"] == r["claims"]
    with pytest.raises(ft.TuneError, match="not empty"):
        ff.fair(spec(tmp), out)
    other = tmp_path / "other.toml"
    (tmp_path / "sweep.toml").write_text(SWEEP)
    other.write_text(FAIR.replace("trials = 3", "trials = 4"))
    with pytest.raises(ft.TuneError, match="not a comparison of this spec"):
        ff.fair(other, out, resume=True)


@pytest.mark.parametrize(
    "change, message",
    [
        (("[schemes.backstepping.gains]", '[schemes.ft-state.gains]\n"finite-time.k3" = { low = 1.0, high = 9.0 }\n"finite-time.k4" = { low = 10.0, high = 90.0 }\n[schemes.backstepping.gains]'), "also reads"),
        (("[objective]", '[gains]\n"finite-time.k1" = { low = 1.0, high = 9.0 }\n[objective]'), "belongs in each"),
        (('"backstepping.k1"', '"backstepping.kk"'), "no field"),
        (("[schemes.backstepping.gains]", "[schemes.backstepping]\ntheorems = \"keep\"\n[schemes.backstepping.gains]"), "theorems"),
        (("[draws]", "[analysis]\nclaims_scheme = \"pid\"\n[draws]"), "not one of the schemes"),
    ],
)
def test_bad_fair_specs_are_refused_naming_the_cause(tmp_path, change, message):
    p = spec(tmp_path, FAIR.replace(*change))
    with pytest.raises(ft.TuneError, match=message):
        ff.FairSpec.load(p)


def test_one_scheme_is_not_a_comparison_and_the_cli_exits_2(tmp_path):
    p = spec(tmp_path, FAIR.split("[schemes.backstepping.gains]")[0])
    with pytest.raises(ft.TuneError, match="at least two"):
        ff.FairSpec.load(p)
    run = subprocess.run([sys.executable, "-m", "ftauv.fair", "--spec", str(p), "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert run.returncode == 2 and "at least two schemes" in run.stderr
    assert not (tmp_path / "o").exists()


def test_best_toml_flies_each_scheme_as_its_own_tuning_recorded(done, tmp_path):
    # the comparison's best.toml holds every tuned scheme: `ftauv run --scheme NAME` on it gives
    # the summary that scheme's own tuning recorded for its best.toml
    from conftest import cli

    tmp, out, r = done
    for k in r["schemes"]:
        nominal = json.loads((out / "tuned" / k / "tune.json").read_text())["best"]["nominal"]
        cli("run", "--scenario", str(out / "best.toml"), "--scheme", k, "--plant", "analytic", "--out", str(tmp_path / k))
        written = json.loads((tmp_path / k / "summary.json").read_text())
        written.pop("provenance")
        assert written == nominal["summary"]


def test_the_presets_load(tmp_path):
    # every preset in tunes/ is a tuning spec or a fair spec the toolkit accepts, on a sweep spec
    # of sweeps/ that `ftauv sweep` accepts
    repo = Path(__file__).resolve().parents[2]
    names = sorted(p.name for p in (repo / "tunes").glob("*.toml"))
    assert "paper-fair.toml" in names and "paper-navigation-fair.toml" in names
    for p in sorted((repo / "tunes").glob("*.toml")):
        s = ff.FairSpec.load(p) if "[schemes." in p.read_text() else ft.TuneSpec.load(p)
        assert s.name == p.stem
    for p in sorted((repo / "sweeps").glob("*.toml")):
        assert ftauv.sweep_info(p)["name"] == p.stem


def test_every_pair_and_the_box_edges_are_reported(done):
    tmp, out, r = done
    for which in ("base", "tuned"):
        (pair,) = r["paired"][which]  # two schemes: one pair
        assert (pair["a"], pair["b"], pair["metric"]) == ("ft-output", "backstepping", "tail20_mean.e_r")
        assert pair == next(p for p in r["claims_paired"][which] if p["metric"] == "tail20_mean.e_r")
    s = ff.FairSpec.load(spec(tmp)).specs["ft-output"]
    assert ff._at_edge(s, {"scheme.finite-time.k2": 60.5, "scheme.finite-time.l1": 5.0}) == ["scheme.finite-time.k2"]
    assert ff._at_edge(s, {"scheme.finite-time.k2": 200.0, "scheme.finite-time.l1": 9.9}) == ["scheme.finite-time.l1"]
    assert ff._at_edge(s, {"scheme.finite-time.k2": 200.0, "scheme.finite-time.l1": 5.0}) == []
    for k in r["schemes"]:
        assert r["per_scheme"][k]["at_box_edge"] == ff._at_edge(ff.FairSpec.load(spec(tmp)).specs[k], r["per_scheme"][k]["tuned_params"])


def test_report_html_is_the_crates_page_with_the_figure_embedded(tmp_path):
    png = tmp_path / "f.png"
    png.write_bytes(b"\x89PNG fake")
    page = ft.report_html("# Title\n\nText with `a<b`.\n\n| x | y |\n|---|---|\n| 1 & 2 | `k` |\n", "T & t", [("a figure", png), ("missing", tmp_path / "none.png")])
    # the page every report.md of the crate has beside it, without a plots section
    assert page.startswith("<!DOCTYPE html>") and '<meta name="generator" content="ftauv' in page
    assert "<title>T &amp; t</title>" in page and "Interactive plots" not in page
    assert "<code>a&lt;b</code>" in page and "<td>1 &amp; 2</td>" in page and "<code>k</code>" in page
    assert page.count("<img") == 1 and "data:image/png;base64,iVBORyBmYWtl" in page
