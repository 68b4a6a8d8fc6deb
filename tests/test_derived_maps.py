"""Maps derived from the last one (laser marks) give the very numbers a rebuild gives.

A robot's own map gains a few blocked cells at a time; its move graph, clearance
weights, C-space and path fields are derived from the last map's near the change
(``planning/move_graph.py``, ``GridMap.with_obstacles``) and a path's field may be
cut short (``DistanceFieldCache``). Each is checked bit for bit against a build from
scratch, so full-physics and planar runs stay the same.
"""

from __future__ import annotations

import gc
import math
import weakref

import numpy as np
import pytest
from scipy import ndimage

from mjsearch.planning import wavefront as wf
from mjsearch.planning.grid import GridMap
from mjsearch.planning.wavefront import ClearanceCost, DistanceFieldCache, extract_path
from mjsearch.robot.route_planner import RoutePlanner, deep_cells, nearest_cell

CLEARANCE = ClearanceCost(radius=0.45, weight=1.0)
RES = 0.05


def office_like(seed: int, shape=(300, 280)) -> np.ndarray:
    """Occupied cells: walls with doors and some furniture, above the cache size."""
    rng = np.random.default_rng(seed)
    occ = np.zeros(shape, dtype=bool)
    occ[:, :2] = occ[:, -2:] = occ[:2, :] = occ[-2:, :] = True
    for r in range(60, shape[0], 80):
        occ[r : r + 2, :] = True
        for c in rng.integers(10, shape[1] - 30, size=2):
            occ[r : r + 2, c : c + 20] = False  # doors
    for _ in range(25):
        r, c = rng.integers(5, shape[0] - 10), rng.integers(5, shape[1] - 10)
        occ[r : r + rng.integers(2, 9), c : c + rng.integers(2, 9)] = True
    return occ


def close_patches(free: np.ndarray, rng, n: int) -> np.ndarray:
    """``free`` with ``n`` small patches of free cells blocked (laser marks)."""
    out = free.copy()
    cells = np.argwhere(free)
    for _ in range(n):
        r, c = cells[rng.integers(len(cells))]
        out[max(r - 3, 0) : r + rng.integers(1, 5), max(c - 2, 0) : c + rng.integers(1, 5)] = False
    return out


def prepared_office(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """An office's C-space, prepared as a run's prior map, and its free cells."""
    free = GridMap((0.0, 0.0), RES, office_like(seed), 0.2).free.copy()
    wf.start_session([free])
    return free, np.argwhere(free)


def two_cells(cells: np.ndarray, rng) -> tuple[tuple[int, int], tuple[int, int]]:
    """Two random cells of ``cells`` (a goal and a start)."""
    return tuple(tuple(int(v) for v in cells[rng.integers(len(cells))]) for _ in range(2))


def goals_on(free: np.ndarray, rng, n: int) -> list[int]:
    cells = np.argwhere(free)
    picks = cells[rng.integers(len(cells), size=n)]
    return [(int(r) + 1) * (free.shape[1] + 2) + int(c) + 1 for r, c in picks]


@pytest.mark.parametrize("seed", [0, 1])
def test_a_derived_move_graph_gives_the_fields_of_a_fresh_one(seed) -> None:
    rng = np.random.default_rng(seed)
    free = GridMap((0.0, 0.0), RES, office_like(seed), 0.2).free.copy()
    wf.start_session([free])
    base = wf._INDEXES.get(free)
    base.clearance_weights(CLEARANCE, RES)
    current = free
    derived_any = False
    earlier = []  # (map, index) of the chain so far
    for step in range(4):  # a chain: each map derived from the one before
        current = close_patches(current, rng, 1 if step % 2 else 3)
        derived = wf._INDEXES.get(current)
        derived_any |= derived._base_full is not None
        earlier.append((current, derived))
        fresh = wf._GridIndex(current)
        weights = derived.clearance_weights(CLEARANCE, RES)
        fresh_weights = fresh.clearance_weights(CLEARANCE, RES)
        assert derived._full.nodes.size > fresh._full.nodes.size  # the base's nodes, kept
        for fg in goals_on(current, rng, 2):
            np.testing.assert_array_equal(
                derived.dijkstra_field(fg, weights), fresh.dijkstra_field(fg, fresh_weights)
            )
            np.testing.assert_array_equal(derived.dijkstra_field(fg), fresh.dijkstra_field(fg))
            np.testing.assert_array_equal(
                derived.dijkstra_field(fg, weights, 80.0),
                fresh.dijkstra_field(fg, fresh_weights, 80.0),
            )
    assert derived_any
    # The pinned prior kept its graph; each later map handed its arrays to the next and
    # builds them again, the same, when planned on once more.
    assert base._full is not None and not base._full.spent
    assert all(index._full is None for _, index in earlier[:-1])
    for older, index in earlier[:-1]:
        fresh = wf._GridIndex(older)
        for fg in goals_on(older, rng, 1):
            np.testing.assert_array_equal(
                index.dijkstra_field(fg, index.clearance_weights(CLEARANCE, RES)),
                fresh.dijkstra_field(fg, fresh.clearance_weights(CLEARANCE, RES)),
            )


def test_a_base_taken_over_by_one_map_is_not_derived_from_again() -> None:
    rng = np.random.default_rng(3)
    free = GridMap((0.0, 0.0), RES, office_like(3), 0.2).free.copy()
    wf.start_session([free])
    first = close_patches(free, rng, 2)
    base = wf._INDEXES.get(first)  # not pinned: it may hand its arrays over
    base.clearance_weights(CLEARANCE, RES)
    a, b = close_patches(first, rng, 1), close_patches(first, rng, 1)
    index_a, index_b = wf._INDEXES.get(a), wf._INDEXES.get(b)  # both adopt the base
    assert index_a._base_full is index_b._base_full is not None
    index_a.clearance_weights(CLEARANCE, RES)  # a takes the base's arrays over
    assert index_a._took_over and index_b._base_full.spent
    weights = index_b.clearance_weights(CLEARANCE, RES)  # b builds its own
    assert not index_b._took_over
    fresh = wf._GridIndex(b)
    for fg in goals_on(b, rng, 2):
        np.testing.assert_array_equal(
            index_b.dijkstra_field(fg, weights),
            fresh.dijkstra_field(fg, fresh.clearance_weights(CLEARANCE, RES)),
        )


def test_an_index_adopts_only_a_map_that_holds_all_its_free_cells() -> None:
    free = GridMap((0.0, 0.0), RES, office_like(2), 0.2).free.copy()
    wf.start_session([free])
    base = wf._INDEXES.get(free)
    base._full_graph()
    more = close_patches(free, np.random.default_rng(0), 1)
    r, c = np.argwhere(~free[1:-1, 1:-1])[0] + 1
    more[r, c] = True  # a cell the base lacks: the base cannot be its parent
    index = wf._INDEXES.get(more)
    assert index._base_full is None
    fewer = close_patches(free, np.random.default_rng(1), 2)
    assert wf._INDEXES.get(fewer)._base_full is base._full


def test_a_derived_grid_map_has_the_c_space_of_a_fresh_one() -> None:
    rng = np.random.default_rng(4)
    grid = GridMap((1.0, -2.0), RES, office_like(3), 0.21)
    assert grid.blocked.any()  # the first map's C-space, at hand
    for _ in range(12):
        extra = np.zeros(grid.shape, dtype=bool)
        for _ in range(rng.integers(1, 4)):
            r, c = rng.integers(0, grid.shape[0]), rng.integers(0, grid.shape[1])
            extra[r : r + rng.integers(1, 8), c : c + rng.integers(1, 8)] = True
        derived = grid.with_obstacles(extra)
        assert "blocked" in derived.__dict__  # derived, not rebuilt
        fresh = GridMap(grid.origin, RES, grid.occupied | extra, grid.inflation_radius)
        np.testing.assert_array_equal(derived.blocked, fresh.blocked)
        np.testing.assert_array_equal(derived.free, fresh.free)
        np.testing.assert_array_equal(derived.clearance, fresh.clearance)
        grid = derived


def test_a_cut_path_field_gives_the_path_of_the_whole_field() -> None:
    rng = np.random.default_rng(5)
    free, cells = prepared_office(5)
    cut_seen = 0
    for _ in range(12):
        goal, start = two_cells(cells, rng)
        whole = wf.distance_field(free, goal, RES, CLEARANCE)
        if not math.isfinite(whole[start]):
            continue
        cache = DistanceFieldCache(max_fields=4)
        field = cache.get(free, goal, RES, CLEARANCE, start=start)
        cut_seen += int(np.isinf(field).sum() > np.isinf(whole).sum())
        np.testing.assert_array_equal(extract_path(field, start), extract_path(whole, start))
        finite = np.isfinite(field)
        np.testing.assert_array_equal(field[finite], whole[finite])  # exact up to the cut
        # A start beyond the cut gets a field that holds it (the kept one is replaced).
        beyond = np.argwhere(np.isinf(field) & np.isfinite(whole))
        if len(beyond):
            far = tuple(int(v) for v in beyond[len(beyond) // 2])
            again = cache.get(free, goal, RES, CLEARANCE, start=far)
            assert again is not field and math.isfinite(again[far])
            np.testing.assert_array_equal(extract_path(again, far), extract_path(whole, far))
        # Without a start, the whole field.
        np.testing.assert_array_equal(cache.get(free, goal, RES, CLEARANCE), whole)
    assert cut_seen >= 3  # most near goals are cut


def test_deep_cells_answer_as_a_transform_of_the_whole_map() -> None:
    rng = np.random.default_rng(6)
    free = ~GridMap((0.0, 0.0), RES, office_like(6), 0.2).blocked
    whole = ndimage.distance_transform_edt(free) * RES > 0.1
    h, w = free.shape
    for _ in range(200):
        r0, c0 = int(rng.integers(0, h - 1)), int(rng.integers(0, w - 1))
        r1, c1 = int(rng.integers(r0 + 1, h + 1)), int(rng.integers(c0 + 1, w + 1))
        box = (r0, min(r0 + (r1 - r0) % 60 + 1, h), c0, min(c0 + (c1 - c0) % 60 + 1, w))
        np.testing.assert_array_equal(
            deep_cells(free, box, 0.1, RES), whole[box[0] : box[1], box[2] : box[3]]
        )
    open_floor = np.ones((40, 30), dtype=bool)  # nothing blocked: as the transform has it
    np.testing.assert_array_equal(
        deep_cells(open_floor, (3, 9, 4, 12), 0.1, RES),
        (ndimage.distance_transform_edt(open_floor) * RES > 0.1)[3:9, 4:12],
    )


def test_a_dropped_index_is_freed_without_the_garbage_collector() -> None:
    free = GridMap((0.0, 0.0), RES, office_like(7), 0.2).free.copy()
    index = wf._GridIndex(free)
    index.field((150, 140))  # the subgoal machinery
    index.clearance_weights(CLEARANCE, RES)  # the move graph and its weights
    gone = weakref.ref(index)
    gc.disable()
    try:
        del index
        assert gone() is None  # no cycle holds it (or its hundreds of MB in a large world)
    finally:
        gc.enable()


def test_clearance_in_a_window_is_the_map_clearance_up_to_its_reach() -> None:
    rng = np.random.default_rng(8)
    occupied = office_like(8)
    h, w = occupied.shape
    whole = GridMap((0.0, 0.0), RES, occupied, 0.2).clearance
    for _ in range(200):
        r0, c0 = int(rng.integers(0, h)), int(rng.integers(0, w))
        rows = slice(r0, min(r0 + int(rng.integers(1, 40)), h))
        cols = slice(c0, min(c0 + int(rng.integers(1, 40)), w))
        reach = float(rng.uniform(0.05, 1.5))
        local = GridMap((0.0, 0.0), RES, occupied, 0.2).clearance_in(rows, cols, reach)
        exact = whole[rows, cols] <= reach
        np.testing.assert_array_equal(local[exact], whole[rows, cols][exact])
        assert (local[~exact] > reach).all()


def test_stand_spots_and_room_to_turn_as_with_the_whole_clearance() -> None:
    base = GridMap((0.0, 0.0), RES, office_like(9), 0.2)
    assert base.blocked.any()
    planner = RoutePlanner(RES)
    need, search = planner.config.stand_clearance_m, planner.config.stand_search_m
    rng = np.random.default_rng(9)
    derived = 0
    for _ in range(150):
        x, y = rng.uniform(0.0, base.extent[2]), rng.uniform(0.0, base.extent[3])
        r, c = base.world_to_cell(x, y)
        extra = np.zeros(base.shape, dtype=bool)  # a laser mark near the spot
        extra[max(r - 8, 0) : r - 4, max(c - 3, 0) : c + 3] = True
        own = base.with_obstacles(extra)  # as a robot's map: derived from the last
        grid = GridMap(base.origin, RES, base.occupied | extra, base.inflation_radius)
        roomy = grid.free & (grid.clearance >= need)  # the whole map's answer
        assert planner.roomy(own, x, y) == bool(grid.clearance[r, c] >= need)
        best = nearest_cell(grid, x, y, search, roomy)
        if roomy[r, c]:
            expected = (x, y)
        elif best is None:
            best = nearest_cell(grid, x, y, search, grid.free, grid.clearance)
            expected = (x, y) if best is None else grid.cell_to_world(*best)
        else:
            expected = grid.cell_to_world(*best)
        assert planner.stand_spot(own, x, y) == expected
        if (extra & ~base.occupied).any():  # derived: no transform of the whole map
            assert "clearance" not in own.__dict__
            derived += 1
    assert derived > 100


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_small_map_plans_on_a_graph_of_all_its_cells_with_the_same_numbers(seed) -> None:
    rng = np.random.default_rng(seed)
    occ = office_like(seed, shape=(150, 170))  # below the cache size: planned on once
    free = GridMap((0.0, 0.0), RES, occ, 0.2).free.copy()
    assert free.size < wf._CACHE_MIN_CELLS
    index = wf._GridIndex(free)
    assert index.transient
    weights = index.clearance_weights(CLEARANCE, RES)  # the free cells' move graph
    for fg in goals_on(free, rng, 3):
        goal = divmod(fg, index.Wp)
        goal = (goal[0] - 1, goal[1] - 1)
        for limit in (None, 2.0):
            cells = math.inf if limit is None else limit / RES
            expected = index.dijkstra_field(fg, weights, cells)[1:-1, 1:-1] * RES
            np.testing.assert_array_equal(
                wf._field(wf._GridIndex(free), goal, RES, CLEARANCE, limit), expected
            )
            assert np.isfinite(expected).sum() > 1
    # A goal on the edge: the moves off the grid lead nowhere.
    free = np.ones((40, 50), dtype=bool)
    index = wf._GridIndex(free)
    expected = index.dijkstra_field(index.Wp + 1, index.clearance_weights(CLEARANCE, RES))
    np.testing.assert_array_equal(
        wf._field(wf._GridIndex(free), (0, 0), RES, CLEARANCE), expected[1:-1, 1:-1] * RES
    )


def test_length_hints_cut_a_path_field_shorter_and_give_the_same_path() -> None:
    rng = np.random.default_rng(6)
    free, cells = prepared_office(6)
    shorter = 0
    for _ in range(10):
        goal, start = two_cells(cells, rng)
        lengths = wf.distance_field(free, goal, RES)  # path lengths, no clearance cost
        if not math.isfinite(lengths[start]):
            continue
        whole = wf.distance_field(free, goal, RES, CLEARANCE)
        plain = DistanceFieldCache(max_fields=4).get(free, goal, RES, CLEARANCE, start=start)
        hinted = DistanceFieldCache(max_fields=4, length_hints={goal: lengths})
        field = hinted.get(free, goal, RES, CLEARANCE, start=start)
        np.testing.assert_array_equal(extract_path(field, start), extract_path(whole, start))
        finite = np.isfinite(field)
        np.testing.assert_array_equal(field[finite], whole[finite])
        shorter += int(finite.sum() < np.isfinite(plain).sum())
        # A hint far too short: the first cut misses the start, the whole field follows.
        wrong = DistanceFieldCache(max_fields=4, length_hints={goal: lengths * 0.1})
        field = wrong.get(free, goal, RES, CLEARANCE, start=start)
        np.testing.assert_array_equal(extract_path(field, start), extract_path(whole, start))
    assert shorter >= 3


def test_a_goal_next_to_a_hinted_one_is_cut_by_that_hint() -> None:
    """A goal a few cells off a hinted one (an entry moved to a stand spot) takes its
    hint, plus the octile gap between them; a goal farther off takes none."""
    rng = np.random.default_rng(9)
    free, cells = prepared_office(9)
    goal, start = two_cells(cells, rng)
    lengths = wf.distance_field(free, goal, RES)
    cache = DistanceFieldCache(max_fields=4, length_hints={goal: lengths})
    beside = (goal[0] + 2, goal[1] + 1)
    cut = cache._first_cut(free.shape, beside, start, RES, CLEARANCE)
    gap = wf._octile(goal, beside) * RES
    assert cut == pytest.approx(cache.HINT_REACH * (lengths[start] + gap))
    far = (goal[0] + cache.HINT_NEAR_CELLS + 1, goal[1])
    octile = wf._octile(start, far) * RES * (1.0 + CLEARANCE.weight)
    assert cache._first_cut(free.shape, far, start, RES, CLEARANCE) == pytest.approx(octile)


def test_fields_to_hinted_goals_on_the_lasting_map_are_kept_whole_there() -> None:
    rng = np.random.default_rng(8)
    free, cells = prepared_office(8)
    goal, start = two_cells(cells, rng)
    hints = {goal: wf.distance_field(free, goal, RES)}
    lasting = DistanceFieldCache(max_fields=2)
    run_1 = DistanceFieldCache(max_fields=4, length_hints=hints, lasting=lasting, lasting_map=free)
    field = run_1.get(free, goal, RES, CLEARANCE, start=start)
    np.testing.assert_array_equal(field, wf.distance_field(free, goal, RES, CLEARANCE))  # whole
    assert len(lasting) == 1 and len(run_1) == 0
    run_2 = DistanceFieldCache(max_fields=4, length_hints=hints, lasting=lasting, lasting_map=free)
    assert run_2.get(free, goal, RES, CLEARANCE, start=start) is field and lasting.hits == 1
    # Another map (a robot's, with marks) is searched toward the start from the
    # lasting field, and that field is not kept; without a start it is kept whole in
    # the run's own cache.
    marked = close_patches(free, rng, 2)
    assert marked[goal] and marked[start] and not np.array_equal(marked, free)
    run_2.get(marked, goal, RES, CLEARANCE, start=start)
    assert run_2.searched_toward == 1 and len(run_2) == 0 and len(lasting) == 1
    run_2.get(marked, goal, RES, CLEARANCE)
    assert len(run_2) == 1 and len(lasting) == 1


def _read_cells(path: np.ndarray, shape) -> np.ndarray:
    """The cells a path's extraction reads: the path and its eight neighbours."""
    read = np.zeros(shape, dtype=bool)
    read[path[:, 0], path[:, 1]] = True
    return ndimage.binary_dilation(read, np.ones((3, 3), dtype=bool))


@pytest.mark.parametrize("seed", range(4))
def test_a_field_searched_toward_the_start_gives_the_whole_fields_path(seed) -> None:
    """On a robot's map (the prior's free cells less some marks), the field to a hinted
    goal searched toward the start only, from the prior map's whole field, gives the
    path the whole field gives; on the cells the path reads, below the start's cost,
    it holds the whole field's numbers, and it searched far fewer cells. Where the
    marks raise the start's cost past the slack, the cut field is computed instead,
    with the same path."""
    rng = np.random.default_rng(20 + seed)
    free, cells = prepared_office(seed)
    goals = [two_cells(cells, rng)[0] for _ in range(3)]
    hints = {g: wf.distance_field(free, g, RES) for g in goals}
    lasting = DistanceFieldCache(max_fields=4)
    marked = close_patches(free, rng, 6)
    toward = fell_back = 0
    for _ in range(12):
        goal = goals[int(rng.integers(len(goals)))]
        start = two_cells(cells, rng)[1]
        if not (marked[goal] and marked[start]):
            continue
        run = DistanceFieldCache(
            max_fields=4, length_hints=hints, lasting=lasting, lasting_map=free
        )
        whole = wf.distance_field(marked, goal, RES, CLEARANCE)
        if not np.isfinite(whole[start]):
            continue
        field = run.get(marked, goal, RES, CLEARANCE, start=start)
        path = extract_path(field, start)
        np.testing.assert_array_equal(path, extract_path(whole, start))
        if run.searched_toward:
            toward += 1
            # What the path reads below the start's cost is the whole field's.
            below = _read_cells(path, free.shape) & (whole <= whole[start])
            np.testing.assert_array_equal(field[below], whole[below])
            assert (field[np.isfinite(field)] >= whole[np.isfinite(field)]).all()
            assert np.isfinite(field).sum() < 0.8 * np.isfinite(whole).sum()
        else:
            fell_back += 1
            assert len(run) == 1  # the cut field, kept
    assert toward >= 3


def test_a_detour_past_the_slack_falls_back_to_the_cut_field() -> None:
    """A mark that closes the only door on the way: the start's cost on the marked map
    is far above the prior's, the search toward the start gives up, and the cut field
    (then the whole) gives the path."""
    occ = np.zeros((200, 200), dtype=bool)
    occ[:, :2] = occ[:, -2:] = occ[:2, :] = occ[-2:, :] = True
    occ[98:102, :] = True
    occ[98:102, 20:40] = False  # the near door
    occ[98:102, 170:190] = False  # the far door
    free = GridMap((0.0, 0.0), RES, occ, 0.2).free.copy()
    wf.start_session([free])
    goal, start = (30, 30), (170, 30)
    hints = {goal: wf.distance_field(free, goal, RES)}
    lasting = DistanceFieldCache(max_fields=2)
    marked = free.copy()
    marked[95:105, 15:45] = False  # the near door closed
    run = DistanceFieldCache(max_fields=4, length_hints=hints, lasting=lasting, lasting_map=free)
    field = run.get(marked, goal, RES, CLEARANCE, start=start)
    assert run.searched_toward == 0 and len(run) == 1
    whole = wf.distance_field(marked, goal, RES, CLEARANCE)
    assert whole[start] > 2 * lasting.get(free, goal, RES, CLEARANCE)[start]
    np.testing.assert_array_equal(extract_path(field, start), extract_path(whole, start))


def test_the_search_toward_a_start_is_exact_within_its_reach() -> None:
    """``dijkstra_toward``: the whole field's numbers wherever ``d + h`` is within the
    limit, no lower elsewhere, ``inf`` off the cells searched; the map's costs are left
    as they were (the moves are cut in a copy)."""
    rng = np.random.default_rng(5)
    free, cells = prepared_office(5)
    index = wf._INDEXES.get(free)
    costs = index.clearance_weights(CLEARANCE, RES).copy()
    for _ in range(6):
        goal, start = two_cells(cells, rng)
        metres = wf.distance_field(free, goal, RES, CLEARANCE)
        whole = index.dijkstra_field(
            (goal[0] + 1) * index.Wp + goal[1] + 1, index.clearance_weights(CLEARANCE, RES)
        )[1:-1, 1:-1]  # cells, as the search gives them
        np.testing.assert_array_equal(whole * RES, metres)
        if not np.isfinite(whole[start]):
            continue
        limit = whole[start] * 1.1 + 6.0
        fg = (goal[0] + 1) * index.Wp + goal[1] + 1
        sf = (start[0] + 1) * index.Wp + start[1] + 1
        lower = (metres / RES * 0.9).astype(np.float32)
        got = index.dijkstra_toward(fg, sf, CLEARANCE, RES, limit, lower)[1:-1, 1:-1]
        rr, cc = np.indices(free.shape)
        dr, dc = np.abs(rr - start[0]), np.abs(cc - start[1])
        h = (np.maximum(dr, dc) + (math.sqrt(2) - 1) * np.minimum(dr, dc)) * (1 - 1e-6)
        exact = whole + h <= limit
        np.testing.assert_array_equal(got[exact], whole[exact])
        searched = np.isfinite(got)
        assert (got[searched] >= whole[searched]).all()
        assert not searched[lower + h > limit * (1 + 1e-5) + 1e-2].any()
        assert searched.sum() < np.isfinite(whole).sum()
    np.testing.assert_array_equal(index.clearance_weights(CLEARANCE, RES), costs)


def _same_subgoal_tables(whole: wf._GridIndex, derived: wf._GridIndex) -> None:
    for index in (whole, derived):  # a whole field's layout waits for the first field
        index._whole_field_layout()
    a, b = whole.subgoals, derived.subgoals
    np.testing.assert_array_equal(a.mask, b.mask)
    np.testing.assert_array_equal(a.sub_id, b.sub_id)
    for e in a.next_sg:
        np.testing.assert_array_equal(a.next_sg[e], b.next_sg[e])
    for name in ("indptr", "indices"):
        np.testing.assert_array_equal(getattr(a.graph, name), getattr(b.graph, name))
    np.testing.assert_array_equal(a.graph.data.view(np.int64), b.graph.data.view(np.int64))
    assert a.max_dist == b.max_dist
    rays = []  # as sets: their order differs, and nothing reads it
    for g in (a, b):
        cols = (g.ray_cells.tolist(), g.sub[g.ray_owner].tolist(), g.ray_len.tolist())
        rays.append(sorted(zip(*cols, strict=True)))
    assert rays[0] == rays[1]
    for axis in (0, 1):
        for k in (0, 1):
            np.testing.assert_array_equal(
                whole.scan.offsets[axis][k].view(np.int64),
                derived.scan.offsets[axis][k].view(np.int64),
            )
    assert whole.scan.tol == derived.scan.tol
    np.testing.assert_array_equal(whole.labels, derived.labels)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_subgoal_tables_derived_from_the_last_maps_are_those_of_a_rebuild(seed) -> None:
    """A chain of maps, each with a few more closed patches (a robot's marks), some far
    apart: each map's subgoals, their graph and rays, next-subgoal tables and scan
    layout, derived from the last map's, equal a build from scratch, and so do the
    exact fields (bit for bit)."""
    rng = np.random.default_rng(seed)
    free = GridMap((0.0, 0.0), RES, office_like(seed), 0.2).free.copy()
    last = wf._GridIndex(free)
    last.prepare()
    last._whole_field_layout()  # so that the first derived map derives its layout too
    derived_count = 0
    for step in range(6):
        free = close_patches(free, rng, 1 if step % 3 else 2)
        whole, derived = wf._GridIndex(free), wf._GridIndex(free)
        whole.prepare()
        derived.prepare(last)
        derived_count += derived.subgoals.changed is not None
        _same_subgoal_tables(whole, derived)
        for g in goals_on(free, rng, 3):
            goal = divmod(g, free.shape[1] + 2)
            goal = (goal[0] - 1, goal[1] - 1)
            np.testing.assert_array_equal(
                whole.field(goal).view(np.int64), derived.field(goal).view(np.int64)
            )
        last = derived
    assert derived_count >= 4  # most were derived, not built whole


def test_subgoal_tables_are_built_whole_when_a_map_is_not_a_closing_of_the_base() -> None:
    free = GridMap((0.0, 0.0), RES, office_like(3), 0.2).free.copy()
    base = wf._GridIndex(free)
    base.prepare()
    opened = free.copy()
    opened[100:104, 100:104] = True  # free here, not in the base
    other = wf._GridIndex(opened)
    other.prepare(base)
    assert other.subgoals.changed is None
    spread = free.copy()
    spread[5:8, 5:8] = spread[-8:-5, -8:-5] = False  # far apart: most rows and columns
    index = wf._GridIndex(spread)
    index.prepare(base)
    assert index.subgoals.changed is None
    whole = wf._GridIndex(spread)
    whole.prepare()
    _same_subgoal_tables(whole, index)
    assert wf._INDEXES.prepared_base(wf._GridIndex(spread)) is None  # none held
