"""Record one run to MCAP for Foxglove (design/RECORDING.md is the contract).

The simulator writes to a :class:`Recorder`; the recorder never reaches back.
Every call takes plain data (NumPy arrays, floats, small dataclasses) and the
**sim time** ``t`` in seconds; the recorder stamps both the MCAP ``log_time``
and the message's own ``timestamp`` with ``epoch_ns + round(t * 1e9)``, so the
Foxglove timeline starts at :data:`DEFAULT_EPOCH_NS` (2024-01-01T00:00:00Z)
rather than 1970, and the wall clock never enters a message::

    with Recorder(path, config=cfg.to_dict(), n_robots=2, world_xml=xml, seed=cfg.seed,
                  camera=CameraSpec(320, 240, 60.0, mount_pos, mount_quat)) as rec:
        rec.log_world(0.0, {"walls": walls, "obstacles": boxes})
        rec.set_regions(region_ids, region_boxes)
        rec.log_occupancy(0.0, grid.occupied, origin=grid.origin, resolution=grid.resolution)
        rec.log_map(0.0, prior)
        ...
        rec.log_tf(t, base_pos, base_quat)          # every control tick
        rec.log_camera(t, k, rgb, detections)       # every camera frame
        rec.log_scan(t, k, ranges, start_angle=a0, end_angle=a1)

Frames (all namespaced): ``world → robot_k/base_link → robot_k/camera →
robot_k/camera_optical``; ``robot_k/camera`` is the MuJoCo camera frame (looks
along −z, +y up) and the optical frame is it rotated 180° about x (+z forward,
+y down), where images, calibration and annotations live.

Crash safety: zstd chunks of at most ``chunk_size`` bytes reach the file as
they fill, and the recorder also finishes a chunk and flushes at least every
``flush_interval_s`` seconds of wall time, so a killed run loses at most that
much. :meth:`Recorder.close` is idempotent and runs on every exit from the
``with`` block; :func:`close_on_signals` makes SIGTERM/SIGINT unwind through
it. A truncated file reads back with :mod:`mjsearch.record.readback` and
:func:`~mjsearch.record.readback.recover` rewrites it as a valid MCAP.
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import foxglove
import numpy as np
from foxglove import channels as fc
from foxglove import messages as fm

from mjsearch.planning.grid import Box, box_mask
from mjsearch.provenance import versions
from mjsearch.signals import handling

if TYPE_CHECKING:
    from mjsearch.record.video import VideoWriter

DEFAULT_EPOCH_NS = 1_704_067_200_000_000_000
"""Sim time 0 on the recorded timeline: 2024-01-01T00:00:00Z, ns since the Unix epoch."""
METADATA_NAME = "mjsearch"
"""Name of the MCAP metadata record holding the run configuration."""
WORLD_ATTACHMENT = "world.xml"
"""Name of the attachment holding the compiled world MJCF."""
WORLD_FRAME = "world"
MAX_CHUNK_BYTES = 4 * 1024 * 1024

_OPTICAL_FROM_CAMERA = fm.Quaternion(x=1.0, y=0.0, z=0.0, w=0.0)  # 180° about x
_IDENTITY = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
_ZERO = fm.Vector3(x=0.0, y=0.0, z=0.0)
_LEVELS = {
    "debug": fm.LogLevel.Debug,
    "info": fm.LogLevel.Info,
    "warning": fm.LogLevel.Warning,
    "error": fm.LogLevel.Error,
    "fatal": fm.LogLevel.Fatal,
}


# ------------------------------------------------------------------ plain data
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


def region_labels(
    boxes: Sequence[Sequence[Box]], shape: tuple[int, int], origin: Sequence[float], res: float
) -> np.ndarray:
    """``(rows, cols)`` int32: the region whose boxes hold each cell centre, −1 for none
    (``planning.grid.box_mask``'s rule; a later region overrides an earlier one)."""
    labels = np.full(shape, -1, dtype=np.int32)
    for j, region in enumerate(boxes):
        labels[box_mask(shape, origin, res, region)] = j
    return labels


# ---------------------------------------------------------------- JSON schemas
DECISION_SCHEMA: dict[str, Any] = {
    "title": "mjsearch.Decision",
    "description": "One robot's region choice and the utility of every region.",
    "type": "object",
    "properties": {
        "sim_time": {"type": "number", "description": "sim time, s"},
        "robot": {"type": "integer", "description": "robot index k"},
        "region": {"type": "integer", "description": "chosen region index, -1 = none"},
        "region_id": {"type": "string", "description": "chosen region id, '' = none"},
        "strategy": {"type": "string"},
        "utilities": {
            "type": "array",
            "items": {"type": "number"},
            "description": "utility of every region (strategy units; 0 = ineligible)",
        },
    },
    "required": ["sim_time", "robot", "region", "utilities"],
}
STATE_SCHEMA: dict[str, Any] = {
    "title": "mjsearch.SearchState",
    "description": "The search after an event: robots, map, targets found.",
    "type": "object",
    "properties": {
        "sim_time": {"type": "number", "description": "sim time, s"},
        "event": {"type": "string", "description": "the event that led here"},
        "strategy": {"type": "string"},
        "targets_found": {"type": "integer"},
        "targets_total": {"type": "integer"},
        "map": {
            "type": "array",
            "items": {"type": "number"},
            "description": "probability of every region (sums to 1 over unsearched ones)",
        },
        "robots": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "robot": {"type": "integer"},
                    "state": {"type": "string", "description": "free / busy / failed"},
                    "region": {"type": "integer", "description": "decision, -1 = none"},
                    "region_id": {"type": "string", "description": "decision's id, '' = none"},
                    "x": {"type": "number", "description": "m"},
                    "y": {"type": "number", "description": "m"},
                    "yaw": {"type": "number", "description": "rad"},
                },
            },
        },
    },
    "required": ["sim_time", "map", "robots", "targets_found"],
}


def _json_schema(schema: dict[str, Any]) -> foxglove.Schema:
    return foxglove.Schema(
        name=schema["title"], encoding="jsonschema", data=json.dumps(schema).encode()
    )


def _jsonable(x: Any) -> Any:
    """Plain JSON values: NumPy scalars and arrays converted, non-finite floats → None."""
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(x) else None
    return x


def _vec3(v: Sequence[float]) -> fm.Vector3:
    return fm.Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quat(wxyz: Sequence[float]) -> fm.Quaternion:
    return fm.Quaternion(x=float(wxyz[1]), y=float(wxyz[2]), z=float(wxyz[3]), w=float(wxyz[0]))


def _color(rgba: Sequence[float]) -> fm.Color:
    a = float(rgba[3]) if len(rgba) > 3 else 1.0
    return fm.Color(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=a)


def _yaw_quat(yaw: float) -> fm.Quaternion:
    return fm.Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


# -------------------------------------------------------------------- recorder
class RecorderClosed(RuntimeError):
    """A log call reached a recorder that was already closed."""


class Recorder:
    """Writes one run to an MCAP file with Foxglove's well-known schemas.

    Args:
        path: the ``.mcap`` file to create (its folder is created too).
        config: the run configuration (JSON-ready dict), stored in the metadata record.
        n_robots: team size ``N``; robots are ``robot_0`` … ``robot_{N-1}``.
        world_xml: the compiled world MJCF, attached as ``world.xml``.
        seed: the run's seed (metadata), if not already in ``config["seed"]``.
        camera: the robots' camera (all robots share the model), for calibration
            and the camera frames in ``/tf``; None if the run has no camera.
        laser_pos: the laser's origin in ``robot_k/base_link``, m.
        strategy: shown in the video caption; defaults to ``config["strategy"]["name"]``.
        epoch_ns: timeline offset of sim time 0, ns since the Unix epoch.
        jpeg_quality: JPEG quality of camera images, 0–100.
        chunk_size: target uncompressed chunk size, bytes (≤ 4 MiB).
        flush_interval_s: finish the chunk and flush at least this often, wall-clock s.
        allow_overwrite: replace an existing file at ``path``.
        video: a :class:`~mjsearch.record.video.VideoWriter` to feed from the same
            calls; the recorder closes it on :meth:`close`.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        config: Mapping[str, Any],
        n_robots: int,
        world_xml: str | bytes,
        seed: int | None = None,
        camera: CameraSpec | None = None,
        laser_pos: Sequence[float] = (0.0, 0.0, 0.0),
        strategy: str | None = None,
        epoch_ns: int = DEFAULT_EPOCH_NS,
        jpeg_quality: int = 85,
        chunk_size: int = MAX_CHUNK_BYTES,
        flush_interval_s: float = 2.0,
        allow_overwrite: bool = False,
        video: VideoWriter | None = None,
    ) -> None:
        if n_robots < 1:
            raise ValueError(f"Recorder: n_robots must be ≥ 1, got {n_robots}")
        if not 0 < chunk_size <= MAX_CHUNK_BYTES:
            raise ValueError(
                f"Recorder: chunk_size must be in (0, {MAX_CHUNK_BYTES}] bytes, got {chunk_size}"
            )
        self.path = Path(path)
        self.n_robots = int(n_robots)
        self.epoch_ns = int(epoch_ns)
        self.camera = camera
        self.laser_pos = tuple(float(v) for v in laser_pos)
        self._laser_pose = fm.Pose(position=_vec3(self.laser_pos), orientation=_IDENTITY)
        self._frames = [
            (f"robot_{k}/base_link", f"robot_{k}/camera", f"robot_{k}/camera_optical")
            for k in range(self.n_robots)
        ]
        self._mount = (
            None if camera is None else (_vec3(camera.mount_pos), _quat(camera.mount_quat))
        )
        self.jpeg_quality = int(jpeg_quality)
        self.flush_interval_s = float(flush_interval_s)
        cfg = _jsonable(dict(config))
        if strategy is None:
            s = cfg.get("strategy")
            strategy = s.get("name", "") if isinstance(s, dict) else str(s or "")
        self.strategy = strategy
        self._video = video
        self._closed = False
        self._last_ns: dict[str, int] = {}
        self._region_ids: list[str] = []
        self._region_boxes: list[list[Box]] = []
        self._label_xys: list[tuple[float, float]] = []
        self._labels: np.ndarray | None = None
        self._grid_geom: tuple[tuple[int, int], tuple[float, float], float] | None = None

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._ctx = foxglove.Context()
        options = foxglove.mcap.MCAPWriteOptions(
            compression=foxglove.mcap.MCAPCompression.Zstd,
            chunk_size=int(chunk_size),
            profile="",
        )
        try:
            self._writer = foxglove.open_mcap(
                self.path,
                allow_overwrite=allow_overwrite,
                context=self._ctx,
                writer_options=options,
            )
        except FileExistsError:
            raise FileExistsError(
                f"Recorder: {self.path} exists; choose another path or pass allow_overwrite=True"
            ) from None
        try:
            self._open_channels()
            meta = {
                "config": json.dumps(cfg, sort_keys=True),
                "seed": str(seed if seed is not None else cfg.get("seed", "")),
                "n_robots": str(self.n_robots),
                "strategy": self.strategy,
                "epoch_ns": str(self.epoch_ns),
                "time": "sim time, s since epoch_ns; never wall clock",
                "versions": json.dumps(versions(), sort_keys=True),
            }
            if camera is not None:
                meta["camera"] = json.dumps(
                    {"width": camera.width, "height": camera.height, "fovy_deg": camera.fovy_deg}
                )
            self._writer.write_metadata(METADATA_NAME, meta)
            xml = world_xml.encode() if isinstance(world_xml, str) else bytes(world_xml)
            self._writer.attach(
                log_time=self.epoch_ns,
                create_time=self.epoch_ns,
                name=WORLD_ATTACHMENT,
                media_type="application/xml",
                data=xml,
            )
            self._writer.flush()
        except BaseException:
            self._writer.close()
            raise
        self._last_flush = time.monotonic()
        if self._video is not None:
            self._video.set_status(strategy=self.strategy)

    def _open_channels(self) -> None:
        ctx = self._ctx
        self._tf = fc.FrameTransformsChannel("/tf", context=ctx)
        self._image, self._calib, self._annot, self._scan, self._path = [], [], [], [], []
        for k in range(self.n_robots):
            ns = f"/robot_{k}"
            self._image.append(fc.CompressedImageChannel(f"{ns}/camera/image", context=ctx))
            self._calib.append(fc.CameraCalibrationChannel(f"{ns}/camera/calibration", context=ctx))
            self._annot.append(fc.ImageAnnotationsChannel(f"{ns}/camera/annotations", context=ctx))
            self._scan.append(fc.LaserScanChannel(f"{ns}/scan", context=ctx))
            self._path.append(fc.PosesInFrameChannel(f"{ns}/path", context=ctx))
        self._world = fc.SceneUpdateChannel("/scene/world", context=ctx)
        self._regions = fc.SceneUpdateChannel("/scene/regions", context=ctx)
        self._targets = fc.SceneUpdateChannel("/scene/targets", context=ctx)
        self._occupancy = fc.GridChannel("/map/occupancy", context=ctx)
        self._probability = fc.GridChannel("/map/probability", context=ctx)
        self._decisions = foxglove.Channel(
            "/search/decisions",
            schema=_json_schema(DECISION_SCHEMA),
            message_encoding="json",
            context=ctx,
        )
        self._state = foxglove.Channel(
            "/search/state",
            schema=_json_schema(STATE_SCHEMA),
            message_encoding="json",
            context=ctx,
        )
        self._log = fc.LogChannel("/log", context=ctx)

    # ------------------------------------------------------------- lifecycle
    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def closed(self) -> bool:
        return self._closed

    def flush(self) -> None:
        """Finish the chunk in progress and flush it to the file."""
        if not self._closed:
            self._writer.flush()
            self._last_flush = time.monotonic()

    def close(self) -> None:
        """Write the summary and close the file (and the video, if fed). Idempotent."""
        # Both closes are idempotent and run every time, so a signal handler that calls
        # close() while an interrupted close() is in progress still finishes the file.
        self._closed = True
        try:
            self._writer.close()
        finally:
            if self._video is not None:
                self._video.close()

    # --------------------------------------------------------------- helpers
    def _stamp(self, topic: str, t: float) -> tuple[int, fm.Timestamp]:
        """Log time (ns) and message timestamp of sim time ``t`` (s) on ``topic``."""
        if self._closed:
            raise RecorderClosed(f"Recorder for {self.path} is closed; nothing more is written")
        if not (t >= 0.0 and math.isfinite(t)):
            raise ValueError(f"{topic}: sim time must be finite and ≥ 0 s, got {t!r}")
        ns = self.epoch_ns + round(t * 1e9)
        last = self._last_ns.get(topic)
        if last is not None and ns < last:
            raise ValueError(
                f"{topic}: sim time went back from {(last - self.epoch_ns) / 1e9:.9f} s "
                f"to {t:.9f} s; log each topic in time order"
            )
        self._last_ns[topic] = ns
        if time.monotonic() - self._last_flush >= self.flush_interval_s:
            self.flush()
        if self._video is not None:
            self._video.advance(t)
        sec, nsec = divmod(ns, 1_000_000_000)
        return ns, fm.Timestamp(sec, nsec)

    def _robot(self, robot: int) -> int:
        if not 0 <= robot < self.n_robots:
            raise ValueError(f"robot index {robot} is out of range [0, {self.n_robots})")
        return int(robot)

    # ------------------------------------------------------------ per tick
    def log_tf(self, t: float, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """``/tf``: every robot's ``world → base_link → camera → camera_optical``.

        Args:
            t: sim time, s.
            base_pos: ``(N, 3)`` base positions in the world, m (``data.xpos[bases]``).
            base_quat: ``(N, 4)`` base orientations, (w, x, y, z) (``data.xquat[bases]``).
        """
        ns, ts = self._stamp("/tf", t)
        pos = np.asarray(base_pos, dtype=float).reshape(self.n_robots, 3)
        quat = np.asarray(base_quat, dtype=float).reshape(self.n_robots, 4)
        transforms = []
        for k, (base, camera, optical) in enumerate(self._frames):
            transforms.append(
                fm.FrameTransform(
                    timestamp=ts,
                    parent_frame_id=WORLD_FRAME,
                    child_frame_id=base,
                    translation=_vec3(pos[k]),
                    rotation=_quat(quat[k]),
                )
            )
            if self._mount is not None:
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
                        translation=_ZERO,
                        rotation=_OPTICAL_FROM_CAMERA,
                    )
                )
        self._tf.log(fm.FrameTransforms(transforms=transforms), log_time=ns)
        if self._video is not None:
            self._video.set_poses(np.column_stack([pos[:, :2], yaw_of(quat)]))

    def log_tf_planar(self, t: float, poses: np.ndarray, z: float = 0.0) -> None:
        """:meth:`log_tf` from ``(N, 3)`` planar poses ``(x, y, yaw)`` (m, rad) at height ``z``."""
        xyz = np.asarray(poses, dtype=float).reshape(self.n_robots, 3)
        half = 0.5 * xyz[:, 2]
        zeros = np.zeros(self.n_robots)
        quat = np.column_stack([np.cos(half), zeros, zeros, np.sin(half)])
        self.log_tf(t, np.column_stack([xyz[:, :2], np.full(self.n_robots, z)]), quat)

    # ------------------------------------------------------------ sensors
    def log_camera(
        self, t: float, robot: int, rgb: np.ndarray, detections: Sequence[Any] = ()
    ) -> bytes:
        """Image, calibration and annotations of one frame, all stamped ``t``.

        Args:
            t: sim time of the frame, s.
            robot: robot index k.
            rgb: ``(H, W, 3)`` uint8 RGB image, rows top to bottom (MuJoCo's render,
                flipped as ``perception.camera`` returns it).
            detections: detector ``Detection`` objects or ``(label, bbox)`` pairs;
                boxes ``(x0, y0, x1, y1)`` in pixels, x1/y1 exclusive.

        Returns:
            The JPEG bytes written.
        """
        k = self._robot(robot)
        img = np.asarray(rgb)
        if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
            raise ValueError(
                f"log_camera: rgb must be (H, W, 3) uint8, got {img.shape} {img.dtype}"
            )
        h, w = img.shape[:2]
        ok, buf = cv2.imencode(
            ".jpg",
            cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2BGR),
            (cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality),
        )
        if not ok:
            raise RuntimeError(f"log_camera: OpenCV could not JPEG-encode a {w}x{h} image")
        jpeg = buf.tobytes()
        self.log_camera_jpeg(t, k, jpeg, (w, h), detections)
        return jpeg

    def log_camera_jpeg(
        self,
        t: float,
        robot: int,
        jpeg: bytes,
        size: tuple[int, int],
        detections: Sequence[Any] = (),
    ) -> None:
        """As :meth:`log_camera` for an image already JPEG-encoded; ``size`` = (W, H) px."""
        k = self._robot(robot)
        topic = f"/robot_{k}/camera/image"
        ns, ts = self._stamp(topic, t)
        frame = f"robot_{k}/camera_optical"
        w, h = int(size[0]), int(size[1])
        self._image[k].log(
            fm.CompressedImage(timestamp=ts, frame_id=frame, data=jpeg, format="jpeg"),
            log_time=ns,
        )
        self._calib[k].log(self._calibration(ts, frame, w, h), log_time=ns)
        boxes = image_boxes(detections)
        self._annot[k].log(_annotations(ts, boxes), log_time=ns)
        if self._video is not None:
            self._video.set_image(k, jpeg=jpeg, boxes=boxes)

    def _calibration(self, ts: fm.Timestamp, frame: str, w: int, h: int) -> fm.CameraCalibration:
        spec = self.camera or CameraSpec(w, h, 60.0)  # no spec: a 60° vertical field of view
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

    def log_scan(
        self,
        t: float,
        robot: int,
        ranges: np.ndarray,
        *,
        start_angle: float,
        end_angle: float,
        intensities: np.ndarray | None = None,
    ) -> None:
        """``/robot_k/scan``: one laser sweep in ``robot_k/base_link``.

        Args:
            t: sim time of the sweep, s.
            robot: robot index k.
            ranges: ``(n,)`` distances, m; beams without a hit as ``inf`` (REP-117).
            start_angle: bearing of the first beam from the robot's heading, rad.
            end_angle: bearing of the last beam, rad (beams evenly spaced between).
            intensities: optional ``(n,)`` values.
        """
        k = self._robot(robot)
        ns, ts = self._stamp(f"/robot_{k}/scan", t)
        r = np.asarray(ranges, dtype=float)
        self._scan[k].log(
            fm.LaserScan(
                timestamp=ts,
                frame_id=f"robot_{k}/base_link",
                pose=self._laser_pose,
                start_angle=float(start_angle),
                end_angle=float(end_angle),
                ranges=r.tolist(),
                intensities=None if intensities is None else np.asarray(intensities).tolist(),
            ),
            log_time=ns,
        )

    # -------------------------------------------------------------- planning
    def log_path(self, t: float, robot: int, points: np.ndarray) -> None:
        """``/robot_k/path``: a planned path, ``(M, 2)`` world xy (m), poses facing along it."""
        k = self._robot(robot)
        ns, ts = self._stamp(f"/robot_{k}/path", t)
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        d = np.diff(xy, axis=0)
        yaws = np.arctan2(d[:, 1], d[:, 0]) if len(xy) > 1 else np.zeros(0)
        yaws = np.append(yaws, yaws[-1] if len(yaws) else 0.0)
        poses = [
            fm.Pose(position=fm.Vector3(x=float(x), y=float(y), z=0.05), orientation=_yaw_quat(a))
            for (x, y), a in zip(xy, yaws, strict=True)
        ]
        self._path[k].log(
            fm.PosesInFrame(timestamp=ts, frame_id=WORLD_FRAME, poses=poses), log_time=ns
        )
        if self._video is not None:
            self._video.set_path(k, xy)

    def log_decision(
        self,
        t: float,
        robot: int,
        region: int | None,
        utilities: Sequence[float] | np.ndarray,
        **extra: Any,
    ) -> None:
        """``/search/decisions``: robot ``robot`` chose ``region`` (None = wait).

        ``utilities`` is the ``(J,)`` utility of every region under the strategy;
        ``extra`` JSON-ready fields are added to the message.
        """
        k = self._robot(robot)
        ns, _ = self._stamp("/search/decisions", t)
        j = -1 if region is None else int(region)
        rid = self._region_ids[j] if 0 <= j < len(self._region_ids) else ""
        msg = {
            "sim_time": float(t),
            "robot": k,
            "region": j,
            "region_id": rid,
            "strategy": self.strategy,
            "utilities": np.asarray(utilities, dtype=float),
            **extra,
        }
        self._decisions.log(json.dumps(_jsonable(msg)), log_time=ns)

    def log_state(
        self,
        t: float,
        *,
        event: str,
        map: Sequence[float] | np.ndarray,
        robots: Sequence[Mapping[str, Any]],
        targets_found: int,
        targets_total: int,
        **extra: Any,
    ) -> None:
        """``/search/state``: the search after an event.

        Args:
            t: sim time, s.
            event: what happened (``"covered"``, ``"target_found"``, …).
            map: ``(J,)`` region probabilities.
            robots: one mapping per robot: ``state`` (free / busy / failed), ``region``
                (decision, −1 or None = none) and optionally ``x``, ``y`` (m), ``yaw`` (rad).
            targets_found: targets found so far; targets_total: ``G``.
            extra: further JSON-ready fields.
        """
        ns, _ = self._stamp("/search/state", t)
        rs = []
        for k, r in enumerate(robots):
            d = {"robot": k, **dict(r)}
            j = -1 if d.get("region") is None else int(d["region"])
            d["region"] = j
            d.setdefault("region_id", self._region_ids[j] if 0 <= j < len(self._region_ids) else "")
            rs.append(d)
        msg = {
            "sim_time": float(t),
            "event": str(event),
            "strategy": self.strategy,
            "targets_found": int(targets_found),
            "targets_total": int(targets_total),
            "map": np.asarray(map, dtype=float),
            "robots": rs,
            **extra,
        }
        payload = _jsonable(msg)
        self._state.log(json.dumps(payload), log_time=ns)
        if self._video is not None:
            self._video.set_state(payload)

    def log_message(
        self, t: float, text: str, *, name: str = "search", level: str = "info"
    ) -> None:
        """``/log``: an event in words; ``name`` is ``robot_k`` or ``search``."""
        ns, ts = self._stamp("/log", t)
        try:
            lvl = _LEVELS[level]
        except KeyError:
            raise ValueError(f"log level {level!r} is not one of {sorted(_LEVELS)}") from None
        self._log.log(fm.Log(timestamp=ts, level=lvl, message=str(text), name=name), log_time=ns)

    # ------------------------------------------------------------------- maps
    def set_regions(self, ids: Sequence[str], boxes: Sequence[Sequence[Box]]) -> None:
        """Region ids and footprints (each a list of ``(xmin, ymin, xmax, ymax)`` boxes, m).

        Call once, before :meth:`log_map`; the order is the map's region order.
        """
        if len(ids) != len(boxes):
            raise ValueError(f"set_regions: {len(ids)} ids but {len(boxes)} box lists")
        self._region_ids = [str(i) for i in ids]
        self._region_boxes = [[tuple(float(v) for v in b) for b in r] for r in boxes]
        self._label_xys = [_label_xy(r) for r in self._region_boxes]
        self._labels = None

    def log_occupancy(
        self,
        t: float,
        occupied: np.ndarray,
        *,
        origin: Sequence[float],
        resolution: float,
        marked: np.ndarray | None = None,
    ) -> None:
        """``/map/occupancy``: the obstacle grid (once, and when obstacles are marked).

        Args:
            t: sim time, s.
            occupied: ``(rows, cols)`` bool, ``grid[row, col]`` with rows along +y
                (``GridMap.occupied``).
            origin: world ``(x, y)`` of the lower-left corner of cell (0, 0), m.
            resolution: cell edge, m.
            marked: optional ``(rows, cols)`` bool of obstacles the robots discovered.

        Cells hold 0 (free), 100 (obstacle) or 60 (discovered obstacle), uint8
        field ``occupancy``. The geometry is also that of ``/map/probability``.
        """
        ns, ts = self._stamp("/map/occupancy", t)
        occ = np.asarray(occupied, dtype=bool)
        grid = np.where(occ, np.uint8(100), np.uint8(0))
        if marked is not None:
            grid[np.asarray(marked, dtype=bool) & ~occ] = 60
        geom = (
            (occ.shape[0], occ.shape[1]),
            (float(origin[0]), float(origin[1])),
            float(resolution),
        )
        if geom != self._grid_geom:
            self._grid_geom = geom
            self._labels = None
        self._occupancy.log(
            _grid(ts, grid, geom, "occupancy", fm.PackedElementFieldNumericType.Uint8), log_time=ns
        )
        if self._video is not None:
            self._video.set_occupancy(grid, geom[1], geom[2])

    def log_map(self, t: float, probabilities: Sequence[float] | np.ndarray) -> None:
        """``/map/probability`` and ``/scene/regions`` from the ``(J,)`` region map.

        The grid holds each cell's region probability (FLOAT32 ``probability``, NaN
        outside every region); the scene shows one tile per region box, coloured
        by probability relative to the current maximum, with ``id`` and ``p`` as text.
        Needs :meth:`set_regions` and, for the grid, :meth:`log_occupancy` first.
        """
        p = np.asarray(probabilities, dtype=float).ravel()
        if len(p) != len(self._region_ids):
            raise ValueError(
                f"log_map: {len(p)} probabilities for {len(self._region_ids)} regions; "
                "call set_regions(ids, boxes) first, one entry per region"
            )
        ns, ts = self._stamp("/scene/regions", t)
        self._regions.log(self._region_scene(ts, p), log_time=ns)
        if self._video is not None:
            self._video.set_region_labels(
                [
                    (_region_text(r, p[j]), *xy)
                    for j, (r, xy) in enumerate(zip(self._region_ids, self._label_xys, strict=True))
                ]
            )
        if self._grid_geom is None:
            return
        if self._labels is None:
            shape, origin, res = self._grid_geom
            self._labels = region_labels(self._region_boxes, shape, origin, res)
        lut = np.append(p, np.nan).astype(np.float32)
        cells = lut[self._labels]  # label -1 picks the NaN
        self._probability.log(
            _grid(
                ts, cells, self._grid_geom, "probability", fm.PackedElementFieldNumericType.Float32
            ),
            log_time=ns,
        )
        if self._video is not None:
            self._video.set_probability(cells)

    def _region_scene(self, ts: fm.Timestamp, p: np.ndarray) -> fm.SceneUpdate:
        from mjsearch.record.video import probability_rgb

        top = float(p.max()) if len(p) and p.max() > 0 else 1.0
        rgb = probability_rgb(p / top) / 255.0
        entities = []
        for j, (rid, boxes) in enumerate(zip(self._region_ids, self._region_boxes, strict=True)):
            a = 0.55 if p[j] > 0 else 0.25
            col = _color((*rgb[j], a))
            cubes = [
                fm.CubePrimitive(
                    pose=fm.Pose(
                        position=fm.Vector3(x=0.5 * (x0 + x1), y=0.5 * (y0 + y1), z=0.005),
                        orientation=_IDENTITY,
                    ),
                    size=fm.Vector3(x=x1 - x0, y=y1 - y0, z=0.01),
                    color=col,
                )
                for x0, y0, x1, y1 in boxes
            ]
            lx, ly = self._label_xys[j]
            text = fm.TextPrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=lx, y=ly, z=0.3),
                    orientation=_IDENTITY,
                ),
                billboard=True,
                font_size=14.0,
                scale_invariant=True,
                color=fm.Color(r=0.05, g=0.05, b=0.05, a=1.0),
                text=_region_text(rid, p[j]),
            )
            entities.append(
                fm.SceneEntity(
                    timestamp=ts,
                    frame_id=WORLD_FRAME,
                    id=f"region/{rid}",
                    cubes=cubes,
                    texts=[text],
                    metadata=[fm.KeyValuePair(key="probability", value=f"{p[j]:.6g}")],
                )
            )
        return fm.SceneUpdate(entities=entities)

    # ------------------------------------------------------------------ scene
    def log_world(self, t: float, groups: Mapping[str, Sequence[Cuboid]]) -> None:
        """``/scene/world``: one entity per group (``"floor"``, ``"walls"``, …) of boxes.

        Log once at the start, then again with the changed groups (a group's entity
        is replaced as a whole).
        """
        ns, ts = self._stamp("/scene/world", t)
        entities = [
            fm.SceneEntity(
                timestamp=ts,
                frame_id=WORLD_FRAME,
                id=str(name),
                cubes=[
                    fm.CubePrimitive(
                        pose=fm.Pose(position=_vec3(c.center), orientation=_quat(c.quat)),
                        size=_vec3(c.size),
                        color=_color(c.rgba),
                    )
                    for c in cuboids
                ],
                metadata=[fm.KeyValuePair(key="names", value=",".join(c.name for c in cuboids))],
            )
            for name, cuboids in groups.items()
        ]
        self._world.log(fm.SceneUpdate(entities=entities), log_time=ns)

    def log_targets(self, t: float, targets: Sequence[TargetMark]) -> None:
        """``/scene/targets``: every target as a sphere; found ones opaque, with a ring."""
        ns, ts = self._stamp("/scene/targets", t)
        self._targets.log(
            fm.SceneUpdate(entities=[_target_entity(ts, m) for m in targets]), log_time=ns
        )
        if self._video is not None:
            self._video.set_targets(list(targets))


# ---------------------------------------------------------------- message parts
def _region_text(rid: str, p: float) -> str:
    return f"{rid}\np={p:.3f}"


def _label_xy(boxes: Sequence[Box]) -> tuple[float, float]:
    """Where a region's label goes: the centre of its largest box, m."""
    x0, y0, x1, y1 = max(boxes, key=lambda b: (b[2] - b[0]) * (b[3] - b[1]))
    return 0.5 * (x0 + x1), 0.5 * (y0 + y1)


def _grid(
    ts: fm.Timestamp,
    cells: np.ndarray,
    geom: tuple[tuple[int, int], tuple[float, float], float],
    field: str,
    numeric: fm.PackedElementFieldNumericType,
) -> fm.Grid:
    (rows, cols), (x0, y0), res = geom
    if cells.shape != (rows, cols):
        raise ValueError(f"grid {field}: cells {cells.shape} do not match the map {(rows, cols)}")
    item = cells.dtype.itemsize
    return fm.Grid(
        timestamp=ts,
        frame_id=WORLD_FRAME,
        pose=fm.Pose(position=fm.Vector3(x=x0, y=y0, z=0.0), orientation=_IDENTITY),
        column_count=cols,
        cell_size=fm.Vector2(x=res, y=res),
        row_stride=cols * item,
        cell_stride=item,
        fields=[fm.PackedElementField(name=field, offset=0, type=numeric)],
        data=np.ascontiguousarray(cells)
        .astype(cells.dtype.newbyteorder("<"), copy=False)
        .tobytes(),
    )


def _annotations(ts: fm.Timestamp, boxes: Sequence[ImageBox]) -> fm.ImageAnnotations:
    green = fm.Color(r=0.1, g=1.0, b=0.2, a=1.0)
    points, texts = [], []
    for label, x0, y0, x1, y1 in boxes:
        points.append(
            fm.PointsAnnotation(
                timestamp=ts,
                type=fm.PointsAnnotationType.LineLoop,
                points=[
                    fm.Point2(x=x0, y=y0),
                    fm.Point2(x=x1, y=y0),
                    fm.Point2(x=x1, y=y1),
                    fm.Point2(x=x0, y=y1),
                ],
                outline_color=green,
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
                background_color=green,
            )
        )
    return fm.ImageAnnotations(timestamp=ts, points=points, texts=texts)


def _target_entity(ts: fm.Timestamp, m: TargetMark) -> fm.SceneEntity:
    r, g, b = (float(v) for v in m.rgba[:3])
    pos = fm.Pose(position=_vec3(m.position), orientation=_IDENTITY)
    d = 2.0 * m.radius
    spheres = [
        fm.SpherePrimitive(
            pose=pos,
            size=fm.Vector3(x=d, y=d, z=d),
            color=fm.Color(r=r, g=g, b=b, a=1.0 if m.found else 0.45),
        )
    ]
    cylinders, texts = [], []
    if m.found:
        ring = fm.Pose(
            position=fm.Vector3(x=float(m.position[0]), y=float(m.position[1]), z=0.01),
            orientation=_IDENTITY,
        )
        cylinders.append(
            fm.CylinderPrimitive(
                pose=ring,
                size=fm.Vector3(x=3 * d, y=3 * d, z=0.02),
                bottom_scale=1.0,
                top_scale=1.0,
                color=fm.Color(r=0.1, g=0.8, b=0.2, a=0.6),
            )
        )
        who = "" if m.found_by is None else f" by robot_{m.found_by}"
        texts.append(
            fm.TextPrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(
                        x=float(m.position[0]), y=float(m.position[1]), z=float(m.position[2]) + 0.4
                    ),
                    orientation=_IDENTITY,
                ),
                billboard=True,
                font_size=14.0,
                scale_invariant=True,
                color=fm.Color(r=0.0, g=0.4, b=0.0, a=1.0),
                text=f"{m.name} found{who}",
            )
        )
    return fm.SceneEntity(
        timestamp=ts,
        frame_id=WORLD_FRAME,
        id=f"target/{m.name}",
        spheres=spheres,
        cylinders=cylinders,
        texts=texts,
        metadata=[
            fm.KeyValuePair(key="found", value="true" if m.found else "false"),
            fm.KeyValuePair(key="found_by", value="" if m.found_by is None else str(m.found_by)),
            fm.KeyValuePair(key="rgba", value=",".join(repr(float(v)) for v in m.rgba)),
            fm.KeyValuePair(key="radius", value=repr(float(m.radius))),
        ],
    )


# ------------------------------------------------------------------- signals
@contextlib.contextmanager
def close_on_signals(recorder: Recorder) -> Iterator[Recorder]:
    """Close ``recorder`` on SIGTERM/SIGINT, then unwind (``SystemExit`` / ``KeyboardInterrupt``).

    Use around the episode loop, inside the recorder's ``with``; restores the
    previous handlers on exit. Outside the main thread it only yields.
    """

    def handler(signum: int, frame: object) -> None:
        recorder.close()
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise SystemExit(128 + signum)

    with handling(handler):
        yield recorder


# ---------------------------------------------------------------------- demo
def demo_run(
    path: str | Path,
    *,
    seconds: float = 30.0,
    n_robots: int = 2,
    video: VideoWriter | None = None,
    tf_hz: float = 20.0,
    camera_hz: float = 5.0,
    laser_hz: float = 10.0,
    camera_size: tuple[int, int] = (320, 240),
    **recorder_options: Any,
) -> Path:
    """Write a synthetic run touching every topic (no MuJoCo): for tests, benchmarks
    and trying the Foxglove layout.

    A 10 m × 8 m office with four rooms; the robots drive circles, see a coloured
    box now and then, cover a room every 7 s (map update, decisions, state) and
    find the targets at 10 s and 20 s. All rates in Hz of sim time;
    ``recorder_options`` go to :class:`Recorder` (e.g. ``chunk_size``).
    """

    res, rows, cols = 0.1, 80, 100
    occ = np.zeros((rows, cols), bool)
    occ[[0, -1], :] = occ[:, [0, -1]] = True
    occ[:, 49:51] = True
    occ[35:45, 49:51] = False  # door
    ids = ["R0", "R1", "R2", "R3"]
    boxes = [
        [(0.1, 0.1, 4.9, 3.9)],
        [(5.1, 0.1, 9.9, 3.9)],
        [(0.1, 4.1, 4.9, 7.9)],
        [(5.1, 4.1, 9.9, 7.9)],
    ]
    prior = np.array([0.4, 0.3, 0.2, 0.1])
    targets = [
        TargetMark("red", (2.0, 2.0, 0.15), (0.85, 0.13, 0.13, 1.0)),
        TargetMark("green", (7.5, 6.0, 0.15), (0.13, 0.85, 0.13, 1.0)),
        TargetMark("blue", (8.0, 2.0, 0.15), (0.13, 0.13, 0.85, 1.0)),
    ]
    w, h = camera_size
    cam = CameraSpec(w, h, 58.0, (0.15, 0.0, 0.35), (0.5, 0.5, -0.5, -0.5))
    config = {"world": "demo", "robots": n_robots, "seed": 0, "strategy": {"name": "DPE"}}
    walls = [
        Cuboid("wall/0", (5.0, 0.05, 0.5), (10.0, 0.1, 1.0)),
        Cuboid("wall/1", (5.0, 7.95, 0.5), (10.0, 0.1, 1.0)),
        Cuboid("wall/2", (0.05, 4.0, 0.5), (0.1, 8.0, 1.0)),
        Cuboid("wall/3", (9.95, 4.0, 0.5), (0.1, 8.0, 1.0)),
    ]
    floor = [Cuboid("floor", (5.0, 4.0, -0.005), (10.0, 8.0, 0.01), rgba=(0.9, 0.9, 0.9, 1.0))]
    xml = (
        "<mujoco model='demo'><worldbody>"
        "<geom name='floor' type='plane' size='5 4 .1'/></worldbody></mujoco>"
    )
    centres = [(2.5 + 5.0 * (k % 2), 2.0 + 4.0 * ((k // 2) % 2)) for k in range(n_robots)]
    yy, xx = np.mgrid[0:h, 0:w]
    background = np.stack([xx * 200 // w, yy * 200 // h, np.full_like(xx, 90)], -1).astype(np.uint8)
    p = prior.copy()
    found = 0
    with Recorder(
        path,
        config=config,
        n_robots=n_robots,
        world_xml=xml,
        seed=0,
        camera=cam,
        laser_pos=(0.1, 0.0, 0.3),
        allow_overwrite=True,
        video=video,
        **recorder_options,
    ) as rec:
        rec.log_world(0.0, {"floor": floor, "walls": walls})
        rec.set_regions(ids, boxes)
        rec.log_occupancy(0.0, occ, origin=(0.0, 0.0), resolution=res)
        rec.log_map(0.0, p)
        rec.log_targets(0.0, targets)
        rec.log_message(0.0, "search started")
        events = sorted(
            [(round(i / tf_hz, 9), "tf") for i in range(int(seconds * tf_hz) + 1)]
            + [(round(i / camera_hz, 9), "cam") for i in range(int(seconds * camera_hz) + 1)]
            + [(round(i / laser_hz, 9), "scan") for i in range(int(seconds * laser_hz) + 1)]
            + [(float(s), "event") for s in range(7, int(seconds) + 1, 7)]
            + [(s, "found") for s in (10.0, 20.0) if s <= seconds]
        )
        for t, kind in events:
            ang = 0.4 * t + np.arange(n_robots) * math.pi / 2
            xy = np.array(centres) + 1.2 * np.column_stack([np.cos(ang), np.sin(ang)])
            yaw = ang + math.pi / 2
            if kind == "tf":
                rec.log_tf_planar(t, np.column_stack([xy, yaw]), z=0.1)
            elif kind == "cam":
                for k in range(n_robots):
                    img = background.copy()
                    x0 = int((0.5 + 0.4 * math.sin(t + k)) * (w - 60))
                    img[h // 3 : h // 3 + 50, x0 : x0 + 50] = (220, 30, 30)
                    rec.log_camera(t, k, img, [("red", (x0, h // 3, x0 + 50, h // 3 + 50))])
            elif kind == "scan":
                beams = np.linspace(-math.pi / 2, math.pi / 2, 181)
                for k in range(n_robots):
                    r = 2.0 + 0.5 * np.cos(3 * beams + t)
                    r[::17] = np.inf
                    rec.log_scan(t, k, r, start_angle=beams[0], end_angle=beams[-1])
            elif kind == "found":
                targets[found] = TargetMark(
                    targets[found].name,
                    targets[found].position,
                    targets[found].rgba,
                    found=True,
                    found_by=found % n_robots,
                )
                found += 1
                rec.log_targets(t, targets)
                rec.log_message(
                    t, f"found {targets[found - 1].name}", name=f"robot_{(found - 1) % n_robots}"
                )
            else:  # a region covered: map update, decisions, paths, state
                i = int(np.argmax(p))
                p[i] = 0.0
                p = p / p.sum() if p.sum() > 0 else prior.copy()
                rec.log_map(t, p)
                for k in range(n_robots):
                    j = int(np.argmax(p))
                    rec.log_decision(t, k, j, p / (1.0 + k))
                    goal = np.mean(boxes[j][0][0::2]), np.mean(boxes[j][0][1::2])
                    rec.log_path(t, k, np.linspace(xy[k], goal, 12))
                rec.log_message(t, f"covered {ids[i]}", level="info")
            if kind in ("event", "found"):
                rec.log_state(
                    t,
                    event="covered" if kind == "event" else "target_found",
                    map=p,
                    robots=[
                        {"state": "busy", "region": int(np.argmax(p)), "x": x, "y": y}
                        for x, y in xy
                    ],
                    targets_found=found,
                    targets_total=len(targets),
                )
    return Path(path)
