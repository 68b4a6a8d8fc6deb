"""Probability map and its update (paper eq. 3.3, SEARCH_SPEC)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.planning.probability import (
    ProbabilityMap,
    after_coverage,
    after_search,
    validate_prior,
)


@pytest.mark.parametrize(
    ("prior", "match"),
    [
        ([0.5, 0.6, -0.1], r"prior\[2\] = -0.1 is negative"),
        ([0.5, math.nan, 0.5], r"prior\[1\] = nan is not finite"),
        ([0.5, math.inf], "not finite"),
        ([0.5, 0.3], "sums to 0.8"),
        ([0.0, 0.0], "sums to 0"),
        ([[0.5, 0.5]], "1-D"),
        ([], "non-empty"),
        (["a", "b"], "numbers"),
    ],
)
def test_validate_prior_errors(prior, match):
    with pytest.raises(ValueError, match=match):
        validate_prior(prior)


def test_validate_prior_size_and_tolerance():
    with pytest.raises(ValueError, match="3 entries but there are 2 regions"):
        validate_prior([0.2, 0.3, 0.5], size=2)
    validate_prior([0.5, 0.5 + 9e-7])  # within 1e-6
    with pytest.raises(ValueError, match="sums to"):
        validate_prior([0.5, 0.5 + 2e-6])
    a = validate_prior([0.25, 0.75])
    assert not a.flags.writeable


def test_after_coverage_hand():
    # eq. 3.3: cover region 0 of [0.5, 0.3, 0.2] → [0, 0.3/0.5, 0.2/0.5] = [0, 0.6, 0.4]
    np.testing.assert_allclose(after_coverage([0.5, 0.3, 0.2], 0), [0.0, 0.6, 0.4])
    # then region 2: [0, 0.6/0.6, 0] = [0, 1, 0]
    np.testing.assert_allclose(after_coverage([0.0, 0.6, 0.4], 2), [0.0, 1.0, 0.0])
    # covering the last region leaves all zeros
    np.testing.assert_array_equal(after_coverage([0.0, 1.0, 0.0], 1), [0.0, 0.0, 0.0])
    # p_i close to 1: the divisor is the rest's sum, so the result stays normalised
    out = after_coverage([1 - 1e-13, 1e-13], 0)
    assert out[1] == 1.0
    with pytest.raises(ValueError, match="not an index"):
        after_coverage([0.5, 0.5], 2)


def test_after_coverage_does_not_mutate():
    p = np.array([0.5, 0.3, 0.2])
    after_coverage(p, 1)
    np.testing.assert_array_equal(p, [0.5, 0.3, 0.2])


def test_map_reset_when_all_covered_and_targets_remain():
    m = ProbabilityMap([0.5, 0.5, 0.0])
    assert not m.mark_covered(0)
    np.testing.assert_allclose(m.p, [0.0, 1.0, 0.0])
    assert m.mark_covered(1)  # nothing left, targets remain → reset
    np.testing.assert_array_equal(m.p, [0.5, 0.5, 0.0])
    assert m.resets == 1
    assert not m.mark_covered(0)
    assert not m.mark_covered(1, targets_remain=False)  # all found: no reset
    np.testing.assert_array_equal(m.p, [0.0, 0.0, 0.0])


def test_map_views_are_read_only():
    prior = np.array([0.25, 0.75])
    m = ProbabilityMap(prior)
    with pytest.raises(ValueError):
        m.p[0] = 1.0
    with pytest.raises(ValueError):
        m.prior[0] = 1.0
    m.mark_covered(0)
    np.testing.assert_array_equal(prior, [0.25, 0.75])
    np.testing.assert_array_equal(m.prior, [0.25, 0.75])
    np.testing.assert_array_equal(m.unsearched(), [False, True])


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.one_of(st.just(0.0), st.floats(1e-6, 1.0)), min_size=1, max_size=30),
    st.randoms(use_true_random=False),
)
def test_property_map_sums_to_one_over_unsearched(weights, rnd):
    if sum(weights) == 0:
        weights[0] = 1.0
    prior = np.array(weights) / sum(weights)
    m = ProbabilityMap(prior)
    for _ in range(3 * len(weights)):
        left = np.flatnonzero(m.p > 0)
        i = int(rnd.choice(left))
        reset = m.mark_covered(i)
        if reset:
            np.testing.assert_array_equal(m.p, m.prior)
        assert math.isclose(m.p[m.p > 0].sum(), 1.0, rel_tol=0, abs_tol=1e-12)
        assert np.all(m.p >= 0)


# ------------------------------------------------------- Bayes' rule (beyond the paper)
def test_after_search_hand():
    # p = (0.5, 0.3, 0.2), P = 0.8, region 0: denominator 1 - 0.5 * 0.8 = 0.6.
    out = after_search([0.5, 0.3, 0.2], 0, 0.8)
    np.testing.assert_allclose(out, [0.5 * 0.2 / 0.6, 0.3 / 0.6, 0.2 / 0.6], rtol=1e-15)
    assert out.sum() == pytest.approx(1.0, abs=1e-15)
    # The formula as written, for every region and a few P.
    p = np.array([0.1, 0.0, 0.45, 0.25, 0.2])
    for P in (0.05, 0.5, 0.9, 0.999):
        for i in np.flatnonzero(p > 0):
            d = 1 - p[i] * P
            want = p / d
            want[i] = p[i] * (1 - P) / d
            np.testing.assert_allclose(after_search(p, int(i), P), want, rtol=1e-12)
    # A region searched again keeps falling, never to 0; a zero stays zero.
    q = np.array([0.6, 0.4, 0.0])
    for _ in range(5):
        prev = q[0]
        q = after_search(q, 0, 0.5)
        assert 0 < q[0] < prev and q[2] == 0.0


def test_after_search_with_p_one_is_eq_3_3_bit_for_bit():
    rng = np.random.default_rng(0)
    for _ in range(50):
        p = rng.random(12) * (rng.random(12) < 0.8)
        p[0] += 0.1
        p /= p.sum()
        for i in range(12):
            np.testing.assert_array_equal(after_search(p, i, 1.0), after_coverage(p, i))
    np.testing.assert_array_equal(after_search([0.0, 1.0], 1, 1.0), [0.0, 0.0])


def test_after_search_errors_and_purity():
    p = np.array([0.5, 0.5])
    for bad in (0.0, -0.1, 1.5, math.nan, True, "0.5"):
        with pytest.raises(ValueError, match="detection_prob"):
            after_search(p, 0, bad)
    with pytest.raises(ValueError, match="not an index"):
        after_search(p, 2, 0.5)
    after_search(p, 0, 0.5)
    np.testing.assert_array_equal(p, [0.5, 0.5])
    with pytest.raises(ValueError, match="map update"):
        ProbabilityMap([1.0], update="forget")


def test_bayes_map_resets_only_when_p_one_leaves_nothing():
    m = ProbabilityMap([0.5, 0.5, 0.0], update="bayes", detection_prob=0.5)
    for i in (0, 1, 0, 1, 1):
        assert not m.mark_covered(i)  # P < 1: something is always left
    assert m.resets == 0 and np.all(m.p[:2] > 0) and m.p[2] == 0
    exact = ProbabilityMap([0.5, 0.5, 0.0], update="bayes", detection_prob=1.0)
    reset = ProbabilityMap([0.5, 0.5, 0.0])
    for i in (0, 1, 1, 0):
        assert exact.mark_covered(i) == reset.mark_covered(i)
        np.testing.assert_array_equal(exact.p, reset.p)
    assert exact.resets == reset.resets == 2


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.one_of(st.just(0.0), st.floats(1e-6, 1.0)), min_size=1, max_size=30),
    st.floats(1e-3, 1.0),
    st.randoms(use_true_random=False),
)
def test_property_bayes_map_sums_to_one(weights, detection_prob, rnd):
    if sum(weights) == 0:
        weights[0] = 1.0
    prior = np.array(weights) / sum(weights)
    m = ProbabilityMap(prior, update="bayes", detection_prob=detection_prob)
    for _ in range(3 * len(weights)):
        i = int(rnd.choice(np.flatnonzero(m.p > 0)))
        before = m.p.copy()
        if m.mark_covered(i):
            np.testing.assert_array_equal(m.p, m.prior)
        else:
            assert m.p[i] <= before[i] + 1e-15  # the searched region never gains
        assert math.isclose(m.p.sum(), 1.0, rel_tol=0, abs_tol=1e-12)
        assert np.all(m.p >= 0)
        if detection_prob < 1:  # nothing is ruled out: the same regions stay possible
            np.testing.assert_array_equal(m.p > 0, prior > 0)
