"""Small Foxglove message parts shared by the message builders: vectors, rotations, colours."""

from __future__ import annotations

import math
from collections.abc import Sequence

from foxglove import messages as fm

OPTICAL_FROM_CAMERA = fm.Quaternion(x=1.0, y=0.0, z=0.0, w=0.0)
"""The optical frame in the MuJoCo camera frame: 180° about x."""
IDENTITY = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
ZERO = fm.Vector3(x=0.0, y=0.0, z=0.0)


def vec3(v: Sequence[float]) -> fm.Vector3:
    """A Foxglove vector from the first three values of ``v`` (m)."""
    return fm.Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def quat(wxyz: Sequence[float]) -> fm.Quaternion:
    """A Foxglove quaternion from MuJoCo's (w, x, y, z) order."""
    return fm.Quaternion(x=float(wxyz[1]), y=float(wxyz[2]), z=float(wxyz[3]), w=float(wxyz[0]))


def color(rgba: Sequence[float]) -> fm.Color:
    """A Foxglove colour from RGB or RGBA in [0, 1] (opaque when alpha is missing)."""
    a = float(rgba[3]) if len(rgba) > 3 else 1.0
    return fm.Color(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=a)


def yaw_quat(yaw: float) -> fm.Quaternion:
    """The rotation by ``yaw`` (rad) about +z."""
    return fm.Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


def timestamp(ns: int) -> fm.Timestamp:
    """A Foxglove timestamp of ``ns`` nanoseconds since the Unix epoch."""
    sec, nsec = divmod(ns, 1_000_000_000)
    return fm.Timestamp(sec, nsec)
