"""Heterogeneous teams: per-robot speeds, camera rates and fields of view (planner
contract, graph simulator, the per-robot derivations, full MuJoCo runs, configuration,
command line and experiment files)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from mjsearch import cli
from mjsearch.experiments.spec import ExperimentError, parse_experiment
from mjsearch.perception.camera import pinhole
from mjsearch.perception.view_gate import ANGLE_MARGIN
from mjsearch.planning.dpe import COORDINATIONS, dpe_utilities
from mjsearch.planning.regions import ViewModel
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.sim import heterogeneous as het
from mjsearch.sim.config import KEY_OMITS_AT_DEFAULT, ConfigError, RunConfig
from mjsearch.sim.graph import TimeModel, run_episode, synthetic_office
from mjsearch.sim.runner import run_graph


# ------------------------------------------------------------ planner contract
@pytest.mark.parametrize("coordination", COORDINATIONS)
@pytest.mark.parametrize("horizon", [1, 2, 3])
def test_equal_rows_give_the_team_utilities(coordination, horizon):
    rng = np.random.default_rng(5)
    n, j = 3, 5
    for _ in range(10):
        p = rng.random(j)
        p[rng.integers(j)] = 0.0
        p /= p.sum()
        travel = rng.uniform(0, 30, (n, j))
        cover = rng.uniform(1, 20, j)
        inter = rng.uniform(0, 30, (j, j))
        np.fill_diagonal(inter, 0.0)
        choices = rng.integers(-1, j, n)
        busy = np.zeros(n, dtype=bool)
        kw = dict(coordination=coordination, horizon=horizon)
        for robot in range(n):
            team = dpe_utilities(p, travel, cover, inter, robot, choices, busy, **kw)
            rows = np.tile(cover, (n, 1))
            inters = np.tile(inter, (n, 1, 1))
            for c, m in ((rows, inter), (cover, inters), (rows, inters)):
                u = dpe_utilities(p, travel, c, m, robot, choices, busy, **kw)
                np.testing.assert_array_equal(u, team)


def test_hand_slow_robot_uses_its_own_times():
    # Robot 1 is half as fast: its travel, coverage and inter times are twice robot 0's.
    p = [0.5, 0.3, 0.2]
    travel = [[2.0, 4.0, 6.0], [4.0, 8.0, 12.0]]
    cover = [[10.0, 10.0, 10.0], [20.0, 20.0, 20.0]]
    base = np.full((3, 3), 5.0)
    np.fill_diagonal(base, 0.0)
    inter = np.stack([base, 2 * base])
    none = [-1, -1]
    busy = [False, False]
    # U(n) = p_n / (t_n + t_cn) + max_{m≠n} p_m / (t_{n→m} + t_cm), own times
    u1 = dpe_utilities(p, travel, cover, inter, 1, none, busy)
    np.testing.assert_allclose(
        u1, [0.5 / 24 + 0.3 / 30, 0.3 / 28 + 0.5 / 30, 0.2 / 32 + 0.5 / 30], rtol=1e-12
    )
    u0 = dpe_utilities(p, travel, cover, inter, 0, none, busy)
    np.testing.assert_allclose(
        u0, [0.5 / 12 + 0.3 / 15, 0.3 / 14 + 0.5 / 15, 0.2 / 16 + 0.5 / 15], rtol=1e-12
    )
    # robot 0 has chosen region 0: h_1(0) = k3 · t_0^1 / t_0^0 = 0.5 · 4 / 2 = 1
    u = dpe_utilities(p, travel, cover, inter, 1, [0, -1], busy)
    np.testing.assert_allclose(u, u1, rtol=1e-12)
    u = dpe_utilities(p, travel, cover, inter, 1, [1, -1], busy)  # h_1(1) = 0.5 · 8 / 4
    np.testing.assert_allclose(u, u1, rtol=1e-12)
    u = dpe_utilities(p, travel, cover, inter, 0, [-1, 2], busy)  # h_0(2) = 0.5 · 6 / 12
    np.testing.assert_allclose(u, [u0[0], u0[1], 0.25 * u0[2]], rtol=1e-12)


@pytest.mark.parametrize(
    ("cover", "inter", "match"),
    [
        (np.ones((3, 3)), np.zeros((3, 3)), r"cover must have shape \(3,\).*\(2, 3\)"),
        (np.ones((2, 4)), np.zeros((3, 3)), r"cover must have shape"),
        (np.ones(3), np.zeros((3, 3, 3)), r"inter must have shape \(3, 3\).*\(2, 3, 3\)"),
        (np.ones(3), np.zeros((2, 3, 4)), r"inter must have shape"),
        (np.ones(3), [[0, 1], [1, 0, 2]], r"inter must be an array"),
        (-np.ones((2, 3)), np.zeros((3, 3)), r"cover\[0, 0\].*negative"),
    ],
)
def test_bad_per_robot_shapes(cover, inter, match):
    travel = np.ones((2, 3))
    with pytest.raises(ValueError, match=match):
        dpe_utilities([0.5, 0.3, 0.2], travel, cover, inter, 0, [-1, -1], [False, False])


def test_inputs_not_mutated():
    cover = np.array([[1.0, 2.0], [3.0, 4.0]])
    inter = np.zeros((2, 2, 2))
    c0, i0 = cover.copy(), inter.copy()
    dpe_utilities([0.5, 0.5], np.ones((2, 2)), cover, inter, 1, [-1, -1], [False, False])
    np.testing.assert_array_equal(cover, c0)
    np.testing.assert_array_equal(inter, i0)


# ------------------------------------------------------------ graph simulator
def _episode(model, office, name="DPE", seed=3):
    return run_episode(
        model,
        office.prior,
        office.floor_points,
        strategy=StrategyConfig(name=name),
        seed=seed,
        n_targets=3,
    )


@pytest.mark.parametrize("name", ["RS", "PB", "DPE"])
def test_unit_scale_is_bit_identical(name):
    office = synthetic_office(12, seed=2, n_robots=2)
    ones = dataclasses.replace(office.model, speed_scale=np.ones(2))
    a, b = _episode(office.model, office, name), _episode(ones, office, name)
    assert json.dumps(a.to_dict()) == json.dumps(b.to_dict())


@pytest.mark.parametrize("name", ["RS", "PB", "DPE"])
def test_one_slow_robot_takes_twice_as_long(name):
    # One robot at half speed: every duration doubles, the choices do not change.
    office = synthetic_office(12, seed=2, n_robots=1)
    slow = dataclasses.replace(office.model, speed_scale=np.array([2.0]))
    a, b = _episode(office.model, office, name), _episode(slow, office, name)
    assert b.search_time == pytest.approx(2 * a.search_time, rel=1e-9)
    ca, cb = a.record["coverage"], b.record["coverage"]
    assert [c["region"] for c in ca] == [c["region"] for c in cb]
    for x, y in zip(ca, cb, strict=True):
        assert y["start"] == pytest.approx(2 * x["start"], rel=1e-9)


def test_slow_robot_covers_for_longer():
    office = synthetic_office(12, seed=2, n_robots=2)
    scale = np.array([1.0, 3.0])
    model = dataclasses.replace(office.model, speed_scale=scale)
    r = _episode(model, office)
    done = [c for c in r.record["coverage"] if c["end"] is not None]
    assert {c["robot"] for c in done} == {0, 1}
    for c in done:  # each robot covers in its own time: t_cn × nominal / speed
        full = office.model.cover[c["region"]] * scale[c["robot"]]
        assert c["end"] - c["start"] == pytest.approx(full, rel=1e-9)
    cover, inter = model.planner_tables()
    assert cover.shape == (2, 12) and inter.shape == (2, 12, 12)
    np.testing.assert_array_equal(cover[1], 3.0 * office.model.cover)


def test_time_model_speed_scale_validation():
    m = synthetic_office(6, seed=1, n_robots=2).model
    assert m.speed_scale is None and m.scale.tolist() == [1.0, 1.0]
    with pytest.raises(ValueError, match="speed_scale must have shape"):
        TimeModel(spawn_travel=m.spawn_travel, inter=m.inter, cover=m.cover, speed_scale=[1.0])
    with pytest.raises(ValueError, match="speed_scale must be > 0"):
        TimeModel(spawn_travel=m.spawn_travel, inter=m.inter, cover=m.cover, speed_scale=[1.0, 0.0])


# ------------------------------------------------------------ configuration
def test_config_robot_speeds():
    c = RunConfig(sim="graph", robots=2, robot_speeds="0.5, 0.3")
    assert c.robot_speeds == (0.5, 0.3)
    assert c.to_dict()["robot_speeds"] == [0.5, 0.3]
    assert RunConfig.from_dict(json.loads(json.dumps(c.to_dict()))) == c
    assert "robot_speeds" not in RunConfig(sim="graph").to_dict()
    assert RunConfig(sim="graph", robot_speeds=[]).robot_speeds == ()


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(sim="graph", robot_speeds=(0.5,)), "1 speeds for 2 robots"),
        (dict(sim="graph", robot_speeds=(0.5, 0.0)), r"must be in \(0, 1.2\]"),
        (dict(sim="graph", robot_speeds=(0.5, 1.3)), r"must be in \(0, 1.2\]"),
        (dict(sim="graph", robot_speeds=(0.5, "fast")), "not a speed"),
        (dict(sim="graph", robot_speeds=(0.5, float("nan"))), r"must be in"),
        (dict(sim="graph", robot_speeds=3), "one speed"),
    ],
)
def test_config_robot_speeds_errors(kw, match):
    with pytest.raises(ConfigError, match=match):
        RunConfig(**kw)


def test_config_per_robot_cameras():
    c = RunConfig(robots=3, robot_fov_deg="57.8, 90,30", robot_camera_hz=[5, 2.5, 1])
    assert c.robot_fov_deg == (57.8, 90.0, 30.0) and c.robot_camera_hz == (5.0, 2.5, 1.0)
    data = c.to_dict()
    assert data["robot_fov_deg"] == [57.8, 90.0, 30.0]
    assert data["robot_camera_hz"] == [5.0, 2.5, 1.0]
    assert RunConfig.from_dict(json.loads(json.dumps(data))) == c
    for name in ("robot_speeds", "robot_fov_deg", "robot_camera_hz"):
        assert KEY_OMITS_AT_DEFAULT[name] == ()
        assert name not in RunConfig().to_dict()
    # full and planar take every per-robot field, with obstacles too
    for sim in ("full", "planar"):
        RunConfig(sim=sim, obstacles=2, robot_speeds=(0.5, 0.3), robot_fov_deg=(60, 90))
    # rates divide --camera-hz: 10 Hz takes 10, 5, 3.333…, 2.5
    c = RunConfig(camera_hz=10.0, robot_camera_hz=(10 / 3, 2.5))
    assert het.camera_every(c) == [3, 4]


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(robot_fov_deg=(60.0,)), "1 fields of view for 2 robots"),
        (dict(robot_fov_deg=(60.0, 180.0)), r"robot_fov_deg \(--robot-fov\): 180.0 must be in"),
        (dict(robot_fov_deg=(0, 60)), r"must be in \(0, 180\) deg"),
        (dict(robot_fov_deg=(60, "wide")), "not a field of view in deg"),
        (dict(robot_fov_deg=(60, True)), "must be in"),
        (dict(sim="graph", robot_fov_deg=(60, 90)), "needs cameras: --sim full or planar"),
        (dict(robot_camera_hz=(5.0,)), "1 rates for 2 robots"),
        (dict(robot_camera_hz=(5.0, 10.0)), r"must be in \(0, 5\] Hz"),
        (dict(robot_camera_hz=(5.0, 0.0)), r"must be in \(0, 5\] Hz"),
        (dict(robot_camera_hz=(5.0, 2.0)), "2 Hz is not --camera-hz 5 divided by a whole"),
        (dict(sim="graph", robot_camera_hz=(5.0, 2.5)), "needs cameras"),
        (dict(robot_camera_hz=5), "one rate"),
    ],
)
def test_config_per_robot_camera_errors(kw, match):
    with pytest.raises(ConfigError, match=match) as exc:
        RunConfig(**kw)
    assert "\n" not in str(exc.value)


def test_cli_takes_the_per_robot_options():
    parser = cli.build_parser()
    args = parser.parse_args(
        ["run", "--robot-speed", "0.5,0.3", "--robot-fov", "60,90", "--robot-camera-hz", "5,2.5"]
    )
    c = cli.run_config_from_args(args)
    assert (c.robot_speeds, c.robot_fov_deg, c.robot_camera_hz) == (
        (0.5, 0.3),
        (60.0, 90.0),
        (5.0, 2.5),
    )
    args = parser.parse_args(["run", "--sim", "graph", "--robot-fov", "60,90"])
    with pytest.raises(cli.UserError, match="needs cameras"):
        cli.run_config_from_args(args)


def test_experiment_file_takes_the_per_robot_keys():
    text = """
name = "hetero"
sim = "full"
worlds = ["office_10"]
robots = [2]
robot_speeds = [0.5, 0.3]
robot_fov_deg = [57.8, 90.0]
robot_camera_hz = [5.0, 2.5]
seeds = "0-1"
[[strategies]]
name = "DPE"
"""
    runs = parse_experiment(text, "hetero.toml").runs()
    assert len(runs) == 2
    for run in runs:
        c = run.config
        assert (c.robot_speeds, c.robot_fov_deg, c.robot_camera_hz) == (
            (0.5, 0.3),
            (57.8, 90.0),
            (5.0, 2.5),
        )
    with pytest.raises(ExperimentError, match="robot_speeds holds one value per robot"):
        parse_experiment(text.replace("robots = [2]", "robots = [2, 3]"), "hetero.toml")
    with pytest.raises(ExperimentError, match="3 speeds for 2 robots"):
        parse_experiment(text.replace("[0.5, 0.3]", "[0.5, 0.3, 0.4]"), "hetero.toml")
    with pytest.raises(ExperimentError, match="needs cameras"):
        parse_experiment(text.replace('sim = "full"', 'sim = "graph"'), "hetero.toml")


# ------------------------------------------------------------ per-robot derivations
def test_derivations_of_a_homogeneous_team_change_nothing():
    c = RunConfig()
    base = NavigatorConfig()
    assert het.speed_scale(c, 0.5) is None
    assert all(n is base for n in het.navigator_configs(c, base))
    assert het.camera_every(c) == [1, 1]
    assert het.robot_hfov_rad(c, 1.0) == [1.0, 1.0]
    assert het.robot_fovy_deg(c) == [None, None]
    cover, inter = np.ones(3), np.zeros((3, 3))
    a, b = het.planner_tables(cover, inter, None)
    assert a is cover and b is inter


def test_derivations_per_robot():
    c = RunConfig(robots=2, robot_speeds=(0.5, 0.25), robot_fov_deg=(57.8, 90.0))
    np.testing.assert_allclose(het.speed_scale(c, 0.5), [1.0, 2.0])
    base = NavigatorConfig()
    fast, slow = het.navigator_configs(c, base)
    assert fast.follower.cruise_speed_mps == 0.5 and slow.follower.cruise_speed_mps == 0.25
    assert fast.stuck_time_s == base.stuck_time_s and slow.stuck_time_s == 2 * base.stuck_time_s
    assert slow.follower.turn_rate_radps == base.follower.turn_rate_radps
    assert slow.laser == base.laser and base.follower.cruise_speed_mps == 0.5  # unchanged
    assert het.robot_hfov_rad(c, 1.0) == pytest.approx([math.radians(57.8), math.pi / 2])
    cover = np.array([1.0, 2.0, 3.0])
    inter = np.arange(9.0).reshape(3, 3)
    pc, pi = het.planner_tables(cover, inter, het.speed_scale(c, 0.5))
    np.testing.assert_array_equal(pc, [cover, 2 * cover])
    np.testing.assert_array_equal(pi, [inter, 2 * inter])
    # the P3DX camera: fovy 45° at 320 × 240 is the tables' 57.8° horizontal
    assert het.hfov_from_fovy_deg(45.0, 320, 240) == pytest.approx(
        math.degrees(ViewModel().hfov_rad), rel=1e-12
    )
    assert het.fovy_from_hfov_deg(het.hfov_from_fovy_deg(45.0, 320, 240), 320, 240) == (
        pytest.approx(45.0, rel=1e-12)
    )
    fovy = het.robot_fovy_deg(c)
    assert fovy[0] == pytest.approx(45.0, abs=0.05)
    assert fovy[1] == pytest.approx(math.degrees(2 * math.atan(0.75)))  # tan 45° · 3/4


def test_camera_rates_take_every_mth_tick():
    c = RunConfig(robots=3, camera_hz=6.0, robot_camera_hz=(6.0, 3.0, 2.0))
    every = het.camera_every(c)
    assert every == [1, 2, 3]
    shots = np.array([het.shoots_at(every, t) for t in range(12)])
    assert shots.sum(axis=0).tolist() == [12, 6, 4]
    assert shots[0].all()  # every camera takes the frame of t = 0


def test_graph_run_scales_with_speed_scale():
    # The graph runner takes its factor from heterogeneous.speed_scale (one source).
    kw = dict(sim="graph", world="office_06", robots=1, seed=1)
    a = run_graph(RunConfig(**kw))
    b = run_graph(RunConfig(**kw, robot_speeds=(0.25,)))
    assert b["search_time_s"] == pytest.approx(2 * a["search_time_s"], rel=1e-9)


# ------------------------------------------------------------ full MuJoCo runs
HETERO = dict(
    world="office_10",
    sim="full",
    robots=2,
    seed=0,
    max_time_s=40.0,
    record=False,
    video=False,
    sidecar=False,
)


@pytest.fixture(scope="module")
def hetero_run():
    """40 s of office_10: robot 0 at 0.5 m/s, 57.8°, 5 Hz; robot 1 at 0.3 m/s, 90°,
    2.5 Hz. Each control tick's speed of each robot, measured from its base's motion."""
    from mjsearch.sim.episode import Episode

    config = RunConfig(
        **HETERO, robot_speeds=(0.5, 0.3), robot_fov_deg=(57.8, 90.0), robot_camera_hz=(5, 2.5)
    )
    with Episode(config) as episode:
        dt = episode.substeps * episode.model.opt.timestep
        speeds, last = [], [episode.data.xpos[episode.bases, :2].copy()]

        def observe(_):
            xy = episode.data.xpos[episode.bases, :2].copy()
            speeds.append(np.linalg.norm(xy - last[0], axis=1) / dt)
            last[0] = xy

        result = episode.run([observe])
    return episode, result, np.array(speeds)


def test_full_run_robots_drive_at_their_own_speed(hetero_run):
    episode, result, speeds = hetero_run
    assert result["outcome"] == "timed_out"
    assert [n.config.follower.cruise_speed_mps for n in episode.navigators] == [0.5, 0.3]
    top = np.percentile(speeds, 95, axis=0)  # cruising: what the follower holds
    assert top[0] == pytest.approx(0.5, rel=0.05) and top[1] == pytest.approx(0.3, rel=0.05)
    assert speeds.max(axis=0) == pytest.approx([0.5, 0.3], rel=0.05)
    moving = speeds > 0.05
    mean = [speeds[moving[:, k], k].mean() for k in range(2)]
    assert mean[1] < 0.7 * mean[0]
    assert episode.distance_m[1] < episode.distance_m[0]


def test_full_run_plans_with_each_robots_times(hetero_run):
    episode, _, _ = hetero_run
    tables = episode.search.tables
    scale = np.array([1.0, 0.5 / 0.3])
    np.testing.assert_array_equal(episode.speed_scale, scale)
    coordinator = episode.coordinator
    np.testing.assert_allclose(coordinator._cover, scale[:, None] * tables.cover, rtol=1e-15)
    np.testing.assert_allclose(coordinator._inter, scale[:, None, None] * tables.inter)
    travel = episode.travel()  # t_n^i over each robot's own speed
    for k, navigator in enumerate(episode.navigators):
        x, y = navigator.position
        own = tables.travel_from(x, y) * scale[k]
        if navigator.replans == 0:
            np.testing.assert_allclose(travel[k], own)


def test_full_run_cameras_have_their_own_field_of_view(hetero_run):
    episode, _, _ = hetero_run
    model, camera = episode.model, episode.camera
    ids = episode.lookout.camera_ids
    fovy = [float(model.cam_fovy[cid]) for cid in ids]
    assert fovy == pytest.approx([het.fovy_from_hfov_deg(f, 320, 240) for f in (57.8, 90.0)])
    assert fovy[0] == pytest.approx(45.0, abs=0.05)  # 57.8° is the P3DX camera
    for f, cid in zip((57.8, 90.0), ids, strict=True):  # the detector's intrinsics
        cam = pinhole(model, None, cid, camera.width, camera.height)
        assert 2 * math.degrees(math.atan(camera.width / 2 / cam.fx)) == pytest.approx(f)
    xml = episode.spec.to_xml()  # world.xml says it too
    assert xml.count('fovy="73.7') == 1 and xml.count('fovy="44.98') == 1
    gate = episode.lookout.gate
    assert gate is not None  # nothing records: the gate is on, with each camera's frustum
    for cid, f in zip(ids, fovy, strict=True):
        _, _, top, _ = gate._side_normals(cid)  # (0, 1, tan(fovy / 2) · margin), normalised
        assert top[2] / top[1] == pytest.approx(math.tan(math.radians(f) / 2) * ANGLE_MARGIN)


def test_full_run_slower_camera_takes_fewer_frames(hetero_run):
    episode, _, _ = hetero_run
    lookout = episode.lookout
    fast, slow = lookout.frames_by_robot
    assert fast == pytest.approx(float(episode.data.time) * 5 + 1, abs=1)  # 5 Hz from t = 0
    assert slow == (fast + 1) // 2  # 2.5 Hz: the frames of every second tick
    assert lookout.frames_taken == fast + slow


def test_full_run_with_nominal_values_is_the_default_run():
    # Per-robot fields at their nominal values change nothing but the config.
    from mjsearch.sim.episode import Episode

    config = RunConfig(**{**HETERO, "max_time_s": 25.0})
    nominal = dataclasses.replace(
        config,
        robot_speeds=(0.5, 0.5),
        robot_camera_hz=(5.0, 5.0),
        robot_fov_deg=(het.hfov_from_fovy_deg(45.0, 320, 240),) * 2,
    )
    results = []
    for c in (config, nominal):
        with Episode(c) as episode:
            results.append((episode.run(), episode.distance_m.tolist(), episode.collisions))
    (a, da, ca), (b, db, cb) = results
    assert json.dumps(a["coverage"]) == json.dumps(b["coverage"])
    assert json.dumps(a["decisions"]) == json.dumps(b["decisions"])
    assert (da, ca) == (db, cb)


def test_attach_sets_the_head_cameras_fovy():
    import mujoco

    from mjsearch.world.attach import attach_robot, set_camera_fovy

    spec = mujoco.MjSpec()
    attach_robot(spec, 0, 0.0, 0.0, 0.0)
    attach_robot(spec, 1, 1.0, 0.0, 0.0, camera_fovy_deg=60.0)
    model = spec.compile()
    assert model.cam_fovy.tolist() == [45.0, 60.0]
    set_camera_fovy(spec, model, 0, 30.0)
    assert model.cam_fovy.tolist() == [30.0, 60.0] and 'fovy="30"' in spec.to_xml()
    with pytest.raises(ValueError, match="no camera 'robot_2/head_camera'"):
        set_camera_fovy(spec, model, 2, 30.0)
    with pytest.raises(ValueError, match=r"fovy must be in \(0, 180\)"):
        attach_robot(spec, 2, 0.0, 0.0, 0.0, camera_fovy_deg=180.0)


def test_team_travel_divides_by_each_robots_speed():
    from types import SimpleNamespace

    from mjsearch.sim.search_world import prepare
    from mjsearch.sim.team_travel import TeamTravel
    from mjsearch.world.semantics import load_world

    search = prepare(load_world("office_06"), n_robots=2)
    spawns = search.world.spawns
    team = [  # robot 1 has replanned: its own distance field, on its own map
        SimpleNamespace(position=(s.x, s.y), replans=k, grid=search.grid)
        for k, s in enumerate(spawns[:2])
    ]
    nominal = TeamTravel(search, team)()
    scaled = TeamTravel(search, team, np.array([1.0, 2.5]))()
    np.testing.assert_array_equal(scaled[0], nominal[0])
    np.testing.assert_allclose(scaled[1], 2.5 * nominal[1], rtol=1e-15)
    assert np.isfinite(nominal).all()


@pytest.mark.parametrize("strategy", ["RS", "PB"])
def test_graph_with_obstacles_at_half_speed_takes_twice_as_long(strategy):
    """On the graph simulator with unknown obstacles, a team at half the nominal speed
    makes the same choices (RS and PB do not weigh times), learns the same obstacles
    and takes exactly twice as long for everything."""
    from mjsearch.sim.runner import run_graph

    base = RunConfig(
        world="office_10", sim="graph", obstacles=5, seed=3, strategy=StrategyConfig(name=strategy)
    )
    slow = dataclasses.replace(base, robot_speeds=(0.25, 0.25))
    a, b = run_graph(base), run_graph(slow)
    assert any(e["kind"] == "path_blocked" for e in a["events"])
    order = [c["region"] for c in a["regions_covered"]]
    assert order == [c["region"] for c in b["regions_covered"]]
    assert b["search_time_s"] == pytest.approx(2 * a["search_time_s"], rel=1e-9)
    assert [e["time"] * 2 for e in a["events"]] == pytest.approx([e["time"] for e in b["events"]])
    assert a["graph"]["learned"] == b["graph"]["learned"]
