"""The robots' messages: ``/tf``, camera image, calibration and annotations, scans, paths.

Frames (all namespaced): ``world → robot_k/base_link → robot_k/camera →
robot_k/camera_optical``; ``robot_k/camera`` is the MuJoCo camera frame (looks
along −z, +y up) and the optical frame is it rotated 180° about x (+z forward,
+y down), where images, calibration and annotations live.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
from foxglove import messages as fm

from mjsearch.record.message_parts import (
    IDENTITY,
    OPTICAL_FROM_CAMERA,
    ZERO,
    quat,
    vec3,
    yaw_quat,
)
from mjsearch.record.plain_data import WORLD_FRAME, CameraSpec, ImageBox

_GREEN = fm.Color(r=0.1, g=1.0, b=0.2, a=1.0)


class RobotFrames:
    """The team's frame tree: ``/tf`` messages from base poses, and the laser's pose.

    Args:
        n_robots: team size ``N``.
        camera: the robots' camera (its mount adds the camera frames), or None.
        laser_pos: the laser's origin in ``robot_k/base_link``, m.
    """

    def __init__(
        self, n_robots: int, camera: CameraSpec | None, laser_pos: Sequence[float]
    ) -> None:
        self.n_robots = int(n_robots)
        self.laser_pose = fm.Pose(position=vec3(laser_pos), orientation=IDENTITY)
        self.names = [
            (f"robot_{k}/base_link", f"robot_{k}/camera", f"robot_{k}/camera_optical")
            for k in range(self.n_robots)
        ]
        self._mount = None if camera is None else (vec3(camera.mount_pos), quat(camera.mount_quat))
        self.camera = camera

    def index(self, robot: int) -> int:
        """``robot`` as an index k, checked to be in the team."""
        if not 0 <= robot < self.n_robots:
            raise ValueError(f"robot index {robot} is out of range [0, {self.n_robots})")
        return int(robot)

    def scan(
        self,
        ts: fm.Timestamp,
        robot: int,
        ranges: np.ndarray,
        angles: tuple[float, float],
        intensities: np.ndarray | None,
    ) -> fm.LaserScan:
        """Robot ``robot``'s sweep in its ``base_link``, from the laser (:func:`laser_scan`)."""
        frame = f"robot_{robot}/base_link"
        return laser_scan(ts, frame, self.laser_pose, ranges, angles, intensities)

    def calibration(self, ts: fm.Timestamp, robot: int, w: int, h: int) -> fm.CameraCalibration:
        """Robot ``robot``'s camera calibration for a ``w`` × ``h`` px image."""
        return calibration(ts, f"robot_{robot}/camera_optical", w, h, self.camera)

    def transforms(
        self, ts: fm.Timestamp, base_pos: np.ndarray, base_quat: np.ndarray
    ) -> fm.FrameTransforms:
        """Every robot's chain from ``(N, 3)`` base positions (m), ``(N, 4)`` wxyz rotations."""
        pos = np.asarray(base_pos, dtype=float).reshape(self.n_robots, 3)
        rot = np.asarray(base_quat, dtype=float).reshape(self.n_robots, 4)
        transforms = []
        for k, (base, camera, optical) in enumerate(self.names):
            transforms.append(
                fm.FrameTransform(
                    timestamp=ts,
                    parent_frame_id=WORLD_FRAME,
                    child_frame_id=base,
                    translation=vec3(pos[k]),
                    rotation=quat(rot[k]),
                )
            )
            if self._mount is None:
                continue
            transforms.append(
                fm.FrameTransform(
                    timestamp=ts,
                    parent_frame_id=base,
                    child_frame_id=camera,
                    translation=self._mount[0],
                    rotation=self._mount[1],
                )
            )
            transforms.append(
                fm.FrameTransform(
                    timestamp=ts,
                    parent_frame_id=camera,
                    child_frame_id=optical,
                    translation=ZERO,
                    rotation=OPTICAL_FROM_CAMERA,
                )
            )
        return fm.FrameTransforms(transforms=transforms)


def planar_to_3d(poses: np.ndarray, z: float) -> tuple[np.ndarray, np.ndarray]:
    """``(N, 3)`` positions (m) and ``(N, 4)`` wxyz rotations of ``(N, 3)`` planar poses
    ``(x, y, yaw)`` (m, rad) at height ``z`` (m)."""
    xyz = np.asarray(poses, dtype=float).reshape(-1, 3)
    half = 0.5 * xyz[:, 2]
    zeros = np.zeros(len(xyz))
    rot = np.column_stack([np.cos(half), zeros, zeros, np.sin(half)])
    return np.column_stack([xyz[:, :2], np.full(len(xyz), z)]), rot


def jpeg_bytes(rgb: np.ndarray, quality: int) -> bytes:
    """JPEG of an ``(H, W, 3)`` uint8 RGB image at ``quality`` (0–100)."""
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise ValueError(f"log_camera: rgb must be (H, W, 3) uint8, got {img.shape} {img.dtype}")
    ok, buf = cv2.imencode(
        ".jpg",
        cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2BGR),
        (cv2.IMWRITE_JPEG_QUALITY, quality),
    )
    if not ok:
        h, w = img.shape[:2]
        raise RuntimeError(f"log_camera: OpenCV could not JPEG-encode a {w}x{h} image")
    return buf.tobytes()


def calibration(
    ts: fm.Timestamp, frame: str, w: int, h: int, spec: CameraSpec | None
) -> fm.CameraCalibration:
    """Pinhole calibration of a ``w`` × ``h`` px image (no spec: a 60° vertical view)."""
    spec = spec or CameraSpec(w, h, 60.0)
    scale = w / spec.width
    fx, fy, cx, cy = (v * scale for v in spec.intrinsics)
    return fm.CameraCalibration(
        timestamp=ts,
        frame_id=frame,
        width=w,
        height=h,
        distortion_model="plumb_bob",
        D=[0.0] * 5,
        K=[fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
        R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        P=[fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
    )


def annotations(ts: fm.Timestamp, boxes: Sequence[ImageBox]) -> fm.ImageAnnotations:
    """A green box and a label per detection (pixels, x1/y1 exclusive)."""
    points, texts = [], []
    for label, x0, y0, x1, y1 in boxes:
        corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        points.append(
            fm.PointsAnnotation(
                timestamp=ts,
                type=fm.PointsAnnotationType.LineLoop,
                points=[fm.Point2(x=x, y=y) for x, y in corners],
                outline_color=_GREEN,
                thickness=2.0,
            )
        )
        texts.append(
            fm.TextAnnotation(
                timestamp=ts,
                position=fm.Point2(x=x0, y=max(y0 - 2.0, 0.0)),
                text=label,
                font_size=12.0,
                text_color=fm.Color(r=0.0, g=0.0, b=0.0, a=1.0),
                background_color=_GREEN,
            )
        )
    return fm.ImageAnnotations(timestamp=ts, points=points, texts=texts)


def laser_scan(
    ts: fm.Timestamp,
    frame: str,
    pose: fm.Pose,
    ranges: np.ndarray,
    angles: tuple[float, float],
    intensities: np.ndarray | None,
) -> fm.LaserScan:
    """One sweep: ``ranges`` (m, ``inf`` = no hit) from ``angles`` = (first, last) bearing, rad."""
    return fm.LaserScan(
        timestamp=ts,
        frame_id=frame,
        pose=pose,
        start_angle=float(angles[0]),
        end_angle=float(angles[1]),
        ranges=np.asarray(ranges, dtype=float).tolist(),
        intensities=None if intensities is None else np.asarray(intensities).tolist(),
    )


def planned_path(ts: fm.Timestamp, points: np.ndarray) -> fm.PosesInFrame:
    """A path of ``(M, 2)`` world xy (m), each pose facing along it, 5 cm above the floor."""
    xy = np.asarray(points, dtype=float).reshape(-1, 2)
    d = np.diff(xy, axis=0)
    yaws = np.arctan2(d[:, 1], d[:, 0]) if len(xy) > 1 else np.zeros(0)
    yaws = np.append(yaws, yaws[-1] if len(yaws) else 0.0)
    poses = [
        fm.Pose(position=fm.Vector3(x=float(x), y=float(y), z=0.05), orientation=yaw_quat(a))
        for (x, y), a in zip(xy, yaws, strict=True)
    ]
    return fm.PosesInFrame(timestamp=ts, frame_id=WORLD_FRAME, poses=poses)
