"""A robot of the planar simulator: a kinematic body, its laser by ray casting, and the
path following without physics.

- :class:`PlanarBody` is what a :class:`~mjsearch.robot.navigator.Navigator` drives in
  place of a MuJoCo robot: a pose integrated exactly as a unicycle from the last
  command (forward speed and yaw rate, already acceleration-limited by the follower).
  A move that would bring the body's disc (``BODY_RADIUS_M``) into an obstacle of the
  *true* map, or into another robot, is not made (a touch): there is no contact
  physics to push it back.
- :class:`PlanarLaser` casts the laser's fan (its beams, range, rate and mount) on the
  true map at the laser's height (``planning/raycast.py``). Only beams towards a thing
  that is not on the prior map (an unknown obstacle, a target) within the marking
  range are cast: every other beam ends on a mapped obstacle, which the navigator never
  marks. Nothing but marking reads the planar laser, and marking takes only the hits
  that are not on the robot's map yet, so a scan hands the navigator those hits alone,
  and a scan with none is not handed on at all (most scans, once a thing's near side
  is marked). The sonars are not simulated (they feed only the avoidance filter, which
  is left out here).
- :class:`KinematicFollowing` gives the navigator the pure-pursuit follower without the
  avoidance filter and turn guard: the robots' plans keep them off walls, and robots
  give way by the team rules.

Units: metres, seconds, radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from mjsearch.planning.raycast import RayGrid
from mjsearch.robot.follower import Command, PathFollower, Pose
from mjsearch.robot.model import CHASSIS_HALF_WIDTH_M, WHEEL_WIDTH_M
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.sensors import LaserConfig, Scan

BODY_RADIUS_M = CHASSIS_HALF_WIDTH_M + WHEEL_WIDTH_M + 0.01
"""The body's disc for touches: half its width over the wheels (about 0.19 m)."""
_ANGLE_EPS = 1e-9
"""Rounding margin on a beam's angle to a thing, rad."""
LASER_MOUNT_M = 0.1925
"""The laser ahead of the rotation centre (``models/p3dx/p3dx.xml``)."""


class PlanarBody:
    """Robot ``index`` at ``pose`` (x, y, yaw); touches against ``reach`` (a RayGrid of
    the cells whose centre lies within ``BODY_RADIUS_M`` of a true obstacle:
    :func:`body_reach`) and the other bodies of ``team``."""

    def __init__(
        self, index: int, pose: tuple[float, float, float], reach: RayGrid, laser: PlanarLaser
    ) -> None:
        self.index = index
        self.x, self.y, self.yaw = (float(v) for v in pose)
        self.reach = reach
        self.sensors = laser
        self.team: Sequence[PlanarBody] = ()
        self.command = Command(0.0, 0.0)
        self.time = 0.0
        self.touches = 0
        self.touching = False
        self.halted = False

    @property
    def pose(self) -> Pose:
        return Pose(self.x, self.y, self.yaw)

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y])

    def poll(self) -> tuple[bool, bool]:
        """The laser where due (no sonars): ``(laser, sonar)`` sampled."""
        return self.sensors.poll(self.time, self.pose), False

    def drive(self, command: Command) -> None:
        self.command = command

    def halt(self) -> None:
        """Stop for good (a failed robot)."""
        self.command = Command(0.0, 0.0)
        self.halted = True

    def advance(self, dt: float) -> float:
        """Move on by ``dt`` s under the last command; the distance moved, m."""
        v, w = (0.0, 0.0) if self.halted else (self.command.v, self.command.omega)
        if v == 0.0 and w == 0.0:
            return 0.0
        yaw = self.yaw
        if abs(w) < 1e-9:
            x, y = self.x + v * dt * math.cos(yaw), self.y + v * dt * math.sin(yaw)
        else:
            r = v / w
            x = self.x + r * (math.sin(yaw + w * dt) - math.sin(yaw))
            y = self.y - r * (math.cos(yaw + w * dt) - math.cos(yaw))
        moved = math.hypot(x - self.x, y - self.y)
        if moved > 0.0 and self._blocked(x, y):
            if not self.touching:
                self.touches += 1
            self.touching = True
            self.yaw = _wrap(yaw + w * dt)  # turning in place stays possible
            return 0.0
        self.touching = False
        self.x, self.y, self.yaw = x, y, _wrap(yaw + w * dt)
        return moved

    def _blocked(self, x: float, y: float) -> bool:
        """Would the disc at (x, y) meet a true obstacle, or come closer to another body
        than before while within two radii of it?"""
        for other in self.team:
            if other is self:
                continue
            d_new = math.hypot(x - other.x, y - other.y)
            if d_new < 2 * BODY_RADIUS_M and d_new < math.hypot(self.x - other.x, self.y - other.y):
                return True
        return self.reach.occupied_xy(x, y)


def body_reach(occupied: np.ndarray, origin, resolution: float) -> RayGrid:
    """Where the body's centre may not be: cells within ``BODY_RADIUS_M`` of an occupied
    cell's centre (``occupied``: the true obstacles, cells of ``resolution`` m)."""
    free = ndimage.distance_transform_edt(~occupied) * resolution
    return RayGrid(free <= BODY_RADIUS_M, origin, resolution)


class PlanarLaser:
    """The laser of ``config`` on ``truth`` (a RayGrid of the true obstacles at the
    laser's height), cast only towards ``unknown`` things ``(x, y, radius)`` within
    ``reach_m`` (the navigator's marking range) whose ``outlines`` (world xy points
    round each) are not all on the robot's map (``own_map``) yet: a beam that
    ends on a known outline marks nothing."""

    def __init__(
        self,
        truth: RayGrid,
        unknown: Sequence[tuple[float, float, float]],
        outlines: Sequence[np.ndarray],
        config: LaserConfig,
        reach_m: float,
    ) -> None:
        self.truth = truth
        # (x, y, radius) of each thing as floats: read one at a time, per scan.
        self._things = [tuple(map(float, row)) for row in np.asarray(unknown, float).reshape(-1, 3)]
        self.outlines = list(outlines)
        self.own_map: OwnMap | None = None  # the robot's map, set once it exists
        self._settled = [False] * len(self._things)  # outline all on the map
        self._checked = [-1] * len(self._things)  # the map version it was checked at
        self.config = config
        self.reach_m = reach_m
        self.fan = np.linspace(-0.5, 0.5, config.beams) * config.fov_rad
        self._fan = self.fan.tolist()
        # A thing's cells on the true map reach up to a cell's diagonal past its radius
        # (every cell its outline overlaps is occupied).
        self._slop = math.sqrt(2.0) * truth.resolution
        # Where the laser stood when every thing was last found out of reach, and how
        # much nearer the nearest could come (m): until the laser has moved that far
        # from there, none can be in reach (each is at least as far less the move).
        self._out_of_reach_from: tuple[float, float] | None = None
        self._out_of_reach_by = 0.0
        self._scan: Scan | None = None  # the last scan handed on, if the last poll did
        self._scan_time: float | None = None  # when the last scan was taken
        self.sonar: Scan | None = None
        self._next = -math.inf
        self.beams_cast = 0

    def poll(self, t: float, pose: Pose) -> bool:
        """Scan at the laser's rate; True when the scan taken has a hit that is not on
        the robot's map (then it is :attr:`laser`)."""
        if t < self._next - 1e-9:
            return False
        period = 1.0 / self.config.rate_hz
        self._next = self._next + period if self._next + period > t + 1e-9 else t + period
        self._scan, self._scan_time = self.scan(t, pose), t
        return self._scan is not None

    @property
    def swept_at(self) -> float | None:
        """When the laser last swept, s (None before its first sweep)."""
        return self._scan_time

    def full_sweep(self, pose: Pose) -> np.ndarray:
        """Every beam of the fan cast from ``pose`` on the true map: ranges (m; ``inf``
        where nothing is within the laser's range), beam by beam from ``fan[0]``. For
        the recording only: the search casts just the beams that can mark something
        (:meth:`scan`), and this changes nothing it reads."""
        return self.truth.ranges(_laser_origin(pose), pose.yaw + self.fan, self.config.range_m)

    @property
    def laser(self) -> Scan | None:
        """The last scan taken: its hits off the robot's map (a scan of no beams when it
        had none; built only when read, since the navigator reads only scans handed
        on); None before the first."""
        if self._scan is None and self._scan_time is not None:
            return _no_beams(self._scan_time, self.config.range_m)
        return self._scan

    def scan(self, t: float, pose: Pose) -> Scan | None:
        """The beams that point at an unknown thing within reach, cast now, less those
        whose hit is on the robot's map (marking passes them by); None if none is left."""
        origin = _laser_origin(pose)
        beams, extent = self._beams_towards_unknown(origin, pose.yaw)
        if len(beams) == 0:
            return None
        bearings = pose.yaw + self.fan[beams]
        # Hits beyond the marking range mark nothing: the rays stop there, or sooner,
        # where the farthest thing in reach ends. A hit beyond that is on a mapped
        # obstacle (every cell next to one is known: ``known_tolerance_m`` ≥ a cell's
        # diagonal), which marking passes by.
        reach = min(self.config.range_m, self.reach_m, extent + 0.25 * self.truth.resolution)
        ranges = self.truth.ranges(origin, bearings, reach)
        self.beams_cast += len(beams)
        hit = np.isfinite(ranges)
        if not hit.any():
            return None
        bearings, ranges = bearings[hit], ranges[hit]
        x = origin[0] + np.cos(bearings) * ranges
        y = origin[1] + np.sin(bearings) * ranges
        if self.own_map is not None:
            new = ~self.own_map.is_known_at(x, y)
            if not new.any():
                return None
            bearings, ranges, x, y = bearings[new], ranges[new], x[new], y[new]
        points = np.stack([x, y], axis=1)
        n = len(ranges)
        return Scan(
            time=float(t),
            origins=np.broadcast_to(origin, (n, 2)).copy(),
            bearings=(bearings + math.pi) % (2.0 * math.pi) - math.pi,
            ranges=ranges,
            hit=np.ones(n, dtype=bool),
            points=points,
            geoms=np.full(n, -1),
            max_range=self.config.range_m,
        )

    def _beams_towards_unknown(self, origin: np.ndarray, yaw: float) -> tuple[np.ndarray, float]:
        """The fan's beams that may meet an unknown thing in reach, not yet all on the
        map, and how far from ``origin`` the cells of the farthest thing in reach end
        (m)."""
        ox, oy = float(origin[0]), float(origin[1])
        if self._out_of_reach_from is not None:
            fx, fy = self._out_of_reach_from
            if math.hypot(ox - fx, oy - fy) < self._out_of_reach_by:
                return np.zeros(0, dtype=int), 0.0
        near, extent = [], 0.0
        in_reach, spare = False, math.inf
        for i, (x, y, r) in enumerate(self._things):
            d = math.hypot(x - ox, y - oy)
            limit = self.reach_m + r + self._slop  # its cells in reach nearer than this
            if d < limit:
                in_reach = True
                extent = max(extent, d + r + self._slop)
                if not self._settled[i] and self._may_face(x - ox, y - oy, r, yaw):
                    near.append(i)
            else:
                spare = min(spare, d - limit)
        self._out_of_reach_from = None if in_reach else (ox, oy)
        self._out_of_reach_by = spare - 1e-9  # a margin well above these sums' rounding
        own_map = self.own_map
        if own_map is not None:
            for i in near:
                if self._checked[i] != own_map.version:  # else its answer stands
                    self._settled[i] = bool(own_map.is_known(self.outlines[i]).all())
                    self._checked[i] = own_map.version
            near = [i for i in near if not self._settled[i]]
        if not near:
            return np.zeros(0, dtype=int), extent
        spans = []
        for i in near:  # one thing at a time (a few at most); the C library's angles
            x, y, r = self._things[i]
            dx, dy = x - ox, y - oy
            d = float(np.hypot(dx, dy))
            reach = r + self._slop  # how far its cells reach from its centre
            centre = math.atan2(dy, dx) - yaw
            half = math.asin(min(reach / max(d, 1e-9), 1.0)) if d > reach else math.pi
            spans += self._fan_span(centre, half + _ANGLE_EPS)
        if len(spans) == 1:
            return np.arange(spans[0][0], spans[0][1] + 1), extent
        beams = {j for lo, hi in spans for j in range(lo, hi + 1)}
        return np.array(sorted(beams), dtype=int), extent

    def _fan_span(self, centre: float, limit: float) -> list[tuple[int, int]]:
        """The fan's beams ``j`` with ``|wrap(fan[j] − centre)| ≤ limit`` (rad), as
        ``(first, last)`` spans, one per copy of the arc (whole turns apart) it meets.

        A span's inner beams at once; those within a hundredth of a beam step of its
        ends by that test itself: elsewhere the test's answer is clear by far more than
        any rounding (the fan is evenly spaced, and ``|wrap(·)|`` has no jump)."""
        n, fan = len(self._fan), self._fan
        if limit >= math.pi:  # every beam: |wrap(·)| ≤ π
            return [(0, n - 1)] if n else []
        if n < 2:
            return [(0, 0)] if n and abs(_wrap(fan[0] - centre)) <= limit else []
        spacing, two_pi = (fan[-1] - fan[0]) / (n - 1), 2.0 * math.pi
        spans = []
        for k in range(
            math.floor((fan[0] - centre - limit) / two_pi) - 1,
            math.ceil((fan[-1] - centre + limit) / two_pi) + 2,
        ):
            a = (centre - limit + k * two_pi - fan[0]) / spacing
            b = (centre + limit + k * two_pi - fan[0]) / spacing
            if b < -1.0 or a > n:
                continue
            inner = (max(math.ceil(a + 0.01), 0), min(math.floor(b - 0.01), n - 1))
            near_ends = {
                j
                for e in (a, b)
                for j in range(max(math.ceil(e - 0.01), 0), min(math.floor(e + 0.01), n - 1) + 1)
            }
            inside = [j for j in near_ends if abs(_wrap(fan[j] - centre)) <= limit]
            if inner[0] <= inner[1]:
                inside += inner
            if inside:
                spans.append((min(inside), max(inside)))
        return spans

    def _may_face(self, dx: float, dy: float, r: float, yaw: float) -> bool:
        """Whether a beam may point at the thing of radius ``r`` at ``(dx, dy)`` from the
        laser (the test of ``_beams_towards_unknown``, loosened by a rounding margin):
        False when the fan's nearest edge is more than the thing's half-width away."""
        d, reach = math.hypot(dx, dy), r + self._slop
        if d <= reach:
            return True
        off = _wrap(math.atan2(dy, dx) - yaw)
        half = math.asin(min(reach / d, 1.0))
        return abs(off) - 0.5 * self.config.fov_rad <= half + _ANGLE_EPS + 1e-6


def _laser_origin(pose: Pose) -> np.ndarray:
    """Where the laser of a robot at ``pose`` stands, world xy (m)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return np.array([pose.x + LASER_MOUNT_M * c, pose.y + LASER_MOUNT_M * s])


def _no_beams(t: float, max_range: float) -> Scan:
    """A scan of no beams (nothing unknown in reach)."""
    empty = np.zeros(0)
    return Scan(
        time=float(t),
        origins=np.zeros((0, 2)),
        bearings=empty,
        ranges=empty,
        hit=np.zeros(0, bool),
        points=np.zeros((0, 2)),
        geoms=np.zeros(0, int),
        max_range=max_range,
    )


class KinematicFollowing:
    """The navigator's following part on the planar simulator: the path follower with
    its acceleration limits, no avoidance filter, no turn guard."""

    def __init__(self, own_map: OwnMap, config: NavigatorConfig) -> None:
        self.own_map = own_map
        self.follower = PathFollower(config.follower)
        self.avoidance = None

    def see_laser(self, scan: Scan, pose: Pose) -> np.ndarray:
        """Per hit of ``scan``: is it on the map?"""
        return self.own_map.is_known(scan.points[scan.hit])

    def see_sonar(self, scan: Scan, pose: Pose) -> None:
        """No sonars on the planar simulator."""

    def drive(self, pose: Pose, dt: float) -> Command:
        return self.follower.step(pose, dt)

    def rest(self, dt: float) -> Command:
        return self.follower.limit(0.0, 0.0, dt)

    def guard(self, before: Command, command: Command, pose: Pose, dt: float) -> Command:
        return command


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
