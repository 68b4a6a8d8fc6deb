"""Navigation section: laser and sonar sampling, the control tick, real-time factor of a leg.

Each timed figure comes with its raw reference from the same run: the bare
``mj_multiRay`` / ``mj_ray`` calls for the same rays, and bare ``mj_step`` for the same
model and number of steps.
"""

from __future__ import annotations

import math
import time

import mujoco
import numpy as np

from benchmarks import row
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.robot.navigator import Arrived, Navigator, link
from mjsearch.robot.sensors import RangeSensors
from mjsearch.world.attach import attach_robot
from mjsearch.world.semantics import load_world

CONTROL_HZ = 20.0
# A leg of office_25: from spawn/0 along the south corridor into room_04 (about 17 m).
LEG_GOAL = (14.7, 2.2)


def _office(n_robots: int = 1):
    world = load_world("office_25")
    spec = world.spec()
    for k, s in enumerate(world.spawns[:n_robots]):
        attach_robot(spec, k, s.x, s.y, s.yaw)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return world, model, data


def _best_us(fn, n: int, repeats: int = 3) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - start) / n)
    return best * 1e6


def _sensors(quick: bool) -> list[dict]:
    _, model, data = _office(2)
    sensors = RangeSensors(model, "robot_0/")
    n = 300 if quick else 2000
    laser_us = _best_us(lambda: sensors.sample_laser(data), n)
    # The same rays through one bare mj_multiRay call, and one bare mj_ray per sonar ray.
    pnt, dirs = sensors.laser_rays(data)
    vec = dirs.ravel()
    beams = len(dirs)
    geomid = np.empty(beams, np.int32)
    dist = np.empty(beams)
    group, body, cutoff = sensors.geomgroup, sensors.body, sensors.laser_config.range_m

    def raw_laser():
        mujoco.mj_multiRay(model, data, pnt, vec, group, 1, body, geomid, dist, None, beams, cutoff)

    raw_laser_us = _best_us(raw_laser, n)
    sonar_us = _best_us(lambda: sensors.sample_sonar(data), n)
    origins, sonar_dirs = sensors.sonar_rays(data)
    k = sensors.sonar_config.rays_per_sonar
    one = np.empty(1, np.int32)

    def raw_sonar():
        for p, v in zip(origins, sonar_dirs, strict=True):
            mujoco.mj_ray(model, data, p, v, group, 1, body, one)

    raw_sonar_us = _best_us(raw_sonar, n)
    return [
        row(
            f"laser sweep ({beams} beams), office_25 + 2 robots",
            laser_us,
            "µs",
            None,
            f"bare mj_multiRay of the same rays {raw_laser_us:.0f} µs "
            f"({laser_us / raw_laser_us:.2f}×); {model.ngeom} geoms",
        ),
        row(
            f"sonar ring (16 × {k} rays, mj_ray)",
            sonar_us,
            "µs",
            None,
            f"bare mj_ray loop of the same rays {raw_sonar_us:.0f} µs "
            f"({sonar_us / raw_sonar_us:.2f}×); one mj_multiRay call costs ~17 µs of "
            "per-geom set-up, so 16 origins use mj_ray",
        ),
    ]


def _leg(model, data, world, quick: bool):
    """Drive the leg with a navigator at 20 Hz; (sim s, wall s, tick µs list, steps)."""
    nav = Navigator(model, data, "robot_0/", world.grid(robot_radius=ROBOT_RADIUS_M))
    nav.go_to(*LEG_GOAL)
    nsub = model.opt.timestep
    ticks, steps = [], 0
    limit = 15.0 if quick else 60.0
    wall0 = time.perf_counter()
    t0 = data.time
    k = 0
    while data.time - t0 < limit:
        start = time.perf_counter()
        events = nav.update()
        ticks.append(time.perf_counter() - start)
        k += 1
        n = max(int(round((t0 + k / CONTROL_HZ - data.time) / nsub)), 1)
        mujoco.mj_step(model, data, nstep=n)
        steps += n
        if any(isinstance(e, Arrived) for e in events):
            break
    return data.time - t0, time.perf_counter() - wall0, np.array(ticks) * 1e6, steps


def _control(quick: bool) -> list[dict]:
    world, model, data = _office(1)
    sim_s, wall_s, ticks_us, steps = _leg(model, data, world, quick)
    # Bare physics: the same model and number of steps, wheels driving straight.
    _, model2, data2 = _office(1)
    data2.ctrl[:2] = 5.0
    start = time.perf_counter()
    mujoco.mj_step(model2, data2, nstep=steps)
    bare_s = time.perf_counter() - start
    rtf = sim_s / wall_s
    bare_rtf = steps * model2.opt.timestep / bare_s
    return [
        row(
            "control tick (Navigator.update), 1 robot",
            float(ticks_us.mean()),
            "µs",
            None,
            f"median {np.median(ticks_us):.0f} µs, p99 {np.percentile(ticks_us, 99):.0f} "
            f"µs, max {ticks_us.max():.0f} µs (a plan) over {len(ticks_us)} ticks at 20 Hz; "
            "laser and sonar at 10 Hz inside",
        ),
        row(
            "real-time factor, 1 robot driving a leg",
            rtf,
            "× real",
            None,
            f"{sim_s:.1f} s simulated in {wall_s:.2f} s; bare mj_step on the same "
            f"model {bare_rtf:.0f}× ({rtf / bare_rtf:.2f} of it)",
        ),
    ]


def _team(quick: bool) -> list[dict]:
    """Two robots meeting head-on in the south corridor: the cost of planning round
    each other (local plans on a window every 0.25 s while within 3 m)."""
    world = load_world("office_25")
    spec = world.spec()
    ends = ((10.0, 5.3), (17.0, 5.3))
    attach_robot(spec, 0, *ends[0], 0.0)
    attach_robot(spec, 1, *ends[1], math.pi)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    navs = [Navigator(model, data, f"robot_{k}/", grid) for k in range(2)]
    link(navs)
    navs[0].go_to(*ends[1])
    navs[1].go_to(*ends[0])
    ticks, arrived, k = [], set(), 0
    while data.time < (20.0 if quick else 40.0) and len(arrived) < 2:
        for nav in navs:
            start = time.perf_counter()
            arrived |= {e.robot for e in nav.update() if isinstance(e, Arrived)}
            ticks.append(time.perf_counter() - start)
        k += 1
        n = max(int(round((k / CONTROL_HZ - data.time) / model.opt.timestep)), 1)
        mujoco.mj_step(model, data, nstep=n)
    us = np.array(ticks) * 1e6
    return [
        row(
            "control tick, 2 robots passing in a corridor",
            float(np.median(us)),
            "µs",
            None,
            f"median per robot; mean {us.mean():.0f} µs, p99 {np.percentile(us, 99):.0f} "
            f"µs (window plans round the other robot); both arrived by {data.time:.1f} s "
            f"(7 m each, 14 s nominal): {sorted(arrived)}",
        )
    ]


def run(quick: bool) -> list[dict]:
    return _sensors(quick) + _control(quick) + _team(quick)
