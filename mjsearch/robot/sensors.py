"""Laser and sonar range sensing by ray casting, at the sensors' own rate.

The P3-DX carries a SICK LMS200-style laser (a 180° fan in the ``laser`` site's xy
plane, 8 m) and a ring of 16 sonars (one ``sonar_<i>`` site each, beam along the
site's +x, a narrow beam, about 5 m); see ``models/p3dx/README.md``. They are not
MuJoCo sensors evaluated every physics step: :class:`RangeSensors` casts their rays
when a sample is due (defaults: laser 10 Hz, sonar ring 5 Hz), from the sites' current
frames: the laser fan with one ``mujoco.mj_multiRay`` call, the sonars with
``mujoco.mj_ray`` per beam (``mj_multiRay`` spends about 17 µs on every geom of the
world before its first ray, which 16 origins would pay 16 times;
``scripts/benchmarks/navigation.py``).

What a beam sees: every geom in a *collidable group* of the model (a geom group that
holds at least one geom with ``contype`` or ``conaffinity`` set: walls, furniture,
obstacles, targets and the other robots' collision geoms in the bundled worlds; the
robots' visual-only group is skipped) except the robot's own ``base_link`` body
(``bodyexclude``; no beam meets its wheels or head) and the floor (the geom named
``floor``, met only by a tilted beam far away). MuJoCo also skips geoms whose
rgba alpha is 0.

Units: metres, seconds, radians; angles counter-clockwise from the world +x axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsearch.planning.portable_math import atan2
from mjsearch.robot.model import BASE_BODY, LASER_FOV_RAD, LASER_RANGE_M, LASER_SITE, SONAR_SITES

_NGROUP = 6  # mjNGROUP


@dataclass(frozen=True, kw_only=True)
class LaserConfig:
    """The scanning laser.

    Attributes:
        beams: rays per scan, evenly spread over ``fov_rad`` (181: one per degree).
        fov_rad: fan width, centred on the laser site's +x axis.
        range_m: largest range; beams that meet nothing nearer report this.
        rate_hz: scans per second.
    """

    beams: int = 181
    fov_rad: float = LASER_FOV_RAD
    range_m: float = LASER_RANGE_M
    rate_hz: float = 10.0


@dataclass(frozen=True, kw_only=True)
class SonarConfig:
    """The sonar ring: each transducer's beam is one ray on its axis, or a cone of a
    few rays of which the nearest hit counts.

    Attributes:
        range_m: largest range.
        cone_rad: full width of each transducer's cone.
        rays_per_sonar: rays spread over the cone (1: the axis only, the default; ARIA's
            axes leave 20° between neighbours, the laser covers the front).
        rate_hz: ring readings per second. A real P3-DX fires a ring's transducers
            one after another, so each reads only a few times a second; 5 Hz for the
            whole ring is no slower than that.
    """

    range_m: float = 5.0
    cone_rad: float = math.radians(20.0)
    rays_per_sonar: int = 1
    rate_hz: float = 5.0


@dataclass(frozen=True, eq=False)
class Scan:
    """One reading of a range sensor, in the world frame.

    Attributes:
        time: simulation time of the reading, s.
        origins: ``(n, 2)`` world xy where each beam starts, m.
        bearings: ``(n,)`` world direction of each beam, rad.
        ranges: ``(n,)`` distance to the first hit, m (``max_range`` where none).
        hit: ``(n,)`` bool, the beam met a geom within range.
        points: ``(n, 2)`` world xy of the hits, m (NaN where ``hit`` is False).
        geoms: ``(n,)`` id of the geom hit, -1 where none.
        max_range: the sensor's range, m.
    """

    time: float
    origins: np.ndarray
    bearings: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray
    points: np.ndarray
    geoms: np.ndarray
    max_range: float


def collidable_groups(model: mujoco.MjModel) -> np.ndarray:
    """The ``geomgroup`` mask (6 × uint8) of groups that hold a collidable geom."""
    mask = np.zeros(_NGROUP, dtype=np.uint8)
    collides = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
    groups = np.clip(model.geom_group[collides], 0, _NGROUP - 1)
    mask[np.unique(groups)] = 1
    return mask


class RangeSensors:
    """The laser and sonars of one robot.

    All ids are resolved once, here. Call :meth:`poll` as often as you like (e.g.
    every control tick): it samples each sensor only when its period has passed, and
    :attr:`laser` / :attr:`sonar` hold the latest readings.

    Args:
        model: the compiled model holding the robot.
        prefix: the robot's name prefix, e.g. ``"robot_0/"``.
        laser: laser settings.
        sonar: sonar settings.
        geomgroup: 6 flags, which geom groups the beams see; default
            :func:`collidable_groups`.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        prefix: str,
        *,
        laser: LaserConfig = LaserConfig(),
        sonar: SonarConfig = SonarConfig(),
        geomgroup: np.ndarray | None = None,
    ) -> None:
        self.model = model
        self.laser_config = laser
        self.sonar_config = sonar
        self.body = model.body(prefix + BASE_BODY).id
        self.laser_site = model.site(prefix + LASER_SITE).id
        self.sonar_sites = np.array([model.site(prefix + s).id for s in SONAR_SITES])
        self.geomgroup = (
            collidable_groups(model)
            if geomgroup is None
            else np.asarray(geomgroup, dtype=np.uint8).reshape(_NGROUP)
        )
        self.floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        # Laser beams in the laser site's frame, (beams, 3): the fan in its xy plane.
        self._laser_fan = np.linspace(-0.5 * laser.fov_rad, 0.5 * laser.fov_rad, laser.beams)
        self._laser_dirs = _planar_dirs(self._laser_fan)
        # Sonar beams in the base body's frame (the sites are fixed on it), (16 * k, 3).
        if np.any(model.site_bodyid[self.sonar_sites] != self.body):
            raise ValueError(f"RangeSensors: the sonar sites of {prefix!r} must sit on {BASE_BODY}")
        k = sonar.rays_per_sonar
        offsets = np.linspace(-0.5 * sonar.cone_rad, 0.5 * sonar.cone_rad, k) if k > 1 else [0.0]
        cone = _planar_dirs(np.asarray(offsets, dtype=float))
        dirs = []
        for s in self.sonar_sites:
            site_rot = np.empty(9)
            mujoco.mju_quat2Mat(site_rot, model.site_quat[s])
            dirs.append(cone @ site_rot.reshape(3, 3).T)
        dirs = np.concatenate(dirs)
        self._sonar_shape = (len(self.sonar_sites), k)
        self._sonar_body_dirs = dirs
        self._sonar_origins = model.site_pos[self.sonar_sites].copy()
        self._sonar_dist = np.empty(len(dirs))
        self._sonar_geomid = np.empty(len(dirs), dtype=np.int32)
        self._one_geom = np.empty(1, dtype=np.int32)
        self._geomid = np.empty(laser.beams, dtype=np.int32)
        self._dist = np.empty(laser.beams)
        self._dirs = np.empty((laser.beams, 3))
        self._next_laser = -math.inf
        self._next_sonar = -math.inf
        self._sonar_phase = 0.5 / sonar.rate_hz  # the ring fires between laser scans
        # A sample is due within one physics step of its time: control ticks fall on
        # whole steps (12 or 13 steps of 4 ms make a 20 Hz tick).
        self._tolerance = float(model.opt.timestep)
        self.laser: Scan | None = None
        self.sonar: Scan | None = None

    # -- sampling at the sensors' rates ------------------------------------------------
    def poll(self, data: mujoco.MjData) -> tuple[bool, bool]:
        """Sample whichever sensor is due at ``data.time``; ``(laser, sonar)`` sampled.

        The laser is due at its first poll and every ``1 / rate_hz`` after; the sonar
        ring half a period later, so the two do not load the same control tick.
        """
        t = data.time
        tol = self._tolerance
        new_laser = t >= self._next_laser - tol
        if new_laser:
            self.laser = self.sample_laser(data)
            self._next_laser = _next_time(self._next_laser, t, self.laser_config.rate_hz, tol)
        if self._next_sonar == -math.inf:
            self._next_sonar = t + self._sonar_phase
        new_sonar = t >= self._next_sonar - tol
        if new_sonar:
            self.sonar = self.sample_sonar(data)
            self._next_sonar = _next_time(self._next_sonar, t, self.sonar_config.rate_hz, tol)
        return new_laser, new_sonar

    def laser_rays(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """The laser's rays now: origin ``(3,)`` and unit directions ``(beams, 3)``,
        world frame."""
        self._check_kinematics(data)
        rot = data.site_xmat[self.laser_site].reshape(3, 3)
        return data.site_xpos[self.laser_site].copy(), self._laser_dirs @ rot.T

    def sonar_rays(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """The sonars' rays now: origins and unit directions, both ``(16 * k, 3)``
        (``k`` rays per transducer, transducer-major), world frame."""
        self._check_kinematics(data)
        rot = data.xmat[self.body].reshape(3, 3)
        origins = data.xpos[self.body] + self._sonar_origins @ rot.T
        k = self.sonar_config.rays_per_sonar
        return np.repeat(origins, k, axis=0), self._sonar_body_dirs @ rot.T

    def sample_laser(self, data: mujoco.MjData) -> Scan:
        """Cast the laser fan now (positions from ``data``'s last kinematics)."""
        cfg = self.laser_config
        self._check_kinematics(data)
        rot = data.site_xmat[self.laser_site]
        origin = data.site_xpos[self.laser_site].copy()
        dirs = np.matmul(self._laser_dirs, rot.reshape(3, 3).T, out=self._dirs)
        dist, geomid = self._dist, self._geomid
        mujoco.mj_multiRay(
            self.model,
            data,
            origin,
            dirs.reshape(-1),
            self.geomgroup,
            1,
            self.body,
            geomid,
            dist,
            None,
            len(dirs),
            cfg.range_m,
        )
        bearings = self._laser_fan + math.atan2(rot[3], rot[0])
        return self._scan(data.time, origin, dirs, bearings, dist, geomid, cfg.range_m)

    def sample_sonar(self, data: mujoco.MjData) -> Scan:
        """Read the 16 sonars now (``mj_ray`` per beam): per transducer the nearest of
        its cone's rays."""
        cfg = self.sonar_config
        m, k = self._sonar_shape
        origins, dirs = self.sonar_rays(data)
        dist, geomid, one = self._sonar_dist, self._sonar_geomid, self._one_geom
        model, geomgroup, body = self.model, self.geomgroup, self.body
        for j in range(m * k):
            dist[j] = mujoco.mj_ray(model, data, origins[j], dirs[j], geomgroup, 1, body, one)
            geomid[j] = one[0]
        if k > 1:
            far = np.where((dist < 0) | (geomid < 0), np.inf, dist).reshape(m, k)
            pick = np.arange(m) * k + np.argmin(far, axis=1)
            origins, dirs, dist, geomid = origins[pick], dirs[pick], dist[pick], geomid[pick]
        bearings = atan2(dirs[:, 1], dirs[:, 0])
        return self._scan(data.time, origins, dirs, bearings, dist, geomid, cfg.range_m)

    def _check_kinematics(self, data: mujoco.MjData) -> None:
        if data.xmat[self.body, 0] == 0.0 and not data.xmat[self.body].any():
            raise ValueError(
                "RangeSensors: the robot's frame is not computed yet (data.xmat is zero); "
                "call mujoco.mj_forward(model, data) or step once before sampling"
            )

    def _scan(self, time, origins, dirs, bearings, dist, geomid, max_range) -> Scan:
        """A :class:`Scan` from raw ray results (misses and floor hits → no hit)."""
        n = len(dirs)
        hit = geomid >= 0
        hit &= dist >= 0
        hit &= dist <= max_range
        if self.floor >= 0:
            hit &= geomid != self.floor
        ranges = np.where(hit, dist, max_range)
        start = np.empty((n, 2))
        start[:] = origins[..., :2]  # one origin for all beams, or one per beam
        points = dirs[:, :2] * ranges[:, None]
        points += start
        points[~hit] = np.nan
        bearings = bearings + math.pi
        np.mod(bearings, 2.0 * math.pi, out=bearings)
        bearings -= math.pi
        return Scan(
            time=float(time),
            origins=start,
            bearings=bearings,
            ranges=ranges,
            hit=hit,
            points=points,
            geoms=np.where(hit, geomid, -1),
            max_range=float(max_range),
        )


def _planar_dirs(angles: np.ndarray) -> np.ndarray:
    a = np.asarray(angles, dtype=float)
    return np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)


def _next_time(scheduled: float, now: float, rate_hz: float, tolerance: float) -> float:
    """The next sample time: one period after the last scheduled one (so the rate holds
    on average), or one period from now after a gap."""
    period = 1.0 / rate_hz
    nxt = scheduled + period
    return nxt if nxt > now + tolerance else now + period
