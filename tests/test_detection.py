"""Imperfect detection (`--detection-prob`) and the Bayesian map (`--map-update bayes`)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from mjsearch.cli import main
from mjsearch.experiments.table import read_rows
from mjsearch.planning.strategies import StrategyConfig, make_strategy
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import Coordinator, Event, EventKind, RobotState
from mjsearch.sim.runner import run_graph

FIG5_2_GRAPH = Path(__file__).resolve().parents[1] / "docs/results/fig5_2/graph/runs.csv"
OFFICE_10 = RunConfig(world="office_10", sim="graph")
SEEDS = range(6)


def _missed(result: dict) -> int:
    """Targets whose region had a finished coverage before the target was found."""
    return sum(
        any(
            c["region"] == t["region"] and c["end_s"] is not None and c["end_s"] < t["found_time_s"]
            for c in result["regions_covered"]
        )
        for t in result["targets"]
    )


@pytest.mark.parametrize("map_update", ["reset", "bayes"])
def test_p_one_reproduces_the_committed_rows_bit_for_bit(map_update):
    if not FIG5_2_GRAPH.is_file():
        pytest.skip("no committed fig5_2 table in this checkout")
    rows = [r for r in read_rows(FIG5_2_GRAPH) if r["seed"] == 0]
    rows = [r for r in rows if r["world"] == "office_06"] + [
        r for r in rows if r["world"] == "office_10" and r["strategy"] == "DPE"
    ]
    assert len(rows) == 4
    for row in rows:
        config = RunConfig.from_dict(json.loads(row["config"]))
        config = dataclasses.replace(config, map_update=map_update, detection_prob=1.0)
        result = run_graph(config)
        assert (result["search_time_s"], result["end_time_s"]) == (
            row["search_time_s"],
            row["end_time_s"],
        )
        assert len(result["regions_covered"]) == row["regions_covered"]


def test_imperfect_detection_misses_targets_that_a_later_coverage_finds():
    missed = resets = 0
    for seed in SEEDS:
        exact = run_graph(dataclasses.replace(OFFICE_10, seed=seed))
        config = dataclasses.replace(OFFICE_10, seed=seed, detection_prob=0.5)
        result = run_graph(config)
        assert result["targets"] != [] and all(
            (t["region"], t["position"]) == (e["region"], e["position"])
            for t, e in zip(result["targets"], exact["targets"], strict=True)
        )  # the same targets: the detection draws come after every earlier draw
        assert result["all_found"]
        for t in result["targets"]:  # found while its region was being covered
            assert any(
                c["region"] == t["region"]
                and c["start_s"] <= t["found_time_s"] <= (c["end_s"] or np.inf)
                for c in result["regions_covered"]
            )
        missed += _missed(result)
        resets += result["map_resets"]
        assert _missed(exact) == 0 and exact["map_resets"] == 0
        again = run_graph(config)
        assert again["search_time_s"] == result["search_time_s"]  # same seed, same run
    assert missed > 0 and resets > 0  # the reset map searches everything again


def test_the_bayes_map_searches_again_what_is_left_without_a_reset():
    revisits = 0
    for seed in SEEDS:
        config = dataclasses.replace(OFFICE_10, seed=seed, map_update="bayes", detection_prob=0.5)
        result = run_graph(config)
        assert result["all_found"] and result["map_resets"] == 0
        assert sum(result["final_map"]) == pytest.approx(1.0, abs=1e-12)
        prior = np.array(result["world"]["prior"])
        np.testing.assert_array_equal(np.array(result["final_map"]) > 0, prior > 0)
        regions = [c["region"] for c in result["regions_covered"]]
        some_never = len(set(regions)) < len(result["world"]["regions"])
        revisits += some_never and len(regions) > len(set(regions))
        assert result["config"]["map_update"] == "bayes"
        assert result["config"]["detection_prob"] == 0.5
    assert revisits > 0  # a region covered twice before every region was covered once


def test_the_coordinators_bayes_update_and_a_second_entry():
    c = Coordinator(
        strategy=make_strategy(StrategyConfig(name="PB")),
        prior=[0.5, 0.3, 0.2],
        cover=[10.0, 20.0, 10.0],
        inter=np.zeros((3, 3)),
        n_robots=1,
        n_targets=1,
        rng=np.random.default_rng(0),
        map_update="bayes",
        detection_prob=0.5,
    )
    travel = np.array([[10.0, 20.0, 30.0]])
    assert c.handle(Event(kind=EventKind.START, time=0.0), travel) == {0: 0}
    c.handle(Event(kind=EventKind.ENTERED, time=10.0, robot=0, region=0), travel)
    c.handle(Event(kind=EventKind.COVERED, time=20.0, robot=0, region=0), travel)
    d = 1 - 0.5 * 0.5
    np.testing.assert_allclose(c.map.p, [0.25 / d, 0.3 / d, 0.2 / d])
    assert c.decision(0) == 1  # PB: the most likely region now
    c.handle(Event(kind=EventKind.ENTERED, time=30.0, robot=0, region=1), travel)
    c.handle(Event(kind=EventKind.COVERED, time=50.0, robot=0, region=1), travel)
    assert c.decision(0) == 0  # region 0 again, with what is left of it
    c.handle(Event(kind=EventKind.ENTERED, time=60.0, robot=0, region=0), travel)
    assert c.state(0) is RobotState.BUSY  # a second entry is no refusal
    assert "map_reset" not in [e["kind"] for e in c.events]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--detection-prob", "0"], "detection_prob must be in (0, 1], got 0.0 (--detection-prob)"),
        (["--detection-prob", "1.5"], "(--detection-prob)"),
        (["--detection-prob", "x"], "argument --detection-prob: 'x' is not a number"),
        (["--map-update", "forget"], "argument --map-update: invalid choice: 'forget'"),
    ],
)
def test_bad_detection_options_are_one_line(tmp_path, capsys, args, words):
    try:
        status = main(["run", "--sim", "graph", *args, "--out", str(tmp_path / "x")])
    except SystemExit as exc:  # argparse's own refusals
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and words in err, err
