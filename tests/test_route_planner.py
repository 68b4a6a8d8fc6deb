"""Route planning (no MuJoCo): whole-map and short-hop plans, stand spots, the cache.

Pinned: a plan starts and ends exactly at start and goal and every cell it crosses is
free; a short hop through a wall falls back to the whole map (on the window first, and
on a bounded search once the map is prepared); no path, or a blocked goal, gives None;
only whole-map plans put fields in the planner's cache, which is the one it was given;
a goal by a wall moves to the nearest spot with room to turn within the search radius;
the robot's cell, if blocked, is replaced by the nearest free one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsearch.planning.grid import GridMap
from mjsearch.planning.wavefront import DistanceFieldCache, is_prepared
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.route_planner import (
    SHARED_FIELDS,
    RoutePlanner,
    nearest_cell,
    waypoints,
)

RES = 0.05


def _walled(tag: int) -> GridMap:
    """16 m x 12 m (5 cm cells: large enough for the planner to keep its precomputation)
    with a wall at y = 5.0-5.1 m whose only gap is at x = 14-15 m; ``tag`` (a lone
    cell in a corner) makes each map's content its own (maps are kept by content)."""
    occupied = np.zeros((240, 320), dtype=bool)
    occupied[100:102, :] = True
    occupied[100:102, 280:300] = False
    occupied[200, 10 + 5 * tag] = True  # x 0.5-2.0 m, y 10 m
    return GridMap((0.0, 0.0), RES, occupied, inflation_radius=0.3)


def _crossed_cells_free(grid: GridMap, path: np.ndarray) -> bool:
    dense = []
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(int(math.ceil(math.dist(a, b) / (0.25 * RES))), 1)
        dense.append(a + np.linspace(0, 1, n + 1)[:, None] * (b - a))
    pts = np.vstack(dense)
    return bool(grid.lookup(grid.free, pts[:, 0], pts[:, 1], outside=False).all())


def test_a_whole_map_plan_goes_through_the_gap_and_fills_the_given_cache():
    grid = _walled(0)
    fields = DistanceFieldCache(max_fields=4)
    before = len(SHARED_FIELDS)
    planner = RoutePlanner(RES, fields=fields)
    start, goal = (1.0, 1.0), (1.0, 9.0)
    path = planner.plan(grid, start, goal)
    assert path is not None
    assert tuple(path[0]) == start and tuple(path[-1]) == goal
    assert _crossed_cells_free(grid, path)
    assert path[:, 0].max() > 14.0  # out to the gap
    assert len(fields) == 1 and len(SHARED_FIELDS) == before
    again = planner.plan(grid, start, goal)
    np.testing.assert_array_equal(again, path)
    assert fields.hits == 1


@pytest.mark.parametrize("prepared", [False, True], ids=["window first", "bounded search"])
def test_a_short_hop_through_the_wall_falls_back_to_the_whole_map(prepared):
    grid = _walled(1 + int(prepared))
    planner = RoutePlanner(RES, fields=DistanceFieldCache(max_fields=4))
    if prepared:
        planner.plan(grid, (1.0, 1.0), (6.0, 10.0))  # a long plan prepares the map
    assert is_prepared(grid.free) is prepared
    start, goal = (2.0, 4.5), (2.0, 5.6)  # 1.1 m apart, the way round is 24+ m
    path = planner.plan(grid, start, goal)
    assert path is not None and _crossed_cells_free(grid, path)
    assert float(np.sum(np.hypot(*np.diff(path, axis=0).T))) > 2 * (14.0 - 2.0)


def test_a_short_hop_in_the_open_stays_out_of_the_cache():
    grid = _walled(3)
    fields = DistanceFieldCache(max_fields=4)
    path = RoutePlanner(RES, fields=fields).plan(grid, (1.0, 1.0), (2.5, 1.5))
    assert path is not None and _crossed_cells_free(grid, path)
    assert len(fields) == 0


def test_no_path_or_a_blocked_goal_gives_none():
    occupied = np.zeros((240, 320), dtype=bool)
    occupied[100:102, :] = True  # no gap
    grid = GridMap((0.0, 0.0), RES, occupied, inflation_radius=0.3)
    planner = RoutePlanner(RES, fields=DistanceFieldCache(max_fields=4))
    assert planner.plan(grid, (1.0, 1.0), (1.0, 9.0)) is None
    assert planner.plan(grid, (1.0, 1.0), (1.0, 5.05)) is None  # goal in the wall
    assert planner.plan(grid, (1.0, 1.0), (20.0, 1.0)) is None  # goal off the map


def test_a_goal_by_a_wall_moves_to_a_spot_with_room_to_turn():
    grid = _walled(4)
    cfg = NavigatorConfig()
    planner = RoutePlanner(RES, cfg)
    assert planner.stand_spot(grid, 2.0, 1.5) == (2.0, 1.5)  # room enough
    assert planner.roomy(grid, 2.0, 1.5)
    x, y = planner.stand_spot(grid, 2.0, 4.62)  # 0.4 m from the wall's cell centres
    assert not planner.roomy(grid, 2.0, 4.62) and planner.roomy(grid, x, y)
    assert 0.0 < math.dist((x, y), (2.0, 4.62)) <= cfg.stand_search_m + RES
    assert y < 4.62  # away from the wall


def test_the_start_cell_if_blocked_is_the_nearest_free_one():
    grid = _walled(5)
    planner = RoutePlanner(RES)
    assert planner.free_cell(grid, 2.0, 1.0) == grid.world_to_cell(2.0, 1.0)
    cell = planner.free_cell(grid, 2.0, 4.85)  # inside the inflation (0.3 m) of the wall
    assert cell is not None and grid.free[cell]
    assert math.dist(grid.cell_to_world(*cell), (2.0, 4.85)) < 0.2
    occupied = np.zeros((240, 320), dtype=bool)
    occupied[100:140, :] = True  # a wall 2 m thick: nothing free within 0.5 m of its middle
    thick = GridMap((0.0, 0.0), RES, occupied, inflation_radius=0.3)
    assert planner.free_cell(thick, 2.0, 6.0) is None


def test_nearest_cell_and_waypoints():
    grid = _walled(6)
    ok = np.zeros(grid.shape, dtype=bool)
    ok[20, 30] = ok[20, 36] = True
    assert nearest_cell(grid, 1.6, 1.0, 0.5, ok) == (20, 30)
    score = np.zeros(grid.shape)
    score[20, 36] = 1.0
    assert nearest_cell(grid, 1.6, 1.0, 0.5, ok, score) == (20, 36)
    assert nearest_cell(grid, 4.0, 4.0, 0.5, ok) is None
    cells = np.array([[20, 30], [20, 31], [21, 32]])
    points = waypoints(grid, cells, (1.5, 1.0), (1.6, 1.1))
    assert points.shape == (3, 2) and tuple(points[0]) == (1.5, 1.0)
    assert tuple(points[-1]) == (1.6, 1.1)
    np.testing.assert_allclose(points[1], grid.cell_to_world(20, 31))
    np.testing.assert_array_equal(waypoints(grid, cells[:1], (0, 0), (1, 1)), [[0, 0], [1, 1]])
