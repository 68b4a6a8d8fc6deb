"""Route geometry: the rest of a polyline, distances to it, densified points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsearch.robot.polyline import densify, distance_to, rest_of, within

L_ROUTE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]])


def test_rest_of_starts_at_the_nearest_point_and_keeps_the_later_vertices():
    rest = rest_of(L_ROUTE, np.array([2.0, 0.5]))
    np.testing.assert_allclose(rest, [[2.0, 0.0], [4.0, 0.0], [4.0, 3.0]])
    rest = rest_of(L_ROUTE, np.array([4.5, 1.0]))
    np.testing.assert_allclose(rest, [[4.0, 1.0], [4.0, 3.0]])
    assert rest_of(np.array([[1.0, 1.0]]), np.zeros(2)).shape == (1, 2)


def test_distance_to_a_polyline_and_a_point():
    assert distance_to(L_ROUTE, np.array([2.0, 0.5])) == pytest.approx(0.5)
    assert distance_to(L_ROUTE, np.array([5.0, 4.0])) == pytest.approx(math.sqrt(2.0))
    assert distance_to(np.array([[1.0, 1.0]]), np.array([4.0, 5.0])) == pytest.approx(5.0)


def test_densify_keeps_the_vertices_and_the_step():
    dense = densify(L_ROUTE, 0.3)
    assert np.hypot(*np.diff(dense, axis=0).T).max() <= 0.3 + 1e-12
    for vertex in L_ROUTE:
        assert np.isclose(dense, vertex).all(axis=1).any()
    assert len(densify(L_ROUTE, 10.0)) == 3
    assert densify(np.array([[1.0, 2.0]]), 0.1).shape == (1, 2)


def _densify_by_segment(points: np.ndarray, step: float) -> np.ndarray:
    """The reference: each segment sampled on its own."""
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        n = max(int(math.ceil(math.hypot(*(b - a)) / step)), 1)
        out.append(a + np.arange(1, n + 1)[:, None] / n * (b - a))
    return np.vstack(out)


def test_densify_gives_the_numbers_of_sampling_each_segment_alone():
    """All segments sampled at once give the very numbers (bit for bit) of one segment
    at a time; with a box, exactly those of them that lie in it (a segment missing
    the box is not sampled, which changes nothing)."""
    rng = np.random.default_rng(7)
    for _ in range(400):
        points = np.cumsum(rng.normal(0.0, 1.5, (rng.integers(0, 20), 2)), axis=0)
        if len(points) > 2 and rng.random() < 0.2:
            points[1] = points[0]  # a zero-length segment
        step = float(rng.choice([0.025, 0.05, 0.1]))
        whole = _densify_by_segment(points, step)
        np.testing.assert_array_equal(densify(points, step), whole)
        lo = rng.normal(0.0, 3.0, 2)
        hi = lo + rng.uniform(0.0, 4.0, 2)
        inside = whole[np.all((whole >= lo) & (whole <= hi), axis=1)]
        np.testing.assert_array_equal(densify(points, step, box=(lo, hi)), inside)


def test_within_keeps_the_points_closer_than_the_radius():
    pts = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])
    np.testing.assert_array_equal(within(pts, 0.0, 0.0, 0.75), pts[:2])
    assert within(pts, 5.0, 5.0, 1.0).shape == (0, 2)
