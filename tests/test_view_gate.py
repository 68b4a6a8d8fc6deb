"""The view gate skips only frames that could detect nothing, and a run is the same
with it on and off."""

from __future__ import annotations

import dataclasses

import cv2
import mujoco
import numpy as np
import pytest

from mjsearch.perception.camera import Camera
from mjsearch.perception.detector import detect
from mjsearch.perception.view_gate import ViewGate
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.robot.model import PAN_JOINT
from mjsearch.sim.config import RunConfig
from mjsearch.sim.episode import Episode
from mjsearch.sim.full_run import run_full
from mjsearch.sim.result import comparable
from mjsearch.world import palette

S_MIN = round(palette.MIN_SATURATION * 255)
V_MIN = round(palette.MIN_VALUE * 255)


def _target_like_pixels(rgb: np.ndarray) -> int:
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    return int(((hsv[..., 1] >= S_MIN) & (hsv[..., 2] >= V_MIN)).sum())


def _free_joint_adr(model: mujoco.MjModel, prefix: str) -> int:
    for j in range(model.njnt):
        name = model.joint(j).name
        if name.startswith(prefix) and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.jnt_qposadr[j])
    raise AssertionError(f"no free joint under {prefix}")


@pytest.mark.parametrize("world, seed", [("office_25", 0), ("office_10", 4)])
def test_a_frame_the_gate_calls_blind_holds_no_target_like_pixel(world, seed):
    """Random poses of robot 0 over the floor (walls close by included): every frame
    the gate skips renders without one pixel the detector's colour floor admits."""
    config = RunConfig(world=world, seed=seed, sidecar=False, record=False, video=False)
    rng = np.random.default_rng(seed)
    with Episode(config) as episode:
        model, data, gate = episode.model, episode.data, episode.lookout.gate
        assert gate is not None and gate.occluders.shape[0] > 10
        qadr = _free_joint_adr(model, "robot_0/")
        pan = int(model.jnt_qposadr[model.joint("robot_0/" + PAN_JOINT).id])
        floor = np.concatenate(episode.search.floor_points)  # per region
        cid = episode.lookout.camera_ids[0]
        blind = seen = detected = 0
        with Camera(model, episode.camera) as camera:
            for _ in range(400):
                x, y = floor[rng.integers(len(floor))][:2] + rng.uniform(-0.3, 0.3, 2)
                yaw = rng.uniform(-np.pi, np.pi)
                data.qpos[qadr : qadr + 2] = x, y
                data.qpos[qadr + 3 : qadr + 7] = np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)
                data.qpos[pan] = rng.uniform(-0.5, 0.5)
                mujoco.mj_forward(model, data)
                frame = camera.capture(data, cid)
                pixels = _target_like_pixels(frame.rgb)
                if not gate.may_see(data, cid):
                    blind += 1
                    assert pixels == 0, (x, y, yaw)
                else:
                    seen += 1
                    detected += bool(detect(frame.rgb))
    # The test means something: the gate skips most frames, and some it keeps see a target.
    assert blind > 200 and detected > 0, (blind, seen, detected)


def test_the_gate_is_off_under_a_colored_light():
    config = RunConfig(world="office_10", sidecar=False, record=False, video=False)
    with Episode(config) as episode:
        model = episode.model
        flags = np.array(mujoco.MjvScene(model, maxgeom=0).flags)
        model.light_diffuse[0] = (0.6, 0.3, 0.3)
        gate = ViewGate(model, 320, 240, (0, 1, 2), flags)
        assert gate.off_reason == "a light is coloured"
        assert gate.may_see(episode.data, episode.lookout.camera_ids[0])


def test_no_gate_while_frames_are_recorded():
    for record, video in ((True, False), (False, True)):
        config = RunConfig(world="office_06", sidecar=False, record=record, video=video)
        with Episode(config) as episode:
            assert episode.lookout.gate is None
    with Episode(RunConfig(world="office_06", sidecar=False, record=False, video=False)) as ep:
        assert ep.lookout.gate is not None


IDENTICAL_SET = [
    # (world, strategy, robots, obstacles, seed): bundled worlds, RS/PB/DPE, 2 and 3
    # robots, obstacles on and off; short runs, each with targets found.
    ("office_06", "RS", 2, 0, 1),
    ("office_06", "PB", 3, 2, 2),
    ("office_10", "DPE", 2, 2, 3),
    ("office_10", "PB", 3, 0, 0),
    ("office_25", "DPE", 3, 0, 1),
]


@pytest.mark.parametrize("world, strategy, robots, obstacles, seed", IDENTICAL_SET)
def test_a_run_is_the_same_with_and_without_skipped_frames(
    tmp_path, world, strategy, robots, obstacles, seed
):
    base = RunConfig(
        world=world,
        seed=seed,
        robots=robots,
        obstacles=obstacles,
        strategy=StrategyConfig(name=strategy),
        max_time_s=150.0,
        sidecar=False,
        record=False,
        video=False,
    )
    results = {
        skip: run_full(dataclasses.replace(base, skip_blind_frames=skip), tmp_path / str(skip))
        for skip in (True, False)
    }
    on, off = results[True], results[False]
    assert comparable(on) == comparable(off)
    assert on["full"]["frames_drawn"] < on["full"]["camera_frames"]
    assert off["full"]["frames_drawn"] == off["full"]["camera_frames"]
    assert any(t["found_by"] is not None for t in on["targets"]), "a run that sees a target"
