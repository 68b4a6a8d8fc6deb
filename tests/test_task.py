"""A navigator's task as steps: one go step, or a view and a sweep per viewpoint."""

from __future__ import annotations

from dataclasses import dataclass

from mjsearch.robot.task import Step, Task


@dataclass(frozen=True)
class _Viewpoint:
    x: float
    y: float
    heading_start: float
    sweep: float


@dataclass(frozen=True)
class _Plan:
    viewpoints: tuple


def test_go_to_is_one_go_step():
    task = Task.go_to(1, 2.5)
    assert task.job == "go_to" and list(task.steps) == [Step("go", 1.0, 2.5)]
    assert isinstance(task.steps[0].a, float)


def test_coverage_is_a_view_and_a_sweep_per_viewpoint_in_order():
    vps = (_Viewpoint(1.0, 2.0, 0.5, 3.0), _Viewpoint(4.0, 5.0, -1.0, 1.5))
    expected = [
        Step("view", 1.0, 2.0),
        Step("sweep", 0.5, 3.0),
        Step("view", 4.0, 5.0),
        Step("sweep", -1.0, 1.5),
    ]
    for plan in (_Plan(vps), list(vps)):  # a CoveragePlan or its viewpoints
        task = Task.coverage(plan)
        assert task.job == "coverage" and list(task.steps) == expected
    assert not Task.coverage([]).steps
