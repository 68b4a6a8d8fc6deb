"""Tests of the P3-DX model, its drive kinematics and robot attachment (Menagerie style).

Pinned: the MJCFs compile and step with zero MuJoCo warnings; every element is named; element
counts; the name and physical constants in ``mjsearch.robot.model`` match the compiled model;
driving accuracy (straight line, turn in place); two robots collide without passing through;
the robot's colours are never target-like.
"""

import colorsys
import math

import mujoco
import numpy as np
import pytest

from mjsearch.paths import P3DX_XML
from mjsearch.robot import model as p3dx
from mjsearch.robot.drive import body_twist, wheel_rates
from mjsearch.world.attach import adopt_robot_option, attach_robot, robot_prefix, robot_spec

SCENE_XML = P3DX_XML.parent / "scene.xml"

NAMED_TYPES = (
    mujoco.mjtObj.mjOBJ_BODY,
    mujoco.mjtObj.mjOBJ_JOINT,
    mujoco.mjtObj.mjOBJ_GEOM,
    mujoco.mjtObj.mjOBJ_SITE,
    mujoco.mjtObj.mjOBJ_CAMERA,
    mujoco.mjtObj.mjOBJ_LIGHT,
    mujoco.mjtObj.mjOBJ_MATERIAL,
    mujoco.mjtObj.mjOBJ_TEXTURE,
    mujoco.mjtObj.mjOBJ_ACTUATOR,
    mujoco.mjtObj.mjOBJ_SENSOR,
)
COUNT_FIELD = {
    mujoco.mjtObj.mjOBJ_BODY: "nbody",
    mujoco.mjtObj.mjOBJ_JOINT: "njnt",
    mujoco.mjtObj.mjOBJ_GEOM: "ngeom",
    mujoco.mjtObj.mjOBJ_SITE: "nsite",
    mujoco.mjtObj.mjOBJ_CAMERA: "ncam",
    mujoco.mjtObj.mjOBJ_LIGHT: "nlight",
    mujoco.mjtObj.mjOBJ_MATERIAL: "nmat",
    mujoco.mjtObj.mjOBJ_TEXTURE: "ntex",
    mujoco.mjtObj.mjOBJ_ACTUATOR: "nu",
    mujoco.mjtObj.mjOBJ_SENSOR: "nsensor",
}
WARNINGS = [w for name, w in mujoco.mjtWarning.__members__.items() if name != "mjNWARNING"]

SETTLE_S = 0.5


# --- helpers ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def robot_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(P3DX_XML))


@pytest.fixture(scope="module")
def scene_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE_XML))


def assert_no_warnings(data: mujoco.MjData) -> None:
    counts = {w.name: data.warning[int(w)].number for w in WARNINGS}
    assert not any(counts.values()), f"MuJoCo warnings: {counts}"


def yaw_of(quat: np.ndarray) -> float:
    w, x, y, z = quat
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def step_for(model: mujoco.MjModel, data: mujoco.MjData, seconds: float) -> None:
    mujoco.mj_step(model, data, nstep=round(seconds / model.opt.timestep))


def set_twist(data: mujoco.MjData, v: float, omega: float, prefix: str = "") -> None:
    left, right = wheel_rates(v, omega)
    data.actuator(prefix + p3dx.WHEEL_LEFT_ACTUATOR).ctrl = left
    data.actuator(prefix + p3dx.WHEEL_RIGHT_ACTUATOR).ctrl = right


def floor_world() -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    adopt_robot_option(spec)
    spec.worldbody.add_light(name="sun", pos=[0, 0, 3], dir=[0, 0, -1])
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    return spec


# --- compile, names, counts --------------------------------------------------------------------


@pytest.mark.parametrize("path", [P3DX_XML, SCENE_XML], ids=["p3dx", "scene"])
def test_compiles_and_steps_without_warnings(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    step_for(model, data, 1.0)
    assert_no_warnings(data)


@pytest.mark.parametrize("path", [P3DX_XML, SCENE_XML], ids=["p3dx", "scene"])
def test_every_element_named(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    for obj in NAMED_TYPES:
        first = 1 if obj == mujoco.mjtObj.mjOBJ_BODY else 0  # body 0 is the world
        for i in range(first, getattr(model, COUNT_FIELD[obj])):
            assert mujoco.mj_id2name(model, obj, i), f"unnamed {obj.name} #{i} in {path.name}"


def test_pinned_counts(robot_model):
    m = robot_model
    assert m.nbody == 6  # world, base, 2 wheels, pan, tilt
    assert m.njnt == 5  # free, 2 wheels, pan, tilt
    assert m.nu == 4
    assert m.ncam == 1
    assert m.nsite == 2 + p3dx.NUM_SONARS  # imu, laser, sonar ring
    assert m.nsensor == 5
    for name in p3dx.WHEEL_ACTUATORS:
        assert m.actuator(name).biastype[0] == mujoco.mjtBias.mjBIAS_AFFINE
        assert m.actuator(name).biasprm[1] == 0.0 and m.actuator(name).biasprm[2] < 0.0
    for name in p3dx.HEAD_ACTUATORS:
        assert m.actuator(name).biasprm[1] < 0.0  # position servo
    sonars = [m.site(i).name for i in range(m.nsite) if m.site(i).name.startswith("sonar_")]
    assert sonars == list(p3dx.SONAR_SITES)
    colliding = [
        m.geom(i).name for i in range(m.ngeom) if m.geom_contype[i] or m.geom_conaffinity[i]
    ]
    assert sorted(colliding) == sorted(p3dx.COLLISION_GEOMS)


def test_name_constants_resolve(robot_model):
    m = robot_model
    for name in (p3dx.BASE_BODY, p3dx.WHEEL_LEFT_BODY, p3dx.WHEEL_RIGHT_BODY):
        m.body(name)
    for name in (p3dx.PAN_BODY, p3dx.TILT_BODY):
        m.body(name)
    for name in (p3dx.FREE_JOINT, p3dx.WHEEL_LEFT_JOINT, p3dx.WHEEL_RIGHT_JOINT):
        m.joint(name)
    for name in (p3dx.PAN_JOINT, p3dx.TILT_JOINT):
        m.joint(name)
    for name in (*p3dx.WHEEL_ACTUATORS, *p3dx.HEAD_ACTUATORS):
        m.actuator(name)
    for name in (p3dx.IMU_SITE, p3dx.LASER_SITE, *p3dx.SONAR_SITES):
        assert m.site(name).group[0] == p3dx.SENSOR_SITE_GROUP
    m.camera(p3dx.CAMERA)
    for name in (
        p3dx.BASE_POS_SENSOR,
        p3dx.BASE_QUAT_SENSOR,
        p3dx.BASE_GYRO_SENSOR,
        p3dx.WHEEL_LEFT_VEL_SENSOR,
        p3dx.WHEEL_RIGHT_VEL_SENSOR,
    ):
        m.sensor(name)


def test_physical_constants_match_model(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    left = m.body(p3dx.WHEEL_LEFT_BODY)
    right = m.body(p3dx.WHEEL_RIGHT_BODY)
    assert left.pos[1] - right.pos[1] == pytest.approx(p3dx.TRACK_M)
    assert left.pos[2] == pytest.approx(p3dx.WHEEL_RADIUS_M)
    assert m.geom(p3dx.WHEEL_LEFT_GEOM).size[0] == pytest.approx(p3dx.WHEEL_RADIUS_M)
    for name in p3dx.WHEEL_ACTUATORS:
        lo, hi = m.actuator(name).ctrlrange
        assert hi == pytest.approx(p3dx.MAX_WHEEL_RATE, abs=0.01) and lo == -hi
    assert m.actuator(p3dx.PAN_ACTUATOR).ctrlrange == pytest.approx(p3dx.PAN_RANGE_RAD, abs=1e-5)
    assert m.actuator(p3dx.TILT_ACTUATOR).ctrlrange == pytest.approx(p3dx.TILT_RANGE_RAD, abs=1e-5)
    assert m.jnt_range[m.joint(p3dx.PAN_JOINT).id] == pytest.approx(p3dx.PAN_RANGE_RAD, abs=1e-5)
    base = m.body(p3dx.BASE_BODY).id
    assert m.body_subtreemass[base] == pytest.approx(p3dx.MASS_KG)

    cam = data.cam(p3dx.CAMERA)
    assert cam.xpos[2] == pytest.approx(p3dx.CAMERA_HEIGHT_M, abs=1e-6)
    assert m.cam_fovy[m.camera(p3dx.CAMERA).id] == pytest.approx(p3dx.CAMERA_FOVY_DEG)
    view = -cam.xmat.reshape(3, 3)[:, 2]  # MuJoCo cameras look along -z
    image_up = cam.xmat.reshape(3, 3)[:, 1]
    np.testing.assert_allclose(view, [1, 0, 0], atol=1e-9)
    np.testing.assert_allclose(image_up, [0, 0, 1], atol=1e-9)

    assert data.site(p3dx.LASER_SITE).xpos[2] == pytest.approx(p3dx.LASER_HEIGHT_M)
    for name in p3dx.SONAR_SITES:
        site = data.site(name)
        assert site.xpos[2] == pytest.approx(p3dx.SONAR_HEIGHT_M)
        beam = site.xmat.reshape(3, 3)[:, 0]
        assert beam[2] == pytest.approx(0.0, abs=1e-9)
        assert np.dot(beam[:2], site.xpos[:2]) > 0.0  # beams point outward

    # ROBOT_RADIUS_M contains every collision geom's footprint, and is tight (within 1 cm).
    chassis = data.geom(p3dx.CHASSIS_GEOM)
    half = m.geom(p3dx.CHASSIS_GEOM).size
    corners = [
        chassis.xpos[:2] + np.array([sx * half[0], sy * half[1]])
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]
    wheel_y = p3dx.TRACK_M / 2 + p3dx.WHEEL_WIDTH_M / 2
    extents = [np.linalg.norm(c) for c in corners] + [math.hypot(p3dx.WHEEL_RADIUS_M, wheel_y)]
    assert max(extents) <= p3dx.ROBOT_RADIUS_M + 1e-9
    assert max(extents) > p3dx.ROBOT_RADIUS_M - 0.01
    assert 2 * wheel_y == pytest.approx(p3dx.BODY_WIDTH_M, abs=0.005)
    assert half[0] * 2 == pytest.approx(p3dx.BODY_LENGTH_M)


def test_robot_rests_without_self_contacts(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    step_for(m, data, 1.0)
    floor = m.geom("floor").id
    pairs = {tuple(sorted((c.geom[0], c.geom[1]))) for c in data.contact[: data.ncon]}
    assert all(floor in pair for pair in pairs), "robot parts touch each other"
    touching = {g for pair in pairs for g in pair} - {floor}
    names = {m.geom(g).name for g in touching}
    assert names == {p3dx.CASTER_GEOM, p3dx.WHEEL_LEFT_GEOM, p3dx.WHEEL_RIGHT_GEOM}


def test_sensor_rays_clear_of_own_robot(scene_model):
    """Laser fan and sonar beams leave the robot without hitting its own geoms (any group),
    once the base body is excluded: the wheels and the head are out of every beam."""
    m = scene_model
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    base = m.body(p3dx.BASE_BODY).id
    laser = data.site(p3dx.LASER_SITE)
    angles = np.linspace(-p3dx.LASER_FOV_RAD / 2, p3dx.LASER_FOV_RAD / 2, 181)
    local = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
    beams = [(laser.xpos, (local @ laser.xmat.reshape(3, 3).T).ravel(), len(angles))]
    for name in p3dx.SONAR_SITES:
        site = data.site(name)
        beams.append((site.xpos, site.xmat.reshape(3, 3)[:, 0].copy(), 1))
    for origin, vec, nray in beams:
        geomid = np.zeros(nray, np.int32)
        dist = np.zeros(nray)
        mujoco.mj_multiRay(
            m, data, origin, vec, None, True, base, geomid, dist, None, nray, p3dx.LASER_RANGE_M
        )
        hits = {m.geom(g).name for g in geomid if g >= 0}
        assert not hits, f"beam from {origin} hits the robot itself: {hits}"


def test_colors_not_target_like(robot_model):
    m = robot_model
    for i in range(m.ngeom):
        r, g, b, _ = m.geom_rgba[i]
        if m.geom_matid[i] >= 0:
            r, g, b, _ = m.mat_rgba[m.geom_matid[i]]
        _, s, v = colorsys.rgb_to_hsv(r, g, b)
        assert s < 0.35 or v < 0.35, f"geom {m.geom(i).name!r} rgba looks like a target"


# --- dynamics ----------------------------------------------------------------------------------


def test_random_commands_for_60_s(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    rng = np.random.default_rng(20240613)
    lo, hi = m.actuator_ctrlrange.T
    hold = round(0.5 / m.opt.timestep)
    min_up = 1.0
    for _ in range(round(60.0 / 0.5)):
        data.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(m, data, nstep=hold)
        assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
        min_up = min(min_up, data.body(p3dx.BASE_BODY).xmat[8])
    assert_no_warnings(data)
    assert min_up > math.cos(math.radians(10.0)), "the robot tipped over"


def test_straight_line(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    set_twist(data, 0.5, 0.0)
    step_for(m, data, SETTLE_S)
    start = data.qpos[:2].copy()
    yaw0 = yaw_of(data.qpos[3:7])
    step_for(m, data, 10.0)
    distance = np.linalg.norm(data.qpos[:2] - start)
    drift_deg = math.degrees(abs(wrap(yaw_of(data.qpos[3:7]) - yaw0)))
    assert distance == pytest.approx(5.0, rel=0.02)
    assert drift_deg < 2.0
    assert_no_warnings(data)


def test_turn_in_place(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    omega = math.radians(90.0)
    set_twist(data, 0.0, omega)
    step_for(m, data, SETTLE_S)
    start = data.qpos[:2].copy()
    duration = 4.0
    turned = 0.0
    drift = 0.0
    previous = yaw_of(data.qpos[3:7])
    for _ in range(round(duration / m.opt.timestep)):
        mujoco.mj_step(m, data)
        now = yaw_of(data.qpos[3:7])
        turned += wrap(now - previous)
        previous = now
        drift = max(drift, float(np.linalg.norm(data.qpos[:2] - start)))
    assert turned / duration == pytest.approx(omega, rel=0.05)
    assert drift < 0.05
    assert_no_warnings(data)


def test_head_servos_reach_targets(scene_model):
    m = scene_model
    data = mujoco.MjData(m)
    data.actuator(p3dx.PAN_ACTUATOR).ctrl = math.radians(90.0)
    data.actuator(p3dx.TILT_ACTUATOR).ctrl = math.radians(20.0)
    step_for(m, data, 2.0)
    assert data.joint(p3dx.PAN_JOINT).qpos[0] == pytest.approx(math.radians(90.0), abs=0.02)
    assert data.joint(p3dx.TILT_JOINT).qpos[0] == pytest.approx(math.radians(20.0), abs=0.02)
    # Positive tilt looks down; a 90 deg pan looks left (+y).
    view = -data.cam(p3dx.CAMERA).xmat.reshape(3, 3)[:, 2]
    assert view[1] > 0.9 and view[2] < -0.3


def test_two_robots_collide_without_passing_through():
    spec = floor_world()
    prefixes = [attach_robot(spec, 0, -1.0, 0.0, 0.0), attach_robot(spec, 1, 1.0, 0.0, math.pi)]
    assert prefixes == [robot_prefix(0), robot_prefix(1)]
    m = spec.compile()
    data = mujoco.MjData(m)
    roots = [m.body(p + p3dx.BASE_BODY).id for p in prefixes]
    chassis = [m.geom(p + p3dx.CHASSIS_GEOM).id for p in prefixes]
    for prefix in prefixes:
        set_twist(data, 0.5, 0.0, prefix)
    robot_contacts = 0
    min_gap = math.inf
    for _ in range(round(4.0 / m.opt.timestep)):
        mujoco.mj_step(m, data)
        for c in data.contact[: data.ncon]:
            owners = {int(m.body_rootid[m.geom_bodyid[g]]) for g in c.geom}
            robot_contacts += owners == set(roots)
        gap = np.linalg.norm(data.geom_xpos[chassis[0]][:2] - data.geom_xpos[chassis[1]][:2])
        min_gap = min(min_gap, float(gap))
    assert robot_contacts > 0, "the robots never touched"
    assert min_gap > p3dx.BODY_LENGTH_M - 0.01, f"chassis centres {min_gap:.3f} m apart"
    assert_no_warnings(data)


def test_attach_places_robot_and_rejects_duplicates():
    spec = floor_world()
    attach_robot(spec, 3, 1.5, -2.0, math.radians(30.0))
    with pytest.raises(ValueError, match="already attached"):
        attach_robot(spec, 3, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=">= 0"):
        attach_robot(spec, -1, 0.0, 0.0, 0.0)
    m = spec.compile()
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    base = data.body("robot_3/" + p3dx.BASE_BODY)
    np.testing.assert_allclose(base.xpos, [1.5, -2.0, 0.0], atol=1e-12)
    assert yaw_of(base.xquat) == pytest.approx(math.radians(30.0))
    assert m.opt.timestep == robot_spec().option.timestep  # adopt_robot_option


def test_attach_keeps_world_option_without_warning():
    """A world with MuJoCo's default options (Euler, 2 ms) keeps them, with no attach-conflict
    warning (pytest turns warnings into errors), and the robot still drives accurately."""
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    prefix = attach_robot(spec, 0, 0.0, 0.0, 0.0)
    m = spec.compile()
    assert m.opt.timestep == 0.002
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    data = mujoco.MjData(m)
    set_twist(data, 1.0, 0.0, prefix)
    step_for(m, data, SETTLE_S)
    x0 = data.body(prefix + p3dx.BASE_BODY).xpos[0]
    step_for(m, data, 2.0)
    assert data.body(prefix + p3dx.BASE_BODY).xpos[0] - x0 == pytest.approx(2.0, rel=0.02)
    assert_no_warnings(data)


# --- drive kinematics --------------------------------------------------------------------------


def test_wheel_rates_known_values():
    left, right = wheel_rates(p3dx.MAX_SPEED_MPS, 0.0)
    assert left == pytest.approx(p3dx.MAX_WHEEL_RATE) and right == pytest.approx(left)
    left, right = wheel_rates(0.0, 1.0)
    assert right == pytest.approx(p3dx.TRACK_M / 2 / p3dx.WHEEL_RADIUS_M) and left == -right


def test_wheel_rates_round_trip():
    rng = np.random.default_rng(7)
    for v, omega in rng.uniform([-0.6, -2.0], [0.6, 2.0], size=(200, 2)):
        left, right = wheel_rates(v, omega)
        assert max(abs(left), abs(right)) <= p3dx.MAX_WHEEL_RATE
        assert body_twist(left, right) == pytest.approx((v, omega))


def test_wheel_rates_clamp_keeps_curvature():
    for v, omega in [(2.0, 0.0), (1.5, 1.0), (-1.5, 2.0), (0.0, 20.0)]:
        left, right = wheel_rates(v, omega)
        assert max(abs(left), abs(right)) == pytest.approx(p3dx.MAX_WHEEL_RATE)
        v_out, omega_out = body_twist(left, right)
        if v != 0.0:
            assert omega_out / v_out == pytest.approx(omega / v)
        else:
            assert v_out == pytest.approx(0.0, abs=1e-12) and omega_out > 0.0
