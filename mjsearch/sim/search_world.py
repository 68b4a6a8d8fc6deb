"""A world made ready for search: its grid, region tables and target floor points.

Both simulators start here, so the graph run and the MuJoCo run of one world
share the same entry points, coverage plans, time matrices and candidate
target positions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjsearch.planning.grid import GridMap
from mjsearch.planning.regions import RegionTables, ViewModel, build_tables, region_graph
from mjsearch.planning.wavefront import DistanceFieldCache
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.sim.graph import TimeModel
from mjsearch.sim.targets import TARGET_CLEARANCE_M, Target, sample_targets
from mjsearch.world.errors import WorldError
from mjsearch.world.palette import TARGET_COLORS
from mjsearch.world.semantics import World

TARGET_RADIUS_M = 0.15
"""Half the width of a target (about 0.3 m across)."""
DOOR_MAX_WIDTH_M = 1.5
"""Openings up to this wide count as doors for the target clearance."""
TARGET_SEPARATION_M = TARGET_CLEARANCE_M + 2 * TARGET_RADIUS_M
"""Centre distance between two targets that keeps 0.4 m between their sides."""
SPAWN_CLEARANCE_M = (1.0, 0.5)
"""Distances (m) a target keeps from every spawn point, so that the robots can
leave: the first that leaves the region some floor, else the second (a robot
and a target then still pass side by side in a 1.6 m corridor)."""


@dataclass(frozen=True, eq=False)
class SearchWorld:
    """Everything about one world that a search run needs, computed once."""

    world: World
    grid: GridMap
    tables: RegionTables
    floor_points: tuple[np.ndarray, ...]
    """Per region, ``(K, 2)`` candidate target centres (m), SEARCH_SPEC clearance kept."""
    starts: tuple[int, ...] = (0,)
    """Spawn indices the tables were built from: the lowest-index team spawn of each
    component of the free space that the team stands in."""

    def path_fields(self, max_fields: int) -> DistanceFieldCache:
        """A run's cache of whole-map path fields (``max_fields`` kept), with the
        prior map's fields to the region entries as its length hints (they set how
        far a field to an entry is first computed; the paths are the same). Fields to
        the entries on the prior map itself are kept for the runs of this world
        (:meth:`entry_path_fields`)."""
        hints = {
            self.grid.world_to_cell(*plan.entry): field
            for plan, field in zip(self.tables.plans, self.tables.entry_fields, strict=True)
        }
        return DistanceFieldCache(
            max_fields=max_fields,
            length_hints=hints,
            lasting=self.entry_path_fields(),
            lasting_map=self.grid.free,
        )

    def entry_path_fields(self) -> DistanceFieldCache:
        """Path fields to the region entries on the prior map, for the runs of this
        world in this process (one per entry at most, ``rows · cols · 8`` bytes each);
        kept for the last world asked only, so a worker holds one world's."""
        if _ENTRY_PATH_FIELDS.get("world") is not self:
            _ENTRY_PATH_FIELDS["world"] = self
            _ENTRY_PATH_FIELDS["fields"] = DistanceFieldCache(
                max_fields=max(len(self.tables.plans), 1)
            )
        return _ENTRY_PATH_FIELDS["fields"]

    def time_model(self, n_robots: int) -> TimeModel:
        """``TimeModel`` for the first ``n_robots`` spawns (the team ``prepare`` was
        given, or a smaller one), with the entry-to-entry times (``entry_travel``)."""
        spawns = self.world.spawns[:n_robots]
        return TimeModel(
            spawn_travel=np.stack([self.tables.travel_from(s.x, s.y) for s in spawns]),
            inter=self.tables.inter,
            cover=self.tables.cover,
            entry_travel=self.tables.entry_travel,
        )


def target_floor_points(world: World, grid: GridMap) -> tuple[np.ndarray, ...]:
    """Candidate target centres per region: free floor cells whose target would keep
    ``TARGET_CLEARANCE_M`` from every wall or obstacle and from every door, and that
    keep ``SPAWN_CLEARANCE_M`` from every spawn point where the region allows."""
    raw = grid.inflated(0.0)
    keep_off = TARGET_CLEARANCE_M + TARGET_RADIUS_M
    open_floor = raw.clearance > keep_off
    graph = region_graph(raw, world.region_ids, [r.boxes for r in world.regions])
    xs, ys = grid.cell_centres()
    for _, _, door in graph.edges(data=True):
        if door["width_m"] <= DOOR_MAX_WIDTH_M:
            dx, dy = door["door"]
            near = np.hypot(xs[None, :] - dx, ys[:, None] - dy) < keep_off + door["width_m"] / 2
            open_floor &= ~near
    spawn_distance = np.full(grid.shape, np.inf)
    for s in world.spawns:
        spawn_distance = np.minimum(spawn_distance, np.hypot(xs[None, :] - s.x, ys[:, None] - s.y))
    points = []
    for region in world.regions:
        cells = grid.box_mask(region.boxes) & open_floor
        for keep_off in SPAWN_CLEARANCE_M:
            allowed = cells & (spawn_distance >= keep_off)
            if allowed.any():
                break
        cells = allowed
        rows, cols = np.nonzero(cells)
        points.append(np.column_stack([xs[cols], ys[rows]]))
    return tuple(points)


DEFAULT_VIEW = ViewModel()


def palette_for(n_targets: int) -> list[str]:
    """Target colour names: each target its own colour, cycling past the palette."""
    names = list(TARGET_COLORS)
    return [names[k % len(names)] for k in range(n_targets)]


def fixed_targets(world: World) -> list[Target] | None:
    """The world's own ``target/<name>`` geoms as targets, or None when it has none.

    A fixed target must stand where a sampled target could (``target_floor_points``):
    its cell keeps ``TARGET_RADIUS_M + TARGET_CLEARANCE_M`` from every wall and
    obstacle of the robots' map, and it keeps ``min(SPAWN_CLEARANCE_M)`` from every
    spawn point. Doors are not checked.

    Raises:
        WorldError: a fixed target's colour is not a palette colour or is another
            target's, it stands in no region, or it breaks the clearance above.
    """
    if not world.fixed_targets:
        return None
    placed = world.fixed_target_colors()
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    keep_off = TARGET_CLEARANCE_M + TARGET_RADIUS_M
    spawn_keep_off = min(SPAWN_CLEARANCE_M)
    out = []
    for k, (t, color, region) in enumerate(placed):
        x, y = (float(v) for v in t.position[:2])
        element = f"target/{t.name}"
        clearance = float(grid.lookup(grid.clearance, np.array([x]), np.array([y]), 0.0)[0])
        if clearance <= keep_off:
            raise WorldError(
                world.path,
                element,
                f"the target at ({x:.2f}, {y:.2f}) stands {clearance:.2f} m from a wall or "
                f"obstacle; a target keeps more than {keep_off:.2f} m (its radius "
                f"{TARGET_RADIUS_M} m + {TARGET_CLEARANCE_M} m clearance): move it into open floor",
            )
        for s in world.spawns:
            d = float(np.hypot(x - s.x, y - s.y))
            if d < spawn_keep_off:
                raise WorldError(
                    world.path,
                    element,
                    f"the target at ({x:.2f}, {y:.2f}) stands {d:.2f} m from spawn/{s.index}; "
                    f"a target keeps at least {spawn_keep_off} m from every spawn point so "
                    "that the robots can leave: move the target or the spawn",
                )
        out.append(Target(k, region, (x, y), color))
    return out


_CACHE: dict = {}
_ENTRY_PATH_FIELDS: dict = {}  # "world": the last SearchWorld asked, "fields": its fields
_FLOOR: dict = {}


def prepare(
    world: World, view: ViewModel = DEFAULT_VIEW, *, n_robots: int | None = None
) -> SearchWorld:
    """The :class:`SearchWorld` of ``world`` for a team of ``n_robots`` (robot ``k``
    at ``spawn/k``; None: one robot per spawn site), checked first.

    The tables are built from the lowest-index team spawn of each component the
    team stands in (SearchWorld.starts): entries from spawn 0 where it reaches,
    coverage over the union of those components. They are cached per file, view
    model and those spawns, so teams whose spawns lie in the same components share
    one table.

    Raises:
        WorldError: the world breaks a rule for this team (``World.validate``) or
            a fixed target breaks one (``fixed_targets``).
    """
    n = len(world.spawns) if n_robots is None else n_robots
    if n < 1:
        raise ValueError(f"a team has at least one robot, got n_robots = {n}")
    world.validate(n_robots=n, robot_radius=ROBOT_RADIUS_M)
    fixed_targets(world)
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    team = world.spawns[:n]
    cells = [grid.world_to_cell(s.x, s.y) for s in team]
    starts = tuple(team[k].index for k in grid.first_of_each_component(cells))
    file_key = (str(world.path.resolve()), world.path.stat().st_mtime_ns)
    key = (*file_key, view, starts)
    if key not in _CACHE:
        if file_key not in _FLOOR:
            _FLOOR[file_key] = target_floor_points(world, grid)
        spawns = [world.spawns[k] for k in starts]
        tables = build_tables(
            grid,
            world.region_ids,
            [r.boxes for r in world.regions],
            [(s.x, s.y) for s in spawns],
            [r.entry for r in world.regions],
            view,
        )
        _CACHE[key] = SearchWorld(world, grid, tables, _FLOOR[file_key], starts)
    if not world.fixed_targets:
        _check_room_for_targets(world, _FLOOR[file_key])
    return _CACHE[key]


def _check_room_for_targets(world: World, floor: tuple[np.ndarray, ...]) -> None:
    """A region that may hold a target (prior > 0) must have a spot where one fits."""
    for region, points in zip(world.regions, floor, strict=True):
        if region.prior > 0 and len(points) == 0:
            raise WorldError(
                world.path,
                f"region/{region.id}",
                f"prior {region.prior:g} but no spot in it keeps a target "
                f"{TARGET_CLEARANCE_M + TARGET_RADIUS_M:.2f} m from walls, furniture and doors: "
                "make the region larger or give it prior 0",
            )


def run_targets(
    world: World, search: SearchWorld, config, rng: np.random.Generator
) -> tuple[list[Target], bool, frozenset[str]]:
    """A robot-level run's targets (full or planar): the world's fixed ones, or
    ``config.targets`` drawn from the prior with ``rng`` (the run's first draws);
    whether they are fixed; and the colours they wear (all the robots know of them).

    Raises:
        ConfigError: more targets than colours (the cameras tell targets apart by colour).
    """
    from mjsearch.sim.config import ConfigError  # sim.config does not import this module

    fixed = fixed_targets(world)
    if not fixed and config.targets > len(TARGET_COLORS):
        raise ConfigError(
            f"targets: a {config.sim} run tells targets apart by colour: at most "
            f"{len(TARGET_COLORS)} targets, got {config.targets}"
        )
    targets = fixed or sample_targets(
        world.priors,
        search.floor_points,
        config.targets,
        palette_for(config.targets),
        rng,
        variation=config.prior_variation,
        min_separation=TARGET_SEPARATION_M,
    )
    colors = [t.color for t in fixed] if fixed else palette_for(config.targets)
    return targets, bool(fixed), frozenset(colors)
