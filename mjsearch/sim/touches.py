"""Collisions of a full run: touches between robots, or of a robot with anything solid.

A touch is a geom pair in contact; it counts once, when it starts (a pair that
stays in contact over many steps is one touch, and counts again after it parts).
Counted at every physics step (:meth:`TouchCounter.count`), so that a graze shorter
than a control period is not missed.
"""

from __future__ import annotations

import mujoco
import numpy as np


def robot_of_geoms(model: mujoco.MjModel) -> dict[int, int]:
    """Geom id → robot index for the geoms of the bodies ``robot_<k>/…``."""
    out = {}
    for g in range(model.ngeom):
        body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.geom_bodyid[g])
        if body and body.startswith("robot_"):
            out[g] = int(body.split("/")[0].removeprefix("robot_"))
    return out


def solid_geoms(model: mujoco.MjModel, robot_geoms) -> set[int]:
    """Walls, furniture, obstacles and targets: what a robot must not touch (every
    colliding geom but the floor and the robots' own)."""
    floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    return {
        g
        for g in range(model.ngeom)
        if g != floor
        and g not in robot_geoms
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    }


class TouchCounter:
    """Counts the touches of one model's robots in the contacts of its ``data``.

    Attributes:
        counts: ``(ngeom, ngeom)`` bool, whether a contact of that pair is a touch.
        collisions: touches counted so far.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.data = data
        robot_geoms = robot_of_geoms(model)
        robot_of = np.full(model.ngeom, -1)
        robot_of[list(robot_geoms)] = list(robot_geoms.values())
        solid = np.zeros(model.ngeom, dtype=bool)
        solid[list(solid_geoms(model, robot_geoms))] = True
        ra, rb = robot_of[:, None], robot_of[None, :]
        self.counts = ((ra >= 0) | (rb >= 0)) & (
            ((ra >= 0) & (rb >= 0) & (ra != rb)) | solid[:, None] | solid[None, :]
        )
        self._rows: list[list[bool]] = self.counts.tolist()
        self._touching: set[tuple[int, int]] = set()
        self.collisions = 0

    def count(self) -> None:
        """Count the touches that started with the data's current contacts.

        Called at every physics step, so it stays in plain Python: a handful of
        contacts, looked up in the geom-pair table as lists (about 3 µs; NumPy's
        per-call overhead on arrays this small is four times that)."""
        touching = set()
        rows = self._rows
        for a, b in self.data.contact.geom.tolist():
            if rows[a][b]:
                touching.add((a, b) if a < b else (b, a))
        if touching:
            self.collisions += len(touching - self._touching)
        self._touching = touching
