"""Robot navigation in MuJoCo: sensors, follower, avoidance, and the navigator's behaviour.

Pinned: the laser and sonars see walls and the other robots but never their own robot,
and sample at their own rate; the follower turns in place first, respects its speed and
acceleration limits and stops within its tolerance; the avoidance filter keeps the
target direction when it is free and turns away from what is in the way. In MuJoCo
(office_25, physics at 4 ms, control at 20 Hz): one robot tours every region (travel to
each entry point, then its whole coverage plan) without touching a wall or furniture,
each leg within 1.3x its planned time; an obstacle unknown to the robot is seen,
marked, replanned around (PathBlocked) and never touched; two robots pass through one
door in opposite directions, or meet head-on in a corridor, without touching; a robot
pushing against something it cannot see reports Stuck within the set time. The
navigator's bookkeeping: the turn guard changes the yaw rate by at most the angular
acceleration limit per tick (and guards no stop); whole-map fields go to the cache the
navigator is given; a coverage viewpoint whose replan fails is still swept; replans
keep the goal near the one requested; planning to a goal tells "already there" from
"unreachable".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import pytest

from mjsearch.planning.grid import GridMap
from mjsearch.planning.regions import build_tables
from mjsearch.planning.wavefront import (
    DistanceFieldCache,
    extract_path,
    is_prepared,
    simplify_path,
)
from mjsearch.robot import navigator
from mjsearch.robot.avoidance import AvoidanceConfig, VectorFieldHistogram
from mjsearch.robot.drive import body_twist
from mjsearch.robot.follower import Command, FollowerConfig, Mode, PathFollower, Pose
from mjsearch.robot.model import BASE_BODY, LASER_RANGE_M, ROBOT_RADIUS_M
from mjsearch.robot.navigator import (
    Arrived,
    CoverageDone,
    Navigator,
    NavigatorConfig,
    PathBlocked,
    Stuck,
    Unreachable,
    link,
)
from mjsearch.robot.sensors import RangeSensors
from mjsearch.world.attach import attach_robot
from mjsearch.world.semantics import load_world, read_semantics

CONTROL_HZ = 20.0
TIME_RATIO = 1.3
SPEED = 0.5  # m/s, the planner's nominal speed (ViewModel.speed_mps)
TURN_RATE = math.pi / 2  # rad/s, ViewModel.turn_rate_radps


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


# -- a small simulation harness ------------------------------------------------------------
class Sim:
    """A compiled world with navigators, stepped at the control rate, with contact checks.

    Every tick, contacts between a robot geom and a ``wall/``, ``furniture/`` or
    ``obstacle/`` geom, and between two robots, are counted by kind.
    """

    def __init__(self, spec: mujoco.MjSpec, path, poses, config: NavigatorConfig | None = None):
        config = config or NavigatorConfig()
        for k, (x, y, yaw) in enumerate(poses):
            attach_robot(spec, k, x, y, yaw)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.world = read_semantics(self.model, path)
        self.grid = self.world.grid(robot_radius=ROBOT_RADIUS_M)
        self.navs = [
            Navigator(self.model, self.data, f"robot_{k}/", self.grid, config)
            for k in range(len(poses))
        ]
        link(self.navs)
        self.t0, self.ticks = self.data.time, 0
        m = self.model
        bases = [m.body(f"robot_{k}/{BASE_BODY}").id for k in range(len(poses))]
        root = m.body_rootid[m.geom_bodyid]
        self.robot_of = np.full(m.ngeom, -1)
        for k, b in enumerate(bases):
            self.robot_of[root == b] = k
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(m.ngeom)]
        self.kind = np.array([n.split("/")[0] if "/" in n else "" for n in names])
        self.contacts: dict[str, int] = {"wall": 0, "furniture": 0, "obstacle": 0, "robot": 0}
        self.events = []

    def tick(self) -> list:
        events = []
        for nav in self.navs:
            events += nav.update()
        self.ticks += 1
        _step_to(self.model, self.data, self.t0 + self.ticks / CONTROL_HZ)
        if self.data.ncon:
            self._count_contacts()
        self.events += events
        return events

    def _count_contacts(self) -> None:
        g = self.data.contact.geom[: self.data.ncon]
        ra, rb = self.robot_of[g[:, 0]], self.robot_of[g[:, 1]]
        both = (ra >= 0) & (rb >= 0) & (ra != rb)
        self.contacts["robot"] += int(both.sum())
        for side, other in ((ra, g[:, 1]), (rb, g[:, 0])):
            for kind in ("wall", "furniture", "obstacle"):
                self.contacts[kind] += int(((side >= 0) & (self.kind[other] == kind)).sum())

    def run(self, done: Callable[[list], bool], limit_s: float) -> float:
        """Tick until ``done(events of the tick)`` or ``limit_s`` of sim time; elapsed s."""
        start = self.data.time
        while self.data.time - start < limit_s:
            if done(self.tick()):
                break
        return self.data.time - start


def _step_to(model: mujoco.MjModel, data: mujoco.MjData, t: float) -> None:
    """Physics steps up to time ``t`` (s): 12 or 13 steps of 4 ms per 20 Hz tick."""
    mujoco.mj_step(model, data, nstep=max(int(round((t - data.time) / model.opt.timestep)), 1))


def _of(kind, robot=None):
    return lambda events: any(
        isinstance(e, kind) and (robot is None or e.robot == robot) for e in events
    )


# -- sensors ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def office():
    world = load_world("office_25")
    return world, world.grid(robot_radius=ROBOT_RADIUS_M)


def test_laser_sees_walls_and_the_other_robot_never_itself(office):
    world, _ = office
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.3, 0.0)
    attach_robot(spec, 1, 4.0, 5.3, 0.0)  # 2 m ahead, its rear towards robot 0
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sensors = RangeSensors(model, "robot_0/")
    laser = sensors.sample_laser(data)
    assert laser.ranges.shape == (181,) and laser.points.shape == (181, 2)
    root = model.body_rootid[model.geom_bodyid]
    own = model.body("robot_0/base_link").id
    other = model.body("robot_1/base_link").id
    hit_roots = root[laser.geoms[laser.hit]]
    assert not (hit_roots == own).any()
    # The centre beam meets robot 1's rear face: 2 m - laser offset 0.1925 - rear 0.2675.
    centre = 90
    assert root[laser.geoms[centre]] == other
    assert laser.ranges[centre] == pytest.approx(2.0 - 0.1925 - 0.2675, abs=2e-3)
    # Beams to the side meet the corridor walls (y = 4.4 and 6.2, 0.05 thick).
    assert laser.ranges[0] == pytest.approx(5.3 - 4.45, abs=2e-3)  # -90 deg: right
    assert laser.ranges[-1] == pytest.approx(6.15 - 5.3, abs=2e-3)  # +90 deg: left
    np.testing.assert_allclose(
        laser.points[laser.hit],
        laser.origins[laser.hit]
        + laser.ranges[laser.hit, None]
        * np.stack([np.cos(laser.bearings), np.sin(laser.bearings)], 1)[laser.hit],
        atol=1e-9,
    )
    assert (laser.ranges <= LASER_RANGE_M).all()
    # Sonars: narrow beams (one ray on each ARIA axis), so closer: robot 1 0.9 m ahead.
    qadr = model.jnt_qposadr[model.joint("robot_1/base_free").id]
    data.qpos[qadr] = 2.9
    mujoco.mj_forward(model, data)
    sonar = sensors.sample_sonar(data)
    assert sonar.ranges.shape == (16,)
    assert not (root[sonar.geoms[sonar.hit]] == own).any()
    # The two front sonars (+-10 deg) meet robot 1's rear face; robot 1's rear ones
    # (+-170 deg) meet robot 0's front face: 0.9 - 0.2724 - 0.1875 m along x.
    assert (root[sonar.geoms[[3, 4]]] == other).all()
    rear = RangeSensors(model, "robot_1/").sample_sonar(data)
    assert (root[rear.geoms[[11, 12]]] == own).all()
    gap = 0.9 - 0.2724 - 0.1875
    np.testing.assert_allclose(rear.ranges[[11, 12]], gap / math.cos(math.radians(10)), atol=2e-3)


def test_sensors_sample_at_their_own_rate(office):
    world, _ = office
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.3, 0.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    sensors = RangeSensors(model, "robot_0/")
    with pytest.raises(ValueError, match="mj_forward"):
        sensors.poll(data)
    mujoco.mj_forward(model, data)
    laser_scans = sonar_scans = 0
    for k in range(1, 41):  # 2 s of control ticks at 20 Hz
        new_laser, new_sonar = sensors.poll(data)
        laser_scans += new_laser
        sonar_scans += new_sonar
        _step_to(model, data, k / CONTROL_HZ)
    assert laser_scans == round(2.0 * sensors.laser_config.rate_hz) == 20
    assert sonar_scans == round(2.0 * sensors.sonar_config.rate_hz) == 10


# -- follower and avoidance (no physics) ----------------------------------------------------
def _drive(follower: PathFollower, pose: Pose, dt: float, seconds: float):
    """Integrate the unicycle under the follower's commands; the trace of commands."""
    trace = []
    for _ in range(int(seconds / dt)):
        cmd = follower.step(pose, dt)
        trace.append((pose, cmd))
        yaw = pose.yaw + cmd.omega * dt
        pose = Pose(pose.x + cmd.v * math.cos(yaw) * dt, pose.y + cmd.v * math.sin(yaw) * dt, yaw)
        if follower.done and abs(cmd.v) < 1e-9 and abs(cmd.omega) < 1e-9:
            break
    return pose, trace


def test_follower_turns_in_place_first_and_respects_its_limits():
    cfg = FollowerConfig()
    dt = 1.0 / CONTROL_HZ
    follower = PathFollower(cfg)
    follower.follow(np.array([[0.0, 0.0], [0.0, -2.0], [2.0, -2.0]]))  # first leg: 90 deg right
    pose, trace = _drive(follower, Pose(0.0, 0.0, 0.0), dt, 30.0)
    assert math.hypot(pose.x - 2.0, pose.y + 2.0) < cfg.goal_tolerance_m
    assert follower.done
    cmds = [c for _, c in trace]
    # It turns in place before it moves: no forward speed while the error is above 45 deg.
    for p, c in trace[:10]:
        if abs(_wrap(-math.pi / 2 - p.yaw)) > cfg.turn_in_place_rad:
            assert c.v == 0.0
    v = np.array([c.v for c in cmds])
    w = np.array([c.omega for c in cmds])
    assert v.max() <= cfg.cruise_speed_mps + 1e-9 and v.min() >= 0.0
    assert np.abs(w).max() <= cfg.turn_rate_radps + 1e-9
    assert np.abs(np.diff(np.r_[0.0, v])).max() <= cfg.max_accel_mps2 * dt + 1e-9
    assert np.abs(np.diff(np.r_[0.0, w])).max() <= cfg.max_angular_accel_radps2 * dt + 1e-9
    # Nominal time: 4 m at 0.5 m/s + 180 deg of turns at 90 deg/s = 10 s.
    assert len(trace) * dt < 1.3 * 10.0


def test_follower_turn_to_and_sweeps_beyond_pi():
    dt = 1.0 / CONTROL_HZ
    follower = PathFollower()
    follower.turn_to(-2.5)  # from 2.5 rad: the short way is through pi (+1.28 rad)
    pose, trace = _drive(follower, Pose(1.0, 1.0, 2.5), dt, 10.0)
    assert abs(_wrap(pose.yaw + 2.5)) < math.radians(3)
    assert all(c.omega >= -1e-9 for _, c in trace)
    assert (pose.x, pose.y) == (1.0, 1.0)
    follower.sweep(0.0, 1.5 * math.pi)
    start_yaw = pose.yaw
    pose, trace = _drive(follower, pose, dt, 20.0)
    turned = sum(c.omega * dt for _, c in trace)
    assert turned == pytest.approx(abs(_wrap(0.0 - start_yaw)) + 1.5 * math.pi, abs=0.08)
    assert abs(_wrap(pose.yaw - 1.5 * math.pi)) < math.radians(3)


def test_avoidance_keeps_free_target_and_turns_away_from_obstacles():
    vfh = VectorFieldHistogram(AvoidanceConfig())
    free = vfh.steer(0.2, np.zeros((0, 2)))
    assert free.bearing == pytest.approx(0.2) and free.speed_scale == 1.0 and not free.deviated
    # A post 1 m straight ahead: take a direction that passes it with the clearance.
    post = np.array([[1.0, 0.0], [1.0, 0.05], [1.0, -0.05]])
    s = vfh.steer(0.0, post)
    assert s.deviated and not s.blocked
    assert 1.0 * abs(math.sin(s.bearing)) >= AvoidanceConfig().clearance_m - 1e-9
    assert s.speed_scale == 1.0  # nothing left in the new lane
    # Hemmed in ahead (a half ring 0.8 m away): no acceptable direction, stop.
    ring = 0.8 * np.array([[math.cos(a), math.sin(a)] for a in np.linspace(-1.8, 1.8, 73)])
    assert vfh.steer(0.0, ring).blocked and vfh.steer(0.0, ring).speed_scale == 0.0
    # Closer and closer in the lane ahead (narrow clearance, so it is kept): slower, then 0.
    lane = VectorFieldHistogram(AvoidanceConfig(clearance_m=0.01))
    scales = [lane.steer(0.0, np.array([[d, 0.0]])).speed_scale for d in (1.4, 0.9, 0.4)]
    assert scales[0] == 1.0 and 0.0 < scales[1] < 1.0 and scales[2] == 0.0
    # A mapped wall 0.3 m to the side does not bend a straight path.
    side = np.array([[x, 0.3] for x in np.linspace(-1, 1, 41)])
    assert not vfh.steer(0.0, np.zeros((0, 2)), side).deviated


# -- MuJoCo: the office tour -----------------------------------------------------------------
def _planned_travel(field: np.ndarray, grid, pose: Pose) -> float:
    """Wavefront path length / nominal speed + the first turn / nominal turn rate, s."""
    cell = grid.world_to_cell(pose.x, pose.y)
    path = simplify_path(extract_path(field, cell), grid.free)
    turn = 0.0
    if len(path) > 1:
        x, y = grid.cell_to_world(*path[1])
        turn = abs(_wrap(math.atan2(y - pose.y, x - pose.x) - pose.yaw))
    return float(field[cell]) / SPEED + turn / TURN_RATE


def _planned_coverage(plan, pose: Pose) -> float:
    """The plan's path length / nominal speed + all its turning / nominal turn rate, s.

    Turning counted from the robot's heading at the entry: towards each viewpoint (the
    straight-line direction), to its start heading, its sweep. ``CoveragePlan.turning_rad``
    counts the last two but not the turn away from the previous viewpoint's sweep.
    """
    heading, here = pose.yaw, (pose.x, pose.y)
    turning = 0.0
    for vp in plan.viewpoints:
        if math.hypot(vp.x - here[0], vp.y - here[1]) > 1e-6:
            travel = math.atan2(vp.y - here[1], vp.x - here[0])
            turning += abs(_wrap(travel - heading))
            heading = travel
        turning += abs(_wrap(vp.heading_start - heading)) + vp.sweep
        heading, here = vp.heading_start + vp.sweep, (vp.x, vp.y)
    return plan.path_length_m / SPEED + turning / TURN_RATE


def _navigator_on(office, grid: GridMap) -> Navigator:
    """Robot 0 in office_25 (for its sensors), planning on ``grid`` instead of the world."""
    world, _ = office
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.3, 0.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return Navigator(model, data, "robot_0/", grid)


@pytest.mark.parametrize("prepared", [True, False], ids=["whole map ready", "window first"])
def test_a_short_hop_round_a_long_wall_falls_back_to_the_whole_map(office, prepared):
    # A 12 m x 16 m map (large enough for the planner to keep its precomputation), a
    # wall across it with one gap 8 m to the side: start and goal are 2 m apart
    # through the wall, so the only way is a 16+ m detour, longer than a short hop's
    # first search may go.
    occupied = np.zeros((320, 240), dtype=bool)  # 5 cm cells: 16 m (rows) x 12 m (cols)
    occupied[78:82, :] = True  # the wall at y = 3.9-4.1 m
    occupied[78:82, 215:235] = False  # its gap, x = 10.75-11.75 m
    occupied[310, 5 + int(prepared)] = True  # one map per case: maps are kept by content
    grid = GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3)
    nav = _navigator_on(office, grid)
    start, goal = (3.0, 3.0), (3.0, 5.0)
    if prepared:
        nav.planner.plan(grid, (6.0, 1.0), (6.0, 7.0))  # a long plan prepares the whole map
    assert is_prepared(grid.free) is prepared
    path = nav.planner.plan(grid, start, goal)
    assert path is not None
    length = float(np.sum(np.hypot(*np.diff(path, axis=0).T)))
    assert length > 2 * (11.25 - 3.0)  # out to the gap and back
    cells = np.array(grid.world_to_cell(path[:, 0], path[:, 1])).T
    assert grid.free[cells[:, 0], cells[:, 1]].all()


@pytest.mark.parametrize(("gap_m", "turns"), [(0.31, False), (0.45, True)])
def test_no_spin_next_to_a_wall_corner_the_sensors_miss(office, gap_m, turns):
    # A door jamb's corner can lie between the laser's and the sonars' rays; the map
    # knows it. A spin there (or a turn about as tight) would swing the chassis
    # corner (0.30 m from the rotation centre) into it.
    occupied = np.zeros((320, 240), dtype=bool)
    occupied[:100, 100:102] = True  # a wall end (a jamb) at x = 5.0-5.1 m, y < 5.0 m
    grid = GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3)
    nav = _navigator_on(office, grid)
    here = Pose(5.0 - gap_m, 5.0 + 0.0, 0.0)  # west of the jamb's top corner, facing east
    instead = nav.following.turn_instead(here)
    assert (instead is None) is turns
    if not turns:
        v, omega = instead
        assert omega == 0.0 and v <= 0.0  # backs off (or holds), never spins


def test_one_robot_tours_every_region_without_contact_and_on_time(office):
    """The full tour: spawn → each region's entry → its coverage plan, all 25 regions."""
    world, grid = office
    spawn = world.spawns[0]
    tables = build_tables(
        grid,
        world.region_ids,
        [r.boxes for r in world.regions],
        (spawn.x, spawn.y),
        [r.entry for r in world.regions],
    )
    sim = Sim(world.spec(), world.path, [(spawn.x, spawn.y, spawn.yaw)])
    nav = sim.navs[0]
    legs = []
    for n, plan in enumerate(tables.plans):
        planned = _planned_travel(tables.entry_fields[n], grid, nav.pose)
        nav.go_to(*plan.entry)
        took = sim.run(_of(Arrived), 2 * planned + 10)
        legs.append((f"{plan.region} travel", took, planned))
        assert any(isinstance(e, Arrived) for e in sim.events[-3:]), plan.region
        planned = _planned_coverage(plan, nav.pose)
        nav.run_viewpoints(plan)
        took = sim.run(_of(CoverageDone), 2 * planned + 10)
        legs.append((f"{plan.region} coverage", took, planned))
        assert any(isinstance(e, CoverageDone) for e in sim.events[-3:]), plan.region
    ratios = np.array([took / planned for _, took, planned in legs])
    worst = legs[int(np.argmax(ratios))]
    print(
        f"\n{len(legs)} legs, {sim.data.time:.0f} s simulated: time ratio max {ratios.max():.3f} "
        f"({worst[0]}: {worst[1]:.1f} s vs {worst[2]:.1f} s), mean {ratios.mean():.3f}; "
        f"contacts {sim.contacts}"
    )
    assert sim.contacts["wall"] == 0 and sim.contacts["furniture"] == 0
    assert ratios.max() <= TIME_RATIO, worst
    assert not any(isinstance(e, (Stuck, PathBlocked)) for e in sim.events)


# -- MuJoCo: an obstacle the robot does not know --------------------------------------------
LOOP_WORLD = """
<mujoco model="loop">
  <option timestep="0.004" integrator="implicitfast"/>
  <default><default class="semantic"><site group="5"/></default></default>
  <worldbody>
    <geom name="floor" type="plane" size="10 6 0.1" pos="7 3 0"/>
    <geom name="wall/south" type="box" size="7.1 0.05 0.6" pos="7 -0.05 0.6"/>
    <geom name="wall/north" type="box" size="7.1 0.05 0.6" pos="7 6.05 0.6"/>
    <geom name="wall/west" type="box" size="0.05 3.1 0.6" pos="-0.05 3 0.6"/>
    <geom name="wall/east" type="box" size="0.05 3.1 0.6" pos="14.05 3 0.6"/>
    <geom name="wall/block" type="box" size="5 1.5 0.6" pos="7 3 0.6"/>
    <site name="region/all" class="semantic" type="box" size="7 3 0.005" pos="7 3 0"/>
    <site name="spawn/0" class="semantic" pos="1 0.75 0"/>
  </worldbody>
  <custom><numeric name="prior/all" data="1"/></custom>
</mujoco>
"""


def _with_obstacle(spec: mujoco.MjSpec, centre, half):
    """Add the box ``obstacle/0`` (unknown to the robots' map) to ``spec``, standing on the
    floor; ``half`` is (hx, hy) or (hx, hy, hz), m (hz default 0.5)."""
    hz = half[2] if len(half) > 2 else 0.5
    spec.worldbody.add_geom(
        name="obstacle/0",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half[0], half[1], hz],
        pos=[centre[0], centre[1], hz],
        rgba=[0.5, 0.3, 0.6, 1.0],
    )
    return spec


@pytest.mark.parametrize(
    "case",
    ["loop: the short way is closed", "office_25 corridor: pass beside it"],
)
def test_unknown_obstacle_is_seen_replanned_around_and_not_touched(case, tmp_path):
    if case.startswith("loop"):
        path = tmp_path / "loop.xml"
        path.write_text(LOOP_WORLD)
        # A ring corridor 1.5 m wide round a 10 x 3 m block; the obstacle closes the south
        # side, 6 m from the start (beyond mark_range_m): the way round is the north side.
        obstacle = (7.0, 0.75)
        spec = _with_obstacle(mujoco.MjSpec.from_string(LOOP_WORLD), obstacle, (0.2, 0.75))
        start, goal = (1.0, 0.75, 0.0), (13.0, 0.75)
    else:
        world = load_world("office_25")
        path = world.path
        # On the corridor's centre line where it has no doors, 0.9 m of free corridor
        # left to its north; 8.5 m from the start.
        obstacle = (10.0, 5.0)
        spec = _with_obstacle(world.spec(), obstacle, (0.2, 0.25))
        start, goal = (1.5, 5.3, 0.0), (13.0, 5.3)
    sim = Sim(spec, path, [start])
    nav = sim.navs[0]
    assert not nav.grid.occupied[nav.grid.world_to_cell(*obstacle)]  # not on its map
    nav.go_to(*goal)
    sim.run(_of(Arrived), 120.0)
    blocked = [e for e in sim.events if isinstance(e, PathBlocked)]
    arrived = [e for e in sim.events if isinstance(e, Arrived)]
    print(
        f"\n{case}: {len(blocked)} PathBlocked, first at t={blocked[0].time:.1f} s "
        f"{np.round(blocked[0].position, 2)} (mark at {np.round(blocked[0].obstacle, 2)}); "
        f"arrived at t={arrived[0].time:.1f} s; contacts {sim.contacts}"
        if blocked and arrived
        else f"\n{case}: events {sim.events}"
    )
    assert blocked, "the robot never saw the obstacle on its path"
    assert arrived and math.dist(arrived[0].position, goal) < 0.15
    assert sim.contacts == {"wall": 0, "furniture": 0, "obstacle": 0, "robot": 0}
    assert nav.marks.any()
    assert not any(isinstance(e, Stuck) for e in sim.events)


# -- MuJoCo: two robots, one door -------------------------------------------------------------
def test_two_robots_pass_one_door_in_opposite_directions(office):
    world, _ = office
    # room_06's door: x 2.5..3.5 in the wall y = 6.2 between corridor_01 and room_06.
    robot_0 = ((2.0, 5.3, 0.0), (3.8, 8.0))  # corridor -> room
    robot_1 = ((3.2, 8.0, -math.pi / 2), (4.5, 5.3))  # room -> corridor
    sim = Sim(world.spec(), world.path, [robot_0[0], robot_1[0]])
    for nav, (_, goal) in zip(sim.navs, (robot_0, robot_1), strict=True):
        nav.go_to(*goal)
    arrived: dict[int, float] = {}
    closest = math.inf
    waited = [0, 0]
    while sim.data.time < 60.0 and len(arrived) < 2:
        for e in sim.tick():
            if isinstance(e, Arrived):
                arrived[e.robot] = e.time
        closest = min(closest, float(np.hypot(*(sim.navs[0].position - sim.navs[1].position))))
        for k, nav in enumerate(sim.navs):
            waited[k] += nav.yielding
    print(
        f"\narrivals {arrived}, closest centres {closest:.2f} m, gave way "
        f"{[w / CONTROL_HZ for w in waited]} s, contacts {sim.contacts}, "
        f"events {[type(e).__name__ for e in sim.events]}"
    )
    assert sorted(arrived) == [0, 1]
    assert sim.contacts == {"wall": 0, "furniture": 0, "obstacle": 0, "robot": 0}
    assert not any(isinstance(e, Stuck) for e in sim.events)
    # Robot 0 goes first; robot 1 gives way (and waits longer).
    assert arrived[0] < arrived[1] and waited[1] > waited[0]


@pytest.mark.parametrize(
    "ends",
    [((10.0, 5.3), (17.0, 5.3)), ((12.0, 16.1), (20.0, 16.1)), ((1.0, 8.0), (1.0, 13.5))],
    ids=["south corridor", "north corridor", "west connector"],
)
def test_two_robots_meeting_head_on_in_a_corridor_both_arrive(office, ends):
    world, _ = office
    a, b = ends
    yaw = math.atan2(b[1] - a[1], b[0] - a[0])
    sim = Sim(world.spec(), world.path, [(*a, yaw), (*b, yaw + math.pi)])
    sim.navs[0].go_to(*b)
    sim.navs[1].go_to(*a)
    arrived: dict[int, float] = {}
    while sim.data.time < 60.0 and len(arrived) < 2:
        arrived |= {e.robot: e.time for e in sim.tick() if isinstance(e, Arrived)}
    nominal = math.dist(a, b) / SPEED
    print(f"\n{ends}: arrivals {arrived} (nominal {nominal:.1f} s), contacts {sim.contacts}")
    assert sorted(arrived) == [0, 1] and max(arrived.values()) < 1.6 * nominal
    assert sim.contacts == {"wall": 0, "furniture": 0, "obstacle": 0, "robot": 0}


# -- MuJoCo: stuck -------------------------------------------------------------------------
def test_robot_against_an_unseen_obstacle_reports_stuck_in_time(office):
    world, _ = office
    # A kerb 0.12 m high across the corridor: below the sonars (0.18 m) and the laser
    # (0.22 m), above the chassis' ground clearance (0.06 m) and the wheel axles.
    spec = _with_obstacle(world.spec(), (4.0, 5.3), (0.1, 0.85, 0.06))
    config = NavigatorConfig()
    sim = Sim(spec, world.path, [(1.5, 5.3, 0.0)], config)
    nav = sim.navs[0]
    nav.go_to(8.0, 5.3)
    first_contact = None
    while sim.data.time < 40.0:
        events = sim.tick()
        if first_contact is None and sim.contacts["obstacle"]:
            first_contact = sim.data.time
        if any(isinstance(e, Stuck) for e in events):
            break
    stuck = [e for e in sim.events if isinstance(e, Stuck)]
    print(f"\nfirst contact t={first_contact} s, stuck {stuck}")
    assert first_contact is not None and stuck
    assert stuck[0].time - first_contact <= config.stuck_time_s + 1.0
    assert stuck[0].position[0] < 4.0  # it did not get over
    assert not nav.busy and nav.stuck
    # It stops pushing: the wheels are commanded to rest within a second.
    sim.run(lambda _: False, 1.0)
    np.testing.assert_allclose(sim.data.ctrl[nav.actuators], 0.0, atol=1e-9)
    assert nav.follower.mode is Mode.IDLE


# -- the navigator's bookkeeping: turn guard, replans, stand spots, plan outcomes ----------
def _jamb_grid() -> GridMap:
    """A 12 m x 16 m map with a wall end 0.3 m east of ``_navigator_on``'s robot (2.0,
    5.3): too close to turn in place there, and unseen by its sensors (not in MuJoCo)."""
    occupied = np.zeros((320, 240), dtype=bool)
    occupied[:106, 46:48] = True  # x 2.3-2.4 m, y < 5.3 m
    return GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3)


def test_whole_map_fields_go_to_the_cache_the_navigator_is_given(office):
    world, _ = office
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.3, 0.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    grid = _jamb_grid()
    assert Navigator(model, data, "robot_0/", grid).planner.fields is navigator.SHARED_FIELDS
    fields = DistanceFieldCache(max_fields=2)
    shared = navigator.SHARED_FIELDS.hits + navigator.SHARED_FIELDS.misses
    nav = Navigator(model, data, "robot_0/", grid, fields=fields)
    assert nav.planner.plan(nav.grid, (2.0, 5.3), (10.0, 14.0)) is not None  # a long plan
    assert len(fields) == 1
    assert navigator.SHARED_FIELDS.hits + navigator.SHARED_FIELDS.misses == shared


def _sent(nav: Navigator) -> Command:
    """The twist the navigator wrote to the wheels."""
    return Command(*body_twist(*nav.data.ctrl[nav.actuators]))


@pytest.mark.parametrize("task", [False, True], ids=["no task", "a goal behind"])
def test_turn_guard_applies_the_acceleration_limit_once_per_tick(office, task):
    # The robot still turns at 1 rad/s (the wrong way, with a task) where it has no
    # room to: the guard holds the turn, at most max_angular_accel · dt less per tick.
    nav = _navigator_on(office, _jamb_grid())
    dt = 1.0 / CONTROL_HZ
    nav.update(0.0)  # the first scans; data.time stays 0, so no more are due
    omega = 1.0
    if task:
        nav.go_to(1.0, 5.8)  # behind on the left: the follower wants to turn left
        omega = -1.0
    nav.follower.command = Command(0.0, omega)
    nav.update(dt)
    cfg = nav.config.follower
    step = cfg.max_angular_accel_radps2 * dt
    sent = _sent(nav)
    assert nav.busy is task
    assert sent.omega == pytest.approx(omega - math.copysign(step, omega), abs=1e-9)
    assert abs(sent.v) <= cfg.max_accel_mps2 * dt + 1e-9
    if not task:
        assert sent.v == 0.0  # no creeping without a task


@dataclass(frozen=True)
class _Viewpoint:
    x: float
    y: float
    heading_start: float
    sweep: float


def _glide(nav: Navigator, ticks: int, at=None) -> list:
    """Tick ``nav`` at the control rate, moving its robot kinematically (a unicycle under
    the twist sent to the wheels; no physics) until its task ends; ``at(k)`` is called
    before tick k. The events."""
    model, data = nav.model, nav.data
    adr = model.jnt_qposadr[model.joint("robot_0/base_free").id]
    dt = 1.0 / CONTROL_HZ
    events = []
    for k in range(ticks):
        if at is not None:
            at(k)
        events += nav.update()
        sent, pose = _sent(nav), nav.pose
        yaw = pose.yaw + sent.omega * dt
        data.qpos[adr : adr + 2] = (
            pose.x + sent.v * dt * math.cos(yaw),
            pose.y + sent.v * dt * math.sin(yaw),
        )
        data.qpos[adr + 3 : adr + 7] = math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)
        data.time += dt
        mujoco.mj_forward(model, data)
        if not nav.busy:
            break
    return events


def _record_sweeps(follower: PathFollower) -> list[float]:
    """The sweep angles (rad) ``follower`` completes, in order, from now on."""
    started: list[float] = []
    swept: list[float] = []
    sweep, step = follower.sweep, follower.step

    def record_sweep(start: float, angle: float) -> None:
        started.append(angle)
        sweep(start, angle)

    def record_step(pose, dt, avoid=None):
        sweeping = follower.mode is Mode.SWEEP
        command = step(pose, dt, avoid)
        if sweeping and follower.done:
            swept.append(started[-1])
        return command

    follower.sweep, follower.step = record_sweep, record_step
    return swept


@pytest.mark.parametrize("when", ["on the way", "after giving way"])
def test_coverage_sweeps_a_viewpoint_whose_replan_fails(office, when):
    # Viewpoint A is in room_06 (one door), B in the corridor. A box the map does not
    # show closes the door, seen by the robot on its way to A (the replan on the new
    # mark fails), or while it waits for robot 1 in front of the door (the replan once
    # robot 1 has gone fails). A's sweep is then done where the robot is; then B's.
    world, grid = office
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.3, 0.0)
    peer = when == "after giving way"
    if peer:
        attach_robot(spec, 1, 3.0, 5.6, 0.0)  # where robot 0 would enter the door
    _with_obstacle(spec, (30.0, 30.0), (0.7, 0.1))  # out of sight until moved
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    navs = [Navigator(model, data, f"robot_{k}/", grid) for k in range(1 + peer)]
    link(navs)
    nav = navs[0]
    box = model.geom("obstacle/0").id
    swept = _record_sweeps(nav.follower)
    waited = []

    def meanwhile(k: int) -> None:
        if k == 3:  # the door closes: in the doorway, or just inside it (clear of robot 1)
            model.geom_pos[box] = (3.0, 6.7 if peer else 6.25, 0.5)
        waited.append(nav.waiting)
        if peer and k == 20:  # robot 1 leaves, far down the corridor
            qpos = model.jnt_qposadr[model.joint("robot_1/base_free").id]
            data.qpos[qpos] = 14.0

    a, b = _Viewpoint(3.0, 8.0, math.pi / 2, 1.0), _Viewpoint(5.0, 5.3, 0.0, -0.5)
    nav.run_viewpoints([a, b])
    events = _glide(nav, 600, meanwhile)
    kinds = [type(e) for e in events]
    assert kinds == ([] if peer else [PathBlocked]) + [Unreachable, CoverageDone], events
    assert events[-2].goal == (a.x, a.y)
    assert all(waited[1:21]) is peer
    assert swept == [a.sweep, b.sweep]
    assert math.dist(events[-1].position, (b.x, b.y)) < nav.config.viewpoint_tolerance_m


def test_replans_keep_the_goal_within_stand_search_of_the_requested_one(office):
    # The goal is next to a wall, so the robot drives to a spot with room to turn
    # nearby. Each time something turns up on that spot, the replan picks a spot near
    # the requested goal again, never one near the last spot.
    occupied = np.zeros((320, 240), dtype=bool)
    occupied[200:300, 40:42] = True  # a wall at x = 2.0-2.1 m, y = 10-15 m
    nav = _navigator_on(office, GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3))
    goal = (2.2, 13.0)
    nav.update(0.0)  # the first scans (their marks are all within 5 m of y = 5.3)
    nav.go_to(*goal)
    assert nav.update(0.05) == []
    reach = nav.config.stand_search_m + nav.prior.resolution
    for k in range(3):
        spot = nav.remaining_route()[-1]
        assert 0.0 < math.dist(spot, goal) <= reach, k
        r, c = nav.prior.world_to_cell(*spot)
        nav.marks[r - 1 : r + 2, c - 1 : c + 2] = True  # a chair turns up on the spot
        nav.own_map.marks_changed()
        events: list = []
        nav._replan(0.1 + 0.05 * k, nav.pose, tuple(spot), events)  # as a blocking mark does
        assert [type(e) for e in events] == [PathBlocked] and nav.busy
    assert math.dist(nav.remaining_route()[-1], goal) <= reach


def test_plan_to_tells_already_there_from_unreachable(office):
    occupied = np.zeros((320, 240), dtype=bool)
    occupied[200:260, 100:160] = True
    occupied[210:250, 110:150] = False  # a closed box: x 5.5-7.5 m, y 10.5-12.5 m inside
    nav = _navigator_on(office, GridMap((0.0, 0.0), 0.05, occupied, inflation_radius=0.3))
    pose, tolerance = nav.pose, nav.config.follower.goal_tolerance_m
    events: list = []
    there = nav._plan_to(pose.x + 0.05, pose.y, pose, 0.0, events, tolerance)
    assert events == [] and nav.follower.done
    shut = nav._plan_to(6.5, 11.5, pose, 0.0, events, tolerance)
    assert [type(e) for e in events] == [Unreachable] and nav.follower.done
    started = nav._plan_to(4.0, 7.0, pose, 0.0, events, tolerance)
    assert len(events) == 1 and nav.follower.mode is Mode.PATH
    assert len({there, shut, started}) == 3  # three outcomes, told apart
    outcome = navigator.PlanOutcome
    assert (there, shut, started) == (outcome.THERE, outcome.UNREACHABLE, outcome.STARTED)
    # The callers: a go_to here arrives; one into the box is unreachable, not arrived.
    for goal, kind in (((pose.x, pose.y), Arrived), ((6.5, 11.5), Unreachable)):
        nav.go_to(*goal)
        assert [type(e) for e in nav.update(0.0)] == [kind] and not nav.busy
