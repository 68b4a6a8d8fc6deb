"""Small geometry on routes: polylines and point sets in world xy (m), arrays ``(n, 2)``."""

from __future__ import annotations

import math

import numpy as np


def rest_of(route: np.ndarray, here: np.ndarray) -> np.ndarray:
    """The polyline ``route`` from its point nearest to ``here`` on."""
    if len(route) < 2:
        return route.reshape(-1, 2)
    a, b = route[:-1], route[1:]
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", here - a, ab) / np.where(length2 > 0, length2, 1), 0, 1)
    closest = a + t[:, None] * ab
    k = int(np.argmin(np.einsum("ij,ij->i", closest - here, closest - here)))
    return np.vstack([closest[k], route[k + 1 :]])


def distance_to(polyline: np.ndarray, point: np.ndarray) -> float:
    """Distance from ``point`` to the polyline, m."""
    if len(polyline) == 1:
        return float(np.hypot(*(polyline[0] - point)))
    return float(np.hypot(*(rest_of(polyline, point)[0] - point)))


def densify(points: np.ndarray, step: float) -> np.ndarray:
    """Points along the polyline ``points`` at most ``step`` m apart, its vertices kept."""
    if len(points) < 2:
        return points.reshape(-1, 2)
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        n = max(int(math.ceil(math.hypot(*(b - a)) / step)), 1)
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)


def within(pts: np.ndarray, x: float, y: float, radius: float) -> np.ndarray:
    """The points closer than ``radius`` (m) to ``(x, y)``."""
    d = pts - [x, y]
    return pts[np.einsum("ij,ij->i", d, d) < radius * radius]
