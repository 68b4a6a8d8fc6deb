"""Finds come from what the robots know; a confirmation that matches no true target is
a false find: recorded, rejected, never counted."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mjsearch.cli import main
from mjsearch.perception.confirm import Confirmed, Confirmer
from mjsearch.perception.detector import Detection
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import EventKind
from mjsearch.sim.episode import Episode
from mjsearch.sim.full_run import run_full
from mjsearch.sim.lookout import FIND_MATCH_M
from mjsearch.sim.result import summary_line
from mjsearch.world.semantics import load_world

DATA = Path(__file__).parent / "data"


def _confirm(episode: Episode, k: int, found: Confirmed, t: float) -> None:
    """What the episode does with a robot's confirmed colour: the referee, then the event."""
    target = episode.lookout.referee(k, found, t)
    if target is not None:
        episode._found(k, target, t)


def _seen(color: str, xyz: tuple[float, float, float]) -> Detection:
    return Detection(
        color=color, bbox=(0, 0, 10, 10), pixels=100, centroid=(5.0, 5.0), world_xyz=xyz
    )


def test_a_rejected_confirmation_is_ignored_there_and_confirmable_elsewhere():
    confirmer = Confirmer()
    here, there = (1.0, 2.0, 0.25), (4.0, 2.0, 0.25)
    found = []
    for t in range(3):
        found += confirmer.update([_seen("red", here)], t * 0.2)
    assert [f.color for f in found] == ["red"]
    confirmer.reject("red", found[0].position)
    assert "red" not in confirmer.confirmed
    for t in range(5):  # the same spot again: ignored
        assert confirmer.update([_seen("red", (1.1, 2.0, 0.25))], 1.0 + t * 0.2) == []
    again = []
    for t in range(3):
        again += confirmer.update([_seen("red", there)], 3.0 + t * 0.2)
    assert [f.position for f in again] == [pytest.approx(there)]
    confirmer.reset()  # forgets the rejected spot too
    assert sum(len(confirmer.update([_seen("red", here)], 9.0 + 0.2 * t)) for t in range(3)) == 1


@pytest.fixture
def episode():
    episode = Episode(RunConfig(world="office_06", seed=0, sidecar=False, targets=3))
    episode._event(EventKind.START)
    yield episode
    episode.close()


def test_a_mission_color_away_from_its_target_is_a_false_find(episode):
    target = episode.targets[0]
    x, y = target.xy
    wrong = (x + 3.0, y, 0.25)
    assert math.dist(wrong[:2], target.xy) > 1.0
    _confirm(episode, 1, Confirmed(target.color, wrong, 3, 4.0), 4.0)
    assert episode.coordinator.targets_found == 0 and not episode.lookout.found_colors
    assert episode.lookout.false_finds == [
        {"time_s": 4.0, "robot": 1, "color": target.color, "position": [x + 3.0, y]}
    ]
    assert target.color not in episode.lookout.confirmers[1].confirmed  # withdrawn: keeps looking
    # The true one, confirmed near where it stands, is found.
    _confirm(episode, 0, Confirmed(target.color, (x + 0.1, y, 0.25), 3, 5.0), 5.0)
    assert episode.coordinator.targets_found == 1
    assert episode.lookout.estimated_positions() == {target.index: [x + 0.1, y]}


def test_a_color_no_target_of_the_mission_wears_is_ignored(episode):
    # With 3 targets the mission's colours are red, yellow and green: a confirmed
    # blue is nothing the robots are looking for, whatever stands there.
    assert episode.lookout.mission_colors == frozenset({"red", "yellow", "green"})
    _confirm(episode, 0, Confirmed("blue", (1.0, 1.0, 0.25), 3, 2.0), 2.0)
    assert episode.lookout.false_finds == [] and episode.coordinator.targets_found == 0


def test_the_summary_line_counts_false_finds():
    result = {
        "world": {"name": "office_06"},
        "config": {"strategy": {"name": "DPE"}, "seed": 0, "robots": 2},
        "simulator": "full",
        "targets": [{"found_time_s": 3.0}],
        "all_found": True,
        "search_time_s": 3.0,
        "regions_covered": [],
        "false_finds": [{"time_s": 1.0}, {"time_s": 2.0}],
    }
    assert summary_line(result).endswith("2 false finds")


def _red_table_world(tmp_path):
    text = (DATA / "hand_three_rooms.xml").read_text()
    table = 'rgba="0.5 0.46 0.42 1"/>'
    assert text.count(table) == 1
    path = tmp_path / "red_table.xml"
    path.write_text(text.replace(table, 'rgba="0.85 0.12 0.1 1"/>'))
    return path


def test_the_world_reader_names_geoms_that_look_like_targets(tmp_path, capsys):
    path = _red_table_world(tmp_path)
    world = load_world(path)
    assert world.lookalikes == (("table", "red"),)
    assert load_world(DATA / "hand_three_rooms.xml").lookalikes == ()
    assert main(["world", "info", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["target_lookalikes"] == [{"geom": "table", "color": "red"}]
    warnings = captured.err.splitlines()
    assert len(warnings) == 1 and "'table' looks red" in warnings[0]


def test_a_red_table_is_a_false_find_and_the_search_goes_on(tmp_path):
    path = _red_table_world(tmp_path)
    config = RunConfig(
        world=str(path), seed=1, max_time_s=600, record=False, video=False, sidecar=False
    )
    result = run_full(config, tmp_path / "run")
    table = (2.5, 5.4)
    false = result["false_finds"]
    assert false and all(f["color"] == "red" for f in false)
    assert all(math.dist(f["position"], table) < 1.0 for f in false)
    red = next(t for t in result["targets"] if t["color"] == "red")
    assert math.dist(red["position"], table) > FIND_MATCH_M  # so the table is no match
    assert result["all_found"], result["outcome"]
    for target in result["targets"]:  # every find is the true target, not the table
        assert math.dist(target["estimated_position"], target["position"]) < 1.0
