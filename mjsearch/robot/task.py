"""A navigator's task as a queue of steps: a trip to one goal, or a coverage plan.

A ``go_to`` task is one ``go`` step. A coverage task is, per viewpoint, a ``view``
step (go there, unless already close enough where there is room to turn) and a
``sweep`` step (turn to the start heading, then sweep). Units: metres, radians.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Step:
    """One step: ``kind`` ``"go"`` or ``"view"`` to (a, b) = (x, y) m, or ``"sweep"``
    with (a, b) = (start heading, sweep angle) rad."""

    kind: str
    a: float
    b: float


class Task:
    """A ``job`` (``"go_to"`` or ``"coverage"``) and its steps still to do."""

    def __init__(self, job: str, steps: Sequence[Step]) -> None:
        self.job = job
        self.steps = deque(steps)

    @classmethod
    def go_to(cls, x: float, y: float) -> Task:
        """Drive to (x, y), m."""
        return cls("go_to", [Step("go", float(x), float(y))])

    @classmethod
    def coverage(cls, plan) -> Task:
        """Visit each viewpoint of ``plan`` (a ``CoveragePlan``, or a sequence of
        ``Viewpoint``: ``x``, ``y``, ``heading_start``, ``sweep``) and sweep there."""
        steps = []
        for vp in getattr(plan, "viewpoints", plan):
            steps.append(Step("view", float(vp.x), float(vp.y)))
            steps.append(Step("sweep", float(vp.heading_start), float(vp.sweep)))
        return cls("coverage", steps)
