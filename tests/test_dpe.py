"""DPE utilities (planner contract of design/SEARCH_SPEC.md): hand cases and properties."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.planning import dpe
from mjsearch.planning.dpe import MIN_COST, P_ONE, dpe_utilities

# ---------------------------------------------------------------------------
# The three-region world used by most hand cases (k1 = k2 = 1, k3 = 0.5).
#
#   p      = [0.5, 0.3, 0.2]
#   t^0    = [10, 20, 30]          travel of robot 0 to each entry, s
#   t_c    = [10, 20, 10]          coverage, s
#   inter  = [[ 0, 20, 30],        t_{n→m}, s
#             [30,  0, 20],
#             [40, 10,  0]]
#
# Payoff g(n) = p_n / (t_n + t_cn):
#   g(0) = 0.5/(10+10) = 0.025,  g(1) = 0.3/(20+20) = 0.0075,  g(2) = 0.2/(30+10) = 0.005
# Look-ahead costs t_{n→m} + t_cm:
#   from 0: →1 20+20 = 40, →2 30+10 = 40
#   from 1: →0 30+10 = 40, →2 20+10 = 30
#   from 2: →0 40+10 = 50, →1 10+20 = 30
P = [0.5, 0.3, 0.2]
T0 = [10.0, 20.0, 30.0]
TC = [10.0, 20.0, 10.0]
INTER = [[0.0, 20.0, 30.0], [30.0, 0.0, 20.0], [40.0, 10.0, 0.0]]


def test_hand_plain_one_step():
    # U(n) = g(n) + (1 − p_n) · max_{m≠n} g'(m),  p' = p / (1 − p_n), h = 1 (one robot).
    # n = 0: p' = [0, 0.6, 0.4]; g'(1) = 0.6/40 = 0.015, g'(2) = 0.4/40 = 0.01
    #        U = 0.025 + 0.5 · 0.015 = 0.0325
    # n = 1: p' = [0.5/0.7, 0, 0.2/0.7]; g'(0) = (5/7)/40, g'(2) = (2/7)/30; max = (5/7)/40
    #        U = 0.0075 + 0.7 · (5/7)/40 = 0.0075 + 0.0125 = 0.02
    # n = 2: p' = [0.625, 0.375, 0]; g'(0) = 0.625/50 = 0.0125, g'(1) = 0.375/30 = 0.0125
    #        U = 0.005 + 0.8 · 0.0125 = 0.015
    u = dpe_utilities(P, [T0], TC, INTER, 0, [-1], [False])
    np.testing.assert_allclose(u, [0.0325, 0.02, 0.015], rtol=1e-12)


def test_hand_own_choice_and_busy_flag_are_ignored():
    # choices[i] and busy[i] describe the deciding robot itself: ignored.
    u = dpe_utilities(P, [T0], TC, INTER, 0, [2], [True])
    np.testing.assert_allclose(u, [0.0325, 0.02, 0.015], rtol=1e-12)


def test_hand_p_equal_one():
    # Only region 1 is unsearched: p = [0, 1, 0]. U(1) = g(1) = 1/(20+20) = 0.025 with no
    # coordination factor, even though robot 1 (t = 5) is committed to region 1
    # (paper h would be 0.5 · 20/5 = 2). Regions with p = 0 have U = 0.
    travel = [T0, [5.0, 5.0, 5.0]]
    u = dpe_utilities([0.0, 1.0, 0.0], travel, TC, INTER, 0, [-1, 1], [False, False])
    np.testing.assert_allclose(u, [0.0, 0.025, 0.0], rtol=1e-12)
    # p_1 = 1 − 1e-13 ≥ 1 − 1e-12 counts as p = 1: U(1) = g(1) = (1 − 1e-13)/40.
    eps = 1e-13
    u = dpe_utilities([eps, 1 - eps, 0.0], travel, TC, INTER, 0, [-1, 1], [False, False])
    assert u[1] == pytest.approx((1 - eps) / 40, rel=1e-12)
    assert 1 - eps >= P_ONE


def test_hand_coordination_travelling_robot():
    # Robot 1 is free and travelling to region 0, t_0^1 = 25. Robot 0 has t_0^0 = 10.
    # "paper": h(0) = k3 · t_0^0 / t_0^1 = 0.5 · 10/25 = 0.2 → U(0) = 0.2 · 0.0325 = 0.0065.
    # Regions 1 and 2 have C_n empty → h = 1, as in the plain case.
    travel = [T0, [25.0, 5.0, 5.0]]
    args = (P, travel, TC, INTER, 0, [-1, 0], [False, False])
    np.testing.assert_allclose(dpe_utilities(*args), [0.0065, 0.02, 0.015], rtol=1e-12)
    # "none": h = 1.
    np.testing.assert_allclose(dpe_utilities(*args, coordination="none"), [0.0325, 0.02, 0.015])
    # "closer": robot 0 (10 s) is strictly closer than robot 1 (25 s) → h = 1.
    np.testing.assert_allclose(dpe_utilities(*args, coordination="closer"), [0.0325, 0.02, 0.015])
    # "exclusive": C_0 non-empty → h = 0.
    np.testing.assert_allclose(dpe_utilities(*args, coordination="exclusive"), [0.0, 0.02, 0.015])
    # Robot 1 closer, t_0^1 = 5: paper h = 0.5 · 10/5 = 1 → 0.0325; closer h = k3 → 0.01625.
    travel = [T0, [5.0, 5.0, 5.0]]
    args = (P, travel, TC, INTER, 0, [-1, 0], [False, False])
    assert dpe_utilities(*args)[0] == pytest.approx(0.0325, rel=1e-12)
    assert dpe_utilities(*args, coordination="closer")[0] == pytest.approx(0.01625, rel=1e-12)
    # Robot 1 at region 0's entry, t_0^1 = 0: the sum is 0 → h = 0 → U(0) = 0.
    travel = [T0, [0.0, 5.0, 5.0]]
    assert dpe_utilities(P, travel, TC, INTER, 0, [-1, 0], [False, False])[0] == 0.0
    # Two committed robots (N = 3), t = 25 and 15: h = 0.5 · 10/(25+15) = 0.125 → 0.0040625.
    travel = [T0, [25.0, 5.0, 5.0], [15.0, 5.0, 5.0]]
    u = dpe_utilities(P, travel, TC, INTER, 0, [-1, 0, 0], [False, False, False])
    assert u[0] == pytest.approx(0.0040625, rel=1e-12)


def test_hand_busy_robot_region_excluded():
    # Robot 1 is busy covering region 0 → 0 ∉ E → U(0) = 0. The other regions keep their
    # values: the look-ahead max runs over m ≠ n with p'_m > 0, which (as specified)
    # still includes region 0: U(1) = 0.0075 + 0.7 · (5/7)/40 = 0.02, U(2) = 0.015.
    travel = [T0, [0.0, 5.0, 5.0]]
    u = dpe_utilities(P, travel, TC, INTER, 0, [-1, 0], [False, True])
    np.testing.assert_allclose(u, [0.0, 0.02, 0.015], rtol=1e-12)


def test_hand_unreachable_regions():
    # t_2^0 = ∞ → U(2) = 0. inter[0][1] = ∞ → g'(1) = 0 from region 0, so
    # U(0) = 0.025 + 0.5 · g'(2) = 0.025 + 0.5 · 0.4/40 = 0.03. U(1) unchanged = 0.02.
    inter = [row[:] for row in INTER]
    inter[0][1] = math.inf
    u = dpe_utilities(P, [[10.0, 20.0, math.inf]], TC, inter, 0, [-1], [False])
    np.testing.assert_allclose(u, [0.03, 0.02, 0.0], rtol=1e-12)
    # Nothing reachable after region 0: the max term is 0 → U(0) = g(0) = 0.025.
    inter[0][2] = math.inf
    u = dpe_utilities(P, [[10.0, 20.0, math.inf]], TC, inter, 0, [-1], [False])
    assert u[0] == pytest.approx(0.025, rel=1e-12)


def test_hand_horizon_two_three_regions():
    # H = 2: the look-ahead bracket from m is g'(m) + (1 − p'_m) · max_r g''(r).
    # n = 0: p' = [0, 0.6, 0.4].
    #   m = 1: g'(1) = 0.6/40 = 0.015; p'' = [0, 0, 1]; g''(2) = 1/(20+10) = 1/30
    #          bracket = 0.015 + 0.4/30 = 0.028333…
    #   m = 2: g'(2) = 0.4/40 = 0.01; p'' = [0, 1, 0]; g''(1) = 1/(10+20) = 1/30
    #          bracket = 0.01 + 0.6/30 = 0.03   ← max
    #   U(0) = 0.025 + 0.5 · 0.03 = 0.04
    # n = 1: p' = [5/7, 0, 2/7].
    #   m = 0: g' = (5/7)/40; then region 2 from 0: 1/40 → bracket = (5/7)/40 + (2/7)/40 = 0.025
    #   m = 2: g' = (2/7)/30; then region 0 from 2: 1/50 → bracket = (2/7)/30 + (5/7)/50
    #          = 0.0238095…
    #   U(1) = 0.0075 + 0.7 · 0.025 = 0.025
    # n = 2: p' = [0.625, 0.375, 0].
    #   m = 0: 0.625/50 + 0.375 · 1/40 = 0.021875
    #   m = 1: 0.375/30 + 0.625 · 1/40 = 0.028125   ← max
    #   U(2) = 0.005 + 0.8 · 0.028125 = 0.0275
    u = dpe_utilities(P, [T0], TC, INTER, 0, [-1], [False], horizon=2)
    np.testing.assert_allclose(u, [0.04, 0.025, 0.0275], rtol=1e-12)
    # With three regions, nothing is left after depth 2: H = 3 = J gives the same.
    u3 = dpe_utilities(P, [T0], TC, INTER, 0, [-1], [False], horizon=3)
    np.testing.assert_allclose(u3, u, rtol=1e-12)


def test_hand_horizon_two_with_coordination():
    # h applies at the top level only: robot 1 travelling to 0 with t = 25 → h(0) = 0.2.
    travel = [T0, [25.0, 5.0, 5.0]]
    u = dpe_utilities(P, travel, TC, INTER, 0, [-1, 0], [False, False], horizon=2)
    np.testing.assert_allclose(u, [0.2 * 0.04, 0.025, 0.0275], rtol=1e-12)


def test_gains_scale_costs():
    # k1 = 2, k2 = 0: g(0) = 0.5/(2·10) = 0.025; look-ahead from 0: max(0.3/40, 0.2/60) = 0.0075
    u = dpe_utilities(P, [T0], TC, INTER, 0, [-1], [False], k1=2.0, k2=0.0)
    assert u[0] == pytest.approx(0.025 + 0.0075, rel=1e-12)
    # k1 = 0: travel ignored, an unreachable region still has U = 0.
    u = dpe_utilities(P, [[10.0, 20.0, math.inf]], TC, INTER, 0, [-1], [False], k1=0.0)
    assert u[2] == 0.0
    assert u[0] == pytest.approx(0.5 / 10 + max(0.3 / 20, 0.2 / 10), rel=1e-12)


def test_zero_cost_is_floored():
    u = dpe_utilities([1.0], [[0.0]], [0.0], [[0.0]], 0, [-1], [False])
    assert u[0] == pytest.approx(1.0 / MIN_COST)


def test_accepts_arrays_and_sequences():
    a = dpe_utilities(
        np.array(P),
        np.array([T0]),
        np.array(TC),
        np.array(INTER),
        0,
        np.array([-1]),
        np.array([False]),
    )
    b = dpe_utilities(tuple(P), (tuple(T0),), TC, INTER, np.int64(0), (-1,), (0,))
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"prob": [0.5, 0.6, -0.1]}, "negative"),
        ({"prob": [0.5, 0.5, math.nan]}, "not finite"),
        ({"prob": [0.5, 0.5, math.inf]}, "not finite"),
        ({"prob": [0.5, 0.3, 0.1]}, "sums to"),
        ({"prob": [[0.5, 0.3, 0.2]]}, "1-D"),
        ({"prob": [0.5, 0.5]}, r"travel must have shape \(N, 2\)"),
        ({"travel": [[10.0, 20.0]]}, "travel must have shape"),
        ({"travel": [10.0, 20.0, 30.0]}, "travel must have shape"),
        ({"travel": [[10.0, -1.0, 30.0]]}, "negative"),
        ({"travel": [[10.0, 1.0, 30.0], [1.0]]}, "travel must be"),
        ({"travel": [[10.0, math.nan, 30.0]]}, "NaN"),
        ({"cover": [10.0, 20.0]}, "cover must have shape"),
        ({"cover": [10.0, math.inf, 1.0]}, "finite"),
        ({"inter": [[0.0, 1.0], [1.0, 0.0]]}, "inter must have shape"),
        ({"robot": 1}, "not a robot index"),
        ({"robot": 0.0}, "integer"),
        ({"choices": [3]}, r"\[-1, 2\]"),
        ({"choices": [-1, 0]}, "choices must have shape"),
        ({"choices": [0.5]}, "integer region"),
        ({"busy": [False, True]}, "busy must have shape"),
        ({"busy": [2]}, "booleans"),
        ({"k1": -1.0}, "k1"),
        ({"k3": math.nan}, "k3"),
        ({"coordination": "nearest"}, "coordination"),
        ({"horizon": 0}, "horizon"),
        ({"horizon": 1.5}, "horizon"),
    ],
)
def test_bad_inputs_raise(kwargs, match):
    base = dict(prob=P, travel=[T0], cover=TC, inter=INTER, robot=0, choices=[-1], busy=[False])
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        dpe_utilities(**base)


def test_busy_robot_without_region_raises():
    with pytest.raises(ValueError, match="robot 1 is busy"):
        dpe_utilities(P, [T0, T0], TC, INTER, 0, [-1, -1], [False, True])


def test_huge_horizon_is_refused():
    j = 40
    p = np.full(j, 1 / j)
    with pytest.raises(ValueError, match="use a horizon of at most 5"):
        dpe_utilities(p, np.ones((1, j)), np.ones(j), np.ones((j, j)), 0, [-1], [False], horizon=j)


def test_full_equation_j8_runs():
    rng = np.random.default_rng(3)
    j = 8
    p = rng.random(j)
    p /= p.sum()
    args = (
        p,
        rng.random((2, j)) * 50,
        rng.random(j) * 20 + 5,
        rng.random((j, j)) * 50,
        0,
        [-1, 2],
        [False, False],
    )
    u_full = dpe_utilities(*args, horizon=j)
    u_ref = _brute(args, horizon=j)
    np.testing.assert_allclose(u_full, u_ref, rtol=1e-10)


# --------------------------------------------------------------- references
def _h(travel, robot, choices, n, k3, coordination):
    c = [j for j in range(len(travel)) if j != robot and choices[j] == n]
    if coordination == "none" or not c:
        return 1.0
    t = travel[robot][n]
    if coordination == "exclusive":
        return 0.0
    if coordination == "closer":
        return 1.0 if t < min(travel[j][n] for j in c) else k3
    s = sum(travel[j][n] for j in c)
    return 0.0 if s < MIN_COST else k3 * t / s


def _cost(t, tc, k1, k2):
    return max(k1 * t + k2 * tc, MIN_COST)


def _loop_utilities(
    prob, travel, cover, inter, robot, choices, busy, k1=1.0, k2=1.0, k3=0.5, coordination="paper"
):
    """SEARCH_SPEC H = 1, written out literally with p' = p / (1 − p_n)."""
    jn, nr = len(prob), len(travel)
    u = [0.0] * jn
    for n in range(jn):
        if prob[n] <= 0 or any(busy[j] and choices[j] == n for j in range(nr) if j != robot):
            continue
        t = travel[robot][n]
        if math.isinf(t):
            continue
        g = prob[n] / _cost(t, cover[n], k1, k2)
        if prob[n] >= 1 - 1e-12:
            u[n] = g
            continue
        best = 0.0
        for m in range(jn):
            p_m = prob[m] / (1 - prob[n]) if m != n else 0.0
            if p_m > 0 and not math.isinf(inter[n][m]):
                best = max(best, p_m / _cost(inter[n][m], cover[m], k1, k2))
        u[n] = _h(travel, robot, choices, n, k3, coordination) * (g + (1 - prob[n]) * best)
    return u


def _brute(args, horizon, k1=1.0, k2=1.0, k3=0.5, coordination="paper"):
    """SEARCH_SPEC H > 1 by plain recursion (no memo), maps renormalised step by step."""
    prob, travel, cover, inter, robot, choices, busy = args
    prob = list(prob)
    jn = len(prob)

    def bracket(frm, m, p, depth):
        # value of going from frm's exit to m with map p (p_m > 0), at this depth
        if math.isinf(inter[frm][m]):
            return 0.0
        g = p[m] / _cost(inter[frm][m], cover[m], k1, k2)
        if p[m] >= 1 - 1e-12 or depth >= horizon:
            return g
        q = [0.0 if r == m else p[r] / (1 - p[m]) for r in range(jn)]
        return g + (1 - p[m]) * max(
            [bracket(m, r, q, depth + 1) for r in range(jn) if q[r] > 0] or [0.0]
        )

    u = [0.0] * jn
    for n in range(jn):
        if prob[n] <= 0 or any(
            busy[j] and choices[j] == n for j in range(len(travel)) if j != robot
        ):
            continue
        t = travel[robot][n]
        if math.isinf(t):
            continue
        g = prob[n] / _cost(t, cover[n], k1, k2)
        if prob[n] >= 1 - 1e-12:
            u[n] = g
            continue
        q = [0.0 if r == n else prob[r] / (1 - prob[n]) for r in range(jn)]
        best = max([bracket(n, r, q, 1) for r in range(jn) if q[r] > 0] or [0.0])
        u[n] = _h(travel, robot, choices, n, k3, coordination) * (g + (1 - prob[n]) * best)
    return u


# --------------------------------------------------------------- properties
_time = st.one_of(st.floats(0.0, 100.0), st.just(math.inf))


@st.composite
def planner_inputs(draw, max_regions=7, max_robots=3, finite_inter=False):
    j = draw(st.integers(1, max_regions))
    n = draw(st.integers(1, max_robots))
    w = draw(st.lists(st.one_of(st.just(0.0), st.floats(1e-3, 1.0)), min_size=j, max_size=j))
    if sum(w) == 0:
        w[draw(st.integers(0, j - 1))] = 1.0
    prob = [x / sum(w) for x in w]
    travel = [draw(st.lists(_time, min_size=j, max_size=j)) for _ in range(n)]
    cover = draw(st.lists(st.floats(0.1, 50.0), min_size=j, max_size=j))
    inter_t = st.floats(0.0, 100.0) if finite_inter else _time
    inter = [draw(st.lists(inter_t, min_size=j, max_size=j)) for _ in range(j)]
    robot = draw(st.integers(0, n - 1))
    choices = draw(st.lists(st.integers(-1, j - 1), min_size=n, max_size=n))
    busy = [draw(st.booleans()) and c >= 0 for c in choices]
    return prob, travel, cover, inter, robot, choices, busy


_params = st.fixed_dictionaries(
    {
        "k1": st.floats(0.0, 3.0),
        "k2": st.floats(0.0, 3.0),
        "k3": st.floats(0.0, 3.0),
        "coordination": st.sampled_from(dpe.COORDINATIONS),
    }
)


@settings(max_examples=300, deadline=None)
@given(planner_inputs(), _params)
def test_property_matches_loop_and_is_nonnegative(args, params):
    prob, travel, cover, inter, robot, choices, busy = args
    u = dpe_utilities(*args, **params)
    ref = _loop_utilities(*args, **params)
    np.testing.assert_allclose(u, ref, rtol=1e-9, atol=0)
    assert np.all(u >= 0) and np.all(np.isfinite(u))
    eligible = [
        prob[m] > 0
        and not any(busy[j] and choices[j] == m for j in range(len(travel)) if j != robot)
        for m in range(len(prob))
    ]
    for m, ok in enumerate(eligible):
        if not ok:
            assert u[m] == 0.0  # exactly zero on ineligible regions
        elif params["coordination"] == "none" and travel[robot][m] < math.inf:
            assert u[m] > 0.0


@settings(max_examples=150, deadline=None)
@given(planner_inputs(), st.integers(1, 4), _params)
def test_property_inputs_not_mutated(args, horizon, params):
    arrays = [np.array(a) for a in args[:4]] + [args[4], np.array(args[5]), np.array(args[6])]
    copies = [a.copy() if isinstance(a, np.ndarray) else a for a in arrays]
    dpe_utilities(*arrays, horizon=horizon, **params)
    for a, c in zip(arrays, copies, strict=True):
        np.testing.assert_array_equal(a, c)


@settings(max_examples=150, deadline=None)
@given(planner_inputs(max_regions=5), st.integers(1, 5), _params)
def test_property_horizon_matches_brute_force(args, horizon, params):
    u = dpe_utilities(*args, horizon=horizon, **params)
    ref = _brute(args, horizon, **params)
    np.testing.assert_allclose(u, ref, rtol=1e-9, atol=1e-300)


@settings(max_examples=100, deadline=None)
@given(planner_inputs(max_regions=6, finite_inter=True))
def test_property_deeper_horizon_never_lowers_utility(args):
    prev = dpe_utilities(*args, horizon=1)
    for h in range(2, 7):
        u = dpe_utilities(*args, horizon=h)
        assert np.all(u >= prev * (1 - 1e-12))
        prev = u


@settings(max_examples=100, deadline=None)
@given(planner_inputs(max_regions=7))
def test_property_deep_code_path_at_horizon_one(args):
    inp = dpe.check_inputs(*args)
    step = dpe._cost(inp.inter, inp.cover[None, :], 1.0, 1.0)
    wanted = inp.prob > 0
    deep = dpe._lookahead_deep(inp.prob, step, 1, wanted)
    one = dpe._lookahead_one(inp.prob, step)
    np.testing.assert_allclose(deep[wanted], one[wanted], rtol=1e-12)


def test_full_equation_equals_best_ordering():
    # The full DPE (H = J) scaled form equals the best ordering of Σ p_m / cost (1 robot).
    rng = np.random.default_rng(11)
    j = 5
    p = rng.random(j)
    p /= p.sum()
    t = rng.random((1, j)) * 30
    c = rng.random(j) * 10 + 1
    inter = rng.random((j, j)) * 30
    u = dpe_utilities(p, t, c, inter, 0, [-1], [False], horizon=j)
    for n in range(j):
        rest = [m for m in range(j) if m != n]
        best = max(
            sum(p[b] / (inter[a, b] + c[b]) for a, b in itertools.pairwise((n, *order)))
            for order in itertools.permutations(rest)
        )
        assert u[n] == pytest.approx(p[n] / (t[0, n] + c[n]) + best, rel=1e-12)
