"""The team's rules (no MuJoCo: other robots are stand-ins with a place and a route).

Pinned: with no robot near nothing happens, unless the robot was giving way (then it
resumes); the check runs every ``local_replan_s``; a robot standing on the route is
gone round, clear of its disc, and the detour joins the rest of the route; a robot in
the way of a lower-index one steps aside to a spot ``evade_gap_m`` off that robot's
route, with room to turn, and then only waits; the lower-index robot never gives way
to a higher-index one's route; a robot waiting free to go goes on, and one waiting
past ``wait_timeout_s`` gives up. The window map draws discs and bands in and plans on
what is left.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from mjsearch.planning.grid import GridMap
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.polyline import densify
from mjsearch.robot.route_planner import RoutePlanner
from mjsearch.robot.team_rules import Move, TeamRules
from mjsearch.robot.window_map import WindowMap

CFG = NavigatorConfig()
RES = 0.05


@dataclass
class Mate:
    """Another robot as the rules see it."""

    index: int
    position: np.ndarray
    busy: bool = True
    route: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    def remaining_route(self) -> np.ndarray:
        return self.route


def _open_map() -> GridMap:
    """An empty 10 m x 10 m room (5 cm cells)."""
    return GridMap((0.0, 0.0), RES, np.zeros((200, 200), dtype=bool), inflation_radius=0.3)


def _rules(index: int, *mates: Mate) -> TeamRules:
    own = OwnMap(_open_map(), CFG)
    rules = TeamRules(index, own, RoutePlanner(RES, CFG), CFG)
    rules.peers = list(mates)
    return rules


HERE = np.array([3.0, 5.0])
ROUTE = np.array([[3.0, 5.0], [8.0, 5.0]])


def test_with_no_one_near_nothing_happens_unless_giving_way():
    rules = _rules(1, Mate(0, np.array([9.0, 9.0])))
    assert rules.check(0.0, HERE, ROUTE) is None
    assert rules.start_waiting() and not rules.start_waiting()
    assert rules.yielding
    move = rules.check(1.0, HERE, ROUTE)
    assert move is not None and move.move is Move.RESUME


def test_a_robot_on_the_route_is_gone_round_clear_of_its_disc():
    peer = np.array([5.0, 5.0])
    rules = _rules(1, Mate(2, peer, busy=False))
    move = rules.check(0.0, HERE, ROUTE)
    assert move is not None and move.move is Move.GO_ROUND
    path = move.path
    assert tuple(path[0]) == tuple(HERE) and tuple(path[-1]) == tuple(ROUTE[-1])
    gap = np.hypot(*(densify(path, RES) - peer).T).min()
    assert gap > CFG.peer_radius_m + 0.3 - RES  # the disc, inflated (to about a cell)
    assert rules.check(0.1, HERE, ROUTE) is None  # not due again yet
    assert rules.check(CFG.local_replan_s, HERE, ROUTE) is not None


def test_in_the_way_of_a_robot_that_goes_first_it_steps_aside_then_waits():
    first_route = np.array([[1.5, 5.0], [9.0, 5.0]])
    rules = _rules(1, Mate(0, np.array([1.5, 5.0]), route=first_route))
    move = rules.check(0.0, HERE, ROUTE)
    assert move is not None and move.move is Move.EVADE
    spot = move.path[-1]
    assert abs(spot[1] - 5.0) >= CFG.evade_gap_m - RES  # off the route ...
    assert math.dist(spot, HERE) < CFG.evade_radius_m  # ... nearby
    assert rules.clear_of_team(spot[None, :], [np.array([1.5, 5.0])], [first_route]).all()
    rules.start_evading()
    assert rules.check(1.0, HERE, ROUTE) is None  # on the way: nothing new
    rules.reach_spot()
    assert rules.waiting and not rules.evading


def test_the_robot_that_goes_first_never_gives_way_to_a_later_route():
    later = Mate(1, np.array([3.0, 7.5]), route=np.array([[3.0, 7.5], [3.0, 2.0]]))
    assert _rules(0, later).check(0.0, HERE, ROUTE) is None


def test_a_waiting_robot_goes_on_when_free_and_gives_up_after_the_timeout():
    rules = _rules(1, Mate(2, np.array([3.0, 7.5]), busy=False))  # near, off the route
    rules.start_waiting()
    move = rules.check(0.0, HERE, ROUTE)
    assert move is not None and move.move is Move.GO_ON
    np.testing.assert_array_equal(move.path, ROUTE)
    move = rules.check(CFG.wait_timeout_s + 0.5, HERE, ROUTE)
    assert move is not None and move.move is Move.GIVE_UP
    rules.clear()
    assert not rules.yielding


def test_clear_of_team_checks_discs_and_bands_with_the_inflation():
    rules = _rules(1)
    reach = CFG.peer_radius_m + 0.3
    pts = np.array([[5.0 + reach - 0.01, 5.0], [5.0 + reach + 0.01, 5.0], [5.0, 2.0]])
    band = np.array([[4.0, 2.0 - CFG.band_radius_m - 0.29], [6.0, 1.6]])
    ok = rules.clear_of_team(pts, [np.array([5.0, 5.0])], [band])
    assert ok.tolist() == [False, True, False]
    assert rules.clear_of_team(np.zeros((0, 2)), [], []).shape == (0,)


def test_the_window_map_draws_discs_and_bands_and_plans_round_them():
    window = WindowMap(_open_map(), np.array([5.0, 5.0]), 2.0)
    assert window.map.shape == (81, 81)
    assert window.cell(5.0, 5.0) is not None and window.cell(1.0, 1.0) is None
    window.add_discs([(5.0, 5.0)], 0.4)
    window.add_bands([np.array([[5.0, 3.0], [5.0, 4.0]])], 0.2)
    assert window.occupied[window.cell(5.0, 5.0)] and window.occupied[window.cell(5.0, 3.5)]
    assert not window.occupied[window.cell(5.3, 3.5)]
    far = window.far_from(np.array([[5.0, 5.0]]), 1.0)
    assert not far[window.cell(5.5, 5.5)] and far[window.cell(6.5, 6.5)]
    planner = RoutePlanner(RES, CFG)
    path = window.plan(planner, np.array([4.0, 5.0]), np.array([6.0, 5.0]))
    assert path is not None
    assert np.hypot(*(densify(path, RES) - (5.0, 5.0)).T).min() > 0.4 + 0.3 - RES
    assert window.plan(planner, np.array([4.0, 5.0]), np.array([5.0, 5.0])) is None


def test_a_window_cut_in_two_gives_no_plan_without_a_distance_field(monkeypatch):
    """Start and goal in different parts of the window (a wall of discs between): no
    plan, as the planner finds, and no distance field is computed for it."""
    window = WindowMap(_open_map(), np.array([5.0, 5.0]), 2.0)
    window.add_bands([np.array([[5.0, 2.5], [5.0, 7.5]])], 0.2)
    planner = RoutePlanner(RES, CFG)
    free = window.map.free
    start, goal = window.cell(4.0, 5.0), window.cell(6.0, 5.0)
    assert planner.cells(free, start, goal) is None  # the planner's own answer
    monkeypatch.setattr(RoutePlanner, "cells", lambda *a, **k: pytest.fail("planned"))
    assert window.plan(planner, np.array([4.0, 5.0]), np.array([6.0, 5.0])) is None


@pytest.mark.parametrize("busy", [True, False])
def test_only_busy_lower_index_robots_routes_are_bands(busy):
    first_route = np.array([[1.5, 5.0], [9.0, 5.0]])
    move = _rules(1, Mate(0, np.array([1.5, 5.0]), busy=busy, route=first_route)).check(
        0.0, HERE, ROUTE
    )
    assert (move is not None and move.move is Move.EVADE) is busy


def test_a_window_plan_asked_again_on_the_same_window_is_reused(monkeypatch):
    """A robot waiting for one that stands still asks the same detour every check: it is
    planned once; a change of the window's content, start or goal plans again."""
    peer = np.array([5.0, 5.0])
    fresh = _rules(1, Mate(2, peer, busy=False)).check(0.0, HERE, ROUTE)
    rules = _rules(1, Mate(2, peer, busy=False))
    calls = []
    plan = WindowMap.plan
    monkeypatch.setattr(WindowMap, "plan", lambda self, *a: calls.append(a) or plan(self, *a))
    first = rules.check(0.0, HERE, ROUTE)
    again = rules.check(CFG.local_replan_s, HERE, ROUTE)
    assert first.move is again.move is Move.GO_ROUND and len(calls) == 1
    np.testing.assert_array_equal(again.path, fresh.path)  # what a plan gives
    rules.peers[0].position = np.array([5.0, 5.2])  # the other robot moved
    rules.check(2 * CFG.local_replan_s, HERE, ROUTE)
    assert len(calls) == 2
    rules.check(3 * CFG.local_replan_s, HERE + [0.1, 0.0], ROUTE)  # this one moved
    assert len(calls) == 3


def test_the_route_is_sampled_only_as_far_as_it_leaves_the_window():
    """The route's samples and which lie in the window, up to the first one out, are
    those of the whole route's samples (all of them when none is out)."""
    from mjsearch.robot.team_rules import _samples_to_first_out

    rng = np.random.default_rng(4)
    for _ in range(200):
        rest = np.cumsum(rng.normal(0.0, 1.2, (rng.integers(1, 12), 2)), axis=0)
        here = rest[0] + rng.normal(0.0, 0.3, 2)
        whole = densify(rest, RES)
        inside = np.all(np.abs(whole - here) < 3.5, axis=1)
        samples, got = _samples_to_first_out(rest, here, 3.5, RES)
        if inside.all():
            np.testing.assert_array_equal(samples, whole)
            assert got.all()
        else:
            first = int(np.argmin(inside))
            assert len(samples) > first and not got[first] and got[:first].all()
            np.testing.assert_array_equal(samples, whole[: len(samples)])
