"""Run keys stay those of the committed tables: a resumed batch must recognise its rows."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from mjsearch.cli import main
from mjsearch.experiments.table import read_rows, result_row, run_key
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import RunConfig

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results"
FIG5_2_GRAPH = RESULTS / "fig5_2" / "graph" / "runs.csv"


def _first_row(path: Path) -> dict:
    if not path.is_file():
        pytest.skip(f"{path} is not in this checkout")
    return read_rows(path)[0]


def test_a_default_config_has_the_key_of_a_committed_row():
    row = _first_row(FIG5_2_GRAPH)
    assert (row["world"], row["strategy"], row["seed"]) == ("office_06", "RS", 0)
    assert row["key"] == "50af2a5f8ccf4612"
    # The configuration of that row, built from RunConfig's defaults (the batch's own).
    config = RunConfig(
        world="office_06",
        sim="graph",
        strategy=StrategyConfig(name="RS"),
        record=False,
        video=False,
        sidecar=False,
        skip_blind_frames=False,
    )
    assert run_key(config) == row["key"]
    again = RunConfig.from_dict(json.loads(row["config"]))
    assert again == config and run_key(again) == row["key"]


@pytest.mark.parametrize(
    "path",
    [
        FIG5_2_GRAPH,
        RESULTS / "fig5_2" / "full" / "runs.csv",
        RESULTS / "fig5_4" / "graph" / "runs.csv",
    ],
    ids=lambda p: "/".join(p.parts[-3:-1]),
)
def test_committed_rows_rebuild_their_key_and_config_text(path):
    row = _first_row(path)
    config = RunConfig.from_dict(json.loads(row["config"]))
    assert run_key(config) == row["key"]
    new = result_row(
        config=config,
        label=row["label"],
        experiment=row["experiment"],
        result=None,
        commit="x",
        error="e",
    )
    assert new["config"] == row["config"]  # the table's config JSON, byte for byte


def test_new_options_change_the_key_only_away_from_their_defaults():
    base = RunConfig(world="office_06", sim="graph")
    same = dataclasses.replace(base, failures=(), map_update="reset", detection_prob=1.0)
    assert run_key(same) == run_key(base)
    keys = {
        run_key(dataclasses.replace(base, **change))
        for change in (
            {"failures": ("1@120",)},
            {"map_update": "bayes"},
            {"detection_prob": 0.8},
        )
    }
    assert len(keys) == 3 and run_key(base) not in keys
    changed = dataclasses.replace(base, map_update="bayes", detection_prob=0.8)
    data = json.loads(
        result_row(config=changed, label="RS", experiment="x", result=None, commit="x")["config"]
    )
    assert data["map_update"] == "bayes" and data["detection_prob"] == 0.8
    assert RunConfig.from_dict(data) == changed


def test_an_old_result_json_reruns_as_it_was(tmp_path):
    """A ``result.json`` from before the new fields (a fig5_4 graph run of that table,
    kept in tests/data) re-runs to the same result."""
    runs = RESULTS / "fig5_4" / "graph" / "runs"
    path = Path(__file__).parent / "data" / "old_result_fig5_4_graph.json"
    old = json.loads(path.read_text())
    assert not {"failures", "map_update", "detection_prob"} & set(old["config"])
    assert main(["run", "--config", str(path), "--out", str(tmp_path / "again")]) == 0
    new = json.loads((tmp_path / "again" / "result.json").read_text())
    key = run_key(RunConfig.from_dict(old["config"]))
    assert run_key(RunConfig.from_dict(new["config"])) == key
    assert key in {r["key"] for r in read_rows(runs.parent / "runs.csv")}
    assert {k: v for k, v in new["config"].items() if k in old["config"]} == old["config"]
    drop = {"config", "versions", "wall_time_s", "real_time_factor", "world"}
    assert {k: v for k, v in new.items() if k not in drop} == {
        k: v for k, v in old.items() if k not in drop
    }
