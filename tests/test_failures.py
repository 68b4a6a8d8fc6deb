"""Robot failure (`--fail K@T`): configuration, graph runs, experiment files, a full run."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from mjsearch.cli import build_parser, main, run_config_from_args
from mjsearch.experiments.spec import ExperimentError, parse_experiment
from mjsearch.sim.config import ConfigError, RunConfig
from mjsearch.sim.coordinator import RobotState
from mjsearch.sim.result import WALL_CLOCK_FIELDS
from mjsearch.sim.runner import run_graph

GRAPH = RunConfig(world="office_10", sim="graph", seed=3)


def _cli_config(*args: str) -> RunConfig:
    return run_config_from_args(build_parser().parse_args(["run", *args]))


def test_fail_takes_k_at_t_repeated_or_comma_separated():
    config = RunConfig(failures=["1@120", "0@5.5"])
    assert config.failures == ((0, 5.5), (1, 120.0))  # sorted by robot, times in s
    assert RunConfig(failures="0@5.5,1@120") == config
    assert RunConfig(failures=[[1, 120], [0, 5.5]]) == config
    assert _cli_config("--fail", "1@120", "--fail", "0@5.5") == config
    assert _cli_config("--fail", "0@5.5, 1@120") == config
    assert config.to_dict()["failures"] == [[0, 5.5], [1, 120.0]]
    assert RunConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config
    assert RunConfig(failures=["0@0"]).failures == ((0, 0.0),)  # fails at the start
    with pytest.raises(ConfigError, match=r"--fail K@T.*robot 1 is not one of the team's 1"):
        dataclasses.replace(config, robots=1)


@pytest.mark.parametrize(
    ("fail", "words"),
    [
        ("2@10", "robot 2 is not one of the team's 2"),
        ("-1@10", "robot -1"),
        ("1@-1", "time -1.0 s must be a finite number ≥ 0"),
        ("1@inf", "time inf s"),
        ("1@nan", "time nan s"),
        ("1", "'1' is not K@T"),
        ("a@b", "'a@b' is not K@T"),
        ("0@1,0@2", "robot 0 fails twice"),
    ],
)
def test_a_bad_failure_is_one_line_naming_the_option(tmp_path, capsys, fail, words):
    args = ["run", "--sim", "graph", "--world", "office_06", f"--fail={fail}"]
    assert main([*args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--fail K@T" in err and words in err, err
    assert not (tmp_path / "x").exists()


def test_a_graph_robot_fails_mid_coverage_and_the_other_goes_on():
    plain = run_graph(GRAPH)
    first = next(c for c in plain["regions_covered"] if c["robot"] == 1)
    t_fail = (first["start_s"] + first["end_s"]) / 2  # robot 1 is covering then
    result = run_graph(dataclasses.replace(GRAPH, failures=[(1, t_fail)]))
    assert result["failures"] == [
        {"robot": 1, "time_s": t_fail, "region": first["region"], "scheduled_s": t_fail}
    ]
    failed = [e for e in result["events"] if e["kind"] == "robot_failed"]
    assert [(e["robot"], e["time"]) for e in failed] == [(1, t_fail)]
    assert result["all_found"]  # robot 0 finds the rest
    aborted = [c for c in result["regions_covered"] if c.get("aborted")]
    assert [(c["robot"], c["region"], c["end_s"]) for c in aborted] == [
        (1, first["region"], t_fail)
    ]
    after = [c for c in result["regions_covered"] if c["start_s"] > t_fail]
    assert after and all(c["robot"] == 0 for c in after)
    assert all(d["robot"] == 0 for d in result["decisions"] if d["time_s"] > t_fail)
    assert all(t["found_by"] == 0 for t in result["targets"] if t["found_time_s"] > t_fail)
    # Not covered: the region is searched again by robot 0, or its p stays in the map.
    region = first["region"]
    again = [c for c in after if c["region"] == region]
    index = result["world"]["regions"].index(region)
    assert again or result["final_map"][index] > 0

    # Up to the failure the run is the run without it.
    def done_before(r):
        return [c for c in r["regions_covered"] if c["end_s"] is not None and c["end_s"] < t_fail]

    assert done_before(result) == done_before(plain)


def test_every_robot_failing_ends_the_run_and_a_late_failure_never_happens(tmp_path):
    result = run_graph(dataclasses.replace(GRAPH, failures="0@10,1@20"))
    assert result["outcome"] == "all_failed" and not result["all_found"]
    assert result["end_time_s"] == 20.0
    assert [(f["robot"], f["time_s"]) for f in result["failures"]] == [(0, 10.0), (1, 20.0)]
    late = run_graph(dataclasses.replace(GRAPH, failures=["0@1e6"]))
    plain = run_graph(GRAPH)
    assert "failures" not in late and "failures" not in plain
    assert late["search_time_s"] == plain["search_time_s"]
    assert late["config"]["failures"] == [[0, 1e6]] and "failures" not in plain["config"]


def test_a_run_with_failures_repeats_from_its_result_json(tmp_path):
    args = ["run", "--sim", "graph", "--world", "office_10", "--fail", "1@40"]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    assert main(["run", "--config", str(tmp_path / "a" / "result.json"),
                 "--out", str(tmp_path / "b")]) == 0  # fmt: skip
    a, b = (json.loads((tmp_path / n / "result.json").read_text()) for n in "ab")
    for r in (a, b):
        for key in WALL_CLOCK_FIELDS:
            r.pop(key, None)
    assert a == b and a["config"]["failures"] == [[1, 40.0]] and a["failures"]


EXPERIMENT = """
name = "failing"
sim = "graph"
worlds = ["office_06"]
robots = [2, 3]
seeds = [0]
failures = {failures}
map_update = "bayes"
detection_prob = 0.8

[[strategies]]
name = "PB"
"""


def test_experiment_files_take_failures_map_update_and_detection_prob():
    experiment = parse_experiment(EXPERIMENT.format(failures='["1@120"]'), "x.toml")
    configs = [r.config for r in experiment.runs()]
    assert [c.robots for c in configs] == [2, 3]
    for c in configs:
        assert c.failures == ((1, 120.0),) and c.map_update == "bayes"
        assert c.detection_prob == 0.8
    for failures, words in (
        ('["2@10"]', "robot 2 is not one of the team's 2"),  # the 2-robot cell
        ('["1@-5"]', "time -5.0 s"),
        ("12", "give a list of K@T"),
    ):
        with pytest.raises(ExperimentError, match=r"x\.toml: failures \(--fail K@T\)") as exc:
            parse_experiment(EXPERIMENT.format(failures=failures), "x.toml")
        assert words in str(exc.value)


def test_a_full_run_robot_stops_for_good_and_its_camera_too():
    from mjsearch.sim.episode import Episode

    config = RunConfig(
        world="office_06",
        seed=1,
        max_time_s=15.0,
        failures=["0@4"],
        record=False,
        video=False,
        sidecar=False,
    )
    seen = []
    with Episode(config) as episode:

        def observe(snapshot):
            seen.append(
                (
                    snapshot.time,
                    episode.coordinator.state(0),
                    episode.data.xpos[episode.bases[0], :2].copy(),
                    list(episode.lookout._shot),
                    episode.navigators[0].busy,
                )
            )

        record = episode.run([observe])
    failed = [e for e in record["events"] if e["kind"] == "robot_failed"]
    assert [e["robot"] for e in failed] == [0]
    assert 4.0 <= failed[0]["time"] < 4.0 + 0.051  # the first control tick from 4 s
    after = [s for s in seen if s[0] >= failed[0]["time"]]
    assert after and all(s[1] is RobotState.FAILED and not s[4] for s in after)  # no task
    shots = [s[3] for s in after if s[0] >= failed[0]["time"] + 0.25]  # a camera tick on
    assert shots and all(shot == [1] for shot in shots)  # robot 0 takes no frames
    settled = [s[2] for s in after if s[0] >= failed[0]["time"] + 1.0]
    drift = max(float(np.linalg.norm(p - settled[0])) for p in settled)
    assert drift < 0.01, drift  # it does not move once stopped
    assert all(d["robot"] == 1 for d in record["decisions"] if d["time"] > failed[0]["time"])
