"""A navigator's body in MuJoCo: the true pose of ``base_link``, the laser and sonars by
ray casting the model, and the wheel velocity actuators.

The navigator asks its body for the time, the pose, new range readings and to drive; a
planar body (``sim/planar_body.py``) answers the same questions without physics. The
pose is the true pose from the simulation: the paper assumes the robots are localised
(laser and odometry), so it stands in for a localiser. Units: metres, seconds, radians.
"""

from __future__ import annotations

import math
import re

import mujoco
import numpy as np

from mjsearch.robot.follower import Command, Pose
from mjsearch.robot.model import BASE_BODY, WHEEL_ACTUATORS
from mjsearch.robot.sensors import LaserConfig, RangeSensors, SonarConfig


class MujocoBody:
    """Robot ``prefix`` (``"robot_<k>/"``) of ``model``/``data``; ``k`` is its index."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        prefix: str,
        laser: LaserConfig,
        sonar: SonarConfig,
    ) -> None:
        self.index = robot_index(prefix)
        self.model, self.data = model, data
        self.body = model.body(prefix + BASE_BODY).id
        self.actuators = np.array([model.actuator(prefix + a).id for a in WHEEL_ACTUATORS])
        self.sensors = RangeSensors(model, prefix, laser=laser, sonar=sonar)

    @property
    def time(self) -> float:
        """Sim time, s."""
        return float(self.data.time)

    @property
    def pose(self) -> Pose:
        """True pose of ``base_link``."""
        pos = self.data.xpos[self.body]
        mat = self.data.xmat[self.body]
        return Pose(float(pos[0]), float(pos[1]), math.atan2(mat[3], mat[0]))

    @property
    def position(self) -> np.ndarray:
        """World xy of the rotation centre, m."""
        return self.data.xpos[self.body][:2].copy()

    def poll(self) -> tuple[bool, bool]:
        """Sample the laser and sonars where due; ``(laser, sonar)`` sampled."""
        return self.sensors.poll(self.data)

    def drive(self, command: Command) -> None:
        """Set the wheel rates for ``command``."""
        self.data.ctrl[self.actuators] = command.wheel_rates()

    def halt(self) -> None:
        """Wheels to zero at once (a failed robot)."""
        self.data.ctrl[self.actuators] = 0.0


def robot_index(prefix: str) -> int:
    """``k`` of the robot name prefix ``"robot_<k>/"``."""
    match = re.fullmatch(r"robot_(\d+)/", prefix)
    if match is None:
        raise ValueError(f"Navigator: prefix must look like 'robot_<k>/', got {prefix!r}")
    return int(match.group(1))
