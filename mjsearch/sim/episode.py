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

Finds: a robot's confirmed colour counts when it is a colour the mission's
targets wear (what the robots know). The simulator, as referee, then matches it
to the true target of that colour within ``FIND_MATCH_M``; a confirmation that
matches no true target is a *false find*: recorded, rejected (the robot keeps
searching and ignores that spot), never counted as found. Collisions are
counted at every physics step.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsearch.perception.confirm import Confirmer
from mjsearch.perception.view_gate import ViewGate
from mjsearch.planning.regions import SNAP_RADIUS_M
from mjsearch.planning.strategies import make_strategy
from mjsearch.planning.wavefront import distance_field
from mjsearch.robot import navigator as nav
from mjsearch.robot.model import CAMERA, ROBOT_RADIUS_M
from mjsearch.sim.config import ConfigError, RunConfig
from mjsearch.sim.coordinator import Coordinator, Event, EventKind, RobotState
from mjsearch.sim.obstacles import place_obstacles
from mjsearch.sim.search_world import (
    TARGET_SEPARATION_M,
    SearchWorld,
    fixed_targets,
    palette_for,
    prepare,
)
from mjsearch.sim.sensing import InlineSensing, SidecarSensing
from mjsearch.sim.targets import Target, sample_targets
from mjsearch.world.attach import attach_robot, robot_prefix
from mjsearch.world.palette import TARGET_COLORS
from mjsearch.world.semantics import World, load_world
from mjsearch.world.targets import add_target

CONTROL_HZ = 20.0
"""Navigation (control) rate, Hz."""
MAX_STUCK = 3
"""Consecutive stuck reports after which a robot is declared failed."""
FIND_MATCH_M = 1.0
"""A confirmed colour is the true target of that colour when its estimated
position lies within this distance of it (m); else it is a false find."""


@dataclass
class RobotTask:
    """What the episode has asked robot ``k``'s navigator to do."""

    region: int | None = None
    phase: str = "idle"  # idle, travel, cover
    stuck: int = 0


@dataclass
class Snapshot:
    """The state handed to observers (recorder, video) after each control tick."""

    time: float
    """Sim time of the tick's start, s."""


class Episode:
    """A full MuJoCo search run; :meth:`run` returns the coordinator's record."""

    def __init__(self, config: RunConfig) -> None:
        self.config = config
        self.camera = config.camera()
        self.world: World = load_world(config.world)
        self.world.validate(n_robots=config.robots, robot_radius=ROBOT_RADIUS_M)
        config.check_world(len(self.world.regions))
        n_colors = len(TARGET_COLORS)
        if config.targets > n_colors and not self.world.fixed_targets:
            raise ConfigError(
                f"targets: a full run tells targets apart by colour: at most {n_colors} "
                f"targets, got {config.targets}"
            )
        self.search: SearchWorld = prepare(self.world, n_robots=config.robots)
        self.rng = np.random.default_rng(config.seed)
        # Contract with the graph simulator: targets are the first draws.
        fixed = fixed_targets(self.world)
        self.targets: list[Target] = fixed or sample_targets(
            self.world.priors,
            self.search.floor_points,
            config.targets,
            palette_for(config.targets),
            self.rng,
            variation=config.prior_variation,
            min_separation=TARGET_SEPARATION_M,
        )
        # The colours the mission's targets wear: all that the robots know of them.
        self.mission_colors = frozenset(t.colour for t in fixed) if fixed else frozenset(
            palette_for(config.targets)
        )
        self.obstacles = place_obstacles(
            self.search, config.obstacles, self.rng, self.targets, config.robots
        )
        self.spec = self.world.spec()
        for t in [] if fixed else self.targets:
            add_target(self.spec, t.index, t.colour, t.xy[0], t.xy[1])
        for k, (x, y, hx, hy, yaw) in enumerate(self.obstacles):
            self.spec.worldbody.add_geom(
                name=f"obstacle/{k}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=[x, y, 0.35],
                size=[hx, hy, 0.35],
                quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
                rgba=[0.35, 0.33, 0.30, 1.0],
            )
        for k, s in enumerate(self.world.spawns[: config.robots]):
            attach_robot(self.spec, k, s.x, s.y, s.yaw)
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)

        dt = self.model.opt.timestep
        self.substeps = max(1, round(1.0 / (CONTROL_HZ * dt)))
        control_hz = 1.0 / (self.substeps * dt)
        nav_config = dataclasses.replace(nav.NavigatorConfig(), control_hz=control_hz)
        self.navigators = [
            nav.Navigator(self.model, self.data, robot_prefix(k), self.search.grid, nav_config)
            for k in range(config.robots)
        ]
        nav.link(self.navigators)
        self.bases = np.array([n.body for n in self.navigators])  # each robot's base_link
        sensing = SidecarSensing if config.sidecar else InlineSensing
        self.sensing = sensing(self.model, self.camera, slots=config.robots)
        self.camera_names = [robot_prefix(k) + CAMERA for k in range(config.robots)]
        self._camera_ids = [self.model.camera(name).id for name in self.camera_names]
        self.gate = self._view_gate()
        self._shot: list[int] = []  # robots whose frames the last camera tick took
        self.confirmers = [Confirmer() for _ in range(config.robots)]
        self.found_colors: dict[str, tuple[int, float, tuple]] = {}
        self.false_finds: list[dict] = []
        self.tasks = [RobotTask() for _ in range(config.robots)]
        self.coordinator = Coordinator(
            strategy=make_strategy(config.strategy),
            prior=self.world.priors,
            cover=self.search.tables.cover,
            inter=self.search.tables.inter,
            n_robots=config.robots,
            n_targets=len(self.targets),
            rng=self.rng,
            time_limit=config.max_time_s,
        )
        self.distance_m = np.zeros(config.robots)
        self.collisions = 0
        self._touching: set[tuple[int, int]] = set()
        self._field_cache: dict = {}
        grid, plans = self.search.grid, self.search.tables.plans
        self._entry_cells = np.array([grid.world_to_cell(*p.entry) for p in plans])
        self._robot_geoms = self._geoms_of_robots()
        self._solid = self._solid_geoms()
        # Per geom pair: a touch that counts (two robots, or a robot and a solid geom).
        robot_of = np.full(self.model.ngeom, -1)
        robot_of[list(self._robot_geoms)] = list(self._robot_geoms.values())
        solid = np.zeros(self.model.ngeom, dtype=bool)
        solid[list(self._solid)] = True
        ra, rb = robot_of[:, None], robot_of[None, :]
        self._counts = ((ra >= 0) | (rb >= 0)) & (
            ((ra >= 0) & (rb >= 0) & (ra != rb)) | solid[:, None] | solid[None, :]
        )
        self._count_rows: list[list[bool]] = self._counts.tolist()
        self.interrupted = False
        self.wall_time_s = 0.0
        self.frames_rendered = 0
        self.frames_drawn = 0

    # ------------------------------------------------------------------ helpers
    def _view_gate(self) -> ViewGate | None:
        """The gate that skips frames blind to every target-like surface: only when the
        config asks for it and nothing records frames (``RunConfig.skip_blind_frames``)."""
        config = self.config
        if not config.skip_blind_frames or config.record or config.video:
            return None
        flags = np.array(mujoco.MjvScene(self.model, maxgeom=0).flags)
        self.camera.apply_flags(flags)
        gate = ViewGate(
            self.model, self.camera.width, self.camera.height, self.camera.geom_groups, flags
        )
        return None if gate.off_reason is not None else gate

    def _geoms_of_robots(self) -> dict[int, int]:
        out = {}
        for g in range(self.model.ngeom):
            body = mujoco.mj_id2name(
                self.model, mujoco.mjtObj.mjOBJ_BODY, self.model.geom_bodyid[g]
            )
            if body and body.startswith("robot_"):
                out[g] = int(body.split("/")[0].removeprefix("robot_"))
        return out

    def _solid_geoms(self) -> set[int]:
        """Walls, furniture, obstacles and targets: what a robot must not touch."""
        floor = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        return {
            g
            for g in range(self.model.ngeom)
            if g != floor
            and g not in self._robot_geoms
            and (self.model.geom_contype[g] or self.model.geom_conaffinity[g])
        }

    def travel(self) -> np.ndarray:
        """``t_n^i`` (s) from each robot's position over its own map.

        A robot whose path an unknown obstacle has blocked (it replanned) gets one
        distance field from its cell over its own map with its marks (moves are
        symmetric, so it holds the path length to every entry); the others use the
        world's precomputed fields, since marks that never blocked a path do not
        change the shortest paths' lengths enough to matter for a decision. Either
        way a robot whose centre lies in its map's C-space band (open floor near a
        wall) is timed from the nearest free cell, plus the distance to it.
        """
        tables = self.search.tables
        rows = []
        for k, navigator in enumerate(self.navigators):
            x, y = navigator.position
            if navigator.replans == 0:
                rows.append(tables.travel_from(x, y))
                continue
            grid = navigator.grid
            cell = grid.nearest_free(x, y, SNAP_RADIUS_M)  # as travel_from, on its own map
            if cell is None:
                rows.append(np.full(len(self._entry_cells), np.inf))
                continue
            key = (k, navigator.replans, cell)  # the map as of the robot's last replan
            if key not in self._field_cache:
                self._field_cache = {kk: v for kk, v in self._field_cache.items() if kk[0] != k}
                entries = self._entry_cells
                field = distance_field(grid.free, cell, grid.resolution)
                self._field_cache[key] = field[entries[:, 0], entries[:, 1]]
            offset = math.dist((x, y), grid.cell_to_world(*cell))
            rows.append((self._field_cache[key] + offset) / tables.view.speed_mps)
        return np.stack(rows)

    def _event(self, kind: EventKind, robot: int | None = None, **kw) -> None:
        changed = self.coordinator.handle(
            Event(kind=kind, time=float(self.data.time), robot=robot, **kw), self.travel
        )
        self._apply(changed)

    def _apply(self, changed: dict) -> None:
        for k, region in changed.items():
            task = self.tasks[k]
            state = self.coordinator.state(k)
            if state is RobotState.FAILED:
                self.navigators[k].stop()
                task.region, task.phase = None, "idle"
                continue
            if state is RobotState.BUSY:
                continue
            if region is None:
                self.navigators[k].stop()
                task.region, task.phase = None, "idle"
            elif region != task.region or task.phase == "idle":
                plan = self.search.tables.plans[region]
                self.navigators[k].go_to(*plan.entry)
                task.region, task.phase = region, "travel"

    def _on_nav(self, k: int, ev) -> None:
        task = self.tasks[k]
        if isinstance(ev, nav.Arrived) and task.phase == "travel":
            task.stuck = 0
            region = task.region
            self._event(EventKind.ENTERED, k, region=region)
            if self.coordinator.state(k) is RobotState.BUSY:
                self.navigators[k].run_viewpoints(self.search.tables.plans[region])
                task.phase = "cover"
        elif isinstance(ev, nav.CoverageDone) and task.phase == "cover":
            task.stuck = 0
            task.phase = "idle"
            self._event(EventKind.COVERED, k, region=task.region)
        elif isinstance(ev, nav.PathBlocked):
            self._event(EventKind.PATH_BLOCKED, k)
        elif isinstance(ev, nav.Stuck | nav.Unreachable):
            task.stuck += 1
            if task.stuck >= MAX_STUCK:
                self._event(EventKind.ROBOT_FAILED, k)
                return
            if task.phase == "cover":
                self.navigators[k].run_viewpoints(self.search.tables.plans[task.region])
            elif task.phase == "travel":
                self._event(EventKind.PATH_BLOCKED, k)
                if self.tasks[k].phase == "travel" and not self.navigators[k].busy:
                    self.navigators[k].go_to(*self.search.tables.plans[task.region].entry)

    def _shoot(self) -> None:
        """Take every working robot's camera frame in the state as it is now; their
        detections arrive at the next camera tick (:meth:`_look`)."""
        views = [
            (k, name)
            for k, name in enumerate(self.camera_names)
            if self.coordinator.state(k) is not RobotState.FAILED
        ]
        self._shot = [k for k, _ in views]
        if self.gate is not None:  # a blind frame would detect nothing: not drawn
            views = [v for v in views if self.gate.may_see(self.data, self._camera_ids[v[0]])]
        self.sensing.shoot(self.data, views)
        self.frames_rendered += len(self._shot)
        self.frames_drawn += len(views)

    def _look(self) -> None:
        """The detections of the frames :meth:`_shoot` took, one camera period ago, into
        the robots' confirmers; confirmations → events (now)."""
        taken = self.sensing.collect()
        if taken is None:
            return
        t, seen = taken
        drawn = dict(seen)
        for k in self._shot:
            detections = drawn.get(k, [])  # a frame not drawn was blind: nothing in it
            if self.coordinator.state(k) is RobotState.FAILED:
                continue
            fresh = [d for d in detections if d.target not in self.found_colors]
            for found in self.confirmers[k].update(fresh, t):
                self._confirm(k, found, t)

    def _confirm(self, k: int, found, t: float) -> None:
        """A confirmed colour of the mission: the referee's match to a true target,
        then the event; no match is a false find (module docstring)."""
        if found.target in self.found_colors or found.target not in self.mission_colors:
            return  # found already, or a colour no target of this mission wears
        x, y = (float(v) for v in found.position[:2])
        target = next(
            (
                tg
                for tg in self.targets
                if tg.colour == found.target and math.dist(tg.xy, (x, y)) <= FIND_MATCH_M
            ),
            None,
        )
        if target is None:
            self.false_finds.append(
                {"time_s": t, "robot": k, "color": found.target, "position": [x, y]}
            )
            self.confirmers[k].reject(found.target, found.position)
            return
        self.found_colors[found.target] = (k, t, found.position)
        region = self.world.region_at(x, y)
        self._event(EventKind.TARGET_FOUND, k, target=target.index, region=region)

    def _step(self) -> None:
        """One control period of physics, touches counted at every step."""
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
            self._contacts()

    def _contacts(self) -> None:
        """Count new touches: robot with robot, or robot with anything solid.

        Called at every physics step, so it stays in plain Python: a handful of
        contacts, looked up in the geom-pair table as lists (about 3 µs; NumPy's
        per-call overhead on arrays this small is four times that)."""
        touching = set()
        for a, b in self.data.contact.geom.tolist():
            if self._count_rows[a][b]:
                touching.add((a, b) if a < b else (b, a))
        if touching:
            self.collisions += len(touching - self._touching)
        self._touching = touching

    # ---------------------------------------------------------------------- run
    def run(
        self,
        observers: list[Callable[[Snapshot], None]] | None = None,
        progress: Callable[[float, int, int], None] | None = None,
        should_stop: Callable[[], bool] | None = None,
    ) -> dict:
        """Simulate until every target is found, the time limit, or ``should_stop()``."""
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
            snapshot = Snapshot(time=t)
            for k, navigator in enumerate(self.navigators):
                if self.coordinator.state(k) is RobotState.FAILED:
                    continue
                for ev in navigator.update(t):
                    self._on_nav(k, ev)
                    if self.coordinator.done:
                        break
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
                    float(self.data.time), len(self.found_colors), len(self.coordinator.coverage)
                )
        self.sensing.collect()  # the last frames taken: recorded, too late to count
        self.wall_time_s = time.perf_counter() - start
        return self.coordinator.result()

    def close(self) -> None:
        """Stop the sensing: close a recorder left open, free the renderers (idempotent)."""
        self.sensing.close()

    def __enter__(self) -> Episode:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def targets_by_color(self, color: str) -> Target:
        """The target a confirmed colour stands for (colours are unique in a full run)."""
        return next(t for t in self.targets if t.colour == color)

    def estimated_positions(self) -> dict[int, list[float]]:
        """Target index → the camera's estimate of its position ``[x, y]`` (m, the
        dimensions of ``Target.xy``), for found targets."""
        out = {}
        for color, (_, _, position) in self.found_colors.items():
            out[self.targets_by_color(color).index] = [float(v) for v in position[:2]]
        return out
