"""Ray casting on an occupancy grid: the planar simulator's laser and line of sight.

Rays are sampled every half cell from their start; a ray *hits* at the first sample
whose cell is occupied. The range reported is that sample's distance less a quarter
cell (the middle of the last half-cell step), so it is within a quarter cell of the
true crossing of the cell's edge. Cells off the grid are ``outside``'s value. Pure
NumPy; grids index ``(row, col)`` with row along +y and col along +x from ``origin``
(as :class:`~mjsearch.planning.grid.GridMap`). Units: metres, radians.
"""

from __future__ import annotations

import math

import numpy as np


class RayGrid:
    """Rays against ``occupied`` (bool ``(rows, cols)``, cells of ``resolution`` m from
    world ``origin``); off the grid counts as ``outside``."""

    CHUNK = 80
    """Samples per ray cast at a time by :meth:`ranges`."""
    CLEAR_STRIDE = 8
    """:meth:`clear` tries every this-many-th sample of each segment before all of them."""

    def __init__(
        self,
        occupied: np.ndarray,
        origin: tuple[float, float],
        resolution: float,
        outside: bool = True,
    ) -> None:
        # One padding cell of ``outside`` round the grid: off-grid samples index it.
        self._cells = np.pad(np.asarray(occupied, bool), 1, constant_values=outside)
        self.cells = self._cells[1:-1, 1:-1]
        """The grid's cells: a view, so that editing it edits the grid."""
        self._flat = self._cells.ravel()
        self.origin = (float(origin[0]), float(origin[1]))
        self.resolution = float(resolution)
        self.step = 0.5 * self.resolution

    def occupied_xy(self, x: float, y: float) -> bool:
        """Is the cell of the world point ``(x, y)`` occupied? (One point, no arrays.)"""
        rows, cols = self._cells.shape
        c = min(max(int(math.floor((x - self.origin[0]) / self.resolution)) + 1, 0), cols - 1)
        r = min(max(int(math.floor((y - self.origin[1]) / self.resolution)) + 1, 0), rows - 1)
        return bool(self._cells[r, c])

    def occupied_at(self, xy: np.ndarray) -> np.ndarray:
        """Per world point ``(..., 2)``: is its cell occupied (``outside`` off the grid)?"""
        xy = np.asarray(xy, dtype=float)
        if xy.ndim == 1:
            return self.occupied_at(xy[None])[0]
        return self.occupied_at_coords(xy[..., 0], xy[..., 1])

    def occupied_at_coords(self, x: np.ndarray, y: np.ndarray, on_grid: bool = False) -> np.ndarray:
        """:meth:`occupied_at` for points given as their ``x`` and ``y`` (m, two arrays
        of one shape; faster: a trailing axis of two costs NumPy a loop per point).
        ``on_grid``: the caller knows every point is on the grid (:meth:`holds`), so
        the cells need no clamping onto the padding."""
        rows, cols = self._cells.shape
        col = x - self.origin[0]
        col /= self.resolution
        row = y - self.origin[1]
        row /= self.resolution
        # Cell + 1 (the padding), clamped onto the padding: row · cols + col, flat.
        c = np.floor(col, out=col).astype(np.intp)
        c += 1
        r = np.floor(row, out=row).astype(np.intp)
        r += 1
        if not on_grid:
            np.maximum(c, 0, out=c)
            np.minimum(c, cols - 1, out=c)
            np.maximum(r, 0, out=r)
            np.minimum(r, rows - 1, out=r)
        r *= cols
        r += c
        return self._flat.take(r)

    def holds(self, x: float, y: float, radius: float) -> bool:
        """Whether every point within ``radius`` (m) of ``(x, y)`` is on the grid, a
        cell's margin to spare (rounding in the points' sums moves none off it)."""
        rows, cols = self.cells.shape
        margin = radius + self.resolution
        x0, y0 = self.origin
        return (
            x - margin >= x0
            and y - margin >= y0
            and x + margin <= x0 + cols * self.resolution
            and y + margin <= y0 + rows * self.resolution
        )

    def ranges(self, start: np.ndarray, angles: np.ndarray, max_range: float) -> np.ndarray:
        """Distance (m) from ``start`` (xy) along each of ``angles`` (rad, world) to the
        first occupied cell; ``inf`` where there is none within ``max_range``.

        The samples are taken ``CHUNK`` at a time, farther only for the rays that have
        hit nothing yet (most rays indoors end within a metre or two)."""
        angles = np.asarray(angles, float)
        if angles.size == 0:
            return np.zeros(0)
        t = np.arange(self.step, max_range + self.step, self.step)
        cos, sin = np.cos(angles)[:, None], np.sin(angles)[:, None]
        x0, y0 = (float(v) for v in np.asarray(start, float).reshape(2))
        out = np.full(len(angles), np.inf)
        going = np.arange(len(angles))  # the rays that have not hit yet
        on_grid = self.holds(x0, y0, float(t[-1]))
        for lo in range(0, len(t), self.CHUNK):
            tt = t[None, lo : lo + self.CHUNK]
            hit = self.occupied_at_coords(x0 + cos * tt, y0 + sin * tt, on_grid)
            first = np.argmax(hit, axis=1)
            ended = hit[np.arange(len(going)), first]
            out[going[ended]] = tt[0, first[ended]] - 0.5 * self.step
            going = going[~ended]
            if len(going) == 0:
                break
            cos, sin = cos[~ended], sin[~ended]
        out[out > max_range] = np.inf
        return out

    def clear(self, start: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Per end point ``(n, 2)``: does the segment from ``start`` reach it without
        crossing an occupied cell (the end's own cell excluded)?"""
        ends = np.asarray(ends, float).reshape(-1, 2)
        if len(ends) == 0:
            return np.zeros(0, bool)
        x0, y0 = (float(v) for v in np.asarray(start, float).reshape(2))
        vx, vy = ends[:, 0, None] - x0, ends[:, 1, None] - y0
        length = np.hypot(vx, vy)
        n = max(int(np.ceil(length.max() / self.step)), 1)
        frac = (np.arange(n) + 0.5) / n  # n samples per segment, spaced ≤ half a cell
        end = length - self.step  # samples past this are in the end's own cell
        on_grid = self.holds(x0, y0, float(length.max()))

        # Every CLEAR_STRIDE-th sample first: most sight lines cross a wall that those
        # already meet; only the rest take every sample.
        def blocked_at(f, vx, vy, length, end):  # an occupied sample at fractions f
            f = f[None, :]
            hit = self.occupied_at_coords(x0 + vx * f, y0 + vy * f, on_grid)
            hit &= f * length <= end
            return hit.any(axis=1)

        blocked = blocked_at(frac[self.CLEAR_STRIDE // 2 :: self.CLEAR_STRIDE], vx, vy, length, end)
        if not blocked.all():
            going = np.flatnonzero(~blocked)
            blocked[going] = blocked_at(frac, vx[going], vy[going], length[going], end[going])
        return ~blocked
