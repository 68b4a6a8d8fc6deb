"""Read a world MJCF into its search semantics (see design/WORLD_FORMAT.md).

A world is one MJCF file: MuJoCo loads it as it is, and named elements carry
the semantics: ``region/<ID>[/<k>]`` box sites, ``prior/<ID>`` numerics,
``spawn/<k>`` sites, the ``floor`` geom, optional ``target/<name>`` geoms,
``entry/<ID>`` sites and the ``mjsearch/info`` text. Everything is read from
the *compiled* model, so nested bodies, frames and defaults in hand-written
files work.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from mjsearch.paths import WORLDS_DIR
from mjsearch.planning.grid import Box, GridMap
from mjsearch.world.errors import WorldError
from mjsearch.world.palette import TARGET_COLORS, color_of
from mjsearch.world.rasterize import (
    footprint_bounds,
    geom_footprint,
    grid_from_footprints,
    rasterize,
)
from mjsearch.world.xml_numbers import check_numbers

PRIOR_TOLERANCE = 1e-6
DEFAULT_RESOLUTION_M = 0.05
# The world layer sits below robot/: callers pass the robot's radius in
# (``mjsearch.robot.model.ROBOT_RADIUS_M`` for the P3-DX), so it has one source.
SEMANTIC_SITE_GROUP = 5
MAX_WORLD_SIZE_M = 200.0
"""Longest side of a world's bounds (regions, obstacles, spawns), m: at the default
resolution its occupancy grid has at most 4000 × 4000 cells."""

_O = mujoco.mjtObj
_REGION = re.compile(r"^region/([^/]+)(?:/([^/]+))?$")
_SPAWN = re.compile(r"^spawn/(.+)$")
_SPAWN_INDEX = re.compile(r"^(0|[1-9][0-9]*)$")
_BUNDLED = re.compile(r"^office_\d\d$")


@dataclass(frozen=True)
class Region:
    """A search region: a union of axis-aligned boxes (m) and its prior."""

    id: str
    boxes: tuple[Box, ...]
    prior: float
    entry: tuple[float, float] | None = None

    @property
    def area(self) -> float:
        """Footprint area, m² (boxes are assumed not to overlap)."""
        return float(sum((b[2] - b[0]) * (b[3] - b[1]) for b in self.boxes))

    @property
    def bounds(self) -> Box:
        """Axis-aligned bounds of all boxes, m."""
        b = np.array(self.boxes)
        return (b[:, 0].min(), b[:, 1].min(), b[:, 2].max(), b[:, 3].max())


@dataclass(frozen=True)
class Spawn:
    """A start pose: position (m) and heading (rad, from +x towards +y)."""

    index: int
    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class FixedTarget:
    """A target placed by the world author (``target/<name>`` geom)."""

    name: str
    position: tuple[float, float, float]
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True, eq=False)
class World:
    """The search semantics of one world file, with its compiled model."""

    path: Path
    model: mujoco.MjModel = field(repr=False)
    regions: tuple[Region, ...]
    spawns: tuple[Spawn, ...]
    floor_geom: int
    obstacle_geoms: tuple[int, ...]
    unknown_obstacle_geoms: tuple[int, ...]
    fixed_targets: tuple[FixedTarget, ...]
    info: str
    lookalikes: tuple[tuple[str, str], ...] = ()
    """``(geom, colour)`` of every visible geom other than a target whose colour the
    detector would take for a target colour (see :meth:`lookalike_warnings`)."""
    _grids: dict = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        return self.path.stem

    @property
    def region_ids(self) -> tuple[str, ...]:
        return tuple(r.id for r in self.regions)

    @property
    def priors(self) -> np.ndarray:
        """Prior map ``p̃`` in region order, shape ``(J,)``."""
        return np.array([r.prior for r in self.regions])

    def spec(self) -> mujoco.MjSpec:
        """A fresh, editable spec of the world file (for attaching robots)."""
        return mujoco.MjSpec.from_file(str(self.path))

    def bounds(self) -> Box:
        """Bounds of regions, obstacles and spawns, m."""
        boxes = [b for r in self.regions for b in r.boxes]
        data = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, data)
        for g in self.obstacle_geoms + self.unknown_obstacle_geoms:
            fp = geom_footprint(self.model, data, g)
            if fp is not None:
                boxes.append(footprint_bounds(fp))
        boxes += [(s.x, s.y, s.x, s.y) for s in self.spawns]
        b = np.array(boxes)
        return (b[:, 0].min(), b[:, 1].min(), b[:, 2].max(), b[:, 3].max())

    def grid(
        self,
        resolution: float = DEFAULT_RESOLUTION_M,
        *,
        robot_radius: float,
        include_unknown: bool = False,
    ) -> GridMap:
        """The occupancy grid of the world's obstacles, inflated by ``robot_radius``.

        ``include_unknown=False`` (the robots' prior map) leaves out the
        ``obstacle/<k>`` geoms that the robots do not know about. Cached.
        """
        key = (resolution, robot_radius, include_unknown)
        if key not in self._grids:
            geoms = self.obstacle_geoms + (self.unknown_obstacle_geoms if include_unknown else ())
            data = mujoco.MjData(self.model)
            mujoco.mj_kinematics(self.model, data)
            fps = [fp for g in geoms if (fp := geom_footprint(self.model, data, g)) is not None]
            xmin, ymin, xmax, ymax = self.bounds()
            pad = max(robot_radius, resolution) + 0.25
            self._grids[key] = grid_from_footprints(
                fps, (xmin - pad, ymin - pad, xmax + pad, ymax + pad), resolution, robot_radius
            )
        return self._grids[key]

    def sight_grid(self, height_m: float, resolution: float = DEFAULT_RESOLUTION_M) -> GridMap:
        """The obstacles that reach ``height_m`` (m) above the floor, on the cells of
        :meth:`grid` (not inflated): what blocks a camera's view at that height. The
        ``obstacle/<k>`` geoms are included (the camera sees what the map does not
        know). Cached."""
        key = ("sight", resolution, height_m)
        if key not in self._grids:
            geoms = self.obstacle_geoms + self.unknown_obstacle_geoms
            data = mujoco.MjData(self.model)
            mujoco.mj_kinematics(self.model, data)
            band = (height_m, height_m)
            fps = [fp for g in geoms if (fp := geom_footprint(self.model, data, g, band))]
            like = self.grid(resolution, robot_radius=0.0)
            occ = rasterize(fps, like.shape, like.origin, resolution)
            self._grids[key] = GridMap(like.origin, resolution, occ, 0.0)
        return self._grids[key]

    def region_at(self, x: float, y: float) -> int | None:
        """Index of the region whose boxes hold the point ``(x, y)`` (m), or None.

        Boxes are half-open, ``[xmin, xmax) × [ymin, ymax)`` as in ``box_mask``, so a
        point on a boundary that two regions share belongs to one of them, the one
        above or to the right of it, whose mask holds the cell beyond the boundary.
        """
        for j, region in enumerate(self.regions):
            if any(b[0] <= x < b[2] and b[1] <= y < b[3] for b in region.boxes):
                return j
        return None

    def fixed_target_colors(self) -> list[tuple[FixedTarget, str, int]]:
        """Each fixed target with its palette colour name and its region index.

        Raises:
            WorldError: a target whose colour is not a palette colour, that stands
                in no region, or that shares its colour with another target (the
                detector tells targets apart by colour).
        """
        out: list[tuple[FixedTarget, str, int]] = []
        owner: dict[str, FixedTarget] = {}
        for t in self.fixed_targets:
            element = f"target/{t.name}"
            color = color_of(t.rgba)
            if color is None:
                rgba = " ".join(f"{v:g}" for v in t.rgba)
                raise WorldError(
                    self.path,
                    element,
                    f'rgba "{rgba}" is not a target colour; give it the rgba of one of '
                    f"{', '.join(TARGET_COLORS)} (mjsearch.world.palette.TARGET_COLORS)",
                )
            if color in owner:
                raise WorldError(
                    self.path,
                    f"target/{owner[color].name} and {element}",
                    f"both are {color}, but the detector tells targets apart by colour; "
                    f"give each fixed target its own colour, one of {', '.join(TARGET_COLORS)}",
                )
            owner[color] = t
            x, y = t.position[:2]
            region = self.region_at(x, y)
            if region is None:
                raise WorldError(
                    self.path,
                    element,
                    f"the target at ({x:.2f}, {y:.2f}) stands in no region; move it into a "
                    "region/<ID> box or add a region around it",
                )
            out.append((t, color, region))
        return out

    def lookalike_warnings(self) -> list[str]:
        """One line per geom a camera would take for a target (its colour lies in a
        target colour's detector band): a source of false finds."""
        return [
            f"{self.path}: geom {name!r} looks {color} to the target detector; the "
            "robots may report it as a target (a false find): give it another colour"
            for name, color in self.lookalikes
        ]

    def region_masks(self, grid: GridMap) -> np.ndarray:
        """``(J, rows, cols)`` bool: cells whose centre lies in each region."""
        return np.stack([grid.box_mask(r.boxes) for r in self.regions])

    def validate(self, n_robots: int = 1, *, robot_radius: float) -> None:
        """Check the rules that depend on the team: spawns and reachability.

        The free space the team can reach is the union of the components of its
        spawn cells (``GridMap.reachable_from``, the planner's connectivity), the
        same rule that the region tables use. Also checks the fixed targets'
        colours and regions (``fixed_target_colours``).

        Raises:
            WorldError: fewer spawns than robots, a spawn inside an obstacle
                (closer than ``robot_radius`` to one), a region that holds no grid
                cell, an unreachable region, a region whose reachable floor is in
                parts that no path joins, an entry point in an obstacle or off that
                floor, or a fixed target that breaks a rule of ``fixed_target_colours``.
        """
        if n_robots > len(self.spawns):
            raise WorldError(
                self.path,
                "spawn sites",
                f"{len(self.spawns)} spawn site(s) for {n_robots} robot(s): add "
                f'<site name="spawn/{len(self.spawns)}" .../> or run fewer robots',
            )
        grid = self.grid(robot_radius=robot_radius)
        cells = []
        for s in self.spawns:
            cell = grid.world_to_cell(s.x, s.y)
            if not grid.contains(*cell) or grid.blocked[cell]:
                raise WorldError(
                    self.path,
                    f"spawn/{s.index}",
                    f"spawn point ({s.x:.2f}, {s.y:.2f}) is inside an obstacle or closer "
                    f"than the robot radius {robot_radius:.2f} m to one; move it to open floor",
                )
            cells.append(cell)
        team = cells[:n_robots] or cells
        reach = grid.reachable_from(team)
        first_spawn: dict[int, int] = {}  # component → the first team spawn in it
        for k, cell in enumerate(team):
            first_spawn.setdefault(grid.component_of(*cell), k)
        for region, mask in zip(self.regions, self.region_masks(grid), strict=True):
            if not mask.any():
                raise WorldError(
                    self.path,
                    f"region/{region.id}",
                    f"its boxes ({region.area:.2g} m²) hold the centre of no cell of the "
                    f"{grid.resolution:g} m grid; make the region larger",
                )
            if not (mask & reach).any():
                raise WorldError(
                    self.path,
                    f"region/{region.id}",
                    "no robot can reach this region from the spawn points (with the robot "
                    f"radius {robot_radius:.2f} m); widen its door or remove what blocks it",
                )
            parts = sorted(set(np.unique(grid.components[mask & reach]).tolist()) - {0})
            if len(parts) > 1:
                by = [f"spawn/{first_spawn[part]}" for part in parts]
                raise WorldError(
                    self.path,
                    f"region/{region.id}",
                    f"its free floor lies in {len(parts)} parts that no path joins (reached "
                    f"from {' and '.join(by)}), but a robot covers a region in one piece: "
                    "split it into one region per part, or open a way between the parts",
                )
            if region.entry is not None:
                x, y = region.entry
                cell = grid.world_to_cell(x, y)
                where = f"the entry point ({x:.2f}, {y:.2f})"
                if not grid.contains(*cell) or grid.blocked[cell]:
                    raise WorldError(
                        self.path,
                        f"entry/{region.id}",
                        f"{where} is inside an obstacle or closer than the robot radius "
                        f"{robot_radius:.2f} m to one; move it to open floor",
                    )
                if grid.component_of(*cell) not in parts:
                    raise WorldError(
                        self.path,
                        f"entry/{region.id}",
                        f"no robot can reach {where} from the region's free floor; move it "
                        "onto the region's floor where a robot comes",
                    )
        self.fixed_target_colors()


def resolve_world_path(name_or_path: str | Path) -> Path:
    """A world file path from a path or a bundled world's name (``office_25``)."""
    path = Path(name_or_path)
    if path.is_file():
        return path
    bundled = WORLDS_DIR / f"{name_or_path}.xml"
    if bundled.is_file():
        return bundled
    names = ", ".join(sorted(p.stem for p in WORLDS_DIR.glob("*.xml")))
    raise WorldError(
        path, "world", f"no such file or bundled world; give an MJCF path or one of: {names}"
    )


def load_world(name_or_path: str | Path) -> World:
    """Read and check a world's semantics.

    Raises:
        WorldError: the file cannot be read or compiled (MuJoCo's message
            quoted), or it breaks a rule of the world format.
    """
    path = resolve_world_path(name_or_path)
    check_numbers(path)
    # MuJoCo prints its warnings (a NaN it read, say) to stderr and MUJOCO_LOG.TXT in
    # the current folder, naming no element: take them, and refuse the file instead.
    warnings: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        model = mujoco.MjSpec.from_file(str(path)).compile()
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise WorldError(path, "mujoco", f'MuJoCo cannot compile this file: "{message}"') from None
    finally:
        mujoco.set_mju_user_warning(previous)
    if warnings:
        check_numbers(path, every_attribute=True)  # names the element of a NaN
        message = " ".join(warnings[0].split())
        fix = "replace each NaN in it with a number" if "NaN" in message else "fix what it names"
        raise WorldError(path, "mujoco", f'MuJoCo warns about this file: "{message}"; {fix}')
    return read_semantics(model, path)


def _name(model: mujoco.MjModel, obj: int, i: int) -> str:
    return mujoco.mj_id2name(model, obj, i) or ""


def read_semantics(model: mujoco.MjModel, path: Path | str) -> World:
    """The search semantics of a compiled world ``model`` read from ``path``."""
    path = Path(path)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    regions = _read_regions(model, data, path)
    priors = _read_priors(model, path)
    _check_priors(regions, priors, path)
    entries = _read_entries(model, data, path, regions)  # checked below
    region_list = tuple(
        Region(rid, tuple(boxes), priors[rid], entries.get(rid)) for rid, boxes in regions.items()
    )
    floor = _read_floor(model, data, path)
    obstacles, unknown = _read_obstacles(model, floor)
    spawns = _read_spawns(model, data, path)
    _check_extent(model, data, path, regions, spawns, obstacles + unknown)
    _check_on_floor(model, data, path, floor, regions, spawns)
    _check_entries(path, regions, entries)
    return World(
        path=path,
        model=model,
        regions=region_list,
        spawns=spawns,
        floor_geom=floor,
        obstacle_geoms=obstacles,
        unknown_obstacle_geoms=unknown,
        fixed_targets=_read_fixed_targets(model, data),
        lookalikes=_read_lookalikes(model),
        info=_read_info(model),
    )


def _read_regions(model, data, path) -> dict[str, list[Box]]:
    regions: dict[str, list[Box]] = {}
    for i in range(model.nsite):
        name = _name(model, _O.mjOBJ_SITE, i)
        if not name.startswith("region/"):
            continue
        match = _REGION.match(name)
        if match is None:
            raise WorldError(
                path, f"site {name!r}", "region sites are named region/<ID> or region/<ID>/<k>"
            )
        if model.site_type[i] != mujoco.mjtGeom.mjGEOM_BOX:
            raise WorldError(path, f"site {name!r}", 'a region site must have type="box"')
        rot = data.site_xmat[i].reshape(3, 3)
        yaw = math.atan2(rot[1, 0], rot[0, 0])
        quarter = round(yaw / (math.pi / 2))
        if abs(yaw - quarter * math.pi / 2) > 1e-6 or abs(rot[2, 2]) < 1 - 1e-6:
            raise WorldError(
                path, f"site {name!r}", "region boxes must be axis-aligned (no rotation)"
            )
        hx, hy = model.site_size[i][:2]
        if quarter % 2:
            hx, hy = hy, hx
        cx, cy = data.site_xpos[i][:2]
        box = (float(cx - hx), float(cy - hy), float(cx + hx), float(cy + hy))
        if not all(math.isfinite(v) for v in box):
            raise WorldError(path, f"site {name!r}", "its position or size is not finite")
        regions.setdefault(match.group(1), []).append(box)
    if not regions:
        raise WorldError(
            path, "regions", 'no region sites: add <site name="region/<ID>" type="box" .../>'
        )
    return regions


def _read_priors(model, path) -> dict[str, float]:
    priors: dict[str, float] = {}
    for i in range(model.nnumeric):
        name = _name(model, _O.mjOBJ_NUMERIC, i)
        if not name.startswith("prior/"):
            continue
        adr, size = model.numeric_adr[i], model.numeric_size[i]
        if size != 1:
            raise WorldError(path, f"numeric {name!r}", "a prior holds exactly one number")
        priors[name.removeprefix("prior/")] = float(model.numeric_data[adr])
    return priors


def _check_priors(regions: dict, priors: dict[str, float], path: Path) -> None:
    for rid in regions:
        if rid not in priors:
            raise WorldError(
                path,
                f"region/{rid}",
                f'region has no prior: add <numeric name="prior/{rid}" data="..."/> to <custom>',
            )
    for rid, value in priors.items():
        if rid not in regions:
            raise WorldError(
                path,
                f"prior/{rid}",
                f'prior names no region: add <site name="region/{rid}" type="box" .../> '
                "or remove the prior",
            )
        if not math.isfinite(value):
            raise WorldError(path, f"prior/{rid}", f"prior {value} is not a finite number ≥ 0")
        if value < 0:
            raise WorldError(path, f"prior/{rid}", f"prior {value} is negative; priors are ≥ 0")
    total = sum(priors.values())
    if abs(total - 1.0) > PRIOR_TOLERANCE:
        raise WorldError(
            path,
            "priors",
            f"priors sum to {total:.9g}, not 1 (tolerance {PRIOR_TOLERANCE:g}); "
            "rescale them so that they sum to 1",
        )


def _read_entries(model, data, path, regions) -> dict[str, tuple[float, float]]:
    entries = {}
    for i in range(model.nsite):
        name = _name(model, _O.mjOBJ_SITE, i)
        if not name.startswith("entry/"):
            continue
        rid = name.removeprefix("entry/")
        if rid not in regions:
            raise WorldError(path, f"site {name!r}", f"entry point for unknown region {rid!r}")
        entries[rid] = (float(data.site_xpos[i][0]), float(data.site_xpos[i][1]))
    return entries


def _check_entries(path, regions, entries) -> None:
    """A given entry point lies in one of its region's boxes."""
    eps = 1e-6
    for rid, (x, y) in entries.items():
        if not any(
            b[0] - eps <= x <= b[2] + eps and b[1] - eps <= y <= b[3] + eps for b in regions[rid]
        ):
            raise WorldError(
                path,
                f"entry/{rid}",
                f"the entry point ({x:.4g}, {y:.4g}) lies outside region/{rid}; "
                "move it into one of the region's boxes",
            )


def _read_spawns(model, data, path) -> tuple[Spawn, ...]:
    spawns = {}
    for i in range(model.nsite):
        name = _name(model, _O.mjOBJ_SITE, i)
        match = _SPAWN.match(name)
        if match is None:
            continue
        if not _SPAWN_INDEX.match(match.group(1)):
            raise WorldError(
                path,
                f"site {name!r}",
                "spawn sites are named spawn/0, spawn/1, … (a number, no sign or leading zero)",
            )
        rot = data.site_xmat[i].reshape(3, 3)
        x, y = data.site_xpos[i][:2]
        yaw = math.atan2(rot[1, 0], rot[0, 0])
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise WorldError(path, f"site {name!r}", "its position or heading is not finite")
        spawns[int(match.group(1))] = Spawn(int(match.group(1)), float(x), float(y), yaw)
    for k in range(len(spawns)):
        if k not in spawns:
            after = min(i for i in spawns if i > k)
            raise WorldError(
                path,
                f"spawn/{after}",
                f"there is no spawn/{k}, but spawn sites are numbered 0, 1, 2, … without gaps: "
                f"rename spawn/{after} to spawn/{k}",
            )
    return tuple(spawns[k] for k in range(len(spawns)))


def _read_floor(model, data, path) -> int:
    g = mujoco.mj_name2id(model, _O.mjOBJ_GEOM, "floor")
    if g < 0:
        raise WorldError(path, "floor", 'no floor: add <geom name="floor" type="plane" .../>')
    kind = model.geom_type[g]
    if kind == mujoco.mjtGeom.mjGEOM_PLANE:
        if abs(data.geom_xpos[g][2]) > 1e-6 or abs(data.geom_xmat[g][8]) < 1 - 1e-6:
            raise WorldError(path, "geom 'floor'", "the floor plane must be horizontal at z = 0")
    elif kind == mujoco.mjtGeom.mjGEOM_BOX:
        top = data.geom_xpos[g][2] + model.geom_size[g][2]
        if abs(top) > 1e-6:
            raise WorldError(
                path, "geom 'floor'", f"a box floor must have its top at z = 0 (it is at {top:g})"
            )
    else:
        raise WorldError(path, "geom 'floor'", "the floor must be a plane or a box")
    return g


def _is_excluded(model, g: int) -> bool:
    """Robots and targets are not obstacles of the map."""
    names = (_name(model, _O.mjOBJ_GEOM, g), _name(model, _O.mjOBJ_BODY, model.geom_bodyid[g]))
    return any(n.startswith(("robot_", "target/")) for n in names)


def _read_obstacles(model, floor: int) -> tuple[tuple[int, ...], tuple[int, ...]]:
    known, unknown = [], []
    for g in range(model.ngeom):
        if g == floor or (model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0):
            continue
        if _is_excluded(model, g):
            continue
        names = (_name(model, _O.mjOBJ_GEOM, g), _name(model, _O.mjOBJ_BODY, model.geom_bodyid[g]))
        (unknown if any(n.startswith("obstacle/") for n in names) else known).append(g)
    return tuple(known), tuple(unknown)


def _geom_label(model, g: int) -> str:
    name = _name(model, _O.mjOBJ_GEOM, g)
    if name:
        return f"geom {name!r}"
    body = _name(model, _O.mjOBJ_BODY, model.geom_bodyid[g])
    return f"geom #{g} of body {body!r}" if body else f"geom #{g}"


def _check_extent(model, data, path, regions, spawns, geoms) -> None:
    """Every part of the map is finite and the world fits in ``MAX_WORLD_SIZE_M``."""
    parts: list[tuple[str, Box]] = [
        (f"region/{r}", b) for r, boxes in regions.items() for b in boxes
    ]
    parts += [(f"spawn/{s.index}", (s.x, s.y, s.x, s.y)) for s in spawns]
    for g in geoms:
        fp = geom_footprint(model, data, g)
        if fp is not None:
            parts.append((_geom_label(model, g), tuple(float(v) for v in footprint_bounds(fp))))
    for label, box in parts:
        if not all(math.isfinite(v) for v in box):
            raise WorldError(path, label, "its position or size is not finite; give finite numbers")
    b = np.array([box for _, box in parts])
    width, height = b[:, 2].max() - b[:, 0].min(), b[:, 3].max() - b[:, 1].min()
    if max(width, height) <= MAX_WORLD_SIZE_M:
        return
    cx = np.median((b[:, 0] + b[:, 2]) / 2)
    cy = np.median((b[:, 1] + b[:, 3]) / 2)
    reach = np.maximum(np.abs(b[:, [0, 2]] - cx).max(axis=1), np.abs(b[:, [1, 3]] - cy).max(axis=1))
    label, (x0, y0, x1, y1) = parts[int(np.argmax(reach))]
    raise WorldError(
        path,
        label,
        f"it spans x {x0:.4g} … {x1:.4g} m, y {y0:.4g} … {y1:.4g} m, which makes the world "
        f"{width:.4g} m × {height:.4g} m; a world is at most {MAX_WORLD_SIZE_M:g} m across: "
        "move or shrink it",
    )


def _check_on_floor(model, data, path, floor: int, regions, spawns) -> None:
    """With a box floor, every region box and spawn point stands on its top."""
    if model.geom_type[floor] != mujoco.mjtGeom.mjGEOM_BOX:
        return  # a plane is infinite
    centre = data.geom_xpos[floor]
    rot = data.geom_xmat[floor].reshape(3, 3)
    hx, hy = model.geom_size[floor][:2]
    corners = np.array([centre + rot @ (u, v, 0.0) for u in (-hx, hx) for v in (-hy, hy)])
    (fx0, fy0), (fx1, fy1) = corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)
    covers = f"geom 'floor' covers x {fx0:.4g} … {fx1:.4g} m, y {fy0:.4g} … {fy1:.4g} m"

    def on_floor(x: float, y: float) -> bool:
        u, v, _ = rot.T @ (np.array([x, y, centre[2]]) - centre)
        return abs(u) <= hx + 1e-6 and abs(v) <= hy + 1e-6

    def box_on_floor(box: Box) -> bool:
        x0, y0, x1, y1 = box
        return all(on_floor(x, y) for x in (x0, x1) for y in (y0, y1))

    if not any(box_on_floor(b) for boxes in regions.values() for b in boxes):
        raise WorldError(
            path,
            "geom 'floor'",
            f"it covers x {fx0:.4g} … {fx1:.4g} m, y {fy0:.4g} … {fy1:.4g} m, but no region "
            "stands on it; move or enlarge the floor box to hold the regions",
        )
    for rid, boxes in regions.items():
        for x0, y0, x1, y1 in boxes:
            if not box_on_floor((x0, y0, x1, y1)):
                raise WorldError(
                    path,
                    f"region/{rid}",
                    f"its box x {x0:.4g} … {x1:.4g} m, y {y0:.4g} … {y1:.4g} m reaches off "
                    f"the floor ({covers}); move the region onto the floor or enlarge the floor",
                )
    for s in spawns:
        if not on_floor(s.x, s.y):
            raise WorldError(
                path,
                f"spawn/{s.index}",
                f"spawn point ({s.x:.4g}, {s.y:.4g}) is off the floor ({covers}); "
                "move it onto the floor",
            )


def _read_fixed_targets(model, data) -> tuple[FixedTarget, ...]:
    targets = []
    for g in range(model.ngeom):
        name = _name(model, _O.mjOBJ_GEOM, g)
        if name.startswith("target/"):
            targets.append(
                FixedTarget(
                    name.removeprefix("target/"),
                    tuple(float(v) for v in data.geom_xpos[g]),
                    tuple(float(v) for v in model.geom_rgba[g]),
                )
            )
    return tuple(targets)


RENDERED_GEOM_GROUPS = (0, 1, 2)
"""Geom groups the robots' cameras render (``CameraConfig.geom_groups``)."""
_DEFAULT_RGBA = (0.5, 0.5, 0.5, 1.0)


def _read_lookalikes(model) -> tuple[tuple[str, str], ...]:
    """Visible non-target geoms whose colour is in a target colour's detector band."""
    out = []
    for g in range(model.ngeom):
        name = _name(model, _O.mjOBJ_GEOM, g)
        if name.startswith("target/") or model.geom_group[g] not in RENDERED_GEOM_GROUPS:
            continue
        rgba = tuple(float(v) for v in model.geom_rgba[g])
        mat = int(model.geom_matid[g])
        if mat >= 0 and np.allclose(rgba, _DEFAULT_RGBA):  # MuJoCo draws the material's
            rgba = tuple(float(v) for v in model.mat_rgba[mat])
        if rgba[3] <= 0.0:
            continue
        color = color_of(rgba)
        if color is not None:
            out.append((name or f"#{g}", color))
    return tuple(out)


def _read_info(model) -> str:
    t = mujoco.mj_name2id(model, _O.mjOBJ_TEXT, "mjsearch/info")
    if t < 0:
        return ""
    adr, size = model.text_adr[t], model.text_size[t]
    return bytes(model.text_data[adr : adr + size]).rstrip(b"\0").decode()


def bundled_world_names() -> Sequence[str]:
    """Names of the worlds shipped in ``worlds/``."""
    return sorted(p.stem for p in WORLDS_DIR.glob("*.xml") if _BUNDLED.match(p.stem))
