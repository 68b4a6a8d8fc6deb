"""The experiment report, checked against statistics recomputed here from runs.csv."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as sps

from mjsearch.experiments.report import build_report, write_report
from mjsearch.experiments.table import format_row, header_line, read_rows, result_row
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import RunConfig

SEED, RESAMPLES = 0, 10_000  # the report's documented bootstrap
LIMIT = 1000.0
SEEDS = range(12)


def _result(j: int, outcome: str, t: float) -> dict:
    found = outcome == "found_all"
    return {
        "world": {"regions": [f"r{i}" for i in range(j)]},
        "outcome": outcome,
        "search_time_s": t if found else None,
        "all_found": found,
        "timed_out": outcome == "timed_out",
        "end_time_s": t if found else LIMIT,
        "targets": [{"found_time_s": 1.0}, {"found_time_s": 2.0}, {"found_time_s": None}],
        "regions_covered": [{"region": "r0"}],
        "wall_time_s": 0.01,
    }


def _write(folder: Path, runs: list[dict], *, experiment: str, sim: str, wall=(3.0, 4.5)) -> Path:
    """A batch folder from ``runs``: dicts of label, strategy, seed, j, t and config extras."""
    folder.mkdir(parents=True)
    lines = [header_line()]
    for r in runs:
        name, _, coord = r["label"].partition(" ")
        config = RunConfig(
            world=f"office_{r['j']}",
            sim=sim,
            seed=r["seed"],
            max_time_s=LIMIT,
            strategy=StrategyConfig(name=name, coordination=coord or "paper"),
            **r.get("extra", {}),
        )
        outcome = r.get("outcome", "found_all")
        result = None if outcome == "error" else _result(r["j"], outcome, r["t"])
        row = result_row(
            config=config,
            label=r["label"],
            experiment=experiment,
            result=result,
            commit="abc1234",
            error="boom" if result is None else None,
        )
        lines.append(format_row(row))
    (folder / "runs.csv").write_text("".join(lines))
    (folder / "experiment.toml").write_text(f'name = "{experiment}"\n')
    sessions = [
        {
            "started": f"2026-12-17T1{i}:00:00Z",
            "ended": f"2026-12-17T1{i}:30:00Z",
            "wall_time_s": w,
            "executor": "local",
            "jobs": 2,
            "cores": 2,
            "machine": "Linux x86_64, 2 cores",
            "commit": "abc1234",
            "runs_finished": len(runs),
            "run_errors": 0,
        }
        for i, w in enumerate(wall)
    ]
    batch = {
        "experiment": experiment,
        "file": f"{experiment} (bundled)",
        "description": "a synthetic batch",
        "sim": sim,
        "sessions": sessions,
    }
    (folder / "batch.json").write_text(json.dumps(batch))
    return folder


def _runs(js, means: dict[str, float], spread=10.0, seeds=SEEDS, extra=None) -> list[dict]:
    rng = np.random.default_rng(7)
    return [
        {
            "label": lab,
            "j": j,
            "seed": s,
            "t": float(m * (1 + j / 20) + rng.uniform(0, spread)),
            "extra": extra or {},
        }
        for j in js
        for lab, m in means.items()
        for s in seeds
    ]


def _values(folder: Path) -> dict:
    """(sim, world, v, obstacles) -> label -> seed -> time, recomputed from runs.csv."""
    out: dict = {}
    for r in read_rows(folder / "runs.csv"):
        if r["outcome"] in ("error", "interrupted"):  # excluded, counted
            continue
        t = r["search_time_s"] if r["outcome"] == "found_all" else r["max_time_s"]
        key = (r["sim"], r["world"], r["prior_variation"], r["obstacles"])
        out.setdefault(key, {}).setdefault(r["label"], {})[r["seed"]] = t
    return out


def _boot(*xs, stat=lambda a: a.mean(axis=-1)):
    n = len(xs[0])
    idx = np.random.default_rng(SEED).integers(0, n, size=(RESAMPLES, n))
    return np.percentile(stat(*(np.asarray(x)[idx] for x in xs)), [2.5, 97.5])


def _cell(report: dict, sim: str, world: str) -> dict:
    (cell,) = [c for c in report["cells"] if c["sim"] == sim and c["config"]["world"] == world]
    return cell


@pytest.fixture(scope="module")
def fig52(tmp_path_factory) -> Path:
    """Claim holds at J = 6, 10; one timed-out RS run and one PB error at J = 10."""
    runs = _runs((6, 10), {"RS": 300.0, "PB": 200.0, "DPE": 100.0})
    for r in runs:
        if r["j"] == 10 and r["seed"] == 3 and r["label"] == "RS":
            r["outcome"] = "timed_out"
        if r["j"] == 10 and r["seed"] == 5 and r["label"] == "PB":
            r["outcome"] = "error"
    folder = _write(tmp_path_factory.mktemp("b") / "graph", runs, experiment="fig5_2", sim="graph")
    write_report([folder])
    return folder


def test_writes_files_and_header(fig52):
    md = (fig52 / "report.md").read_text()
    report = json.loads((fig52 / "report.json").read_text())
    assert (fig52 / "fig5_2_graph_vs_J.png").stat().st_size > 5000
    assert "![fig5_2_graph_vs_J.png](fig5_2_graph_vs_J.png)" in md
    assert "[fig5_2 (bundled)](experiment.toml)" in md
    assert "abc1234" in md and "Linux x86_64, 2 cores" in md
    assert report["provenance"]["wall_time_s"] == pytest.approx(7.5)
    cov = report["coverage"]["graph"]
    assert cov["rows"] == 72 and cov["expected"] == 72 and cov["complete"]
    assert cov["seeds"] == {"count": 12, "min": 0, "max": 11, "gaps": []}
    assert [c["regions"] for c in report["cells"]] == [6, 10]  # the error row's J from its world
    assert "## Graph against full" not in md and report["full_vs_graph"] is None


def test_statistics_match_an_independent_recomputation(fig52):
    report = json.loads((fig52 / "report.json").read_text())
    values = _values(fig52)
    checked = 0
    for (sim, world, _, _), by_label in values.items():
        cell = _cell(report, sim, world)
        groups = {g["label"]: g for g in cell["groups"]}
        for lab, by_seed in by_label.items():
            x = np.array([by_seed[s] for s in sorted(by_seed)])
            g = groups[lab]
            assert g["n"] == len(x)
            assert g["mean"] == pytest.approx(x.mean(), rel=1e-12)
            assert g["variance"] == pytest.approx(x.var(ddof=1), rel=1e-12)
            assert g["sd"] == pytest.approx(x.std(ddof=1), rel=1e-12)
            assert g["ci"] == pytest.approx(list(_boot(x)), rel=1e-12)
            checked += 1
        for p in cell["pairs"]:
            a, b = by_label[p["a"]], by_label[p["b"]]
            seeds = sorted(set(a) & set(b))
            x, y = np.array([a[s] for s in seeds]), np.array([b[s] for s in seeds])
            assert p["n_pairs"] == len(seeds)
            assert p["mean_diff"] == pytest.approx((x - y).mean(), rel=1e-12)
            assert p["p"] == pytest.approx(sps.wilcoxon(x, y).pvalue, rel=1e-12)
    assert checked == 6


def test_the_order_runs_finished_in_changes_nothing(fig52, tmp_path):
    """runs.csv holds runs as they finished: shuffled rows give the same statistics."""
    lines = (fig52 / "runs.csv").read_text().splitlines(keepends=True)
    order = np.random.default_rng(3).permutation(len(lines) - 1) + 1
    shuffled = tmp_path / "graph"
    shuffled.mkdir()
    (shuffled / "runs.csv").write_text(lines[0] + "".join(lines[i] for i in order))
    for name in ("experiment.toml", "batch.json"):
        (shuffled / name).write_text((fig52 / name).read_text())
    write_report([shuffled])
    want = json.loads((fig52 / "report.json").read_text())["cells"]
    got = json.loads((shuffled / "report.json").read_text())["cells"]
    assert got == want


def test_timed_out_and_errors(fig52):
    report = json.loads((fig52 / "report.json").read_text())
    groups = {g["label"]: g for g in _cell(report, "graph", "office_10")["groups"]}
    rs, pb = groups["RS"], groups["PB"]
    assert rs["timed_out"] == 1 and rs["lower_bound"] and rs["n"] == 12
    assert LIMIT in _values(fig52)[("graph", "office_10", 0.0, 0)]["RS"].values()
    assert pb["errors"] == 1 and pb["n"] == 11 and pb["rows"] == 12 and not pb["lower_bound"]
    pairs = {(p["a"], p["b"]): p for p in _cell(report, "graph", "office_10")["pairs"]}
    assert pairs[("RS", "PB")]["n_pairs"] == 11 and pairs[("RS", "DPE")]["n_pairs"] == 12
    md = (fig52 / "report.md").read_text()
    assert "≥ " in md  # the RS mean at J = 10 is a lower bound


def test_claim_holds_everywhere(fig52):
    report = json.loads((fig52 / "report.json").read_text())
    for cell in report["cells"]:
        assert cell["claim"]["verdict"] == "holds"
        assert [p["verdict"] for p in cell["claim"]["pairs"]] == ["holds"] * 3
    assert "DPE < PB < RS holds (every pair p < 0.01)" in (fig52 / "report.md").read_text()


@pytest.mark.parametrize(
    ("dpe", "verdict", "pair"),
    [
        # DPE lower than PB on 7 seeds by 5 s, higher on 5 by 2 s: same order, p large.
        ([-5] * 7 + [2] * 5, "not significant", "same order, not significant"),
        ([+40.0 + s for s in SEEDS], "reversed", "reversed"),
        # DPE higher than PB on 7 seeds by 5 s, lower on 5 by 2 s: opposite order, p large.
        ([5] * 7 + [-2] * 5, "not significant", "reversed, not significant"),
    ],
)
def test_claim_verdicts(tmp_path, dpe, verdict, pair):
    runs = []
    for s in SEEDS:
        pb = 200.0 + 3 * s
        for lab, t in (("RS", 400.0 + s), ("PB", pb), ("DPE", pb + dpe[s] + 0.01 * s)):
            runs.append({"label": lab, "j": 10, "seed": s, "t": t})
    folder = _write(tmp_path / "g", runs, experiment="x", sim="graph")
    md = write_report([folder]).read_text() if verdict == "reversed" else ""
    claim = build_report([folder])["cells"][0]["claim"]
    assert claim["verdict"] == verdict
    first = claim["pairs"][0]
    assert (first["a"], first["b"], first["verdict"]) == ("DPE", "PB", pair)
    assert [p["verdict"] for p in claim["pairs"][1:]] == ["holds", "holds"]
    by = _values(folder)[("graph", "office_10", 0.0, 0)]
    x, y = np.array(list(by["DPE"].values())), np.array(list(by["PB"].values()))
    assert first["p"] == pytest.approx(sps.wilcoxon(x, y).pvalue)
    if md:
        assert "DPE < PB < RS does not hold: DPE < PB is reversed" in md


def test_full_vs_graph_ratio(tmp_path):
    means = {"RS": 300.0, "PB": 200.0, "DPE": 100.0}
    graph = _write(tmp_path / "graph", _runs((6, 10), means), experiment="fig5_2", sim="graph")
    full_runs = _runs(
        (10,), {k: 1.5 * v for k, v in means.items()}, seeds=range(6), extra={"camera_hz": 10.0}
    )
    full = _write(tmp_path / "full", full_runs, experiment="fig5_2", sim="full", wall=(100.0,))
    out = tmp_path / "report"
    md_path = write_report([graph, full], out)
    report = json.loads((out / "report.json").read_text())
    md = md_path.read_text()
    assert "## Graph against full physics" in md
    assert report["provenance"]["wall_time_s"] == pytest.approx(107.5)
    assert "[fig5_2 (bundled)](../graph/experiment.toml)" in md
    assert {f["file"] for f in report["figures"]} == {
        "fig5_2_graph_vs_J.png",
        "fig5_2_full_bars.png",
        "fig5_2_full_over_graph.png",
    }
    assert all((out / f["file"]).is_file() for f in report["figures"])
    rows = report["full_vs_graph"]
    assert [r["label"] for r in rows] == ["RS", "PB", "DPE"]
    g = _values(graph)[("graph", "office_10", 0.0, 0)]
    f = _values(full)[("full", "office_10", 0.0, 0)]
    for r in rows:
        x = np.array([f[r["label"]][s] for s in range(6)])
        y = np.array([g[r["label"]][s] for s in range(6)])
        assert r["n_pairs"] == 6
        assert r["ratio"] == pytest.approx(x.mean() / y.mean(), rel=1e-12)
        ci = _boot(x, y, stat=lambda a, b: a.mean(axis=-1) / b.mean(axis=-1))
        assert r["ci"] == pytest.approx(list(ci), rel=1e-12)


def test_obstacles_variances_and_bars(tmp_path):
    rng = np.random.default_rng(3)
    runs = [
        {
            "label": lab,
            "j": 25,
            "seed": s,
            "t": float(m + rng.normal(0, sd)),
            "extra": {"obstacles": 5},
        }
        for lab, m, sd in (("RS", 900, 60), ("PB", 700, 200), ("DPE", 400, 20))
        for s in SEEDS
    ]
    folder = _write(tmp_path / "g", runs, experiment="fig5_4", sim="graph")
    write_report([folder])
    report = json.loads((folder / "report.json").read_text())
    assert (folder / "fig5_4_graph_bars.png").is_file()
    v = report["cells"][0]["variances"]
    assert v["dpe_smallest"] and v["smallest"] == "DPE"
    by = _values(folder)[("graph", "office_25", 0.0, 5)]
    for r in v["ratios"]:
        x, y = np.array(list(by["DPE"].values())), np.array(list(by[r["label"]].values()))
        assert r["ratio"] == pytest.approx(x.var(ddof=1) / y.var(ddof=1))
        ci = _boot(x, y, stat=lambda a, b: a.var(axis=-1, ddof=1) / b.var(axis=-1, ddof=1))
        assert r["ci"] == pytest.approx(list(ci))
    assert "DPE has the smallest variance" in (folder / "report.md").read_text()


def test_prior_variation_figure(tmp_path):
    runs = []
    for v in (0.1, 0.3):
        runs += _runs(
            (10,),
            {"RS": 300.0, "PB": 200.0, "DPE": 100.0},
            seeds=range(5),
            extra={"prior_variation": v},
        )
    folder = _write(tmp_path / "g", runs, experiment="fig5_3", sim="graph")
    write_report([folder])
    report = json.loads((folder / "report.json").read_text())
    assert [f["file"] for f in report["figures"]] == ["fig5_3_graph_vs_v.png"]
    assert len(report["cells"]) == 2


def test_coordination_variants(tmp_path):
    means = {"PB paper": 400.0, "PB none": 420.0, "DPE paper": 590.0, "DPE exclusive": 350.0}
    folder = _write(tmp_path / "g", _runs((10, 25), means), experiment="coord", sim="graph")
    write_report([folder])
    report = json.loads((folder / "report.json").read_text())
    assert [f["file"] for f in report["figures"]] == ["coord_graph_vs_J.png"]
    for cell in report["cells"]:
        assert cell["claim"] is None
        v = cell["variants"]
        assert v["overall"]["best"] == "DPE exclusive"
        assert v["per_strategy"]["PB"]["best"] == "PB paper"
        assert v["per_strategy"]["DPE"]["best"] == "DPE exclusive"
        against = {t["b"]: t for t in v["overall"]["against"]}
        pairs = {(p["a"], p["b"]): p for p in cell["pairs"]}
        assert against["PB paper"]["p"] == pairs[("PB paper", "DPE exclusive")]["p"]
        assert against["PB paper"]["mean_diff"] == pytest.approx(
            -pairs[("PB paper", "DPE exclusive")]["mean_diff"]
        )
        assert len(cell["pairs"]) == 6
    assert "## Coordination variants: lowest mean" in (folder / "report.md").read_text()


def test_incomplete_grid_is_reported(tmp_path):
    runs = _runs((10,), {"RS": 300.0, "PB": 200.0, "DPE": 100.0}, seeds=range(4))
    runs = [r for r in runs if not (r["label"] == "PB" and r["seed"] == 2)]
    folder = _write(tmp_path / "g", runs, experiment="x", sim="graph")
    cov = build_report([folder])["coverage"]["graph"]
    assert (cov["present"], cov["expected"], cov["complete"]) == (11, 12, False)
    assert cov["missing"] == [{"cell": cov["missing"][0]["cell"], "label": "PB", "seed": 2}]


def test_unfinished_and_empty_groups(tmp_path):
    runs = _runs((10,), {"RS": 300.0, "PB": 200.0, "DPE": 100.0}, seeds=range(4))
    for r in runs:
        if r["label"] == "DPE":
            r["outcome"] = "error"
        if r["label"] == "PB" and r["seed"] < 2:
            r["outcome"] = "stalled" if r["seed"] == 0 else "interrupted"
    folder = _write(tmp_path / "g", runs, experiment="x", sim="graph")
    md = write_report([folder]).read_text()
    cell = json.loads((folder / "report.json").read_text())["cells"][0]
    groups = {g["label"]: g for g in cell["groups"]}
    assert (groups["DPE"]["n"], groups["DPE"]["errors"], groups["DPE"]["mean"]) == (0, 4, None)
    pb = groups["PB"]
    assert (pb["n"], pb["stalled"], pb["interrupted"], pb["lower_bound"]) == (3, 1, 1, True)
    assert pb["mean"] == pytest.approx(
        np.mean(list(_values(folder)[("graph", "office_10", 0.0, 0)]["PB"].values()))
    )
    assert LIMIT in _values(folder)[("graph", "office_10", 0.0, 0)]["PB"].values()
    # DPE has no runs to compare; PB's stalled run at the limit puts PB above RS.
    pairs = [p["verdict"] for p in cell["claim"]["pairs"]]
    assert pairs == ["no data", "reversed, not significant", "no data"]
    assert cell["claim"]["verdict"] == "not significant"
    assert "| interrupted |" in md
