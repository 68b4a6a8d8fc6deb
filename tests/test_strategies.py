"""RS, PB, DPE strategies: configuration, tie-breaking and re-decision rules."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mjsearch.planning.dpe import dpe_utilities
from mjsearch.planning.strategies import (
    Decision,
    DecisionView,
    DPEStrategy,
    ProbabilityBased,
    RandomSelection,
    Strategy,
    StrategyConfig,
    make_strategy,
    pick_best,
)

P = [0.5, 0.3, 0.2]
T = [[10.0, 20.0, 30.0], [25.0, 5.0, 5.0]]
TC = [10.0, 20.0, 10.0]
INTER = [[0.0, 20.0, 30.0], [30.0, 0.0, 20.0], [40.0, 10.0, 0.0]]


def view(robot=0, choices=(-1, -1), busy=(False, False), prob=P, travel=T):
    return DecisionView(
        prob=prob, travel=travel, cover=TC, inter=INTER, robot=robot, choices=choices, busy=busy
    )


def test_config_defaults_and_normalisation():
    c = StrategyConfig()
    assert (c.name, c.k1, c.k2, c.k3, c.coordination, c.horizon) == (
        "DPE",
        1.0,
        1.0,
        0.5,
        "paper",
        1,
    )
    assert StrategyConfig(name="pb").name == "PB"
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.k1 = 2.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        StrategyConfig("DPE")  # type: ignore[misc]  # keyword-only
    assert dataclasses.replace(c, k3=1.0).k3 == 1.0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"k1": -1.0}, "k1"),
        ({"k2": -0.1}, "k2"),
        ({"k3": -2}, "k3"),
        ({"k1": math.inf}, "k1"),
        ({"name": "GT"}, "name"),
        ({"coordination": "best"}, "coordination"),
        ({"horizon": 0}, "horizon"),
        ({"horizon": True}, "horizon"),
    ],
)
def test_config_validation_names_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        StrategyConfig(**kwargs)


def test_view_is_read_only_and_validated():
    travel = np.array(T)
    v = view(travel=travel)
    assert not v.travel.flags.writeable and travel.flags.writeable
    assert v.current is None
    with pytest.raises(ValueError, match="travel must have shape"):
        view(travel=[[1.0, 2.0]])
    with pytest.raises(ValueError, match="sums to"):
        view(prob=[0.5, 0.5, 0.5])


def test_make_strategy_and_protocol():
    for name, cls in (("RS", RandomSelection), ("PB", ProbabilityBased), ("DPE", DPEStrategy)):
        s = make_strategy(StrategyConfig(name=name))
        assert isinstance(s, cls) and isinstance(s, Strategy)


def test_pick_best_ties_uniform_within_tolerance():
    rng = np.random.default_rng(0)
    scores = np.array([1.0, 1.0 - 1e-12, 0.5, 1.0])
    cand = np.array([True, True, True, False])
    counts = np.bincount([pick_best(scores, cand, rng) for _ in range(4000)], minlength=4)
    assert counts[2] == counts[3] == 0
    assert abs(counts[0] - 2000) < 200 and abs(counts[1] - 2000) < 200
    assert pick_best(scores, np.zeros(4, bool), rng) is None
    # a unique maximum draws nothing from the generator
    state = rng.bit_generator.state
    assert pick_best([0.1, 0.9], [True, True], rng) == 1
    assert rng.bit_generator.state == state


def test_rs_uniform_over_candidates_and_keeps_choice():
    rs = make_strategy(StrategyConfig(name="RS"))
    rng = np.random.default_rng(1)
    # robot 1 busy on region 0 → candidates {1, 2}
    picks = [rs.decide(view(busy=(False, True), choices=(-1, 0)), rng).region for _ in range(2000)]
    counts = np.bincount(picks, minlength=3)
    assert counts[0] == 0 and abs(counts[1] - 1000) < 120
    # current choice still a candidate → kept, no draw
    state = rng.bit_generator.state
    d = rs.decide(view(choices=(2, -1)), rng)
    assert (d.region, d.kept) == (2, True) and rng.bit_generator.state == state
    # current choice became ineligible (robot 1 now covers it) → re-decided
    d = rs.decide(view(choices=(2, 2), busy=(False, True)), rng)
    assert d.region in (0, 1) and not d.kept


def test_pb_highest_probability_ties_and_keep():
    pb = make_strategy(StrategyConfig(name="PB"))
    rng = np.random.default_rng(2)
    d = pb.decide(view(), rng)
    assert d.region == 0 and not d.kept
    np.testing.assert_array_equal(d.scores, P)
    # PB leaves a region another robot has chosen (E_i, SEARCH_SPEC) ...
    assert pb.decide(view(choices=(-1, 0)), rng).region == 1
    # ... unless coordination "none" (the literal reading: choose from E)
    literal = make_strategy(StrategyConfig(name="PB", coordination="none"))
    assert literal.decide(view(choices=(-1, 0)), rng).region == 0
    # keeps a lower-probability choice while it is eligible
    assert pb.decide(view(choices=(2, -1)), rng).region == 2
    # ties uniform
    prob = [0.4, 0.4, 0.2]
    picks = [pb.decide(view(prob=prob), rng).region for _ in range(2000)]
    counts = np.bincount(picks, minlength=3)
    assert counts[2] == 0 and abs(counts[0] - 1000) < 120


def test_rs_pb_skip_unreachable_and_drop_unreachable_choice():
    travel = [[10.0, math.inf, 30.0], [1.0, 1.0, 1.0]]
    rng = np.random.default_rng(3)
    pb = make_strategy(StrategyConfig(name="PB"))
    assert pb.decide(view(travel=travel, prob=[0.2, 0.5, 0.3]), rng).region == 2
    d = pb.decide(view(travel=travel, prob=[0.2, 0.5, 0.3], choices=(1, -1)), rng)
    assert d.region == 2 and not d.kept
    rs = make_strategy(StrategyConfig(name="RS"))
    assert {rs.decide(view(travel=travel), rng).region for _ in range(100)} == {0, 2}


def test_rs_pb_coordinations_leave_regions_other_robots_have_chosen():
    rng = np.random.default_rng(5)
    # T: robot 0 is 10 s from region 0, robot 1 is 25 s from it.
    literal = make_strategy(StrategyConfig(name="PB", coordination="none"))
    assert literal.decide(view(robot=1, choices=(0, -1)), rng).region == 0
    paper = make_strategy(StrategyConfig(name="PB"))
    exclusive = make_strategy(StrategyConfig(name="PB", coordination="exclusive"))
    closer = make_strategy(StrategyConfig(name="PB", coordination="closer"))
    # Robot 0 chose region 0 and is nearer to it: robot 1 takes the next best.
    for pb in (paper, exclusive, closer):
        d = pb.decide(view(robot=1, choices=(0, -1)), rng)
        assert d.region == 1 and d.scores[0] == 0.0 and not d.fallback
    # Robot 1 chose region 0 but robot 0 is nearer: "closer" lets robot 0 take it too,
    # and robot 1 then gives it up at its own decision; E_i never doubles up.
    assert closer.decide(view(robot=0, choices=(-1, 0)), rng).region == 0
    d = closer.decide(view(robot=1, choices=(0, 0)), rng)
    assert d.region == 1 and not d.kept
    for pb in (paper, exclusive):
        assert pb.decide(view(robot=0, choices=(-1, 0)), rng).region == 1
    # Equally near: the robot deciding leaves the region to the one that chose it.
    equal = [[10.0, 20.0, 30.0], [10.0, 5.0, 5.0]]
    assert closer.decide(view(robot=1, choices=(0, -1), travel=equal), rng).region == 1
    assert closer.decide(view(robot=0, choices=(-1, 0), travel=equal), rng).region == 1
    # RS: uniform over E_i.
    for coordination in ("paper", "exclusive"):
        rs = make_strategy(StrategyConfig(name="RS", coordination=coordination))
        picks = {rs.decide(view(robot=1, choices=(2, -1)), rng).region for _ in range(200)}
        assert picks == {0, 1}
    rs = make_strategy(StrategyConfig(name="RS", coordination="none"))
    picks = {rs.decide(view(robot=1, choices=(2, -1)), rng).region for _ in range(200)}
    assert picks == {0, 1, 2}


@pytest.mark.parametrize("name", ["RS", "PB"])
@pytest.mark.parametrize("coordination", ["paper", "exclusive", "closer"])
def test_rs_pb_fall_back_to_e_when_e_i_is_empty(name, coordination):
    rng = np.random.default_rng(7)
    strategy = make_strategy(StrategyConfig(name=name, coordination=coordination))
    # Only region 0 is left and robot 0 (nearer) has chosen it: E_i is empty, so
    # robot 1 chooses from E instead of idling.
    d = strategy.decide(view(robot=1, choices=(0, -1), prob=[1.0, 0.0, 0.0]), rng)
    assert d.region == 0 and d.fallback and not d.kept
    # Regions robot 1 cannot reach do not count as E_i: region 1 is unclaimed but out
    # of reach, so E_i among what it can reach is empty and it falls back to E.
    travel = [[10.0, 20.0, 30.0], [25.0, math.inf, 5.0]]
    d = strategy.decide(view(robot=1, choices=(0, -1), travel=travel, prob=[0.6, 0.4, 0.0]), rng)
    assert d.region == 0 and d.fallback
    # Nothing reachable at all: no decision, no fallback.
    nothing = [[10.0, 20.0, 30.0], [math.inf] * 3]
    d = strategy.decide(view(robot=1, travel=nothing), rng)
    assert d.region is None and not d.fallback


def test_rs_pb_keep_a_choice_while_it_is_in_e():
    # SEARCH_SPEC 3.4: RS and PB keep their choice while it is in E, even when
    # another robot (falling back to E) has chosen it as well.
    rng = np.random.default_rng(8)
    for name in ("RS", "PB"):
        strategy = make_strategy(StrategyConfig(name=name))
        d = strategy.decide(view(robot=1, choices=(0, 0)), rng)
        assert (d.region, d.kept) == (0, True)


def test_dpe_argmax_of_utilities_and_always_redecides():
    dpe = make_strategy(StrategyConfig())
    rng = np.random.default_rng(4)
    v = view(choices=(2, 0))
    d = dpe.decide(v, rng)
    u = dpe_utilities(P, T, TC, INTER, 0, [2, 0], [False, False])
    np.testing.assert_array_equal(d.scores, u)
    assert d.region == int(np.argmax(u)) and not d.kept
    # with robot 1 travelling to region 0 (t = 25), h(0) = 0.2 → region 1 wins (0.02 > 0.0065)
    assert d.region == 1


def test_dpe_parameters_are_used():
    rng = np.random.default_rng(5)
    v = view(choices=(-1, 0))
    d = make_strategy(StrategyConfig(coordination="none", horizon=2)).decide(v, rng)
    u = dpe_utilities(P, T, TC, INTER, 0, [-1, 0], [False, False], coordination="none", horizon=2)
    np.testing.assert_array_equal(d.scores, u)
    assert d.region == 0


def test_dpe_none_when_nothing_has_positive_utility():
    rng = np.random.default_rng(6)
    travel = [[math.inf] * 3, [1.0] * 3]
    d = make_strategy(StrategyConfig()).decide(view(travel=travel), rng)
    assert d.region is None and isinstance(d, Decision)


def test_dpe_falls_back_to_h_1_when_the_coordination_factor_zeroes_every_region():
    rng = np.random.default_rng(9)
    # Regions 0 and 1 are left; robots 1 and 2 stand at their entries (t = 0) and
    # have chosen them. "paper": h = k3 · t_n^0 / 0 → 0; "exclusive": h = 0. Robot 0
    # takes the argmax of U with h = 1 instead of idling.
    travel = [[10.0, 20.0, 30.0], [0.0, 5.0, 5.0], [5.0, 0.0, 5.0]]
    prob, choices, busy = [0.5, 0.5, 0.0], [-1, 0, 1], [False] * 3
    v = DecisionView(
        prob=prob, travel=travel, cover=TC, inter=INTER, robot=0, choices=choices, busy=busy
    )
    alone = dpe_utilities(prob, travel, TC, INTER, 0, choices, busy, coordination="none")
    for coordination in ("paper", "exclusive"):
        u = dpe_utilities(prob, travel, TC, INTER, 0, choices, busy, coordination=coordination)
        assert not (u > 0).any()
        d = make_strategy(StrategyConfig(coordination=coordination)).decide(v, rng)
        assert d.fallback and d.region == int(np.argmax(alone)) == 0
        np.testing.assert_array_equal(d.scores, alone)
    # A region with positive utility: no fallback.
    d = make_strategy(StrategyConfig()).decide(view(choices=(-1, 0)), rng)
    assert not d.fallback and d.region is not None
    # Nothing reachable: no decision and no fallback.
    d = make_strategy(StrategyConfig()).decide(view(travel=[[math.inf] * 3, [1.0] * 3]), rng)
    assert d.region is None and not d.fallback
