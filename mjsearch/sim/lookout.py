"""The robots' eyes in a full run: frames at each camera tick, detections into each
robot's confirmer, confirmed colours refereed against the true targets.

The frames taken at one camera tick are read at the next (:meth:`Lookout.shoot`,
then :meth:`Lookout.look`), so detections reach the robots one camera period
late, as with a real camera pipeline. Frames the view gate calls blind are not
drawn (``perception/view_gate.py``; only while nothing records frames) and give
no detections, as drawing them would. A confirmed colour counts when the
mission's targets wear it; the referee then matches it to the true target of
that colour within ``FIND_MATCH_M``, else it is a *false find*: recorded,
rejected by that robot's confirmer, never counted as found.

Camera rates per robot (``RunConfig.robot_camera_hz``, ``sim/heterogeneous.py``):
:meth:`Lookout.shoot` is called at every camera tick, and robot ``k`` takes a frame
at ticks ``0, m_k, 2 m_k, …`` (``every[k] = m_k``; all 1 by default); its frame is
read at the next tick, as every other.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from mjsearch.perception.camera import CameraConfig
from mjsearch.perception.confirm import Confirmed, Confirmer
from mjsearch.perception.view_gate import ViewGate
from mjsearch.robot.model import CAMERA
from mjsearch.sim.heterogeneous import shoots_at
from mjsearch.sim.targets import Target
from mjsearch.world.attach import robot_prefix

FIND_MATCH_M = 1.0
"""A confirmed colour is the true target of that colour when its estimated
position lies within this distance of it (m); else it is a false find."""


def view_gate(model: mujoco.MjModel, camera: CameraConfig) -> ViewGate | None:
    """The gate that skips frames blind to every target-like surface of ``model``, or
    None where it cannot work (``ViewGate.off_reason``)."""
    flags = np.array(mujoco.MjvScene(model, maxgeom=0).flags)
    camera.apply_flags(flags)
    gate = ViewGate(model, camera.width, camera.height, camera.geom_groups, flags)
    return None if gate.off_reason is not None else gate


class Lookout:
    """Cameras, confirmers and the referee of one run's ``n_robots`` robots.

    Args:
        model, data: the run's model and its state.
        sensing: the run's ``InlineSensing`` or ``SidecarSensing``.
        n_robots: team size.
        targets: the true targets (the referee's, never the robots').
        mission_colors: the colours the mission's targets wear (what robots know).
        gate: a view gate, or None to draw every frame.
        every: per robot, the camera ticks from one of its frames to the next (None:
            a frame at every tick).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        sensing,
        n_robots: int,
        targets: list[Target],
        mission_colors: frozenset[str],
        gate: ViewGate | None,
        every: list[int] | None = None,
    ) -> None:
        self.data = data
        self.sensing = sensing
        self.targets = targets
        self.mission_colors = mission_colors
        self.gate = gate
        self.camera_names = [robot_prefix(k) + CAMERA for k in range(n_robots)]
        self.camera_ids = [model.camera(name).id for name in self.camera_names]
        self.confirmers = [Confirmer() for _ in range(n_robots)]
        self.found_colors: dict[str, tuple[int, float, tuple]] = {}
        """Colour → (robot, sim time s, estimated position) of each target found."""
        self.false_finds: list[dict] = []
        self.every = [1] * n_robots if every is None else [int(m) for m in every]
        if len(self.every) != n_robots or min(self.every) < 1:
            raise ValueError(f"every must hold one whole number >= 1 per robot, got {every}")
        self.frames_taken = 0
        self.frames_drawn = 0
        self.frames_by_robot = [0] * n_robots
        """Frames taken per robot (drawn or not)."""
        self._tick = 0  # camera ticks so far (the next shoot's)
        self._shot: list[int] = []  # robots whose frames the last camera tick took

    def shoot(self, robots: list[int]) -> None:
        """A camera tick: take the frames of those of ``robots`` whose camera is due
        (``every``) in the state as it is now; their detections are read at the next
        camera tick (:meth:`look`)."""
        due = shoots_at(self.every, self._tick)
        self._tick += 1
        self._shot = [k for k in robots if due[k]]
        for k in self._shot:
            self.frames_by_robot[k] += 1
        views = [(k, self.camera_names[k]) for k in self._shot]
        if self.gate is not None:  # a blind frame would detect nothing: not drawn
            views = [v for v in views if self.gate.may_see(self.data, self.camera_ids[v[0]])]
        self.sensing.shoot(self.data, views)
        self.frames_taken += len(self._shot)
        self.frames_drawn += len(views)

    def look(
        self, working: Callable[[int], bool], on_find: Callable[[int, Target, float], None]
    ) -> None:
        """The detections of the last :meth:`shoot` into the confirmers of the robots
        still ``working``; each confirmed true target goes to ``on_find(robot, target,
        time)`` at once (sim time of the frames, s)."""
        taken = self.sensing.collect()
        if taken is None:
            return
        t, seen = taken
        drawn = dict(seen)
        for k in self._shot:
            detections = drawn.get(k, [])  # a frame not drawn was blind: nothing in it
            if not working(k):
                continue
            fresh = [d for d in detections if d.color not in self.found_colors]
            for found in self.confirmers[k].update(fresh, t):
                target = self.referee(k, found, t)
                if target is not None:
                    on_find(k, target, t)

    def referee(self, k: int, found: Confirmed, t: float) -> Target | None:
        """The true target robot ``k``'s confirmed colour stands for, now found; None for
        a colour found already or not of the mission, and for a false find (recorded,
        and rejected by the robot's confirmer)."""
        if found.color in self.found_colors or found.color not in self.mission_colors:
            return None
        x, y = (float(v) for v in found.position[:2])
        target = next(
            (
                tg
                for tg in self.targets
                if tg.color == found.color and math.dist(tg.xy, (x, y)) <= FIND_MATCH_M
            ),
            None,
        )
        if target is None:
            self.false_finds.append(
                {"time_s": t, "robot": k, "color": found.color, "position": [x, y]}
            )
            self.confirmers[k].reject(found.color, found.position)
            return None
        self.found_colors[found.color] = (k, t, found.position)
        return target

    def target_of_color(self, color: str) -> Target:
        """The target a confirmed colour stands for (colours are unique in a full run)."""
        return next(t for t in self.targets if t.color == color)

    def estimated_positions(self) -> dict[int, list[float]]:
        """Target index → the camera's estimate of its position ``[x, y]`` (m, the
        dimensions of ``Target.xy``), for found targets."""
        out = {}
        for color, (_, _, position) in self.found_colors.items():
            out[self.target_of_color(color).index] = [float(v) for v in position[:2]]
        return out
