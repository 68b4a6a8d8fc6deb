"""World section: physics speed of a two-robot office and occupancy-grid build time."""

from __future__ import annotations

import time

import mujoco
import numpy as np
from scipy import ndimage

from benchmarks import row
from mjsearch.robot.drive import wheel_rates
from mjsearch.robot.model import ROBOT_RADIUS_M, WHEEL_ACTUATORS
from mjsearch.world.attach import attach_robot
from mjsearch.world.semantics import load_world


def _two_robot_office(name: str) -> tuple[mujoco.MjModel, mujoco.MjData, list[int]]:
    world = load_world(name)
    spec = world.spec()
    for k, s in enumerate(world.spawns[:2]):
        attach_robot(spec, k, s.x, s.y, s.yaw)
    model = spec.compile()
    data = mujoco.MjData(model)
    act = [model.actuator(f"robot_{k}/{a}").id for k in range(2) for a in WHEEL_ACTUATORS]
    return model, data, act


def _steps_per_second(quick: bool) -> list[dict]:
    model, data, act = _two_robot_office("office_25")
    left, right = wheel_rates(0.5, 0.2)
    data.ctrl[act] = [left, right, left, right]
    mujoco.mj_step(model, data, nstep=200)  # settle on the floor
    n = 2000 if quick else 10000
    best = 0.0
    for _ in range(3):
        start = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n)
        best = max(best, n / (time.perf_counter() - start))
    return [
        row(
            "mj_step, office_25 + 2 robots",
            best,
            "steps/s",
            None,
            f"timestep {model.opt.timestep * 1e3:g} ms → {best * model.opt.timestep:.0f}× "
            f"real time; {model.ngeom} geoms, {model.nbody} bodies",
        )
    ]


def _grid_build(quick: bool) -> list[dict]:
    times, edt = [], []
    for _ in range(3 if quick else 7):
        world = load_world("office_40")
        start = time.perf_counter()
        grid = world.grid(robot_radius=ROBOT_RADIUS_M)
        times.append(time.perf_counter() - start)
        start = time.perf_counter()
        ndimage.distance_transform_edt(~grid.occupied)
        edt.append(time.perf_counter() - start)
    return [
        row(
            "GridMap build, office_40 (5 cm, inflated)",
            1e3 * float(np.median(times)),
            "ms",
            None,
            f"{grid.shape[0]}×{grid.shape[1]} cells, {len(world.obstacle_geoms)} geoms; "
            f"one bare EDT of the same grid: {1e3 * float(np.median(edt)):.1f} ms",
        )
    ]


def run(quick: bool) -> list[dict]:
    return _steps_per_second(quick) + _grid_build(quick)
