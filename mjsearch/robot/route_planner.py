"""Route planning for one robot: wavefront paths on its map, simplified to waypoints.

Plans are wavefront paths (:mod:`mjsearch.planning.wavefront`) with a clearance cost
(``path_clearance``) that keeps them off walls and centred in doors, simplified to
line-of-sight waypoints whose shortcuts keep ``simplify_margin_m`` inside the free
space. A hop shorter than ``window_m`` (a coverage viewpoint) first tries a search that
stops at a short detour's cost (``SHORT_HOP_DETOUR · hop + SHORT_HOP_MARGIN_M``) when
the whole map is prepared, else a plan on a window ``window_m`` round start and goal;
only if that finds nothing does it plan on the whole map, whose distance fields a
:class:`~mjsearch.planning.wavefront.DistanceFieldCache` keeps (shared by robots with
the same map: fields are keyed by the map's content and the goal).

Goals may be moved to a *stand spot*: the nearest cell with room to turn in place
(``stand_clearance_m``) within ``stand_search_m``, since every task may begin with a
turn. Units: metres; points world xy, cells (row, col).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from mjsearch.planning.grid import GridMap, distance_near
from mjsearch.planning.wavefront import (
    DistanceFieldCache,
    PlanningError,
    distance_field,
    extract_path,
    is_prepared,
    simplify_path,
)
from mjsearch.robot.nav_config import DEFAULT_CONFIG, NavigatorConfig

SHORT_HOP_DETOUR = 1.5
SHORT_HOP_MARGIN_M = 1.0
"""A short hop's first search stops at ``SHORT_HOP_DETOUR · hop + SHORT_HOP_MARGIN_M``
metres of cost (clearance cost included)."""
SHARED_FIELDS = DistanceFieldCache(max_fields=16)
"""The default cache of whole-map distance fields, shared by every planner not given
its own."""


class RoutePlanner:
    """Plans on maps of cell size ``resolution`` (m) with ``config``'s planning
    settings, keeping whole-map distance fields in ``fields``."""

    def __init__(
        self,
        resolution: float,
        config: NavigatorConfig = DEFAULT_CONFIG,
        fields: DistanceFieldCache = SHARED_FIELDS,
    ) -> None:
        self.resolution = resolution
        self.config = config
        self.fields = fields

    def plan(self, grid: GridMap, start, goal) -> np.ndarray | None:
        """Waypoints ``(K, 2)`` in world xy from ``start`` to ``goal`` on ``grid``, or None."""
        s = self.free_cell(grid, *start)
        g = grid.world_to_cell(*goal)
        if s is None or not grid.contains(*g) or not grid.free[g]:
            return None
        cells = None
        hop = math.hypot(goal[0] - start[0], goal[1] - start[1])
        if hop < self.config.window_m:
            # A short hop: first a search that stops at a cost a short detour needs
            # (a fraction of the whole map's), or, if the whole map is not prepared
            # (preparing it costs more), a plan on a window round start and goal;
            # then, if that finds nothing, the whole map.
            if is_prepared(grid.free):
                limit = SHORT_HOP_DETOUR * hop + SHORT_HOP_MARGIN_M
                cells = self.cells(grid.free, s, g, limit=limit)
            else:
                cells = self._window_cells(grid, s, g)
        if cells is None:
            cells = self.cells(grid.free, s, g, cached=True)
        if cells is None:
            return None
        return waypoints(grid, cells, start, goal)

    def cells(
        self,
        free: np.ndarray,
        start,
        goal,
        *,
        cached: bool = False,
        limit: float | None = None,
        within: tuple[np.ndarray, int, int] | None = None,
    ) -> np.ndarray | None:
        """Simplified wavefront path (cells) on ``free`` from ``start`` to ``goal``, or
        None; ``cached`` keeps the distance field in :attr:`fields`, ``limit`` (m of
        cost) is where the search may stop. ``within`` = (a map, row, col): ``free``
        is that map's window at (row, col), and shortcuts keep ``simplify_margin_m``
        off the map's blocked cells, not only the window's."""
        cfg = self.config
        res = self.resolution
        try:
            if cached:
                dist = self.fields.get(free, goal, res, cfg.path_clearance, start=start)
            else:
                dist = distance_field(free, goal, res, cfg.path_clearance, limit=limit)
            path = extract_path(dist, start)
        except PlanningError:
            return None
        # Shortcuts may cross only cells well inside the free space, or the path's own
        # neighbourhood (so that every step of the path itself stays allowed). Every
        # shortcut lies within the path's bounding box: work on that (plus one cell).
        r0, c0 = np.maximum(path.min(axis=0) - 1, 0)
        r1, c1 = path.max(axis=0) + 2
        r1, c1 = min(r1, free.shape[0]), min(c1, free.shape[1])
        deep_map, dr, dc = within if within is not None else (free, 0, 0)
        box = (r0 + dr, r1 + dr, c0 + dc, c1 + dc)
        deep = deep_cells(deep_map, box, cfg.simplify_margin_m, res)
        free = free[r0:r1, c0:c1]
        # The path's cells and their eight neighbours (a 3 × 3 dilation, set directly).
        near_path = np.zeros((r1 - r0 + 2, c1 - c0 + 2), dtype=bool)
        rows, cols = path[:, 0] - r0 + 1, path[:, 1] - c0 + 1
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                near_path[rows + dr, cols + dc] = True
        allowed = free & (deep | near_path[1:-1, 1:-1])
        return simplify_path(path - [r0, c0], allowed) + [r0, c0]

    def _window_cells(self, grid: GridMap, s, g) -> np.ndarray | None:
        """Path cells from ``s`` to ``g`` planned on a window of ``grid``, ``window_m``
        round both, or None."""
        pad = int(math.ceil(self.config.window_m / grid.resolution))
        r0, c0 = max(min(s[0], g[0]) - pad, 0), max(min(s[1], g[1]) - pad, 0)
        r1 = min(max(s[0], g[0]) + pad + 1, grid.shape[0])
        c1 = min(max(s[1], g[1]) + pad + 1, grid.shape[1])
        window = grid.free[r0:r1, c0:c1]
        local = (s[0] - r0, s[1] - c0), (g[0] - r0, g[1] - c0)
        cells = self.cells(window, *local, within=(grid.free, r0, c0))
        return None if cells is None else cells + [r0, c0]

    # -- where to stand --------------------------------------------------------------
    def free_cell(self, grid: GridMap, x: float, y: float) -> tuple[int, int] | None:
        """The cell of (x, y), or the nearest free one within ``stand_search_m``."""
        cell = grid.world_to_cell(x, y)
        if grid.contains(*cell) and grid.free[cell]:
            return cell
        return nearest_cell(grid, x, y, self.config.stand_search_m, grid.free)

    def roomy(self, grid: GridMap, x: float, y: float) -> bool:
        """Whether (x, y) has room to turn in place (``stand_clearance_m``)."""
        r, c = grid.world_to_cell(x, y)
        if not grid.contains(r, c):
            return False
        need = self.config.stand_clearance_m
        return bool(grid.clearance_in(slice(r, r + 1), slice(c, c + 1), need)[0, 0] >= need)

    def stand_spot(self, grid: GridMap, x: float, y: float) -> tuple[float, float]:
        """(x, y) itself if there is room to turn there, else the nearest cell with
        room within ``stand_search_m`` (else the roomiest free one nearby)."""
        cfg = self.config
        need = cfg.stand_clearance_m
        # Only the cells within stand_search_m count, and only whether each has
        # ``need`` of clearance, or (none has) how much below it: a window's worth of
        # clearance, exact up to ``need``.
        r, c = grid.world_to_cell(x, y)
        n = int(math.ceil(cfg.stand_search_m / grid.resolution))
        win = np.s_[max(r - n, 0) : max(r + n + 1, 0), max(c - n, 0) : max(c + n + 1, 0)]
        free = grid.free[win]
        clearance = grid.clearance_in(win[0], win[1], need) if free.size else np.zeros(free.shape)
        roomy = free & (clearance >= need)
        corner = (win[0].start, win[1].start)
        if grid.contains(r, c) and roomy[r - corner[0], c - corner[1]]:
            return (x, y)
        best = nearest_cell(grid, x, y, cfg.stand_search_m, roomy, corner=corner)
        if best is None:
            best = nearest_cell(grid, x, y, cfg.stand_search_m, free, clearance, corner=corner)
        return (x, y) if best is None else grid.cell_to_world(*best)


def deep_cells(
    free: np.ndarray, box: tuple[int, int, int, int], margin: float, res: float
) -> np.ndarray:
    """Per cell of ``free[r0:r1, c0:c1]`` (``box`` = r0, r1, c0, c1): is it farther than
    ``margin`` (m) from every blocked cell of ``free`` (cells of ``res`` m)? From a
    transform near the box (``grid.distance_near``): a blocked cell nearer than the
    margin lies inside it, so the answer is the one a transform of all of ``free`` gives."""
    r0, r1, c0, c1 = box
    pad = int(math.ceil(margin / res)) + 1
    dist = distance_near(free, slice(r0, r1), slice(c0, c1), pad, border=False)
    if dist is not None:
        return dist * res > margin
    if free.all():  # no blocked cell at all: as the whole transform has it
        return ndimage.distance_transform_edt(free)[r0:r1, c0:c1] * res > margin
    return np.ones((r1 - r0, c1 - c0), dtype=bool)


def waypoints(grid: GridMap, cells: np.ndarray, start, goal) -> np.ndarray:
    """World waypoints of a cell path, starting exactly at ``start``, ending at ``goal``."""
    x, y = grid.cell_to_world(cells[:, 0], cells[:, 1])
    points = np.stack([np.atleast_1d(x), np.atleast_1d(y)], axis=1)
    if len(points) < 2:
        return np.array([start, goal], dtype=float)
    points[0], points[-1] = start, goal
    return points


def nearest_cell(
    grid: GridMap, x: float, y: float, radius: float, ok: np.ndarray, score=None, corner=(0, 0)
):
    """Nearest cell of ``ok`` within ``radius`` m of (x, y) (or, given ``score``, the
    one with the highest score), as (row, col) of ``grid``; None if there is none.
    ``ok`` and ``score`` cover ``grid`` from its cell ``corner`` on (the whole grid, or
    a window holding the cells within ``radius``)."""
    r, c = grid.world_to_cell(x, y)
    n = int(math.ceil(radius / grid.resolution))
    r0, c0 = max(r - n, 0), max(c - n, 0)
    a, b = corner
    rows, cols = np.nonzero(ok[r0 - a : r + n + 1 - a, c0 - b : c + n + 1 - b])
    if rows.size == 0:
        return None
    rows, cols = rows + r0, cols + c0
    d = np.hypot(rows - r, cols - c)
    inside = d <= n
    if not inside.any():
        return None
    rows, cols, d = rows[inside], cols[inside], d[inside]
    k = int(np.argmax(score[rows - a, cols - b]) if score is not None else np.argmin(d))
    return int(rows[k]), int(cols[k])
