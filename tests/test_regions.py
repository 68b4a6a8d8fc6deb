"""Entry points, coverage plans, time matrices and the region graph."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest

from mjsearch.planning.grid import GridMap
from mjsearch.planning.regions import ViewModel, build_tables, floor_cells, region_graph
from mjsearch.planning.wavefront import distance_field
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.world.semantics import bundled_world_names, load_world

VIEW = ViewModel()


def tables_of(world):
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    s = world.spawns[0]
    entries = [r.entry for r in world.regions]
    boxes = [r.boxes for r in world.regions]
    return build_tables(grid, world.region_ids, boxes, (s.x, s.y), entries, VIEW)


@pytest.fixture(scope="module")
def hand_world():
    return load_world(Path(__file__).parent / "data" / "hand_two_rooms.xml")


def seen_by_plan(grid, boxes, plan, view):
    """Independent check: which free floor cells some viewpoint's camera sweep sees.

    A cell is seen from a viewpoint when it lies within the detection range,
    its bearing falls inside the swept arc widened by half the field of view,
    and every sample of the straight segment between them is on free cells.
    """
    cells = floor_cells(grid, boxes)
    seen = np.zeros(len(cells), dtype=bool)
    res = grid.resolution
    for vp in plan.viewpoints:
        r0, c0 = grid.world_to_cell(vp.x, vp.y)
        d_row, d_col = cells[:, 0] - r0, cells[:, 1] - c0
        dist = np.hypot(d_row, d_col) * res
        bearing = np.arctan2(d_row, d_col)
        offset = np.mod(bearing - (vp.heading_start - view.hfov_rad / 2), 2 * np.pi)
        in_arc = offset <= vp.sweep + view.hfov_rad + 1e-6
        in_range = (dist >= view.min_range_m) & (dist <= view.max_range_m)
        candidates = np.flatnonzero(in_arc & in_range & ~seen)
        if not len(candidates):
            continue
        t = np.linspace(0.0, 1.0, int(view.max_range_m / res * 3))
        rows = np.floor(r0 + 0.5 + np.outer(d_row[candidates], t)).astype(int)
        cols = np.floor(c0 + 0.5 + np.outer(d_col[candidates], t)).astype(int)
        clear = ~grid.occupied[rows, cols].any(axis=1)
        seen[candidates[clear]] = True
    return seen.mean()


@pytest.mark.parametrize("name", bundled_world_names())
def test_coverage_plans_see_95_percent_of_every_region(name):
    world = load_world(name)
    tables = tables_of(world)
    for region, plan in zip(world.regions, tables.plans, strict=True):
        measured = seen_by_plan(tables.grid, region.boxes, plan, VIEW)
        assert measured >= 0.95, f"{name}/{region.id}: {measured:.3f} seen"
        assert plan.seen_fraction >= 0.95


def test_hand_written_world_coverage_and_given_entry(hand_world):
    tables = tables_of(hand_world)
    for region, plan in zip(hand_world.regions, tables.plans, strict=True):
        assert seen_by_plan(tables.grid, region.boxes, plan, VIEW) >= 0.95, region.id
    side = hand_world.region_ids.index("side")
    assert tables.plans[side].entry == (4.5, 2.5), "entry/side from the file is used"


def test_entry_points_are_reachable_and_inside_their_region():
    world = load_world("office_25")
    tables = tables_of(world)
    grid = tables.grid
    for region, plan in zip(world.regions, tables.plans, strict=True):
        cell = grid.world_to_cell(*plan.entry)
        assert grid.free[cell], region.id
        assert grid.box_mask(region.boxes)[cell], region.id


def test_time_matrices_follow_the_wavefront():
    world = load_world("office_10")
    tables = tables_of(world)
    grid, view = tables.grid, tables.view
    s = world.spawns[1]
    travel = tables.travel_from(s.x, s.y)
    for n, plan in enumerate(tables.plans):
        goal = grid.world_to_cell(*plan.entry)
        field = distance_field(grid.free, goal, grid.resolution)
        assert travel[n] == pytest.approx(field[grid.world_to_cell(s.x, s.y)] / view.speed_mps)
        assert tables.travel_from(*plan.entry)[n] == 0.0
    inter, cover = tables.inter, tables.cover
    assert inter.shape == (10, 10) and (np.diag(inter) == 0).all()
    assert np.isfinite(inter).all() and (inter >= 0).all()
    for n, plan in enumerate(tables.plans):
        np.testing.assert_allclose(
            inter[n, np.arange(10) != n], tables.travel_from(*plan.exit)[np.arange(10) != n]
        )
        expected = plan.path_length_m / view.speed_mps + plan.turning_rad / view.turn_rate_radps
        assert cover[n] == pytest.approx(expected) and cover[n] > 0
    # A point off the map cannot reach anything.
    assert np.isinf(tables.travel_from(-100.0, -100.0)).all()


def test_region_graph_of_an_office():
    world = load_world("office_25")
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    graph = region_graph(grid, world.region_ids, [r.boxes for r in world.regions])
    assert nx.is_connected(graph)
    for rid in world.region_ids:
        if rid.startswith("room_"):
            # A room opens only onto corridors, through one door about 1 m wide
            # (which may face the boundary between two corridor segments).
            assert all(n.startswith("corridor_") for n in graph[rid]), rid
            assert 1 <= graph.degree(rid) <= 2, rid
            width = sum(graph.edges[rid, n]["width_m"] for n in graph[rid])
            assert 0.85 <= width <= 1.15, (rid, width)


def test_region_graph_of_the_hand_written_world(hand_world):
    grid = hand_world.grid(robot_radius=ROBOT_RADIUS_M)
    graph = region_graph(grid, hand_world.region_ids, [r.boxes for r in hand_world.regions])
    assert list(graph.edges) == [("hall", "side")]
    x, y = graph.edges["hall", "side"]["door"]
    assert x == pytest.approx(4.0, abs=0.1) and y == pytest.approx(2.5, abs=0.1)


def small_tables():
    """A 4 m × 3 m room (walls 0.1 m, a 0.8 m pillar block) with two regions."""
    occ = np.zeros((30, 40), bool)
    occ[:1, :] = occ[-1:, :] = occ[:, :1] = occ[:, -1:] = True
    occ[10:18, 24:32] = True  # x ∈ [2.4, 3.2), y ∈ [1.0, 1.8)
    grid = GridMap((0.0, 0.0), 0.1, occ, inflation_radius=ROBOT_RADIUS_M)
    boxes = [[(0.0, 0.0, 2.0, 3.0)], [(2.0, 0.0, 4.0, 3.0)]]
    return build_tables(grid, ("west", "east"), boxes, (1.0, 1.5), None, VIEW)


def test_travel_from_a_point_in_the_c_space_band_starts_at_the_nearest_free_cell():
    tables = small_tables()
    grid, speed = tables.grid, VIEW.speed_mps
    # On a free cell: the distance field there, as before.
    cell = grid.world_to_cell(1.02, 1.47)
    assert grid.free[cell]
    np.testing.assert_array_equal(
        tables.travel_from(1.02, 1.47), tables.entry_fields[:, cell[0], cell[1]] / speed
    )
    # Open floor 0.2 m from a wall and from the pillar: blocked for planning.
    xs, ys = grid.cell_centres()
    for x, y in [(1.5, 0.3), (2.23, 1.41), (0.28, 2.77)]:
        cell = grid.world_to_cell(x, y)
        assert grid.blocked[cell] and not grid.occupied[cell], (x, y)
        d = np.hypot(xs[None, :] - x, ys[:, None] - y)
        d[grid.blocked] = np.inf
        r, c = np.unravel_index(np.argmin(d), d.shape)
        expected = (tables.entry_fields[:, r, c] + d[r, c]) / speed
        travel = tables.travel_from(x, y)
        assert np.isfinite(travel).all(), (x, y)
        np.testing.assert_allclose(travel, expected, rtol=1e-12)
    # Deep inside the pillar, more than 0.5 m from any free cell: cut off.
    assert np.isinf(tables.travel_from(2.8, 1.4)).all()
    assert np.isinf(tables.travel_from(-100.0, -100.0)).all()


def test_a_robot_beside_an_office_wall_is_timed_to_every_region():
    world = load_world("office_10")
    tables = tables_of(world)
    s = world.spawns[0]
    grid = tables.grid
    # Walk from the spawn towards the corridor wall until the centre is in the band.
    y = s.y
    while grid.free[grid.world_to_cell(s.x, y)]:
        y += 0.01
    y += 0.03
    assert not grid.occupied[grid.world_to_cell(s.x, y)]
    assert np.isfinite(tables.travel_from(s.x, y)).all()
