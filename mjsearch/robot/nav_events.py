"""What a navigator reports to its caller: arrivals, coverage done, replans, failures.

Every event names the robot (its index), the time (s) and the robot's place (world xy,
m) when it happened.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class NavEvent:
    """Something the caller should know: which robot, when (s), where (m)."""

    robot: int
    time: float
    position: tuple[float, float]


@dataclass(frozen=True)
class Arrived(NavEvent):
    """A ``Navigator.go_to`` goal is reached (within the goal tolerance)."""


@dataclass(frozen=True)
class CoverageDone(NavEvent):
    """Every viewpoint of a ``Navigator.run_viewpoints`` plan is done."""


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
