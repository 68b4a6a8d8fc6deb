"""Wavefront section: distance-field time on an office-sized grid against SciPy.

The grid is synthetic (``office_grid``): 600 × 1000 cells (rows × cols) of 5 cm,
30 m × 50 m, with rooms along two corridors joined by a third, walls 2 cells
thick with one 20-cell door per room, desks in the rooms and the rest of the
rectangle outside the building (~53 % free). Goals are random free cells, the
same for every variant; each figure is the median over them. The reference is
SciPy's Dijkstra on the same 8-connected graph (no corner cutting), built here
from scratch, and also timed on the prebuilt graph.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
from scipy.sparse import coo_array
from scipy.sparse.csgraph import dijkstra

from benchmarks import row
from mjsearch.planning import wavefront as wf

CELL_M = 0.05


def office_grid(
    rows: int = 600,
    cols: int = 1000,
    *,
    wall: int = 2,
    door: int = 20,
    corridor: int = 40,
    seed: int = 0,
) -> np.ndarray:
    """A synthetic office C-space map, ``(rows, cols)`` bool, True = free.

    Two horizontal corridors of ``corridor`` cells joined by a vertical one;
    rooms 80–170 cells wide on both sides of each corridor, separated by walls
    ``wall`` cells thick, each with one ``door``-cell door onto its corridor and
    2–5 desks; the top-left and bottom-right of the rectangle are outside.
    """
    rng = np.random.default_rng(seed)
    occ = np.ones((rows, cols), dtype=bool)
    c_top = rows // 3 - corridor // 2
    c_bot = 2 * rows // 3 - corridor // 2
    for r in (c_top, c_bot):
        occ[r : r + corridor, wall : cols - wall] = False
    vc = cols // 2 - corridor // 2
    occ[c_top : c_bot + corridor, vc : vc + corridor] = False
    middle = (c_top + corridor + c_bot) // 2
    bands = [  # (first row, end row, door side)
        (wall, c_top - wall, "below"),
        (c_top + corridor + wall, middle - wall // 2, "above"),
        (middle + wall - wall // 2, c_bot - wall, "below"),
        (c_bot + corridor + wall, rows - wall, "above"),
    ]
    for r0, r1, side in bands:
        c = wall
        while c < cols - wall - 60:
            c1 = min(c + int(rng.integers(80, 170)), cols - wall)
            between = c_top < r0 and r1 < c_bot + corridor
            if between and vc - wall < c1 and c < vc + corridor + wall:
                if c < vc - wall:
                    c1 = vc - wall  # stop at the vertical corridor
                else:
                    c = vc + corridor + wall
                    continue
            if c1 - c < 40:
                c = c1 + wall
                continue
            occ[r0:r1, c:c1] = False
            d0 = int(rng.integers(c + 5, c1 - door - 5))
            if side == "below":
                occ[r1 : r1 + wall, d0 : d0 + door] = False
            else:
                occ[r0 - wall : r0, d0 : d0 + door] = False
            for _ in range(int(rng.integers(2, 6))):
                h, w = int(rng.integers(10, 30)), int(rng.integers(20, 50))
                rr = int(rng.integers(r0 + 25, max(r0 + 26, r1 - h - 25)))
                cc = int(rng.integers(c + 5, max(c + 6, c1 - w - 5)))
                occ[rr : rr + h, cc : cc + w] = True
            c = c1 + wall
    occ[c_bot + corridor + wall :, int(0.25 * cols) :] = True
    occ[: c_top - wall, : int(0.45 * cols)] = True
    return ~occ


def _scipy_graph(free: np.ndarray):
    """The 8-connected graph of ``free`` (no corner cutting) as SciPy CSR, in m."""
    rows, cols = free.shape
    idx = np.arange(free.size).reshape(free.shape)
    pad = np.pad(free, 1)
    src, dst, wts = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        here = pad[1:-1, 1:-1]
        there = pad[1 + dr : rows + 1 + dr, 1 + dc : cols + 1 + dc]
        ok = here & there
        if dr and dc:
            ok &= pad[1 + dr : rows + 1 + dr, 1:-1] & pad[1:-1, 1 + dc : cols + 1 + dc]
        a = idx[ok]
        b = a + dr * cols + dc
        w = CELL_M * math.hypot(dr, dc)
        src += [a, b]
        dst += [b, a]
        wts += [np.full(a.size, w)] * 2
    graph = coo_array(
        (np.concatenate(wts), (np.concatenate(src), np.concatenate(dst))),
        shape=(free.size, free.size),
    )
    return graph.tocsr()


def _ms(seconds: list[float]) -> float:
    return 1e3 * statistics.median(seconds)


def run(quick: bool) -> list[dict]:
    from mjsearch.robot.model import ROBOT_RADIUS_M
    from mjsearch.world.semantics import load_world

    world = load_world("office_40")
    grid = world.grid(robot_radius=ROBOT_RADIUS_M)
    # The building's reachable floor (the grid's bounding box also holds outdoor pockets).
    office_40 = grid.reachable_from([grid.world_to_cell(world.spawns[0].x, world.spawns[0].y)])
    return _measure(office_40, "office_40", quick) + _measure(office_grid(), "synthetic", quick)[:1]


def _measure(free: np.ndarray, label: str, quick: bool) -> list[dict]:
    rng = np.random.default_rng(1)
    cells = np.argwhere(free)
    goals = [
        tuple(int(v) for v in cells[i]) for i in rng.integers(len(cells), size=5 if quick else 15)
    ]
    shape = f"{free.shape[0]}×{free.shape[1]} cells (rows×cols), {100 * free.mean():.0f} % free"

    t_index = []
    for _ in range(3):
        start = time.perf_counter()
        index = wf._GridIndex(free)
        index.prepare()
        t_index.append(time.perf_counter() - start)
    wf._INDEXES.get(free)  # warm the per-map cache used by distance_field

    t_field, t_ref, t_ref_pre, t_build, err = [], [], [], [], 0.0
    for goal in goals:
        start = time.perf_counter()
        field = wf.distance_field(free, goal, CELL_M)
        t_field.append(time.perf_counter() - start)
        start = time.perf_counter()
        graph = _scipy_graph(free)
        t_build.append(time.perf_counter() - start)
        start = time.perf_counter()
        ref = dijkstra(graph, indices=goal[0] * free.shape[1] + goal[1]).reshape(free.shape)
        t_ref_pre.append(time.perf_counter() - start)
        t_ref.append(t_build[-1] + t_ref_pre[-1])
        finite = np.isfinite(ref)
        if not np.array_equal(finite, np.isfinite(field)):
            raise AssertionError("wavefront and SciPy disagree on reachability")
        err = max(err, float(np.abs(field[finite] - ref[finite]).max()))

    t_path, t_simple, lengths, waypoints = [], [], [], []
    for goal, other in zip(goals, goals[1:] + goals[:1], strict=True):
        field = wf.distance_field(free, goal, CELL_M)
        start = time.perf_counter()
        path = wf.extract_path(field, other)
        t_path.append(time.perf_counter() - start)
        start = time.perf_counter()
        simple = wf.simplify_path(path, free)
        t_simple.append(time.perf_counter() - start)
        lengths.append(len(path))
        waypoints.append(len(simple))

    clearance = wf.ClearanceCost(radius=0.5, weight=1.0)
    wf.distance_field(free, goals[0], CELL_M, clearance)  # builds the full graph once
    t_clear = []
    for goal in goals[:3]:
        start = time.perf_counter()
        wf.distance_field(free, goal, CELL_M, clearance)
        t_clear.append(time.perf_counter() - start)

    field_ms, ref_ms, pre_ms = _ms(t_field), _ms(t_ref), _ms(t_ref_pre)
    return [
        row(
            f"distance_field, {label} grid @ 5 cm",
            field_ms,
            "ms",
            "≤ 50 ms",
            f"{shape}; {index.sub.size} subgoals, {index.sub_graph.nnz // 2} edges; "
            f"{pre_ms / field_ms:.1f}× faster than Dijkstra on the prebuilt graph, "
            f"{ref_ms / field_ms:.0f}× than from scratch; max |Δ| vs SciPy {err:.1e} m",
        ),
        row(
            f"distance_field per-map precomputation, {label}",
            _ms(t_index),
            "ms",
            None,
            "once per map (subgoals, their graph and rays), cached by map content",
        ),
        row(
            f"SciPy dijkstra from scratch (reference), {label}",
            ref_ms,
            "ms",
            None,
            f"graph build {_ms(t_build):.0f} ms + dijkstra {pre_ms:.0f} ms, same grid and goals",
        ),
        row(
            f"SciPy dijkstra on prebuilt graph (reference), {label}",
            pre_ms,
            "ms",
            None,
            "the best a per-map cached CSR graph gives",
        ),
        row(
            f"extract_path + simplify_path, {label}",
            _ms([a + b for a, b in zip(t_path, t_simple, strict=True)]),
            "ms",
            None,
            f"extract {_ms(t_path):.1f} ms + simplify {_ms(t_simple):.1f} ms; "
            f"median path {statistics.median(lengths):.0f} cells → "
            f"{statistics.median(waypoints):.0f} waypoints",
        ),
        row(
            f"distance_field with ClearanceCost, {label}",
            _ms(t_clear),
            "ms",
            None,
            "radius 0.5 m, weight 1; Dijkstra on the cached full graph and costs",
        ),
    ]
