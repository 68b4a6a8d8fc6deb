"""Event-driven coordinator (SEARCH_SPEC 3.4)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.planning.strategies import Decision, StrategyConfig, make_strategy
from mjsearch.sim.coordinator import Coordinator, Event, EventKind, Outcome, RobotState

P = [0.5, 0.3, 0.2]
TC = [10.0, 20.0, 10.0]
INTER = [[0.0, 20.0, 30.0], [30.0, 0.0, 20.0], [40.0, 10.0, 0.0]]
T = np.array([[10.0, 20.0, 30.0], [25.0, 5.0, 5.0]])

E = EventKind


def coord(name="DPE", n_robots=2, n_targets=2, prior=P, strategy=None, **kw):
    cfg_keys = {"k1", "k2", "k3", "coordination", "horizon"}
    cfg = StrategyConfig(name=name, **{k: v for k, v in kw.items() if k in cfg_keys})
    rest = {k: v for k, v in kw.items() if k not in cfg_keys}
    return Coordinator(
        strategy=strategy or make_strategy(cfg),
        prior=prior,
        cover=TC,
        inter=INTER,
        n_robots=n_robots,
        n_targets=n_targets,
        rng=np.random.default_rng(0),
        **rest,
    )


def ev(kind, time, robot=None, region=None, target=None):
    return Event(kind=kind, time=time, robot=robot, region=region, target=target)


class Stubborn:
    """Always region 0 (to test the coordinator's own guard)."""

    config = StrategyConfig(name="PB")

    def decide(self, view, rng):
        return Decision(0, np.zeros(3))


def test_start_decisions_in_robot_order_see_earlier_ones():
    # Robot 1 alone would take region 0 (t = 5): U(0) = 0.5/15 + max(0.3/40, 0.2/40) = 0.0408
    # beats U(1) = 0.3/45 + 0.5/40 and U(2). With "exclusive", robot 0 decides first (region 0,
    # U = 0.0325), so robot 1 sees D = [0, ·] and must take another region.
    travel = np.array([[10.0, 20.0, 30.0], [5.0, 25.0, 25.0]])
    c = coord(coordination="exclusive")
    changed = c.handle(ev(E.START, 0.0), travel)
    assert changed[0] == 0 and changed[1] in (1, 2)
    assert [d["robot"] for d in c.decisions] == [0, 1]
    alone = coord(n_robots=1)
    assert alone.handle(ev(E.START, 0.0), travel[1:])[0] == 0


def test_pb_both_chase_then_redirect_on_entry():
    c = coord("PB", coordination="none")  # the literal reading: both chase region 0
    assert c.handle(ev(E.START, 0.0), T) == {0: 0, 1: 0}
    # robot 1 enters region 0 first → busy; robot 0's choice is ineligible → re-decides
    changed = c.handle(ev(E.ENTERED, 5.0, robot=1, region=0), T)
    assert changed == {0: 1}
    assert c.state(1) is RobotState.BUSY and c.covering(0) == 1
    # a stale entry into a region that is not the robot's decision is ignored
    assert c.handle(ev(E.ENTERED, 6.0, robot=0, region=0), T) == {}
    assert c.state(0) is RobotState.FREE and c.events[-1]["kind"] == "entry_ignored"


def test_entry_into_covered_region_is_refused():
    c = coord(strategy=Stubborn())
    c.handle(ev(E.START, 0.0), T)
    c.handle(ev(E.ENTERED, 1.0, robot=1, region=0), T)
    changed = c.handle(ev(E.ENTERED, 2.0, robot=0, region=0), T)
    assert c.state(0) is RobotState.FREE and c.covering(0) == 1
    assert changed == {0: 0}  # refused, re-decided (counts as changed)
    assert c.events[-1]["kind"] == "entry_refused"
    assert len(c.coverage) == 1


def test_cover_updates_map_and_resets_when_all_covered():
    c = coord("PB", n_robots=1, n_targets=1, prior=[0.6, 0.4, 0.0])
    assert c.handle(ev(E.START, 0.0), T[:1]) == {0: 0}
    assert c.handle(ev(E.ENTERED, 10.0, robot=0, region=0), T[:1]) == {}
    assert c.handle(ev(E.COVERED, 20.0, robot=0), T[:1]) == {0: 1}
    np.testing.assert_allclose(c.map.p, [0.0, 1.0, 0.0])
    assert c.covered_this_round == {0}
    c.handle(ev(E.ENTERED, 40.0, robot=0, region=1), T[:1])
    changed = c.handle(ev(E.COVERED, 60.0, robot=0, region=1), T[:1])
    assert c.covered_this_round == set()  # a new round after the reset
    assert [e["kind"] for e in c.events].count("map_reset") == 1
    np.testing.assert_allclose(c.map.p, [0.6, 0.4, 0.0])
    assert changed == {0: 0}
    assert [(r["order"], r["region"], r["robot"], r["start"], r["end"]) for r in c.coverage] == [
        (0, 0, 0, 10.0, 20.0),
        (1, 1, 0, 40.0, 60.0),
    ]


def test_all_targets_found_ends_search():
    c = coord("PB")
    c.handle(ev(E.START, 0.0), T)
    c.handle(ev(E.ENTERED, 5.0, robot=1, region=c.decision(1)), T)
    c.handle(ev(E.TARGET_FOUND, 7.0, robot=1, target=1, region=0), T)
    c.handle(ev(E.TARGET_FOUND, 8.0, robot=1, target=1, region=0), T)  # seen again: ignored
    assert not c.done and c.targets_found == 1
    assert c.handle(ev(E.TARGET_FOUND, 9.5, robot=0, target=0), T) == {}
    assert c.done and c.outcome is Outcome.FOUND_ALL and c.search_time == 9.5
    assert c.handle(ev(E.COVERED, 20.0, robot=1), T) == {}  # after the end: ignored
    res = c.result()
    json.dumps(res)
    assert res["outcome"] == "found_all" and [f["target"] for f in res["found"]] == [1, 0]
    assert res["coverage"][0]["interrupted"]


def test_time_limit_is_a_timeout_not_a_success():
    c = coord(time_limit=100.0)
    c.handle(ev(E.START, 0.0), T)
    assert c.handle(ev(E.ENTERED, 150.0, robot=0, region=c.decision(0)), T) == {}
    assert c.outcome is Outcome.TIMED_OUT and c.search_time is None and c.end_time == 100.0


def test_failure_releases_region_and_all_failed():
    c = coord("PB", coordination="none")
    c.handle(ev(E.START, 0.0), T)
    c.handle(ev(E.ENTERED, 5.0, robot=1, region=0), T)  # robot 0 → region 1
    changed = c.handle(ev(E.ROBOT_FAILED, 6.0, robot=1), T)
    assert c.state(1) is RobotState.FAILED and c.decision(1) is None
    assert c.coverage[0]["aborted"] and c.map.p[0] == 0.5  # not covered: p stays
    assert changed == {1: None}  # PB robot 0 keeps region 1 (still eligible)
    assert c.decision(0) == 1
    with pytest.raises(ValueError, match="failed"):
        c.handle(ev(E.PATH_BLOCKED, 7.0, robot=1), T)
    c.handle(ev(E.ROBOT_FAILED, 8.0, robot=0), T)
    assert c.outcome is Outcome.ALL_FAILED


def test_path_blocked_pb_keeps_unless_unreachable_dpe_redecides():
    c = coord("PB", n_robots=1)
    c.handle(ev(E.START, 0.0), T[:1])
    assert c.handle(ev(E.PATH_BLOCKED, 1.0, robot=0), [[500.0, 20.0, 30.0]]) == {}
    assert c.decision(0) == 0  # PB re-plans to the same region, however far
    assert c.handle(ev(E.PATH_BLOCKED, 2.0, robot=0), [[math.inf, 20.0, 30.0]]) == {0: 1}
    d = coord(n_robots=1)
    d.handle(ev(E.START, 0.0), T[:1])
    assert d.decision(0) == 0
    assert d.handle(ev(E.PATH_BLOCKED, 1.0, robot=0), [[500.0, 20.0, 30.0]]) == {0: 1}
    assert len(d.decisions) == 2


def test_dpe_redecides_every_event_rs_pb_only_when_needed():
    for name, n_dec in (("DPE", 4), ("PB", 2), ("RS", 2)):
        c = coord(name)
        c.handle(ev(E.START, 0.0), T)
        c.handle(ev(E.PATH_BLOCKED, 1.0, robot=0), T)
        assert len(c.decisions) == n_dec, name


def test_travel_callable_called_once_and_only_when_needed():
    calls = []

    def travel():
        calls.append(1)
        return T[:1]

    c = coord("PB", n_robots=1)
    c.handle(ev(E.START, 0.0), travel)
    assert len(calls) == 1

    def boom():
        raise AssertionError("travel requested with no free robot")

    c.handle(ev(E.ENTERED, 1.0, robot=0, region=0), boom)
    with pytest.raises(ValueError, match="travel matrix"):
        c.handle(ev(E.COVERED, 2.0, robot=0))


def test_protocol_errors():
    c = coord()
    with pytest.raises(ValueError, match="first event must be START"):
        c.handle(ev(E.ENTERED, 0.0, robot=0, region=0), T)
    c.handle(ev(E.START, 1.0), T)
    with pytest.raises(ValueError, match="START was already"):
        c.handle(ev(E.START, 1.0), T)
    with pytest.raises(ValueError, match="before the last event"):
        c.handle(ev(E.PATH_BLOCKED, 0.5, robot=0), T)
    with pytest.raises(ValueError, match="only a busy robot"):
        c.handle(ev(E.COVERED, 2.0, robot=0), T)
    with pytest.raises(ValueError, match="robot index"):
        c.handle(ev(E.PATH_BLOCKED, 2.0, robot=5), T)
    with pytest.raises(ValueError, match="target index"):
        c.handle(ev(E.TARGET_FOUND, 2.0, robot=0, target=9), T)
    with pytest.raises(ValueError, match="shape"):
        Coordinator(
            strategy=make_strategy(StrategyConfig()),
            prior=P,
            cover=TC[:2],
            inter=INTER,
            n_robots=1,
            n_targets=1,
            rng=np.random.default_rng(0),
        )


# ------------------------------------------------------------ random driver
@settings(max_examples=120, deadline=None)
@given(
    st.sampled_from(["RS", "PB", "DPE"]),
    st.sampled_from(["paper", "none", "closer", "exclusive"]),
    st.integers(1, 3),
    st.integers(0, 2**32 - 1),
)
def test_property_never_two_robots_cover_one_region(name, coordination, n_robots, seed):
    rnd = np.random.default_rng(seed)
    j = int(rnd.integers(2, 7))
    prior = rnd.random(j) * (rnd.random(j) > 0.2)
    if prior.sum() == 0:
        prior[0] = 1.0
    prior /= prior.sum()
    cover = rnd.random(j) * 10 + 1
    inter = rnd.random((j, j)) * 20
    c = Coordinator(
        strategy=make_strategy(StrategyConfig(name=name, coordination=coordination)),
        prior=prior,
        cover=cover,
        inter=inter,
        n_robots=n_robots,
        n_targets=2,
        rng=np.random.default_rng(seed),
    )

    def travel():
        t = rnd.random((n_robots, j)) * 30
        t[rnd.random((n_robots, j)) < 0.1] = math.inf
        return t

    t = 0.0
    c.handle(Event(kind=E.START, time=t), travel)
    for _ in range(60):
        if c.done:
            break
        t += float(rnd.random())
        r = int(rnd.integers(n_robots))
        s = c.state(r)
        roll = rnd.random()
        if s is RobotState.FAILED:
            continue
        if roll < 0.03:
            e = Event(kind=E.ROBOT_FAILED, time=t, robot=r)
        elif roll < 0.08:
            e = Event(kind=E.TARGET_FOUND, time=t, robot=r, target=int(rnd.integers(2)))
        elif s is RobotState.BUSY:
            e = Event(kind=E.COVERED, time=t, robot=r)
        elif roll < 0.2:
            e = Event(kind=E.PATH_BLOCKED, time=t, robot=r)
        else:  # enter the decision, or (sometimes) a stale region
            n = c.decision(r) if roll < 0.8 else int(rnd.integers(j))
            e = Event(kind=E.ENTERED, time=t, robot=r, region=n)
        c.handle(e, travel)
        if c.done:
            break
        busy = [c.decision(q) for q in range(n_robots) if c.state(q) is RobotState.BUSY]
        assert len(busy) == len(set(busy))
        assert all(c.map.p[n] > 0 for n in busy)
        for q in range(n_robots):
            n = c.decision(q)
            if c.state(q) is RobotState.FREE and n is not None:
                assert c.map.p[n] > 0 and n not in busy
    spans: dict[int, list[tuple[float, float]]] = {}
    for rec in c.coverage:
        spans.setdefault(rec["region"], []).append((rec["start"], rec["end"] or math.inf))
    for s in spans.values():
        s.sort()
        assert all(a[1] <= b[0] for a, b in zip(s, s[1:], strict=False))
    json.dumps(c.result())


def test_end_and_result_header():
    c = coord("RS", n_robots=1)
    c.handle(ev(E.START, 0.0), T[:1])
    with pytest.raises(ValueError, match="TARGET_FOUND"):
        c.end(5.0, "found_all")
    c.end(5.0, "stalled")
    c.end(6.0, "timed_out")  # idempotent: the first end stands
    res = c.result()
    assert res["outcome"] == "stalled" and res["end_time"] == 5.0 and res["search_time"] is None
    assert res["strategy"]["name"] == "RS" and res["final_map"] == P


@pytest.mark.parametrize("name", ["RS", "PB"])
def test_two_free_rs_pb_robots_at_the_start_choose_different_regions(name):
    # SEARCH_SPEC "Eligible regions": robot 1 chooses from E_i, which leaves out
    # robot 0's decision of this same event. Under "none" (the literal reading),
    # two PB robots both head for the most likely region.
    for seed in range(20):
        c = coord(name)
        c.rng = np.random.default_rng(seed)
        c.handle(ev(E.START, 0.0), T)
        assert c.decision(0) != c.decision(1)
    literal = coord("PB", coordination="none")
    literal.handle(ev(E.START, 0.0), T)
    assert literal.decision(0) == literal.decision(1) == 0


def test_fallbacks_are_recorded():
    # One region left with p > 0 and two robots: the second falls back to E (RS,
    # PB). DPE's U = g at p = 1 carries no coordination factor: no fallback there.
    for name, flags in (("PB", [False, True]), ("RS", [False, True]), ("DPE", [False, False])):
        c = coord(name, prior=[1.0, 0.0, 0.0], coordination="exclusive")
        c.handle(ev(E.START, 0.0), T)
        assert c.decision(0) == c.decision(1) == 0
        assert [d["fallback"] for d in c.result()["decisions"]] == flags
