"""Reading hand-written worlds, and refusing every broken world of WORLD_FORMAT."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mjsearch.cli import main
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.world.errors import WorldError
from mjsearch.world.semantics import load_world

HAND_WRITTEN = (Path(__file__).parent / "data" / "hand_two_rooms.xml").read_text()


def write(tmp_path, text, name="world.xml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_hand_written_world_is_read(tmp_path):
    world = load_world(write(tmp_path, HAND_WRITTEN))
    assert world.region_ids == ("hall", "side")
    hall, side = world.regions
    assert len(hall.boxes) == 3 and hall.area == pytest.approx(8 + 4 + 4)
    assert side.entry == pytest.approx((4.5, 2.5))
    np.testing.assert_allclose(world.priors, [0.3, 0.7])
    assert [(s.x, s.y) for s in world.spawns] == [(0.7, 1.0), (0.7, 2.0)]
    assert world.spawns[1].yaw == pytest.approx(np.pi / 2)
    assert [t.name for t in world.fixed_targets] == ["red"]
    names = {world.model.geom(g).name for g in world.obstacle_geoms}
    assert names == {"south", "north", "west", "east", "split_a", "split_b", "crate", "pillar"}
    assert [world.model.geom(g).name for g in world.unknown_obstacle_geoms] == ["obstacle/0"]
    world.validate(n_robots=2, robot_radius=ROBOT_RADIUS_M)


def test_hand_written_grid_marks_obstacles(tmp_path):
    world = load_world(write(tmp_path, HAND_WRITTEN))
    grid = world.grid(robot_radius=0.0)
    assert grid.occupied[grid.world_to_cell(2.5, 1.0)]  # pillar
    assert grid.occupied[grid.world_to_cell(1.5, 3.0)]  # crate centre
    assert not grid.occupied[grid.world_to_cell(1.5 + 0.4, 3.0)]  # beyond its corner
    assert not grid.occupied[grid.world_to_cell(5.0, 1.0)]  # unknown to the robots
    assert world.grid(robot_radius=0.0, include_unknown=True).occupied[grid.world_to_cell(5.0, 1.0)]
    assert not grid.occupied[grid.world_to_cell(5.0, 3.0)]  # targets are not obstacles
    assert not grid.occupied[grid.world_to_cell(4.0, 2.25)]  # the door in the split wall


BROKEN = {
    "region with no prior": (
        lambda t: t.replace('<numeric name="prior/side" data="0.7"/>', ""),
        "region/side",
        "no prior",
    ),
    "prior with no region": (
        lambda t: t.replace("</custom>", '<numeric name="prior/attic" data="0"/></custom>'),
        "prior/attic",
        "names no region",
    ),
    "priors that do not sum to 1": (
        lambda t: t.replace('data="0.7"', 'data="0.6"'),
        "priors",
        "sum to 0.9",
    ),
    "a negative prior": (
        lambda t: t.replace('data="0.3"', 'data="-0.1"').replace('data="0.7"', 'data="1.1"'),
        "prior/hall",
        "negative",
    ),
    "a spawn point inside an obstacle": (
        lambda t: t.replace(
            'name="spawn/1" class="sem" pos="0.7 2 0"', 'name="spawn/1" class="sem" pos="2.5 1 0"'
        ),
        "spawn/1",
        "inside an obstacle",
    ),
    "a region that no robot can reach": (
        lambda t: t.replace(
            'size="0.05 0.5 0.6" pos="4 3.5 0.6"', 'size="0.05 1 0.6" pos="4 3 0.6"'
        ),
        "region/side",
        "no robot can reach",
    ),
    "an MJCF that MuJoCo cannot compile": (
        lambda t: t.replace('type="cylinder" size="0.2 0.6"', 'type="cylinder" size="-1 0.6"'),
        "mujoco",
        "MuJoCo cannot compile",
    ),
    "no floor": (lambda t: t.replace('name="floor"', 'name="ground"'), "floor", "no floor"),
    "a region that is not a box": (
        lambda t: t.replace(
            'name="region/side" class="sem" type="box"',
            'name="region/side" class="sem" type="sphere"',
        ),
        "region/side",
        'type="box"',
    ),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_world_is_refused_with_file_element_and_rule(tmp_path, case):
    edit, element, rule = BROKEN[case]
    text = edit(HAND_WRITTEN)
    assert text != HAND_WRITTEN, "the edit did not apply"
    path = write(tmp_path, text)
    with pytest.raises(WorldError) as info:
        load_world(path).validate(n_robots=2, robot_radius=ROBOT_RADIUS_M)
    message = str(info.value)
    assert "\n" not in message
    assert str(path) in message and element in message and rule in message


def test_fewer_spawns_than_robots_is_refused(tmp_path):
    world = load_world(write(tmp_path, HAND_WRITTEN))
    with pytest.raises(WorldError, match=r"spawn sites: 2 spawn site\(s\) for 3 robot\(s\)"):
        world.validate(n_robots=3, robot_radius=ROBOT_RADIUS_M)


def test_cli_reports_a_broken_world_in_one_line(tmp_path, capsys):
    path = write(tmp_path, HAND_WRITTEN.replace('data="0.7"', 'data="0.6"'))
    assert main(["world", "info", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("mjsearch: error: ") and str(path) in err


def test_cli_missing_world_and_bad_option_exit_nonzero_without_traceback(tmp_path):
    for args in (
        ["world", "info", str(tmp_path / "nope.xml")],
        ["world", "info", "office_99"],
        ["world", "render", "office_06", "-o", str(tmp_path / "x.jpg")],
        ["world", "info", "office_06", "--robots", "five"],
        ["world", "info", "office_06", "--robots", "9"],
    ):
        proc = subprocess.run(
            [sys.executable, "-m", "mjsearch.cli", *args], capture_output=True, text=True
        )
        assert proc.returncode == 2, args
        assert "Traceback" not in proc.stderr
        assert proc.stderr.count("\n") == 1, proc.stderr
