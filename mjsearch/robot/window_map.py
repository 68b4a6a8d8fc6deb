"""A square window of a robot's map with other robots drawn in, for local plans.

The window is a small ``GridMap`` (the same resolution and inflation radius) centred
on a point; other robots are added as discs and the routes of robots that go first as
bands, both as obstacles, before the window's C-space inflation. Units: metres.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np

from mjsearch.planning.grid import GridMap, cell_centres, within_reach
from mjsearch.robot.polyline import densify
from mjsearch.robot.route_planner import RoutePlanner, nearest_cell, waypoints


class WindowMap:
    """The cells of ``grid`` within ``half_m`` (m, a square) of ``centre`` (world xy)."""

    def __init__(self, grid: GridMap, centre: np.ndarray, half_m: float) -> None:
        n = int(math.ceil(half_m / grid.resolution))
        r, c = grid.world_to_cell(float(centre[0]), float(centre[1]))
        self.r0, self.c0 = max(r - n, 0), max(c - n, 0)
        self.r1, self.c1 = min(r + n + 1, grid.shape[0]), min(c + n + 1, grid.shape[1])
        self.occupied = grid.occupied[self.r0 : self.r1, self.c0 : self.c1].copy()
        self.grid = grid
        x0, y0 = grid.cell_to_world(self.r0, self.c0)
        self.origin = (x0 - 0.5 * grid.resolution, y0 - 0.5 * grid.resolution)
        self._map: GridMap | None = None

    @property
    def map(self) -> GridMap:
        """The window as a ``GridMap`` (inflated), with what was added so far."""
        if self._map is None:
            g = self.grid
            self._map = GridMap(self.origin, g.resolution, self.occupied, g.inflation_radius)
        return self._map

    def _centres(self) -> tuple[np.ndarray, np.ndarray]:
        """World x of the window's columns and y of its rows (cell centres), m."""
        return cell_centres(self.occupied.shape, self.origin, self.grid.resolution)

    def add_discs(self, centres, radius: float) -> None:
        """Make the cells within ``radius`` (m) of each of ``centres`` obstacles."""
        xs, ys = self._centres()
        for px, py in centres:
            self.occupied |= (xs[None, :] - px) ** 2 + (ys[:, None] - py) ** 2 <= radius**2
        self._map = None

    def add_bands(self, routes, radius: float) -> None:
        """Make the cells within ``radius`` (m) of each polyline of ``routes`` obstacles."""
        pts = [densify(r, self.grid.resolution, box=self.box()) for r in routes if len(r)]
        if pts:
            self.occupied |= ~self.far_from(np.vstack(pts), radius)
            self._map = None

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """World xy corners of a box a cell wider all round than the window: every point
        whose cell is in the window lies within it."""
        res = self.grid.resolution
        h, w = self.occupied.shape
        lo = np.array(self.origin) - res
        return lo, lo + res * np.array([w + 2, h + 2])

    def far_from(self, pts: np.ndarray, radius: float) -> np.ndarray:
        """Per window cell: is it farther than ``radius`` (m) from every point (world
        xy, snapped to cell centres)?"""
        res = self.grid.resolution
        cols = np.floor((pts[:, 0] - self.origin[0]) / res).astype(int)
        rows = np.floor((pts[:, 1] - self.origin[1]) / res).astype(int)
        h, w = self.occupied.shape
        inside = (rows >= 0) & (cols >= 0) & (rows < h) & (cols < w)
        if not inside.any():
            return np.ones((h, w), dtype=bool)
        points = np.zeros((h, w), dtype=bool)
        points[rows[inside], cols[inside]] = True
        return ~within_reach(points, radius, res)

    def cell(self, x: float, y: float) -> tuple[int, int] | None:
        """The window cell of (x, y), or None outside the window."""
        cell = self.map.world_to_cell(x, y)
        return cell if self.map.contains(*cell) else None

    def key(self, start: np.ndarray, goal: np.ndarray) -> tuple:
        """What :meth:`plan` depends on, besides the planner and the map's resolution,
        inflation and origin: the window's place and content, ``start`` and ``goal``."""
        digest = hashlib.blake2b(np.packbits(self.occupied).tobytes(), digest_size=16)
        return (
            self.r0,
            self.c0,
            self.occupied.shape,
            digest.digest(),
            np.asarray(start, float).tobytes(),
            np.asarray(goal, float).tobytes(),
        )

    def plan(self, planner: RoutePlanner, start: np.ndarray, goal: np.ndarray) -> np.ndarray | None:
        """Waypoints from ``start`` to ``goal`` on the window's free space, or None."""
        free = self.map.free
        s = self.cell(float(start[0]), float(start[1]))
        g = self.cell(float(goal[0]), float(goal[1]))
        if s is None or g is None or not free[g]:
            return None
        if not free[s]:
            s = nearest_cell(self.map, float(start[0]), float(start[1]), 0.3, free)
            if s is None:
                return None
        if self.map.component_of(*s) != self.map.component_of(*g):
            # No path (the others shut the way): what the planner would find, without
            # a distance field (a blocked route waits through several such checks).
            return None
        cells = planner.cells(free, s, g)
        if cells is None:
            return None
        return waypoints(self.map, cells, tuple(start), tuple(goal))
