"""`mjsearch run --sim graph`: the result schema, determinism and bad arguments."""

from __future__ import annotations

import json

import pytest

from mjsearch.cli import main
from mjsearch.sim.result import WALL_CLOCK_FIELDS

ARGS = ["run", "--sim", "graph", "--world", "office_10", "--robots", "2", "--targets", "3"]


def run_json(tmp_path, *extra, name="out"):
    out = tmp_path / name
    assert main([*ARGS, *extra, "--out", str(out)]) == 0
    return json.loads((out / "result.json").read_text())


def test_result_has_the_documented_keys(tmp_path, capsys):
    result = run_json(tmp_path, "--strategy", "dpe", "--seed", "3")
    line = capsys.readouterr().out.splitlines()[0]
    assert "office_10 DPE seed 3" in line and "3/3 targets" in line
    for key in (
        "config",
        "search_time_s",
        "all_found",
        "timed_out",
        "targets",
        "regions_covered",
        "decisions",
        "versions",
    ):
        assert key in result, key
    config = result["config"]
    assert config["seed"] == 3 and config["robots"] == 2 and config["targets"] == 3
    assert config["strategy"] == {
        "name": "DPE",
        "k1": 1.0,
        "k2": 1.0,
        "k3": 0.5,
        "coordination": "paper",
        "horizon": 1,
    }
    assert result["all_found"] and not result["timed_out"]
    regions = set(result["world"]["regions"])
    found = [t["found_time_s"] for t in result["targets"]]
    assert result["search_time_s"] == pytest.approx(max(found))
    for target in result["targets"]:
        assert {"color", "region", "position", "found_time_s", "found_by"} <= set(target)
        assert target["region"] in regions and target["found_by"] in (0, 1)
    covered = result["regions_covered"]
    assert [c["order"] for c in covered] == list(range(len(covered)))
    assert all(c["region"] in regions and c["robot"] in (0, 1) for c in covered)
    # Every target's region was being covered when the target was found.
    for target in result["targets"]:
        assert any(
            c["region"] == target["region"] and c["start_s"] <= target["found_time_s"]
            for c in covered
        )
    for d in result["decisions"]:
        assert len(d["utilities"]) == len(regions)
        assert d["region"] is None or d["region"] in regions


def test_same_seed_same_result_but_wall_clock(tmp_path):
    a = run_json(tmp_path, "--seed", "7", name="a")
    b = run_json(tmp_path, "--seed", "7", name="b")
    c = run_json(tmp_path, "--seed", "8", name="c")
    for r in (a, b, c):
        for key in WALL_CLOCK_FIELDS:
            r.pop(key, None)
    assert a == b
    assert a["targets"] != c["targets"]


def test_time_limit_is_reported_as_timed_out(tmp_path):
    result = run_json(tmp_path, "--max-time", "30", "--seed", "1")
    assert result["timed_out"] and not result["all_found"]
    assert result["search_time_s"] is None
