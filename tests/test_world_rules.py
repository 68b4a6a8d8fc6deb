"""World rules shared by validation, the region tables and the runs: fixed targets,
a team's reachable space and the region boundary rule."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mjsearch.planning.regions import entry_points
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.sim.search_world import TARGET_RADIUS_M, fixed_targets, prepare
from mjsearch.sim.targets import TARGET_CLEARANCE_M
from mjsearch.world.errors import WorldError
from mjsearch.world.semantics import load_world

HAND_WRITTEN = (Path(__file__).parent / "data" / "hand_two_rooms.xml").read_text()
RED = '<geom name="target/red" type="cylinder" size="0.15 0.25" pos="5 3 0.25" rgba="1 0 0 1"/>'
assert RED in HAND_WRITTEN


def write(tmp_path, text, name="world.xml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def with_target(pos: str = "5 3", rgba: str = "1 0 0 1", extra: str = "") -> str:
    target = RED.replace('pos="5 3 0.25"', f'pos="{pos} 0.25"').replace("1 0 0 1", rgba)
    return HAND_WRITTEN.replace(RED, target + extra)


# -- fixed targets ---------------------------------------------------------------------
def test_the_hand_written_fixed_target_is_used(tmp_path):
    world = load_world(write(tmp_path, HAND_WRITTEN))
    (target,) = fixed_targets(world)
    assert target.color == "red" and target.xy == (5.0, 3.0)
    assert target.region == world.region_ids.index("side")


BROKEN_TARGETS = {
    "two targets of one colour": (
        with_target(
            extra='<geom name="target/crimson" type="cylinder" size="0.15 0.25" '
            'pos="3 3 0.25" rgba="0.9 0.1 0.1 1"/>'
        ),
        "target/red and target/crimson",
        "both are red",
    ),
    "a colour the detector does not know": (
        with_target(rgba="0.5 0.5 0.5 1"),
        "target/red",
        "not a target colour",
    ),
    "a target in no region": (with_target(pos="6.5 2"), "target/red", "in no region"),
    "a target against a wall": (with_target(pos="5.7 3"), "target/red", "from a wall"),
    "a target beside a crate": (with_target(pos="1.5 2.35"), "target/red", "from a wall"),
    "a target on a spawn point": (with_target(pos="1 1.3"), "target/red", "from spawn/0"),
}


@pytest.mark.parametrize("case", sorted(BROKEN_TARGETS))
def test_a_broken_fixed_target_is_refused_in_one_line_before_a_run(tmp_path, case):
    text, element, rule = BROKEN_TARGETS[case]
    assert text != HAND_WRITTEN
    path = write(tmp_path, text)
    world = load_world(path)
    for check in (fixed_targets, prepare):
        with pytest.raises(WorldError) as info:
            check(world)
        message = str(info.value)
        assert "\n" not in message
        assert str(path) in message and element in message and rule in message, message


def test_color_and_region_rules_are_part_of_validation(tmp_path):
    for case in (
        "two targets of one colour",
        "a colour the detector does not know",
        "a target in no region",
    ):
        world = load_world(write(tmp_path, BROKEN_TARGETS[case][0]))
        with pytest.raises(WorldError, match=BROKEN_TARGETS[case][2]):
            world.validate(n_robots=2, robot_radius=ROBOT_RADIUS_M)


def test_a_fixed_target_may_stand_wherever_a_sampled_target_can(tmp_path):
    """Every candidate point of a sampled target is a valid fixed target, and points
    just too close to a wall or a spawn are not."""
    search = prepare(load_world(write(tmp_path, HAND_WRITTEN, "base.xml")))
    points = np.vstack(search.floor_points)
    rng = np.random.default_rng(3)
    for k, (x, y) in enumerate(points[rng.choice(len(points), 6, replace=False)]):
        path = write(tmp_path, with_target(pos=f"{float(x)!r} {float(y)!r}"), f"ok{k}.xml")
        (target,) = fixed_targets(load_world(path))
        assert target.xy == (x, y)
    grid, world = search.grid, search.world
    xs, ys = grid.cell_centres()
    close = np.argwhere(grid.clearance <= TARGET_CLEARANCE_M + TARGET_RADIUS_M)
    close = [(xs[c], ys[r]) for r, c in close if world.region_at(xs[c], ys[r]) is not None]
    spawn = world.spawns[0]
    close += [(spawn.x + 0.3, spawn.y + 0.3), (spawn.x + 0.49, spawn.y)]
    for k in [*rng.choice(len(close) - 2, 4, replace=False), -2, -1]:
        x, y = close[k]
        path = write(tmp_path, with_target(pos=f"{float(x)!r} {float(y)!r}"), f"bad{k}.xml")
        with pytest.raises(WorldError, match="from a wall or obstacle|from spawn/0"):
            fixed_targets(load_world(path))


# -- a team's reachable space -------------------------------------------------------------
SPLIT = """<mujoco model="split">
  <default>
    <default class="wall"><geom type="box" rgba="0.7 0.7 0.7 1"/></default>
    <default class="sem"><site group="5" rgba="0 0 1 0.2"/></default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="4 3 0.1" pos="3 2 0"/>
    <geom name="south" class="wall" size="3 0.05 0.6" pos="3 0 0.6"/>
    <geom name="north" class="wall" size="3 0.05 0.6" pos="3 4 0.6"/>
    <geom name="west" class="wall" size="0.05 2 0.6" pos="0 2 0.6"/>
    <geom name="east" class="wall" size="0.05 2 0.6" pos="6 2 0.6"/>
    <geom name="split" class="wall" size="0.05 2 0.6" pos="3 2 0.6"/>
    <site name="region/west" class="sem" type="box" size="1.5 2 0.01" pos="1.5 2 0"/>
    <site name="region/east" class="sem" type="box" size="1.5 2 0.01" pos="4.5 2 0"/>
    <site name="spawn/0" class="sem" pos="1 1 0"/>
    <site name="spawn/1" class="sem" pos="5 1 0"/>
    <site name="spawn/2" class="sem" pos="5 3 0"/>
    <site name="spawn/3" class="sem" pos="1 3 0"/>
  </worldbody>
  <custom>
    <numeric name="prior/west" data="0.4"/>
    <numeric name="prior/east" data="0.6"/>
  </custom>
</mujoco>
"""


def test_a_region_only_spawn_1_reaches_gets_its_entry_and_plan_from_spawn_1(tmp_path):
    world = load_world(write(tmp_path, SPLIT))
    world.validate(n_robots=2, robot_radius=ROBOT_RADIUS_M)
    with pytest.raises(WorldError, match="region/east: no robot can reach"):
        world.validate(n_robots=1, robot_radius=ROBOT_RADIUS_M)
    search = prepare(world)  # the default team: one robot per spawn site
    assert prepare(world, n_robots=2) is search
    assert search.starts == (0, 1)
    grid, tables = search.grid, search.tables
    west, east = tables.plans
    # Entries along the wavefront from the first team spawn that reaches each region.
    s0, s1 = world.spawns[:2]
    assert west.entry == grid.cell_to_world(*grid.world_to_cell(s0.x, s0.y))
    assert east.entry == grid.cell_to_world(*grid.world_to_cell(s1.x, s1.y))
    assert east.entry == entry_points(grid, [world.regions[1].boxes], (s1.x, s1.y))[0]
    assert east.viewpoints and east.seen_fraction >= 0.95
    assert np.isfinite(tables.cover).all()
    t0, t1 = tables.travel_from(s0.x, s0.y), tables.travel_from(s1.x, s1.y)
    assert np.isfinite(t0[0]) and np.isinf(t0[1])
    assert np.isinf(t1[0]) and t1[1] == 0.0
    model = search.time_model(2)
    np.testing.assert_array_equal(model.spawn_travel, np.stack([t0, t1]))
    # Spawns 2 and 3 lie in the components of spawns 1 and 0: one table for all teams.
    assert prepare(world, n_robots=3) is search and prepare(world, n_robots=4) is search
    with pytest.raises(WorldError, match="region/east"):
        prepare(world, n_robots=1)


def test_connected_spawns_share_the_tables_of_spawn_0():
    world = load_world("office_06")
    search = prepare(world, n_robots=1)
    assert search.starts == (0,)
    for n in (2, 3, 4, None):
        assert prepare(world, n_robots=n).tables is search.tables


# -- the region boundary rule ---------------------------------------------------------------
def test_a_point_on_a_shared_boundary_is_in_exactly_one_region(tmp_path):
    world = load_world(write(tmp_path, HAND_WRITTEN))
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    masks = world.region_masks(grid)
    hall, side = world.region_ids.index("hall"), world.region_ids.index("side")
    # x = 4 is the boundary between the hall's boxes (2..4) and the side room (4..6):
    # on it, the side room, whose mask holds the cells beyond it (the cell of the
    # point itself may come out either side of 4.0 by floating-point rounding).
    half = grid.resolution / 2
    for x, y in [(4.0, 2.5), (4.0, 3.2), (4.0, 0.5), (4.0, 2.0)]:
        assert world.region_at(x, y) == side, (x, y)
        for dx, region in ((half, side), (-half, hall)):
            cell = grid.world_to_cell(x + dx, y + 0.01)
            (held,) = np.flatnonzero(masks[:, cell[0], cell[1]])
            assert held == region, (x, y, dx)
    # y = 2 between two boxes of the hall, and the outer boundary of the world.
    assert world.region_at(3.0, 2.0) == hall
    assert world.region_at(6.0, 2.0) is None and world.region_at(3.0, 4.0) is None
    assert world.region_at(0.0, 0.0) == hall
