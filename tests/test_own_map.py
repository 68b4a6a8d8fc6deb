"""The robot's own map (no MuJoCo): which laser hits it marks, and what it tells.

Pinned: hits on a mapped wall, beyond the mark range or next to another robot are not
marked; an unknown hit is marked with the cells within the mark radius, after which it
counts as known (marked again it marks nothing new); the marked map is the prior plus
the marks; a new mark blocks a route only when its C-space disc meets it; the obstacle
cells near a point are given as their points nearest to it.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mjsearch.planning.grid import GridMap
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.own_map import OwnMap

RES = 0.05


def _room() -> GridMap:
    """A 5 m x 4 m map (5 cm cells) with a wall along x = 4.0-4.05 m."""
    occupied = np.zeros((80, 100), dtype=bool)
    occupied[:, 80] = True
    return GridMap((0.0, 0.0), RES, occupied, inflation_radius=0.3)


def _mark(own: OwnMap, pts, ranges=None, peers=()) -> np.ndarray:
    pts = np.asarray(pts, dtype=float).reshape(-1, 2)
    ranges = np.ones(len(pts)) if ranges is None else np.asarray(ranges, dtype=float)
    return own.mark_hits(pts, ranges, own.is_known(pts), [np.asarray(p) for p in peers])


def test_a_hit_on_the_mapped_wall_is_known_and_not_marked():
    own = OwnMap(_room())
    on_wall = np.array([[4.02, 2.0], [3.97, 1.0]])  # within 8 cm of a wall cell centre
    assert own.is_known(on_wall).all()
    assert len(_mark(own, on_wall)) == 0 and not own.marks.any()
    assert own.is_known(np.array([[-1.0, 2.0], [9.0, 9.0]])).all()  # off the grid


def test_an_unknown_hit_is_marked_with_its_radius_then_known():
    own = OwnMap(_room())  # mark radius 0.05 m: one cell each side
    prior_grid = own.grid
    hit = (2.025, 1.025)  # the centre of cell (20, 40)
    assert not own.is_known(np.array([hit]))[0]
    new = _mark(own, [hit])
    assert sorted(map(tuple, new)) == [(r, c) for r in (19, 20, 21) for c in (39, 40, 41)]
    assert own.marks.sum() == 9 and own.marks[20, 40]
    assert own.is_known(np.array([hit]))[0]
    assert len(_mark(own, [hit])) == 0  # nothing new
    grid = own.grid
    assert grid is not prior_grid and grid.occupied[20, 40] and not own.prior.occupied[20, 40]
    assert own.grid is grid  # kept until the marks change


def test_far_hits_and_hits_next_to_other_robots_are_not_marked():
    own = OwnMap(_room())
    cfg = own.config
    assert len(_mark(own, [(2.0, 1.0)], ranges=[cfg.mark_range_m + 0.1])) == 0
    peer = (2.0, 2.0)
    near_peer = (2.0 + 0.9 * cfg.peer_exclusion_m, 2.0)
    assert len(_mark(own, [near_peer], peers=[peer])) == 0
    assert not own.marks.any()
    assert len(_mark(own, [(2.0 + 1.1 * cfg.peer_exclusion_m, 2.0)], peers=[peer])) > 0


def test_a_zero_mark_radius_marks_the_hit_cell_only():
    config = dataclasses.replace(NavigatorConfig(), mark_radius_m=0.0)
    own = OwnMap(_room(), config)
    assert [tuple(c) for c in _mark(own, [(1.0 + 0.01, 3.0 + 0.01)])] == [(60, 20)]


def test_marks_edited_from_outside_show_after_marks_changed():
    own = OwnMap(_room())
    grid = own.grid
    own.marks[10, 10] = True
    assert own.grid is grid
    own.marks_changed()
    assert own.grid.occupied[10, 10]


def test_a_new_mark_blocks_a_route_only_when_its_disc_meets_it():
    own = OwnMap(_room())  # inflation radius 0.3 m
    route = np.array([[0.5, 1.0], [3.5, 1.0]])
    cells = np.array([[29, 40]])  # centre (2.025, 1.475): 0.475 m off the route
    assert own.blocking(cells, route) is None
    cells = np.array([[29, 40], [25, 60]])  # the second: (3.025, 1.275), 0.275 m off
    assert own.blocking(cells, route) == pytest.approx((3.025, 1.275))


def test_obstacles_near_are_the_cells_points_nearest_to_here():
    own = OwnMap(_room())
    here = np.array([3.8, 2.0])  # the wall's west face is at x = 4.0
    pts = own.obstacles_near(here, 0.35)
    assert len(pts) > 0
    np.testing.assert_allclose(pts[:, 0], 4.0)  # moved half a cell in from 4.025
    assert (np.hypot(*(pts - here).T) < 0.35).all()
    assert len(own.obstacles_near(np.array([2.0, 2.0]), 0.35)) == 0
    own.marks[40, 40] = True  # a mark counts too
    assert len(own.obstacles_near(np.array([2.0, 2.0]), 0.35)) == 1
