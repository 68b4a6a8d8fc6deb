"""Occupancy grid: the one owner of world ↔ cell conversion.

Conventions (used everywhere in the project):

- A cell is addressed as ``(row, col)``; ``row`` grows with world ``y`` and
  ``col`` with world ``x``. Arrays are indexed ``grid[row, col]``.
- Cell ``(0, 0)`` covers ``x ∈ [origin_x, origin_x + res)``,
  ``y ∈ [origin_y, origin_y + res)``; a cell's world position is its centre.
- Distances and sizes are in metres.

``occupied`` holds the obstacles as rasterised; ``blocked`` is the
configuration space of a disc robot: every cell whose centre is within the
inflation radius of an obstacle cell (or outside the map). Planners plan on
``~blocked``.

Connectivity is the planner's (``mjsearch.planning.wavefront``): a diagonal move
only when both cells beside it are free, so two free cells are connected exactly
when a 4-connected path of free cells joins them (``components``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import ndimage

Box = tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax), metres


@dataclass(frozen=True, eq=False)
class GridMap:
    """A 2-D occupancy grid with C-space inflation.

    Attributes:
        origin: world ``(x, y)`` of the lower-left corner of cell ``(0, 0)``, m.
        resolution: cell edge length, m.
        occupied: ``(rows, cols)`` bool, True where an obstacle covers the cell.
        inflation_radius: radius of the robot used for ``blocked``, m.
    """

    origin: tuple[float, float]
    resolution: float
    occupied: np.ndarray
    inflation_radius: float = 0.0

    def __post_init__(self) -> None:
        if self.resolution <= 0:
            raise ValueError(f"GridMap resolution must be > 0 m, got {self.resolution}")
        if self.inflation_radius < 0:
            raise ValueError(f"inflation radius must be ≥ 0 m, got {self.inflation_radius}")
        occ = np.asarray(self.occupied, dtype=bool)
        if occ.ndim != 2:
            raise ValueError(f"occupied must be a 2-D array, got shape {occ.shape}")
        occ = occ.copy()
        occ.setflags(write=False)
        object.__setattr__(self, "occupied", occ)

    # -- derived arrays (computed on first use, read-only) ---------------------
    @functools.cached_property
    def clearance(self) -> np.ndarray:
        """Distance (m) from each cell centre to the nearest obstacle cell centre; the
        map border counts as an obstacle, so nothing plans off the map."""
        padded = np.pad(~self.occupied, 1, constant_values=False)
        dist = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * self.resolution
        dist.setflags(write=False)
        return dist

    def clearance_in(self, rows: slice, cols: slice, reach: float) -> np.ndarray:
        """``clearance[rows, cols]`` (m), exact where it is at most ``reach`` (m), above
        ``reach`` elsewhere: from a distance transform near the window
        (``distance_near``), not of the whole map (unless the whole map's clearance is
        at hand already)."""
        if "clearance" in self.__dict__:
            return self.clearance[rows, cols]
        pad = int(np.ceil(reach / self.resolution)) + 1
        dist = distance_near(~self.occupied, rows, cols, pad, border=True)
        if dist is None:  # nothing within reach
            r0, r1, _ = rows.indices(self.shape[0])
            c0, c1, _ = cols.indices(self.shape[1])
            return np.full((r1 - r0, c1 - c0), np.inf)
        return dist * self.resolution

    @functools.cached_property
    def blocked(self) -> np.ndarray:
        """Cells a robot centre may not occupy: within ``inflation_radius`` of an obstacle
        (``clearance <= inflation_radius``; from a transform that reaches that far only,
        unless the whole ``clearance`` is at hand)."""
        if "clearance" in self.__dict__:
            blocked = self.clearance <= self.inflation_radius
        else:
            sources = np.pad(self.occupied, 1, constant_values=True)
            blocked = within_reach(sources, self.inflation_radius, self.resolution)[1:-1, 1:-1]
        blocked.setflags(write=False)
        return blocked

    @functools.cached_property
    def free(self) -> np.ndarray:
        """C-space free cells (``~blocked``, read-only), what planners plan on."""
        free = ~self.blocked
        free.setflags(write=False)
        return free

    # -- shape ---------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return self.occupied.shape  # type: ignore[return-value]

    @property
    def extent(self) -> Box:
        """World bounds ``(xmin, ymin, xmax, ymax)`` of the grid, m."""
        rows, cols = self.shape
        x0, y0 = self.origin
        return (x0, y0, x0 + cols * self.resolution, y0 + rows * self.resolution)

    def inflated(self, radius: float) -> GridMap:
        """The same obstacles with another inflation radius (m)."""
        return GridMap(self.origin, self.resolution, self.occupied, radius)

    def with_obstacles(self, extra: np.ndarray) -> GridMap:
        """A new map whose obstacles are this map's plus ``extra`` (bool cells).

        If this map's ``blocked`` is at hand, the new one's is derived from it near the
        new obstacle cells (the same cells a full rebuild gives: a cell's clearance is
        the smaller of its old one and its distance to the new cells); ``clearance``
        is computed in full only when asked for."""
        child = GridMap(self.origin, self.resolution, self.occupied | extra, self.inflation_radius)
        new = np.asarray(extra, dtype=bool) & ~self.occupied
        if "blocked" in self.__dict__ and new.any():
            child.__dict__["blocked"] = self._blocked_with(new)
        return child

    def _blocked_with(self, new: np.ndarray) -> np.ndarray:
        """``blocked`` of this map plus the obstacle cells ``new``."""
        pad = int(np.ceil(self.inflation_radius / self.resolution)) + 1
        rows, cols = np.nonzero(new)
        h, w = self.shape
        win = np.s_[
            max(int(rows.min()) - pad, 0) : min(int(rows.max()) + pad + 1, h),
            max(int(cols.min()) - pad, 0) : min(int(cols.max()) + pad + 1, w),
        ]
        blocked = self.blocked.copy()
        blocked[win] |= within_reach(new[win], self.inflation_radius, self.resolution)
        blocked.setflags(write=False)
        return blocked

    # -- conversion ------------------------------------------------------------
    def world_to_cell(self, x: float | np.ndarray, y: float | np.ndarray):
        """World point(s) (m) → ``(row, col)`` integer cell(s); may lie off the map."""
        col = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        if col.ndim == 0:
            return int(row), int(col)
        return row, col

    def cell_to_world(self, row: int | np.ndarray, col: int | np.ndarray):
        """Cell(s) → world ``(x, y)`` of the cell centre(s), m."""
        x = self.origin[0] + (np.asarray(col) + 0.5) * self.resolution
        y = self.origin[1] + (np.asarray(row) + 0.5) * self.resolution
        if np.ndim(x) == 0:
            return float(x), float(y)
        return x, y

    def lookup(self, mask: np.ndarray, x: np.ndarray, y: np.ndarray, outside: bool) -> np.ndarray:
        """``mask`` (a ``(rows, cols)`` array over this grid) at world points ``x``,
        ``y`` (m, 1-D), ``outside`` where a point lies off the map."""
        row, col = self.world_to_cell(np.atleast_1d(x), np.atleast_1d(y))
        row, col = row.astype(np.intp, copy=False), col.astype(np.intp, copy=False)
        rows, cols = self.shape
        # Negative indices wrap to huge unsigned ones: one comparison per axis.
        inside = (row.view(np.uintp) < rows) & (col.view(np.uintp) < cols)
        out = np.full(row.shape, outside, dtype=mask.dtype)
        out[inside] = mask[row[inside], col[inside]]
        return out

    def contains(self, row: int, col: int) -> bool:
        """Whether ``(row, col)`` lies on the map."""
        rows, cols = self.shape
        return 0 <= row < rows and 0 <= col < cols

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """World ``x`` (per column) and ``y`` (per row) of all cell centres, m."""
        return cell_centres(self.shape, self.origin, self.resolution)

    # -- regions -------------------------------------------------------------
    def box_mask(self, boxes: Iterable[Box]) -> np.ndarray:
        """Cells whose centre lies in any of the axis-aligned ``boxes`` (bool)."""
        return box_mask(self.shape, self.origin, self.resolution, boxes)

    # -- connectivity ----------------------------------------------------------
    @cached_property
    def components(self) -> np.ndarray:
        """``(rows, cols)`` int: the label (≥ 1) of each free cell's connected component
        under the planner's moves (4-connected, see the module doc), 0 on blocked cells."""
        labels, _ = ndimage.label(self.free)
        labels.setflags(write=False)
        return labels

    def component_of(self, row: int, col: int) -> int:
        """Component label of a cell (0 when blocked or off the map)."""
        return int(self.components[row, col]) if self.contains(row, col) else 0

    def reachable_from(self, cells: Sequence[tuple[int, int]]) -> np.ndarray:
        """C-space free cells connected to any of ``cells`` by the planner's moves
        (bool ``(rows, cols)``); blocked or off-map seeds reach nothing."""
        seeds = {self.component_of(r, c) for r, c in cells} - {0}
        return np.isin(self.components, sorted(seeds)) if seeds else np.zeros(self.shape, bool)

    def first_of_each_component(self, cells: Sequence[tuple[int, int]]) -> tuple[int, ...]:
        """Indices into ``cells`` of the first cell of each component they touch, in
        order (blocked or off-map cells are skipped)."""
        seen: set[int] = set()
        out = []
        for k, (r, c) in enumerate(cells):
            label = self.component_of(r, c)
            if label and label not in seen:
                seen.add(label)
                out.append(k)
        return tuple(out)

    def nearest_free(self, x: float, y: float, radius_m: float) -> tuple[int, int] | None:
        """The free cell for a robot at ``(x, y)`` (m): its own cell when free, else
        the free cell whose centre is nearest, within ``radius_m`` m (ties: lowest
        ``(row, col)``); None when there is none (the point may lie off the map)."""
        row, col = self.world_to_cell(x, y)
        if self.contains(row, col) and self.free[row, col]:
            return row, col
        n = int(np.ceil(radius_m / self.resolution)) + 1
        rows, cols = self.shape
        r0, r1 = max(row - n, 0), min(row + n + 1, rows)
        c0, c1 = max(col - n, 0), min(col + n + 1, cols)
        if r0 >= r1 or c0 >= c1:
            return None
        xs, ys = self.cell_centres()
        d = np.hypot(xs[None, c0:c1] - x, ys[r0:r1, None] - y)
        d[~self.free[r0:r1, c0:c1]] = np.inf
        r, c = np.unravel_index(int(np.argmin(d)), d.shape)
        if not d[r, c] <= radius_m:
            return None
        return r0 + int(r), c0 + int(c)


def distance_near(
    free: np.ndarray, rows: slice, cols: slice, pad: int, border: bool
) -> np.ndarray | None:
    """Distance (cells) from each cell of ``free[rows, cols]`` to the nearest False cell
    of ``free`` (with ``border``, the cells just off the array count as False too), from
    the window widened by ``pad`` cells (``near_squared``): exact where that cell lies
    within ``pad`` cells (it is then inside the widened window), above ``pad``
    elsewhere. None when the widened window holds no False cell."""
    h, w = free.shape
    r0, r1, _ = rows.indices(h)
    c0, c1, _ = cols.indices(w)
    top, bottom = max(r0 - pad, 0), min(r1 + pad, h)
    left, right = max(c0 - pad, 0), min(c1 + pad, w)
    edges = (
        (int(border and top == 0), int(border and bottom == h)),
        (int(border and left == 0), int(border and right == w)),
    )
    crop = np.pad(free[top:bottom, left:right], edges, constant_values=False)
    if crop.all():
        return None
    dr, dc = r0 - top + edges[0][0], c0 - left + edges[1][0]
    d2 = near_squared(~crop, pad)[dr : dr + r1 - r0, dc : dc + c1 - c0]
    return np.sqrt(d2, dtype=float)


def near_squared(sources: np.ndarray, reach: int) -> np.ndarray:
    """Squared distance (cells², integers) from each cell of ``sources`` (bool, 2-D) to
    its nearest True cell: exact where it is at most ``reach``², above ``reach``²
    elsewhere (so too where there is no True cell).

    SciPy's Euclidean distance transform cut at a reach: per row, the distance along the
    row to the nearest source (two running extrema); then per cell the least
    ``dr² + h²`` over the rows within ``reach`` above and below it, one of which holds
    the nearest source if it is within reach. The root of it is
    ``distance_transform_edt(~sources)`` bit for bit wherever that is at most
    ``reach`` (the transform takes the root of the same integer), at a few times less
    cost for the reaches that planning asks about (a robot's radius, a margin).
    """
    h, w = sources.shape
    big = reach + 1
    # Small integers are quicker: columns (less reach) ± the reach, and (reach + 1)²
    # plus reach² must fit.
    at = np.int16 if w + 2 * big < 2**15 else np.int64
    kind = np.int16 if reach <= 120 else np.int64
    idx = np.arange(w, dtype=at)
    left = np.where(sources, idx, at(-big))
    np.maximum.accumulate(left, axis=1, out=left)
    right = np.where(sources[:, ::-1], idx[::-1], at(w + big))
    np.minimum.accumulate(right, axis=1, out=right)
    along = idx - left  # to the nearest source on the left, then either side
    np.minimum(along, right[:, ::-1] - idx, out=along)
    np.minimum(along, big, out=along)
    h2 = along.astype(kind, copy=False)
    h2 *= h2
    d2 = h2.copy()
    for dr in range(1, min(reach, h - 1) + 1):
        off = kind(dr * dr)
        np.minimum(d2[dr:], h2[:-dr] + off, out=d2[dr:])
        np.minimum(d2[:-dr], h2[dr:] + off, out=d2[:-dr])
    return d2


def within_reach(sources: np.ndarray, radius: float, cell_size: float) -> np.ndarray:
    """Per cell of ``sources`` (bool, 2-D): is it within ``radius`` (m) of a True cell,
    cells of ``cell_size`` m? The answer of
    ``distance_transform_edt(~sources) * cell_size <= radius``, bit for bit (the same
    root of the same integer, times the same cell size), from ``near_squared``."""
    reach = int(math.ceil(radius / cell_size)) + 1
    squares = np.arange(reach * reach + 1)
    inside = np.flatnonzero(np.sqrt(squares, dtype=float) * cell_size <= radius)
    if len(inside) == 0:
        return np.zeros(sources.shape, dtype=bool)
    return near_squared(sources, reach) <= inside[-1]  # a prefix: the root is monotone


def box_mask(
    shape: tuple[int, int], origin: Sequence[float], resolution: float, boxes: Iterable[Box]
) -> np.ndarray:
    """Cells of a ``shape`` grid (lower-left corner ``origin``, cells of ``resolution``
    m) whose centre lies in any of the axis-aligned ``boxes``: in
    ``[xmin, xmax) × [ymin, ymax)`` (bool)."""
    xs, ys = cell_centres(shape, origin, resolution)
    mask = np.zeros(shape, dtype=bool)
    for xmin, ymin, xmax, ymax in boxes:
        c0, c1 = np.searchsorted(xs, [xmin, xmax])
        r0, r1 = np.searchsorted(ys, [ymin, ymax])
        mask[r0:r1, c0:c1] = True
    return mask


def cell_centres(
    shape: tuple[int, int], origin: Sequence[float], resolution: float
) -> tuple[np.ndarray, np.ndarray]:
    """World ``x`` (per column) and ``y`` (per row) of the cell centres of a ``shape``
    grid with lower-left corner ``origin`` and cells of ``resolution``, m."""
    rows, cols = shape
    xs = origin[0] + (np.arange(cols) + 0.5) * resolution
    ys = origin[1] + (np.arange(rows) + 0.5) * resolution
    return xs, ys
