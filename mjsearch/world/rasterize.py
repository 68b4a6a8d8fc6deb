"""Rasterise a compiled model's obstacle geoms into an occupancy grid.

A geom blocks the robot when its world extent overlaps the height band
``[BAND_MIN_Z, BAND_MAX_Z]`` (m): what a Pioneer-sized robot can run into.
Its footprint is the geom's outline seen from above: a disc for a vertical
cylinder, capsule or sphere, the rotated rectangle for a box (or a mesh's
bounding box) turned about z only, and the axis-aligned bounds otherwise. A
cell is occupied when the footprint overlaps the cell square, so walls thinner
than a cell are never lost.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import mujoco
import numpy as np

from mjsearch.planning.grid import Box, GridMap

BAND_MIN_Z = 0.01
BAND_MAX_Z = 0.6

_G = mujoco.mjtGeom
_ROUND = (_G.mjGEOM_SPHERE, _G.mjGEOM_CYLINDER, _G.mjGEOM_CAPSULE)


def _local_half_extents(model: mujoco.MjModel, g: int) -> tuple[np.ndarray, np.ndarray]:
    """Centre offset and half sizes of geom ``g`` in its own frame, m."""
    size = model.geom_size[g]
    kind = model.geom_type[g]
    if kind == _G.mjGEOM_SPHERE:
        return np.zeros(3), np.full(3, size[0])
    if kind == _G.mjGEOM_CAPSULE:
        return np.zeros(3), np.array([size[0], size[0], size[0] + size[1]])
    if kind == _G.mjGEOM_CYLINDER:
        return np.zeros(3), np.array([size[0], size[0], size[1]])
    if kind in (_G.mjGEOM_BOX, _G.mjGEOM_ELLIPSOID):
        return np.zeros(3), np.array(size[:3])
    aabb = model.geom_aabb[g]
    return np.array(aabb[:3]), np.array(aabb[3:6])


def geom_footprint(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    g: int,
    band: tuple[float, float] = (BAND_MIN_Z, BAND_MAX_Z),
):
    """Footprint of geom ``g`` as ``("disc", cx, cy, r)`` or
    ``("rect", cx, cy, hx, hy, yaw)``, or None when outside the height ``band`` (m)."""
    offset, half = _local_half_extents(model, g)
    rot = data.geom_xmat[g].reshape(3, 3)
    centre = data.geom_xpos[g] + rot @ offset
    z_half = np.abs(rot[2]) @ half
    if centre[2] + z_half < band[0] or centre[2] - z_half > band[1]:
        return None
    vertical = abs(rot[2, 2]) > 1.0 - 1e-6
    if vertical and model.geom_type[g] in _ROUND:
        return ("disc", centre[0], centre[1], half[0])
    if vertical:
        yaw = math.atan2(rot[1, 0], rot[0, 0])  # the C library's on every CPU
        return ("rect", centre[0], centre[1], half[0], half[1], yaw)
    world_half = np.abs(rot) @ half
    return ("rect", centre[0], centre[1], world_half[0], world_half[1], 0.0)


def footprint_bounds(fp) -> Box:
    """Axis-aligned bounds of a footprint from :func:`geom_footprint`, m."""
    if fp[0] == "disc":
        _, cx, cy, r = fp
        return (cx - r, cy - r, cx + r, cy + r)
    _, cx, cy, hx, hy, yaw = fp
    c, s = abs(np.cos(yaw)), abs(np.sin(yaw))
    ex, ey = c * hx + s * hy, s * hx + c * hy
    return (cx - ex, cy - ey, cx + ex, cy + ey)


def rasterize(footprints: Iterable, grid_shape: tuple[int, int], origin, resolution: float):
    """Occupied cells (bool ``grid_shape``) covered by the footprints."""
    occ = np.zeros(grid_shape, dtype=bool)
    rows, cols = grid_shape
    half = resolution / 2
    eps = 1e-9
    for fp in footprints:
        xmin, ymin, xmax, ymax = footprint_bounds(fp)
        c0 = max(int(np.floor((xmin - origin[0]) / resolution)), 0)
        c1 = min(int(np.ceil((xmax - origin[0]) / resolution)), cols)
        r0 = max(int(np.floor((ymin - origin[1]) / resolution)), 0)
        r1 = min(int(np.ceil((ymax - origin[1]) / resolution)), rows)
        if c0 >= c1 or r0 >= r1:
            continue
        xs = origin[0] + (np.arange(c0, c1) + 0.5) * resolution
        ys = origin[1] + (np.arange(r0, r1) + 0.5) * resolution
        dx = xs[None, :] - fp[1]
        dy = ys[:, None] - fp[2]
        if fp[0] == "disc":
            # Nearest point of the cell square to the disc centre.
            nx = np.maximum(np.abs(dx) - half, 0.0)
            ny = np.maximum(np.abs(dy) - half, 0.0)
            hit = nx**2 + ny**2 < fp[3] ** 2 - eps
        else:
            _, _, _, hx, hy, yaw = fp
            c, s = np.cos(yaw), np.sin(yaw)
            u = c * dx + s * dy
            v = -s * dx + c * dy
            hit = (np.abs(u) < hx + half - eps) & (np.abs(v) < hy + half - eps)
        occ[r0:r1, c0:c1] |= hit
    return occ


def grid_from_footprints(
    footprints: list, bounds: Box, resolution: float, inflation_radius: float
) -> GridMap:
    """A :class:`GridMap` covering ``bounds`` (snapped outward to whole cells)."""
    xmin, ymin, xmax, ymax = bounds
    x0 = np.floor(xmin / resolution) * resolution
    y0 = np.floor(ymin / resolution) * resolution
    cols = int(np.ceil((xmax - x0) / resolution - 1e-9))
    rows = int(np.ceil((ymax - y0) / resolution - 1e-9))
    occ = rasterize(footprints, (rows, cols), (x0, y0), resolution)
    return GridMap((float(x0), float(y0)), resolution, occ, inflation_radius)
