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

import contextlib
from pathlib import Path

import mujoco
import numpy as np

from mjsearch.record import CameraSpec, Cuboid, TargetMark, VideoConfig
from mjsearch.record.live import LiveView
from mjsearch.robot.model import BASE_BODY, CAMERA, LASER_SITE, ROBOT_RADIUS_M
from mjsearch.sim.episode import Episode, Snapshot
from mjsearch.world.attach import robot_prefix
from mjsearch.world.palette import TARGET_COLORS

OCCUPANCY_PERIOD_S = 1.0
"""Fastest rate at which newly marked obstacles are re-published, s."""


class EpisodeRecording:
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
        if live is not None and mcap_path is None:
            raise ValueError("EpisodeRecording: a live view needs an MCAP path (recording on)")
        self.episode = episode
        model, data = episode.model, episode.data
        self._scratch = None
        if mcap_path is None:
            if video_path is None:
                raise ValueError("EpisodeRecording needs an MCAP path, a video path or both")
            mcap_path = self._scratch = video_path.with_name(f".{video_path.stem}.scratch.mcap")
            self._scratch.unlink(missing_ok=True)
        cam = episode.camera
        video = (  # a VideoFeed's arguments; the rest it reads from the recording
            {
                "path": video_path,
                "config": VideoConfig(speed=speed),
                "robot_radius_m": ROBOT_RADIUS_M,
            }
            if video_path is not None
            else None
        )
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
        self.rec = episode.sensing.open_recorder(recorder, video)
        self._scan_time = [-1.0] * episode.config.robots
        self._paths: list = [None] * episode.config.robots
        self._events_seen = 0
        self._decisions_seen = 0
        self._marks = [0] * episode.config.robots
        self._occupancy_t = 0.0

    # ------------------------------------------------------------ lifecycle
    def __enter__(self) -> EpisodeRecording:
        self.rec.__enter__()
        ep = self.episode
        self.rec.log_world(0.0, self._world_cuboids())
        self.rec.set_regions(ep.world.region_ids, [r.boxes for r in ep.world.regions])
        grid = ep.search.grid
        self.rec.log_occupancy(0.0, grid.occupied, origin=grid.origin, resolution=grid.resolution)
        self.rec.log_map(0.0, ep.coordinator.map.p)
        self.rec.log_targets(0.0, self._targets())
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Close the MCAP (and the video); remove a scratch MCAP. Idempotent."""
        self.rec.close()
        if self._scratch is not None:
            with contextlib.suppress(FileNotFoundError):
                self._scratch.unlink()

    def finish(self, result: dict) -> None:
        """Log the final state (the result's outcome) before closing."""
        t = float(self.episode.data.time)
        self._log_coordinator(t)
        self._log_state(t, event=result["outcome"])
        self.rec.log_message(t, f"search ended: {result['outcome']}")
        self.close()

    # ------------------------------------------------------------- per tick
    def __call__(self, snapshot: Snapshot) -> None:
        ep = self.episode
        data = ep.data
        t = float(data.time)
        self._log_coordinator(snapshot.time)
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
            path = navigator.follower.path
            if path is not self._paths[k] and len(path):
                self._paths[k] = path
                self.rec.log_path(t, k, path)
        if t - self._occupancy_t < OCCUPANCY_PERIOD_S:
            return
        self._occupancy_t = t
        marks = [int(np.count_nonzero(n.marks)) for n in ep.navigators]
        if marks != self._marks:
            self._marks = marks
            grid = ep.search.grid
            marked = np.logical_or.reduce([n.marks for n in ep.navigators])
            self.rec.log_occupancy(
                t, grid.occupied, origin=grid.origin, resolution=grid.resolution, marked=marked
            )

    # -------------------------------------------------------------- helpers
    def _log_coordinator(self, t_now: float) -> None:
        ep = self.episode
        coord = ep.coordinator
        for d in coord.decisions[self._decisions_seen :]:
            self.rec.log_decision(d["time"], d["robot"], d["region"], d["scores"])
        self._decisions_seen = len(coord.decisions)
        for e in coord.events[self._events_seen :]:
            t = float(e["time"])
            kind = e["kind"]
            who = f"robot_{e['robot']}" if e.get("robot") is not None else "search"
            self.rec.log_message(t, _describe(e, ep.world.region_ids), name=who)
            if kind in ("covered", "map_reset", "start"):
                self.rec.log_map(t, coord.map.p)
            if kind == "target_found":
                self.rec.log_targets(t, self._targets())
            self._log_state(t, event=kind)
        self._events_seen = len(coord.events)

    def _log_state(self, t: float, event: str) -> None:
        ep = self.episode
        coord = ep.coordinator
        robots = []
        for k, navigator in enumerate(ep.navigators):
            pose = navigator.pose
            choice = coord.decision(k)
            robots.append(
                {
                    "state": str(coord.state(k)),
                    "region": -1 if choice is None else int(choice),
                    "x": pose.x,
                    "y": pose.y,
                    "yaw": pose.yaw,
                }
            )
        self.rec.log_state(
            t,
            event=event,
            map=coord.map.p,
            robots=robots,
            targets_found=len(ep.lookout.found_colors),
            targets_total=len(ep.targets),
        )

    def _targets(self) -> list[TargetMark]:
        ep = self.episode
        look = ep.lookout
        found = {look.target_of_color(c).index: who for c, (who, _, _) in look.found_colors.items()}
        return [
            TargetMark(
                name=f"target/{t.index}",
                position=(t.xy[0], t.xy[1], 0.25),
                rgba=TARGET_COLORS[t.color],
                found=t.index in found,
                found_by=found.get(t.index),
            )
            for t in ep.targets
        ]

    def _world_cuboids(self) -> dict[str, list[Cuboid]]:
        ep = self.episode
        model, data = ep.model, ep.data
        groups: dict[str, list[Cuboid]] = {"walls": [], "furniture": [], "obstacles": []}
        for g in ep.world.obstacle_geoms:
            name = model.geom(g).name
            if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
                continue
            group = "walls" if name.startswith("wall") else "furniture"
            groups[group].append(_cuboid(model, data, g))
        for k in range(len(ep.obstacles)):
            g = model.geom(f"obstacle/{k}").id
            groups["obstacles"].append(_cuboid(model, data, g))
        return groups


def _cuboid(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> Cuboid:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, data.geom_xmat[g])
    rgba = model.geom_rgba[g]
    if model.geom_matid[g] >= 0:
        rgba = model.mat_rgba[model.geom_matid[g]]
    return Cuboid(
        name=model.geom(g).name,
        center=tuple(float(v) for v in data.geom_xpos[g]),
        size=tuple(float(2 * v) for v in model.geom_size[g]),
        quat=tuple(float(v) for v in quat),
        rgba=tuple(float(v) for v in rgba),
    )


def _describe(event: dict, region_ids) -> str:
    """An event of the coordinator's log in words."""
    kind = event["kind"]
    region = event.get("region")
    where = f" {region_ids[region]}" if isinstance(region, int) else ""
    if kind == "target_found":
        return f"found target {event.get('target')}{where}"
    if kind in ("entered", "covered"):
        return f"{kind}{where}"
    note = f" ({event['note']})" if event.get("note") else ""
    return f"{kind.replace('_', ' ')}{where}{note}"
