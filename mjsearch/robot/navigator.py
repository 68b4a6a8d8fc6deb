"""One robot's navigation: its own map, wavefront plans, following, avoidance, events.

The paper's robots ran Player's wavefront global planner with VFH local avoidance;
:class:`Navigator` is that stack for one simulated P3-DX:

- **Its own map.** It starts from the world's prior map (the ``GridMap`` passed in,
  normally ``world.grid()``) and keeps a mask of cells it has *marked*: laser hits
  (at the laser's rate) that lie neither on a mapped obstacle nor within
  ``peer_exclusion_m`` of another robot's position (robots are never marked, so they
  do not linger on the map). The marked map is ``prior.with_obstacles(marks)``.
- **Plans** are wavefront paths (``mjsearch.planning.wavefront``) on that map, with a
  clearance cost that keeps them off walls and centred in doors, simplified to
  line-of-sight waypoints; short hops (coverage viewpoints) first try a search that
  stops at a short detour's cost (or a window round start and goal). Goals are
  moved, if need be, to the nearest cell with room to turn in place
  (``stand_clearance_m``), since every task may begin with a turn; a replan moves the
  goal as requested again, never the spot it was moved to.
- **Following** is :class:`mjsearch.robot.follower.PathFollower`, its speed and
  steering filtered by :class:`mjsearch.robot.avoidance.VectorFieldHistogram` over
  the laser and sonar returns that are not on the map (other robots, obstacles just
  seen). No turn in place starts while a return is within the circumscribed radius.
- **Replanning.** When a new mark blocks the rest of the path (its C-space disc
  meets it), the robot replans on its map and reports :class:`PathBlocked`.
- **Other robots** (prioritised planning, lower index first). The team shares
  positions and routes, as robots on one network do. While another robot is within
  ``interact_m``, every ``local_replan_s`` the robot checks its route against its
  map, each other robot as a disc (``peer_radius_m``) and each *busy lower-index*
  robot's remaining route as a band (``band_radius_m``), both with the usual C-space
  inflation (the check measures distances to the discs and bands; the window map
  below rasterises them, so the two may differ by about a cell at their edges). A
  blocked route is replanned round them on a window of the map with the discs and
  bands drawn in; if that fails the robot waits; if it stands inside a band (in the
  way of a robot that goes first, e.g. in a door), it drives to the nearest spot at
  least ``evade_gap_m`` off that route and waits there until its way is free. A
  lower-index robot only goes round discs, so it is never held up by a robot that
  gives way. The laser and the avoidance filter handle the last metre.
- **Stuck.** A robot whose task has not got ``stuck_progress_m`` closer (or, when
  turning, ``stuck_progress_rad``) for ``stuck_time_s`` stops and reports
  :class:`Stuck` instead of pushing on; so does one that has waited for other robots
  for ``wait_timeout_s``.

Pose: the true pose of ``base_link`` from the simulation. The paper assumes the robots
are localised (laser and odometry), so the true pose stands in for a localiser.

Rates: call :meth:`Navigator.update` at the control rate (``control_hz``, 20 Hz); the
laser (10 Hz) and sonars (5 Hz) are sampled inside it at their own rates. Nothing runs at
the physics rate. Units: metres, seconds, radians.
"""

from __future__ import annotations

import enum
import math
import re
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
from scipy import ndimage

from mjsearch.planning.grid import GridMap, cell_centres
from mjsearch.planning.wavefront import (
    ClearanceCost,
    DistanceFieldCache,
    PlanningError,
    distance_field,
    extract_path,
    is_prepared,
    simplify_path,
)
from mjsearch.robot.avoidance import AvoidanceConfig, Steering, VectorFieldHistogram
from mjsearch.robot.follower import FollowerConfig, Mode, PathFollower, Pose
from mjsearch.robot.model import BASE_BODY, ROBOT_RADIUS_M, WHEEL_ACTUATORS
from mjsearch.robot.sensors import LaserConfig, RangeSensors, SonarConfig

_BOX3 = np.ones((3, 3), dtype=bool)
SPIN_RADIUS_M = 0.1
"""A turn tighter than this radius (m) sweeps about the circumscribed circle, as a
turn in place does (the speed is still ramping down when the follower starts one),
so it gets the same guard."""
SHORT_HOP_DETOUR = 1.5
SHORT_HOP_MARGIN_M = 1.0
"""A short hop's first search stops at ``SHORT_HOP_DETOUR · hop + SHORT_HOP_MARGIN_M``
metres of cost (clearance cost included)."""
_FIELDS = DistanceFieldCache(max_fields=16)
"""Distance fields of whole-map plans, shared by every navigator of the process:
keyed by the map's content and the goal, so robots with the same map share them."""
REAR_SONARS = [10, 11, 12, 13]
"""Sonars (ARIA order) that look backwards within about ±40°."""
FRONT_BEAM_RAD = math.radians(25.0)
"""Laser beams within this of straight ahead look forwards."""


# -- events --------------------------------------------------------------------------
@dataclass(frozen=True)
class NavEvent:
    """Something the caller should know: which robot, when (s), where (m)."""

    robot: int
    time: float
    position: tuple[float, float]


@dataclass(frozen=True)
class Arrived(NavEvent):
    """A :meth:`Navigator.go_to` goal is reached (within the goal tolerance)."""


@dataclass(frozen=True)
class CoverageDone(NavEvent):
    """Every viewpoint of a :meth:`Navigator.run_viewpoints` plan is done."""


@dataclass(frozen=True)
class PathBlocked(NavEvent):
    """An obstacle the map did not show blocks the path; the robot has replanned.

    ``obstacle`` is the world xy of the marked cell that blocked it, m.
    """

    obstacle: tuple[float, float] = (math.nan, math.nan)


@dataclass(frozen=True)
class Stuck(NavEvent):
    """No progress for ``stuck_time_s`` (or a wait of ``wait_timeout_s``): the robot
    has stopped and dropped its task."""


@dataclass(frozen=True)
class Unreachable(NavEvent):
    """No path to ``goal`` (as requested) on the robot's map: a go_to ends; coverage
    does that viewpoint's sweep where the robot is, and goes on."""

    goal: tuple[float, float] = (math.nan, math.nan)


# -- configuration ---------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class NavigatorConfig:
    """Navigation settings (m, s, rad). Derive variants with ``dataclasses.replace``.

    Attributes:
        control_hz: rate at which :meth:`Navigator.update` is called.
        follower, avoidance, laser, sonar: the parts' own settings.
        path_clearance: extra cost near obstacles for plans (None: shortest paths).
        simplify_margin_m: waypoint shortcuts keep this far inside the free space.
        window_m: hops shorter than this first plan with a search that stops at a
            cost of ``SHORT_HOP_DETOUR · hop + SHORT_HOP_MARGIN_M`` (m).
        stand_clearance_m: a goal needs this distance to the nearest obstacle cell
            centre, so that the robot can turn in place there (circumscribed radius,
            half a cell's diagonal and the goal tolerance).
        stand_search_m: how far a goal may be moved to find such a cell.
        viewpoint_tolerance_m: a robot this close to a viewpoint, where it has room to
            turn, sweeps where it is.
        mark_range_m: laser hits farther than this are not marked.
        mark_radius_m: each marked hit marks the cells within this radius.
        known_tolerance_m: a hit within this of an obstacle cell centre is on the map.
        peer_exclusion_m: hits within this of another robot's position are not marked.
        stuck_time_s, stuck_progress_m, stuck_progress_rad: see the module doc.
        interact_m: other robots closer than this are planned round.
        local_replan_s: how often the route is checked against them.
        peer_radius_m: each other robot is a disc of this radius (then inflated).
        band_radius_m: each busy lower-index robot's remaining route is a band of this
            half-width (then inflated) for the higher-index ones.
        evade_radius_m: a robot in such a band looks this far for a spot ...
        evade_gap_m: ... this far from that route and robot, with room to turn.
        wait_timeout_s: waiting for other robots longer than this is being stuck.
        rear_gap_m: the short straight move off a wall that is too close to turn in
            place goes only where the sonars behind (or the laser ahead) read more.
        creep_speed_mps: speed of that move.
    """

    control_hz: float = 20.0
    follower: FollowerConfig = FollowerConfig()
    avoidance: AvoidanceConfig = AvoidanceConfig()
    laser: LaserConfig = LaserConfig()
    sonar: SonarConfig = SonarConfig()
    path_clearance: ClearanceCost | None = field(
        default_factory=lambda: ClearanceCost(radius=0.45, weight=1.0)
    )
    simplify_margin_m: float = 0.15
    window_m: float = 3.0
    stand_clearance_m: float = ROBOT_RADIUS_M + 0.04 + 0.1
    stand_search_m: float = 0.5
    viewpoint_tolerance_m: float = 0.25
    mark_range_m: float = 5.0
    mark_radius_m: float = 0.05
    known_tolerance_m: float = 0.08
    peer_exclusion_m: float = 0.5
    stuck_time_s: float = 10.0
    stuck_progress_m: float = 0.2
    stuck_progress_rad: float = 0.3
    interact_m: float = 3.0
    local_replan_s: float = 0.25
    peer_radius_m: float = ROBOT_RADIUS_M + 0.1
    band_radius_m: float = 0.25
    evade_radius_m: float = 4.0
    evade_gap_m: float = 0.8
    wait_timeout_s: float = 40.0
    rear_gap_m: float = 0.35
    creep_speed_mps: float = 0.1


class PlanOutcome(enum.Enum):
    """What :meth:`Navigator._plan_to` did with a goal."""

    STARTED = "started"  # a path to it is being followed
    THERE = "there"  # the robot is already within the tolerance: nothing to drive
    UNREACHABLE = "unreachable"  # no path on the robot's map (Unreachable reported)


@dataclass(frozen=True)
class _Step:
    kind: str  # "go", "view" (go, unless already close) or "sweep"
    a: float
    b: float


# -- the navigator -----------------------------------------------------------------------
class Navigator:
    """Navigation of robot ``prefix`` in ``model``/``data`` on its own copy of ``grid``.

    Args:
        model: compiled model with the robot attached under ``prefix``.
        data: its data; :meth:`update` reads poses from it and writes the robot's
            wheel ``ctrl``.
        prefix: the robot's name prefix, ``"robot_<k>/"``; ``k`` is its priority
            (lower goes first).
        grid: the prior map (``world.grid()``); the navigator keeps its own marks.
        config: settings.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        prefix: str,
        grid: GridMap,
        config: NavigatorConfig = NavigatorConfig(),
    ) -> None:
        match = re.fullmatch(r"robot_(\d+)/", prefix)
        if match is None:
            raise ValueError(f"Navigator: prefix must look like 'robot_<k>/', got {prefix!r}")
        self.index = int(match.group(1))
        self.model, self.data, self.config = model, data, config
        self.body = model.body(prefix + BASE_BODY).id
        self.actuators = np.array([model.actuator(prefix + a).id for a in WHEEL_ACTUATORS])
        self.sensors = RangeSensors(model, prefix, laser=config.laser, sonar=config.sonar)
        self.follower = PathFollower(config.follower)
        self.avoidance = VectorFieldHistogram(config.avoidance)
        self.prior = grid
        self.marks = np.zeros(grid.shape, dtype=bool)
        self._grid = grid
        self._grid_dirty = False
        self._depth_of: GridMap | None = None
        self._depth_m = np.zeros(grid.shape)
        self._known = grid.clearance <= config.known_tolerance_m
        r = max(int(round(config.mark_radius_m / grid.resolution)), 0)
        self._mark_struct = np.ones((2 * r + 1, 2 * r + 1), dtype=bool)
        # Returns farther than these (m) cannot matter to the avoidance filter before
        # the next scan (the robot moves < 0.1 m in a scan period).
        avoid = config.avoidance
        self._window = avoid.window_m + 0.25
        self._map_reach = max(avoid.map_reach_m + avoid.map_clearance_m, avoid.turn_clearance_m)
        self._map_reach += 0.25
        fan = np.linspace(-0.5, 0.5, config.laser.beams) * config.laser.fov_rad
        self._front_beams = np.flatnonzero(np.abs(fan) <= FRONT_BEAM_RAD)
        self.peers: list[Navigator] = []
        self._steps: deque[_Step] = deque()
        self._job: str | None = None
        self._goal: tuple[float, float] | None = None  # where it drives to stand
        self._target: tuple[float, float] | None = None  # the goal as requested
        self._next_step_pending = False
        self._route = np.zeros((0, 2))
        self._unmapped_laser = np.zeros((0, 2))
        self._unmapped_sonar = np.zeros((0, 2))
        self._unmapped: np.ndarray | None = None  # both stacked, made when first needed
        self._mapped = np.zeros((0, 2))
        self._mapped_sonar = np.zeros((0, 2))
        self._last_t: float | None = None
        self._best = math.inf
        self._best_t = 0.0
        self._next_check = -math.inf
        self._wait_since: float | None = None
        self.evading = False
        self.waiting = False
        self.stuck = False
        self.replans = 0

    # -- team --------------------------------------------------------------------
    def set_peers(self, peers: Iterable[Navigator]) -> None:
        """The other robots' navigators (for priority and for not marking them)."""
        self.peers = [p for p in peers if p is not self]

    # -- state ---------------------------------------------------------------------
    @property
    def pose(self) -> Pose:
        """True pose of ``base_link`` (stands in for localisation)."""
        pos = self.data.xpos[self.body]
        mat = self.data.xmat[self.body]
        return Pose(float(pos[0]), float(pos[1]), math.atan2(mat[3], mat[0]))

    @property
    def position(self) -> np.ndarray:
        """World xy of the rotation centre, m."""
        return self.data.xpos[self.body][:2].copy()

    @property
    def busy(self) -> bool:
        """A task (go_to or coverage) is under way."""
        return self._job is not None

    @property
    def yielding(self) -> bool:
        """Giving way to another robot (waiting, or driving out of its way)."""
        return self.waiting or self.evading

    @property
    def grid(self) -> GridMap:
        """The robot's map: the prior plus its marks."""
        if self._grid_dirty:
            self._grid = self.prior.with_obstacles(self.marks)
            self._grid_dirty = False
        return self._grid

    def remaining_route(self) -> np.ndarray:
        """The rest of the route to the current goal from the robot's place on it,
        ``(n, 2)`` world xy; empty when it is not driving to a goal."""
        if self._goal is None or len(self._route) < 2:
            return np.zeros((0, 2))
        return _rest_of(self._route, self.position)

    # -- tasks ---------------------------------------------------------------------
    def go_to(self, x: float, y: float) -> None:
        """Drive to ``(x, y)`` (m); :class:`Arrived` when there. Replaces any task."""
        self._start_job("go_to", [_Step("go", float(x), float(y))])

    def run_viewpoints(self, plan) -> None:
        """Visit each viewpoint of ``plan`` in turn, turning to its ``heading_start``
        and sweeping by its ``sweep``; :class:`CoverageDone` at the end.

        ``plan`` is a ``CoveragePlan`` (its ``viewpoints``) or a sequence of
        ``Viewpoint`` (``x``, ``y``, ``heading_start``, ``sweep``). Replaces any task.
        """
        viewpoints: Sequence = getattr(plan, "viewpoints", plan)
        steps = []
        for vp in viewpoints:
            steps.append(_Step("view", float(vp.x), float(vp.y)))
            steps.append(_Step("sweep", float(vp.heading_start), float(vp.sweep)))
        self._start_job("coverage", steps)

    def stop(self) -> None:
        """Drop the task; the wheels ramp down to a stop."""
        self._steps.clear()
        self._job = None
        self._goal = self._target = None
        self._route = np.zeros((0, 2))
        self.evading = self.waiting = False
        self._wait_since = None
        self.follower.stop()

    def _start_job(self, job: str, steps: list[_Step]) -> None:
        self.stop()
        self.stuck = False
        self._job = job
        self._steps.extend(steps)
        self._next_step_pending = True

    # -- the control tick ----------------------------------------------------------------
    def update(self, t: float | None = None) -> list[NavEvent]:
        """One control tick at time ``t`` (s, default ``data.time``): sense (when due),
        map, replan, follow, write the wheel ctrl. Returns the events of this tick."""
        t = float(self.data.time if t is None else t)
        dt = 1.0 / self.config.control_hz if self._last_t is None else t - self._last_t
        dt = min(max(dt, 1e-3), 0.2)
        self._last_t = t
        events: list[NavEvent] = []
        pose = self.pose
        new_laser, new_sonar = self.sensors.poll(self.data)
        blocker = self._on_laser(pose) if new_laser else None
        if new_sonar:
            self._on_sonar(pose)
        if self._job is not None and self._next_step_pending:
            self._next_step_pending = False
            self._advance(t, pose, events)
        if blocker is not None and self.follower.mode is Mode.PATH:
            self._replan(t, pose, blocker, events)
        if self._job is not None and self._goal is not None and self.peers:
            self._team(t, pose, events)

        before = self.follower.command  # the last tick's: limits apply once from it
        driving = self._job is not None and not self.waiting
        if self._job is None:
            command = self.follower.limit(0.0, 0.0, dt)
        elif self.waiting:
            command = self.follower.limit(0.0, 0.0, dt)
            self._best_t = t  # waiting for another robot is not being stuck
        else:
            command = self.follower.step(pose, dt, self._steer(pose))
            if self.evading:
                self._best_t = t
                if self.follower.done:  # at the spot: wait there
                    self.evading, self.waiting = False, True
            elif self.follower.done:
                self._advance(t, pose, events)
            else:
                self._check_progress(t, pose, events)
        # Only the follower's turns are guarded: a stop (no task, or waiting) is not.
        tight = command.omega != 0.0 and abs(command.v) <= SPIN_RADIUS_M * abs(command.omega)
        if driving and tight:
            instead = self._guard_turn(pose)
            if instead is not None:  # replaces the follower's command, limited once
                self.follower.command = before
                command = self.follower.limit(*instead, dt)
        self.data.ctrl[self.actuators] = command.wheel_rates()
        return events

    # -- task steps ------------------------------------------------------------------------
    def _advance(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """Start the next step of the job, or finish the job."""
        self._goal = self._target = None
        outcome = PlanOutcome.THERE  # no step left: the last one is done
        while self._steps:
            step = self._steps.popleft()
            if step.kind == "sweep":
                self.follower.sweep(step.a, step.b)
                self._reset_progress(t, pose)
                return
            tolerance = self.config.follower.goal_tolerance_m
            if step.kind == "view" and self._roomy(pose):
                tolerance = self.config.viewpoint_tolerance_m
            outcome = self._plan_to(step.a, step.b, pose, t, events, tolerance)
            if outcome is PlanOutcome.STARTED:
                self._reset_progress(t, pose)
                return
            if self._job == "go_to":
                break
            # Coverage: a viewpoint reached or unreachable is swept from here.
        xy = (pose.x, pose.y)
        if self._job == "go_to":
            if outcome is PlanOutcome.THERE:  # else Unreachable is reported
                events.append(Arrived(self.index, t, xy))
        elif self._job == "coverage":
            events.append(CoverageDone(self.index, t, xy))
        self._job = None

    def _plan_to(
        self, x: float, y: float, pose: Pose, t: float, events, tolerance: float
    ) -> PlanOutcome:
        """Plan and start a path to (x, y) (its stand spot); THERE when the robot is
        already within ``tolerance`` (m), UNREACHABLE (reported) when there is no path."""
        grid = self.grid
        if math.hypot(x - pose.x, y - pose.y) < tolerance:
            return PlanOutcome.THERE
        goal = self._stand_spot(grid, x, y)
        if math.hypot(goal[0] - pose.x, goal[1] - pose.y) < tolerance:
            return PlanOutcome.THERE
        path = self._plan(grid, (pose.x, pose.y), goal)
        if path is None:
            events.append(Unreachable(self.index, t, (pose.x, pose.y), (x, y)))
            return PlanOutcome.UNREACHABLE
        self._goal, self._target = goal, (x, y)
        self._follow(path)
        return PlanOutcome.STARTED

    def _follow(self, path: np.ndarray) -> None:
        """Make ``path`` the route to the goal and follow it."""
        self._route = path
        self.follower.follow(path)
        self.evading = self.waiting = False
        self._wait_since = None

    def _replan(self, t: float, pose: Pose, blocker, events: list[NavEvent]) -> None:
        """A new mark blocks the path: report it and plan again on the marked map."""
        self.replans += 1
        events.append(PathBlocked(self.index, t, (pose.x, pose.y), blocker))
        self._resume(t, pose, events)

    def _resume(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """Plan from here to the current step's goal again and follow that path. The
        stand spot is found again from the goal as requested (not from the last spot,
        which would let it drift). If there is none, a go_to ends; coverage goes on
        with the next step at once (the viewpoint's sweep, from here)."""
        if self._goal is None or self._target is None:
            return
        grid = self.grid
        goal = self._stand_spot(grid, *self._target)
        path = self._plan(grid, (pose.x, pose.y), goal)
        if path is None:
            events.append(Unreachable(self.index, t, (pose.x, pose.y), self._target))
            if self._job == "go_to":
                self.stop()
            else:
                self.follower.stop()
                self._route = np.zeros((0, 2))
                self.evading = self.waiting = False
                self._wait_since = None
                self._advance(t, pose, events)
            return
        self._goal = goal
        self._follow(path)
        self._reset_progress(t, pose)

    # -- planning ------------------------------------------------------------------------
    def _plan(self, grid: GridMap, start, goal) -> np.ndarray | None:
        """Waypoints (K, 2) in world xy from ``start`` to ``goal``, or None."""
        s = self._free_cell(grid, *start)
        g = grid.world_to_cell(*goal)
        if s is None or not grid.contains(*g) or not grid.free[g]:
            return None
        cells = None
        hop = math.hypot(goal[0] - start[0], goal[1] - start[1])
        depth = self._depth(grid)
        if hop < self.config.window_m:
            # A short hop: first a search that stops at a cost a short detour needs
            # (a fraction of the whole map's), or, if the whole map is not prepared
            # (preparing it costs more), a plan on a window round start and goal;
            # then, if that finds nothing, the whole map.
            if is_prepared(grid.free):
                limit = SHORT_HOP_DETOUR * hop + SHORT_HOP_MARGIN_M
                cells = self._cells(grid.free, s, g, depth, limit=limit)
            else:
                cells = self._window_cells(grid, s, g, depth)
        if cells is None:
            cells = self._cells(grid.free, s, g, depth, _FIELDS)
        if cells is None:
            return None
        return _waypoints(grid, cells, start, goal)

    def _window_cells(self, grid: GridMap, s, g, depth: np.ndarray) -> np.ndarray | None:
        """Path cells from ``s`` to ``g`` planned on a window of ``grid``, ``window_m``
        round both, or None."""
        pad = int(math.ceil(self.config.window_m / grid.resolution))
        r0, c0 = max(min(s[0], g[0]) - pad, 0), max(min(s[1], g[1]) - pad, 0)
        r1 = min(max(s[0], g[0]) + pad + 1, grid.shape[0])
        c1 = min(max(s[1], g[1]) + pad + 1, grid.shape[1])
        window = grid.free[r0:r1, c0:c1]
        local = (s[0] - r0, s[1] - c0), (g[0] - r0, g[1] - c0)
        cells = self._cells(window, *local, depth[r0:r1, c0:c1])
        return None if cells is None else cells + [r0, c0]

    def _depth(self, grid: GridMap) -> np.ndarray:
        """Distance (m) from each free cell of ``grid`` to its nearest blocked cell,
        kept until the map changes."""
        if self._depth_of is not grid:
            self._depth_of = grid
            self._depth_m = ndimage.distance_transform_edt(grid.free) * grid.resolution
        return self._depth_m

    def _cells(
        self,
        free: np.ndarray,
        start,
        goal,
        depth: np.ndarray | None = None,
        fields: DistanceFieldCache | None = None,
        limit: float | None = None,
    ) -> np.ndarray | None:
        """Simplified wavefront path (cells) on ``free``, or None; ``depth`` is
        ``free``'s distance to blocked cells (m) if known, ``fields`` a cache to keep
        the distance field in, ``limit`` (m of cost) where the search may stop."""
        cfg = self.config
        res = self.prior.resolution
        try:
            if fields is None:
                dist = distance_field(free, goal, res, cfg.path_clearance, limit=limit)
            else:
                dist = fields.get(free, goal, res, cfg.path_clearance)
            path = extract_path(dist, start)
        except PlanningError:
            return None
        # Shortcuts may cross only cells well inside the free space, or the path's own
        # neighbourhood (so that every step of the path itself stays allowed). Every
        # shortcut lies within the path's bounding box: work on that (plus one cell).
        if depth is None:
            depth = ndimage.distance_transform_edt(free) * res
        r0, c0 = np.maximum(path.min(axis=0) - 1, 0)
        r1, c1 = path.max(axis=0) + 2
        free, depth = free[r0:r1, c0:c1], depth[r0:r1, c0:c1]
        own = np.zeros(free.shape, dtype=bool)
        own[path[:, 0] - r0, path[:, 1] - c0] = True
        allowed = free & ((depth > cfg.simplify_margin_m) | ndimage.binary_dilation(own, _BOX3))
        return simplify_path(path - [r0, c0], allowed) + [r0, c0]

    def _free_cell(self, grid: GridMap, x: float, y: float) -> tuple[int, int] | None:
        """The robot's cell, or the nearest free one within ``stand_search_m``."""
        cell = grid.world_to_cell(x, y)
        if grid.contains(*cell) and grid.free[cell]:
            return cell
        return _nearest(grid, x, y, self.config.stand_search_m, grid.free)

    def _roomy(self, pose: Pose) -> bool:
        """Whether the robot stands where it has room to turn in place."""
        grid = self.grid
        cell = grid.world_to_cell(pose.x, pose.y)
        return grid.contains(*cell) and bool(grid.clearance[cell] >= self.config.stand_clearance_m)

    def _stand_spot(self, grid: GridMap, x: float, y: float) -> tuple[float, float]:
        """(x, y) itself if there is room to turn there, else the nearest cell with
        room within ``stand_search_m`` (else the roomiest free one nearby)."""
        cfg = self.config
        roomy = grid.free & (grid.clearance >= cfg.stand_clearance_m)
        cell = grid.world_to_cell(x, y)
        if grid.contains(*cell) and roomy[cell]:
            return (x, y)
        best = _nearest(grid, x, y, cfg.stand_search_m, roomy)
        if best is None:
            best = _nearest(grid, x, y, cfg.stand_search_m, grid.free, grid.clearance)
        return (x, y) if best is None else grid.cell_to_world(*best)

    # -- sensing and mapping ---------------------------------------------------------------
    def _classify(self, pts: np.ndarray) -> np.ndarray:
        """Per world point (n, 2): is it on the map (near a mapped or marked obstacle,
        or off the grid)?"""
        return self.prior.lookup(self._known, pts[:, 0], pts[:, 1], outside=True)

    def _on_laser(self, pose: Pose):
        """Classify the new scan's hits; mark the new ones; return the xy of a new mark
        that blocks the rest of the path (or None)."""
        cfg = self.config
        scan = self.sensors.laser
        pts = scan.points[scan.hit]
        known = self._classify(pts)
        d = pts - (pose.x, pose.y)
        r2 = np.einsum("ij,ij->i", d, d)
        self._mapped = pts[known & (r2 < self._map_reach**2)]
        unknown = ~known
        self._unmapped_laser = pts[unknown & (r2 < self._window**2)]
        self._unmapped = None
        if not unknown.any():
            return None
        fresh = unknown & (scan.ranges[scan.hit] <= cfg.mark_range_m) & ~self._near_peers(pts)
        if not fresh.any():
            return None
        rows, cols = self.prior.world_to_cell(pts[fresh, 0], pts[fresh, 1])
        # Work on the hits' bounding box, padded by what the two dilations reach.
        pad = self._mark_struct.shape[0] // 2 + 1
        h, w = self.prior.shape
        r0, c0 = max(int(rows.min()) - pad, 0), max(int(cols.min()) - pad, 0)
        win = np.s_[r0 : min(int(rows.max()) + pad + 1, h), c0 : min(int(cols.max()) + pad + 1, w)]
        new = np.zeros(self.marks[win].shape, dtype=bool)
        new[rows - r0, cols - c0] = True
        new = ndimage.binary_dilation(new, self._mark_struct) & ~self.marks[win]
        if not new.any():
            return None
        self.marks[win] |= new
        self._known[win] |= ndimage.binary_dilation(new)
        self._grid_dirty = True
        return self._blocking(pose, np.argwhere(new) + (r0, c0))

    def _on_sonar(self, pose: Pose) -> None:
        scan = self.sensors.sonar
        pts = scan.points[scan.hit]
        known = self._classify(pts)
        self._unmapped_sonar = _nearby(pts[~known], pose, self._window)
        self._unmapped = None
        self._mapped_sonar = _nearby(pts[known], pose, self._map_reach)

    def _near_peers(self, pts: np.ndarray) -> np.ndarray:
        near = np.zeros(len(pts), dtype=bool)
        for peer in self.peers:
            d = pts - peer.position
            near |= np.einsum("ij,ij->i", d, d) < self.config.peer_exclusion_m**2
        return near

    def _blocking(self, pose: Pose, new_cells: np.ndarray):
        """World xy of a newly marked cell whose C-space disc meets the rest of the
        path, else None."""
        if self.follower.mode is not Mode.PATH:
            return None
        samples = _densify(self.follower.remaining_points(pose), 0.5 * self.prior.resolution)
        x, y = self.prior.cell_to_world(new_cells[:, 0], new_cells[:, 1])
        marks = np.stack([np.atleast_1d(x), np.atleast_1d(y)], axis=1)
        d2 = ((samples[:, None, :] - marks[None, :, :]) ** 2).sum(axis=2)
        hit = d2 <= self.prior.inflation_radius**2
        if not hit.any():
            return None
        k = int(np.argwhere(hit)[0][1])
        return (float(marks[k, 0]), float(marks[k, 1]))

    # -- avoidance ---------------------------------------------------------------------------
    def _unmapped_returns(self) -> np.ndarray:
        """The latest laser and sonar returns off the map near the robot, ``(n, 2)``."""
        if self._unmapped is None:
            self._unmapped = np.vstack([self._unmapped_laser, self._unmapped_sonar])
        return self._unmapped

    def _steer(self, pose: Pose):
        """The avoidance filter for this tick, over the latest returns near the robot."""
        unmapped = self._unmapped_returns()
        if len(unmapped) == 0 and len(self._mapped) == 0:
            return None
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        rot = np.array([[c, s], [-s, c]])
        origin = np.array([pose.x, pose.y])
        local_unmapped = (unmapped - origin) @ rot.T
        local_mapped = (self._mapped - origin) @ rot.T

        def steer(bearing: float) -> Steering:
            return self.avoidance.steer(bearing, local_unmapped, local_mapped)

        return steer

    def _guard_turn(self, pose: Pose) -> tuple[float, float] | None:
        """A turn in place (or about as tight, ``SPIN_RADIUS_M``) sweeps the
        circumscribed radius. With another robot (an unmapped return) that close, hold
        still until it has moved; with a mapped one that close (after an avoidance
        detour, or a corner cut), first creep straight away from it.

        Returns None when the turn may go on, else the twist ``(v, omega)`` (m/s,
        rad/s) wanted instead, before the acceleration limits.
        """
        here = np.array([pose.x, pose.y])
        if not self.avoidance.can_turn(self._unmapped_returns() - here):
            return 0.0, 0.0
        mapped = np.vstack([self._mapped, self._mapped_sonar, self._walls_near(here)])
        if self.avoidance.can_turn(mapped - here):
            return None
        d = mapped - here
        nearest = d[int(np.argmin(np.einsum("ij,ij->i", d, d)))]
        in_front = math.cos(math.atan2(nearest[1], nearest[0]) - pose.yaw) > 0.0
        speed = self.config.creep_speed_mps
        if in_front and self._clear(self.sensors.sonar, REAR_SONARS):
            return -speed, 0.0
        if not in_front and self._clear(self.sensors.laser, self._front_beams):
            return speed, 0.0
        return 0.0, 0.0

    def _walls_near(self, here: np.ndarray) -> np.ndarray:
        """World xy (n, 2) of the map's obstacle cells within the turn clearance of
        ``here`` (plus half a cell: a cell's centre lies up to that far inside the
        obstacle): the corner of a door jamb that neither laser nor sonar ray hits."""
        grid = self.prior  # its obstacles plus the marks are the robot's map
        reach = self.config.avoidance.turn_clearance_m + 0.5 * grid.resolution
        n = int(math.ceil(reach / grid.resolution))
        r, c = grid.world_to_cell(float(here[0]), float(here[1]))
        win = np.s_[max(r - n, 0) : r + n + 1, max(c - n, 0) : c + n + 1]
        r0, c0 = win[0].start, win[1].start
        rows, cols = np.nonzero(grid.occupied[win] | self.marks[win])
        if rows.size == 0:
            return np.zeros((0, 2))
        x, y = grid.cell_to_world(rows + r0, cols + c0)
        pts = np.column_stack([x, y])
        # Each cell as its point nearest to ``here`` (its centre moved half a cell in).
        pts -= np.clip(pts - here, -0.5 * grid.resolution, 0.5 * grid.resolution)
        d = pts - here
        return pts[np.einsum("ij,ij->i", d, d) < self.config.avoidance.turn_clearance_m**2]

    def _clear(self, scan, beams) -> bool:
        """Whether the given beams of ``scan`` all read more than ``rear_gap_m``."""
        return scan is not None and bool(np.all(scan.ranges[beams] > self.config.rear_gap_m))

    # -- other robots ------------------------------------------------------------------------
    def _team(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """Every ``local_replan_s`` while driving to a goal with other robots near:
        check the route against them (see the module doc) and go round, wait or get
        out of the way."""
        cfg = self.config
        if t < self._next_check or self.follower.mode not in (Mode.PATH, Mode.IDLE):
            return
        self._next_check = t + cfg.local_replan_s
        here = np.array([pose.x, pose.y])
        near = [p for p in self.peers if math.hypot(*(p.position - here).tolist()) < cfg.interact_m]
        if not near:
            if self.yielding:
                self._resume(t, pose, events)
            return
        if self.yielding and self._wait_since is None:
            self._wait_since = t
        if self._wait_since is not None and t - self._wait_since > cfg.wait_timeout_s:
            events.append(Stuck(self.index, t, (pose.x, pose.y)))
            self.stop()
            self.stuck = True
            return
        if self.evading:
            return  # on the way to the spot
        routes = [p.remaining_route() for p in near if p.index < self.index and p.busy]
        discs = [p.position for p in near]
        # A robot that goes first counts this one as blocking its route within the
        # disc radius: get out of its way from as far, or both may wait for each other.
        reach = max(cfg.band_radius_m, cfg.peer_radius_m) + self.prior.inflation_radius
        if any(len(r) and _distance_to(r, here) < reach for r in routes):
            # In the way of a robot that goes first: get out of it, or wait.
            if not self._evade(routes, discs, pose):
                self._hold()
            return
        half = cfg.interact_m + 1.0
        rest = _rest_of(self._route, here)
        samples = _densify(rest, self.prior.resolution)
        inside = np.all(np.abs(samples - here) < half - 0.5, axis=1)
        last_in = len(samples) if inside.all() else int(np.argmin(inside))
        ok = self._clear_of_team(samples[:last_in], discs, routes)
        if ok.all():
            if self.waiting:  # the way is free again: on along the route
                self._follow(np.vstack([here[None, :], rest[1:]]))
            return
        # Go round: plan on a window (the other robots drawn in) to the last route
        # point in it, if that is free.
        target = last_in - 1
        path = None
        if ok[target]:
            local = _Window(self.grid, here, half)
            local.add_discs(discs, cfg.peer_radius_m)
            local.add_bands(routes, cfg.band_radius_m)
            path = local.plan(self, here, samples[target])
        if path is None:
            self._hold()
            return
        self._follow(np.vstack([path, _rest_of(rest, samples[target])[1:]]))
        self._reset_progress(t, pose)

    def _clear_of_team(self, pts: np.ndarray, discs, routes) -> np.ndarray:
        """Per route point (n, 2): free on the map and, with the C-space inflation,
        clear of every robot disc (``peer_radius_m``) and every band round a
        higher-priority route (``band_radius_m``)."""
        cfg, grid = self.config, self.grid
        if len(pts) == 0:
            return np.zeros(0, dtype=bool)
        ok = grid.lookup(grid.free, pts[:, 0], pts[:, 1], outside=False)
        inflation = grid.inflation_radius
        for centre in discs:
            d = pts - centre
            ok &= np.einsum("ij,ij->i", d, d) > (cfg.peer_radius_m + inflation) ** 2
        reach = cfg.band_radius_m + inflation
        reach2 = reach**2
        lo, hi = pts.min(axis=0) - reach, pts.max(axis=0) + reach
        for route in routes:
            band = _densify(route, grid.resolution)
            band = band[np.all((band >= lo) & (band <= hi), axis=1)]  # near the points only
            if len(band) and ok.any():
                d2 = ((pts[:, None, :] - band[None, :, :]) ** 2).sum(axis=2)
                ok &= d2.min(axis=1) > reach2
        return ok

    def _hold(self) -> None:
        """Stop and wait where the robot is (the route is kept)."""
        if not self.waiting:
            self.waiting = True
            self.follower.stop()

    def _evade(self, routes, positions, pose: Pose) -> bool:
        """Drive to the nearest spot (by path length on a window round the robot, the
        other robots in it as discs) that has room to turn and keeps ``evade_gap_m``
        off the higher-priority ``routes`` and all robots; False if there is none
        within ``evade_radius_m``."""
        cfg = self.config
        if self.evading:
            return True  # on the way already
        here = np.array([pose.x, pose.y])
        base = _Window(self.grid, here, cfg.evade_radius_m)
        base.add_discs(positions, cfg.peer_radius_m)
        free = base.map.free
        start = base.cell(pose.x, pose.y)
        if start is not None and not free[start]:
            start = _nearest(base.map, pose.x, pose.y, cfg.stand_search_m, free)
        if start is None:
            return False
        reach = distance_field(free, start, self.prior.resolution)
        ok = np.isfinite(reach) & (base.map.clearance >= cfg.stand_clearance_m)
        keep_off = [np.asarray(positions).reshape(-1, 2)]
        keep_off += [_densify(r, self.prior.resolution) for r in routes if len(r)]
        ok &= base.far_from(np.vstack(keep_off), cfg.evade_gap_m)
        if not ok.any():
            return False
        spot = np.unravel_index(int(np.argmin(np.where(ok, reach, np.inf))), ok.shape)
        cells = simplify_path(extract_path(reach, spot)[::-1], free)
        path = _waypoints(base.map, cells, (pose.x, pose.y), base.map.cell_to_world(*spot))
        self.follower.follow(path)
        self.evading, self.waiting = True, False
        return True

    # -- progress ---------------------------------------------------------------------------
    def _reset_progress(self, t: float, pose: Pose) -> None:
        self._best = self.follower.remaining(pose)
        self._best_t = t

    def _check_progress(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        cfg = self.config
        left = self.follower.remaining(pose)
        need = cfg.stuck_progress_m if self.follower.mode is Mode.PATH else cfg.stuck_progress_rad
        if left <= self._best - need:
            self._best, self._best_t = left, t
        elif t - self._best_t >= cfg.stuck_time_s:
            events.append(Stuck(self.index, t, (pose.x, pose.y)))
            self.stop()
            self.stuck = True


class _Window:
    """A square window of a map, centred on a point, with other robots added as
    obstacles: a small ``GridMap`` (same resolution and inflation) for local plans."""

    def __init__(self, grid: GridMap, centre: np.ndarray, half_m: float) -> None:
        n = int(math.ceil(half_m / grid.resolution))
        r, c = grid.world_to_cell(float(centre[0]), float(centre[1]))
        self.r0, self.c0 = max(r - n, 0), max(c - n, 0)
        self.r1, self.c1 = min(r + n + 1, grid.shape[0]), min(c + n + 1, grid.shape[1])
        self.occupied = grid.occupied[self.r0 : self.r1, self.c0 : self.c1].copy()
        self.grid = grid
        x0, y0 = grid.cell_to_world(self.r0, self.c0)
        self.origin = (x0 - 0.5 * grid.resolution, y0 - 0.5 * grid.resolution)
        self._map: GridMap | None = None

    @property
    def map(self) -> GridMap:
        if self._map is None:
            g = self.grid
            self._map = GridMap(self.origin, g.resolution, self.occupied, g.inflation_radius)
        return self._map

    def _centres(self) -> tuple[np.ndarray, np.ndarray]:
        """World x of the window's columns and y of its rows (cell centres), m."""
        return cell_centres(self.occupied.shape, self.origin, self.grid.resolution)

    def add_discs(self, centres, radius: float) -> None:
        xs, ys = self._centres()
        for px, py in centres:
            self.occupied |= (xs[None, :] - px) ** 2 + (ys[:, None] - py) ** 2 <= radius**2
        self._map = None

    def add_bands(self, routes, radius: float) -> None:
        pts = [_densify(r, self.grid.resolution) for r in routes if len(r)]
        if pts:
            self.occupied |= ~self.far_from(np.vstack(pts), radius)
            self._map = None

    def far_from(self, pts: np.ndarray, radius: float) -> np.ndarray:
        """Per window cell: is it farther than ``radius`` (m) from every point (world
        xy, snapped to cell centres)?"""
        res = self.grid.resolution
        cols = np.floor((pts[:, 0] - self.origin[0]) / res).astype(int)
        rows = np.floor((pts[:, 1] - self.origin[1]) / res).astype(int)
        h, w = self.occupied.shape
        inside = (rows >= 0) & (cols >= 0) & (rows < h) & (cols < w)
        if not inside.any():
            return np.ones((h, w), dtype=bool)
        seeds = np.ones((h, w), dtype=bool)
        seeds[rows[inside], cols[inside]] = False
        return ndimage.distance_transform_edt(seeds) * res > radius

    def cell(self, x: float, y: float) -> tuple[int, int] | None:
        cell = self.map.world_to_cell(x, y)
        return cell if self.map.contains(*cell) else None

    def plan(self, nav: Navigator, start: np.ndarray, goal: np.ndarray) -> np.ndarray | None:
        """Waypoints from ``start`` to ``goal`` on the window's free space, or None."""
        free = self.map.free
        s = self.cell(float(start[0]), float(start[1]))
        g = self.cell(float(goal[0]), float(goal[1]))
        if s is None or g is None or not free[g]:
            return None
        if not free[s]:
            s = _nearest(self.map, float(start[0]), float(start[1]), 0.3, free)
            if s is None:
                return None
        cells = nav._cells(free, s, g)
        if cells is None:
            return None
        return _waypoints(self.map, cells, tuple(start), tuple(goal))


def link(navigators: Sequence[Navigator]) -> None:
    """Make every navigator a peer of the others (one team)."""
    for nav in navigators:
        nav.set_peers(navigators)


def _waypoints(grid: GridMap, cells: np.ndarray, start, goal) -> np.ndarray:
    """World waypoints of a cell path, starting exactly at ``start``, ending at ``goal``."""
    x, y = grid.cell_to_world(cells[:, 0], cells[:, 1])
    points = np.stack([np.atleast_1d(x), np.atleast_1d(y)], axis=1)
    if len(points) < 2:
        return np.array([start, goal], dtype=float)
    points[0], points[-1] = start, goal
    return points


def _nearest(grid: GridMap, x: float, y: float, radius: float, ok: np.ndarray, score=None):
    """Nearest cell of ``ok`` within ``radius`` m of (x, y) (or, given ``score``, the
    one with the highest score), as (row, col); None if there is none."""
    r, c = grid.world_to_cell(x, y)
    n = int(math.ceil(radius / grid.resolution))
    r0, c0 = max(r - n, 0), max(c - n, 0)
    rows, cols = np.nonzero(ok[r0 : r + n + 1, c0 : c + n + 1])
    if rows.size == 0:
        return None
    rows, cols = rows + r0, cols + c0
    d = np.hypot(rows - r, cols - c)
    inside = d <= n
    if not inside.any():
        return None
    rows, cols, d = rows[inside], cols[inside], d[inside]
    k = int(np.argmax(score[rows, cols]) if score is not None else np.argmin(d))
    return int(rows[k]), int(cols[k])


def _distance_to(polyline: np.ndarray, point: np.ndarray) -> float:
    """Distance from ``point`` to the polyline (n, 2), m."""
    if len(polyline) == 1:
        return float(np.hypot(*(polyline[0] - point)))
    return float(np.hypot(*(_rest_of(polyline, point)[0] - point)))


def _nearby(pts: np.ndarray, pose: Pose, radius: float) -> np.ndarray:
    d = pts - [pose.x, pose.y]
    return pts[np.einsum("ij,ij->i", d, d) < radius * radius]


def _rest_of(route: np.ndarray, here: np.ndarray) -> np.ndarray:
    """The polyline ``route`` from the point nearest to ``here`` on."""
    if len(route) < 2:
        return route.reshape(-1, 2)
    a, b = route[:-1], route[1:]
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", here - a, ab) / np.where(length2 > 0, length2, 1), 0, 1)
    closest = a + t[:, None] * ab
    k = int(np.argmin(np.einsum("ij,ij->i", closest - here, closest - here)))
    return np.vstack([closest[k], route[k + 1 :]])


def _densify(points: np.ndarray, step: float) -> np.ndarray:
    """Points along the polyline ``points`` (n, 2) at most ``step`` m apart."""
    if len(points) < 2:
        return points.reshape(-1, 2)
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        n = max(int(math.ceil(math.hypot(*(b - a)) / step)), 1)
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)
