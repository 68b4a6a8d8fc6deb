"""What a video frame shows: the latest map, robots, paths, targets, cameras and state.

Set from the recorded messages (:mod:`mjsearch.record.video_messages`) or directly;
:class:`~mjsearch.record.video_frame.FramePainter` draws it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from mjsearch.record.plain_data import ImageBox, TargetMark

TRAIL_STEP_M = 0.05
"""A robot's trail gets a point once it is this far from the trail's last one, m."""

Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class RegionLabel:
    """A region's label: text (may hold newlines), where it goes and the box (xmin, ymin,
    xmax, ymax) it must fit in, world m; no box: no limit."""

    text: str
    x: float
    y: float
    box: Box | None = None


def _as_label(lb: RegionLabel | tuple) -> RegionLabel:
    if isinstance(lb, RegionLabel):
        return lb
    box = tuple(float(v) for v in lb[3]) if len(lb) > 3 and lb[3] is not None else None
    return RegionLabel(str(lb[0]), float(lb[1]), float(lb[2]), box)


@dataclass
class _Camera:
    jpeg: bytes | None = None
    rgb: np.ndarray | None = None
    boxes: tuple[ImageBox, ...] = ()
    decoded: np.ndarray | None = None
    dirty: bool = False


class ShownState:
    """The run as the next frame shows it, for ``n_robots`` robots.

    ``map_version`` counts changes of the map layer (occupancy, probability,
    region labels), so a painter redraws that layer only when it changed.
    """

    def __init__(self, n_robots: int, strategy: str = "") -> None:
        self.n_robots = int(n_robots)
        self.strategy = strategy
        self.map_version = 0
        self.occupancy: np.ndarray | None = None
        self.origin = (0.0, 0.0)
        self.resolution = 1.0
        self.probability: np.ndarray | None = None
        self.region_labels: list[RegionLabel] = []
        self.poses: np.ndarray | None = None
        self.trails: list[list[tuple[float, float]]] = [[] for _ in range(self.n_robots)]
        self.paths: list[np.ndarray | None] = [None] * self.n_robots
        self.targets: list[TargetMark] = []
        self.state: Mapping[str, Any] = {}
        self._cams = [_Camera() for _ in range(self.n_robots)]

    def set_occupancy(self, cells: np.ndarray, origin: Sequence[float], resolution: float) -> None:
        """``(rows, cols)`` uint8 occupancy (0 free, 100 obstacle, 60 discovered), rows along +y;
        ``origin``: lower-left corner of cell (0, 0), m; ``resolution``: cell edge, m."""
        self.occupancy = np.asarray(cells, dtype=np.uint8)
        self.origin = (float(origin[0]), float(origin[1]))
        self.resolution = float(resolution)
        self.map_version += 1

    def set_probability(self, cells: np.ndarray) -> None:
        """``(rows, cols)`` float cell probabilities (NaN outside regions), same geometry."""
        self.probability = np.asarray(cells, dtype=np.float32)
        self.map_version += 1

    def set_region_labels(self, labels: Sequence[RegionLabel | tuple]) -> None:
        """Region labels: :class:`RegionLabel` or ``(text, x, y[, box])`` (world m)."""
        self.region_labels = [_as_label(lb) for lb in labels]
        self.map_version += 1

    def set_poses(self, poses: np.ndarray) -> None:
        """``(N, 3)`` robot poses ``(x, y, yaw)``, m and rad; extends the robots' trails."""
        self.poses = np.asarray(poses, dtype=float).reshape(self.n_robots, 3)
        for trail, (x, y, _) in zip(self.trails, self.poses, strict=True):
            if not trail or math.dist(trail[-1], (x, y)) >= TRAIL_STEP_M:
                trail.append((float(x), float(y)))

    def robot_state(self, robot: int) -> str:
        """Robot ``robot``'s state in the latest ``/search/state`` (free, busy, failed; "")."""
        robots = self.state.get("robots") or []
        return str(robots[robot].get("state", "")) if robot < len(robots) else ""

    def set_path(self, robot: int, points: np.ndarray) -> None:
        """Robot ``robot``'s planned path, ``(M, 2)`` world xy, m."""
        self.paths[robot] = np.asarray(points, dtype=float).reshape(-1, 2)

    def set_image(
        self,
        robot: int,
        *,
        jpeg: bytes | None = None,
        rgb: np.ndarray | None = None,
        boxes: Sequence[ImageBox] = (),
    ) -> None:
        """Robot ``robot``'s latest camera frame (JPEG bytes or ``(H, W, 3)`` uint8 RGB) and
        its detection boxes ``(label, x0, y0, x1, y1)``, px. JPEGs are decoded when drawn."""
        cam = self._cams[robot]
        cam.jpeg, cam.rgb, cam.boxes, cam.dirty = jpeg, rgb, tuple(boxes), True

    def set_targets(self, targets: Sequence[TargetMark]) -> None:
        """Every target, found or not."""
        self.targets = list(targets)

    def set_state(self, state: Mapping[str, Any]) -> None:
        """The latest ``/search/state`` payload (targets found, robot states, strategy)."""
        self.state = state
        if state.get("strategy"):
            self.strategy = str(state["strategy"])

    def camera_rgb(self, robot: int) -> np.ndarray | None:
        """Robot ``robot``'s latest image as ``(H, W, 3)`` uint8 RGB, None before the first."""
        cam = self._cams[robot]
        if cam.dirty:
            if cam.jpeg is not None:
                bgr = cv2.imdecode(np.frombuffer(cam.jpeg, np.uint8), cv2.IMREAD_COLOR)
                cam.decoded = None if bgr is None else cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            else:
                cam.decoded = None if cam.rgb is None else np.asarray(cam.rgb, np.uint8)
            cam.dirty = False
        return cam.decoded

    def camera_boxes(self, robot: int) -> tuple[ImageBox, ...]:
        """The detection boxes of robot ``robot``'s latest image, px."""
        return self._cams[robot].boxes
