"""One MuJoCo search episode: physics, robots, cameras, detection and the coordinator.

The only place where physics time advances in a full run. Each part runs at
its own rate: physics at the model timestep, control (navigation) at about
20 Hz, the laser inside the navigators at 10 Hz, the cameras at
``camera.rate_hz``. Navigation and detection produce the coordinator's events
(entered, covered, target found, path blocked, robot failed); its decisions
become navigation tasks. A target counts as found only when a robot's camera
detector confirms it: the simulator's ground truth is used to build the world,
for the result's bookkeeping (which target a confirmed colour was) and for the
recording, never to decide what a robot saw.

Perception latency: the frames taken at one camera tick reach the robots'
confirmers at the next (one camera period later, 0.2 s at 5 Hz), as with a real
camera pipeline. That gives the renderer a whole period to work beside the
physics and navigation: in a second process by default (the sidecar,
``sim/sensing.py``, which also holds the recorder), or in this one
(``RunConfig(sidecar=False)``); both give the same run.

Failures: a robot of ``config.failures`` fails at the first control tick at or after
its time (as one stuck ``MAX_STUCK`` times does): its navigator stops, its wheels are
set to zero and stay so, its camera takes no more frames (those in flight are
dropped), and the coordinator is told (``ROBOT_FAILED``: its decision is released,
a coverage in progress is not counted). Its body stays where it stopped, an obstacle
to the others.

Finds: the robots' eyes (cameras, confirmers, the referee of confirmed colours,
false finds) are ``sim/lookout.py``; touches ``sim/touches.py``; the team's
travel times ``sim/team_travel.py``. Collisions are counted at every physics step.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsearch.perception.camera import set_near_clip
from mjsearch.planning.wavefront import start_session
from mjsearch.robot import navigator as nav
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import EventKind, RobotState
from mjsearch.sim.heterogeneous import (
    camera_every,
    navigator_configs,
    robot_fovy_deg,
    speed_scale,
)
from mjsearch.sim.lookout import Lookout, view_gate
from mjsearch.sim.obstacles import OBSTACLE_HALF_HEIGHT_M, OBSTACLE_RGBA, place_obstacles
from mjsearch.sim.result import Startup
from mjsearch.sim.search_world import SearchWorld, prepare, run_targets
from mjsearch.sim.sensing import InlineSensing, SidecarSensing
from mjsearch.sim.targets import Target
from mjsearch.sim.team_tasks import make_team
from mjsearch.sim.team_travel import TeamTravel
from mjsearch.sim.touches import TouchCounter
from mjsearch.world.attach import attach_robot, robot_prefix, set_camera_fovy
from mjsearch.world.semantics import World, load_world
from mjsearch.world.targets import add_target

CONTROL_HZ = 20.0
"""Navigation (control) rate, Hz."""


@dataclass
class Snapshot:
    """The state handed to observers (recorder, video) after each control tick."""

    time: float
    """Sim time of the tick's start, s."""


class Episode:
    """A full MuJoCo search run; :meth:`run` returns the coordinator's record."""

    def __init__(self, config: RunConfig, startup: Startup | None = None) -> None:
        """Build the run in named steps: world, targets, obstacles, model, robots,
        sensing, coordinator, touch counter (each reads what the ones before made).
        ``startup``, when given, is told each step as it begins (and the world once
        loaded), so a caller interrupted here knows where. An exception on the way
        (Ctrl-C included) closes what was started.

        Raises:
            WorldError, ConfigError: the world breaks a rule, or the configuration
                asks what it cannot hold (before anything is built).
        """
        startup = startup or Startup()
        self.config = config
        self.camera = config.camera()
        try:
            startup.stage = "loading the world"
            self._load_world()
            startup.world = self.world
            startup.stage = "placing targets and obstacles"
            self.rng = np.random.default_rng(config.seed)
            self._place_targets()  # the first draws of the run's generator (graph contract)
            self.obstacles = place_obstacles(
                self.search, config.obstacles, self.rng, self.targets, config.robots
            )
            startup.stage = "building the model"
            self._build_model()
            startup.stage = "preparing the robots' maps"
            self._make_robots()
            startup.stage = "starting the cameras"
            self._make_sensing()
            startup.stage = "starting the coordinator"
            self._make_coordinator()
            self.touches = TouchCounter(self.model, self.data)
        except BaseException:
            if hasattr(self, "sensing"):
                self.sensing.close()
            raise
        self.interrupted = False
        self.wall_time_s = 0.0

    # ------------------------------------------------------------------ building
    def _load_world(self) -> None:
        """The world, checked for this team (``prepare``) and this configuration."""
        config = self.config
        self.world: World = load_world(config.world)
        self.search: SearchWorld = prepare(self.world, n_robots=config.robots)
        config.check_world(len(self.world.regions))

    def _place_targets(self) -> None:
        """The world's fixed targets, or ``config.targets`` drawn from the prior."""
        self.targets, self._fixed_targets, self.mission_colors = run_targets(
            self.world, self.search, self.config, self.rng
        )

    def _build_model(self) -> None:
        """The run's model: the world with its targets, obstacles and robots, compiled."""
        self.spec = self.world.spec()
        for t in [] if self._fixed_targets else self.targets:
            add_target(self.spec, t.index, t.color, t.xy[0], t.xy[1])
        for k, (x, y, hx, hy, yaw) in enumerate(self.obstacles):
            self.spec.worldbody.add_geom(
                name=f"obstacle/{k}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=[x, y, OBSTACLE_HALF_HEIGHT_M],
                size=[hx, hy, OBSTACLE_HALF_HEIGHT_M],
                quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
                rgba=list(OBSTACLE_RGBA),
            )
        for k, s in enumerate(self.world.spawns[: self.config.robots]):
            attach_robot(self.spec, k, s.x, s.y, s.yaw)
        self.model = self.spec.compile()
        set_near_clip(self.model)  # before the cameras and the view gate read it
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.substeps = max(1, round(1.0 / (CONTROL_HZ * self.model.opt.timestep)))

    def _make_robots(self) -> None:
        """A navigator per robot on the prior map, linked as a team; their tasks. A
        heterogeneous team (``sim/heterogeneous.py``): each robot's own speed and camera
        field of view (set in the spec and the compiled model before the cameras start),
        its travel times divided by its own speed."""
        n = self.config.robots
        control_hz = 1.0 / (self.substeps * self.model.opt.timestep)
        nav_config = dataclasses.replace(nav.NavigatorConfig(), control_hz=control_hz)
        nav_configs = navigator_configs(self.config, nav_config)
        for k, fovy in enumerate(robot_fovy_deg(self.config)):
            if fovy is not None:
                set_camera_fovy(self.spec, self.model, k, fovy)
        # What earlier runs of this process planned must not steer this one: the state
        # of a fresh process (only the prior map prepared, no fields kept).
        start_session([self.search.grid.free])
        fields = self.search.path_fields(nav.SHARED_FIELDS.max_fields)
        self.navigators = [
            nav.Navigator(
                self.model, self.data, robot_prefix(k), self.search.grid, nav_configs[k], fields
            )
            for k in range(n)
        ]
        nav.link(self.navigators)
        self.bases = np.array([nav_k.body for nav_k in self.navigators])  # base_link ids
        self.distance_m = np.zeros(n)
        self.speed_scale = speed_scale(self.config, self.search.tables.view.speed_mps)
        self.travel = TeamTravel(self.search, self.navigators, self.speed_scale)  # t_n^i

    def _make_sensing(self) -> None:
        """Cameras, detector and recorder (here or in the sidecar), and the robots' eyes
        (``sim/lookout.py``); the view gate only while nothing records frames."""
        config = self.config
        sensing = SidecarSensing if config.sidecar else InlineSensing
        self.sensing = sensing(self.model, self.camera, slots=config.robots)
        skip = config.skip_blind_frames and not (config.record or config.video)
        self.lookout = Lookout(
            self.model,
            self.data,
            self.sensing,
            config.robots,
            self.targets,
            self.mission_colors,
            view_gate(self.model, self.camera) if skip else None,
            camera_every(config),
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
            lambda: float(self.data.time),
            lambda k: self.navigators[k].robot.halt(),
        )

    # ------------------------------------------------------------------ helpers
    def _event(self, kind: EventKind, robot: int | None = None, **kw) -> None:
        self.team_tasks.event(kind, robot, **kw)

    def _shoot(self) -> None:
        """Every working robot's camera frame, now (read at the next camera tick)."""
        self.lookout.shoot(
            [
                k
                for k in range(self.config.robots)
                if self.coordinator.state(k) is not RobotState.FAILED
            ]
        )

    def _look(self) -> None:
        """The last frames' detections into the confirmers; finds → events (now)."""
        self.lookout.look(lambda k: self.coordinator.state(k) is not RobotState.FAILED, self._found)

    def _found(self, k: int, target: Target, t: float) -> None:
        x, y = self.lookout.found_colors[target.color][2][:2]
        region = self.world.region_at(float(x), float(y))
        self._event(EventKind.TARGET_FOUND, k, target=target.index, region=region)

    def _step(self) -> None:
        """One control period of physics, touches counted at every step."""
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
            self.touches.count()

    # ---------------------------------------------------------------------- run
    def run(
        self,
        observers: list[Callable[[Snapshot], None]] | None = None,
        progress: Callable[[float, int, int], None] | None = None,
        should_stop: Callable[[], bool] | None = None,
    ) -> dict:
        """Simulate until every target is found, the time limit, or ``should_stop()``.
        ``progress(sim_time, targets_found, regions_covered)`` is called each control
        tick (regions covered since the map's last reset)."""
        start = time.perf_counter()
        observers = observers or []
        camera_period = self.camera.period_s
        next_camera = camera_period
        self._event(EventKind.START)
        self._shoot()  # the frames of t = 0
        last_xy = self.data.xpos[self.bases, :2].copy()
        while not self.coordinator.done:
            if should_stop is not None and should_stop():
                self.interrupted = True  # the coordinator's search stays unfinished
                break
            t = float(self.data.time)
            if t >= self.config.max_time_s:
                self.coordinator.end(t, "timed_out")
                break
            if self.team_tasks.due_failures:
                self.team_tasks.fail_due(t)
                if self.coordinator.done:  # every robot has failed
                    break
            snapshot = Snapshot(time=t)
            self.team_tasks.update(t)
            if self.coordinator.done:
                break
            self._step()
            if float(self.data.time) + 1e-9 >= next_camera:
                next_camera += camera_period
                self._look()
                if self.coordinator.done:
                    for observe in observers:
                        observe(snapshot)
                    break
                self._shoot()
            xy = self.data.xpos[self.bases, :2]
            self.distance_m += np.linalg.norm(xy - last_xy, axis=1)
            last_xy = xy
            for observe in observers:
                observe(snapshot)
            if progress is not None:
                progress(
                    float(self.data.time),
                    len(self.lookout.found_colors),
                    len(self.coordinator.covered_this_round),
                )
        self.sensing.collect()  # the last frames taken: recorded, too late to count
        self.wall_time_s = time.perf_counter() - start
        return self.coordinator.result()

    @property
    def collisions(self) -> int:
        """Touches so far (``sim/touches.py``)."""
        return self.touches.collisions

    def close(self) -> None:
        """Stop the sensing: close a recorder left open, free the renderers (idempotent)."""
        self.sensing.close()

    def __enter__(self) -> Episode:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
