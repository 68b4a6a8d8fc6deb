"""Confirming a target over consecutive camera frames of one robot.

A single frame can show a target for a moment (the edge of a door, a glimpse
while turning), so a target counts as found only once one robot has detected
its colour in ``frames`` consecutive camera frames, every position within
``tolerance_m`` of the running mean of the track. The found position is the
mean of those positions.

Default: 3 frames at the camera's 5 Hz, i.e. the target stays in view for
0.4 s between the first and the third frame (0.6 s of frames); at the robot's
top speed of 1.2 m/s that spans 0.5 m of travel. The detector's position
error (median about 0.06 m, 95th percentile under 0.2 m within 6 m, see
``tests/test_detector.py``) sits well inside the 0.5 m tolerance.

One :class:`Confirmer` per robot: call :meth:`Confirmer.update` once per camera
frame, with that frame's detections (an empty list when there were none: a
frame without the colour breaks its run).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from mjsearch.perception.detector import Detection


@dataclass(frozen=True, kw_only=True)
class ConfirmConfig:
    """How many consecutive frames, and how consistent, before a target is found."""

    frames: int = 3
    """Consecutive frames with the colour detected, K."""
    tolerance_m: float = 0.5
    """Largest distance of a detection from the mean of its run, m."""

    def __post_init__(self) -> None:
        if self.frames < 1:
            raise ValueError(f"ConfirmConfig: frames must be >= 1, got {self.frames}")
        if self.tolerance_m <= 0:
            raise ValueError(f"ConfirmConfig: tolerance_m must be > 0, got {self.tolerance_m}")


@dataclass(frozen=True)
class Confirmed:
    """A target found: its colour, the mean world position (m) and the frames used."""

    color: str
    position: tuple[float, float, float]
    frames: int
    time_s: float | None = None
    """Time of the confirming frame, s, when :meth:`Confirmer.update` was given one."""


class Confirmer:
    """Per-robot confirmation of detections over consecutive frames (module docstring).

    A colour is confirmed once; later sightings of it are ignored until :meth:`reset`,
    or until the confirmation is :meth:`reject`-ed. Detections without
    ``world_xyz`` (no depth) do not count.
    """

    def __init__(self, config: ConfirmConfig = ConfirmConfig()) -> None:  # noqa: B008
        self.config = config
        self._runs: dict[str, list[tuple[float, float, float]]] = {}
        self._confirmed: dict[str, Confirmed] = {}
        self._rejected: dict[str, list[tuple[float, float, float]]] = {}

    @property
    def confirmed(self) -> dict[str, Confirmed]:
        """Colours confirmed so far -> their confirmation."""
        return dict(self._confirmed)

    def update(
        self, detections: Sequence[Detection], time_s: float | None = None
    ) -> list[Confirmed]:
        """Add one frame's detections; return the targets confirmed by this frame."""
        best: dict[str, tuple[float, float, float]] = {}
        for det in detections:
            if det.world_xyz is None or det.color in self._confirmed:
                continue
            if self._is_rejected(det.color, det.world_xyz):
                continue
            run = self._runs.get(det.color)
            ref = _mean(run) if run else None
            current = best.get(det.color)
            if current is None or (
                ref is not None and math.dist(det.world_xyz, ref) < math.dist(current, ref)
            ):
                best[det.color] = det.world_xyz  # nearest to the run (else the largest blob)
        newly = []
        runs: dict[str, list[tuple[float, float, float]]] = {}
        for color, xyz in best.items():
            run = self._runs.get(color, [])
            if run and math.dist(xyz, _mean(run)) > self.config.tolerance_m:
                run = []  # a jump: start a new run here
            run = [*run, xyz]
            if len(run) >= self.config.frames:
                found = Confirmed(color, _mean(run), len(run), time_s)
                self._confirmed[color] = found
                newly.append(found)
            else:
                runs[color] = run
        self._runs = runs  # colours missing from this frame lose their run
        return newly

    def reject(self, color: str, position: Sequence[float]) -> None:
        """Withdraw the confirmation of ``color`` at ``position`` (m, world): it was
        no target. The colour can be confirmed again elsewhere; detections within
        ``tolerance_m`` of ``position`` are ignored from now on."""
        self._confirmed.pop(color, None)
        self._runs.pop(color, None)
        self._rejected.setdefault(color, []).append(tuple(float(v) for v in position))

    def _is_rejected(self, color: str, xyz: Sequence[float]) -> bool:
        tol = self.config.tolerance_m
        return any(math.dist(xyz, spot) <= tol for spot in self._rejected.get(color, ()))

    def reset(self) -> None:
        """Forget every run, confirmation and rejected spot."""
        self._runs.clear()
        self._confirmed.clear()
        self._rejected.clear()


def _mean(points: Sequence[tuple[float, float, float]]) -> tuple[float, float, float]:
    n = len(points)
    return (
        sum(p[0] for p in points) / n,
        sum(p[1] for p in points) / n,
        sum(p[2] for p in points) / n,
    )
