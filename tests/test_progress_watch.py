"""Stuck detection (no MuJoCo): progress by the needed step resets the clock.

Pinned: a task that gets ``stuck_progress_m`` closer (``stuck_progress_rad`` when
turning) is not stuck; one that gets less closer for ``stuck_time_s`` is; giving way
(``pause``) and a new task (``reset``) start the clock again.
"""

from __future__ import annotations

import dataclasses

from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.progress_watch import ProgressWatch

CFG = dataclasses.replace(
    NavigatorConfig(), stuck_time_s=10.0, stuck_progress_m=0.2, stuck_progress_rad=0.3
)


def test_progress_by_the_step_keeps_the_task_going():
    watch = ProgressWatch(CFG)
    watch.reset(0.0, 5.0)
    for k in range(1, 20):  # 0.25 m closer every 8 s
        assert not watch.stalled(8.0 * k, 5.0 - 0.25 * k, on_path=True)


def test_too_little_progress_for_the_stuck_time_is_stuck():
    watch = ProgressWatch(CFG)
    watch.reset(0.0, 5.0)
    assert not watch.stalled(9.9, 4.85, on_path=True)  # 0.15 m: not enough
    assert watch.stalled(10.0, 4.85, on_path=True)
    watch.reset(10.0, 4.85)  # a new task (or path) starts the clock again
    assert not watch.stalled(19.9, 4.85, on_path=True)


def test_turning_counts_radians_and_giving_way_is_not_being_stuck():
    watch = ProgressWatch(CFG)
    watch.reset(0.0, 3.0)
    assert not watch.stalled(9.0, 2.75, on_path=False)  # 0.25 rad < 0.3 rad
    assert watch.stalled(10.0, 2.75, on_path=False)
    watch.reset(0.0, 3.0)
    assert not watch.stalled(9.0, 2.65, on_path=False)  # 0.35 rad: progress
    watch.pause(15.0)
    assert not watch.stalled(24.0, 2.65, on_path=False)
    assert watch.stalled(25.0, 2.65, on_path=False)
