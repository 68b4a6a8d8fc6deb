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

The recorder writes MCAP and nothing else. Its parts: the file, its channels,
stamps and flushes (:mod:`~mjsearch.record.mcap_file`), the metadata
(:mod:`~mjsearch.record.run_metadata`) and one builder module per family of
messages (robots, map, scene, search). A ``listener`` (the video,
:class:`~mjsearch.record.video_feed.VideoFeed`) is handed every message as written.

Crash safety: finished chunks reach the file as they go, and at least every
``flush_interval_s`` of wall time. :meth:`Recorder.close` is idempotent and runs
on every exit from the ``with`` block; :func:`close_on_signals` makes
SIGTERM/SIGINT unwind through it. A truncated file reads back with
:mod:`mjsearch.record.readback`, whose :func:`~mjsearch.record.readback.recover`
rewrites it as a valid MCAP.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from foxglove import messages as fm

from mjsearch.planning.grid import Box
from mjsearch.record import map_messages as maps
from mjsearch.record import robot_messages as robot_msgs
from mjsearch.record import scene_messages as scene
from mjsearch.record import search_messages as search
from mjsearch.record.live import LiveView
from mjsearch.record.mcap_file import MAX_CHUNK_BYTES, RecorderClosed, RecordListener, RunMcap
from mjsearch.record.plain_data import (
    DEFAULT_EPOCH_NS,
    METADATA_NAME,
    WORLD_ATTACHMENT,
    WORLD_FRAME,
    CameraSpec,
    Cuboid,
    ImageBox,
    TargetMark,
    image_boxes,
    yaw_of,
)
from mjsearch.record.run_metadata import run_metadata, strategy_name
from mjsearch.signals import handling

__all__ = [
    "DEFAULT_EPOCH_NS",
    "MAX_CHUNK_BYTES",
    "METADATA_NAME",
    "WORLD_ATTACHMENT",
    "WORLD_FRAME",
    "CameraSpec",
    "Cuboid",
    "ImageBox",
    "Recorder",
    "RecorderClosed",
    "TargetMark",
    "close_on_signals",
    "image_boxes",
    "yaw_of",
]

_U8 = fm.PackedElementFieldNumericType.Uint8
_F32 = fm.PackedElementFieldNumericType.Float32


class Recorder:
    """Writes one run to an MCAP file with Foxglove's well-known schemas.

    Args:
        path: the ``.mcap`` file to create (its folder is created too).
        config: the run configuration (JSON-ready dict), stored in the metadata record.
        n_robots: team size ``N``; robots are ``robot_0`` … ``robot_{N-1}``.
        world_xml: the world MJCF (a full run's compiled one), attached as ``world.xml``.
        seed: the run's seed (metadata), if not already in ``config["seed"]``.
        camera: the robots' camera (all robots share the model), for calibration
            and the camera frames in ``/tf``; None if the run has no camera model
            (calibrations then assume a 60° vertical view).
        laser_pos: the laser's origin in ``robot_k/base_link``, m.
        strategy: in the metadata and JSON messages; defaults to ``config["strategy"]["name"]``.
        epoch_ns: timeline offset of sim time 0, ns since the Unix epoch.
        jpeg_quality: JPEG quality of camera images, 0–100.
        chunk_size: target uncompressed chunk size, bytes (≤ 4 MiB).
        flush_interval_s: finish the chunk and flush at least this often, wall-clock s.
        allow_overwrite: replace an existing file at ``path``.
        listener: handed every record written (``mcap_file.RecordListener``, e.g. a
            ``VideoFeed``); the recorder closes it on :meth:`close`.
        live: serve the run as it is written on a Foxglove WebSocket server at
            ``live.host:live.port`` (``record.live``; its ``speed`` is the episode's to
            keep), stopped on :meth:`close`; ``LiveServerError`` if it cannot bind.
        camera_images: False for a run that draws no camera images (the planar
            simulator): no camera topics are opened (a live view advertises none) and
            the metadata says so, so that the video leaves out the camera panels.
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
        flush_interval_s: float = 1.0,
        allow_overwrite: bool = False,
        listener: RecordListener | None = None,
        live: LiveView | None = None,
        camera_images: bool = True,
    ) -> None:
        if n_robots < 1:
            raise ValueError(f"Recorder: n_robots must be ≥ 1, got {n_robots}")
        self.path = Path(path)
        self.n_robots = int(n_robots)
        self.epoch_ns = int(epoch_ns)
        self.camera = camera
        self.laser_pos = tuple(float(v) for v in laser_pos)
        self.jpeg_quality = int(jpeg_quality)
        cfg = search.jsonable(dict(config))
        self.strategy = strategy_name(cfg) if strategy is None else strategy
        self._frames = robot_msgs.RobotFrames(self.n_robots, camera, self.laser_pos)
        self._regions = maps.RegionLayout()
        self._grid_geom: maps.GridGeometry | None = None
        meta = run_metadata(
            cfg,
            seed=seed,
            n_robots=self.n_robots,
            strategy=self.strategy,
            epoch_ns=self.epoch_ns,
            camera=camera,
            camera_images=camera_images,
        )
        self._file = RunMcap(
            self.path,
            n_robots=self.n_robots,
            metadata=meta,
            world_xml=world_xml,
            epoch_ns=self.epoch_ns,
            chunk_size=chunk_size,
            flush_interval_s=flush_interval_s,
            allow_overwrite=allow_overwrite,
            listener=listener,
            live=live,
            cameras=camera_images,
        )
        self._ch = self._file.channels
        self.flush_interval_s = self._file.flush_interval_s

    # ------------------------------------------------------------- lifecycle
    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def closed(self) -> bool:
        return self._file.closed

    def flush(self) -> None:
        """Finish the chunk in progress and flush it to the file."""
        self._file.flush()

    def close(self) -> None:
        """Write the summary and close the file (and the listener, if any). Idempotent."""
        self._file.close()

    # -------------------------------------------------------------- robots
    def log_tf(self, t: float, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """``/tf``: every robot's ``world → base_link → camera → camera_optical``, at ``t`` (s);
        ``(N, 3)`` base positions (m) and ``(N, 4)`` (w, x, y, z) orientations."""
        ns, ts = self._file.stamp("/tf", t)
        self._file.publish(self._ch.tf, self._frames.transforms(ts, base_pos, base_quat), ns)

    def log_tf_planar(self, t: float, poses: np.ndarray, z: float = 0.0) -> None:
        """:meth:`log_tf` from ``(N, 3)`` planar poses ``(x, y, yaw)`` (m, rad) at height ``z``."""
        xyz = np.asarray(poses, dtype=float).reshape(self.n_robots, 3)
        self.log_tf(t, *robot_msgs.planar_to_3d(xyz, z))

    def log_camera(
        self, t: float, robot: int, rgb: np.ndarray, detections: Sequence[Any] = ()
    ) -> bytes:
        """Image, calibration and annotations of one frame, all stamped ``t`` (s).

        ``rgb``: ``(H, W, 3)`` uint8, rows top to bottom (as ``perception.camera``
        returns it); ``detections``: detector ``Detection`` objects or ``(label, bbox)``
        pairs, boxes ``(x0, y0, x1, y1)`` px, x1/y1 exclusive. Returns the JPEG written.
        """
        k = self._frames.index(robot)
        jpeg = robot_msgs.jpeg_bytes(rgb, self.jpeg_quality)
        h, w = np.shape(rgb)[:2]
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
        k = self._frames.index(robot)
        ns, ts = self._file.stamp(f"/robot_{k}/camera/image", t)
        frame = f"robot_{k}/camera_optical"
        w, h = int(size[0]), int(size[1])
        image = fm.CompressedImage(timestamp=ts, frame_id=frame, data=jpeg, format="jpeg")
        self._file.publish(self._ch.image[k], image, ns)
        self._file.publish(self._ch.calibration[k], self._frames.calibration(ts, k, w, h), ns)
        boxes: list[ImageBox] = image_boxes(detections)
        self._file.publish(self._ch.annotations[k], robot_msgs.annotations(ts, boxes), ns)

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
        """``/robot_k/scan``: one laser sweep at ``t`` (s) in ``robot_k/base_link``.

        ``ranges``: ``(n,)`` m, beams without a hit as ``inf`` (REP-117);
        ``start_angle``/``end_angle``: bearings of the first and last beam from the
        robot's heading, rad (beams evenly spaced); ``intensities``: optional ``(n,)``.
        """
        k = self._frames.index(robot)
        ns, ts = self._file.stamp(f"/robot_{k}/scan", t)
        scan = self._frames.scan(ts, k, ranges, (start_angle, end_angle), intensities)
        self._file.publish(self._ch.scan[k], scan, ns)

    def log_path(self, t: float, robot: int, points: np.ndarray) -> None:
        """``/robot_k/path``: a planned path, ``(M, 2)`` world xy (m), poses facing along it."""
        k = self._frames.index(robot)
        ns, ts = self._file.stamp(f"/robot_{k}/path", t)
        self._file.publish(self._ch.path[k], robot_msgs.planned_path(ts, points), ns)

    # -------------------------------------------------------------- search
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
        k = self._frames.index(robot)
        ns, _ = self._file.stamp("/search/decisions", t)
        text = search.decision_json(
            t, k, region, utilities, strategy=self.strategy, layout=self._regions, extra=extra
        )
        self._file.publish(self._ch.decisions, text, ns)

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
        """``/search/state``: the search after ``event`` (``"covered"``, …) at ``t`` (s).

        ``map``: ``(J,)`` region probabilities; ``robots``: per robot a mapping of
        ``state`` (free / busy / failed), ``region`` (decision, −1 or None = none) and
        optionally ``x``, ``y`` (m), ``yaw`` (rad); ``targets_total``: ``G``;
        ``extra``: further JSON-ready fields.
        """
        ns, _ = self._file.stamp("/search/state", t)
        text = search.state_json(
            t,
            event=event,
            map=map,
            robots=robots,
            targets_found=targets_found,
            targets_total=targets_total,
            strategy=self.strategy,
            layout=self._regions,
            extra=extra,
        )
        self._file.publish(self._ch.state, text, ns)

    def log_message(
        self, t: float, text: str, *, name: str = "search", level: str = "info"
    ) -> None:
        """``/log``: an event in words; ``name`` is ``robot_k`` or ``search``."""
        ns, ts = self._file.stamp("/log", t)
        self._file.publish(self._ch.log, search.log_entry(ts, text, name, level), ns)

    # ------------------------------------------------------------------ maps
    def set_regions(self, ids: Sequence[str], boxes: Sequence[Sequence[Box]]) -> None:
        """Region ids and footprints (each a list of ``(xmin, ymin, xmax, ymax)`` boxes, m).

        Call once, before :meth:`log_map`; the order is the map's region order.
        """
        self._regions = maps.RegionLayout(ids, boxes)

    def log_occupancy(
        self,
        t: float,
        occupied: np.ndarray,
        *,
        origin: Sequence[float],
        resolution: float,
        marked: np.ndarray | None = None,
    ) -> None:
        """``/map/occupancy`` at ``t`` (s): once, and when obstacles are marked.

        ``occupied``: ``(rows, cols)`` bool, rows along +y (``GridMap.occupied``);
        ``origin``: world ``(x, y)`` of the lower-left corner of cell (0, 0), m;
        ``resolution``: cell edge, m; ``marked``: optional ``(rows, cols)`` bool of
        obstacles the robots discovered. uint8 field ``occupancy``: 0 free, 100
        obstacle, 60 discovered. The geometry is also that of ``/map/probability``.
        """
        ns, ts = self._file.stamp("/map/occupancy", t)
        cells = maps.occupancy_cells(occupied, marked)
        self._grid_geom = maps.grid_geometry(cells.shape, origin, resolution)
        grid = maps.grid_message(ts, cells, self._grid_geom, "occupancy", _U8)
        self._file.publish(self._ch.occupancy, grid, ns)

    def log_map(self, t: float, probabilities: Sequence[float] | np.ndarray) -> None:
        """``/scene/regions`` and ``/map/probability`` from the ``(J,)`` region map at ``t`` (s).

        The scene has a tile per region box, coloured by probability relative to the
        maximum, with id and ``p``; the grid (after :meth:`log_occupancy`) holds each
        cell's region probability (FLOAT32 ``probability``, NaN outside every region).
        Needs :meth:`set_regions` first.
        """
        p = np.asarray(probabilities, dtype=float).ravel()
        if len(p) != len(self._regions):
            raise ValueError(
                f"log_map: {len(p)} probabilities for {len(self._regions)} regions; "
                "call set_regions(ids, boxes) first, one entry per region"
            )
        ns, ts = self._file.stamp("/scene/regions", t)
        self._file.publish(self._ch.regions, scene.region_scene(ts, self._regions, p), ns)
        if self._grid_geom is None:
            return
        cells = self._regions.cells(p, self._grid_geom)
        grid = maps.grid_message(ts, cells, self._grid_geom, "probability", _F32)
        self._file.publish(self._ch.probability, grid, ns)

    # ----------------------------------------------------------------- scene
    def log_world(self, t: float, groups: Mapping[str, Sequence[Cuboid]]) -> None:
        """``/scene/world``: one entity per group (``"floor"``, ``"walls"``, …) of boxes.

        Log once at the start, then again with the changed groups (a group's entity
        is replaced as a whole).
        """
        ns, ts = self._file.stamp("/scene/world", t)
        self._file.publish(self._ch.world, scene.world_scene(ts, groups), ns)

    def log_targets(self, t: float, targets: Sequence[TargetMark]) -> None:
        """``/scene/targets``: every target as a sphere; found ones opaque, with a ring."""
        ns, ts = self._file.stamp("/scene/targets", t)
        self._file.publish(self._ch.targets, scene.target_scene(ts, targets), ns)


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
