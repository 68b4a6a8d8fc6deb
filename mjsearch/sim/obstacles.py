"""Obstacles unknown to the robots (the paper's Fig. 5.4): boxes at random free spots,
and the graph simulator's true world with them (:class:`ObstacleTerrain`)."""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from mjsearch.planning.grid import GridMap
from mjsearch.planning.regions import SNAP_RADIUS_M, tour_on_map, tour_touched
from mjsearch.planning.wavefront import distance_field, extract_path
from mjsearch.sim.config import ConfigError
from mjsearch.sim.graph import Anchor, Blocked
from mjsearch.sim.search_world import SearchWorld
from mjsearch.sim.targets import Target
from mjsearch.world.rasterize import rasterize

SIZE_RANGE_M = (0.25, 0.6)
"""Side length of an obstacle box, m (uniform per side)."""
OBSTACLE_HALF_HEIGHT_M = 0.35
"""Half the height of an obstacle box, m (it stands on the floor)."""
OBSTACLE_RGBA = (0.35, 0.33, 0.30, 1.0)
"""An obstacle box's colour."""
KEEP_OFF_SPAWN_M = 1.5
KEEP_OFF_TARGET_M = 0.8
MAX_TRIES = 200


def place_obstacles(
    search: SearchWorld,
    count: int,
    rng: np.random.Generator,
    targets: list[Target],
    n_robots: int,
) -> list[tuple[float, float, float, float, float]]:
    """``count`` boxes ``(x, y, half_x, half_y, yaw)`` (m, rad) on free floor.

    Each is drawn on the reachable floor, away from the spawns and the targets,
    and kept only if every region's entry point stays reachable from the spawns
    with the box in place, so an obstacle never makes a region unreachable.

    Raises:
        ConfigError: no such place was found for one of them.
    """
    if count < 0:
        raise ConfigError(f"obstacles must be ≥ 0, got {count}")
    grid: GridMap = search.grid
    spawns = [(s.x, s.y) for s in search.world.spawns[:n_robots]]
    spawn_cells = [grid.world_to_cell(*s) for s in spawns]
    entries = [grid.world_to_cell(*p.entry) for p in search.tables.plans]
    reachable = grid.reachable_from(spawn_cells)
    xs, ys = grid.cell_centres()
    rows, cols = np.nonzero(reachable)
    placed: list[tuple[float, float, float, float, float]] = []
    extra = np.zeros(grid.shape, dtype=bool)
    for k in range(count):
        for _ in range(MAX_TRIES):
            i = int(rng.integers(len(rows)))
            x, y = float(xs[cols[i]]), float(ys[rows[i]])
            hx, hy = (float(v) / 2 for v in rng.uniform(*SIZE_RANGE_M, size=2))
            yaw = float(rng.uniform(0.0, math.pi))
            if any(math.dist((x, y), s) < KEEP_OFF_SPAWN_M for s in spawns):
                continue
            if any(math.dist((x, y), t.xy) < KEEP_OFF_TARGET_M for t in targets):
                continue
            box = rasterize([("rect", x, y, hx, hy, yaw)], grid.shape, grid.origin, grid.resolution)
            trial = grid.with_obstacles(extra | box)
            reach = trial.reachable_from(spawn_cells)
            if all(reach[c] for c in entries):
                extra |= box
                placed.append((round(x, 3), round(y, 3), round(hx, 3), round(hy, 3), round(yaw, 4)))
                break
        else:
            raise ConfigError(
                f"obstacles: could not place obstacle {k} of {count} without cutting a "
                "region off; ask for fewer"
            )
    return placed


# ------------------------------------------------- the graph simulator's true world
Box5 = tuple[float, float, float, float, float]
_ROUTES: OrderedDict = OrderedDict()  # (search world, cell, region) -> prior route
_TERRAINS: OrderedDict = OrderedDict()  # (search world, boxes, n_robots) -> terrain
MAX_CACHED = 8
"""Terrains kept, one per (world, obstacles, team): a seed's obstacles, every strategy."""
MAX_ROUTES = 4096
"""Routes on the prior map kept (cells and arc lengths), over all worlds: they do not
depend on the obstacles, so every seed of a world reuses them."""


def _lru(cache: OrderedDict, key, make, limit: int):
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    value = cache[key] = make()
    while len(cache) > limit:
        cache.popitem(last=False)
    return value


def _arc(cells: np.ndarray, resolution: float) -> np.ndarray:
    """Length (m) along a cell path from its first cell to each cell."""
    steps = np.hypot(*np.diff(cells, axis=0).T) * resolution
    return np.concatenate([[0.0], np.cumsum(steps)])


class ObstacleTerrain:
    """The graph simulator's ``Terrain``: a ``SearchWorld`` with ``boxes`` the robots
    do not know (``place_obstacles``' output), robots ``k < n_robots`` at ``spawn/k``.

    - Each robot's own map is the prior grid plus the obstacles it has learned; its
      times are wavefront lengths on it / the nominal speed (the prior tables' values
      while it knows none), and its route to a region is the wavefront descent from
      where it stands to the entry on that map.
    - A route is blocked at its first cell within the robot radius (the C-space
      inflation) of an obstacle the robot does not know; it learns every obstacle
      whose C-space holds that cell and stands at the route cell before it.
    - Coverage: each region's planned tour (entry, then the viewpoints) driven on the
      cells still reachable with all obstacles in place (``tour_on_map``: detours,
      viewpoints inside an obstacle moved off it), turning as planned; where no
      obstacle changes the tour's cells, the prior duration and exit.

    Build one with :func:`obstacle_terrain` (cached per world, obstacles and team).
    """

    def __init__(self, search: SearchWorld, boxes: Sequence[Box5], n_robots: int) -> None:
        self.search = search
        self.obstacles = tuple(tuple(float(v) for v in b) for b in boxes)
        tables, prior = search.tables, search.grid
        self.tables, self.prior = tables, prior
        self.speed = tables.view.speed_mps
        self.spawns = [(s.x, s.y) for s in search.world.spawns[:n_robots]]
        self.entries = np.array([prior.world_to_cell(*p.entry) for p in tables.plans])
        self.inter = tables.inter
        self.rasters = [
            rasterize([("rect", x, y, hx, hy, yaw)], prior.shape, prior.origin, prior.resolution)
            for x, y, hx, hy, yaw in self.obstacles
        ]
        self.cspace = [self._cspace(m) for m in self.rasters]
        self._maps: dict[frozenset[int], GridMap] = {frozenset(): prior}
        self._unknown: dict[frozenset[int], np.ndarray] = {}
        self._fields: dict[tuple, np.ndarray] = {}
        self._routes: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        self.true = self.map(frozenset(range(len(self.obstacles))))
        spawns = search.world.spawns
        starts = [prior.world_to_cell(spawns[k].x, spawns[k].y) for k in search.starts]
        reach_prior = prior.reachable_from(starts)
        reach_true = self.true.reachable_from(starts)
        changed = reach_prior & ~reach_true
        cover, exits = [], []
        view = tables.view
        for plan in tables.plans:
            if self.obstacles and tour_touched(prior, plan, changed):
                length, end = tour_on_map(prior, plan, reach_true)
                cover.append(length / view.speed_mps + plan.turning_rad / view.turn_rate_radps)
                exits.append((float(end[0]), float(end[1])))
            else:
                cover.append(plan.duration(view))
                exits.append(plan.exit)
        self.cover = np.array(cover)
        self.cover.setflags(write=False)
        self.exits = tuple(exits)

    def _cspace(self, occupied: np.ndarray) -> np.ndarray:
        """Cells whose centre lies within the inflation radius of an ``occupied`` cell
        centre (``GridMap.blocked`` of those cells alone, without the map border)."""
        grid = self.prior
        out = np.zeros(grid.shape, dtype=bool)
        rows, cols = np.nonzero(occupied)
        if rows.size == 0:
            return out
        pad = int(np.ceil(grid.inflation_radius / grid.resolution)) + 1
        r0, c0 = max(rows.min() - pad, 0), max(cols.min() - pad, 0)
        r1, c1 = rows.max() + pad + 1, cols.max() + pad + 1
        dist = ndimage.distance_transform_edt(~occupied[r0:r1, c0:c1]) * grid.resolution
        out[r0:r1, c0:c1] = dist <= grid.inflation_radius
        return out

    def map(self, known: frozenset[int]) -> GridMap:
        """The prior map with the obstacles ``known`` added (cached)."""
        if known not in self._maps:
            extra = np.zeros(self.prior.shape, dtype=bool)
            for k in sorted(known):
                extra |= self.rasters[k]
            self._maps[known] = self.prior.with_obstacles(extra)
        return self._maps[known]

    def _unknown_cells(self, known: frozenset[int]) -> np.ndarray:
        """Cells blocked for the robot by obstacles not in ``known``."""
        if known not in self._unknown:
            self._unknown[known] = self.true.blocked & ~self.map(known).blocked
        return self._unknown[known]

    # -- anchors ---------------------------------------------------------------
    def _anchor(self, known: frozenset[int], x: float, y: float) -> Anchor:
        """The anchor at ``(x, y)`` (m) on the map with ``known``: from its cell when
        free, else from the nearest free cell plus the straight line to it, as
        ``RegionTables.travel_from``."""
        grid = self.map(known)
        row, col = grid.world_to_cell(x, y)
        own = grid.contains(row, col) and bool(grid.free[row, col])
        cell = (row, col) if own else grid.nearest_free(x, y, SNAP_RADIUS_M)
        if cell is None:
            return Anchor(np.full(len(self.entries), np.inf), known, None)
        offset = 0.0 if own else math.hypot(*np.subtract(grid.cell_to_world(*cell), (x, y)))
        if not known:
            return Anchor(self.tables.travel_from(x, y), known, (cell, offset))
        key = (known, cell)
        if key not in self._fields:
            self._fields[key] = distance_field(grid.free, cell, grid.resolution)
        field = self._fields[key]
        row_s = (field[self.entries[:, 0], self.entries[:, 1]] + offset) / self.speed
        return Anchor(row_s, known, (cell, offset))

    def spawn(self, robot: int) -> Anchor:
        """Robot ``robot``'s anchor at its spawn (nothing known)."""
        return self._anchor(frozenset(), *self.spawns[robot])

    def exit(self, known: frozenset[int], region: int) -> Anchor:
        """The anchor where the coverage of ``region`` ends, on the map with ``known``."""
        x, y = self.exits[region]
        if not known and self.exits[region] == self.tables.plans[region].exit:
            row, col = self.prior.world_to_cell(x, y)
            cell = (row, col) if self.prior.free[row, col] else None
            return Anchor(self.inter[region], known, (cell, 0.0) if cell else None)
        anchor = self._anchor(known, x, y)
        row = anchor.row.copy()
        row[region] = 0.0
        return Anchor(row, known, anchor.place)

    def entry(self, known: frozenset[int], region: int) -> Anchor:
        """The anchor at ``region``'s entry, on the map with ``known`` (for the bound
        of a travelling robot that goes on through its goal's entry)."""
        anchor = self._anchor(known, *self.tables.plans[region].entry)
        row = anchor.row.copy()
        row[region] = 0.0
        return Anchor(row, known, anchor.place)

    # -- routes ----------------------------------------------------------------
    def route(self, anchor: Anchor, region: int) -> tuple[np.ndarray, np.ndarray]:
        """Cells ``(K, 2)`` of the anchor's route to ``region``'s entry on its map, from
        the anchor's cell, and the length along it to each (m)."""
        cell, _ = anchor.place
        goal = tuple(int(v) for v in self.entries[region])
        if not anchor.known:  # the prior map: the same for every obstacle set
            key = (self.search, cell, region)
            field = self.tables.entry_fields[region]
            return _lru(_ROUTES, key, lambda: self._cells(extract_path(field, cell)), MAX_ROUTES)
        key = (anchor.known, cell, region)
        if key not in self._routes:
            field = self._fields[(anchor.known, cell)]
            self._routes[key] = self._cells(extract_path(field, goal)[::-1])
        return self._routes[key]

    def _cells(self, cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        cells = np.ascontiguousarray(cells)
        cells.setflags(write=False)
        return cells, _arc(cells, self.prior.resolution)

    def walk(self, anchor: Anchor, region: int) -> Blocked | None:
        """The first obstacle the robot does not know on its route to ``region``."""
        if anchor.place is None or not self.obstacles:
            return None
        cells, arc = self.route(anchor, region)
        hit = self._unknown_cells(anchor.known)[cells[:, 0], cells[:, 1]]
        if not hit.any():
            return None
        i = int(np.argmax(hit))
        stop = max(i - 1, 0)
        at = tuple(int(v) for v in cells[i])
        learned = frozenset(
            k for k, mask in enumerate(self.cspace) if k not in anchor.known and mask[at]
        ) or frozenset(set(range(len(self.obstacles))) - anchor.known)  # (never: see doc)
        offset = anchor.place[1]
        here = self.prior.cell_to_world(*(int(v) for v in cells[stop]))
        after = self._anchor(anchor.known | learned, *here)
        return Blocked((offset + float(arc[stop])) / self.speed, after, learned)


def obstacle_terrain(search: SearchWorld, boxes: Sequence[Box5], n_robots: int) -> ObstacleTerrain:
    """The :class:`ObstacleTerrain` of ``search`` with ``boxes`` (cached)."""
    key = (search, tuple(tuple(b) for b in boxes), n_robots)
    return _lru(_TERRAINS, key, lambda: ObstacleTerrain(search, boxes, n_robots), MAX_CACHED)
