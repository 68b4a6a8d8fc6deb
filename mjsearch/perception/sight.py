"""A camera model without rendering: what the detector would find, by ray casting.

The planar simulator's camera. It matches the rendered one (``perception/camera.py``
with ``perception/detector.py``) in what decides a detection: the camera's pose
(mount, pan), its horizontal and vertical field of view and resolution, and the
detector's smallest blob. For each target (an upright shape of half-width ``radius``
standing on the floor, ``z_top`` tall):

1. *Horizontal extent.* The target spans the bearings ``β ± asin(radius / d)`` from
   the optical axis (``d``: horizontal distance from the camera to its centre),
   clipped to the field of view; on the image that is
   ``fx · (tan β₂ − tan β₁)`` pixels.
2. *Line of sight.* ``rays`` rays spread over that span (at sub-interval centres) are
   cast on the *sight map* (``sight_map``: the obstacles that reach the camera's
   height; lower furniture is left out) to the target's near side
   (``d − radius``); the widest run of unblocked rays is the visible part.
3. *Vertical extent.* From the floor to ``z_top`` at depth ``d − radius``, clipped
   to the vertical field of view: ``fy · (tan θ_top − tan θ_bottom)`` pixels.
4. *Seen* when the visible part's width and height are both at least the detector's
   opening (``open_px``) and their product at least ``min_pixels``.

Colour and lighting are not modelled: the rendered detector finds a visible target's
colour in every lighting the tests use (``tests/test_detector.py``). Other robots do not
block the view. Pure NumPy. Units: metres, radians, pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mjsearch.planning.raycast import RayGrid


@dataclass(frozen=True, kw_only=True)
class CameraModel:
    """A pinhole camera on a robot, and the detector's thresholds.

    Attributes:
        width, height: image size, pixels.
        fovy_rad: vertical field of view (square pixels: ``fx = fy``).
        height_m: optical centre above the floor.
        mount_m: the pan axis ahead of the robot's rotation centre.
        lens_m: the optical centre ahead of the pan axis.
        pan_rad: the head's pan (left positive).
        min_pixels: smallest blob the detector keeps.
        open_px: the detector's opening: narrower blobs are dropped.
        rays: line-of-sight rays over a target's span.
    """

    width: int = 320
    height: int = 240
    fovy_rad: float = math.radians(45.0)
    height_m: float = 0.33
    mount_m: float = 0.1
    lens_m: float = 0.059
    pan_rad: float = 0.0
    min_pixels: int = 20
    open_px: int = 3
    rays: int = 9

    @property
    def focal_px(self) -> float:
        """``fx = fy``, pixels."""
        return 0.5 * self.height / math.tan(0.5 * self.fovy_rad)

    @property
    def hfov_rad(self) -> float:
        """Horizontal field of view."""
        return 2.0 * math.atan(0.5 * self.width / self.focal_px)

    def optical_centre(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """World ``(x, y, heading)`` of the optical centre for a robot at ``(x, y, yaw)``."""
        heading = yaw + self.pan_rad
        return (
            x + self.mount_m * math.cos(yaw) + self.lens_m * math.cos(heading),
            y + self.mount_m * math.sin(yaw) + self.lens_m * math.sin(heading),
            heading,
        )


class Sight:
    """What a :class:`CameraModel` sees on one sight map (a :class:`RayGrid` of the
    obstacles that reach the camera's height)."""

    def __init__(self, sight_map: RayGrid, camera: CameraModel = CameraModel()) -> None:  # noqa: B008
        self.map = sight_map
        self.camera = camera
        self._focal = camera.focal_px
        self._tan_half_w = 0.5 * camera.width / self._focal
        self._tan_half_h = 0.5 * camera.height / self._focal
        self._half_fov = math.atan(self._tan_half_w)

    def blob_pixels(
        self,
        pose: tuple[float, float, float],
        centres: np.ndarray,
        radius: np.ndarray | float,
        z_top: np.ndarray | float,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For a robot at ``pose`` (x, y, yaw) and targets at ``centres`` ``(G, 2)``: the
        visible blob's width and height (pixels) and whether the detector keeps it."""
        centres = np.asarray(centres, float).reshape(-1, 2)
        g = len(centres)
        radius, z_top = (_per_target(v, g) for v in (radius, z_top))
        targets = [
            (x, y, r, top) for (x, y), r, top in zip(centres.tolist(), radius, z_top, strict=True)
        ]
        blobs = self.blobs(pose, targets)
        width = np.array([b[0] for b in blobs], float).reshape(g)
        heights = np.array([b[1] for b in blobs], float).reshape(g)
        seen = np.array([b[2] for b in blobs], bool).reshape(g)
        return width, heights, seen

    def blobs(
        self, pose: tuple[float, float, float], targets: list[tuple[float, float, float, float]]
    ) -> list[tuple[float, float, bool]]:
        """:meth:`blob_pixels` for ``targets`` given as ``(x, y, radius, z_top)`` floats:
        per target ``(width, height, seen)`` (plain floats, for a frame's few targets)."""
        cam = self.camera
        cx, cy, heading = cam.optical_centre(*pose)
        half_fov, f, open_px = self._half_fov, self._focal, cam.open_px
        out = []
        for tx, ty, r, top_m in targets:
            d = math.hypot(tx - cx, ty - cy)
            front = d - r
            if front <= 0.05:
                out.append((0.0, 0.0, False))
                continue
            bearing = (math.atan2(ty - cy, tx - cx) - heading + math.pi) % (2 * math.pi) - math.pi
            half = math.asin(min(r / d, 1.0))
            lo, hi = max(bearing - half, -half_fov), min(bearing + half, half_fov)
            if hi <= lo:
                out.append((0.0, 0.0, False))
                continue
            full_w = f * (math.tan(hi) - math.tan(lo))
            top = min((top_m - cam.height_m) / front, self._tan_half_h)
            bottom = max(-cam.height_m / front, -self._tan_half_h)
            height = f * max(top - bottom, 0.0)
            if height < open_px or full_w < open_px:
                out.append((full_w, height, False))
                continue
            width = full_w * self._visible_share(cx, cy, heading, lo, hi, front)
            out.append((width, height, width >= open_px and width * height >= cam.min_pixels))
        return out

    def _visible_share(
        self, cx: float, cy: float, heading: float, lo: float, hi: float, reach: float
    ) -> float:
        """Share of the bearings ``[lo, hi]`` (from the optical axis) whose ray is clear
        for ``reach`` m: the widest run of clear rays, as a share of all of them."""
        n = self.camera.rays
        angles = heading + lo + (np.arange(n) + 0.5) / n * (hi - lo)
        start = np.array([cx, cy])
        ends = start + reach * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        clear = self.map.clear(start, ends)
        if clear.all():
            return 1.0
        best = run = 0
        for ok in clear:
            run = run + 1 if ok else 0
            best = max(best, run)
        return best / n


def _per_target(value: np.ndarray | float, g: int) -> list[float]:
    """A scalar or one value per target, as ``g`` floats."""
    if np.ndim(value) == 0:
        return [float(value)] * g
    return np.asarray(value, float).reshape(g).tolist()
