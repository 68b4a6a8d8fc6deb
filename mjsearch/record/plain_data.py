"""The plain data a run's recording is made of, and the names it is filed under.

The recorder (:mod:`mjsearch.record.mcap_recorder`) is fed these; the video
(:mod:`mjsearch.record.video_feed`) reads them back from the recorded messages.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

DEFAULT_EPOCH_NS = 1_704_067_200_000_000_000
"""Sim time 0 on the recorded timeline: 2024-01-01T00:00:00Z, ns since the Unix epoch."""
METADATA_NAME = "mjsearch"
"""Name of the MCAP metadata record holding the run configuration."""
WORLD_ATTACHMENT = "world.xml"
"""Name of the attachment holding the compiled world MJCF."""
WORLD_FRAME = "world"
"""The fixed frame every world-placed message is in."""


@dataclass(frozen=True)
class CameraSpec:
    """A robot camera: image size (px), vertical field of view (deg) and its mount.

    ``mount_pos`` (m) and ``mount_quat`` (w, x, y, z, MuJoCo order) place the MuJoCo
    camera frame in ``robot_k/base_link`` (``model.cam_pos`` / ``model.cam_quat``
    when the camera's body is the base).
    """

    width: int
    height: int
    fovy_deg: float
    mount_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mount_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    @property
    def intrinsics(self) -> tuple[float, float, float, float]:
        """``(fx, fy, cx, cy)``, px: ``fy = (H/2)/tan(fovy/2)``, ``fx = fy``, centre."""
        fy = 0.5 * self.height / math.tan(0.5 * math.radians(self.fovy_deg))
        return fy, fy, 0.5 * self.width, 0.5 * self.height


@dataclass(frozen=True)
class Cuboid:
    """A box in the world: centre (m), full edge lengths (m), orientation, colour.

    ``quat`` is (w, x, y, z) (MuJoCo ``geom_xquat`` order); ``rgba`` in [0, 1].
    A MuJoCo box geom is ``Cuboid(name, xpos, 2 * size, quat, rgba)``.
    """

    name: str
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)


@dataclass(frozen=True)
class TargetMark:
    """A target as the recording shows it: world position (m), colour, found or not."""

    name: str
    position: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    found: bool = False
    found_by: int | None = None
    """Index of the robot that found it, if found."""
    radius: float = 0.15
    """Drawn radius, m."""


ImageBox = tuple[str, float, float, float, float]
"""A detection box in pixels: ``(label, x0, y0, x1, y1)``, x1/y1 exclusive."""


def image_boxes(detections: Sequence[Any]) -> list[ImageBox]:
    """Boxes from detector :class:`Detection` objects (``.color``, ``.bbox``) or tuples.

    Accepts ``Detection``-like objects, ``(label, (x0, y0, x1, y1))`` pairs and
    ``(label, x0, y0, x1, y1)`` tuples.
    """
    out: list[ImageBox] = []
    for d in detections:
        if hasattr(d, "bbox"):
            label, box = str(getattr(d, "color", "")), d.bbox
        elif len(d) == 2:
            label, box = str(d[0]), d[1]
        else:
            label, box = str(d[0]), d[1:]
        x0, y0, x1, y1 = (float(v) for v in box)
        out.append((label, x0, y0, x1, y1))
    return out


def yaw_of(quat_wxyz: np.ndarray) -> np.ndarray:
    """Heading (rad, from +x towards +y) of (…, 4) quaternions in (w, x, y, z) order."""
    q = np.asarray(quat_wxyz, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
