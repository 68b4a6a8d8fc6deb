"""The planar simulator (``--sim planar``): robots on the grid, cameras and laser by ray
casting, the same search as a full run without physics or rendering.

Between the region-level graph simulator (durations) and full MuJoCo runs, like the
paper's own Player/Stage set-up. It keeps what a full run does above the physics:

- the same world preparation, targets and obstacles for a seed (the run's generator
  draws them in the same order), the same coordinator, strategies and events
  (``sim/team_tasks.py``), the same ``result.json`` schema;
- each robot's :class:`~mjsearch.robot.navigator.Navigator` (its own map, wavefront
  routes, coverage viewpoints and sweeps, replanning on laser marks, the team rules,
  stuck detection) drives a kinematic body (``sim/planar_body.py``) at the follower's
  nominal speed and turn rate, with its acceleration limits, at ``CONTROL_HZ``;
- the laser is ray-cast on the true map (the world's obstacles, the unknown boxes of
  ``--obstacles`` and the targets), so unknown obstacles are found, marked and planned
  round as in a full run;
- each camera is :class:`~mjsearch.perception.sight.Sight` on the obstacles that reach
  the camera's height, at the camera rate, with a full run's confirmation and one
  camera period of latency (``sim/planar_lookout.py``).

What it leaves out: contact physics (a blocked move is simply not made, and counted
as a touch), wheel slip, the avoidance filter and turn guard, the sonars, colour and
lighting, other robots in the camera's view.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import shutil
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from mjsearch.perception.sight import CameraModel, Sight
from mjsearch.planning.raycast import RayGrid
from mjsearch.planning.wavefront import start_session
from mjsearch.robot import navigator as nav
from mjsearch.robot.model import CAMERA_FOVY_DEG, CAMERA_HEIGHT_M, ROBOT_RADIUS_M
from mjsearch.robot.own_map import OwnMap
from mjsearch.signals import StopRequest
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import EventKind, RobotState
from mjsearch.sim.heterogeneous import (
    camera_every,
    navigator_configs,
    robot_fovy_deg,
    shoots_at,
    speed_scale,
)
from mjsearch.sim.obstacles import place_obstacles
from mjsearch.sim.planar_body import KinematicFollowing, PlanarBody, PlanarLaser, body_reach
from mjsearch.sim.planar_lookout import PlanarLookout
from mjsearch.sim.result import Startup, robot_run_result
from mjsearch.sim.search_world import TARGET_RADIUS_M, prepare, run_targets
from mjsearch.sim.targets import Target
from mjsearch.sim.team_tasks import make_team
from mjsearch.sim.team_travel import TeamTravel
from mjsearch.world.rasterize import rasterize
from mjsearch.world.semantics import World, load_world
from mjsearch.world.targets import TARGET_HEIGHT_M

if TYPE_CHECKING:  # mjsearch.record is imported only where a run records
    from mjsearch.record.live import LiveView

CONTROL_HZ = 10.0
"""Navigation (control) rate of the planar simulator, Hz (the laser's rate)."""


class PlanarEpisode:
    """One planar search run of ``config``; :meth:`run` returns the coordinator's record."""

    def __init__(self, config: RunConfig, startup: Startup | None = None) -> None:
        startup = startup or Startup()
        self.config = config
        startup.stage = "loading the world"
        self.world: World = load_world(config.world)
        self.search = prepare(self.world, n_robots=config.robots)
        config.check_world(len(self.world.regions))
        startup.world = self.world
        startup.stage = "placing targets and obstacles"
        self.rng = np.random.default_rng(config.seed)
        self.targets, self._fixed, self.mission_colors = run_targets(
            self.world, self.search, config, self.rng
        )
        self.obstacles = place_obstacles(
            self.search, config.obstacles, self.rng, self.targets, config.robots
        )
        startup.stage = "preparing the robots' maps"
        self._make_robots()
        self._make_cameras()
        self._make_coordinator()
        self.interrupted = False
        self.wall_time_s = 0.0
        self.time = 0.0

    # ------------------------------------------------------------------ building
    def _true_maps(self) -> tuple[RayGrid, RayGrid]:
        """What the bodies and the laser meet (every obstacle and target at their
        height), and what blocks the cameras (what reaches the camera's height)."""
        world, res = self.world, self.search.grid.resolution
        truth = world.grid(res, robot_radius=ROBOT_RADIUS_M, include_unknown=True)
        boxes = [("rect", x, y, hx, hy, yaw) for x, y, hx, hy, yaw in self.obstacles]
        discs = [("disc", t.xy[0], t.xy[1], TARGET_RADIUS_M) for t in self.targets]
        occ = truth.occupied | rasterize(boxes + discs, truth.shape, truth.origin, res)
        sight = world.sight_grid(CAMERA_HEIGHT_M, res)
        seen = sight.occupied | rasterize(boxes, sight.shape, sight.origin, res)
        self.reach = body_reach(occ, truth.origin, res)
        return RayGrid(occ, truth.origin, res), RayGrid(seen, sight.origin, res)

    def _unknown_things(self) -> tuple[list[tuple[float, float, float]], list[np.ndarray]]:
        """``(x, y, radius)`` of everything the robots' prior map leaves out, and points
        round each (its outline, for ``PlanarLaser``)."""
        out = [(x, y, math.hypot(hx, hy)) for x, y, hx, hy, _ in self.obstacles]
        outlines = [_box_outline(*box) for box in self.obstacles]
        out += [(t.xy[0], t.xy[1], TARGET_RADIUS_M) for t in self.targets]
        outlines += [_disc_outline(*t.xy, TARGET_RADIUS_M) for t in self.targets]
        unknown = (
            self.world.grid(
                self.search.grid.resolution, robot_radius=ROBOT_RADIUS_M, include_unknown=True
            ).occupied
            & ~self.search.grid.occupied
        )
        if unknown.any():  # the world's own obstacle/<k> geoms, cell by cell
            rows, cols = np.nonzero(unknown)
            x, y = self.search.grid.cell_to_world(rows, cols)
            r = self.search.grid.resolution
            for a, b in zip(x, y, strict=True):
                out.append((float(a), float(b), r))
                outlines.append(_box_outline(float(a), float(b), r / 2, r / 2, 0.0))
        return out, outlines

    def _make_robots(self) -> None:
        config, search = self.config, self.search
        nav_config = dataclasses.replace(nav.NavigatorConfig(), control_hz=CONTROL_HZ)
        nav_configs = navigator_configs(config, nav_config)  # a heterogeneous team's speeds
        start_session([search.grid.free])
        fields = search.path_fields(nav.SHARED_FIELDS.max_fields)
        self.truth, self.sight_map = self._true_maps()
        unknown, outlines = self._unknown_things()
        self.bodies: list[PlanarBody] = []
        self.navigators = []
        for k, s in enumerate(self.world.spawns[: config.robots]):
            laser = PlanarLaser(
                self.truth, unknown, outlines, nav_config.laser, nav_config.mark_range_m
            )
            body = PlanarBody(k, (s.x, s.y, s.yaw), self.reach, laser)
            own_map = OwnMap(search.grid, nav_config)
            laser.own_map = own_map
            following = KinematicFollowing(own_map, nav_configs[k])
            self.bodies.append(body)
            self.navigators.append(
                nav.on_body(body, search.grid, nav_configs[k], fields, following)
            )
        for body in self.bodies:
            body.team = self.bodies
        nav.link(self.navigators)
        self.distance_m = np.zeros(config.robots)
        self.speed_scale = speed_scale(config, search.tables.view.speed_mps)
        self.travel = TeamTravel(search, self.navigators, self.speed_scale)

    def _make_cameras(self) -> None:
        config = self.config
        camera = CameraModel(
            width=config.camera_width,
            height=config.camera_height,
            fovy_rad=math.radians(CAMERA_FOVY_DEG),
            height_m=CAMERA_HEIGHT_M,
        )
        self.camera_model = camera
        # A target stands on the floor: its top is twice its centre's height.
        if self._fixed:
            heights = [f.position[2] for f in self.world.fixed_targets]
        else:
            heights = [0.5 * TARGET_HEIGHT_M] * len(self.targets)
        tops = [2.0 * z for z in heights]
        sights = [
            Sight(self.sight_map, camera)
            if fovy is None
            else Sight(self.sight_map, dataclasses.replace(camera, fovy_rad=math.radians(fovy)))
            for fovy in robot_fovy_deg(config)
        ]
        self.camera_every = camera_every(config)
        self.lookout = PlanarLookout(
            sights,
            self.targets,
            np.full(len(self.targets), TARGET_RADIUS_M),
            np.array(tops),
            np.array(heights),
        )

    def _make_coordinator(self) -> None:
        self.coordinator, self.team_tasks = make_team(
            self.config,
            self.search,
            len(self.targets),
            self.rng,
            self.speed_scale,
            self.navigators,
            self.travel,
            lambda: self.time,
            lambda k: self.bodies[k].halt(),
        )

    # ---------------------------------------------------------------------- run
    def _working(self, k: int) -> bool:
        return self.coordinator.state(k) is not RobotState.FAILED

    def _shoot(self, camera_tick: int) -> None:
        """The frames of the working robots whose camera is due at ``camera_tick``."""
        due = shoots_at(self.camera_every, camera_tick)
        bodies = enumerate(self.bodies)
        poses = {k: (b.x, b.y, b.yaw) for k, b in bodies if due[k] and self._working(k)}
        self.lookout.shoot(self.time, poses)

    def _found(self, k: int, target: Target, t: float) -> None:
        x, y = self.lookout.found_colors[target.color][2][:2]
        region = self.world.region_at(float(x), float(y))
        self.team_tasks.event(EventKind.TARGET_FOUND, k, target=target.index, region=region)

    def run(
        self,
        progress: Callable[[float, int, int], None] | None = None,
        should_stop: Callable[[], bool] | None = None,
        observers: Sequence[Callable[[float], None]] = (),
    ) -> dict:
        """Simulate until every target is found, the time limit, or ``should_stop()``.

        Each of ``observers`` (e.g. a ``PlanarRecording``) is called with the sim time
        ``t`` (s) at every tick, once the robots have acted at ``t`` and before they
        move on: they read the state, never change it."""
        start = time.perf_counter()
        dt = 1.0 / CONTROL_HZ
        camera_period = 1.0 / self.config.camera_hz
        next_camera = camera_period
        tick = camera_tick = 0
        tasks = self.team_tasks
        tasks.event(EventKind.START)
        self._shoot(camera_tick)
        while not self.coordinator.done:
            if should_stop is not None and should_stop():
                self.interrupted = True
                break
            t = self.time
            if t >= self.config.max_time_s:
                self.coordinator.end(t, "timed_out")
                break
            if tasks.due_failures:
                tasks.fail_due(t)
                if self.coordinator.done:
                    break
            for body in self.bodies:
                body.time = t
            tasks.update(t)
            for observer in observers:
                observer(t)
            if self.coordinator.done:
                break
            for k, body in enumerate(self.bodies):
                self.distance_m[k] += body.advance(dt)
            tick += 1
            self.time = tick * dt
            if self.time + 1e-9 >= next_camera:
                next_camera += camera_period
                camera_tick += 1
                self.lookout.look(self._working, self._found)
                if self.coordinator.done:
                    break
                self._shoot(camera_tick)
            if progress is not None:
                progress(
                    self.time,
                    len(self.lookout.found_colors),
                    len(self.coordinator.covered_this_round),
                )
        self.wall_time_s = time.perf_counter() - start
        return self.coordinator.result()

    @property
    def collisions(self) -> int:
        """Blocked moves of all robots (``PlanarBody.touches``)."""
        return sum(b.touches for b in self.bodies)


def _disc_outline(x: float, y: float, r: float, n: int = 16) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.stack([x + r * np.cos(a), y + r * np.sin(a)], axis=1)


def _box_outline(x: float, y: float, hx: float, hy: float, yaw: float) -> np.ndarray:
    """Points every 5 cm or so along the rectangle's edges, world xy."""
    nx, ny = max(int(2 * hx / 0.05), 1), max(int(2 * hy / 0.05), 1)
    u = np.concatenate(
        [
            np.linspace(-hx, hx, nx + 1),
            np.full(ny + 1, hx),
            np.linspace(-hx, hx, nx + 1),
            np.full(ny + 1, -hx),
        ]
    )
    v = np.concatenate(
        [
            np.full(nx + 1, -hy),
            np.linspace(-hy, hy, ny + 1),
            np.full(nx + 1, hy),
            np.linspace(-hy, hy, ny + 1),
        ]
    )
    c, s = math.cos(yaw), math.sin(yaw)
    return np.stack([x + c * u - s * v, y + s * u + c * v], axis=1)


def run_planar(
    config: RunConfig,
    startup: Startup | None = None,
    out_dir: Path | None = None,
    live: LiveView | None = None,
) -> dict:
    """One planar run (``--sim planar``); returns the result dict. ``startup``, when
    given, is told the step begun (``loading the world`` … ``searching``). With
    ``out_dir``, the run's ``run.mcap`` (``config.record``) and ``video.mp4``
    (``config.video``) are written there (``sim/planar_recording.py``); the caller
    writes ``result.json``. ``live`` (``out_dir`` and ``config.record`` needed) serves
    the recording as it is written and paces the run to ``live.speed`` × real time
    (the result is the same run's, but its wall-clock fields).

    Raises:
        LiveServerError: ``live``'s port is in use (checked before the start-up too).

    Ctrl-C or SIGTERM during start-up raises ``KeyboardInterrupt`` (the caller writes
    an ``interrupted`` result with the stage; an output opened already is closed);
    during the search they stop it at the next tick, and the result keeps everything
    the search recorded until then (outcome ``interrupted``, ``stage = "searching"``),
    as do the MCAP and the video.
    """
    if live is not None:
        if out_dir is None or not config.record:
            raise ValueError("run_planar: a live view needs the recording (out_dir, record)")
        from mjsearch.record.live import check_available

        check_available(live)  # before the start-up
    start = time.perf_counter()
    startup = startup or Startup()
    with StopRequest(interrupting=True) as stop, contextlib.ExitStack() as stack:
        episode = PlanarEpisode(config, startup)
        observers: list[Callable[[float], None]] = []
        recording = None
        if out_dir is not None and (config.record or config.video):
            startup.stage = "opening the outputs"
            recording = stack.enter_context(_recording(episode, Path(out_dir), live))
            observers.append(recording)
        if live is not None:
            from mjsearch.record.live import Pacer

            observers.append(Pacer(live.speed, lambda: stop.requested).wait)
        startup.stage = "searching"
        stop.interrupting = False
        record = episode.run(should_stop=lambda: stop.requested, observers=observers)
        result = robot_run_result(
            config=config,
            episode=episode,
            simulator="planar",
            record=record,
            end_time=episode.time,
            wall_time_s=time.perf_counter() - start,
            extra=_extra(episode),
        )
        if recording is not None:
            recording.finish(result)
    return result


def _recording(episode: PlanarEpisode, out_dir: Path, live: LiveView | None):
    """The run's ``PlanarRecording`` into ``out_dir`` (a folder made here is removed
    again if the recording cannot open, e.g. the live server's port is taken)."""
    from mjsearch.sim.planar_recording import PlanarRecording

    config = episode.config
    fresh = not out_dir.exists()
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        return PlanarRecording(
            episode,
            out_dir / "run.mcap" if config.record else None,
            out_dir / "video.mp4" if config.video else None,
            speed=config.video_speed,
            live=live,
        )
    except BaseException:  # e.g. LiveServerError: the port was taken meanwhile
        if fresh:
            shutil.rmtree(out_dir, ignore_errors=True)
        raise


def _extra(episode: PlanarEpisode) -> dict:
    camera = episode.camera_model
    return {
        "planar": {
            "camera": {
                "width": camera.width,
                "height": camera.height,
                "rate_hz": episode.config.camera_hz,
            },
            "obstacles": [
                {"x": x, "y": y, "half_x": hx, "half_y": hy, "yaw": yaw}
                for x, y, hx, hy, yaw in episode.obstacles
            ],
            "control_hz": CONTROL_HZ,
            "sim_time_s": episode.time,
            "camera_frames": episode.lookout.frames_taken,
            "camera_frames_by_robot": episode.lookout.frames_by_robot,
            "laser_beams_cast": sum(b.sensors.beams_cast for b in episode.bodies),
        },
        "distance_m": [float(d) for d in episode.distance_m],
        "collisions": episode.collisions,
        "real_time_factor": episode.time / max(episode.wall_time_s, 1e-9),
    }
