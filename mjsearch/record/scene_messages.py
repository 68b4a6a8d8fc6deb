"""The 3D scene's messages: ``/scene/world``, ``/scene/regions`` and ``/scene/targets``.

Each is a ``foxglove.SceneUpdate`` in the ``world`` frame. Entities carry in
their metadata what the video reads back (a target's colour, radius, finder).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from foxglove import messages as fm

from mjsearch.record.colors import probability_rgb
from mjsearch.record.map_messages import RegionLayout
from mjsearch.record.message_parts import IDENTITY, color, quat, vec3
from mjsearch.record.plain_data import WORLD_FRAME, Cuboid, TargetMark


def region_text(rid: str, p: float) -> str:
    """A region's label: its id over its probability."""
    return f"{rid}\np={p:.3f}"


def world_scene(ts: fm.Timestamp, groups: Mapping[str, Sequence[Cuboid]]) -> fm.SceneUpdate:
    """One entity per group (``"walls"``, ``"obstacles"``, …) of boxes."""
    entities = [
        fm.SceneEntity(
            timestamp=ts,
            frame_id=WORLD_FRAME,
            id=str(name),
            cubes=[
                fm.CubePrimitive(
                    pose=fm.Pose(position=vec3(c.center), orientation=quat(c.quat)),
                    size=vec3(c.size),
                    color=color(c.rgba),
                )
                for c in cuboids
            ],
            metadata=[fm.KeyValuePair(key="names", value=",".join(c.name for c in cuboids))],
        )
        for name, cuboids in groups.items()
    ]
    return fm.SceneUpdate(entities=entities)


def region_scene(ts: fm.Timestamp, layout: RegionLayout, p: np.ndarray) -> fm.SceneUpdate:
    """A tile per region box, coloured by ``p`` relative to its maximum, with id and p."""
    top = float(p.max()) if len(p) and p.max() > 0 else 1.0
    rgb = probability_rgb(p / top) / 255.0
    entities = []
    for j, (rid, boxes) in enumerate(zip(layout.ids, layout.boxes, strict=True)):
        tile = color((*rgb[j], 0.55 if p[j] > 0 else 0.25))
        cubes = [
            fm.CubePrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.5 * (x0 + x1), y=0.5 * (y0 + y1), z=0.005),
                    orientation=IDENTITY,
                ),
                size=fm.Vector3(x=x1 - x0, y=y1 - y0, z=0.01),
                color=tile,
            )
            for x0, y0, x1, y1 in boxes
        ]
        lx, ly = layout.label_xys[j]
        text = fm.TextPrimitive(
            pose=fm.Pose(position=fm.Vector3(x=lx, y=ly, z=0.3), orientation=IDENTITY),
            billboard=True,
            font_size=14.0,
            scale_invariant=True,
            color=fm.Color(r=0.05, g=0.05, b=0.05, a=1.0),
            text=region_text(rid, p[j]),
        )
        entities.append(
            fm.SceneEntity(
                timestamp=ts,
                frame_id=WORLD_FRAME,
                id=f"region/{rid}",
                cubes=cubes,
                texts=[text],
                metadata=[fm.KeyValuePair(key="probability", value=f"{p[j]:.6g}")],
            )
        )
    return fm.SceneUpdate(entities=entities)


def target_scene(ts: fm.Timestamp, targets: Sequence[TargetMark]) -> fm.SceneUpdate:
    """Every target as a sphere; found ones opaque, with a ring and a label."""
    return fm.SceneUpdate(entities=[_target_entity(ts, m) for m in targets])


def _found_parts(
    m: TargetMark, d: float
) -> tuple[list[fm.CylinderPrimitive], list[fm.TextPrimitive]]:
    """The ring (``3 d`` across, m) and the label of a found target."""
    x, y, z = (float(v) for v in m.position)
    ring = fm.CylinderPrimitive(
        pose=fm.Pose(position=fm.Vector3(x=x, y=y, z=0.01), orientation=IDENTITY),
        size=fm.Vector3(x=3 * d, y=3 * d, z=0.02),
        bottom_scale=1.0,
        top_scale=1.0,
        color=fm.Color(r=0.1, g=0.8, b=0.2, a=0.6),
    )
    who = "" if m.found_by is None else f" by robot_{m.found_by}"
    label = fm.TextPrimitive(
        pose=fm.Pose(position=fm.Vector3(x=x, y=y, z=z + 0.4), orientation=IDENTITY),
        billboard=True,
        font_size=14.0,
        scale_invariant=True,
        color=fm.Color(r=0.0, g=0.4, b=0.0, a=1.0),
        text=f"{m.name} found{who}",
    )
    return [ring], [label]


def _target_entity(ts: fm.Timestamp, m: TargetMark) -> fm.SceneEntity:
    r, g, b = (float(v) for v in m.rgba[:3])
    d = 2.0 * m.radius
    sphere = fm.SpherePrimitive(
        pose=fm.Pose(position=vec3(m.position), orientation=IDENTITY),
        size=fm.Vector3(x=d, y=d, z=d),
        color=fm.Color(r=r, g=g, b=b, a=1.0 if m.found else 0.45),
    )
    cylinders, texts = _found_parts(m, d) if m.found else ([], [])
    return fm.SceneEntity(
        timestamp=ts,
        frame_id=WORLD_FRAME,
        id=f"target/{m.name}",
        spheres=[sphere],
        cylinders=cylinders,
        texts=texts,
        metadata=[
            fm.KeyValuePair(key="found", value="true" if m.found else "false"),
            fm.KeyValuePair(key="found_by", value="" if m.found_by is None else str(m.found_by)),
            fm.KeyValuePair(key="rgba", value=",".join(repr(float(v)) for v in m.rgba)),
            fm.KeyValuePair(key="radius", value=repr(float(m.radius))),
        ],
    )
