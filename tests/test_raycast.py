"""Ray casting on a grid (the planar simulator's laser and line of sight)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsearch.planning.raycast import RayGrid


def reference_ranges(grid: RayGrid, start, angles, max_range: float) -> np.ndarray:
    """Every sample of every ray at once, in plain Python: the first occupied one."""
    out = []
    for a in angles:
        k, found = 1, math.inf
        while k * grid.step <= max_range + grid.step * (1 - 1e-9):
            t = k * grid.step
            x, y = start[0] + math.cos(a) * t, start[1] + math.sin(a) * t
            if grid.occupied_xy(x, y):
                found = t - 0.5 * grid.step
                break
            k += 1
        out.append(found if found <= max_range else math.inf)
    return np.array(out)


@pytest.mark.parametrize("chunk", [3, 40, 1000])
def test_ranges_are_the_first_occupied_sample_whatever_the_chunk(monkeypatch, chunk) -> None:
    rng = np.random.default_rng(0)
    occupied = rng.random((80, 90)) < 0.02
    occupied[:, :2] = occupied[:2, :] = True
    grid = RayGrid(occupied, (-1.0, 0.5), 0.05)
    monkeypatch.setattr(RayGrid, "CHUNK", chunk)
    for _ in range(40):
        start = np.array([rng.uniform(-0.5, 3.0), rng.uniform(1.0, 4.0)])
        angles = rng.uniform(-math.pi, math.pi) + np.linspace(-0.4, 0.4, int(rng.integers(1, 30)))
        got = grid.ranges(start, angles, 2.5)
        want = reference_ranges(grid, start, angles, 2.5)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(np.isinf(got), np.isinf(want))


def test_occupied_at_takes_one_point_or_many() -> None:
    occupied = np.zeros((10, 10), dtype=bool)
    occupied[3, 4] = True
    grid = RayGrid(occupied, (0.0, 0.0), 0.1)
    assert grid.occupied_at(np.array([0.45, 0.35])) and not grid.occupied_at(np.array([0.05, 0.05]))
    pts = np.array([[[0.45, 0.35], [5.0, 5.0]], [[0.05, 0.05], [-1.0, 0.2]]])
    np.testing.assert_array_equal(grid.occupied_at(pts), [[True, True], [False, True]])


def reference_clear(grid: RayGrid, start, ends) -> np.ndarray:
    """Every sample of every segment, in plain Python: is any short of the end occupied?"""
    lengths = [math.dist(start, e) for e in ends]
    n = max(math.ceil(max(lengths) / grid.step), 1)
    out = []
    for (x, y), length in zip(ends, lengths, strict=True):
        fracs = [(i + 0.5) / n for i in range(n)]
        out.append(
            not any(
                grid.occupied_xy(start[0] + (x - start[0]) * f, start[1] + (y - start[1]) * f)
                for f in fracs
                if f * length <= length - grid.step
            )
        )
    return np.array(out)


@pytest.mark.parametrize("stride", [1, 3, 8, 1000])
def test_clear_is_every_sample_short_of_the_end_whatever_the_stride(monkeypatch, stride) -> None:
    rng = np.random.default_rng(1)
    occupied = rng.random((80, 90)) < 0.01
    grid = RayGrid(occupied, (-1.0, 0.5), 0.05)
    monkeypatch.setattr(RayGrid, "CLEAR_STRIDE", stride)
    blocked = 0
    for _ in range(40):
        start = np.array([rng.uniform(-0.5, 3.0), rng.uniform(1.0, 4.0)])
        ends = start + rng.uniform(-3.0, 3.0, size=(int(rng.integers(1, 12)), 2))
        got = grid.clear(start, ends)
        np.testing.assert_array_equal(got, reference_clear(grid, start, ends))
        blocked += int((~got).sum())
    assert 0 < blocked < 200  # both answers occur


def test_rays_well_inside_the_grid_skip_no_sample() -> None:
    """Rays whose every sample is on the grid (``holds``: the cells need no clamping)
    give the reference's ranges and sight lines; near the edge ``holds`` says no."""
    rng = np.random.default_rng(2)
    occupied = rng.random((200, 220)) < 0.02
    grid = RayGrid(occupied, (-1.0, 0.5), 0.05)  # x in [-1, 10], y in [0.5, 10.5]
    assert not grid.holds(-0.5, 5.0, 1.0) and not grid.holds(5.0, 10.3, 0.2)
    assert not grid.holds(5.0, 5.0, 5.0) and grid.holds(5.0, 5.0, 4.0)
    for _ in range(40):
        start = np.array([rng.uniform(1.5, 7.5), rng.uniform(3.0, 8.0)])
        assert grid.holds(*start, 1.5)
        angles = rng.uniform(-math.pi, math.pi) + np.linspace(-0.4, 0.4, int(rng.integers(1, 30)))
        got = grid.ranges(start, angles, 1.4)
        want = reference_ranges(grid, start, angles, 1.4)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(np.isinf(got), np.isinf(want))
        ends = start + rng.uniform(-1.0, 1.0, size=(int(rng.integers(1, 12)), 2))
        np.testing.assert_array_equal(grid.clear(start, ends), reference_clear(grid, start, ends))
