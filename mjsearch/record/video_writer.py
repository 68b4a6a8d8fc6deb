"""The MP4 writer of the run video: a frame clock over a :class:`ShownState`, H.264 out.

Timing: frame ``j`` shows the state at sim time ``t_j = j · speed / fps``, that is
every update applied before :meth:`VideoWriter.advance` passed ``t_j``, for every
``t_j`` before the latest time advanced to (the end time). Then the final state,
every update applied, is held at the end time for ``hold_s`` video seconds, so the
video lasts about ``sim time / speed + hold_s``. Output is H.264 in MP4, yuv420p,
frame sides a multiple of 16.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import imageio_ffmpeg
import numpy as np

from mjsearch.record.plain_data import ImageBox, TargetMark
from mjsearch.record.video_config import VideoConfig
from mjsearch.record.video_frame import FramePainter
from mjsearch.record.video_state import RegionLabel, ShownState


class VideoWriter:
    """Writes frames of its :attr:`shown` state as sim time advances.

    Args:
        path: the ``.mp4`` to write (its folder is created).
        n_robots: team size ``N``.
        camera_size: ``(W, H)`` of the robots' camera images, px; None: the run has no
            camera images (each robot's state bar is shown without one).
        config: pace, size and encoder settings.
        strategy: shown in the caption until a state message names it.
        robot_radius_m: the robots' radius, m (the caller's robot model), to draw them
            to scale; None: fixed-size discs.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        n_robots: int,
        camera_size: tuple[int, int] | None = (320, 240),
        config: VideoConfig | None = None,
        strategy: str = "",
        robot_radius_m: float | None = None,
    ) -> None:
        if n_robots < 1:
            raise ValueError(f"VideoWriter: n_robots must be ≥ 1, got {n_robots}")
        self.path = Path(path)
        self.n_robots = int(n_robots)
        self.config = config or VideoConfig()
        self.camera_size = (
            None if camera_size is None else (int(camera_size[0]), int(camera_size[1]))
        )
        self.shown = ShownState(self.n_robots, strategy)
        self.painter = FramePainter(self.shown, self.config, self.camera_size, robot_radius_m)
        self.frames_written = 0
        self._closed = False
        self._t_max = 0.0
        self._gen = None

    # ------------------------------------------------------------ state in
    @property
    def strategy(self) -> str:
        return self.shown.strategy

    def set_status(self, *, strategy: str | None = None) -> None:
        """Caption fields that do not come with the state messages."""
        if strategy is not None:
            self.shown.strategy = strategy

    def set_occupancy(self, cells: np.ndarray, origin: Sequence[float], resolution: float) -> None:
        """:meth:`ShownState.set_occupancy`."""
        self.shown.set_occupancy(cells, origin, resolution)

    def set_probability(self, cells: np.ndarray) -> None:
        """:meth:`ShownState.set_probability`."""
        self.shown.set_probability(cells)

    def set_region_labels(self, labels: Sequence[RegionLabel | tuple]) -> None:
        """:meth:`ShownState.set_region_labels`."""
        self.shown.set_region_labels(labels)

    def set_poses(self, poses: np.ndarray) -> None:
        """:meth:`ShownState.set_poses`."""
        self.shown.set_poses(poses)

    def set_path(self, robot: int, points: np.ndarray) -> None:
        """:meth:`ShownState.set_path`."""
        self.shown.set_path(robot, points)

    def set_image(
        self,
        robot: int,
        *,
        jpeg: bytes | None = None,
        rgb: np.ndarray | None = None,
        boxes: Sequence[ImageBox] = (),
    ) -> None:
        """:meth:`ShownState.set_image`."""
        self.shown.set_image(robot, jpeg=jpeg, rgb=rgb, boxes=boxes)

    def set_targets(self, targets: Sequence[TargetMark]) -> None:
        """:meth:`ShownState.set_targets`."""
        self.shown.set_targets(targets)

    def set_state(self, state: Mapping[str, Any]) -> None:
        """:meth:`ShownState.set_state`."""
        self.shown.set_state(state)

    # --------------------------------------------------------------- clock
    @property
    def next_frame_time(self) -> float:
        """Sim time of the next frame to write, s."""
        return self.frames_written * self.config.speed / self.config.fps

    def advance(self, t: float) -> None:
        """Sim time has reached ``t`` (s): write every frame strictly before it.

        Apply the updates stamped ``t`` after this call.
        """
        if self._closed:
            return
        self._t_max = max(self._t_max, t)
        while self.next_frame_time < t:
            self._emit(self.next_frame_time)

    @property
    def end_time(self) -> float:
        """The latest sim time advanced to, s: the time the final frames show."""
        return self._t_max

    @property
    def held_frames(self) -> int:
        """How many final frames hold the end state: ``hold_s · fps``, at least 1."""
        return max(1, round(self.config.hold_s * self.config.fps))

    def render_frame(self, t: float, *, final: bool = False) -> np.ndarray:
        """The ``(H, W, 3)`` uint8 RGB frame for sim time ``t`` (s) from the current state;
        ``final``: one of the held end frames."""
        return self.painter.render(t, final=final)

    def close(self) -> None:
        """Write the frames before the end time, then the held end frames, and finish the
        file. Apply every update first. Idempotent."""
        if self._closed:
            return
        try:
            while self.next_frame_time < self._t_max - 1e-9:
                self._emit(self.next_frame_time)
            for _ in range(self.held_frames):
                self._emit(self._t_max, final=True)
        finally:
            self._closed = True
            if self._gen is not None:
                self._gen.close()
                self._gen = None

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _emit(self, t: float, final: bool = False) -> None:
        frame = self.render_frame(t, final=final)
        if self._gen is None:
            self._gen = self._open_encoder(frame.shape[1], frame.shape[0])
        self._gen.send(frame)
        self.frames_written += 1

    def _open_encoder(self, width: int, height: int) -> Any:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        cfg = self.config
        gen = imageio_ffmpeg.write_frames(
            str(self.path),
            (width, height),
            pix_fmt_in="rgb24",
            pix_fmt_out="yuv420p",
            fps=cfg.fps,
            codec="libx264",
            quality=None,
            macro_block_size=16,
            # mbtree=0: a change in one frame does not alter the coding of earlier ones.
            output_params=[
                *("-crf", str(cfg.crf), "-preset", cfg.preset),
                *("-x264-params", "mbtree=0", "-movflags", "+faststart"),
            ],
        )
        gen.send(None)
        return gen
