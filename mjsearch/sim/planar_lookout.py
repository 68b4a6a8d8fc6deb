"""The robots' eyes on the planar simulator: the camera model at the camera's rate,
each robot's confirmer, and the finds.

As in a full run (``sim/lookout.py``), the frames of one camera tick reach the
confirmers at the next (one camera period of latency), a target is found once one
robot has seen its colour in ``ConfirmConfig.frames`` consecutive frames within
``tolerance_m``, and the find is reported at the tick that confirms it. A frame's
detections come from :class:`~mjsearch.perception.sight.Sight` instead of rendered
pixels; each places the target at its true centre (the rendered detector's position
error, a few centimetres, is far inside the confirmation tolerance). There are no
false finds: nothing but a target wears a target colour here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from mjsearch.perception.confirm import Confirmer
from mjsearch.perception.detector import Detection
from mjsearch.perception.sight import Sight
from mjsearch.sim.targets import Target


class PlanarLookout:
    """Cameras (one :class:`Sight` per robot) and confirmers of ``len(sights)`` robots
    looking for ``targets`` (centres, half-widths ``radius`` and heights ``top`` m)."""

    def __init__(
        self,
        sights: Sequence[Sight],
        targets: Sequence[Target],
        radius: np.ndarray,
        top: np.ndarray,
        heights: np.ndarray,
    ) -> None:
        self.sights = list(sights)
        self.targets = list(targets)
        self.centres = np.array([t.xy for t in targets], float).reshape(-1, 2)
        self.radius, self.top, self.heights = radius, top, heights
        # (x, y, radius, top) of each target as floats, for Sight.blobs.
        self._shapes = [
            (float(x), float(y), float(r), float(z))
            for (x, y), r, z in zip(
                self.centres,
                np.broadcast_to(radius, len(targets)),
                np.broadcast_to(top, len(targets)),
                strict=True,
            )
        ]
        self.confirmers = [Confirmer() for _ in sights]
        self.found_colors: dict[str, tuple[int, float, tuple]] = {}
        self.false_finds: list[dict] = []
        self.frames_taken = 0
        self.frames_by_robot = [0] * len(self.sights)
        self._shot: list[tuple[int, list[Detection]]] = []
        self._shot_time = 0.0

    def shoot(self, t: float, poses: dict[int, tuple[float, float, float]]) -> None:
        """Take the frames of the robots in ``poses`` (robot → x, y, yaw) at ``t`` (s)."""
        self._shot_time = t
        idx = [i for i, tg in enumerate(self.targets) if tg.color not in self.found_colors]
        shapes = [self._shapes[i] for i in idx]
        self._shot = []
        for k, pose in poses.items():
            detections: list[Detection] = []
            if idx:
                blobs = self.sights[k].blobs(pose, shapes)
                for i, (w, h, seen) in zip(idx, blobs, strict=True):
                    if seen:
                        detections.append(self._detection(i, w * h))
            self._shot.append((k, detections))
            self.frames_by_robot[k] += 1
        self.frames_taken += len(poses)

    def _detection(self, i: int, pixels: float) -> Detection:
        target = self.targets[i]
        x, y = self.centres[i]
        return Detection(
            color=target.color,
            bbox=(0, 0, 0, 0),
            pixels=int(pixels),
            centroid=(0.0, 0.0),
            world_xyz=(float(x), float(y), float(self.heights[i])),
        )

    def look(
        self, working: Callable[[int], bool], on_find: Callable[[int, Target, float], None]
    ) -> None:
        """The last frames' detections into the confirmers of the robots still
        ``working``; each target confirmed goes to ``on_find(robot, target, time)``."""
        t = self._shot_time
        for k, detections in self._shot:
            if not working(k):
                continue
            fresh = [d for d in detections if d.color not in self.found_colors]
            for found in self.confirmers[k].update(fresh, t):
                if found.color in self.found_colors:
                    continue
                target = next(tg for tg in self.targets if tg.color == found.color)
                self.found_colors[found.color] = (k, t, found.position)
                on_find(k, target, t)
        self._shot = []

    def estimated_positions(self) -> dict[int, list[float]]:
        """Target index → its found position ``[x, y]`` (m)."""
        out = {}
        for color, (_, _, position) in self.found_colors.items():
            target = next(tg for tg in self.targets if tg.color == color)
            out[target.index] = [float(v) for v in position[:2]]
        return out
