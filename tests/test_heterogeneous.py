"""Heterogeneous teams: per-robot speeds (planner contract, graph simulator, config)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from mjsearch.planning.dpe import COORDINATIONS, dpe_utilities
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import ConfigError, RunConfig
from mjsearch.sim.graph import TimeModel, run_episode, synthetic_office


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
        TimeModel(
            spawn_travel=m.spawn_travel, inter=m.inter, cover=m.cover, speed_scale=[1.0, 0.0]
        )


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
        (dict(sim="full", robot_speeds=(0.5, 0.3)), "graph-only"),
        (dict(sim="graph", obstacles=2, robot_speeds=(0.5, 0.3)), "--obstacles"),
        (dict(sim="graph", robot_speeds=3), "one speed"),
    ],
)
def test_config_robot_speeds_errors(kw, match):
    with pytest.raises(ConfigError, match=match):
        RunConfig(**kw)
