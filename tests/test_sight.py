"""The planar simulator's camera model against the real renderer and detector.

Over random poses in bundled worlds, each with one target near the view (inside the
field of view or just outside it, up to 12 m away, often behind a wall or furniture),
the model's "seen" (``perception/sight.py``) must agree with "the detector finds that
target in the rendered frame" (a detection of its colour placed within
``FIND_MATCH_M`` of it) in at least 95 % of the poses, with both answers common.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

import mjsearch  # noqa: F401  (MUJOCO_GL=egl before MuJoCo loads its GL bindings)
from mjsearch.perception.camera import Camera, CameraConfig, set_near_clip
from mjsearch.perception.detector import detect
from mjsearch.perception.sight import CameraModel, Sight
from mjsearch.planning.raycast import RayGrid
from mjsearch.robot.model import CAMERA, CAMERA_HEIGHT_M, FREE_JOINT
from mjsearch.sim.lookout import FIND_MATCH_M
from mjsearch.world.attach import attach_robot
from mjsearch.world.palette import TARGET_COLORS
from mjsearch.world.semantics import load_world
from mjsearch.world.targets import TARGET_HALF_WIDTH_M, TARGET_HEIGHT_M, add_target

CAM = "robot_0/" + CAMERA
POSES_PER_WORLD = 110
WORLDS = ("office_10", "office_25")


def _floor_points(world) -> np.ndarray:
    grid = world.grid(robot_radius=0.35)
    free = grid.free & world.region_masks(grid).any(axis=0)
    rows, cols = np.nonzero(free)
    return np.stack(grid.cell_to_world(rows, cols), axis=1)


def _agreement(name: str, seed: int) -> list[tuple[bool, bool, float]]:
    """(model seen, detector found, distance m) for each random pose of ``name``."""
    rng = np.random.default_rng(seed)
    world = load_world(name)
    spec = world.spec()
    s = world.spawns[0]
    attach_robot(spec, 0, s.x, s.y, s.yaw)  # posed below (inside the world: the
    # render's clip planes scale with the model's extent)
    points = _floor_points(world)
    targets = []
    while len(targets) < len(TARGET_COLORS):
        p = points[rng.integers(len(points))]
        if all(math.dist(p, q) > 2.0 for _, q in targets):
            targets.append((list(TARGET_COLORS)[len(targets)], p))
    for k, (color, (x, y)) in enumerate(targets):
        add_target(spec, k, color, float(x), float(y))
    model = spec.compile()
    set_near_clip(model)  # as a run's cameras
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    k_of = {color: model.geom(f"target/{k}").id for k, (color, _) in enumerate(targets)}
    adr = model.jnt_qposadr[model.joint(f"robot_0/{FREE_JOINT}").id]
    sight_grid = world.sight_grid(CAMERA_HEIGHT_M)
    sight = Sight(RayGrid(sight_grid.occupied, sight_grid.origin, sight_grid.resolution))
    half_fov = 0.5 * CameraModel().hfov_rad
    out = []
    with Camera(model, CameraConfig()) as camera:
        for _ in range(POSES_PER_WORLD):
            color, (tx, ty) = targets[rng.integers(len(targets))]
            stand = points[np.hypot(*(points - (tx, ty)).T) > 0.6]
            near = stand[np.hypot(*(stand - (tx, ty)).T) < 12.0]
            x, y = near[rng.integers(len(near))]
            for _ in range(30 if rng.random() < 0.6 else 0):  # mostly in line of sight
                if _line_of_sight(model, data, (x, y), k_of[color]):
                    break
                x, y = near[rng.integers(len(near))]
            yaw = math.atan2(ty - y, tx - x) + rng.uniform(-1.3, 1.3) * half_fov
            data.qpos[adr : adr + 7] = [x, y, 0, math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
            mujoco.mj_forward(model, data)
            frame = camera.capture(data, CAM)
            found = any(
                d.color == color
                and d.world_xyz is not None
                and math.dist(d.world_xyz[:2], (tx, ty)) <= FIND_MATCH_M
                for d in detect(frame.rgb, frame.depth, frame.camera)
            )
            _, _, seen = sight.blob_pixels(
                (x, y, yaw), np.array([[tx, ty]]), TARGET_HALF_WIDTH_M, TARGET_HEIGHT_M
            )
            out.append((bool(seen[0]), found, math.dist((x, y), (tx, ty))))
    return out


def _line_of_sight(model, data, xy, geom: int) -> bool:
    """Whether a ray at camera height from ``xy`` to the target's centre meets it first
    (walls, furniture and targets only: robots are in other geom groups)."""
    start = np.array([xy[0], xy[1], CAMERA_HEIGHT_M])
    hit = np.zeros(1, np.int32)
    groups = np.array([1, 1, 0, 0, 0, 0], np.uint8)
    mujoco.mj_ray(model, data, start, data.geom_xpos[geom] - start, groups, 1, -1, hit)
    return int(hit[0]) == geom


@pytest.fixture(scope="module")
def cases() -> list[tuple[bool, bool, float]]:
    return [c for i, name in enumerate(WORLDS) for c in _agreement(name, seed=i)]


def test_seen_agrees_with_the_rendered_detector(cases) -> None:
    assert len(cases) >= 200
    agree = sum(seen == found for seen, found, _ in cases)
    both = sum(seen and found for seen, found, _ in cases)
    neither = sum(not seen and not found for seen, found, _ in cases)
    misses = [(round(d, 2), seen) for seen, found, d in cases if seen != found]
    assert agree / len(cases) >= 0.95, (agree, len(cases), misses)
    # Not a trivial agreement: many poses see the target and many do not.
    assert both >= 0.25 * len(cases) and neither >= 0.25 * len(cases), (both, neither)


def test_a_camera_near_a_wall_does_not_see_through_it() -> None:
    """office_25: a robot 0.3 m from the wall of room_07 facing it, a target inside the
    room. With MuJoCo's default near plane (1 % of the extent, 0.42 m here) the camera
    rendered the room behind the wall and found the target; clipped at
    ``NEAR_CLIP_M`` it sees the wall, as the camera model does."""
    world = load_world("office_25")
    spec = world.spec()
    attach_robot(spec, 0, 5.40, 6.92, 0.2)
    add_target(spec, 0, "green", 8.475, 7.375)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)

    def greens() -> int:
        with Camera(model, CameraConfig()) as camera:
            frame = camera.capture(data, CAM)
        return sum(d.color == "green" for d in detect(frame.rgb, frame.depth, frame.camera))

    assert greens() == 1  # the default clip plane
    set_near_clip(model)
    assert greens() == 0
    grid = world.sight_grid(CAMERA_HEIGHT_M)
    sight = Sight(RayGrid(grid.occupied, grid.origin, grid.resolution))
    assert not sight.blob_pixels((5.40, 6.92, 0.2), np.array([[8.475, 7.375]]), 0.15, 0.5)[2][0]
