"""Generator of single-floor office worlds, built with ``MjSpec``.

An office is one or more *wings*: a corridor (1.6–2.4 m wide) with a row of
rooms on each side (rooms 3–6 m along the corridor, 3.5–6 m deep, each with a
1 m door onto the corridor). Wings are stacked back to back along +y and joined
at their west ends by a connector corridor. Walls are 0.1 m thick and 1.2 m
high; some rooms hold a desk or a cabinet against their back wall, which leaves
most of their floor free.

Regions are the rooms and the corridor segments: each wing corridor is cut
into segments at room boundaries, and the connector into one segment between
each pair of wings (the square where the connector meets a wing corridor
belongs to that corridor's first segment, a two-box region).

Prior map: each room gets a kind (office, meeting room, lab, storage,
kitchen) with a likelihood factor; its weight is ``factor × area ×
lognormal(0, 0.3)``; corridors weigh ``0.15 × area``. The weights are
normalised and rounded to 6 decimals, the largest absorbing the rounding, so
the file's priors sum to 1 exactly. Everything comes from one seeded
generator: the same plan gives the same bytes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from mjsearch.world.semantics import SEMANTIC_SITE_GROUP

GENERATOR_VERSION = 1
WALL_THICKNESS_M = 0.1
WALL_HEIGHT_M = 1.2
DOOR_WIDTH_M = 1.0
TIMESTEP_S = 0.004  # the robot's own choice (models/p3dx/README.md)

# RGBA, all desaturated (HSV saturation < 0.35) so that nothing looks like a target.
WALL_RGBA = (0.82, 0.80, 0.76, 1.0)
FLOOR_RGBA = (0.42, 0.42, 0.44, 1.0)
DESK_RGBA = (0.55, 0.50, 0.44, 1.0)
CABINET_RGBA = (0.60, 0.62, 0.65, 1.0)

ROOM_KINDS = {"office": 1.0, "meeting": 1.6, "lab": 2.2, "storage": 0.6, "kitchen": 0.8}
ROOM_KIND_ODDS = {"office": 0.5, "meeting": 0.15, "lab": 0.15, "storage": 0.1, "kitchen": 0.1}
CORRIDOR_FACTOR = 0.15


@dataclass(frozen=True, kw_only=True)
class WingPlan:
    """Rooms on each side of one corridor and how many segments it is cut into."""

    north_rooms: int
    south_rooms: int
    corridor_segments: int

    @property
    def n_regions(self) -> int:
        return self.north_rooms + self.south_rooms + self.corridor_segments


@dataclass(frozen=True, kw_only=True)
class OfficePlan:
    """What to build: the wings (south to north) and the generator seed."""

    name: str
    seed: int
    wings: tuple[WingPlan, ...]

    @property
    def n_regions(self) -> int:
        return sum(w.n_regions for w in self.wings) + len(self.wings) - 1


def _wing(n: int, s: int, c: int) -> WingPlan:
    return WingPlan(north_rooms=n, south_rooms=s, corridor_segments=c)


# The paper's seven configurations (J = 6 … 40 regions).
BUNDLED_PLANS = {
    plan.name: plan
    for plan in (
        OfficePlan(name="office_06", seed=6, wings=(_wing(2, 2, 2),)),
        OfficePlan(name="office_10", seed=10, wings=(_wing(4, 3, 3),)),
        OfficePlan(name="office_15", seed=15, wings=(_wing(6, 5, 4),)),
        OfficePlan(name="office_20", seed=20, wings=(_wing(4, 4, 2), _wing(4, 3, 2))),
        OfficePlan(name="office_25", seed=25, wings=(_wing(5, 5, 3), _wing(5, 4, 2))),
        OfficePlan(name="office_30", seed=30, wings=(_wing(6, 6, 3), _wing(6, 5, 3))),
        OfficePlan(
            name="office_40", seed=40, wings=(_wing(5, 5, 3), _wing(5, 5, 3), _wing(5, 4, 3))
        ),
    )
}

# Small worlds (J = 4, 5, 7, 8; office_06 is the J = 6 one) for the exact optimality gap
# (mjsearch/planning/optimality.py). small_04's corridor is not a region of its own.
SMALL_PLANS = {
    plan.name: plan
    for plan in (
        OfficePlan(name="small_04", seed=4, wings=(_wing(2, 2, 0),)),
        OfficePlan(name="small_05", seed=5, wings=(_wing(2, 2, 1),)),
        OfficePlan(name="small_07", seed=7, wings=(_wing(3, 2, 2),)),
        OfficePlan(name="small_08", seed=8, wings=(_wing(3, 3, 2),)),
    )
}


@dataclass(frozen=True)
class _Rect:
    x0: float
    y0: float
    x1: float
    y1: float


@dataclass
class _Layout:
    rooms: list  # (id, rect, kind, door (x0, x1, y))
    corridors: list  # (id, [rects])
    open_edges: list  # (orientation, coord, lo, hi): corridor-to-corridor openings
    furniture: list  # (name, cx, cy, hx, hy, hz); colour from the kind's material
    spawns: list  # (x, y, yaw)


def _r(v: float) -> float:
    """Round to 1 cm, so that every coordinate prints exactly in MJCF."""
    return round(float(v), 2)


def _partition(rng: np.random.Generator, total: float, n: int, lo: float, hi: float) -> list:
    """``n`` widths in ``[lo, hi]`` (0.1 m steps) that add up to ``total``."""
    for _ in range(1000):
        w = lo + (total - n * lo) * rng.dirichlet(np.full(n, 4.0))
        w = [round(v, 1) for v in w[:-1]]
        last = round(total - sum(w), 1)
        if all(lo <= v <= hi for v in [*w, last]):
            return [*w, last]
    raise RuntimeError(f"cannot split {total} m into {n} rooms of {lo}-{hi} m")


def _layout(plan: OfficePlan) -> _Layout:
    rng = np.random.default_rng(plan.seed)
    multi = len(plan.wings) > 1
    connector_w = round(rng.uniform(1.8, 2.2), 1) if multi else 0.0
    layout = _Layout([], [], [], [], [])
    y = 0.0
    wing_corridors = []
    room_no = corridor_no = 0
    for wing in plan.wings:
        n, s = wing.north_rooms, wing.south_rooms
        lo, hi = max(3.6 * n, 3.6 * s), min(5.4 * n, 5.4 * s)
        length = round(rng.uniform(lo, hi), 1)
        corridor_w = round(rng.uniform(1.6, 2.4), 1)
        depth_s, depth_n = (round(rng.uniform(3.5, 6.0), 1) for _ in range(2))
        x_start = connector_w
        cy0, cy1 = y + depth_s, y + depth_s + corridor_w
        bounds_n = []
        for side, count, ry0, ry1, door_y in (
            ("south", s, y, cy0, cy0),
            ("north", n, cy1, cy1 + depth_n, cy1),
        ):
            widths = _partition(rng, length, count, 3.0, 6.0)
            x = x_start
            for w in widths:
                room_no += 1
                rect = _Rect(_r(x), _r(ry0), _r(x + w), _r(ry1))
                kind = str(rng.choice(list(ROOM_KIND_ODDS), p=list(ROOM_KIND_ODDS.values())))
                d0 = _r(rng.uniform(rect.x0 + 0.3, rect.x1 - 0.3 - DOOR_WIDTH_M))
                layout.rooms.append(
                    (f"room_{room_no:02d}", rect, kind, (d0, _r(d0 + DOOR_WIDTH_M), _r(door_y)))
                )
                _furnish(rng, layout, rect, side, room_no)
                if side == "north":
                    bounds_n.append(x + w)
                x += w
        # Corridor segments, cut at north-room boundaries spread along the wing.
        edges = [x_start, *bounds_n]
        picks = np.round(np.linspace(0, n, wing.corridor_segments + 1)).astype(int)
        cuts = [edges[i] for i in picks]
        rects = []
        for a, b in zip(cuts[:-1], cuts[1:], strict=True):
            corridor_no += 1
            rects.append(_Rect(_r(a), _r(cy0), _r(b), _r(cy1)))
            layout.corridors.append((f"corridor_{corridor_no:02d}", [rects[-1]]))
            if len(rects) > 1:
                layout.open_edges.append(("v", _r(a), _r(cy0), _r(cy1)))
        if multi:
            # The junction with the connector joins the wing's first segment.
            junction = _Rect(0.0, _r(cy0), _r(connector_w), _r(cy1))
            layout.corridors[-len(rects)][1].insert(0, junction)
            layout.open_edges.append(("v", _r(connector_w), _r(cy0), _r(cy1)))
        wing_corridors.append((cy0, cy1))
        y = cy1 + depth_n
    for (_, top), (bottom, _) in zip(wing_corridors[:-1], wing_corridors[1:], strict=True):
        corridor_no += 1
        layout.corridors.append(
            (f"corridor_{corridor_no:02d}", [_Rect(0.0, _r(top), _r(connector_w), _r(bottom))])
        )
        layout.open_edges.append(("h", _r(top), 0.0, _r(connector_w)))
        layout.open_edges.append(("h", _r(bottom), 0.0, _r(connector_w)))
    cy0, cy1 = wing_corridors[0]
    layout.spawns = [(_r(0.6 + 0.75 * k), _r((cy0 + cy1) / 2), 0.0) for k in range(4)]
    return layout


def _furnish(rng: np.random.Generator, layout: _Layout, rect: _Rect, side: str, k: int) -> None:
    """A desk and/or a cabinet against the room's back wall (away from the door)."""
    t = WALL_THICKNESS_M / 2 + 0.05
    back_y = rect.y0 + t if side == "south" else rect.y1 - t
    sign = 1.0 if side == "south" else -1.0
    if rng.random() < 0.6:
        hx, hy = 0.7, 0.35
        cx = _r(rng.uniform(rect.x0 + t + hx, rect.x1 - t - hx))
        cy = _r(back_y + sign * hy)
        layout.furniture.append((f"desk_{k:02d}", cx, cy, hx, hy, 0.375))
    if rng.random() < 0.35:
        hx, hy = 0.25, 0.45
        cx = _r(rect.x0 + t + hx if rng.random() < 0.5 else rect.x1 - t - hx)
        cy = _r(back_y + sign * hy)
        clash = any(
            f[0].startswith("desk") and abs(f[1] - cx) < f[3] + hx + 0.1 and abs(f[2] - cy) < 1.0
            for f in layout.furniture[-1:]
        )
        if not clash:
            layout.furniture.append((f"cabinet_{k:02d}", cx, cy, hx, hy, 0.55))


def _wall_segments(layout: _Layout) -> list[tuple[str, float, float, float, bool, bool]]:
    """Unique wall segments with doors and openings cut out.

    Each is ``(orientation, coord, lo, hi, grow_lo, grow_hi)``: ``grow_*`` says
    whether that end meets a corner (and is lengthened by half a wall thickness
    to close it) rather than a door or an opening.
    """
    lines: dict[tuple[str, float], list[list[float]]] = {}
    rects = [r for _, r, _, _ in layout.rooms] + [r for _, rs in layout.corridors for r in rs]
    for r in rects:
        lines.setdefault(("h", r.y0), []).append([r.x0, r.x1])
        lines.setdefault(("h", r.y1), []).append([r.x0, r.x1])
        lines.setdefault(("v", r.x0), []).append([r.y0, r.y1])
        lines.setdefault(("v", r.x1), []).append([r.y0, r.y1])
    holes: dict[tuple[str, float], list[tuple[float, float]]] = {}
    for o, c, lo, hi in layout.open_edges:
        holes.setdefault((o, c), []).append((lo, hi))
    for _, _, _, (d0, d1, dy) in layout.rooms:
        holes.setdefault(("h", dy), []).append((d0, d1))
    segments = []
    for key in sorted(lines):
        merged: list[list[float]] = []
        for lo, hi in sorted(lines[key]):
            if merged and lo <= merged[-1][1] + 1e-9:
                merged[-1][1] = max(merged[-1][1], hi)
            else:
                merged.append([lo, hi])
        for lo, hi in merged:
            pieces = [(lo, hi, True, True)]
            for h0, h1 in sorted(holes.get(key, [])):
                cut = []
                for a, b, ga, gb in pieces:
                    if b <= h0 + 1e-9 or a >= h1 - 1e-9:
                        cut.append((a, b, ga, gb))
                        continue
                    if h0 - a > 1e-9:
                        cut.append((a, h0, ga, False))
                    if b - h1 > 1e-9:
                        cut.append((h1, b, False, gb))
                pieces = cut
            segments += [(key[0], key[1], _r(a), _r(b), ga, gb) for a, b, ga, gb in pieces]
    return segments


def _priors(rng: np.random.Generator, layout: _Layout) -> dict[str, float]:
    weights = {}
    for rid, r, kind, _ in layout.rooms:
        area = (r.x1 - r.x0) * (r.y1 - r.y0)
        weights[rid] = ROOM_KINDS[kind] * area * float(rng.lognormal(0.0, 0.3))
    for cid, rects in layout.corridors:
        weights[cid] = CORRIDOR_FACTOR * sum((r.x1 - r.x0) * (r.y1 - r.y0) for r in rects)
    total = sum(weights.values())
    priors = {k: round(v / total, 6) for k, v in weights.items()}
    largest = max(priors, key=priors.get)
    priors[largest] = round(priors[largest] + 1.0 - sum(priors.values()), 6)
    return priors


def build_office(plan: OfficePlan) -> mujoco.MjSpec:
    """The world spec of ``plan`` (deterministic in ``plan.seed``)."""
    layout = _layout(plan)
    spec = _empty_world(plan.name)
    segments = _wall_segments(layout)
    _add_floor_and_light(spec, segments)
    _add_walls(spec, segments)
    _add_furniture(spec, layout)
    _add_semantics(spec, layout)
    prior_rng = np.random.default_rng([plan.seed, 1])
    for rid, value in _priors(prior_rng, layout).items():
        spec.add_numeric(name=f"prior/{rid}", data=[value])
    spec.add_text(name="mjsearch/info", data=json.dumps(_info(plan, layout), sort_keys=True))
    return spec


def _empty_world(name: str) -> mujoco.MjSpec:
    """A spec with the world's options, lighting defaults, classes and materials."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.option.timestep = TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.45, 0.45, 0.45]
    spec.visual.quality.shadowsize = 0
    _defaults(spec)
    spec.add_material(name="wall", rgba=list(WALL_RGBA))
    spec.add_material(name="floor", rgba=list(FLOOR_RGBA))
    spec.add_material(name="desk", rgba=list(DESK_RGBA))
    spec.add_material(name="cabinet", rgba=list(CABINET_RGBA))
    return spec


def _add_floor_and_light(spec: mujoco.MjSpec, segments: list) -> None:
    """A floor plane 1 m beyond the walls on every side and a light above its centre."""
    xs = [v for o, c, a, b, *_ in segments for v in ((c,) if o == "v" else (a, b))]
    ys = [v for o, c, a, b, *_ in segments for v in ((c,) if o == "h" else (a, b))]
    cx, cy = _r((min(xs) + max(xs)) / 2), _r((min(ys) + max(ys)) / 2)
    hx, hy = _r((max(xs) - min(xs)) / 2 + 1.0), _r((max(ys) - min(ys)) / 2 + 1.0)
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        pos=[cx, cy, 0],
        size=[hx, hy, 0.1],
        material="floor",
        default=spec.find_default("floor"),
    )
    spec.worldbody.add_light(
        name="ceiling",
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        pos=[cx, cy, 6.0],
        dir=[0.3, 0.2, -1.0],
        diffuse=[0.55, 0.55, 0.55],
        specular=[0.1, 0.1, 0.1],
        castshadow=False,
    )


def _add_walls(spec: mujoco.MjSpec, segments: list) -> None:
    """One box per wall segment (``_wall_segments``), ends at corners grown to close them."""
    half_t = WALL_THICKNESS_M / 2
    wall_class = spec.find_default("wall")
    for k, (o, c, lo, hi, grow_lo, grow_hi) in enumerate(segments):
        lo, hi = lo - half_t * grow_lo, hi + half_t * grow_hi
        half_len, mid = (hi - lo) / 2, (lo + hi) / 2
        pos = [mid, c, WALL_HEIGHT_M / 2] if o == "h" else [c, mid, WALL_HEIGHT_M / 2]
        size = [half_len, half_t, WALL_HEIGHT_M / 2]
        if o == "v":
            size[:2] = size[1::-1]
        spec.worldbody.add_geom(
            wall_class,
            name=f"wall/{k:03d}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[round(p, 3) for p in pos],
            size=[round(v, 3) for v in size],
        )


def _add_furniture(spec: mujoco.MjSpec, layout: _Layout) -> None:
    """The desks and cabinets of ``layout`` as boxes standing on the floor."""
    furniture_class = spec.find_default("furniture")
    for name, fx, fy, fhx, fhy, fhz in layout.furniture:
        spec.worldbody.add_geom(
            name=f"furniture/{name}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[fx, fy, fhz],
            size=[fhx, fhy, fhz],
            default=furniture_class,
            material="desk" if name.startswith("desk") else "cabinet",
        )


def _add_semantics(spec: mujoco.MjSpec, layout: _Layout) -> None:
    """Region sites (rooms, then corridors, one box each) and spawn sites."""
    world = spec.worldbody
    semantic = spec.find_default("semantic")
    for rid, rect, _, _ in layout.rooms:
        _region_site(world, semantic, f"region/{rid}", rect)
    for cid, rects in layout.corridors:
        for k, rect in enumerate(rects):
            name = f"region/{cid}" if k == 0 else f"region/{cid}/{k}"
            _region_site(world, semantic, name, rect)
    for k, (x, y, yaw) in enumerate(layout.spawns):
        world.add_site(
            name=f"spawn/{k}",
            pos=[x, y, 0.0],
            quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)],
            size=[0.15, 0, 0],
            rgba=[0.2, 0.2, 0.9, 0.5],
            default=semantic,
        )


def _info(plan: OfficePlan, layout: _Layout) -> dict:
    """The generator's record of how the world was made (the ``mjsearch/info`` text)."""
    return {
        "generator": "mjsearch.world.office",
        "version": GENERATOR_VERSION,
        "seed": plan.seed,
        "regions": plan.n_regions,
        "prior": "room kind factor x area x lognormal(0, 0.3); corridors 0.15 x area; normalised",
        "kinds": {rid: kind for rid, _, kind, _ in layout.rooms},
    }


def _region_site(world, semantic, name: str, rect: _Rect) -> None:
    world.add_site(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[_r((rect.x0 + rect.x1) / 2), _r((rect.y0 + rect.y1) / 2), 0.005],
        size=[round((rect.x1 - rect.x0) / 2, 3), round((rect.y1 - rect.y0) / 2, 3), 0.005],
        rgba=[0.3, 0.6, 0.9, 0.25],
        default=semantic,
    )


def _defaults(spec: mujoco.MjSpec) -> None:
    wall = spec.add_default("wall", spec.default)
    wall.geom.material = "wall"
    wall.geom.contype = 1
    wall.geom.conaffinity = 1
    wall.geom.group = 0
    furniture = spec.add_default("furniture", spec.default)
    furniture.geom.contype = 1
    furniture.geom.conaffinity = 1
    furniture.geom.group = 0
    floor = spec.add_default("floor", spec.default)
    floor.geom.contype = 1
    floor.geom.conaffinity = 1
    floor.geom.condim = 3
    semantic = spec.add_default("semantic", spec.default)
    semantic.site.group = SEMANTIC_SITE_GROUP


def write_office(plan: OfficePlan, path: Path) -> Path:
    """Build ``plan`` and write its MJCF to ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(build_office(plan).to_xml())
    return path


def write_bundled(out_dir: Path) -> list[Path]:
    """Regenerate every bundled world (the paper's and the small ones) into ``out_dir``."""
    plans = {**BUNDLED_PLANS, **SMALL_PLANS}
    return [write_office(plan, out_dir / f"{name}.xml") for name, plan in plans.items()]
