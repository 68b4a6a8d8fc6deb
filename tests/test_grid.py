"""GridMap conversions, inflation, region masks and rasterisation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mjsearch.planning.grid import GridMap
from mjsearch.planning.wavefront import distance_field
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.world.rasterize import grid_from_footprints, rasterize
from mjsearch.world.semantics import load_world


def empty(rows=40, cols=60, res=0.05, origin=(-1.0, 2.0)):
    return GridMap(origin, res, np.zeros((rows, cols), bool))


@given(
    st.floats(-1.0, 1.99, allow_nan=False),
    st.floats(2.0, 3.99, allow_nan=False),
)
def test_world_cell_round_trip(x, y):
    grid = empty()
    row, col = grid.world_to_cell(x, y)
    cx, cy = grid.cell_to_world(row, col)
    assert abs(cx - x) <= grid.resolution / 2 + 1e-9
    assert abs(cy - y) <= grid.resolution / 2 + 1e-9
    assert grid.world_to_cell(cx, cy) == (row, col)


def test_rows_follow_y_and_columns_follow_x():
    grid = empty()
    assert grid.world_to_cell(-1.0 + 0.01, 2.0 + 0.01) == (0, 0)
    assert grid.world_to_cell(-1.0 + 0.06, 2.0 + 0.01) == (0, 1)
    assert grid.world_to_cell(-1.0 + 0.01, 2.0 + 0.06) == (1, 0)
    assert grid.cell_to_world(1, 2) == pytest.approx((-1.0 + 0.125, 2.0 + 0.075))
    assert grid.extent == pytest.approx((-1.0, 2.0, 2.0, 4.0))


def test_inflation_blocks_cells_within_the_radius():
    occ = np.zeros((41, 41), bool)
    occ[20, 20] = True
    grid = GridMap((0.0, 0.0), 0.1, occ, inflation_radius=0.5)
    rows, cols = np.nonzero(grid.blocked)
    # Away from the border (itself an obstacle), blocked cells lie within 0.5 m of the obstacle.
    interior = (rows > 6) & (rows < 34) & (cols > 6) & (cols < 34)
    d = np.hypot(rows[interior] - 20, cols[interior] - 20) * 0.1
    assert d.max() <= 0.5 + 1e-9
    assert grid.blocked[20, 25] and not grid.blocked[20, 26]
    assert grid.blocked[0, 0], "cells at the map border are blocked"
    assert not grid.occupied[20, 25], "inflation leaves the raw obstacles alone"
    assert grid.inflated(0.0).blocked[20, 25] == np.False_


def test_box_mask_uses_cell_centres():
    grid = empty(rows=20, cols=20, res=0.1, origin=(0.0, 0.0))
    mask = grid.box_mask([(0.0, 0.0, 0.5, 0.3), (1.0, 1.0, 1.2, 1.2)])
    assert mask.sum() == 5 * 3 + 2 * 2
    assert mask[0:3, 0:5].all() and mask[10:12, 10:12].all()


def test_rasterised_box_covers_exactly_the_overlapping_cells():
    # A 0.1 m thick wall from x=1.0 to 2.0 at y=0.5 on a 0.05 m grid.
    occ = rasterize([("rect", 1.5, 0.5, 0.5, 0.05, 0.0)], (40, 60), (0.0, 0.0), 0.05)
    rows, cols = np.nonzero(occ)
    assert set(rows) == {9, 10} and cols.min() == 20 and cols.max() == 39


def test_rasterised_disc_and_rotated_box():
    occ = rasterize(
        [("disc", 1.0, 1.0, 0.3), ("rect", 3.0, 1.0, 0.5, 0.1, np.pi / 2)],
        (60, 100),
        (0.0, 0.0),
        0.04,
    )
    grid = GridMap((0.0, 0.0), 0.04, occ)
    assert grid.occupied[grid.world_to_cell(1.0, 1.25)]
    assert not grid.occupied[grid.world_to_cell(1.0, 1.4)]
    # Turned by 90°, the 1 m × 0.2 m box spans y, not x.
    assert grid.occupied[grid.world_to_cell(3.0, 1.45)]
    assert not grid.occupied[grid.world_to_cell(3.3, 1.0)]


def test_grid_from_footprints_snaps_to_whole_cells():
    grid = grid_from_footprints([], (0.01, -0.02, 1.0, 1.0), 0.05, 0.0)
    assert grid.origin == pytest.approx((0.0, -0.05))
    assert grid.shape == (21, 20)


def test_office_grid_has_walls_and_reachable_regions():
    world = load_world("office_25")
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    assert grid.resolution == 0.05
    masks = world.region_masks(grid)
    reach = grid.reachable_from([grid.world_to_cell(s.x, s.y) for s in world.spawns])
    for region, mask in zip(world.regions, masks, strict=True):
        free = mask & grid.free
        # Most of each region is open floor, and all of that is one connected space.
        assert free.sum() > 0.4 * mask.sum(), region.id
        assert (free & reach).sum() == free.sum(), region.id
    # Walls: the cell of each wall's centre is occupied.
    for g in world.obstacle_geoms:
        name = world.model.geom(g).name
        if name.startswith("wall/"):
            x, y = world.model.geom_pos[g][:2]
            assert grid.occupied[grid.world_to_cell(x, y)], name


def test_cells_touching_only_at_a_corner_are_not_connected():
    """The planner never cuts a corner, so neither does reachability."""
    occ = np.ones((6, 6), bool)
    occ[2, 2] = occ[3, 3] = False
    grid = GridMap((0.0, 0.0), 0.1, occ)
    assert grid.free[2, 2] and grid.free[3, 3]
    assert not grid.reachable_from([(2, 2)])[3, 3]
    assert grid.reachable_from([(2, 2)]).sum() == 1
    assert grid.reachable_from([(2, 2), (3, 3)]).sum() == 2
    assert np.isinf(distance_field(grid.free, (2, 2), 0.1)[3, 3])


@pytest.mark.parametrize("seed", range(5))
def test_reachability_is_where_the_wavefront_is_finite(seed):
    rng = np.random.default_rng(seed)
    grid = GridMap((0.0, 0.0), 0.1, rng.random((40, 50)) < 0.4)
    free = np.argwhere(grid.free)
    for r, c in free[rng.choice(len(free), 5, replace=False)]:
        field = distance_field(grid.free, (r, c), 0.1)
        np.testing.assert_array_equal(grid.reachable_from([(r, c)]), np.isfinite(field))
        assert grid.components[r, c] > 0
    assert not grid.reachable_from([(-1, 0), (0, 10**6)]).any(), "off-map seeds reach nothing"


def test_nearest_free_cell_of_a_point_in_the_band():
    occ = np.zeros((40, 40), bool)
    occ[:, 20] = True  # a wall at x ∈ [2.0, 2.1)
    grid = GridMap((0.0, 0.0), 0.1, occ, inflation_radius=0.32)
    assert grid.nearest_free(1.03, 1.0, 0.5) == (10, 10), "a free cell is its own"
    # 0.25 m from the wall: blocked; the nearest free cell is at x = 1.65, same row.
    row, col = grid.world_to_cell(1.8, 1.04)
    assert grid.blocked[row, col] and not grid.occupied[row, col]
    assert grid.nearest_free(1.8, 1.04, 0.5) == (10, 16)
    assert grid.nearest_free(2.3, 1.04, 0.5) == (10, 24), "on the side of the wall it is on"
    assert grid.nearest_free(1.8, 1.04, 0.1) is None, "nothing within the radius"
    assert grid.nearest_free(-5.0, 1.0, 0.5) is None, "far off the map"


def _random_sources(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    rows, cols = rng.integers(1, 70, size=2)
    return rng.random((rows, cols)) < rng.uniform(0.0, 0.25)


@pytest.mark.parametrize("seed", range(40))
def test_near_squared_is_the_distance_transform_within_its_reach(seed):
    from scipy import ndimage

    from mjsearch.planning.grid import near_squared

    sources = _random_sources(seed)
    reach = 1 + seed % 13
    d2 = near_squared(sources, reach)
    edt = ndimage.distance_transform_edt(~sources) if sources.any() else None
    near = d2 <= reach * reach
    if edt is not None:
        # The same root of the same integer: equal bit for bit within the reach.
        assert np.array_equal(np.sqrt(d2[near], dtype=float), edt[near])
        assert (edt[~near] > reach).all()
    else:
        assert not near.any()


@pytest.mark.parametrize("seed", range(40))
def test_within_reach_answers_as_the_transform_does(seed):
    from scipy import ndimage

    from mjsearch.planning.grid import within_reach

    sources = _random_sources(100 + seed)
    sources[0, 0] = True
    rng = np.random.default_rng(seed)
    cell = float(rng.choice([0.05, 0.1, 0.037]))
    radius = float(rng.uniform(0.0, 0.9))
    expected = ndimage.distance_transform_edt(~sources) * cell <= radius
    assert np.array_equal(within_reach(sources, radius, cell), expected)
    # A radius on a cell-centre distance exactly: the comparison's rounding decides,
    # as in the transform.
    radius = 3 * cell
    expected = ndimage.distance_transform_edt(~sources) * cell <= radius
    assert np.array_equal(within_reach(sources, radius, cell), expected)


def test_inflation_without_the_whole_clearance_is_the_same():
    grid = load_world("office_10").grid(robot_radius=ROBOT_RADIUS_M)
    fresh = GridMap(grid.origin, grid.resolution, grid.occupied, grid.inflation_radius)
    blocked = fresh.blocked  # from the transform cut at the radius
    assert "clearance" not in fresh.__dict__
    assert np.array_equal(blocked, fresh.clearance <= fresh.inflation_radius)
    # Derived for added obstacles, as a rebuild gives.
    extra = np.zeros(grid.shape, dtype=bool)
    extra[40:43, 60:62] = True
    extra[-1, -1] = True
    child = fresh.with_obstacles(extra)
    rebuilt = GridMap(grid.origin, grid.resolution, grid.occupied | extra, grid.inflation_radius)
    assert np.array_equal(child.blocked, rebuilt.clearance <= rebuilt.inflation_radius)
