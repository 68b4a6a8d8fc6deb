"""``TeamTravel``: the team's travel times to the region entries (s), from where each
robot stands, on the prior map or, once a robot has replanned, on its own map."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mjsearch.planning.wavefront import distance_field
from mjsearch.sim.search_world import prepare
from mjsearch.sim.team_travel import TeamTravel
from mjsearch.world.semantics import load_world


@pytest.fixture(scope="module")
def office():
    return prepare(load_world("office_06"), n_robots=2)


def test_a_replanned_robot_is_timed_on_its_own_map(office) -> None:
    """Its times are its own map's path lengths (the whole field's, to rounding) over
    the speed: a mark round one entry cuts that one off and leaves none shorter than on
    the prior map; a robot that never replanned keeps the prior map's times."""
    grid, tables = office.grid, office.tables
    entries = np.array([grid.world_to_cell(*p.entry) for p in tables.plans])
    spawns = office.world.spawns
    x, y = spawns[1].x, spawns[1].y
    rows, cols = np.indices(grid.shape)
    marked = grid.with_obstacles(np.hypot(rows - entries[0, 0], cols - entries[0, 1]) <= 4)
    team = [
        SimpleNamespace(position=(spawns[0].x, spawns[0].y), replans=0, grid=grid),
        SimpleNamespace(position=(x, y), replans=1, grid=marked),
    ]
    times = TeamTravel(office, team)()
    np.testing.assert_array_equal(times[0], tables.travel_from(spawns[0].x, spawns[0].y))
    cell = marked.world_to_cell(x, y)
    assert marked.free[cell]  # timed from the spawn's own cell, plus the way to its centre
    field = distance_field(marked.free, cell, marked.resolution)
    offset = np.hypot(*np.subtract((x, y), marked.cell_to_world(*cell)))
    expected = (field[entries[:, 0], entries[:, 1]] + offset) / tables.view.speed_mps
    assert np.isinf(times[1, 0]) and np.isinf(expected[0])
    np.testing.assert_allclose(times[1, 1:], expected[1:], rtol=1e-11)
    prior = tables.travel_from(x, y)
    assert np.all(times[1, 1:] >= prior[1:] * (1 - 1e-12))
