"""The robots' camera: settings, renderer reuse and release, depth, pixel <-> world geometry."""

from __future__ import annotations

# isort: off
import mjsearch  # noqa: F401  (MUJOCO_GL=egl before MuJoCo loads its GL bindings)
# isort: on

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from mjsearch.perception.camera import Camera, CameraConfig, RendererPool, pinhole
from mjsearch.perception.detector import detect
from mjsearch.robot.model import CAMERA, CAMERA_FOVY_DEG
from mjsearch.world.attach import attach_robot
from mjsearch.world.semantics import load_world
from mjsearch.world.targets import add_target

CAM0, CAM1 = "robot_0/" + CAMERA, "robot_1/" + CAMERA
_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)
_SITE = int(mujoco.mjtObj.mjOBJ_SITE)


@pytest.fixture(scope="module")
def scene() -> tuple[mujoco.MjModel, mujoco.MjData]:
    """office_06, robot 0 in the west corridor looking east at three targets and robot 1."""
    world = load_world("office_06")
    spec = world.spec()
    attach_robot(spec, 0, 0.6, 5.35, 0.0)
    attach_robot(spec, 1, 2.2, 5.9, 2.0)
    add_target(spec, 0, "red", 2.6, 5.2, "cylinder")
    add_target(spec, 1, "blue", 3.3, 5.8, "box", yaw=0.4)
    add_target(spec, 2, "green", 3.0, 4.8, "sphere")
    # A site in a rendered group, in view: the camera must hide every site group.
    spec.worldbody.add_site(name="probe", pos=[1.8, 5.35, 0.33], size=[0.1, 0, 0], group=0)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _mujoco_renderer(model, config: CameraConfig, mode: str | None = None) -> mujoco.Renderer:
    """MuJoCo's renderer, its context made with our settings."""
    with config.context_quality(model):
        r = mujoco.Renderer(model, config.height, config.width)
    config.apply_flags(r.scene.flags)
    if mode == "depth":
        r.enable_depth_rendering()
    elif mode == "segmentation":
        r.enable_segmentation_rendering()
    return r


def _segment(model, data, camera: str, config: CameraConfig, option=None) -> np.ndarray:
    with _mujoco_renderer(model, config, "segmentation") as r:
        r.update_scene(data, camera, config.option() if option is None else option)
        return r.render()


def test_config_is_frozen_and_keyword_only() -> None:
    cfg = CameraConfig()
    assert (cfg.width, cfg.height, cfg.rate_hz) == (320, 240, 5.0)
    assert cfg.period_s == pytest.approx(0.2)
    assert not (cfg.shadows or cfg.reflections or cfg.skybox or cfg.offsamples)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.width = 640  # type: ignore[misc]
    with pytest.raises(TypeError):
        CameraConfig(640, 480)  # type: ignore[misc]
    assert dataclasses.replace(cfg, width=160).width == 160
    for bad in ({"width": 0}, {"rate_hz": 0.0}, {"geom_groups": (7,)}):
        with pytest.raises(ValueError, match="CameraConfig"):
            CameraConfig(**bad)


@pytest.mark.parametrize("size", [(320, 240), (160, 120), (640, 480)])
def test_intrinsics_from_the_mujoco_camera(scene, size) -> None:
    model, data = scene
    cid = model.camera(CAM0).id
    cam = pinhole(model, data, cid, *size)
    fy = (size[1] / 2) / math.tan(math.radians(CAMERA_FOVY_DEG) / 2)
    assert (cam.fx, cam.fy, cam.cx, cam.cy) == pytest.approx((fy, fy, size[0] / 2, size[1] / 2))
    assert cam.position == pytest.approx(data.cam_xpos[cid])
    assert cam.rotation.ravel() == pytest.approx(data.cam_xmat[cid])


def test_rgb_is_mujocos_render_and_depth_is_mujocos_depth(scene) -> None:
    """One pass (colour and depth buffer read together) gives what MuJoCo's renderer
    gives in two (an RGB render, then a depth render)."""
    model, data = scene
    cfg = CameraConfig()
    with Camera(model, cfg) as cam:
        frame = cam.capture(data, CAM0)
    with _mujoco_renderer(model, cfg) as r:
        r.update_scene(data, CAM0, cfg.option())
        rgb = r.render()
    with _mujoco_renderer(model, cfg, "depth") as r:
        r.update_scene(data, CAM0, cfg.option())
        depth = r.render()
    assert frame.rgb.shape == (240, 320, 3) and frame.rgb.dtype == np.uint8
    assert np.array_equal(frame.rgb, rgb)
    assert frame.depth.shape == (240, 320) and frame.depth.dtype == np.float32
    far = model.vis.map.zfar * model.stat.extent
    hit = depth < 0.99 * far
    assert hit.mean() > 0.5
    np.testing.assert_allclose(frame.depth[hit], depth[hit], rtol=1e-5)
    # Where nothing was hit both give the far plane; ours exactly (float64 coefficients).
    np.testing.assert_allclose(frame.depth[~hit], far, rtol=1e-6)
    np.testing.assert_allclose(depth[~hit], far, rtol=1e-4)


def test_pixel_world_round_trip_on_a_rendered_frame(scene) -> None:
    """Back-projected floor pixels lie on z = 0, wall pixels on their box's face, and
    projecting a back-projected pixel gives the pixel again."""
    model, data = scene
    cfg = CameraConfig()
    with Camera(model, cfg) as cam:
        frame = cam.capture(data, CAM0)
    seg = _segment(model, data, CAM0, cfg)
    cam = frame.camera
    v, u = np.mgrid[0:240, 0:320] + 0.5  # pixel centres
    points = cam.pixel_to_world(u, v, frame.depth)

    floor = (seg[..., 1] == _GEOM) & (seg[..., 0] == model.geom("floor").id)
    assert floor.sum() > 5000
    assert np.abs(points[floor][:, 2]).max() < 2e-3

    walls = [g for g in range(model.ngeom) if model.geom(g).name.startswith("wall/")]
    seen = 0
    for g in walls:
        mask = (seg[..., 1] == _GEOM) & (seg[..., 0] == g)
        if mask.sum() < 100:
            continue
        seen += 1
        local = (points[mask] - data.geom_xpos[g]) @ data.geom_xmat[g].reshape(3, 3)
        outside = np.abs(local) - model.geom_size[g]
        assert np.abs(outside.max(axis=1)).max() < 5e-3, model.geom(g).name  # on a face
    assert seen >= 2

    u2, v2, d2 = cam.world_to_pixel(points)
    near = frame.depth < 50.0
    assert np.abs(u2 - u)[near].max() < 1e-6 and np.abs(v2 - v)[near].max() < 1e-6
    assert np.allclose(d2[near], frame.depth[near], rtol=1e-6)

    for k in range(3):  # each target's centre projects onto that target
        g = model.geom(f"target/{k}").id
        uc, vc, dc = cam.world_to_pixel(data.geom_xpos[g])
        assert dc > 0
        assert seg[int(vc), int(uc), 0] == g and seg[int(vc), int(uc), 1] == _GEOM


def test_no_site_renders_and_only_visual_groups_do(scene) -> None:
    model, data = scene
    cfg = CameraConfig()
    default = _segment(model, data, CAM0, cfg, option=mujoco.MjvOption())
    assert np.any(default[..., 1] == _SITE), "the probe site should show with MuJoCo's option"
    ours = _segment(model, data, CAM0, cfg)
    assert not np.any(ours[..., 1] == _SITE)
    shown = np.unique(ours[..., 0][ours[..., 1] == _GEOM])
    assert set(model.geom_group[shown]) <= set(cfg.geom_groups)
    assert 3 not in model.geom_group[shown]  # robots' collision geoms stay hidden


def test_one_renderer_per_model_and_resolution(scene) -> None:
    model, data = scene
    with RendererPool() as pool:
        cam = Camera(model, pool=pool)
        a = cam.capture(data, CAM0)
        b = cam.capture(data, CAM1)
        assert len(pool) == 1  # both robots' cameras, one renderer
        assert not np.array_equal(a.rgb, b.rgb)
        r = pool.get(model, cam.config)
        cam.capture(data, CAM0)
        assert pool.get(model, cam.config) is r
        small = Camera(model, CameraConfig(width=160, height=120), pool=pool)
        assert small.capture(data, CAM0).rgb.shape == (120, 160, 3)
        assert len(pool) == 2
        coarse = Camera(model, CameraConfig(numquads=4), pool=pool)  # another context
        coarse.capture(data, CAM0)
        assert len(pool) == 3
        cam.close()  # a borrowed pool stays open
        assert len(pool) == 3
    assert len(pool) == 0
    with pytest.raises(RuntimeError, match="closed"):
        pool.get(model, CameraConfig())


def test_renderers_close_on_every_path(scene) -> None:
    model, data = scene
    with pytest.raises(KeyError), RendererPool() as pool:
        renderer = pool.get(model, CameraConfig())
        raise KeyError("boom")
    assert renderer._ctx is None and renderer._gl is None
    with pytest.raises(RuntimeError, match="closed"):
        renderer.render(data, 0, CameraConfig().option(), np.zeros(12, np.uint8), True)

    with RendererPool(max_renderers=1) as pool:  # least recently used goes first
        old = pool.get(model, CameraConfig())
        new = pool.get(model, CameraConfig(width=160, height=120))
        assert old._ctx is None and new._ctx is not None and len(pool) == 1

    with Camera(model) as cam:
        cam.capture(data, CAM0)
        own = cam._pool
    assert len(own) == 0


def test_model_is_left_as_it_was(scene) -> None:
    model, data = scene
    before = (
        model.vis.quality.offsamples,
        model.vis.quality.numslices,
        model.vis.quality.numstacks,
        model.vis.quality.numquads,
        model.vis.global_.offwidth,
        model.geom_size.copy(),
    )
    with Camera(model, CameraConfig(width=200, height=100)) as cam:
        cam.capture(data, CAM0)
    after = (
        model.vis.quality.offsamples,
        model.vis.quality.numslices,
        model.vis.quality.numstacks,
        model.vis.quality.numquads,
        model.vis.global_.offwidth,
        model.geom_size.copy(),
    )
    assert before[:5] == after[:5]
    assert np.array_equal(before[5], after[5])


def test_observe_is_capture_then_detect(scene) -> None:
    model, data = scene
    with Camera(model) as cam:
        frame = cam.capture(data, CAM0)
        expected = detect(frame.rgb, frame.depth, frame.camera)
        seen, found = cam.observe(data, CAM0)
        assert {d.color for d in found} == {"red", "blue", "green"}
        assert found == expected
        assert np.array_equal(seen.rgb, frame.rgb) and np.array_equal(seen.depth, frame.depth)
        away, none = cam.observe(data, CAM1)  # robot 1 faces the wall: nothing to see
        assert none == [] and away.depth is None


def test_shots_in_flight_keep_the_state_they_were_shot_in(scene) -> None:
    model, scene_data = scene
    data = mujoco.MjData(model)
    mujoco.mj_copyData(data, model, scene_data)
    with RendererPool() as pool, Camera(model, pool=pool) as cam:
        before, found_before = cam.observe(data, CAM0)
        early = cam.shoot(data, CAM0, slot=1)  # in flight while the state moves on
        # Drive robot 0 (the camera's own robot) 0.5 m forward before the frame is read.
        data.qpos[model.joint("robot_0/base_free").qposadr[0]] += 0.5
        mujoco.mj_forward(model, data)
        moved, _ = cam.observe(data, CAM0)  # slot 0
        assert not np.array_equal(moved.rgb, before.rgb)
        assert len(pool) == 2  # one renderer per slot
        frame, found = cam.develop(early)
        assert np.array_equal(frame.rgb, before.rgb) and found == found_before
        np.testing.assert_array_equal(frame.camera.position, before.camera.position)
        assert not np.allclose(frame.camera.position, moved.camera.position)
        # A shot whose slot drew another frame since is refused, not misread.
        stale = cam.shoot(data, CAM0, slot=1)
        cam.shoot(data, CAM1, slot=1)
        with pytest.raises(RuntimeError, match="own slot"):
            cam.develop(stale)


def test_rgb_only_and_bad_camera_names(scene) -> None:
    model, data = scene
    with Camera(model, CameraConfig(depth=False)) as cam:
        frame = cam.capture(data, CAM0)
        assert frame.depth is None and frame.rgb.shape == (240, 320, 3)
        with pytest.raises(ValueError, match="robot_0/head_camera"):
            cam.capture(data, "head_camera")
        with pytest.raises(ValueError, match="out of range"):
            cam.capture(data, model.ncam)


def test_render_flags_follow_the_config(scene) -> None:
    model, _ = scene
    on = CameraConfig(shadows=True, reflections=True, skybox=True)
    flags = np.zeros(int(mujoco.mjtRndFlag.mjNRNDFLAG), np.uint8)
    on.apply_flags(flags)
    r = mujoco.mjtRndFlag
    assert flags[r.mjRND_SHADOW] and flags[r.mjRND_REFLECTION] and flags[r.mjRND_SKYBOX]
    CameraConfig().apply_flags(flags)
    assert not (flags[r.mjRND_SHADOW] or flags[r.mjRND_REFLECTION] or flags[r.mjRND_SKYBOX])
