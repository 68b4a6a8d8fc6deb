"""A planar run's ``run.mcap`` and ``video.mp4`` (an observer of ``PlanarEpisode.run``).

The same topics and conventions as a full run's recording (design/RECORDING.md,
``sim/search_recording.py``) but the cameras': the planar simulator draws no
images, so the MCAP has no ``/robot_k/camera/…`` topics and its metadata says
``camera_images = false``, and the video shows the map beside each robot's state, without camera
panels. Per tick: ``/tf`` from the kinematic bodies (``base_link`` on the floor),
a laser sweep when the laser swept (the whole fan cast on the true map for the
recording: the search casts only the beams that can mark something), paths when
planned, the marked map, and the coordinator's events, decisions and state.
``/scene/world`` holds the world's walls, furniture and own unknown obstacles and the
boxes placed for the run (``--obstacles``);
the attachment is the world file as written (no robots or targets are compiled in).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from mjsearch.record import Cuboid, open_recorder
from mjsearch.record.live import LiveView
from mjsearch.robot.model import LASER_HEIGHT_M
from mjsearch.sim.obstacles import OBSTACLE_HALF_HEIGHT_M, OBSTACLE_RGBA
from mjsearch.sim.planar_body import LASER_MOUNT_M
from mjsearch.sim.search_recording import SearchRecording, output_paths, world_cuboids


class PlanarRecording(SearchRecording):
    """Observer writing a planar run's ``run.mcap`` and, fed from it, ``video.mp4``.

    ``episode``: a ``PlanarEpisode``. With ``mcap_path=None`` and a video, the MCAP goes
    to a scratch file removed on close (the video is drawn from the messages either way).
    With ``live`` (an MCAP path needed), the recorder also serves the run on a Foxglove
    WebSocket server (``record/live.py``).
    """

    def __init__(
        self,
        episode,
        mcap_path: Path | None,
        video_path: Path | None = None,
        speed: float = 10.0,
        live: LiveView | None = None,
    ) -> None:
        mcap_path, scratch, video = output_paths(
            "PlanarRecording", mcap_path, video_path, speed, live
        )
        recorder = {
            "path": mcap_path,
            "config": episode.config.to_dict(),
            "n_robots": episode.config.robots,
            "world_xml": Path(episode.world.path).read_text(),
            "seed": episode.config.seed,
            "camera": None,
            "laser_pos": (LASER_MOUNT_M, 0.0, LASER_HEIGHT_M),
            "allow_overwrite": True,
            "live": live,
            "camera_images": False,
        }
        super().__init__(episode, open_recorder(recorder, video), scratch)
        self._swept = [-math.inf] * episode.config.robots
        fan = episode.bodies[0].sensors.fan if episode.bodies else np.zeros(1)
        self._fan_ends = (float(fan[0]), float(fan[-1]))

    def __call__(self, t: float) -> None:
        """Log the state at sim time ``t`` (s)."""
        ep = self.episode
        self._log_coordinator()
        self.rec.log_tf_planar(t, self._poses())
        for k, body in enumerate(ep.bodies):
            laser = body.sensors
            swept = laser.swept_at
            if swept is not None and swept > self._swept[k]:
                self._swept[k] = swept
                first, last = self._fan_ends
                ranges = laser.full_sweep(body.pose)
                self.rec.log_scan(swept, k, ranges, start_angle=first, end_angle=last)
            self._log_path(t, k)
        self._log_marks(t)

    def finish(self, result: dict) -> None:
        """The robots where the run ended (they moved on after the last tick's call),
        then the final state, before closing."""
        self.rec.log_tf_planar(self._now(), self._poses())
        super().finish(result)

    def _poses(self) -> np.ndarray:
        return np.array([(b.x, b.y, b.yaw) for b in self.episode.bodies])

    def _now(self) -> float:
        return float(self.episode.time)

    def _world_cuboids(self) -> dict[str, list[Cuboid]]:
        ep = self.episode
        model = ep.world.model
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        world = ep.world
        groups = world_cuboids(model, data, world.obstacle_geoms, world.unknown_obstacle_geoms)
        for k, (x, y, hx, hy, yaw) in enumerate(ep.obstacles):
            groups["obstacles"].append(
                Cuboid(
                    name=f"obstacle/{k}",
                    center=(x, y, OBSTACLE_HALF_HEIGHT_M),
                    size=(2 * hx, 2 * hy, 2 * OBSTACLE_HALF_HEIGHT_M),
                    quat=(math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)),
                    rgba=OBSTACLE_RGBA,
                )
            )
        return groups
