"""Wavefront planner core: exact distances against SciPy, paths, simplification, errors."""

from __future__ import annotations

import math
from fractions import Fraction
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import ndimage
from scipy.sparse import coo_array
from scipy.sparse.csgraph import dijkstra

from mjsearch.planning import wavefront as wf
from mjsearch.planning.wavefront import (
    ClearanceCost,
    DistanceFieldCache,
    GoalOccupied,
    NoPathFound,
    OutsideMap,
    PlanningError,
    StartOccupied,
    distance_field,
    extract_path,
    line_of_sight,
    path_lengths,
    plan_path,
    simplify_path,
)

SQRT2 = math.sqrt(2.0)
MOVES = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]


# -- an independent reference ---------------------------------------------------
def move_allowed(free: np.ndarray, a, b) -> bool:
    """8-connected move a → b between neighbours; diagonals need both side cells free."""
    rows, cols = free.shape
    (r0, c0), (r1, c1) = a, b
    if not (0 <= r1 < rows and 0 <= c1 < cols) or not (free[r0, c0] and free[r1, c1]):
        return False
    if r0 != r1 and c0 != c1:
        return bool(free[r0, c1] and free[r1, c0])
    return True


def reference_field(free, goal, cell_size=1.0, penalty=None) -> np.ndarray:
    """SciPy Dijkstra on the 8-connected graph built cell by cell."""
    rows, cols = free.shape
    src, dst, wts = [], [], []
    for r in range(rows):
        for c in range(cols):
            for dr, dc in MOVES:
                if move_allowed(free, (r, c), (r + dr, c + dc)):
                    length = cell_size * math.hypot(dr, dc)
                    if penalty is not None:
                        length *= 1 + 0.5 * (penalty[r, c] + penalty[r + dr, c + dc])
                    src.append(r * cols + c)
                    dst.append((r + dr) * cols + c + dc)
                    wts.append(length)
    graph = coo_array((wts, (src, dst)), shape=(free.size, free.size)).tocsr()
    return dijkstra(graph, indices=goal[0] * cols + goal[1]).reshape(free.shape)


def assert_field_equal(got: np.ndarray, ref: np.ndarray) -> None:
    np.testing.assert_array_equal(np.isinf(got), np.isinf(ref))
    finite = np.isfinite(ref)
    np.testing.assert_allclose(got[finite], ref[finite], rtol=1e-9, atol=1e-9)


def path_cost(path: np.ndarray, cell_size: float = 1.0) -> float:
    steps = np.diff(path, axis=0)
    return cell_size * float(np.hypot(steps[:, 0], steps[:, 1]).sum())


def assert_valid_path(path, free, start, goal) -> None:
    assert tuple(path[0]) == tuple(start) and tuple(path[-1]) == tuple(goal)
    assert free[path[:, 0], path[:, 1]].all(), "every path cell is free"
    for a, b in zip(path[:-1], path[1:], strict=True):
        assert np.abs(b - a).max() == 1 and move_allowed(free, tuple(a), tuple(b))


def segment_touches(a, b, cell) -> bool:
    """Exact: does the segment between the centres of a and b meet the closed square of cell?"""
    (r0, c0), (r1, c1) = a, b
    p = (Fraction(2 * r0 + 1), Fraction(2 * c0 + 1))
    d = (Fraction(2 * (r1 - r0)), Fraction(2 * (c1 - c0)))
    lo, hi = Fraction(0), Fraction(1)
    for axis in (0, 1):
        box = (Fraction(2 * cell[axis]), Fraction(2 * cell[axis] + 2))
        if d[axis] == 0:
            if not box[0] <= p[axis] <= box[1]:
                return False
            continue
        t0, t1 = sorted(((box[0] - p[axis]) / d[axis], (box[1] - p[axis]) / d[axis]))
        lo, hi = max(lo, t0), min(hi, t1)
    return lo <= hi


def segment_free(free, a, b) -> bool:
    r_lo, r_hi = sorted((a[0], b[0]))
    c_lo, c_hi = sorted((a[1], b[1]))
    return all(
        free[r, c]
        for r in range(r_lo - 1, r_hi + 2)
        for c in range(c_lo - 1, c_hi + 2)
        if 0 <= r < free.shape[0] and 0 <= c < free.shape[1] and segment_touches(a, b, (r, c))
    ) and all(0 <= v < s for q in (a, b) for v, s in zip(q, free.shape, strict=True))


def grid(text: str) -> np.ndarray:
    """'.' free, '#' blocked."""
    return np.array([[ch == "." for ch in line.strip()] for line in text.strip().splitlines()])


ROOMS = grid(
    """
    ..........#.........
    ..........#.........
    ...####...#....#....
    ...####........#....
    ...####...#....#....
    ..........#.....#...
    ######.####..#......
    ..........#..#......
    ..#.......#..####...
    ..#.................
    """
)


# -- distances --------------------------------------------------------------------
def test_open_grid_is_octile_distance() -> None:
    free = np.ones((7, 9), dtype=bool)
    dist = distance_field(free, (3, 2), cell_size=0.05)
    r, c = np.indices(free.shape)
    dr, dc = np.abs(r - 3), np.abs(c - 2)
    octile = np.maximum(dr, dc) + (SQRT2 - 1) * np.minimum(dr, dc)
    np.testing.assert_allclose(dist, 0.05 * octile, rtol=1e-12)


@pytest.mark.parametrize("goal", [(0, 0), (9, 19), (4, 12), (7, 11), (0, 11)])
def test_rooms_match_scipy(goal) -> None:
    assert_field_equal(distance_field(ROOMS, goal, 0.05), reference_field(ROOMS, goal, 0.05))


def test_no_corner_cutting() -> None:
    free = grid(
        """
        .#.
        #..
        ...
        """
    )
    dist = distance_field(free, (0, 0))
    assert dist[0, 0] == 0 and np.isinf(dist[1, 1]), "no squeezing between two blocked cells"
    assert np.isinf(dist).sum() == free.size - 1


def test_blocked_and_unreachable_are_inf() -> None:
    free = grid(
        """
        ..#..
        ..#..
        ..#..
        """
    )
    dist = distance_field(free, (1, 0))
    assert np.isinf(dist[:, 2]).all() and np.isinf(dist[:, 3:]).all()
    assert np.isfinite(dist[:, :2]).all()


def test_cell_size_scales_and_inputs_are_not_mutated() -> None:
    free = ROOMS.copy()
    a = distance_field(free, (9, 0))
    b = distance_field(free.astype(np.uint8), (9, 0), cell_size=0.25)
    np.testing.assert_array_equal(free, ROOMS)
    np.testing.assert_allclose(b[np.isfinite(a)], 0.25 * a[np.isfinite(a)], rtol=1e-12)
    dist = a.copy()
    path = extract_path(dist, (0, 19))
    simplify_path(path, free)
    np.testing.assert_array_equal(dist, a)
    np.testing.assert_array_equal(free, ROOMS)


def test_large_map_through_the_per_map_cache() -> None:
    rng = np.random.default_rng(3)
    free = np.ones((260, 260), dtype=bool)  # above the cache threshold
    for _ in range(60):
        r, c = rng.integers(0, 250, size=2)
        free[r : r + rng.integers(2, 30), c : c + rng.integers(2, 8)] = False
    free[100:102, :] = False
    free[100:102, 120:140] = True  # a door
    goals = [tuple(int(v) for v in np.argwhere(free)[k]) for k in (0, 40_000)]
    for goal in goals:
        assert_field_equal(distance_field(free, goal), reference_field(free, goal))
    assert len(wf._INDEXES._items) >= 1


def test_fallback_to_dijkstra_is_exact(monkeypatch) -> None:
    ref = reference_field(ROOMS, (0, 0))
    monkeypatch.setattr(wf._GridIndex, "_certified", lambda self, dist: False)
    assert_field_equal(distance_field(ROOMS, (0, 0)), ref)
    monkeypatch.setattr(wf, "_MAX_SUBGOALS", 0)
    assert_field_equal(distance_field(ROOMS, (0, 0)), ref)


def test_certificate_rejects_a_wrong_field() -> None:
    index = wf._GridIndex(ROOMS)
    index.prepare()
    dist = np.full(index.fp.size, np.inf)
    dist[: index.N] = index.field((0, 0)).ravel()
    assert index._certified(dist)
    cell = (9 + 1) * index.Wp + 5 + 1  # (9, 5), free
    dist[cell] += 0.5  # too high: its downhill neighbour is now 1.5 below
    assert not index._certified(dist)


# -- path lengths to a few cells --------------------------------------------------
def test_path_lengths_are_the_field_at_those_cells() -> None:
    cells = np.argwhere(np.ones(ROOMS.shape, dtype=bool))  # blocked ones too
    for start in [(0, 0), (9, 19), (4, 12), (7, 11)]:
        got = path_lengths(ROOMS, start, cells, 0.05)
        ref = reference_field(ROOMS, start, 0.05)[cells[:, 0], cells[:, 1]]
        assert_field_equal(got, ref)


def test_path_lengths_on_a_large_map_match_its_field() -> None:
    """Through the per-map cache, on a map prepared by a whole field first and on one
    prepared for path lengths alone (the field after it builds its scan layout)."""
    rng = np.random.default_rng(5)
    free = np.ones((260, 260), dtype=bool)
    for _ in range(60):
        r, c = rng.integers(0, 250, size=2)
        free[r : r + rng.integers(2, 30), c : c + rng.integers(2, 8)] = False
    free[100:102, :] = False
    free[100:102, 120:140] = True  # a door
    free[200:212, 200:212] = False
    free[202:210, 202:210] = True  # a closed room: unreachable from outside
    cells = np.argwhere(free)
    picks = np.vstack([cells[rng.integers(len(cells), size=300)], [[205, 205], [201, 201]]])
    cells = cells[~((cells >= 200) & (cells < 212)).all(axis=1)]  # starts outside the room
    for k, first in enumerate(("field", "lengths")):
        grid = free.copy()
        grid[5 + k, 5] = False  # another map for each order
        start = tuple(int(v) for v in cells[rng.integers(len(cells))])
        if first == "lengths":
            got = path_lengths(grid, start, picks)
            whole = distance_field(grid, start)
        else:
            whole = distance_field(grid, start)
            got = path_lengths(grid, start, picks)
        ref = whole[picks[:, 0], picks[:, 1]]
        np.testing.assert_array_equal(np.isinf(got), np.isinf(ref))
        np.testing.assert_allclose(got, ref, rtol=1e-11)
        assert np.isinf(got[-2:]).all()  # in the closed room, on its wall
        assert np.isfinite(got[:-2][picks[:-2, 0] < 100]).any()  # both sides of the wall
        assert np.isfinite(got[:-2][picks[:-2, 0] > 101]).any()


def test_path_lengths_by_dijkstra_when_subgoals_do_not_pay(monkeypatch) -> None:
    monkeypatch.setattr(wf, "_MAX_SUBGOALS", 0)
    cells = np.argwhere(ROOMS)
    got = path_lengths(ROOMS, (9, 0), cells)
    assert_field_equal(got, reference_field(ROOMS, (9, 0))[cells[:, 0], cells[:, 1]])


def test_path_lengths_inf_at_blocked_and_unreachable_cells_and_bad_cells_raise() -> None:
    free = grid(
        """
        ..#..
        ..#..
        ..#..
        """
    )
    got = path_lengths(free, (1, 0), np.array([[1, 1], [1, 2], [1, 4], [0, 0]]), 0.5)
    np.testing.assert_array_equal(got, [0.5, np.inf, np.inf, 0.5])
    assert path_lengths(free, (1, 0), np.zeros((0, 2), dtype=int)).shape == (0,)
    with pytest.raises(OutsideMap, match=r"cell \(3, 0\) is outside"):
        path_lengths(free, (1, 0), np.array([[0, 0], [3, 0]]))
    with pytest.raises(GoalOccupied):
        path_lengths(free, (1, 2), np.array([[0, 0]]))


# -- paths ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("start", "goal"), [((9, 19), (0, 0)), ((0, 19), (9, 0)), ((5, 0), (5, 17))]
)
def test_path_is_free_and_as_long_as_the_field(start, goal) -> None:
    dist = distance_field(ROOMS, goal, 0.05)
    path = extract_path(dist, start, free=ROOMS)
    assert path.dtype.kind == "i" and path.shape[1] == 2
    assert_valid_path(path, ROOMS, start, goal)
    assert path_cost(path, 0.05) == pytest.approx(dist[start], rel=1e-9)


def test_path_at_the_goal_is_one_cell() -> None:
    dist = distance_field(ROOMS, (3, 9))
    np.testing.assert_array_equal(extract_path(dist, (3, 9)), [[3, 9]])


def test_straight_corridor_path_has_no_zigzag() -> None:
    free = np.ones((9, 30), dtype=bool)
    path = extract_path(distance_field(free, (8, 29)), (0, 0))
    turns = np.abs(np.diff(np.diff(path, axis=0), axis=0)).any(axis=1).sum()
    assert turns == 1, "diagonal then straight, one turn"


def test_simplified_path_is_in_line_of_sight() -> None:
    for start, goal in [((9, 19), (0, 0)), ((0, 19), (9, 0)), ((7, 0), (0, 12))]:
        path = extract_path(distance_field(ROOMS, goal), start)
        simple = simplify_path(path, ROOMS)
        assert tuple(simple[0]) == start and tuple(simple[-1]) == goal
        assert len(simple) < len(path)
        # A subsequence of the path, every segment free (checked exactly here).
        idx = [int(np.flatnonzero((path == q).all(axis=1))[0]) for q in simple]
        assert idx == sorted(idx)
        for a, b in zip(simple[:-1], simple[1:], strict=True):
            assert segment_free(ROOMS, tuple(a), tuple(b))


def test_simplify_open_space_to_a_segment() -> None:
    free = np.ones((12, 20), dtype=bool)
    path = extract_path(distance_field(free, (11, 19)), (0, 0))
    np.testing.assert_array_equal(simplify_path(path, free), [[0, 0], [11, 19]])


def test_simplify_rejects_a_step_through_an_obstacle() -> None:
    free = grid(
        """
        .#.
        ...
        """
    )
    with pytest.raises(ValueError, match="line of sight"):
        simplify_path(np.array([[0, 0], [0, 2], [1, 2]]), free)
    with pytest.raises(ValueError, match="line of sight"):
        simplify_path(np.array([[0, 0], [0, 2]]), free)


def test_line_of_sight_matches_exact_supercover() -> None:
    rng = np.random.default_rng(0)
    free = rng.random((12, 12)) > 0.25
    for _ in range(300):
        a, b = tuple(rng.integers(0, 12, 2)), tuple(rng.integers(0, 12, 2))
        assert line_of_sight(free, a, b) == segment_free(free, a, b), (a, b)


def test_sight_lines_from_one_cell_all_at_once_match_the_exact_supercover() -> None:
    rng = np.random.default_rng(1)
    free = rng.random((14, 16)) > 0.2
    for _ in range(60):
        a = tuple(int(v) for v in rng.integers(0, [14, 16]))
        ends = rng.integers(0, [14, 16], size=(int(rng.integers(1, 9)), 2))
        ends[0] = a  # a segment of one cell
        got = wf._clear_from(free, a, ends)
        assert got.tolist() == [segment_free(free, a, tuple(e)) for e in ends]


def _simplify_one_sight_line_at_a_time(path: np.ndarray, free: np.ndarray) -> np.ndarray:
    """The greedy gallop-and-bisect of ``simplify_path``, asking each sight line alone."""
    out, i, last = [0], 0, len(path) - 1
    while i < last:
        if line_of_sight(free, path[i], path[last]):
            out.append(last)
            break
        good, bad, step = i + 1, last, 1
        while i + 2 * step < last:
            if not line_of_sight(free, path[i], path[i + 2 * step]):
                bad = i + 2 * step
                break
            good, step = i + 2 * step, 2 * step
        while bad - good > 1:
            mid = (good + bad) // 2
            good, bad = (mid, bad) if line_of_sight(free, path[i], path[mid]) else (good, mid)
        out.append(good)
        i = good
    return path[out]


def test_simplify_gives_the_waypoints_of_asking_one_sight_line_at_a_time() -> None:
    """Long paths round scattered obstacles: long gallops, and bisections with more and
    fewer candidates than are checked at once."""
    rng = np.random.default_rng(2)
    for density in (0.0, 0.01, 0.04):
        free = rng.random((120, 300)) > density
        cells = np.argwhere(free)
        for _ in range(8):
            a, b = (tuple(cells[k]) for k in rng.integers(len(cells), size=2))
            try:
                path = extract_path(distance_field(free, b), a)
            except PlanningError:
                continue
            simple = simplify_path(path, free)
            np.testing.assert_array_equal(simple, _simplify_one_sight_line_at_a_time(path, free))


def test_segment_through_a_lattice_corner_needs_both_side_cells() -> None:
    free = grid(
        """
        ..#
        ...
        ...
        """
    )
    assert not line_of_sight(free, (1, 1), (0, 2))  # (0, 2) itself is blocked
    assert not line_of_sight(free, (2, 0), (0, 2))
    assert line_of_sight(free, (2, 0), (1, 1)) and line_of_sight(free, (0, 0), (2, 2))
    free[0, 1] = False
    assert not line_of_sight(free, (1, 0), (0, 1)) and not line_of_sight(free, (2, 2), (0, 0))


# -- clearance --------------------------------------------------------------------
def test_clearance_field_matches_scipy() -> None:
    cost = ClearanceCost(radius=0.15, weight=2.0)
    penalty = cost.penalty(ROOMS, 0.05)
    got = distance_field(ROOMS, (9, 19), 0.05, clearance=cost)
    assert_field_equal(got, reference_field(ROOMS, (9, 19), 0.05, penalty))
    plain = distance_field(ROOMS, (9, 19), 0.05)
    assert (got[np.isfinite(got)] >= plain[np.isfinite(plain)] - 1e-12).all()


@pytest.mark.parametrize("cost", [None, ClearanceCost(radius=0.15, weight=2.0)])
def test_limited_field_is_the_field_up_to_the_limit(cost) -> None:
    full = distance_field(ROOMS, (9, 19), 0.05, clearance=cost)
    limit = 0.5 * float(full[np.isfinite(full)].max())
    got = distance_field(ROOMS, (9, 19), 0.05, clearance=cost, limit=limit)
    near = full <= limit
    assert 0 < near.sum() < np.isfinite(full).sum()
    np.testing.assert_allclose(got[near], full[near], rtol=0, atol=1e-12)
    assert np.isinf(got[~near]).all()


def test_clearance_keeps_the_path_off_the_wall() -> None:
    free = np.ones((24, 80), dtype=bool)  # a wide corridor, the map edge as walls
    start, goal = (0, 3), (0, 76)
    edt = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1]

    def clearance_along(path):
        middle = path[len(path) // 4 : 3 * len(path) // 4]
        return edt[middle[:, 0], middle[:, 1]].min()

    plain = extract_path(distance_field(free, goal, 0.05), start)
    cost = ClearanceCost(radius=0.5, weight=3.0)
    kept = extract_path(distance_field(free, goal, 0.05, clearance=cost), start)
    assert_valid_path(kept, free, start, goal)
    assert clearance_along(plain) == 1.0
    assert clearance_along(kept) >= 6.0
    assert path_cost(kept, 0.05) > path_cost(plain, 0.05)


def test_clearance_cost_validates() -> None:
    with pytest.raises(ValueError, match="radius"):
        ClearanceCost(radius=0.0)
    with pytest.raises(ValueError, match="weight"):
        ClearanceCost(radius=1.0, weight=-1.0)


# -- errors -----------------------------------------------------------------------
def test_goal_occupied() -> None:
    with pytest.raises(GoalOccupied, match="inflation radius") as info:
        distance_field(ROOMS, (2, 3))
    assert info.value.cell == (2, 3) and isinstance(info.value, PlanningError)
    assert isinstance(info.value, ValueError) and info.value.hint in str(info.value)


@pytest.mark.parametrize("cell", [(-1, 0), (0, -1), (10, 0), (0, 20), (99, 99)])
def test_outside_map(cell) -> None:
    with pytest.raises(OutsideMap, match=r"\(row, col\)") as info:
        distance_field(ROOMS, cell)
    assert info.value.cell == cell
    dist = distance_field(ROOMS, (0, 0))
    with pytest.raises(OutsideMap):
        extract_path(dist, cell)
    with pytest.raises(OutsideMap):
        plan_path(ROOMS, cell, (0, 0))


def test_start_occupied() -> None:
    dist = distance_field(ROOMS, (0, 0))
    with pytest.raises(StartOccupied) as info:
        extract_path(dist, (2, 3), free=ROOMS)
    assert info.value.cell == (2, 3)
    with pytest.raises(StartOccupied):
        plan_path(ROOMS, (2, 3), (0, 0))


def test_no_path_found() -> None:
    free = grid(
        """
        ...#...
        ...#...
        ...#...
        """
    )
    dist = distance_field(free, (0, 0))
    with pytest.raises(NoPathFound, match="cut off") as info:
        extract_path(dist, (2, 6), free=free)
    assert info.value.cell == (2, 6) and isinstance(info.value, PlanningError)
    with pytest.raises(NoPathFound):
        plan_path(free, (2, 6), (0, 0))


def test_field_without_descent_is_rejected() -> None:
    dist = np.array([[0.0, 2.0, 1.0]])
    with pytest.raises(NoPathFound, match="no descent"):
        extract_path(dist, (0, 2))
    with pytest.raises(ValueError, match="shape"):
        extract_path(dist, (0, 0), free=np.ones((2, 3), dtype=bool))


def test_plan_path_end_to_end() -> None:
    waypoints = plan_path(ROOMS, (9, 19), (0, 0), cell_size=0.05)
    assert tuple(waypoints[0]) == (9, 19) and tuple(waypoints[-1]) == (0, 0)
    for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
        assert segment_free(ROOMS, tuple(a), tuple(b))


# -- cache ------------------------------------------------------------------------
def test_distance_field_cache() -> None:
    cache = DistanceFieldCache(max_fields=2)
    a = cache.get(ROOMS, (0, 0), 0.05)
    assert cache.get(ROOMS.copy(), (0, 0), 0.05) is a and cache.hits == 1
    assert not a.flags.writeable
    np.testing.assert_array_equal(a, distance_field(ROOMS, (0, 0), 0.05))
    cache.get(ROOMS, (9, 19), 0.05)
    cache.get(ROOMS, (9, 0), 0.05)
    assert len(cache) == 2 and cache.get(ROOMS, (0, 0), 0.05) is not a
    other = ROOMS.copy()
    other[0, 5] = False
    assert not np.array_equal(cache.get(other, (0, 0), 0.05), a)
    with pytest.raises(GoalOccupied):
        cache.get(ROOMS, (2, 3))


# -- properties on random grids ---------------------------------------------------
@st.composite
def grids_and_cells(draw):
    rows = draw(st.integers(1, 30))
    cols = draw(st.integers(1, 30))
    seed = draw(st.integers(0, 2**32 - 1))
    density = draw(st.floats(0.0, 0.6))
    rng = np.random.default_rng(seed)
    if draw(st.booleans()):
        free = rng.random((rows, cols)) >= density
    else:  # rectangles, like furniture and walls
        free = np.ones((rows, cols), dtype=bool)
        for _ in range(int(density * 20)):
            r, c = rng.integers(0, rows), rng.integers(0, cols)
            free[r : r + rng.integers(1, 8), c : c + rng.integers(1, 8)] = False
    cells = np.argwhere(free)
    if len(cells) == 0:
        free[0, 0] = True
        cells = np.argwhere(free)
    goal = tuple(int(v) for v in cells[draw(st.integers(0, len(cells) - 1))])
    start = tuple(int(v) for v in cells[draw(st.integers(0, len(cells) - 1))])
    return free, goal, start


PROPERTY = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@PROPERTY
@given(grids_and_cells())
def test_property_field_equals_scipy(case) -> None:
    free, goal, _ = case
    # ... by the subgoal expansion itself: the Dijkstra fallback must not be needed.
    with mock.patch.object(wf._GridIndex, "dijkstra_field", side_effect=AssertionError):
        got = distance_field(free, goal, 0.05)
    assert_field_equal(got, reference_field(free, goal, 0.05))


@PROPERTY
@given(grids_and_cells())
def test_property_path_lengths_equal_scipy(case) -> None:
    free, start, _ = case
    cells = np.argwhere(np.ones(free.shape, dtype=bool))
    with mock.patch.object(wf._GridIndex, "dijkstra_field", side_effect=AssertionError):
        got = path_lengths(free, start, cells, 0.05)
    assert_field_equal(got, reference_field(free, start, 0.05)[cells[:, 0], cells[:, 1]])


@PROPERTY
@given(grids_and_cells())
def test_property_field_is_consistent(case) -> None:
    free, goal, _ = case
    dist = distance_field(free, goal)
    assert dist[goal] == 0.0
    rows, cols = free.shape
    for r, c in np.argwhere(np.isfinite(dist)):
        for dr, dc in MOVES:
            if move_allowed(free, (r, c), (r + dr, c + dc)):
                assert dist[r, c] <= dist[r + dr, c + dc] + math.hypot(dr, dc) + 1e-9


@PROPERTY
@given(grids_and_cells())
def test_property_paths(case) -> None:
    free, goal, start = case
    dist = distance_field(free, goal, 0.05)
    if not np.isfinite(dist[start]):
        with pytest.raises(NoPathFound):
            extract_path(dist, start, free=free)
        return
    path = extract_path(dist, start, free=free)
    assert_valid_path(path, free, start, goal)
    assert path_cost(path, 0.05) == pytest.approx(dist[start], rel=1e-9, abs=1e-12)
    simple = simplify_path(path, free)
    assert tuple(simple[0]) == start and tuple(simple[-1]) == goal
    for a, b in zip(simple[:-1], simple[1:], strict=True):
        assert line_of_sight(free, a, b)
