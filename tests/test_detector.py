"""The colour detector and frame confirmation.

Unit tests on drawn images pin the detector's geometry; the scoring tests run
it on rendered frames of the bundled worlds against MuJoCo's segmentation
render (which geom each pixel shows), with targets of every palette colour and
shape at random, robots and walls in view, under three lighting set-ups.
"""

from __future__ import annotations

# isort: off
import mjsearch  # noqa: F401  (MUJOCO_GL=egl before MuJoCo loads its GL bindings)
# isort: on

import contextlib
import math
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.perception.camera import Camera, CameraConfig
from mjsearch.perception.confirm import ConfirmConfig, Confirmed, Confirmer
from mjsearch.perception.detector import (
    Detection,
    DetectorConfig,
    PinholeCamera,
    classify,
    detect,
)
from mjsearch.robot.model import CAMERA, FREE_JOINT, PAN_JOINT, TILT_JOINT
from mjsearch.world.attach import attach_robot
from mjsearch.world.palette import TARGET_COLORS
from mjsearch.world.semantics import World, load_world
from mjsearch.world.targets import TARGET_SHAPES, add_target, target_centre_height

GREY = (128, 128, 128)
W, H = 320, 240
CAM = "robot_0/" + CAMERA


def _rgb255(name: str) -> tuple[int, int, int]:
    return tuple(int(round(c * 255)) for c in TARGET_COLORS[name][:3])


def _canvas() -> np.ndarray:
    return np.full((H, W, 3), GREY, np.uint8)


# --- drawn images ------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(TARGET_COLORS))
def test_one_disc_of_each_color(name: str) -> None:
    img = _canvas()
    cv2.circle(img, (100, 80), 12, _rgb255(name), thickness=-1)
    (det,) = detect(img)
    assert det.color == name
    # x1, y1 exclusive; the opening trims the disc's one-pixel tips
    assert np.allclose(det.bbox, (88, 68, 113, 93), atol=1)
    drawn = int(np.count_nonzero(np.any(img != GREY, axis=2)))
    assert drawn - 16 <= det.pixels <= drawn
    assert det.centroid == pytest.approx((100.5, 80.5), abs=0.05)  # pixel centres at +0.5
    assert det.range_m is None and det.world_xyz is None and det.bearing_rad is None


def test_blobs_of_several_colors_sorted_by_palette_then_size() -> None:
    img = _canvas()
    cv2.rectangle(img, (10, 10), (29, 49), _rgb255("blue"), -1)
    cv2.rectangle(img, (200, 100), (249, 199), _rgb255("blue"), -1)
    cv2.rectangle(img, (100, 150), (119, 169), _rgb255("red"), -1)
    dets = detect(img)
    assert [(d.color, d.pixels) for d in dets] == [("red", 400), ("blue", 5000), ("blue", 800)]


def test_small_blobs_and_slivers_are_dropped() -> None:
    img = _canvas()
    cv2.rectangle(img, (10, 10), (13, 13), _rgb255("green"), -1)  # 16 px < min_pixels
    cv2.line(img, (50, 0), (50, 239), _rgb255("yellow"), 1)  # 240 px, one wide
    cv2.rectangle(img, (100, 100), (103, 104), _rgb255("cyan"), -1)  # 20 px: kept
    assert [d.color for d in detect(img)] == ["cyan"]
    assert detect(img, config=DetectorConfig(min_pixels=21)) == []


def test_office_colors_are_never_detected() -> None:
    img = _canvas()
    colors = [(0.82, 0.80, 0.76), (0.42, 0.42, 0.44), (0.55, 0.50, 0.44), (0.22, 0.22, 0.24)]
    for i, c in enumerate(colors):
        for gain in (0.3, 1.0, 1.4):
            rgb = tuple(int(min(255, v * gain * 255)) for v in c)
            x = 20 + 70 * i
            y = int(20 + 70 * (gain - 0.3))
            cv2.rectangle(img, (x, y), (x + 60, y + 60), rgb, -1)
    assert detect(img) == []


def test_blob_touching_the_image_border() -> None:
    img = _canvas()
    cv2.rectangle(img, (0, 0), (9, 9), _rgb255("magenta"), -1)
    cv2.rectangle(img, (W - 8, H - 8), (W - 1, H - 1), _rgb255("magenta"), -1)
    cv2.rectangle(img, (0, 100), (1, 139), _rgb255("magenta"), -1)  # 2 px wide: dropped
    dets = detect(img)
    assert sorted(d.bbox for d in dets) == [(0, 0, 10, 10), (W - 8, H - 8, W, H)]


def _reference_blobs(img: np.ndarray, config: DetectorConfig) -> list[tuple]:
    """The detector's steps 1-2 at full resolution everywhere (no coarse pass)."""
    classes = classify(img)
    kernel = np.ones((config.open_px, config.open_px), np.uint8)
    out = []
    for index, name in enumerate(TARGET_COLORS, start=1):
        mask = (classes == index).astype(np.uint8)
        mask = cv2.morphologyEx(
            mask, cv2.MORPH_OPEN, kernel, borderType=cv2.BORDER_CONSTANT, borderValue=0
        )
        n, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        blobs = sorted((s for s in stats[1:] if s[4] >= config.min_pixels), key=lambda s: -s[4])
        out += [(name, (s[0], s[1], s[0] + s[2], s[1] + s[3]), s[4]) for s in blobs]
    return out


_rects = st.lists(
    st.tuples(
        st.sampled_from(list(TARGET_COLORS)),
        st.integers(0, W - 1),
        st.integers(0, H - 1),
        st.integers(1, 40),
        st.integers(1, 40),
    ),
    max_size=8,
)


@settings(max_examples=150, deadline=None)
@given(rects=_rects, min_pixels=st.integers(1, 60))
def test_coarse_pass_misses_nothing(rects, min_pixels) -> None:
    """Blobs of any size and place, overlapping or not: the same as full resolution."""
    img = _canvas()
    for name, x, y, w, h in rects:
        cv2.rectangle(img, (x, y), (x + w - 1, y + h - 1), _rgb255(name), -1)
    config = DetectorConfig(min_pixels=min_pixels)
    got = [(d.color, d.bbox, d.pixels) for d in detect(img, config=config)]
    assert got == _reference_blobs(img, config)


def test_bad_input_says_what_is_wrong() -> None:
    with pytest.raises(ValueError, match="uint8"):
        detect(np.zeros((H, W, 3), np.float32))
    with pytest.raises(ValueError, match="H x W x 3"):
        detect(np.zeros((H, W), np.uint8))
    with pytest.raises(ValueError, match="depth shape"):
        detect(_canvas(), np.ones((H // 2, W), np.float32))


def _camera(position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> PinholeCamera:
    """A level camera looking along world +x rotated by ``yaw`` (rad) about +z."""
    c, s = math.cos(yaw), math.sin(yaw)
    forward, left, up = np.array([c, s, 0.0]), np.array([-s, c, 0.0]), np.array([0.0, 0.0, 1.0])
    rotation = np.stack([-left, up, -forward], axis=1)  # columns: camera x, y, z in world
    return PinholeCamera.from_fovy(W, H, 45.0, position, rotation)


def test_world_position_from_depth() -> None:
    img = _canvas()
    cv2.rectangle(img, (200, 100), (219, 139), _rgb255("red"), -1)
    depth = np.full((H, W), 50.0, np.float32)
    depth[100:140, 200:220] = 3.0
    cam = _camera(position=(1.0, 2.0, 0.33), yaw=0.5)
    (flat,) = detect(img, depth, cam, DetectorConfig(centre_offset_m=0.0))
    surface = cam.pixel_to_world(210.0, 120.0, 3.0)
    assert flat.depth_m == pytest.approx(3.0)
    assert flat.world_xyz == pytest.approx(tuple(surface), abs=1e-9)
    assert flat.bearing_rad == pytest.approx(math.atan2(160 - 210, cam.fx))
    assert flat.bearing_rad < 0  # right of the optical axis
    assert flat.range_m == pytest.approx(np.linalg.norm(surface - cam.position))
    (pushed,) = detect(img, depth, cam)  # default: 0.15 m further, horizontally
    ray = surface - cam.position
    horizontal = np.array([ray[0], ray[1], 0.0]) / math.hypot(ray[0], ray[1])
    assert pushed.world_xyz == pytest.approx(tuple(surface + 0.15 * horizontal), abs=1e-9)


def test_depth_is_the_median_over_the_blob() -> None:
    img = _canvas()
    cv2.rectangle(img, (50, 50), (69, 69), _rgb255("green"), -1)
    depth = np.full((H, W), 2.0, np.float32)
    depth[50:52, 50:70] = 40.0  # a rim of background depth (10 % of the blob)
    (det,) = detect(img, depth, _camera())
    assert det.depth_m == pytest.approx(2.0)


@settings(max_examples=200, deadline=None)
@given(
    u=st.floats(0, W),
    v=st.floats(0, H),
    d=st.floats(0.05, 50),
    yaw=st.floats(-math.pi, math.pi),
    x=st.floats(-10, 10),
)
def test_pixel_world_round_trip_pure(u, v, d, yaw, x) -> None:
    cam = _camera(position=(x, 1.0, 0.3), yaw=yaw)
    p = cam.pixel_to_world(u, v, d)
    u2, v2, d2 = cam.world_to_pixel(p)
    assert (float(u2), float(v2), float(d2)) == pytest.approx((u, v, d), rel=1e-9, abs=1e-6)


# --- targets ------------------------------------------------------------------------------


def test_add_target_shapes_sizes_and_collisions() -> None:
    world = load_world("office_06")
    spec = world.spec()
    attach_robot(spec, 0, 2.0, 5.35, 0.0)
    for k, shape in enumerate(TARGET_SHAPES):
        add_target(spec, k, list(TARGET_COLORS)[k], 2.0 + 0.25 * (k == 0), 5.35 + 2 * k, shape)
    add_target(spec, "fixed", (0.9, 0.1, 0.5, 1.0), 6.0, 5.35)  # any RGBA works too
    for bad, match in (
        ({"color": "orange"}, "palette"),
        ({"shape": "cone"}, "shape"),
        ({"k": 0}, "exists"),
    ):
        args = {"k": 9, "color": "red", "shape": "box", **bad}
        with pytest.raises(ValueError, match=match):
            add_target(spec, args["k"], args["color"], 8.0, 5.0, args["shape"])
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for k, shape in enumerate(TARGET_SHAPES):
        g = model.geom(f"target/{k}")
        assert model.body(f"target/{k}").jntnum == 0  # static: it never moves
        assert (g.contype, g.conaffinity, g.group) == (1, 1, 0)
        assert data.geom_xpos[g.id][2] == pytest.approx(target_centre_height(shape))
        assert g.rgba.tolist() == pytest.approx(TARGET_COLORS[list(TARGET_COLORS)[k]])
    assert model.geom("target/0").size[:2].tolist() == pytest.approx([0.15, 0.25])
    # The robot stands 0.25 m from the cylinder's centre: its chassis touches the target.
    chassis = model.geom("robot_0/chassis_collision").id
    pairs = {frozenset((c.geom1, c.geom2)) for c in data.contact[: data.ncon]}
    assert frozenset((chassis, model.geom("target/0").id)) in pairs
    for _ in range(20):
        mujoco.mj_step(model, data)
    assert data.warning.number.sum() == 0


# --- confirmation --------------------------------------------------------------------------


def _det(color: str, xyz, pixels: int = 100) -> Detection:
    return Detection(color, (0, 0, 10, 10), pixels, (5.0, 5.0), 1.0, 1.0, 0.0, xyz)


def test_confirmed_after_k_consistent_frames_at_their_mean() -> None:
    c = Confirmer(ConfirmConfig(frames=3, tolerance_m=0.5))
    assert c.update([_det("red", (1.0, 2.0, 0.25))], 0.0) == []
    assert c.update([_det("red", (1.1, 2.0, 0.25))], 0.2) == []
    (found,) = c.update([_det("red", (1.2, 2.3, 0.25))], 0.4)
    assert found == Confirmed("red", pytest.approx((1.1, 2.1, 0.25)), 3, 0.4)
    assert c.update([_det("red", (1.2, 2.3, 0.25))], 0.6) == []  # once only
    assert set(c.confirmed) == {"red"}


def test_a_missed_frame_or_a_jump_restarts_the_run() -> None:
    c = Confirmer()
    c.update([_det("blue", (0.0, 0.0, 0.2))])
    c.update([_det("blue", (0.0, 0.1, 0.2))])
    c.update([])  # gap
    c.update([_det("blue", (0.0, 0.0, 0.2))])
    c.update([_det("blue", (0.0, 0.1, 0.2))])
    assert c.update([_det("blue", (3.0, 0.0, 0.2))]) == []  # jump: new run from here
    c.update([_det("blue", (3.1, 0.0, 0.2))])
    (found,) = c.update([_det("blue", (3.0, 0.1, 0.2))])
    assert found.position[0] == pytest.approx(3.0333, abs=1e-3)


def test_same_color_twice_in_a_frame_follows_the_run() -> None:
    c = Confirmer(ConfirmConfig(frames=2))
    c.update([_det("cyan", (5.0, 5.0, 0.2), 500)])
    (found,) = c.update([_det("cyan", (0.0, 0.0, 0.2), 900), _det("cyan", (5.1, 5.0, 0.2), 50)])
    assert found.position == pytest.approx((5.05, 5.0, 0.2))


def test_detections_without_position_do_not_count() -> None:
    c = Confirmer(ConfirmConfig(frames=1))
    assert c.update([Detection("red", (0, 0, 5, 5), 25, (2.5, 2.5))]) == []
    c.reset()
    assert c.confirmed == {}
    with pytest.raises(ValueError, match="frames"):
        ConfirmConfig(frames=0)


# --- rendered frames, scored against segmentation -------------------------------------------

MIN_VISIBLE_PX = 40
_OBJ_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)  # an int: numpy compares enums elementwise in Python
NEAR_M = 6.0

LIGHTING = {
    "world lights": lambda m: None,
    "headlight only, dim": lambda m: (
        m.light_active.__setitem__(slice(None), False),
        m.vis.headlight.ambient.__setitem__(slice(None), 0.15),
        m.vis.headlight.diffuse.__setitem__(slice(None), 0.35),
    ),
    "bright directional + ambient": lambda m: (
        m.vis.headlight.ambient.__setitem__(slice(None), 0.5),
        m.vis.headlight.diffuse.__setitem__(slice(None), 0.3),
        m.light_diffuse.__setitem__(slice(None), 0.8),
    ),
}


@dataclass
class _Scene:
    world: World
    model: mujoco.MjModel
    targets: list[tuple[int, str, np.ndarray]]  # geom id, colour, centre (m)
    points: np.ndarray  # free floor points (x, y), m
    n_robots: int


def _free_points(world: World) -> np.ndarray:
    grid = world.grid(robot_radius=0.35)
    free = grid.free & world.region_masks(grid).any(axis=0)
    rows, cols = np.nonzero(free)
    return np.stack(grid.cell_to_world(rows, cols), axis=1)


def _scene(name: str, rng: np.random.Generator, with_targets: bool, n_robots: int = 4) -> _Scene:
    world = load_world(name)
    spec = world.spec()
    for k in range(n_robots):
        s = world.spawns[k % len(world.spawns)]
        attach_robot(spec, k, s.x + 10.0 * k, s.y, s.yaw)  # moved per frame
    points = _free_points(world)
    placed = []
    if with_targets:
        chosen: list[np.ndarray] = []
        while len(chosen) < len(TARGET_COLORS):
            p = points[rng.integers(len(points))]
            if all(np.hypot(*(p - q)) > 1.2 for q in chosen):
                chosen.append(p)
        for k, (color, (x, y)) in enumerate(zip(TARGET_COLORS, chosen, strict=True)):
            shape = TARGET_SHAPES[int(rng.integers(len(TARGET_SHAPES)))]
            add_target(spec, k, color, float(x), float(y), shape, float(rng.uniform(0, math.pi)))
            placed.append((color, np.array([x, y, target_centre_height(shape)])))
    model = spec.compile()
    targets = [(model.geom(f"target/{k}").id, c, p) for k, (c, p) in enumerate(placed)]
    return _Scene(world, model, targets, points, n_robots)


def _set_robot(model, data, k, x, y, yaw, pan=0.0, tilt=0.0) -> None:
    adr = model.jnt_qposadr[model.joint(f"robot_{k}/{FREE_JOINT}").id]
    data.qpos[adr : adr + 7] = [x, y, 0.0, math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
    data.qpos[model.jnt_qposadr[model.joint(f"robot_{k}/{PAN_JOINT}").id]] = pan
    data.qpos[model.jnt_qposadr[model.joint(f"robot_{k}/{TILT_JOINT}").id]] = tilt


def _in_sight(scene: _Scene, data: mujoco.MjData, x: float, y: float, gid: int) -> bool:
    """Whether a ray from camera height at (x, y) to target ``gid``'s centre hits it first."""
    start = np.array([x, y, 0.33])
    vec = data.geom_xpos[gid] - start
    hit = np.zeros(1, np.int32)
    groups = np.array([1, 0, 0, 0, 0, 0], np.uint8)  # walls, furniture, targets; not robots
    mujoco.mj_ray(scene.model, data, start, vec, groups, 1, -1, hit)
    return int(hit[0]) == gid


def _random_pose(scene: _Scene, data: mujoco.MjData, rng: np.random.Generator) -> None:
    """Robot 0 somewhere free, mostly with a target in sight and within 8 m, facing it
    give or take 20 deg; the other robots scattered in front of it."""
    points = scene.points  # where robot 0 can stand: clear of walls and targets
    for _, _, centre in scene.targets:
        points = points[np.hypot(*(points - centre[:2]).T) > 0.6]
    x, y = points[rng.integers(len(points))]
    yaw = rng.uniform(-math.pi, math.pi)
    if scene.targets and rng.random() < 0.8:
        gid, _, (tx, ty, _) = scene.targets[rng.integers(len(scene.targets))]
        near = points[np.hypot(*(points - (tx, ty)).T) < 8.0]
        for _ in range(30):
            x, y = near[rng.integers(len(near))]
            if _in_sight(scene, data, x, y, gid):
                break
        yaw = math.atan2(ty - y, tx - x) + rng.uniform(-0.35, 0.35)
    _set_robot(scene.model, data, 0, x, y, yaw, rng.uniform(-0.4, 0.4), rng.uniform(-0.15, 0.3))
    for k in range(1, scene.n_robots):
        dist, side = rng.uniform(0.8, 4.0), rng.uniform(-0.4, 0.4)
        rx, ry = x + dist * math.cos(yaw + side), y + dist * math.sin(yaw + side)
        _set_robot(scene.model, data, k, rx, ry, rng.uniform(-math.pi, math.pi))
    mujoco.mj_forward(scene.model, data)


@contextlib.contextmanager
def _segmenter(model: mujoco.MjModel, config: CameraConfig):
    """MuJoCo's own renderer in segmentation mode, tessellated like our camera's."""
    with config.context_quality(model):
        renderer = mujoco.Renderer(model, config.height, config.width)
    renderer.enable_segmentation_rendering()
    try:
        yield renderer
    finally:
        renderer.close()


@dataclass
class _Score:
    detections: int = 0
    true_detections: int = 0
    visible: int = 0  # targets with >= MIN_VISIBLE_PX pixels
    found: int = 0
    errors: list = None  # (3-D error, horizontal error), m, targets within NEAR_M

    def __post_init__(self) -> None:
        self.errors = []

    def add(self, other: _Score) -> None:
        self.detections += other.detections
        self.true_detections += other.true_detections
        self.visible += other.visible
        self.found += other.found
        self.errors += other.errors


def _score_frames(scene: _Scene, n: int, seed: int, lighting: str) -> _Score:
    rng = np.random.default_rng(seed)
    model = scene.model
    saved = (model.light_active.copy(), model.light_diffuse.copy())
    head = (model.vis.headlight.ambient.copy(), model.vis.headlight.diffuse.copy())
    LIGHTING[lighting](model)
    data = mujoco.MjData(model)
    config = CameraConfig()
    score = _Score()
    try:
        with Camera(model, config) as cam, _segmenter(model, config) as seg:
            for _ in range(n):
                _random_pose(scene, data, rng)
                frame = cam.capture(data, CAM)
                seg.update_scene(data, CAM, config.option())
                ids = seg.render()
                geom_ids = np.where(ids[..., 1] == _OBJ_GEOM, ids[..., 0], -1)
                dets = detect(frame.rgb, frame.depth, frame.camera)
                _score_frame(scene, frame.camera, geom_ids, dets, score)
    finally:
        model.light_active[:], model.light_diffuse[:] = saved
        model.vis.headlight.ambient[:], model.vis.headlight.diffuse[:] = head
    return score


def _score_frame(scene, camera, geom_ids, dets, score: _Score) -> None:
    by_color = {color: (gid, centre) for gid, color, centre in scene.targets}
    true_dets: dict[str, Detection] = {}
    for d in dets:
        score.detections += 1
        if d.color not in by_color:
            continue
        gid, _ = by_color[d.color]
        x0, y0, x1, y1 = d.bbox
        if np.any(geom_ids[y0:y1, x0:x1] == gid):
            score.true_detections += 1
            true_dets.setdefault(d.color, d)  # the largest blob of the colour
    for gid, color, centre in scene.targets:
        if np.count_nonzero(geom_ids == gid) < MIN_VISIBLE_PX:
            continue
        score.visible += 1
        d = true_dets.get(color)
        if d is None:
            continue
        score.found += 1
        if math.dist(centre[:2], camera.position[:2]) <= NEAR_M:
            err = np.subtract(d.world_xyz, centre)
            score.errors.append((float(np.linalg.norm(err)), float(np.linalg.norm(err[:2]))))


SCORED_WORLDS = ("office_10", "office_25", "office_40")
FRAMES_PER_WORLD = 150  # 50 per lighting set-up: 450 frames


@pytest.fixture(scope="module")
def scores() -> dict[str, _Score]:
    rng = np.random.default_rng(7)
    out = {name: _Score() for name in LIGHTING}
    per_light = FRAMES_PER_WORLD // len(LIGHTING)
    for w, world in enumerate(SCORED_WORLDS):
        scene = _scene(world, rng, with_targets=True)
        for i, lighting in enumerate(LIGHTING):
            out[lighting].add(_score_frames(scene, per_light, 100 * w + i, lighting))
    return out


def _report(name: str, s: _Score) -> str:
    e = np.array(s.errors) if s.errors else np.zeros((1, 2))
    return (
        f"{name:30s} detections {s.detections:4d} precision "
        f"{s.true_detections / max(s.detections, 1):.4f}  visible {s.visible:4d} recall "
        f"{s.found / max(s.visible, 1):.4f}  position error (<= {NEAR_M:.0f} m, n={len(s.errors)}) "
        f"median {np.median(e[:, 0]):.3f} m p95 {np.percentile(e[:, 0], 95):.3f} m "
        f"(xy: median {np.median(e[:, 1]):.3f} p95 {np.percentile(e[:, 1], 95):.3f})"
    )


def test_detector_against_segmentation(scores: dict[str, _Score], capsys) -> None:
    total = _Score()
    for s in scores.values():
        total.add(s)
    with capsys.disabled():
        print()
        for name, s in scores.items():
            print(_report(name, s))
        print(_report("all", total))
    n_frames = FRAMES_PER_WORLD * len(SCORED_WORLDS)
    assert n_frames >= 300
    assert total.visible >= 200, "too few visible targets to score"
    assert total.true_detections / total.detections >= 0.99
    assert total.found / total.visible >= 0.95
    errors = np.array(total.errors)[:, 0]
    assert len(errors) >= 100
    assert np.median(errors) <= 0.15
    assert np.percentile(errors, 95) <= 0.4
    for name, s in scores.items():  # every lighting set-up on its own, a little looser
        assert s.found / s.visible >= 0.9, name
        assert s.true_detections / max(s.detections, 1) >= 0.98, name


EMPTY_WORLDS = ("office_06", "office_20", "office_30")
EMPTY_FRAMES_PER_WORLD = 72  # 216 frames


def test_no_detections_without_targets() -> None:
    rng = np.random.default_rng(11)
    count, frames = 0, 0
    per_light = EMPTY_FRAMES_PER_WORLD // len(LIGHTING)
    for w, world in enumerate(EMPTY_WORLDS):
        scene = _scene(world, rng, with_targets=False)
        for i, lighting in enumerate(LIGHTING):
            s = _score_frames(scene, per_light, 1000 + 10 * w + i, lighting)
            count += s.detections
            frames += per_light
    assert frames >= 200
    assert count == 0
