"""The coordinator's decisions as navigation tasks, the navigators' reports as events.

Both robot-level simulators (the MuJoCo episode and the planar one) drive their robots
through this: a decision becomes a trip to the region's entry, arriving there is
``ENTERED`` and starts the coverage plan's viewpoints, the plan's end is ``COVERED``; a
replan is ``PATH_BLOCKED``; a robot stuck ``MAX_STUCK`` times in a row, or one whose
``failures`` time has come, is ``ROBOT_FAILED``. A coverage viewpoint the robot cannot
reach (an unknown obstacle on it) is not being stuck: its navigator sweeps from where it
stands and goes on with the next one. A team with nothing left that it can reach ends the
search ``stalled``. Units: seconds.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from mjsearch.planning.strategies import make_strategy
from mjsearch.robot import navigator as nav
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import Coordinator, Event, EventKind, RobotState
from mjsearch.sim.heterogeneous import planner_tables
from mjsearch.sim.search_world import SearchWorld

MAX_STUCK = 3
"""Consecutive stuck reports after which a robot is declared failed."""


class TaskPhase(enum.Enum):
    """Where a robot is in its task: waiting for a decision, travelling to its region's
    entry, or covering the region."""

    IDLE = "idle"
    TRAVEL = "travel"
    COVER = "cover"


@dataclass
class RobotTask:
    """What robot ``k``'s navigator has been asked to do."""

    region: int | None = None
    phase: TaskPhase = TaskPhase.IDLE
    stuck: int = 0


def make_coordinator(
    config: RunConfig,
    search: SearchWorld,
    n_targets: int,
    rng: np.random.Generator,
    speed_scale: np.ndarray | None,
) -> Coordinator:
    """The coordinator of a robot-level run of ``config``: its strategy, the world's
    prior and region tables (per robot, ``(N, J)`` and ``(N, J, J)``, when
    ``speed_scale`` is given), the run's generator and time limit, the map update."""
    tables = search.tables
    cover, inter = planner_tables(tables.cover, tables.inter, speed_scale)
    return Coordinator(
        strategy=make_strategy(config.strategy),
        prior=search.world.priors,
        cover=cover,
        inter=inter,
        n_robots=config.robots,
        n_targets=n_targets,
        rng=rng,
        time_limit=config.max_time_s,
        map_update=config.map_update,
        detection_prob=config.detection_prob,
    )


def make_team(
    config: RunConfig,
    search: SearchWorld,
    n_targets: int,
    rng: np.random.Generator,
    speed_scale: np.ndarray | None,
    navigators: Sequence,
    travel: Callable,
    clock: Callable[[], float],
    halt: Callable[[int], None],
) -> tuple[Coordinator, TeamTasks]:
    """The coordinator of a robot-level run (``make_coordinator``) and the team's
    tasks between it and ``navigators`` (``TeamTasks``; ``config.failures`` due)."""
    coordinator = make_coordinator(config, search, n_targets, rng, speed_scale)
    tasks = TeamTasks(coordinator, navigators, search, travel, clock, config.failures, halt)
    return coordinator, tasks


class TeamTasks:
    """The team's tasks between ``coordinator`` and ``navigators``.

    Args:
        coordinator: the search logic (decisions, map updates).
        navigators: one per robot (``go_to``, ``run_viewpoints``, ``stop``, ``busy``).
        search: the world's tables (entries and coverage plans).
        travel: ``t_n^i`` of the team now (``TeamTravel``).
        clock: the sim time now, s.
        failures: ``(robot, time_s)``: robots that fail at those times.
        halt: stops robot ``k``'s wheels at once (it failed).
    """

    def __init__(
        self,
        coordinator: Coordinator,
        navigators: Sequence,
        search: SearchWorld,
        travel: Callable,
        clock: Callable[[], float],
        failures: Sequence[tuple[int, float]] = (),
        halt: Callable[[int], None] = lambda k: None,
    ) -> None:
        self.coordinator = coordinator
        self.navigators = navigators
        self.plans = search.tables.plans
        self.travel = travel
        self.clock = clock
        self.halt = halt
        self.tasks = [RobotTask() for _ in navigators]
        self.due_failures = list(failures)  # (robot, time_s), not yet applied

    def event(self, kind: EventKind, robot: int | None = None, **kw) -> None:
        """Tell the coordinator ``kind`` now; turn its decisions into tasks. When no
        working robot has anything to do (every one free without a region to go to:
        none is reachable on its map), nothing can happen any more: the search ends
        ``stalled`` now instead of idling to its time limit."""
        now = self.clock()
        changed = self.coordinator.handle(
            Event(kind=kind, time=now, robot=robot, **kw), self.travel
        )
        self.apply(changed)
        if not self.coordinator.done and self._stalled():
            self.coordinator.end(now, "stalled")

    def _stalled(self) -> bool:
        working = [
            k for k in range(len(self.tasks)) if self.coordinator.state(k) is not RobotState.FAILED
        ]
        return bool(working) and all(
            self.coordinator.state(k) is RobotState.FREE
            and self.coordinator.decision(k) is None
            and not self.navigators[k].busy
            for k in working
        )

    def apply(self, changed: dict) -> None:
        """Robot → region (or None) decisions into navigation tasks."""
        for k, region in changed.items():
            task = self.tasks[k]
            state = self.coordinator.state(k)
            if state is RobotState.BUSY:
                continue
            if state is RobotState.FAILED or region is None:
                self.navigators[k].stop()
                task.region, task.phase = None, TaskPhase.IDLE
            elif region != task.region or task.phase is TaskPhase.IDLE:
                self.navigators[k].go_to(*self.plans[region].entry)
                task.region, task.phase = region, TaskPhase.TRAVEL

    def on_nav(self, k: int, ev) -> None:
        """Robot ``k``'s navigator reported ``ev``."""
        task = self.tasks[k]
        if isinstance(ev, nav.Arrived) and task.phase is TaskPhase.TRAVEL:
            task.stuck = 0
            region = task.region
            self.event(EventKind.ENTERED, k, region=region)
            if self.coordinator.state(k) is RobotState.BUSY:
                self.navigators[k].run_viewpoints(self.plans[region])
                task.phase = TaskPhase.COVER
        elif isinstance(ev, nav.CoverageDone) and task.phase is TaskPhase.COVER:
            task.stuck = 0
            task.phase = TaskPhase.IDLE
            self.event(EventKind.COVERED, k, region=task.region)
        elif isinstance(ev, nav.PathBlocked):
            self.event(EventKind.PATH_BLOCKED, k)
        elif isinstance(ev, nav.Unreachable) and task.phase is TaskPhase.COVER:
            pass  # a viewpoint it cannot reach: it sweeps from where it is and goes on
        elif isinstance(ev, nav.Stuck | nav.Unreachable):
            task.stuck += 1
            if task.stuck >= MAX_STUCK:
                self.event(EventKind.ROBOT_FAILED, k)
                return
            if task.phase is TaskPhase.COVER:
                self.navigators[k].run_viewpoints(self.plans[task.region])
            elif task.phase is TaskPhase.TRAVEL:
                self.event(EventKind.PATH_BLOCKED, k)
                if self.tasks[k].phase is TaskPhase.TRAVEL and not self.navigators[k].busy:
                    self.navigators[k].go_to(*self.plans[task.region].entry)

    def fail_due(self, t: float) -> None:
        """Fail every robot whose failure time has come by ``t`` (s): stop its navigator
        and wheels for good, then tell the coordinator."""
        due = [(k, when) for k, when in self.due_failures if t + 1e-9 >= when]
        for k, when in due:
            self.due_failures.remove((k, when))
            if self.coordinator.state(k) is RobotState.FAILED or self.coordinator.done:
                continue
            self.navigators[k].stop()
            self.halt(k)  # no more update() ramps it down
            self.tasks[k] = RobotTask()
            self.event(EventKind.ROBOT_FAILED, k)

    def update(self, t: float) -> None:
        """One control tick of every working robot's navigator at ``t`` (s), its reports
        handled at once (a robot's further reports of the tick are dropped once the
        search is done)."""
        for k, navigator in enumerate(self.navigators):
            if self.coordinator.state(k) is RobotState.FAILED:
                continue
            for ev in navigator.update(t):
                self.on_nav(k, ev)
                if self.coordinator.done:
                    break
