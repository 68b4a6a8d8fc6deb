"""Regions on the grid: entry points, coverage plans, travel-time matrices, region graph.

Pure NumPy/SciPy/networkx: the inputs are a :class:`GridMap` and the regions'
boxes, so a real robot stack can build the same tables from its own map.

**Coverage.** A region is covered when the camera has seen (within its field
of view and ``view.max_range_m``, with line of sight over the obstacles) at
least ``view.coverage`` of the region's free floor cells. Viewpoints are
chosen greedily from a lattice of reachable cells in the region: each pick is
the viewpoint that sees most of the still unseen cells, seen by turning the
robot in place through the arc that holds them. Visibility from a viewpoint is
found by casting ``view.rays`` rays over the raw occupancy grid, so walls and
furniture hide what is behind them. The default detection range, 5 m, is where
a 0.3 m target still spans about 17 × 29 pixels at 320 × 240 with a 45° fovy.

**Times** (SEARCH_SPEC "Times"): ``t_n^i`` = wavefront path length from robot
``i`` to ``n``'s entry / nominal speed; ``t_cn`` = coverage path length /
speed + total turning / turn rate; ``t_{n→m}`` = path length from the end of
``n``'s coverage plan to ``m``'s entry / speed. A robot whose centre stands in
the C-space band of its map (open floor near a wall, blocked for planning) is
timed from the nearest free cell within ``SNAP_RADIUS_M``, plus the straight line
to that cell's centre, as its navigator plans.

**Several starts** (a team's spawns, spawn 0 first): the free space the team can
reach is the union of their components; a region's entry is chosen along the
wavefront from the first start that reaches the region, and coverage plans use
that union.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import networkx as nx
import numpy as np
from scipy import ndimage

from mjsearch.planning.grid import Box, GridMap
from mjsearch.planning.portable_math import atan2, ray_index_table
from mjsearch.planning.wavefront import distance_field

TWO_PI = 2.0 * np.pi
SNAP_RADIUS_M = 0.5
"""How far from a point ``travel_from`` looks for a free cell, m: farther than any
robot centre that touches no obstacle stands from free space (the band is one
inflation radius deep), and the navigator's own ``stand_search_m``."""
Point = tuple[float, float]


@dataclass(frozen=True, kw_only=True)
class ViewModel:
    """What the camera sees and how fast the robot moves.

    Attributes:
        hfov_rad: horizontal field of view (320 × 240 at fovy 45° → 57.8°).
        min_range_m: closer than this a target leaves the frame (the camera is
            0.33 m up, 0.5 m tall targets).
        max_range_m: detection range.
        coverage: fraction of the region's free floor cells that must be seen.
        rays: rays cast per viewpoint for visibility.
        lattice_m: spacing of candidate viewpoints.
        speed_mps: nominal speed.
        turn_rate_radps: nominal turn rate.
    """

    hfov_rad: float = 2.0 * math.atan(math.tan(math.radians(22.5)) * 4.0 / 3.0)
    min_range_m: float = 0.6
    max_range_m: float = 5.0
    coverage: float = 0.97
    rays: int = 360
    lattice_m: float = 0.5
    speed_mps: float = 0.5
    turn_rate_radps: float = np.radians(90.0)


@dataclass(frozen=True)
class Viewpoint:
    """Stand at ``(x, y)`` (m), turn to ``heading_start`` then sweep by ``sweep`` rad
    (positive: counter-clockwise) so the camera passes over the cells it covers."""

    x: float
    y: float
    heading_start: float
    sweep: float


@dataclass(frozen=True)
class CoveragePlan:
    """How one region is searched: the entry point and the viewpoints in order."""

    region: str
    entry: tuple[float, float]
    viewpoints: tuple[Viewpoint, ...]
    path_length_m: float
    turning_rad: float
    seen_fraction: float

    @property
    def exit(self) -> tuple[float, float]:
        """Where the plan ends, m."""
        last = self.viewpoints[-1] if self.viewpoints else None
        return (last.x, last.y) if last else self.entry

    def duration(self, view: ViewModel) -> float:
        """``t_cn``: path length / speed + turning / turn rate, s."""
        return self.path_length_m / view.speed_mps + self.turning_rad / view.turn_rate_radps


@lru_cache(maxsize=8)
def _ray_fan(
    rays: int, max_range_cells: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Angles, step lengths and integer cell offsets ``(rays, steps)`` of a ray fan.

    One-cell steps: a ray through an obstacle at least two cells thick (every
    wall at 5 cm) always samples one of its cells.
    """
    angles = np.linspace(0.0, TWO_PI, rays, endpoint=False)
    steps = np.arange(1.0, max_range_cells + 1.0, 1.0)
    d_row = np.floor(0.5 + np.outer(np.sin(angles), steps)).astype(np.intp)
    d_col = np.floor(0.5 + np.outer(np.cos(angles), steps)).astype(np.intp)
    return angles, steps, d_row, d_col


def visible_cells(
    occupied: np.ndarray,
    cell: tuple[int, int],
    max_range_cells: float,
    rays: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Free distance (cells) along each of ``rays`` directions from ``cell``.

    ``occupied`` may be padded: cells off the array count as occupied. Returns
    ``(angles, reach)``: ray angles (rad, from +col towards +row) and the
    distance to the first occupied cell (at most ``max_range_cells``).
    """
    n = int(np.ceil(max_range_cells))
    angles, steps, d_row, d_col = _ray_fan(rays, n)
    padded = _padded(occupied, n)
    hit = padded[cell[0] + n + d_row, cell[1] + n + d_col]
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(steps))
    reach = np.where(first < len(steps), steps[np.minimum(first, len(steps) - 1)] - 1.0, steps[-1])
    return angles, np.minimum(reach, max_range_cells)


_PAD_CACHE: dict = {}


def _padded(occupied: np.ndarray, n: int) -> np.ndarray:
    """``occupied`` with an ``n``-cell occupied border, cached for the last map."""
    key = (id(occupied), occupied.shape, n)
    if _PAD_CACHE.get("key") != key:
        _PAD_CACHE["key"] = key
        _PAD_CACHE["value"] = np.pad(occupied, n, constant_values=True)
        _PAD_CACHE["ref"] = occupied  # keeps id() valid while cached
    return _PAD_CACHE["value"]


def _seen_mask(targets_rc, cell, angles, reach, min_cells, max_cells) -> np.ndarray:
    d_row = targets_rc[:, 0] - cell[0]
    d_col = targets_rc[:, 1] - cell[1]
    dist = np.hypot(d_row, d_col)
    n = int(np.ceil(max_cells))  # offsets beyond it fail the range test anyway
    table = ray_index_table(len(angles), n)
    ray = table[np.clip(d_row, -n, n) + n, np.clip(d_col, -n, n) + n]
    return (dist >= min_cells) & (dist <= max_cells) & (dist <= reach[ray])


def _arc(bearings: np.ndarray) -> tuple[float, float]:
    """Smallest arc ``(start, length)`` (rad, counter-clockwise) holding all bearings."""
    b = np.sort(np.mod(bearings, TWO_PI))
    gaps = np.diff(np.r_[b, b[0] + TWO_PI])
    widest = int(np.argmax(gaps))
    start = b[(widest + 1) % len(b)]
    return float(start), float(TWO_PI - gaps[widest])


def floor_cells(grid: GridMap, boxes: Sequence[Box]) -> np.ndarray:
    """Free (not occupied) floor cells of a region, ``(K, 2)`` ``(row, col)``."""
    return np.argwhere(grid.box_mask(boxes) & ~grid.occupied)


def plan_coverage(
    grid: GridMap,
    region: str,
    boxes: Sequence[Box],
    entry: tuple[float, float],
    reachable: np.ndarray,
    view: ViewModel = ViewModel(),
) -> CoveragePlan:
    """Greedy coverage plan of one region from its entry point (see module doc)."""
    res = grid.resolution
    targets = floor_cells(grid, boxes)
    mask = grid.box_mask(boxes) & reachable
    step = max(int(round(view.lattice_m / res)), 1)
    candidates = np.argwhere(mask)
    lattice = candidates[(candidates[:, 0] % step == 0) & (candidates[:, 1] % step == 0)]
    entry_cell = np.array(grid.world_to_cell(*entry))
    candidates = np.vstack([entry_cell[None], lattice]) if len(lattice) else entry_cell[None]
    max_cells, min_cells = view.max_range_m / res, view.min_range_m / res
    seen_by = np.zeros((len(candidates), len(targets)), dtype=bool)
    for k, cell in enumerate(candidates):
        angles, reach = visible_cells(grid.occupied, tuple(cell), max_cells, view.rays)
        seen_by[k] = _seen_mask(targets, cell, angles, reach, min_cells, max_cells)

    unseen = np.ones(len(targets), dtype=bool)
    need = int(np.ceil(view.coverage * len(targets)))
    chosen: list[int] = []
    while len(targets) - unseen.sum() < need:
        gain = (seen_by & unseen).sum(axis=1)
        best = int(np.argmax(gain))
        if gain[best] == 0:
            break
        chosen.append(best)
        unseen &= ~seen_by[best]
    order = _tour(candidates, chosen, entry_cell)
    viewpoints, turning, length = [], 0.0, 0.0
    heading = None
    position = entry_cell
    newly_unseen = np.ones(len(targets), dtype=bool)
    for k in order:
        cell = candidates[k]
        new = seen_by[k] & newly_unseen
        newly_unseen &= ~seen_by[k]
        bearings = atan2(targets[new, 0] - cell[0], targets[new, 1] - cell[1])
        start, arc = _arc(bearings) if len(bearings) else (0.0, 0.0)
        sweep = max(arc - view.hfov_rad, 0.0)
        heading_start = start + min(view.hfov_rad, arc) / 2
        length += _sub_path_length(grid, position, cell, reachable)
        moves = bool((cell != position).any())
        travel_heading = math.atan2(cell[0] - position[0], cell[1] - position[1])
        if moves and heading is not None:
            turning += abs(_wrap(travel_heading - heading))  # face the next viewpoint
        if moves or heading is not None:
            arrive = travel_heading if moves else heading
            turning += abs(_wrap(heading_start - arrive)) + sweep
        else:  # at the entry, facing wherever the robot came from: π/2 on average
            turning += np.pi / 2 + sweep
        heading = heading_start + sweep
        x, y = grid.cell_to_world(int(cell[0]), int(cell[1]))
        viewpoints.append(Viewpoint(x, y, _wrap(heading_start), sweep))
        position = cell
    seen = 1.0 - unseen.sum() / max(len(targets), 1)
    return CoveragePlan(region, entry, tuple(viewpoints), length, turning, float(seen))


def _wrap(angle: float) -> float:
    return float((angle + np.pi) % TWO_PI - np.pi)


def _tour(candidates: np.ndarray, chosen: list[int], start: np.ndarray) -> list[int]:
    """Nearest-neighbour order of the chosen viewpoints from ``start``."""
    left, order, here = list(chosen), [], start
    while left:
        d = [np.hypot(*(candidates[k] - here)) for k in left]
        k = left.pop(int(np.argmin(d)))
        order.append(k)
        here = candidates[k]
    return order


def _sub_path_length(grid: GridMap, a: np.ndarray, b: np.ndarray, free: np.ndarray) -> float:
    """Wavefront path length (m) between two cells, on a window around them."""
    if (a == b).all():
        return 0.0
    pad = int(round(3.0 / grid.resolution))
    r0, c0 = np.maximum(np.minimum(a, b) - pad, 0)
    r1, c1 = np.minimum(np.maximum(a, b) + pad + 1, grid.shape)
    window = free[r0:r1, c0:c1]
    dist = distance_field(window, (int(b[0] - r0), int(b[1] - c0)), cell_size=grid.resolution)
    value = dist[a[0] - r0, a[1] - c0]
    if np.isfinite(value):
        return float(value)
    dist = distance_field(free, (int(b[0]), int(b[1])), cell_size=grid.resolution)
    return float(dist[a[0], a[1]])


def _interior(grid: GridMap, boxes: Sequence[Box], margin_m: float) -> np.ndarray:
    """Region cells at least ``margin_m`` inside the region's outline."""
    mask = grid.box_mask(boxes)
    inner = np.zeros_like(mask)
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return inner
    # The region's bounding box (plus the pad ring, all outside) holds every cell's
    # nearest outside cell, so the transform on that piece alone is exact.
    piece = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    depth = ndimage.distance_transform_edt(np.pad(mask[piece], 1))[1:-1, 1:-1]
    inner[piece] = depth * grid.resolution >= margin_m
    return inner


@dataclass(frozen=True, eq=False)
class RegionTables:
    """Everything the strategies need about a world's regions, for one robot model.

    ``entry_fields[n]`` is the wavefront distance field (m) to region ``n``'s
    entry point over ``grid.free``; the time matrices follow from it.
    """

    grid: GridMap
    region_ids: tuple[str, ...]
    plans: tuple[CoveragePlan, ...]
    entry_fields: np.ndarray = field(repr=False)
    view: ViewModel = ViewModel()

    @property
    def cover(self) -> np.ndarray:
        """``t_cn`` for every region, s, shape ``(J,)``."""
        return np.array([p.duration(self.view) for p in self.plans])

    @property
    def inter(self) -> np.ndarray:
        """``t_{n→m}``, s, shape ``(J, J)`` (zero diagonal)."""
        out = np.stack([self.travel_from(*p.exit) for p in self.plans])
        np.fill_diagonal(out, 0.0)
        return out

    @property
    def entry_travel(self) -> np.ndarray:
        """Travel time from region ``n``'s entry point to ``m``'s, s, shape ``(J, J)``
        (zero diagonal): ``travel_from`` each entry."""
        out = np.stack([self.travel_from(*p.entry) for p in self.plans])
        np.fill_diagonal(out, 0.0)
        return out

    def travel_from(self, x: float, y: float, snap_m: float = SNAP_RADIUS_M) -> np.ndarray:
        """``t_n`` from the point ``(x, y)`` (m) to every region's entry, s.

        From the point's cell when it is free; else from the nearest free cell
        within ``snap_m`` m, plus the straight line to its centre. ``inf`` for a
        region cut off from that cell, everywhere when there is no such cell.
        """
        grid = self.grid
        row, col = grid.world_to_cell(x, y)
        if grid.contains(row, col) and grid.free[row, col]:
            return self.entry_fields[:, row, col] / self.view.speed_mps
        cell = grid.nearest_free(x, y, snap_m)
        if cell is None:
            return np.full(len(self.plans), np.inf)
        cx, cy = grid.cell_to_world(*cell)
        extra = math.hypot(cx - x, cy - y)
        return (self.entry_fields[:, cell[0], cell[1]] + extra) / self.view.speed_mps


def _starts(start: Point | Sequence[Point]) -> list[Point]:
    """One start ``(x, y)`` or a sequence of them, as a list."""
    if len(start) and np.ndim(start[0]) == 0:
        return [tuple(start)]  # type: ignore[list-item]
    return [tuple(s) for s in start]  # type: ignore[union-attr]


def entry_points(
    grid: GridMap,
    boxes: Sequence[Sequence[Box]],
    start: Point | Sequence[Point],
    given: Sequence[Point | None] | None = None,
    margin_m: float = 0.4,
) -> list[Point]:
    """Each region's entry: where a robot coming from ``start`` first gets
    ``margin_m`` inside it (the closest such cell along the wavefront).

    ``start`` is one point (m) or several (a team's spawns, spawn 0 first): then
    the region is entered from the first start whose component holds one of its
    cells.

    Raises:
        ValueError: no start reaches a region that has no given entry.
    """
    starts = _starts(start)
    cells = [grid.world_to_cell(*s) for s in starts]
    labels = [grid.component_of(*c) for c in cells]
    fields: dict[int, np.ndarray] = {}
    out = []
    for k, region_boxes in enumerate(boxes):
        if given is not None and given[k] is not None:
            out.append(tuple(given[k]))
            continue
        mask = grid.box_mask(region_boxes)
        held = set(np.unique(grid.components[mask]).tolist()) - {0}
        i = next((i for i, label in enumerate(labels) if label in held), None)
        if i is None:
            raise ValueError(f"region {k} ({region_boxes}) is reached from none of {starts}")
        if i not in fields:
            fields[i] = distance_field(grid.free, cells[i], grid.resolution)
        field_from_start = fields[i]
        reached = np.isfinite(field_from_start)
        inner = _interior(grid, region_boxes, margin_m) & reached
        if not inner.any():
            inner = mask & reached
        found = np.argwhere(inner)
        best = found[int(np.argmin(field_from_start[inner]))]
        out.append(grid.cell_to_world(int(best[0]), int(best[1])))
    return out


def build_tables(
    grid: GridMap,
    region_ids: Sequence[str],
    boxes: Sequence[Sequence[Box]],
    start: Point | Sequence[Point],
    given_entries: Sequence[Point | None] | None = None,
    view: ViewModel = ViewModel(),
) -> RegionTables:
    """Entry points, coverage plans and entry distance fields of all regions.

    ``start``: one point (m) or a team's spawns, spawn 0 first (see
    ``entry_points``); coverage plans use the union of their components.
    """
    starts = _starts(start)
    entries = entry_points(grid, boxes, starts, given_entries)
    reachable = grid.reachable_from([grid.world_to_cell(*s) for s in starts])
    fields = np.stack(
        [distance_field(grid.free, grid.world_to_cell(*e), grid.resolution) for e in entries]
    )
    plans = tuple(
        plan_coverage(grid, rid, b, e, reachable, view)
        for rid, b, e in zip(region_ids, boxes, entries, strict=True)
    )
    return RegionTables(grid, tuple(region_ids), plans, fields, view)


def region_graph(grid: GridMap, region_ids: Sequence[str], boxes: Sequence[Sequence[Box]]):
    """Which regions connect through which openings (networkx ``Graph``).

    Two regions are joined when free floor cells of one touch free floor cells
    of the other (a door, or an open boundary between corridor segments). Each
    edge has ``door`` (mean world position of the opening, m) and ``width_m``.
    """
    labels = np.full(grid.shape, -1, dtype=int)
    for k, b in enumerate(boxes):
        labels[grid.box_mask(b) & ~grid.occupied] = k
    graph = nx.Graph()
    graph.add_nodes_from(region_ids)
    keys, rows, cols = [], [], []
    n = len(region_ids)
    for dr, dc in ((0, 1), (1, 0)):
        a = labels[: labels.shape[0] - dr, : labels.shape[1] - dc]
        b = labels[dr:, dc:]
        r, c = np.nonzero((a >= 0) & (b >= 0) & (a != b))
        lo, hi = np.minimum(a[r, c], b[r, c]), np.maximum(a[r, c], b[r, c])
        keys.append(lo * n + hi)
        rows.append(r)
        cols.append(c)
    keys, rows, cols = np.concatenate(keys), np.concatenate(rows), np.concatenate(cols)
    for key in np.unique(keys):
        sel = keys == key
        x, y = grid.cell_to_world(rows[sel], cols[sel])
        span = max(np.ptp(x), np.ptp(y)) + grid.resolution
        i, j = divmod(int(key), n)
        graph.add_edge(
            region_ids[i],
            region_ids[j],
            door=(float(x.mean()), float(y.mean())),
            width_m=float(span),
        )
    return graph


def _nearest_in(grid: GridMap, mask: np.ndarray, cell: np.ndarray, radius_m: float):
    """The cell of ``mask`` nearest to ``cell`` within ``radius_m`` m (ties: lowest
    ``(row, col)``), ``cell`` itself when in ``mask``; None when there is none."""
    r, c = int(cell[0]), int(cell[1])
    if grid.contains(r, c) and mask[r, c]:
        return np.array([r, c])
    n = int(np.ceil(radius_m / grid.resolution))
    r0, c0 = max(r - n, 0), max(c - n, 0)
    rows, cols = np.nonzero(mask[r0 : r + n + 1, c0 : c + n + 1])
    if rows.size == 0:
        return None
    d = np.hypot(rows + r0 - r, cols + c0 - c) * grid.resolution
    k = int(np.argmin(d))
    return np.array([rows[k] + r0, cols[k] + c0]) if d[k] <= radius_m else None


def tour_on_map(
    grid: GridMap, plan: CoveragePlan, free: np.ndarray, snap_m: float = SNAP_RADIUS_M
) -> tuple[float, Point]:
    """Length (m) and end point (m) of ``plan``'s tour driven over ``free``, a mask of
    the same cells as the plan's map (e.g. the cells reachable with obstacles that the
    plan did not know).

    From the entry through the viewpoints in order, each hop measured as
    ``plan_coverage`` measures it (wavefront length over ``free``). A viewpoint (or the
    entry) off ``free`` is moved to the nearest cell of ``free`` within ``snap_m`` m; a
    viewpoint with no such cell, or cut off, is skipped. On the plan's own ``reachable``
    mask this gives ``plan.path_length_m`` and ``plan.exit``, bit for bit.
    """
    entry = np.array(grid.world_to_cell(*plan.entry))
    position = _nearest_in(grid, free, entry, snap_m)
    if position is None:
        return 0.0, plan.entry
    length = 0.0
    end = plan.entry if (position == entry).all() else grid.cell_to_world(*map(int, position))
    for vp in plan.viewpoints:
        cell = _nearest_in(grid, free, np.array(grid.world_to_cell(vp.x, vp.y)), snap_m)
        if cell is None:
            continue
        hop = _sub_path_length(grid, position, cell, free)
        if not np.isfinite(hop):
            continue
        length += hop
        position = cell
        moved = (cell != np.array(grid.world_to_cell(vp.x, vp.y))).any()
        end = grid.cell_to_world(*map(int, cell)) if moved else (vp.x, vp.y)
    return length, end


HOP_WINDOW_M = 3.0
"""Margin (m) round a hop's two ends of the window it is first measured on; the
value ``_sub_path_length`` uses."""


def tour_touched(
    grid: GridMap, plan: CoveragePlan, changed: np.ndarray, snap_m: float = SNAP_RADIUS_M
) -> bool:
    """Whether a cell of ``changed`` (bool, e.g. cells reachable before an obstacle and
    not after) lies where it could change ``tour_on_map`` of ``plan``: within
    ``HOP_WINDOW_M + snap_m`` m of the bounding box of its entry and viewpoints. When
    not, ``tour_on_map`` on the changed map equals the unchanged one (unless a hop was
    measured on the whole map, its window holding no path).
    """
    pts = np.array([plan.entry, *((vp.x, vp.y) for vp in plan.viewpoints)])
    pad = HOP_WINDOW_M + snap_m + grid.resolution
    r0, c0 = grid.world_to_cell(pts[:, 0].min() - pad, pts[:, 1].min() - pad)
    r1, c1 = grid.world_to_cell(pts[:, 0].max() + pad, pts[:, 1].max() + pad)
    r0, c0 = max(r0, 0), max(c0, 0)
    return bool(changed[r0 : r1 + 1, c0 : c1 + 1].any())
