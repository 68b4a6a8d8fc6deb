"""The planar laser hands the navigator only what marking takes: hits off its map."""

from __future__ import annotations

import math

import numpy as np

from mjsearch.planning.grid import GridMap
from mjsearch.planning.raycast import RayGrid
from mjsearch.robot.follower import Pose
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.sensors import LaserConfig
from mjsearch.sim.planar_body import LASER_MOUNT_M, PlanarLaser
from mjsearch.world.rasterize import rasterize

RES = 0.05
TARGET = (2.0, 1.5, 0.15)  # x, y, radius (m): on the true map, not on the prior


def _room() -> tuple[OwnMap, RayGrid]:
    """A 3 m square room walled on the prior; the truth adds the target's disc."""
    walls = np.zeros((60, 60), dtype=bool)
    walls[:2, :] = walls[-2:, :] = walls[:, :2] = walls[:, -2:] = True
    prior = GridMap((0.0, 0.0), RES, walls, 0.25)
    disc = rasterize([("disc", *TARGET)], walls.shape, (0.0, 0.0), RES)
    return OwnMap(prior, NavigatorConfig()), RayGrid(walls | disc, (0.0, 0.0), RES)


def _outline() -> np.ndarray:
    a = np.linspace(0.0, 2.0 * math.pi, 16, endpoint=False)
    return np.stack([TARGET[0] + TARGET[2] * np.cos(a), TARGET[1] + TARGET[2] * np.sin(a)], 1)


def _laser(own_map: OwnMap, truth: RayGrid) -> PlanarLaser:
    laser = PlanarLaser(truth, [TARGET], [_outline()], LaserConfig(), reach_m=5.0)
    laser.own_map = own_map
    return laser


def _every_beam(truth: RayGrid, pose: Pose, laser: PlanarLaser):
    """The whole fan cast from ``pose``: (points of the hits, their ranges)."""
    origin = np.array(
        [pose.x + LASER_MOUNT_M * math.cos(pose.yaw), pose.y + LASER_MOUNT_M * math.sin(pose.yaw)]
    )
    bearings = pose.yaw + laser.fan
    ranges = truth.ranges(origin, bearings, 5.0)
    hit = np.isfinite(ranges)
    dirs = np.stack([np.cos(bearings[hit]), np.sin(bearings[hit])], axis=1)
    return origin + dirs * ranges[hit][:, None], ranges[hit]


def test_a_scan_holds_exactly_the_hits_off_the_map_then_none_once_marked() -> None:
    own_map, truth = _room()
    laser = _laser(own_map, truth)
    pose = Pose(0.8, 1.45, 0.1)
    points, ranges = _every_beam(truth, pose, laser)
    off_map = ~own_map.is_known(points)
    assert 0 < off_map.sum() < len(points)  # the target's near side; the walls are mapped

    assert laser.poll(0.0, pose)
    scan = laser.laser
    assert scan.hit.all()
    np.testing.assert_array_equal(scan.points, points[off_map])
    np.testing.assert_array_equal(scan.ranges, ranges[off_map])

    # What marking takes from this scan is what it takes from the whole fan.
    new = own_map.mark_hits(scan.points, scan.ranges, np.zeros(len(scan.ranges), bool), [])
    reference, _ = _room()
    want = reference.mark_hits(points, ranges, reference.is_known(points), [])
    np.testing.assert_array_equal(np.sort(new, axis=0), np.sort(want, axis=0))

    # Now every hit from here is on the map: the next scan is not handed on.
    cast = laser.beams_cast
    assert not laser.poll(0.1, pose)
    assert laser.laser.hit.size == 0 and laser.beams_cast > cast


def test_no_beam_is_cast_at_a_thing_behind_the_laser() -> None:
    own_map, truth = _room()
    laser = _laser(own_map, truth)
    assert not laser.poll(0.0, Pose(0.8, 1.45, math.pi))  # the target behind the fan
    assert laser.beams_cast == 0
    assert laser.poll(0.1, Pose(0.8, 1.45, 0.0))  # turned to face it
    assert laser.beams_cast > 0


def test_rays_stop_past_the_farthest_thing_and_the_scan_is_the_whole_fans() -> None:
    """From anywhere in the room, the scan holds the whole fan's hits off the map, also
    those that graze the target's cells beyond its radius."""
    rng = np.random.default_rng(2)
    reaches = []
    for _ in range(40):
        own_map, truth = _room()
        laser = _laser(own_map, truth)
        pose = Pose(*rng.uniform(0.35, 2.65, 2), rng.uniform(-math.pi, math.pi))
        if math.hypot(pose.x - TARGET[0], pose.y - TARGET[1]) < 0.45:
            continue  # the body would stand on the target
        points, ranges = _every_beam(truth, pose, laser)
        off_map = ~own_map.is_known(points)
        cast = truth.ranges
        truth.ranges = lambda o, b, m, cast=cast: reaches.append(m) or cast(o, b, m)
        handed = laser.poll(0.0, pose)
        assert handed == bool(off_map.any())
        if handed:
            np.testing.assert_array_equal(laser.laser.points, points[off_map])
            np.testing.assert_array_equal(laser.laser.ranges, ranges[off_map])
    # The room's walls lie up to 4 m off, the target within 3 m: rays stop short of 5 m.
    assert reaches and max(reaches) < 3.5


def test_a_thing_just_out_of_reach_whose_cells_are_in_reach_gets_its_beams() -> None:
    own_map, truth = _room()
    # The laser 1 m from the target's centre, facing it; the centre lies just beyond
    # reach + radius, so only its cells' fringe is in reach.
    bearing = math.radians(190.0)
    ox, oy = TARGET[0] + math.cos(bearing), TARGET[1] + math.sin(bearing)
    yaw = bearing + math.pi
    pose = Pose(ox - LASER_MOUNT_M * math.cos(yaw), oy - LASER_MOUNT_M * math.sin(yaw), yaw)
    reach = 1.0 - TARGET[2] - 0.002
    laser = PlanarLaser(truth, [TARGET], [_outline()], LaserConfig(), reach_m=reach)
    laser.own_map = own_map
    points, ranges = _every_beam(truth, pose, laser)
    want = (ranges <= reach) & ~own_map.is_known(points)
    assert want.any()
    assert laser.poll(0.0, pose)
    np.testing.assert_array_equal(laser.laser.points, points[want])


def test_a_laser_far_from_every_thing_skips_them_and_scans_as_a_fresh_one() -> None:
    """Driving towards the target from out of reach: while every thing was out of reach
    by more than the laser has moved since, the checks are skipped; every poll hands on
    what a laser without that memory hands on."""
    own_map, truth = _room()
    reach = 1.0
    laser = PlanarLaser(truth, [TARGET], [_outline()], LaserConfig(), reach_m=reach)
    laser.own_map = own_map
    faced = 0
    for k, x in enumerate(np.arange(0.3, 1.5, 0.04)):
        pose = Pose(float(x), 1.5, 0.0)
        fresh = PlanarLaser(truth, [TARGET], [_outline()], LaserConfig(), reach_m=reach)
        fresh.own_map = own_map
        t = 0.1 * k
        assert laser.poll(t, pose) == fresh.poll(t, pose)
        if fresh.laser.hit.size:
            faced += 1
            np.testing.assert_array_equal(laser.laser.points, fresh.laser.points)
    assert faced > 0  # it came within reach

    class Looks(list):  # counts the passes over the things
        passes = 0

        def __iter__(self):
            Looks.passes += 1
            return super().__iter__()

    skipped = PlanarLaser(truth, [TARGET], [_outline()], LaserConfig(), reach_m=reach)
    skipped._things = Looks(skipped._things)
    skipped.poll(0.0, Pose(0.3, 1.5, 0.0))  # 1.7 m off: out of reach by 0.5 m
    skipped.poll(0.1, Pose(0.5, 1.5, 0.0))  # 0.2 m nearer: still out, not looked at
    assert Looks.passes == 1
    skipped.poll(0.2, Pose(1.0, 1.5, 0.0))  # 0.7 m from where it looked: looks again
    assert Looks.passes == 2 and skipped.beams_cast > 0


def test_the_beams_towards_an_arc_are_those_every_beam_s_own_angle_gives() -> None:
    """The fan's beams within ``limit`` of a direction, found from the arc's ends, are
    the beams whose own wrapped angle passes: arcs of every width and direction, ends
    on a beam's angle and a rounding off it, fans of several sizes."""
    rng = np.random.default_rng(7)
    for beams, fov in ((181, math.pi), (181, math.radians(240)), (361, 6.27), (7, 1.0)):
        laser = PlanarLaser(
            RayGrid(np.zeros((2, 2), bool), (0.0, 0.0), RES),
            [],
            [],
            LaserConfig(beams=beams, fov_rad=fov),
            reach_m=5.0,
        )
        for _ in range(3000):
            centre = float(rng.uniform(-12.0, 12.0))
            on_a_beam = abs(laser.fan[rng.integers(beams)] - centre) + rng.uniform(-1e-12, 1e-12)
            limit = float(rng.choice([rng.uniform(0.0, 0.5), rng.uniform(0.0, 3.3), on_a_beam]))
            off = np.abs((laser.fan - centre + math.pi) % (2.0 * math.pi) - math.pi)
            spans = laser._fan_span(centre, limit)
            got = sorted({j for lo, hi in spans for j in range(lo, hi + 1)})
            assert got == np.flatnonzero(off <= limit).tolist(), (beams, centre, limit)
