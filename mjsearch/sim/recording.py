"""Feed an episode into the MCAP recorder and the video (an episode observer).

The recorder (``mjsearch.record``) takes plain data; this adapter reads the
episode's state after each control tick and logs what changed, each topic at
its own rate: ``/tf`` every tick, scans when the laser fired, paths when
replanned, map, targets, decisions and state at the coordinator's events. The
recorder is the episode's sensing's (``sim/sensing.py``), which logs the camera
frames itself, at the time they were taken. The video is drawn from the recorded
messages (a ``VideoFeed``, the recorder's listener), so ``mjsearch video run.mcap``
renders the very same frames from the file alone.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from mjsearch.record import CameraSpec, Cuboid
from mjsearch.record.live import LiveView
from mjsearch.robot.model import BASE_BODY, CAMERA, LASER_SITE
from mjsearch.sim.episode import Episode, Snapshot
from mjsearch.sim.search_recording import (
    SearchRecording,
    geom_cuboid,
    output_paths,
    world_cuboids,
)
from mjsearch.world.attach import robot_prefix


class EpisodeRecording(SearchRecording):
    """Observer writing ``run.mcap`` (and, fed from it, ``video.mp4``).

    With ``mcap_path=None`` and a video, the MCAP goes to a scratch file that is
    removed on close, so the video is drawn by the same code either way. With ``live``
    (an MCAP path needed), the recorder serves the run on a Foxglove WebSocket server
    (``record/live.py``) in the process that holds it.
    """

    def __init__(
        self,
        episode: Episode,
        mcap_path: Path | None,
        video_path: Path | None = None,
        speed: float = 10.0,
        live: LiveView | None = None,
    ) -> None:
        mcap_path, scratch, video = output_paths(
            "EpisodeRecording", mcap_path, video_path, speed, live
        )
        model, data = episode.model, episode.data
        cam = episode.camera
        prefix = robot_prefix(0)
        base = model.body(prefix + BASE_BODY).id
        cam_id = model.camera(prefix + CAMERA).id
        rot_base = data.xmat[base].reshape(3, 3)
        rot_cam = data.cam_xmat[cam_id].reshape(3, 3)
        mount_pos = rot_base.T @ (data.cam_xpos[cam_id] - data.xpos[base])
        mount_quat = np.zeros(4)
        mujoco.mju_mat2Quat(mount_quat, (rot_base.T @ rot_cam).ravel())
        laser = model.site(prefix + LASER_SITE).id
        laser_pos = rot_base.T @ (data.site_xpos[laser] - data.xpos[base])
        recorder = {
            "path": mcap_path,
            "config": episode.config.to_dict(),
            "n_robots": episode.config.robots,
            "world_xml": episode.spec.to_xml(),
            "seed": episode.config.seed,
            "camera": CameraSpec(
                width=cam.width,
                height=cam.height,
                fovy_deg=float(model.cam_fovy[cam_id]),
                mount_pos=tuple(mount_pos),
                mount_quat=tuple(mount_quat),
            ),
            "laser_pos": tuple(laser_pos),
            "allow_overwrite": True,
            "live": live,
        }
        # Camera frames reach the recorder from the sensing itself, at their own time.
        super().__init__(episode, episode.sensing.open_recorder(recorder, video), scratch)
        self._scan_time = [-1.0] * episode.config.robots

    # ------------------------------------------------------------- per tick
    def __call__(self, snapshot: Snapshot) -> None:
        ep = self.episode
        data = ep.data
        t = float(data.time)
        self._log_coordinator()
        self.rec.log_tf(t, data.xpos[ep.bases], data.xquat[ep.bases])
        for k, navigator in enumerate(ep.navigators):
            scan = navigator.sensors.laser
            if scan is not None and scan.time > self._scan_time[k]:
                self._scan_time[k] = scan.time
                yaw = navigator.pose.yaw
                ranges = np.where(scan.hit, scan.ranges, np.inf)
                self.rec.log_scan(
                    scan.time,
                    k,
                    ranges,
                    start_angle=float(scan.bearings[0] - yaw),
                    end_angle=float(scan.bearings[-1] - yaw),
                )
            self._log_path(t, k)
        self._log_marks(t)

    # -------------------------------------------------------------- helpers
    def _now(self) -> float:
        return float(self.episode.data.time)

    def _world_cuboids(self) -> dict[str, list[Cuboid]]:
        ep = self.episode
        model, data = ep.model, ep.data
        world = ep.world
        groups = world_cuboids(model, data, world.obstacle_geoms, world.unknown_obstacle_geoms)
        for k in range(len(ep.obstacles)):
            g = model.geom(f"obstacle/{k}").id
            groups["obstacles"].append(geom_cuboid(model, data, g))
        return groups
