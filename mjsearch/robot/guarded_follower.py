"""Following a route with avoidance and a turn guard.

:class:`GuardedFollower` drives a :class:`~mjsearch.robot.follower.PathFollower` whose
speed and steering are filtered by a
:class:`~mjsearch.robot.avoidance.VectorFieldHistogram` over the latest laser and sonar
returns near the robot that are not on its map (other robots, obstacles just seen);
returns on the map only veto scraping a wall. The acceleration limits apply once per
tick, in the follower.

**Turn guard.** A turn in place, or one about as tight (``SPIN_RADIUS_M``), sweeps the
circumscribed radius. With an unmapped return (another robot) within the avoidance
filter's ``turn_clearance_m`` the robot holds still until it has moved; with a mapped
one that close (a return, or an obstacle cell of its map such as a door jamb's corner
that no ray hits) it first creeps straight away from it (``creep_speed_mps``), only
where the sonars behind (or the laser beams ahead) read more than ``rear_gap_m``.

Units: metres, seconds, radians; points world xy.
"""

from __future__ import annotations

import math

import numpy as np

from mjsearch.robot.avoidance import Steering, VectorFieldHistogram
from mjsearch.robot.follower import Command, PathFollower, Pose
from mjsearch.robot.nav_config import DEFAULT_CONFIG, NavigatorConfig
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.polyline import within
from mjsearch.robot.sensors import Scan

SPIN_RADIUS_M = 0.1
"""A turn tighter than this radius (m) sweeps about the circumscribed circle, as a
turn in place does (the speed is still ramping down when the follower starts one),
so it gets the same guard."""
REAR_SONARS = [10, 11, 12, 13]
"""Sonars (ARIA order) that look backwards within about ±40°."""
FRONT_BEAM_RAD = math.radians(25.0)
"""Laser beams within this of straight ahead look forwards."""


class GuardedFollower:
    """The path follower, its avoidance filter and turn guard, for a robot whose map is
    ``own_map`` (settings from ``config``)."""

    def __init__(self, own_map: OwnMap, config: NavigatorConfig = DEFAULT_CONFIG) -> None:
        self.own_map = own_map
        self.config = config
        self.follower = PathFollower(config.follower)
        self.avoidance = VectorFieldHistogram(config.avoidance)
        # Returns farther than these (m) cannot matter to the avoidance filter before
        # the next scan (the robot moves < 0.1 m in a scan period).
        avoid = config.avoidance
        self._window = avoid.window_m + 0.25
        self._map_reach = max(avoid.map_reach_m + avoid.map_clearance_m, avoid.turn_clearance_m)
        self._map_reach += 0.25
        fan = np.linspace(-0.5, 0.5, config.laser.beams) * config.laser.fov_rad
        self._front_beams = np.flatnonzero(np.abs(fan) <= FRONT_BEAM_RAD)
        self._laser: Scan | None = None
        self._sonar: Scan | None = None
        self._unmapped_laser = np.zeros((0, 2))
        self._unmapped_sonar = np.zeros((0, 2))
        self._unmapped: np.ndarray | None = None  # both stacked, made when first needed
        self._mapped = np.zeros((0, 2))
        self._mapped_sonar = np.zeros((0, 2))

    # -- what the sensors see ----------------------------------------------------------
    def see_laser(self, scan: Scan, pose: Pose) -> np.ndarray:
        """Keep the new laser ``scan``'s hits near the robot; per hit, whether it is
        on the map (:meth:`OwnMap.is_known`)."""
        self._laser = scan
        pts = scan.points[scan.hit]
        known = self.own_map.is_known(pts)
        d = pts - (pose.x, pose.y)
        r2 = np.einsum("ij,ij->i", d, d)
        self._mapped = pts[known & (r2 < self._map_reach**2)]
        self._unmapped_laser = pts[~known & (r2 < self._window**2)]
        self._unmapped = None
        return known

    def see_sonar(self, scan: Scan, pose: Pose) -> None:
        """Keep the new sonar ``scan``'s hits near the robot."""
        self._sonar = scan
        pts = scan.points[scan.hit]
        known = self.own_map.is_known(pts)
        self._unmapped_sonar = within(pts[~known], pose.x, pose.y, self._window)
        self._unmapped = None
        self._mapped_sonar = within(pts[known], pose.x, pose.y, self._map_reach)

    # -- commands ----------------------------------------------------------------------
    def drive(self, pose: Pose, dt: float) -> Command:
        """The follower's command for the next ``dt`` s, through the avoidance filter."""
        return self.follower.step(pose, dt, self._steer(pose))

    def rest(self, dt: float) -> Command:
        """Ramp down towards standing still over the next ``dt`` s."""
        return self.follower.limit(0.0, 0.0, dt)

    def guard(self, before: Command, command: Command, pose: Pose, dt: float) -> Command:
        """``command`` (made this tick from ``before``), or, for a tight turn that may
        not go on, what the turn guard wants instead (limited once, from ``before``)."""
        tight = command.omega != 0.0 and abs(command.v) <= SPIN_RADIUS_M * abs(command.omega)
        if not tight:
            return command
        instead = self.turn_instead(pose)
        if instead is None:
            return command
        self.follower.command = before
        return self.follower.limit(*instead, dt)

    def turn_instead(self, pose: Pose) -> tuple[float, float] | None:
        """None when a tight turn at ``pose`` may go on, else the twist ``(v, omega)``
        (m/s, rad/s) wanted instead, before the acceleration limits."""
        here = np.array([pose.x, pose.y])
        if not self.avoidance.can_turn(self._unmapped_returns() - here):
            return 0.0, 0.0
        walls = self.own_map.obstacles_near(here, self.config.avoidance.turn_clearance_m)
        mapped = np.vstack([self._mapped, self._mapped_sonar, walls])
        if self.avoidance.can_turn(mapped - here):
            return None
        d = mapped - here
        nearest = d[int(np.argmin(np.einsum("ij,ij->i", d, d)))]
        in_front = math.cos(math.atan2(nearest[1], nearest[0]) - pose.yaw) > 0.0
        speed = self.config.creep_speed_mps
        if in_front and self._clear(self._sonar, REAR_SONARS):
            return -speed, 0.0
        if not in_front and self._clear(self._laser, self._front_beams):
            return speed, 0.0
        return 0.0, 0.0

    def _clear(self, scan: Scan | None, beams) -> bool:
        """Whether the given beams of ``scan`` all read more than ``rear_gap_m``."""
        return scan is not None and bool(np.all(scan.ranges[beams] > self.config.rear_gap_m))

    def _unmapped_returns(self) -> np.ndarray:
        """The latest laser and sonar returns off the map near the robot, ``(n, 2)``."""
        if self._unmapped is None:
            self._unmapped = np.vstack([self._unmapped_laser, self._unmapped_sonar])
        return self._unmapped

    def _steer(self, pose: Pose):
        """The avoidance filter for this tick, over the latest returns near the robot."""
        unmapped = self._unmapped_returns()
        if len(unmapped) == 0 and len(self._mapped) == 0:
            return None
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        rot = np.array([[c, s], [-s, c]])
        origin = np.array([pose.x, pose.y])
        local_unmapped = (unmapped - origin) @ rot.T
        local_mapped = (self._mapped - origin) @ rot.T

        def steer(bearing: float) -> Steering:
            return self.avoidance.steer(bearing, local_unmapped, local_mapped)

        return steer
