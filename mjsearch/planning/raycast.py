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
        rows, cols = self._cells.shape
        col = xy[..., 0] - self.origin[0]
        col /= self.resolution
        row = xy[..., 1] - self.origin[1]
        row /= self.resolution
        # Cell + 1 (the padding), clamped onto the padding: row · cols + col, flat.
        c = np.floor(col, out=col).astype(np.intp)
        c += 1
        np.maximum(c, 0, out=c)
        np.minimum(c, cols - 1, out=c)
        r = np.floor(row, out=row).astype(np.intp)
        r += 1
        np.maximum(r, 0, out=r)
        np.minimum(r, rows - 1, out=r)
        r *= cols
        r += c
        return self._flat.take(r)

    def ranges(self, start: np.ndarray, angles: np.ndarray, max_range: float) -> np.ndarray:
        """Distance (m) from ``start`` (xy) along each of ``angles`` (rad, world) to the
        first occupied cell; ``inf`` where there is none within ``max_range``.

        The samples are taken ``CHUNK`` at a time, farther only for the rays that have
        hit nothing yet (most rays indoors end within a metre or two)."""
        angles = np.asarray(angles, float)
        if angles.size == 0:
            return np.zeros(0)
        t = np.arange(self.step, max_range + self.step, self.step)
        dirs = np.stack([np.cos(angles), np.sin(angles)], axis=1)
        origin = np.asarray(start, float)[None, None, :]
        out = np.full(len(angles), np.inf)
        going = np.arange(len(angles))  # the rays that have not hit yet
        for lo in range(0, len(t), self.CHUNK):
            tt = t[lo : lo + self.CHUNK]
            hit = self.occupied_at(origin + dirs[going][:, None, :] * tt[None, :, None])
            first = np.argmax(hit, axis=1)
            ended = hit[np.arange(len(going)), first]
            out[going[ended]] = tt[first[ended]] - 0.5 * self.step
            going = going[~ended]
            if len(going) == 0:
                break
        out[out > max_range] = np.inf
        return out

    def clear(self, start: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Per end point ``(n, 2)``: does the segment from ``start`` reach it without
        crossing an occupied cell (the end's own cell excluded)?"""
        ends = np.asarray(ends, float).reshape(-1, 2)
        if len(ends) == 0:
            return np.zeros(0, bool)
        vec = ends - np.asarray(start, float)
        length = np.hypot(vec[:, 0], vec[:, 1])
        n = max(int(np.ceil(length.max() / self.step)), 1)
        frac = (np.arange(n) + 0.5) / n  # n samples per segment, spaced ≤ half a cell
        blocked = np.zeros(len(ends), dtype=bool)
        going = np.arange(len(ends))  # the segments not proven blocked yet
        # Every CLEAR_STRIDE-th sample first: most sight lines cross a wall that those
        # already meet; the rest take every sample.
        for f in (frac[self.CLEAR_STRIDE // 2 :: self.CLEAR_STRIDE], frac):
            pts = start[None, None, :] + vec[going][:, None, :] * f[None, :, None]
            inside = f[None, :] * length[going, None] <= length[going, None] - self.step
            hit = np.any(self.occupied_at(pts) & inside, axis=1)
            blocked[going[hit]] = True
            going = going[~hit]
            if len(going) == 0:
                break
        return ~blocked
