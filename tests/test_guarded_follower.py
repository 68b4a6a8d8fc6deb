"""Following with avoidance and the turn guard (no MuJoCo: scans made by hand).

Pinned: only returns near the robot count; a return off the map close by stops a turn
in place (hold still); a wall of the map that close makes the robot creep straight
away from it, only where the sonars behind (or the laser ahead) read free, else hold
still; the guard leaves commands that are not tight turns alone and replaces a tight
one with an acceleration limit applied once, from the last tick's command; a return
off the map ahead bends the path follower's course.
"""

from __future__ import annotations

import math

import numpy as np

from mjsearch.planning.grid import GridMap
from mjsearch.robot.follower import Command, Pose
from mjsearch.robot.guarded_follower import GuardedFollower
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.sensors import Scan

HERE = Pose(5.0, 5.0, 0.0)
DT = 0.05


def _follower(wall_cols=()) -> GuardedFollower:
    """A 10 m x 10 m map (5 cm cells), with walls (whole columns) at ``wall_cols``."""
    occupied = np.zeros((200, 200), dtype=bool)
    for col in wall_cols:
        occupied[:, col] = True
    return GuardedFollower(OwnMap(GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3)))


def _scan(beams: int, hits=(), max_range: float = 8.0) -> Scan:
    """A scan from ``HERE`` whose first beams meet ``hits`` (world xy); the rest read
    their full range."""
    ranges = np.full(beams, max_range)
    hit = np.zeros(beams, dtype=bool)
    points = np.full((beams, 2), np.nan)
    for k, p in enumerate(hits):
        hit[k], points[k] = True, p
        ranges[k] = math.dist(p, (HERE.x, HERE.y))
    origins = np.tile([HERE.x, HERE.y], (beams, 1))
    return Scan(0.0, origins, np.zeros(beams), ranges, hit, points, np.full(beams, -1), max_range)


def test_nothing_near_lets_the_turn_go_on():
    guarded = _follower()
    assert guarded.turn_instead(HERE) is None
    known = guarded.see_laser(_scan(181, [(7.0, 5.0)]), HERE)  # 2 m off: out of reach
    assert not known.any()
    assert guarded.turn_instead(HERE) is None


def test_a_return_off_the_map_close_by_holds_the_turn():
    guarded = _follower()
    known = guarded.see_laser(_scan(181, [(5.3, 5.0)]), HERE)
    assert not known.any()
    assert guarded.turn_instead(HERE) == (0.0, 0.0)
    guarded = _follower()
    guarded.see_sonar(_scan(16, [(5.0, 4.7)], max_range=5.0), HERE)  # the sonars count too
    assert guarded.turn_instead(HERE) == (0.0, 0.0)


def test_a_wall_ahead_backs_the_robot_off_only_where_the_sonars_behind_are_free():
    guarded = _follower(wall_cols=[106])  # x 5.30-5.35 m: 0.3 m ahead, no ray hits it
    assert guarded.turn_instead(HERE) == (0.0, 0.0)  # no sonar reading yet
    guarded.see_sonar(_scan(16, max_range=5.0), HERE)
    assert guarded.turn_instead(HERE) == (-guarded.config.creep_speed_mps, 0.0)
    close_behind = _scan(16, max_range=5.0)
    close_behind.ranges[10:14] = 0.2
    guarded.see_sonar(close_behind, HERE)
    assert guarded.turn_instead(HERE) == (0.0, 0.0)


def test_a_wall_behind_moves_the_robot_ahead_where_the_laser_is_free():
    guarded = _follower(wall_cols=[93])  # x 4.65-4.70 m: 0.3 m behind
    assert guarded.turn_instead(HERE) == (0.0, 0.0)
    guarded.see_laser(_scan(181), HERE)
    assert guarded.turn_instead(HERE) == (guarded.config.creep_speed_mps, 0.0)


def test_the_guard_limits_a_replaced_turn_once_and_leaves_others_alone():
    guarded = _follower()
    guarded.see_laser(_scan(181, [(5.3, 5.0)]), HERE)
    straight = Command(0.5, 0.0)
    assert guarded.guard(straight, straight, HERE, DT) is straight
    follower = guarded.follower
    follower.command = before = Command(0.0, 1.0)
    tight = follower.limit(0.0, 1.5, DT)
    step = follower.config.max_angular_accel_radps2 * DT
    assert tight.omega == 1.0 + step
    sent = guarded.guard(before, tight, HERE, DT)
    assert sent.omega == 1.0 - step and sent.v == 0.0
    assert follower.command is sent
    free = _follower()  # nothing near: the tight turn goes on
    assert free.guard(before, tight, HERE, DT) is tight


def test_a_return_ahead_bends_the_course():
    omegas = []
    for post in ([], [(6.0, 5.0), (6.0, 5.05), (6.0, 4.95)]):
        guarded = _follower()
        guarded.see_laser(_scan(181, post), HERE)
        guarded.follower.follow(np.array([[5.0, 5.0], [9.0, 5.0]]))
        guarded.follower.command = Command(0.3, 0.0)
        omegas.append(guarded.drive(HERE, DT).omega)
    assert omegas[0] == 0.0 and omegas[1] != 0.0
    rest = _follower()
    rest.follower.command = Command(0.3, 0.0)
    assert rest.rest(DT).v < 0.3
