"""``t_n^i``: each robot's travel time (s) to every region's entry, from where it stands."""

from __future__ import annotations

import math

import numpy as np

from mjsearch.planning.regions import SNAP_RADIUS_M
from mjsearch.planning.wavefront import path_lengths
from mjsearch.sim.search_world import SearchWorld


class TeamTravel:
    """Called with no arguments: the ``(N, J)`` travel times of the team now (s).

    A robot whose path an unknown obstacle has blocked (it replanned) gets the path
    lengths from its cell to every entry over its own map with its marks (moves are
    symmetric; ``path_lengths``, not a whole field); the others use the
    world's precomputed fields, since marks that never blocked a path do not change
    the shortest paths' lengths enough to matter for a decision. Either way a robot
    whose centre lies in its map's C-space band (open floor near a wall) is timed
    from the nearest free cell, plus the distance to it. Each robot's path lengths are
    divided by its own speed: the tables' nominal times times ``scale[k]`` (nominal /
    its speed, ``heterogeneous.speed_scale``).

    Args:
        search: the world's tables.
        navigators: the team's navigators (``position``, ``replans``, ``grid``).
        scale: ``(N,)`` factor on each robot's times; None: all at the nominal speed.
    """

    def __init__(self, search: SearchWorld, navigators, scale: np.ndarray | None = None) -> None:
        self.tables = search.tables
        self.navigators = navigators
        self.scale = None if scale is None else [float(x) for x in scale]
        grid, plans = search.grid, self.tables.plans
        self._entry_cells = np.array([grid.world_to_cell(*p.entry) for p in plans])
        self._fields: dict = {}  # (robot, replans, cell) → path lengths to the entries, m

    def __call__(self) -> np.ndarray:
        tables = self.tables
        rows = []
        for k, navigator in enumerate(self.navigators):
            x, y = navigator.position
            if navigator.replans == 0:
                rows.append(tables.travel_from(x, y))
                continue
            grid = navigator.grid
            cell = grid.nearest_free(x, y, SNAP_RADIUS_M)  # as travel_from, on its own map
            if cell is None:
                rows.append(np.full(len(self._entry_cells), np.inf))
                continue
            key = (k, navigator.replans, cell)  # the map as of the robot's last replan
            if key not in self._fields:
                self._fields = {kk: v for kk, v in self._fields.items() if kk[0] != k}
                entries = self._entry_cells
                self._fields[key] = path_lengths(grid.free, cell, entries, grid.resolution)
            offset = math.dist((x, y), grid.cell_to_world(*cell))
            rows.append((self._fields[key] + offset) / tables.view.speed_mps)
        if self.scale is not None:  # robot k's own speed: nominal times × nominal / v_k
            rows = [row * s for row, s in zip(rows, self.scale, strict=True)]
        return np.stack(rows)
