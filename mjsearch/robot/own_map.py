"""One robot's own map: the world's prior map plus the obstacles its laser has marked.

A robot starts from the prior map (a ``GridMap``, normally ``world.grid()``) and keeps
a mask of cells it has *marked*: laser hits that lie neither on a mapped obstacle nor
within ``peer_exclusion_m`` of another robot's position (robots are never marked, so
they do not linger on the map), up to ``mark_range_m`` away, each widened to the cells
within ``mark_radius_m``. Its map is ``prior.with_obstacles(marks)``, rebuilt only
when the marks change. A hit is *on the map* (known) when it lies within
``known_tolerance_m`` of an obstacle cell centre, marked cells included, or off the grid.

Units: metres; points are world xy ``(n, 2)``, cells (row, col) of the prior.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from mjsearch.planning.grid import GridMap
from mjsearch.planning.raycast import RayGrid
from mjsearch.robot.nav_config import DEFAULT_CONFIG, NavigatorConfig
from mjsearch.robot.polyline import densify


class OwnMap:
    """The prior map ``prior`` and the robot's marks on it (settings from ``config``:
    ``known_tolerance_m``, ``mark_range_m``, ``mark_radius_m``, ``peer_exclusion_m``)."""

    def __init__(self, prior: GridMap, config: NavigatorConfig = DEFAULT_CONFIG) -> None:
        self.prior = prior
        self.config = config
        self.marks = np.zeros(prior.shape, dtype=bool)
        self.version = 0
        """Counts the changes of :attr:`marks` (by :meth:`mark_hits` or from outside)."""
        self._grid = prior
        self._stale = False
        # Known cells, looked up as a ray grid's (off the grid: known); edited in place.
        known = prior.clearance <= config.known_tolerance_m
        self._known_grid = RayGrid(known, prior.origin, prior.resolution, outside=True)
        self._known = self._known_grid.cells
        r = max(int(round(config.mark_radius_m / prior.resolution)), 0)
        self._mark_struct = np.ones((2 * r + 1, 2 * r + 1), dtype=bool)

    @property
    def grid(self) -> GridMap:
        """The robot's map: the prior plus its marks."""
        if self._stale:
            # From the last map when the marks only grew (cheaper: only the new marks
            # are worked in), else from the prior; the same map either way.
            last = self._grid
            grew = not np.any(last.occupied & ~self.prior.occupied & ~self.marks)
            self._grid = (last if grew else self.prior).with_obstacles(self.marks)
            self._stale = False
        return self._grid

    def marks_changed(self) -> None:
        """Tell the map that :attr:`marks` was edited from outside (rebuild it)."""
        self._stale = True
        self.version += 1

    def is_known(self, pts: np.ndarray) -> np.ndarray:
        """Per world point: is it on the map (near a mapped or marked obstacle, or off
        the grid)?"""
        return self.is_known_at(pts[:, 0], pts[:, 1])

    def is_known_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`is_known` for points given as their ``x`` and ``y`` (m, two arrays)."""
        return self._known_grid.occupied_at_coords(x, y)

    def mark_hits(
        self, pts: np.ndarray, ranges: np.ndarray, known: np.ndarray, peers: Sequence[np.ndarray]
    ) -> np.ndarray:
        """Mark the laser hits ``pts`` (ranges ``ranges``, m; ``known`` from
        :meth:`is_known`) that are off the map, in range and clear of every robot
        position in ``peers``; the newly marked cells, ``(k, 2)`` (row, col)."""
        none = np.zeros((0, 2), dtype=int)
        unknown = ~known
        if not unknown.any():
            return none
        fresh = unknown & (ranges <= self.config.mark_range_m) & ~self._near(pts, peers)
        if not fresh.any():
            return none
        rows, cols = self.prior.world_to_cell(pts[fresh, 0], pts[fresh, 1])
        # Work on the hits' bounding box, padded by what the two dilations reach.
        pad = self._mark_struct.shape[0] // 2 + 1
        h, w = self.prior.shape
        r0, c0 = max(int(rows.min()) - pad, 0), max(int(cols.min()) - pad, 0)
        win = np.s_[r0 : min(int(rows.max()) + pad + 1, h), c0 : min(int(cols.max()) + pad + 1, w)]
        new = np.zeros(self.marks[win].shape, dtype=bool)
        new[rows - r0, cols - c0] = True
        new = ndimage.binary_dilation(new, self._mark_struct) & ~self.marks[win]
        if not new.any():
            return none
        self.marks[win] |= new
        self._known[win] |= ndimage.binary_dilation(new)
        self._stale = True
        self.version += 1
        return np.argwhere(new) + (r0, c0)

    def _near(self, pts: np.ndarray, peers: Sequence[np.ndarray]) -> np.ndarray:
        """Per point: within ``peer_exclusion_m`` of one of the positions ``peers``?"""
        near = np.zeros(len(pts), dtype=bool)
        for position in peers:
            d = pts - position
            near |= np.einsum("ij,ij->i", d, d) < self.config.peer_exclusion_m**2
        return near

    def blocking(self, cells: np.ndarray, route: np.ndarray) -> tuple[float, float] | None:
        """World xy of the first of ``cells`` (row, col) whose C-space disc (the prior's
        inflation radius) meets the polyline ``route``, else None."""
        samples = densify(route, 0.5 * self.prior.resolution)
        x, y = self.prior.cell_to_world(cells[:, 0], cells[:, 1])
        marks = np.stack([np.atleast_1d(x), np.atleast_1d(y)], axis=1)
        d2 = ((samples[:, None, :] - marks[None, :, :]) ** 2).sum(axis=2)
        hit = d2 <= self.prior.inflation_radius**2
        if not hit.any():
            return None
        k = int(np.argwhere(hit)[0][1])
        return (float(marks[k, 0]), float(marks[k, 1]))

    def obstacles_near(self, here: np.ndarray, radius: float) -> np.ndarray:
        """World xy ``(n, 2)`` of the map's obstacle cells (mapped or marked) within
        ``radius`` m of ``here``, each as its point nearest to ``here`` (its centre moved
        up to half a cell in): e.g. the corner of a door jamb that no ray hits."""
        grid = self.prior
        reach = radius + 0.5 * grid.resolution
        n = int(math.ceil(reach / grid.resolution))
        r, c = grid.world_to_cell(float(here[0]), float(here[1]))
        win = np.s_[max(r - n, 0) : r + n + 1, max(c - n, 0) : c + n + 1]
        r0, c0 = win[0].start, win[1].start
        rows, cols = np.nonzero(grid.occupied[win] | self.marks[win])
        if rows.size == 0:
            return np.zeros((0, 2))
        x, y = grid.cell_to_world(rows + r0, cols + c0)
        pts = np.column_stack([x, y])
        pts -= np.clip(pts - here, -0.5 * grid.resolution, 0.5 * grid.resolution)
        d = pts - here
        return pts[np.einsum("ij,ij->i", d, d) < radius**2]
