"""One robot's navigation: tasks (travel, coverage viewpoints, sweeps) over its parts.

The paper's robots ran Player's wavefront global planner with VFH local avoidance;
:class:`Navigator` is that stack for one simulated P3-DX, composed (as Nav2 composes
its servers) from small parts, each in its own module:

- **its own map** (:class:`~mjsearch.robot.own_map.OwnMap`): the world's prior map
  (``world.grid()``) plus the laser hits it has marked, at the laser's rate;
- **route planning** (:class:`~mjsearch.robot.route_planner.RoutePlanner`): wavefront
  paths on that map, short hops first on a bounded search or a window, goals moved to
  a spot with room to turn; whole-map distance fields live in a cache passed in
  (``fields``: an episode gives its robots one per run; by default one shared by
  every navigator of the process);
- **following** (:class:`~mjsearch.robot.guarded_follower.GuardedFollower`): pure
  pursuit through the avoidance filter, with the turn guard;
- **team rules** (:class:`~mjsearch.robot.team_rules.TeamRules`): priority between
  robots (lower index first), going round, waiting and stepping aside;
- **stuck detection** (:class:`~mjsearch.robot.progress_watch.ProgressWatch`).

The navigator sequences them. When a new mark blocks the rest of the path (its C-space
disc meets it), the robot replans on its map and reports :class:`PathBlocked`; a replan
moves the goal as requested again, never the spot it was moved to. A robot that makes
no progress, or waits for others too long, stops and reports :class:`Stuck`.

The navigator drives a *body*: in MuJoCo a :class:`~mjsearch.robot.mujoco_body.MujocoBody`
(the true pose of ``base_link``, which stands in for a localiser, as the paper assumes
localised robots; the laser and sonars by ray casting; the wheel actuators), on the
planar simulator a kinematic one (:func:`on_body`).

Rates: call :meth:`Navigator.update` at the control rate (``control_hz``, 20 Hz); the
laser (10 Hz) and sonars (5 Hz) are sampled inside it at their own rates. Nothing runs at
the physics rate. Units: metres, seconds, radians.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from mjsearch.planning.grid import GridMap
from mjsearch.planning.wavefront import DistanceFieldCache
from mjsearch.robot.follower import Mode, Pose
from mjsearch.robot.guarded_follower import (
    FRONT_BEAM_RAD,
    REAR_SONARS,
    SPIN_RADIUS_M,
    GuardedFollower,
)
from mjsearch.robot.mujoco_body import MujocoBody
from mjsearch.robot.nav_config import DEFAULT_CONFIG, NavigatorConfig
from mjsearch.robot.nav_events import (
    Arrived,
    CoverageDone,
    NavEvent,
    PathBlocked,
    Stuck,
    Unreachable,
)
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.polyline import rest_of
from mjsearch.robot.progress_watch import ProgressWatch
from mjsearch.robot.route_planner import (
    SHARED_FIELDS,
    SHORT_HOP_DETOUR,
    SHORT_HOP_MARGIN_M,
    RoutePlanner,
)
from mjsearch.robot.task import Task
from mjsearch.robot.team_rules import Move, TeamRules

__all__ = [
    "FRONT_BEAM_RAD",
    "REAR_SONARS",
    "SHARED_FIELDS",
    "SHORT_HOP_DETOUR",
    "SHORT_HOP_MARGIN_M",
    "SPIN_RADIUS_M",
    "Arrived",
    "CoverageDone",
    "NavEvent",
    "Navigator",
    "NavigatorConfig",
    "PathBlocked",
    "PlanOutcome",
    "Stuck",
    "Unreachable",
    "link",
    "on_body",
]


class PlanOutcome(enum.Enum):
    """What :meth:`Navigator._plan_to` did with a goal."""

    STARTED = "started"  # a path to it is being followed
    THERE = "there"  # the robot is already within the tolerance: nothing to drive
    UNREACHABLE = "unreachable"  # no path on the robot's map (Unreachable reported)


class Navigator:
    """Navigation of robot ``prefix`` in ``model``/``data`` on its own copy of ``grid``
    (another body: :func:`on_body`).

    Args:
        model, data: the compiled model with the robot attached under ``prefix``, and
            its data (:meth:`update` reads poses from it and writes the wheel ``ctrl``).
        prefix: the robot's name prefix, ``"robot_<k>/"``; ``k`` is its priority
            (lower goes first).
        grid: the prior map (``world.grid()``); the navigator keeps its own marks.
        config: settings.
        fields: where whole-map distance fields are kept (default: the cache shared by
            every navigator not given one).
    """

    def __init__(
        self,
        model,
        data,
        prefix: str,
        grid: GridMap,
        config: NavigatorConfig = DEFAULT_CONFIG,
        fields: DistanceFieldCache = SHARED_FIELDS,
    ) -> None:
        body = MujocoBody(model, data, prefix, config.laser, config.sonar)
        self._setup(body, grid, config, fields, GuardedFollower(OwnMap(grid, config), config))
        self.model, self.data = model, data
        self.body, self.actuators = body.body, body.actuators

    def _setup(self, body, grid: GridMap, config: NavigatorConfig, fields, following) -> None:
        self.index, self.config = body.index, config
        self.robot, self.sensors = body, body.sensors
        self.own_map = following.own_map
        self.prior, self.marks = grid, self.own_map.marks  # the marks are edited in place
        self.planner = RoutePlanner(grid.resolution, config, fields)
        self.following = following
        self.follower = self.following.follower
        self.avoidance = self.following.avoidance
        self.team = TeamRules(self.index, self.own_map, self.planner, config)
        self.peers: list[Navigator] = []
        self.progress = ProgressWatch(config)
        self._task: Task | None = None
        self._goal: tuple[float, float] | None = None  # where it drives to stand
        self._target: tuple[float, float] | None = None  # the goal as requested
        self._next_step_pending = False
        self._route = np.zeros((0, 2))
        self._last_t: float | None = None
        self.stuck, self.replans = False, 0

    # -- team --------------------------------------------------------------------
    def set_peers(self, peers: Iterable[Navigator]) -> None:
        """The other robots' navigators (for priority and for not marking them)."""
        self.peers = self.team.peers = [p for p in peers if p is not self]

    # -- state ---------------------------------------------------------------------
    @property
    def pose(self) -> Pose:
        """The body's pose (the true pose: it stands in for localisation)."""
        return self.robot.pose

    @property
    def position(self) -> np.ndarray:
        """World xy of the rotation centre, m."""
        return self.robot.position

    @property
    def busy(self) -> bool:
        """A task (go_to or coverage) is under way."""
        return self._task is not None

    @property
    def waiting(self) -> bool:
        """Standing still for other robots."""
        return self.team.waiting

    @property
    def evading(self) -> bool:
        """Driving out of a higher-priority robot's way."""
        return self.team.evading

    @property
    def yielding(self) -> bool:
        """Giving way to another robot (waiting, or driving out of its way)."""
        return self.team.yielding

    @property
    def grid(self) -> GridMap:
        """The robot's map: the prior plus its marks."""
        return self.own_map.grid

    def remaining_route(self) -> np.ndarray:
        """The rest of the route to the current goal from the robot's place on it,
        ``(n, 2)`` world xy; empty when it is not driving to a goal."""
        if self._goal is None or len(self._route) < 2:
            return np.zeros((0, 2))
        return rest_of(self._route, self.position)

    # -- tasks ---------------------------------------------------------------------
    def go_to(self, x: float, y: float) -> None:
        """Drive to ``(x, y)`` (m); :class:`Arrived` when there. Replaces any task."""
        self._start(Task.go_to(x, y))

    def run_viewpoints(self, plan) -> None:
        """Visit each viewpoint of ``plan`` in turn, turning to its ``heading_start``
        and sweeping by its ``sweep``; :class:`CoverageDone` at the end.

        ``plan`` is a ``CoveragePlan`` (its ``viewpoints``) or a sequence of
        ``Viewpoint`` (``x``, ``y``, ``heading_start``, ``sweep``). Replaces any task.
        """
        self._start(Task.coverage(plan))

    def stop(self) -> None:
        """Drop the task; the wheels ramp down to a stop."""
        self._task = None
        self._goal = self._target = None
        self._drop_route()

    def _start(self, task: Task) -> None:
        self.stop()
        self.stuck = False
        self._task = task
        self._next_step_pending = True

    def _drop_route(self) -> None:
        """Stop following the route (and giving way); the wheels ramp down."""
        self._route = np.zeros((0, 2))
        self.team.clear()
        self.follower.stop()

    # -- the control tick ----------------------------------------------------------------
    def update(self, t: float | None = None) -> list[NavEvent]:
        """One control tick at time ``t`` (s, default ``data.time``): sense (when due),
        map, replan, follow, drive the body. Returns the events of this tick."""
        t = self.robot.time if t is None else float(t)
        dt = 1.0 / self.config.control_hz if self._last_t is None else t - self._last_t
        dt = min(max(dt, 1e-3), 0.2)
        self._last_t = t
        events: list[NavEvent] = []
        pose = self.pose
        new_laser, new_sonar = self.robot.poll()
        blocker = self._on_laser(pose) if new_laser else None
        if new_sonar:
            self.following.see_sonar(self.sensors.sonar, pose)
        if self._task is not None and self._next_step_pending:
            self._next_step_pending = False
            self._advance(t, pose, events)
        if blocker is not None and self.follower.mode is Mode.PATH:
            self._replan(t, pose, blocker, events)
        if self._task is not None and self._goal is not None and self.peers:
            self._team(t, pose, events)

        before = self.follower.command  # the last tick's: limits apply once from it
        driving = self._task is not None and not self.waiting
        if not driving:
            command = self.following.rest(dt)
            if self._task is not None:  # waiting for another robot is not being stuck
                self.progress.pause(t)
        else:
            command = self.following.drive(pose, dt)
            if self.evading:
                self.progress.pause(t)
                if self.follower.done:
                    self.team.reach_spot()
            elif self.follower.done:
                self._advance(t, pose, events)
            elif self.progress.stalled(t, self.follower.remaining(pose), self._on_path()):
                self._give_up(t, pose, events)
            # Only the follower's turns are guarded: a stop (no task, or waiting) is not.
            command = self.following.guard(before, command, pose, dt)
        self.robot.drive(command)
        return events

    def _on_path(self) -> bool:
        return self.follower.mode is Mode.PATH

    # -- task steps ------------------------------------------------------------------------
    def _advance(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """Start the next step of the job, or finish the job."""
        self._goal = self._target = None
        outcome = PlanOutcome.THERE  # no step left: the last one is done
        while self._task.steps:
            step = self._task.steps.popleft()
            if step.kind == "sweep":
                self.follower.sweep(step.a, step.b)
                self._reset_progress(t, pose)
                return
            tolerance = self.config.follower.goal_tolerance_m
            if step.kind == "view" and self.planner.roomy(self.grid, pose.x, pose.y):
                tolerance = self.config.viewpoint_tolerance_m
            outcome = self._plan_to(step.a, step.b, pose, t, events, tolerance)
            if outcome is PlanOutcome.STARTED:
                self._reset_progress(t, pose)
                return
            if self._task.job == "go_to":
                break
            # Coverage: a viewpoint reached or unreachable is swept from here.
        xy = (pose.x, pose.y)
        if self._task.job == "go_to":
            if outcome is PlanOutcome.THERE:  # else Unreachable is reported
                events.append(Arrived(self.index, t, xy))
        elif self._task.job == "coverage":
            events.append(CoverageDone(self.index, t, xy))
        self._task = None

    def _plan_to(
        self, x: float, y: float, pose: Pose, t: float, events, tolerance: float
    ) -> PlanOutcome:
        """Plan and start a path to (x, y) (its stand spot); THERE when the robot is
        already within ``tolerance`` (m), UNREACHABLE (reported) when there is no path."""
        grid = self.grid
        if math.hypot(x - pose.x, y - pose.y) < tolerance:
            return PlanOutcome.THERE
        goal = self.planner.stand_spot(grid, x, y)
        if math.hypot(goal[0] - pose.x, goal[1] - pose.y) < tolerance:
            return PlanOutcome.THERE
        path = self.planner.plan(grid, (pose.x, pose.y), goal)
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
        self.team.clear()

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
        goal = self.planner.stand_spot(grid, *self._target)
        path = self.planner.plan(grid, (pose.x, pose.y), goal)
        if path is None:
            events.append(Unreachable(self.index, t, (pose.x, pose.y), self._target))
            if self._task.job == "go_to":
                self.stop()
            else:
                self._drop_route()
                self._advance(t, pose, events)
            return
        self._goal = goal
        self._follow(path)
        self._reset_progress(t, pose)

    def _reset_progress(self, t: float, pose: Pose) -> None:
        self.progress.reset(t, self.follower.remaining(pose))

    def _give_up(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """Report :class:`Stuck`, stop and drop the task."""
        events.append(Stuck(self.index, t, (pose.x, pose.y)))
        self.stop()
        self.stuck = True

    # -- sensing -----------------------------------------------------------------------
    def _on_laser(self, pose: Pose) -> tuple[float, float] | None:
        """Take in the new scan: keep its hits near the robot, mark the new ones; the xy
        of a new mark that blocks the rest of the path (or None)."""
        scan = self.sensors.laser
        known = self.following.see_laser(scan, pose)
        pts, peers = scan.points[scan.hit], [p.position for p in self.peers]
        new = self.own_map.mark_hits(pts, scan.ranges[scan.hit], known, peers)
        if len(new) == 0 or not self._on_path():
            return None
        return self.own_map.blocking(new, self.follower.remaining_points(pose))

    # -- other robots ------------------------------------------------------------------
    def _team(self, t: float, pose: Pose, events: list[NavEvent]) -> None:
        """While driving to a goal (or waiting): apply the team rules' move, if any."""
        if self.follower.mode not in (Mode.PATH, Mode.IDLE):
            return
        move = self.team.check(t, np.array([pose.x, pose.y]), self._route)
        if move is None:
            return
        if move.move is Move.RESUME:
            self._resume(t, pose, events)
        elif move.move is Move.GIVE_UP:
            self._give_up(t, pose, events)
        elif move.move is Move.HOLD:
            if self.team.start_waiting():
                self.follower.stop()
        elif move.move is Move.EVADE:
            self.follower.follow(move.path)
            self.team.start_evading()
        else:
            self._follow(move.path)
            if move.move is Move.GO_ROUND:
                self._reset_progress(t, pose)


def on_body(
    body: Any,
    grid: GridMap,
    config: NavigatorConfig,
    fields: DistanceFieldCache,
    following: Any,
) -> Navigator:
    """A navigator that drives ``body`` (``index``, ``time``, ``pose``, ``position``,
    ``sensors`` with the latest ``laser``/``sonar`` scans, ``poll()``, ``drive(command)``)
    through ``following`` (a ``GuardedFollower``'s methods, on ``following.own_map``),
    instead of a robot of a MuJoCo model."""
    navigator = Navigator.__new__(Navigator)
    navigator._setup(body, grid, config, fields, following)
    return navigator


def link(navigators: Sequence[Navigator]) -> None:
    """Make every navigator a peer of the others (one team)."""
    for nav in navigators:
        nav.set_peers(navigators)
