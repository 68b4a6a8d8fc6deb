"""Colour-target detection in one camera frame: a pure function of the image.

:func:`detect` finds blobs of each palette colour (``palette.HSV_RANGES``) in an
RGB image and, given metric depth and a :class:`PinholeCamera`, places each in
the world. It knows nothing of the simulator (no MuJoCo import): a real
robot's frames work the same way.

Steps:

1. Colour classes: RGB -> 8-bit HSV (OpenCV), a class per pixel from a hue
   look-up table, zeroed where saturation < ``palette.MIN_SATURATION`` or value
   < ``palette.MIN_VALUE``. First on every third pixel in each direction (a
   107 x 80 image, about 0.03 ms): a frame without any palette colour ends here.
2. For each colour present, in the bounding box of its coarse pixels at full
   resolution: the classes again, a 3 x 3 morphological opening (drops slivers
   and speckle narrower than 3 px), 8-connected components
   (``cv2.connectedComponentsWithStats``); components of at least ``min_pixels``
   pixels become detections. The opening counts pixels outside the image as
   background, so every component that survives it holds a whole 3 x 3 square
   of the image, hence a coarse sample: the coarse pass loses nothing.
3. With depth and camera (:func:`localize`): the median depth over the pixels of
   the detection's colour in its box (robust to a rim of background), the
   centroid back-projected to that depth (a point on the visible surface), then
   pushed ``centre_offset_m`` further away horizontally, so that ``world_xyz``
   estimates the centre of a target 0.3 m across rather than its front surface.

Mean cost on the camera frames of ``scripts/benchmarks/perception.py`` (most
without a target): about 0.1 ms per 320 x 240 frame.

Pixel coordinates: ``(u, v)``, u to the right from the image's left edge, v down
from its top edge, in pixels; the pixel in column i, row j covers [i, i + 1) x
[j, j + 1), so its centre is (i + 0.5, j + 0.5). Camera frame (MuJoCo's): x
right, y up, the camera looks along -z. Depth is the distance along the optical
axis (-z), m, not the distance along the ray.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from mjsearch.world import palette

_NAMES = palette.COLOR_NAMES


def _hue_lut() -> np.ndarray:
    """256-entry table: OpenCV hue (0..179) -> class index (1-based palette position)."""
    lut = np.zeros(256, np.uint8)
    for index, name in enumerate(_NAMES, start=1):
        for lo, hi in palette.HSV_RANGES[name]:
            lut[lo[0] : hi[0] + 1] = index
    return lut


_HUE_LUT = _hue_lut()
_S_MIN = palette.HSV_RANGES[_NAMES[0]][0][0][1]
_V_MIN = palette.HSV_RANGES[_NAMES[0]][0][0][2]


@dataclass(frozen=True, eq=False)
class PinholeCamera:
    """Intrinsics (pixels) and pose (world frame, m) of one camera at one instant.

    ``rotation`` is world-from-camera: its columns are the camera's x (right),
    y (up) and z (backwards, away from the view) axes in world coordinates, as
    MuJoCo's ``data.cam_xmat`` reshaped to 3 x 3.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    position: np.ndarray = field(repr=False)
    rotation: np.ndarray = field(repr=False)

    @classmethod
    def from_fovy(
        cls,
        width: int,
        height: int,
        fovy_deg: float,
        position: Sequence[float],
        rotation: Sequence[float] | np.ndarray,
    ) -> PinholeCamera:
        """A camera with vertical field of view ``fovy_deg`` (deg) and square pixels.

        ``fy = (height / 2) / tan(fovy / 2)``, ``fx = fy``, principal point at the
        image centre; ``rotation`` is 9 numbers (row-major) or a 3 x 3 matrix.
        """
        fy = 0.5 * height / math.tan(0.5 * math.radians(fovy_deg))
        return cls(
            width=width,
            height=height,
            fx=fy,
            fy=fy,
            cx=0.5 * width,
            cy=0.5 * height,
            position=np.asarray(position, float).reshape(3).copy(),
            rotation=np.asarray(rotation, float).reshape(3, 3).copy(),
        )

    def pixel_to_camera(self, u, v, depth) -> np.ndarray:
        """Camera-frame points (..., 3), m, of image points (u, v) at ``depth`` (m, along -z)."""
        u, v, d = np.broadcast_arrays(*(np.asarray(a, float) for a in (u, v, depth)))
        x = (u - self.cx) / self.fx * d
        y = -(v - self.cy) / self.fy * d
        return np.stack([x, y, -d], axis=-1)

    def pixel_to_world(self, u, v, depth) -> np.ndarray:
        """World points (..., 3), m, of image points (u, v) at ``depth`` (m, along -z)."""
        return self.pixel_to_camera(u, v, depth) @ self.rotation.T + self.position

    def world_to_pixel(self, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Image points ``(u, v)`` and depth (m, along -z) of world points (..., 3)."""
        pc = (np.asarray(points, float) - self.position) @ self.rotation
        d = -pc[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.cx + self.fx * pc[..., 0] / d
            v = self.cy - self.fy * pc[..., 1] / d
        return u, v, d


@dataclass(frozen=True, kw_only=True)
class DetectorConfig:
    """Detector settings; colour thresholds come from :mod:`palette` alone."""

    min_pixels: int = 20
    """Smallest blob kept, pixels (after the opening)."""
    open_px: int = 3
    """Side of the square opening kernel, pixels (1 = no opening)."""
    centre_offset_m: float = 0.15
    """How far behind the visible surface the target's centre lies, m (half its width)."""

    def __post_init__(self) -> None:
        if self.min_pixels < 1 or self.open_px < 1:
            raise ValueError(
                f"DetectorConfig: min_pixels and open_px must be >= 1, got {self.min_pixels} "
                f"and {self.open_px}"
            )


@dataclass(frozen=True)
class Detection:
    """One blob of one palette colour.

    ``bbox`` is ``(x0, y0, x1, y1)`` in pixel indices, x1 and y1 exclusive;
    ``centroid`` is ``(u, v)`` in continuous image coordinates (module docstring).
    The metric fields are None unless :func:`detect` had depth and a camera.
    """

    color: str
    """The palette colour of the blob (``palette.COLOR_NAMES``)."""
    bbox: tuple[int, int, int, int]
    pixels: int
    centroid: tuple[float, float]
    depth_m: float | None = None
    """Median depth along the optical axis of the blob colour's pixels in ``bbox``, m."""
    range_m: float | None = None
    """Distance from the camera to ``world_xyz``, m."""
    bearing_rad: float | None = None
    """Horizontal angle of the centroid from the optical axis, rad, positive left."""
    world_xyz: tuple[float, float, float] | None = None
    """Estimated target centre in the world frame, m."""


DEFAULT_DETECTOR = DetectorConfig()


def classify(rgb: np.ndarray) -> np.ndarray:
    """Per-pixel palette class of an H x W x 3 uint8 RGB image.

    Returns an H x W uint8 array: 0 for no colour, ``i + 1`` for
    ``palette.COLOR_NAMES[i]``.
    """
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    keep = cv2.inRange(hsv, (0, _S_MIN, _V_MIN), (255, 255, 255))
    hue = cv2.extractChannel(hsv, 0)
    return cv2.bitwise_and(cv2.LUT(hue, _HUE_LUT), keep)


def detect(
    rgb: np.ndarray,
    depth: np.ndarray | None = None,
    camera: PinholeCamera | None = None,
    config: DetectorConfig = DEFAULT_DETECTOR,
) -> list[Detection]:
    """Find palette-coloured blobs in ``rgb`` (H x W x 3 uint8).

    Args:
        rgb: the image, rows top to bottom.
        depth: optional H x W metric depth along the optical axis, m.
        camera: optional intrinsics and pose; with ``depth`` gives range, bearing
            and world position, without it bearing only.
        config: thresholds and sizes.

    Returns:
        Detections, in palette order, then by decreasing size.
    """
    _check(rgb, depth)
    found = _blobs(rgb, config)
    if camera is None or not found:
        return found
    return localize(rgb, depth, camera, found, config)


def localize(
    rgb: np.ndarray,
    depth: np.ndarray | None,
    camera: PinholeCamera,
    detections: list[Detection],
    config: DetectorConfig = DEFAULT_DETECTOR,
) -> list[Detection]:
    """Add bearing and, with ``depth``, depth, range and world position to detections.

    The depth is the median over the pixels of the detection's colour inside its
    bounding box (step 3 of the module docstring). ``detect(rgb, depth, camera)``
    is ``localize(rgb, depth, camera, detect(rgb))``; the split lets a caller read
    depth only for frames that have detections.
    """
    _check(rgb, depth)
    return [_locate(rgb, d, depth, camera, config) for d in detections]


def _check(rgb: np.ndarray, depth: np.ndarray | None) -> None:
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"detect: rgb must be H x W x 3 uint8, got {rgb.shape} {rgb.dtype}")
    if depth is not None and depth.shape != rgb.shape[:2]:
        raise ValueError(f"detect: depth shape {depth.shape} differs from rgb {rgb.shape[:2]}")


def _blobs(rgb: np.ndarray, config: DetectorConfig) -> list[Detection]:
    """Steps 1 and 2 of the module docstring: the image-only detections."""
    height, width = rgb.shape[:2]
    # Coarse pass on every step-th pixel (step = the opening's size, at most 3 px
    # between samples): every blob that survives the opening holds a full
    # open_px x open_px square, hence a sample, so nothing is missed.
    step = max(1, min(config.open_px, height, width))
    if step > 1:
        small = (-(-width // step), -(-height // step))  # ceil: sample spacing <= step
        coarse = cv2.resize(rgb, small, interpolation=cv2.INTER_NEAREST)
    else:
        coarse = rgb
    coarse_classes = classify(coarse)
    if not cv2.countNonZero(coarse_classes):
        return []
    hist = cv2.calcHist([coarse_classes], [0], None, [len(_NAMES) + 1], [0, len(_NAMES) + 1])
    hist = hist.ravel()
    sx, sy = width / coarse.shape[1], height / coarse.shape[0]  # source pixel = floor(k * s)
    kernel = np.ones((config.open_px, config.open_px), np.uint8) if config.open_px > 1 else None
    margin = step + config.open_px // 2
    found: list[Detection] = []
    for index, name in enumerate(_NAMES, start=1):
        if not hist[index]:
            continue
        x, y, w, h = cv2.boundingRect(cv2.compare(coarse_classes, index, cv2.CMP_EQ))
        x0, y0 = max(int(x * sx) - margin, 0), max(int(y * sy) - margin, 0)
        x1 = min(int((x + w - 1) * sx) + 1 + margin, width)
        y1 = min(int((y + h - 1) * sy) + 1 + margin, height)
        roi = cv2.compare(classify(rgb[y0:y1, x0:x1]), index, cv2.CMP_EQ)
        if kernel is not None:
            roi = cv2.morphologyEx(
                roi, cv2.MORPH_OPEN, kernel, borderType=cv2.BORDER_CONSTANT, borderValue=0
            )
        n, _, stats, centroids = cv2.connectedComponentsWithStats(roi, connectivity=8)
        blobs = [i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= config.min_pixels]
        blobs.sort(key=lambda i: -stats[i, cv2.CC_STAT_AREA])
        for i in blobs:
            bx, by, bw, bh, area = (int(a) for a in stats[i])
            u = float(centroids[i, 0]) + x0 + 0.5
            v = float(centroids[i, 1]) + y0 + 0.5
            bbox = (bx + x0, by + y0, bx + x0 + bw, by + y0 + bh)
            found.append(Detection(name, bbox, area, (u, v)))
    return found


def _locate(
    rgb: np.ndarray,
    det: Detection,
    depth: np.ndarray | None,
    camera: PinholeCamera,
    config: DetectorConfig,
) -> Detection:
    """``det`` with its metric fields (step 3 of the module docstring)."""
    u, v = det.centroid
    bearing = math.atan2(camera.cx - u, camera.fx)
    if depth is None:
        return dataclasses.replace(det, bearing_rad=bearing)
    x0, y0, x1, y1 = det.bbox
    stride = 2 if det.pixels > 400 else 1  # a quarter of a big blob's pixels is as good
    patch = rgb[y0:y1:stride, x0:x1:stride]
    if stride > 1:
        patch = np.ascontiguousarray(patch)
    inside = classify(patch) == _NAMES.index(det.color) + 1
    d = float(np.median(depth[y0:y1:stride, x0:x1:stride][inside]))
    # Back-project the centroid (camera frame: x right, y up, looking along -z).
    xc = (u - camera.cx) / camera.fx * d
    yc = -(v - camera.cy) / camera.fy * d
    r = camera.rotation
    ray = (r[:, 0] * xc + r[:, 1] * yc - r[:, 2] * d).tolist()
    horizontal = math.hypot(ray[0], ray[1])
    push = config.centre_offset_m / horizontal if horizontal > 1e-9 else 0.0
    ray = [ray[0] * (1.0 + push), ray[1] * (1.0 + push), ray[2]]
    p = camera.position
    xyz = (float(p[0] + ray[0]), float(p[1] + ray[1]), float(p[2] + ray[2]))
    rng = math.sqrt(ray[0] ** 2 + ray[1] ** 2 + ray[2] ** 2)
    return dataclasses.replace(det, depth_m=d, range_m=rng, bearing_rad=bearing, world_xyz=xyz)
