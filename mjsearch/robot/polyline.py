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


def densify(
    points: np.ndarray, step: float, box: tuple[np.ndarray, np.ndarray] | None = None
) -> np.ndarray:
    """Points along the polyline ``points`` at most ``step`` m apart, its vertices kept;
    with ``box`` = (lo, hi) (world xy corners, m), only those within it (segments that
    miss the box are not sampled at all).

    Segment ``a → b`` is sampled at ``a + (k / n) · (b − a)``, ``k = 1 … n``, with
    ``n = ⌈|b − a| / step⌉`` (at least 1): all segments at once, the same numbers."""
    points = points.reshape(-1, 2)
    a, d = points[:-1], points[1:] - points[:-1]
    n = np.array(
        [max(int(math.ceil(math.hypot(dx, dy) / step)), 1) for dx, dy in d.tolist()], np.int64
    )
    if box is not None and len(d):
        # A sample lies between its segment's ends (to rounding: the margin).
        ends_lo = np.minimum(points[:-1], points[1:]) - 1e-9
        ends_hi = np.maximum(points[:-1], points[1:]) + 1e-9
        meets = np.all((ends_hi >= box[0]) & (ends_lo <= box[1]), axis=1)
        a, d, n = a[meets], d[meets], n[meets]
    seg = np.repeat(np.arange(len(n)), n)
    k = np.arange(1, seg.size + 1) - np.repeat(np.cumsum(n) - n, n)
    out = np.vstack([points[:1], a[seg] + (k / n[seg])[:, None] * d[seg]])
    if box is not None:
        out = out[np.all((out >= box[0]) & (out <= box[1]), axis=1)]
    return out


def within(pts: np.ndarray, x: float, y: float, radius: float) -> np.ndarray:
    """The points closer than ``radius`` (m) to ``(x, y)``."""
    d = pts - [x, y]
    return pts[np.einsum("ij,ij->i", d, d) < radius * radius]
