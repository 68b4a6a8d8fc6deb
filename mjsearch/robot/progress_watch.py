"""Stuck detection: a task that stops getting closer to its end is stuck.

A robot whose task has not got ``stuck_progress_m`` closer (or, when turning,
``stuck_progress_rad``) for ``stuck_time_s`` is stuck: it should stop and say so
rather than push on. Time spent giving way to other robots does not count.
Units: metres, radians, seconds.
"""

from __future__ import annotations

import math

from mjsearch.robot.nav_config import DEFAULT_CONFIG, NavigatorConfig


class ProgressWatch:
    """Watches what is left of a task (m of path, or rad of turning) over time (s)."""

    def __init__(self, config: NavigatorConfig = DEFAULT_CONFIG) -> None:
        self.config = config
        self._best = math.inf
        self._best_t = 0.0

    def reset(self, t: float, left: float) -> None:
        """A task (or a new path) starts at ``t`` with ``left`` still to go."""
        self._best = left
        self._best_t = t

    def pause(self, t: float) -> None:
        """The robot gives way at ``t``: the clock for no progress starts again."""
        self._best_t = t

    def stalled(self, t: float, left: float, on_path: bool) -> bool:
        """Record ``left`` (m on a path, else rad) at ``t``; True when it has not got
        closer by the needed step for ``stuck_time_s``."""
        cfg = self.config
        need = cfg.stuck_progress_m if on_path else cfg.stuck_progress_rad
        if left <= self._best - need:
            self._best, self._best_t = left, t
            return False
        return t - self._best_t >= cfg.stuck_time_s
