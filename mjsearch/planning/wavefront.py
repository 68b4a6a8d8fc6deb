"""Wavefront distance fields on an 8-connected grid, path extraction and simplification.

The pure core behind the planner adapter: it works on arrays only (numpy, SciPy).

Conventions:

- A cell is ``(row, col)`` and arrays are indexed ``grid[row, col]`` (see
  ``mjsearch.planning.grid`` for how rows and columns map to world ``y`` and ``x``).
- ``free`` is a 2-D bool array, True where the robot may be: the C-space
  (inflated) map, ``GridMap.free``. Everything outside the array is blocked.
- Moves are 8-connected: a straight move costs ``cell_size``, a diagonal one
  ``√2 · cell_size``. **A diagonal move is allowed only when both cells it passes
  orthogonally are free** (no corner cutting), so a move never touches a blocked
  cell, not even at a corner. Distances are in the unit of ``cell_size`` (metres
  when it is the map resolution).

Algorithm (``clearance=None``): the field is the exact 8-connected shortest-path
distance, computed without a priority queue over all cells, after the subgoal
graphs of Uras, Koenig & Hernández, "Subgoal Graphs for Optimal Pathfinding in
Eight-Neighbor Grids", ICAPS 2013:

1. Per map (cached, see ``distance_field``): *subgoals* are the free cells at a
   convex obstacle corner (a diagonal neighbour blocked, both cells beside that
   diagonal free). They are joined by an edge of octile length when a
   *diagonal-first* path (all diagonal moves, then all straight moves of one
   direction) between them is free and passes no other subgoal. Edges are found
   by casting the four diagonal rays of each subgoal and looking up the first
   subgoal along the straight runs that leave each ray cell. A map with a few more
   blocked cells than a prepared one (a robot's map after laser marks) derives all
   this from it: only the subgoals whose rays meet the change cast theirs again
   (``_SubgoalGraph._derive``; the same tables as a build from scratch).
2. Per goal: the goal joins the graph the same way and SciPy's Dijkstra on that
   small graph (hundreds to a few thousand nodes) gives every subgoal's exact
   distance (shortest grid paths turn only at subgoals, op. cit.).
3. Expansion: every reachable cell lies at the end of a free diagonal-first path
   from the goal or a subgoal along which its distance is exact (if the
   diagonal-first path is blocked, the lexicographically lowest free path turns
   at a subgoal in between). So diagonal rays from those seeds, followed by
   min-plus scans along rows and columns (segmented ``np.minimum.accumulate``,
   one pass per direction over the whole grid), give the field.
4. Certificate: the field is checked to satisfy ``|d(a) − d(b)| ≤ step`` for every
   allowed move. Every value is the length of a real path (an upper bound) and
   the goal is 0, so a field that passes is exact (to floating-point rounding,
   ~1e-9 cells). A field that fails (never observed) is recomputed by Dijkstra
   over the whole grid graph, which is also what the clearance cost uses.

Path lengths from one cell to a few others (``path_lengths``: a robot's travel to the
region entries) take steps 1–2 and, per cell, the least seeded value along its own row
and column run plus the straight distance, instead of step 3's scans of the whole
grid. Step 4 needs the whole field, so these values have no certificate; they rest on
step 3's claim, which every certified field so far has borne out, and the property
tests check them against Dijkstra.

On a 600 × 1000-cell office grid (5 cm cells) this takes ~15 ms per goal, against
~68 ms for SciPy's Dijkstra on a prebuilt graph and ~105 ms from scratch, plus
~120 ms once per map (``scripts/benchmarks/wavefront.py``); on office_40
(772 × 550) ~11 ms against ~51 ms.
"""

from __future__ import annotations

import hashlib
import math
import threading
import weakref
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_array
from scipy.sparse.csgraph import connected_components, dijkstra

from mjsearch.planning.move_graph import ClearanceWeights, MoveGraph, cell_cost_graph

__all__ = [
    "ClearanceCost",
    "DistanceFieldCache",
    "GoalOccupied",
    "NoPathFound",
    "OutsideMap",
    "PlanningError",
    "StartOccupied",
    "distance_field",
    "extract_path",
    "line_of_sight",
    "path_lengths",
    "plan_path",
    "simplify_path",
]

SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]

# Maps with fewer cells than this are not kept in the per-map cache: their
# precomputation is cheap, and many small windows must not evict a whole world.
_CACHE_MIN_CELLS = 65_536
_PINNED_MAPS = 2  # prior maps whose precomputation start_session keeps between runs
# Above this many subgoals the subgoal graph stops paying off; plain Dijkstra.
_MAX_SUBGOALS = 20_000


# -- errors --------------------------------------------------------------------
class PlanningError(ValueError):
    """A planning query that has no answer. ``cell`` is the offending ``(row, col)``
    and ``hint`` says how to fix it."""

    def __init__(self, message: str, cell: Cell, hint: str) -> None:
        super().__init__(f"{message}: {hint}")
        self.cell = cell
        self.hint = hint


class StartOccupied(PlanningError):
    """The start cell is not free."""


class GoalOccupied(PlanningError):
    """The goal cell is not free."""


class OutsideMap(PlanningError):
    """A start or goal cell lies outside the grid."""


class NoPathFound(PlanningError):
    """The start cannot reach the goal."""


def _cell(value: Sequence[int] | np.ndarray, shape: tuple[int, int], what: str) -> Cell:
    """``value`` as an in-map ``(row, col)``; raises ``OutsideMap``."""
    arr = np.asarray(value)
    if arr.shape != (2,) or not np.issubdtype(arr.dtype, np.integer):
        if arr.shape == (2,) and np.all(np.mod(arr, 1) == 0):
            arr = arr.astype(np.int64)
        else:
            raise TypeError(f"{what} must be an integer (row, col) cell, got {value!r}")
    cell = (int(arr[0]), int(arr[1]))
    if not (0 <= cell[0] < shape[0] and 0 <= cell[1] < shape[1]):
        raise OutsideMap(
            f"{what} cell {cell} is outside the {shape[0]} x {shape[1]} grid",
            cell,
            "cells are (row, col) with 0 <= row < rows and 0 <= col < cols; "
            "convert world points with GridMap.world_to_cell and check GridMap.contains",
        )
    return cell


def _free_array(free: np.ndarray) -> np.ndarray:
    arr = np.asarray(free)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"free must be a non-empty 2-D array, got shape {arr.shape}")
    return arr if arr.dtype == np.bool_ else arr.astype(bool)


# -- clearance cost ------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class ClearanceCost:
    """Extra cost near obstacles that keeps paths off walls (like the distance
    penalty of Player's wavefront planner).

    A free cell whose centre is ``c`` metres from the nearest non-free cell centre
    (``scipy.ndimage.distance_transform_edt`` of ``free``, the map edge counting as
    blocked) has the penalty ``p = weight · max(0, 1 − c / radius)``: metres of
    extra cost per metre travelled. A move from ``a`` to ``b`` of length ``ℓ`` (m)
    costs ``ℓ · (1 + (p_a + p_b) / 2)``, so the field is then a cost in metres.

    Attributes:
        radius: clearance beyond which there is no penalty, m (> 0).
        weight: penalty next to an obstacle, extra m per m travelled (≥ 0).
    """

    radius: float
    weight: float = 1.0

    def __post_init__(self) -> None:
        if not (self.radius > 0 and math.isfinite(self.radius)):
            raise ValueError(f"ClearanceCost.radius must be a finite > 0 m, got {self.radius}")
        if not (self.weight >= 0 and math.isfinite(self.weight)):
            raise ValueError(f"ClearanceCost.weight must be finite and >= 0, got {self.weight}")

    def penalty(self, free: np.ndarray, cell_size: float) -> np.ndarray:
        """Per-cell penalty ``p`` (extra m per m) for ``free`` with cells of ``cell_size`` m."""
        free = _free_array(free)
        clearance_m = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] * cell_size
        return self.penalty_of(clearance_m)

    def penalty_of(self, clearance_m: np.ndarray) -> np.ndarray:
        """The penalty ``p`` (extra m per m) of cells ``clearance_m`` metres from the
        nearest non-free cell centre."""
        return self.weight * np.clip(1.0 - clearance_m / self.radius, 0.0, None)


# -- per-map precomputation ----------------------------------------------------
class _PaddedGrid:
    """One ``free`` array as a flat, zero-padded copy and its allowed moves.

    The copy has one blocked cell around the grid, plus a blocked tail, so a move
    is an index offset: ``±1`` (col), ``±Wp`` (row), ``±(Wp + 1)`` and ``±(Wp − 1)``
    (diagonals). Lengths are in cells.
    """

    def __init__(self, free: np.ndarray) -> None:
        H, W = free.shape
        Hp, Wp = H + 2, W + 2
        self.Hp, self.Wp, self.N = Hp, Wp, Hp * Wp
        nb = self.N + Wp + 2
        fp = np.zeros(nb, dtype=bool)
        fp[: self.N] = np.pad(free, 1).ravel()
        self.fp = fp
        self.free2 = fp[: self.N].reshape(Hp, Wp)
        # allowed[s][f]: the move between f - s and f is allowed (both ways).
        self.strides = (1, Wp, Wp + 1, Wp - 1)
        self.lengths = (1.0, 1.0, SQRT2, SQRT2)
        self.allowed = {s: fp & _shift(fp, s) for s in self.strides}
        self.allowed[Wp + 1] &= _shift(fp, 1) & _shift(fp, Wp)
        self.allowed[Wp - 1] &= _shift(fp, -1) & _shift(fp, Wp)

    def diagonals(self) -> list[tuple[int, tuple[int, int]]]:
        """The four diagonal directions: (flat step, matching straight steps)."""
        Wp = self.Wp
        return [
            (Wp + 1, (Wp, 1)),
            (-(Wp + 1), (-Wp, -1)),
            (Wp - 1, (Wp, -1)),
            (-(Wp - 1), (-Wp, 1)),
        ]

    def step_ok(self, cells: np.ndarray, step: int) -> np.ndarray:
        """Whether the move ``cells → cells + step`` is allowed (``cells`` in range)."""
        s = abs(step)
        return self.allowed[s][cells + step if step > 0 else cells]

    def moves(self) -> list[tuple[int, float]]:
        """The eight moves as (flat step, length in cells)."""
        moves = list(zip(self.strides, self.lengths, strict=True))
        return moves + [(-step, ln) for step, ln in moves]

    def flat(self, cell: Sequence[int]) -> int:
        """The flat padded index of the grid cell ``(row, col)``."""
        return (int(cell[0]) + 1) * self.Wp + int(cell[1]) + 1


class _SubgoalGraph:
    """The subgoals of one grid, the graph of octile edges between them and their
    diagonal rays (steps 1 and 2 of the module docstring); lengths in cells.

    ``usable`` is False when there are more than ``_MAX_SUBGOALS`` subgoals; then
    only ``mask`` and ``sub`` are built.
    """

    def __init__(self, grid: _PaddedGrid, base: _SubgoalGraph | None = None) -> None:
        # A proxy: the grid (an index) owns its subgoals, and a plain reference back
        # would make a cycle that only the garbage collector frees.
        self.grid = weakref.proxy(grid)
        # The rows and columns in which this map differs from the one it was derived
        # from (None: built whole).
        self.changed: tuple[slice, slice] | None = None
        if base is not None and self._derive(base):
            return
        self.mask = np.zeros_like(grid.fp)
        self.mask[: grid.N] = _subgoal_mask(grid.free2).ravel()
        self.sub = np.flatnonzero(self.mask)
        self.usable = self.sub.size <= _MAX_SUBGOALS
        if not self.usable:
            return
        self._number_subgoals()
        self.next_sg = {}
        for e in (1, -1, grid.Wp, -grid.Wp):
            self.next_sg[e] = np.full(grid.fp.size, -1, dtype=np.int32)
            self.next_sg[e][: grid.N] = self._next_subgoal(e).ravel()
        src, dst, wts = self._cast_rays(self.sub)
        self._keep_found(self.sub, src, dst, wts)
        self.graph = self._graph(self._found_ids())
        self.max_dist = self._max_dist()

    def _number_subgoals(self) -> None:
        self.sub_id = np.full(self.grid.fp.size, -1, dtype=np.int64)
        self.sub_id[self.sub] = np.arange(self.sub.size)

    def _keep_found(self, origins: np.ndarray, src: list, dst: list, wts: list) -> None:
        """Keep the edges found from ``origins`` (``src``: indices into them, ``dst``:
        subgoal ids) as flat cells, for a map derived from this one."""
        self._found = (
            origins[np.concatenate(src)] if src else np.zeros(0, np.int64),
            self.sub[np.concatenate(dst)] if dst else np.zeros(0, np.int64),
            np.concatenate(wts) if wts else np.zeros(0),
        )

    def _found_ids(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        src, dst, w = self._found
        return self.sub_id[src], self.sub_id[dst], w

    def _derive(self, base: _SubgoalGraph) -> bool:
        """Build from ``base``, the subgoals of a map whose free cells are these plus a
        few more (closed now), what the whole build gives, recomputing only what the
        closed cells can change; False (nothing built) when that is not worth it.

        A cell's subgoal status depends on its 3 × 3 neighbourhood, a row's next-subgoal
        entries (±1) on that row and a column's (±Wp) on that column, so those are
        redone within a cell of the closed cells' bounding box and on its rows and
        columns. A subgoal's rays and edges depend on the free cells, moves and
        subgoals along its rays and on the next-subgoal entries of its ray cells: a
        subgoal none of whose ray cells (nor itself) lies in the box or has a changed
        entry keeps its rays and edges; the others, and new subgoals, cast theirs again.
        """
        grid = self.grid
        Hp, Wp, N = grid.Hp, grid.Wp, grid.N
        bgrid = base.grid
        if not base.usable or bgrid.fp.shape != grid.fp.shape:
            return False
        closed = np.flatnonzero(bgrid.fp[:N] & ~grid.fp[:N])
        if closed.size == 0 or np.any(grid.fp[:N] & ~bgrid.fp[:N]):
            return False
        rows, cols = np.divmod(closed, Wp)
        r0, r1 = max(int(rows.min()) - 1, 1), min(int(rows.max()) + 2, Hp - 1)
        c0, c1 = max(int(cols.min()) - 1, 1), min(int(cols.max()) + 2, Wp - 1)
        if (r1 - r0) * Wp + (c1 - c0) * Hp > N // 4:  # redoing that much costs as much
            return False
        self.changed = (slice(r0, r1), slice(c0, c1))
        self.mask = base.mask.copy()
        m2 = self.mask[:N].reshape(Hp, Wp)
        m2[r0:r1, c0:c1] = _subgoal_mask(grid.free2[r0 - 1 : r1 + 1, c0 - 1 : c1 + 1])[1:-1, 1:-1]
        self.sub = np.flatnonzero(self.mask)
        self.usable = self.sub.size <= _MAX_SUBGOALS
        if not self.usable:
            return True
        self._number_subgoals()
        touched = np.zeros(grid.fp.size, dtype=bool)  # cells whose rays may differ
        t2 = touched[:N].reshape(Hp, Wp)
        t2[r0 - 1 : r1 + 1, c0 - 1 : c1 + 1] = True
        self.next_sg = {}
        for e, block in (
            (1, np.s_[r0:r1, :]),
            (-1, np.s_[r0:r1, :]),
            (Wp, np.s_[:, c0:c1]),
            (-Wp, np.s_[:, c0:c1]),
        ):
            table = base.next_sg[e].copy()
            t = table[:N].reshape(Hp, Wp)
            fresh = self._next_subgoal(e, block)
            t2[block] |= fresh != t[block]
            t[block] = fresh
            self.next_sg[e] = table
        # Subgoals whose rays or straight edges may differ, and new ones: cast again.
        owners = base.sub[base.ray_owner]
        redo = np.zeros(grid.fp.size, dtype=bool)
        redo[owners[touched[base.ray_cells]]] = True
        redo[base.sub[touched[base.sub]]] = True
        redo |= self.mask & ~base.mask
        again = self.sub[redo[self.sub]]
        src, dst, w = base._found
        kept = ~redo[src] & self.mask[src]
        if not self.mask[dst[kept]].all():  # cannot happen (see above): build whole
            self.changed = None
            return False
        rays = ~redo[owners] & self.mask[owners]
        kept_cells, kept_owner, kept_len = base.ray_cells[rays], owners[rays], base.ray_len[rays]
        new_src, new_dst, new_w = self._cast_rays(again)
        self._keep_found(again, new_src, new_dst, new_w)
        self._found = tuple(
            np.concatenate([a[kept], b]) for a, b in zip(base._found, self._found, strict=True)
        )
        self.ray_cells = np.concatenate([kept_cells, self.ray_cells])
        self.ray_owner = self.sub_id[np.concatenate([kept_owner, again[self.ray_owner]])]
        self.ray_len = np.concatenate([kept_len, self.ray_len])
        self.graph = self._graph(self._found_ids())
        self.max_dist = self._max_dist()
        return True

    def _cast_rays(self, origins: np.ndarray) -> tuple[list, list, list]:
        """Keep the diagonal rays of the subgoals ``origins`` (flat cells), each cut
        after its first subgoal (the ray goes on as that subgoal's own), their owners
        as indices into ``origins``; return the edges they and the straight runs give,
        as lists of (origin index, target id, length) arrays."""
        cells, owner, lengths = [], [], []
        src, dst, wts = self._straight_edges(origins)
        for step, straights in self.grid.diagonals():
            for lo in range(0, origins.size, 2048):
                c, o, k = self._rays(origins[lo : lo + 2048], step)
                o = o + lo
                cells.append(c)
                owner.append(o)
                lengths.append(SQRT2 * k)
                edges = self._ray_edges(c, o, k, straights)
                for acc, new in zip((src, dst, wts), edges, strict=True):
                    acc.extend(new)
        self.ray_cells = np.concatenate(cells) if cells else np.zeros(0, np.int64)
        self.ray_owner = np.concatenate(owner) if owner else np.zeros(0, np.int64)
        self.ray_len = np.concatenate(lengths) if lengths else np.zeros(0)
        return src, dst, wts

    def _graph(self, edges: tuple[np.ndarray, np.ndarray, np.ndarray]) -> csr_array:
        """The undirected subgoal graph (CSR, sorted indices) of the found edges
        (source ids, target ids, lengths)."""
        n = self.sub.size
        i, j, w = edges
        i, j, w = np.concatenate([i, j]), np.concatenate([j, i]), np.concatenate([w, w])
        # Duplicates (found from both ends) have equal weights; keep one.
        _, first = np.unique(i * max(n, 1) + j, return_index=True)
        graph = csr_array((w[first], (i[first], j[first])), shape=(n, n))
        graph.sort_indices()
        return graph

    def _max_dist(self) -> float:
        """A bound on any finite distance, cells: at most 2 (e + √2 reach), e being
        the largest subgoal distance from one subgoal of its component, since a
        cell is a diagonal-first path (≤ √2 reach) from a subgoal."""
        e = 0.0
        if self.sub.size:
            _, comp = connected_components(self.graph, directed=False)
            reps = np.unique(comp, return_index=True)[1]
            d = dijkstra(self.graph, indices=reps, min_only=True)
            e = float(d[np.isfinite(d)].max())
        return 2.0 * (e + SQRT2 * max(self.grid.Hp, self.grid.Wp))

    def _straight_edges(self, origins: np.ndarray) -> tuple[list, list, list]:
        """Edges (origin index, subgoal id, length in cells) from each origin to the
        first subgoal along each of the four straight directions."""
        src, dst, wts = [], [], []
        for e in (1, -1, self.grid.Wp, -self.grid.Wp):
            t = self.next_sg[e][origins]
            ok = t >= 0
            src.append(np.flatnonzero(ok))
            dst.append(self.sub_id[t[ok]])
            wts.append(np.abs(t[ok] - origins[ok]) / abs(e))
        return src, dst, wts

    def _ray_edges(
        self, cells: np.ndarray, owner: np.ndarray, steps: np.ndarray, straights: tuple[int, int]
    ) -> tuple[list, list, list]:
        """Diagonal-first edges from ray origins: to a subgoal on the ray itself, else
        to the first subgoal on each straight run (``straights``) leaving a ray cell."""
        hit = self.mask[cells]
        src, dst, wts = [owner[hit]], [self.sub_id[cells[hit]]], [SQRT2 * steps[hit]]
        c, o, k = cells[~hit], owner[~hit], steps[~hit]
        for e in straights:
            t = self.next_sg[e][c]
            ok = t >= 0
            src.append(o[ok])
            dst.append(self.sub_id[t[ok]])
            wts.append(SQRT2 * k[ok] + np.abs(t[ok] - c[ok]) / abs(e))
        return src, dst, wts

    def _next_subgoal(self, e: int, block: tuple[slice, slice] = np.s_[:, :]) -> np.ndarray:
        """For each cell of ``block`` of the padded grid (whole rows for ``e = ±1``,
        whole columns for ``±Wp``), the first subgoal strictly beyond it in direction
        ``e`` within its free run, else -1: ``(rows, cols)`` int32."""
        grid = self.grid
        Hp, Wp = grid.Hp, grid.Wp
        axis = 1 if abs(e) == 1 else 0
        sg = self.mask[: grid.N].reshape(Hp, Wp)[block]
        blocked = ~grid.free2[block]
        rows = np.arange(Hp, dtype=np.int64)[block[0]]
        cols = np.arange(Wp, dtype=np.int64)[block[1]]
        idx = rows[:, None] * Wp + cols[None, :]  # flat indices of the block's cells
        big = np.int64(grid.N + 1)
        if e > 0:
            rev = (slice(None), slice(None, None, -1)) if axis == 1 else slice(None, None, -1)
            nsg = np.minimum.accumulate(np.where(sg, idx, big)[rev], axis=axis)[rev]
            nbl = np.minimum.accumulate(np.where(blocked, idx, big)[rev], axis=axis)[rev]
            nsg = _shift2(nsg, -1, axis, big)
            nbl = _shift2(nbl, -1, axis, big)
            ok = nsg < nbl
        else:
            nsg = np.maximum.accumulate(np.where(sg, idx, -1), axis=axis)
            nbl = np.maximum.accumulate(np.where(blocked, idx, -1), axis=axis)
            nsg = _shift2(nsg, 1, axis, -1)
            nbl = _shift2(nbl, 1, axis, -1)
            ok = nsg > nbl
        return np.where(ok & (nsg >= 0), nsg, -1).astype(np.int32)

    def _rays(self, origins: np.ndarray, step: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cells of the diagonal rays from ``origins`` along ``step``, each ray cut
        after its first subgoal: (cells, origin index, number of moves)."""
        grid = self.grid
        reach = min(grid.Hp, grid.Wp)
        k = np.arange(1, reach + 1)
        cells = origins[:, None] + step * k[None, :]
        np.clip(cells, 0, grid.fp.size - 1 - abs(step), out=cells)
        ok = grid.step_ok(cells - step, step)
        ok = np.logical_and.accumulate(ok, axis=1)
        # Stop after the first subgoal: cells past one are dropped.
        seen = np.cumsum(self.mask[cells] & ok, axis=1)
        keep = ok & ((seen == 0) | ((seen == 1) & self.mask[cells]))
        o, j = np.nonzero(keep)
        return cells[o, j], o, j + 1

    # -- per goal ----------------------------------------------------------------
    def seeded_field(self, fg: int) -> np.ndarray:
        """Flat distances (cells) to the goal at flat index ``fg`` along the
        diagonal-first paths from the goal and every subgoal (step 3, before the
        straight scans); ``inf`` elsewhere."""
        origin = np.array([fg])
        rays = [(self._rays(origin, step), straights) for step, straights in self.grid.diagonals()]
        seeds = self._seed_distances(fg, rays)
        dist = np.full(self.grid.fp.size, np.inf)
        dist[self.sub] = seeds
        dist[fg] = 0.0
        np.minimum.at(dist, self.ray_cells, seeds[self.ray_owner] + self.ray_len)
        for (c, _, k), _ in rays:
            dist[c] = np.minimum(dist[c], SQRT2 * k)
        return dist

    def _seed_distances(self, fg: int, rays: list) -> np.ndarray:
        """Exact distance (cells) from the goal to every subgoal; ``rays`` are the
        goal's diagonal rays with their straight directions."""
        n = self.sub.size
        if n == 0:
            return np.zeros(0)
        if self.mask[fg]:
            return dijkstra(self.graph, indices=int(self.sub_id[fg]))
        _, dst, wts = self._straight_edges(np.array([fg]))
        for (c, o, k), straights in rays:
            _, more_dst, more_wts = self._ray_edges(c, o, k, straights)
            dst += more_dst
            wts += more_wts
        dst_a, w_a = np.concatenate(dst), np.concatenate(wts)
        # The goal is node n with out-edges only (distances from it are all we need).
        g = self.graph
        indptr = np.concatenate([g.indptr, [g.indptr[-1] + dst_a.size]])
        aug = csr_array(
            (np.concatenate([g.data, w_a]), np.concatenate([g.indices, dst_a]), indptr),
            shape=(n + 1, n + 1),
        )
        return dijkstra(aug, indices=n)[:n]


def _run_ids(f2: np.ndarray, axis: int) -> np.ndarray:
    """Per cell of ``f2`` (bool), the number of free runs along ``axis`` that start at
    or before it in its row (``axis=1``) or column (``axis=0``)."""
    if axis == 1:
        before = np.pad(f2[:, :-1], ((0, 0), (1, 0)))
    else:
        before = np.pad(f2[:-1, :], ((1, 0), (0, 0)))
    return np.cumsum(f2 & ~before, axis=axis, dtype=np.int64)


def _subgoal_mask(free2: np.ndarray) -> np.ndarray:
    """Subgoals of a padded grid: free cells with a blocked diagonal neighbour and
    both cells beside that diagonal free (a convex obstacle corner)."""
    sg = np.zeros_like(free2)
    mid = free2[1:-1, 1:-1]
    for dr in (-1, 1):
        for dc in (-1, 1):
            rows = slice(1 + dr, free2.shape[0] - 1 + dr)
            cols = slice(1 + dc, free2.shape[1] - 1 + dc)
            sg[1:-1, 1:-1] |= mid & ~free2[rows, cols] & free2[rows, 1:-1] & free2[1:-1, cols]
    return sg


class _ScanLayout:
    """Run ids and offsets for the segmented row and column scans (``_scan``) of
    one grid whose finite distances are at most ``max_dist`` cells; from ``base``'s
    (the layout of a map that differs only in the rows ``changed[0]`` and the
    columns ``changed[1]``) where the offsets' scale is the same."""

    def __init__(
        self,
        grid: _PaddedGrid,
        max_dist: float,
        base: _ScanLayout | None = None,
        changed: tuple[slice, slice] | None = None,
    ) -> None:
        Hp, Wp = grid.Hp, grid.Wp
        f2 = grid.free2
        # Scan offsets position ± big · run id (see _scan): big exceeds twice any
        # distance plus any position, so values crossing a blocked cell land above
        # big / 2 and true ones below.
        reach = max(Hp, Wp)
        big = 2.0 ** math.ceil(math.log2(4.0 * (max_dist + reach + 1.0)))
        self.big = big
        col = np.arange(Wp, dtype=float)[None, :]
        row = np.arange(Hp, dtype=float)[:, None]
        rows, cols = np.s_[:], np.s_[:]
        if base is not None and changed is not None and base.big == big:
            # Run ids count along each row (column) alone: only the changed ones move.
            rows, cols = changed
            offsets = {axis: tuple(a.copy() for a in pair) for axis, pair in base.offsets.items()}
            self.runs = {axis: counts.copy() for axis, counts in base.runs.items()}
        else:
            offsets = {axis: (np.empty((Hp, Wp)), np.empty((Hp, Wp))) for axis in (1, 0)}
            self.runs = {1: np.zeros(Hp, dtype=np.int64), 0: np.zeros(Wp, dtype=np.int64)}
        seg_col = _run_ids(f2[rows, :], axis=1)
        seg_row = _run_ids(f2[:, cols], axis=0)
        offsets[1][0][rows, :] = col + big * seg_col
        offsets[1][1][rows, :] = (Wp - 1 - col) - big * seg_col
        offsets[0][0][:, cols] = row + big * seg_row
        offsets[0][1][:, cols] = (Hp - 1 - row) - big * seg_row
        self.offsets = offsets
        self.runs[1][rows] = seg_col.max(axis=1, initial=0)  # runs per row, per column
        self.runs[0][cols] = seg_row.max(axis=0, initial=0)
        max_seg = int(max(self.runs[1].max(initial=0), self.runs[0].max(initial=0)))
        # Rounding in d - offset + offset is a few ulps of the largest offset.
        self.tol = 64.0 * float(np.spacing(big * (max_seg + 1) + reach))

    def spread(self, d2: np.ndarray, outside: np.ndarray) -> None:
        """In place: straight runs along rows, then columns, from every finite value
        of ``d2`` (padded ``(Hp, Wp)``, cells); ``inf`` where ``outside``."""
        tmp = np.empty_like(d2)
        # Clearing ``outside`` after each axis also keeps values that the row scan
        # left on blocked cells out of the column scan.
        for axis in (1, 0):
            _scan(d2, *self.offsets[axis], axis, tmp)
            np.copyto(d2, np.inf, where=outside)
        np.copyto(d2, np.inf, where=d2 > self.big / 2)


class _GridIndex(_PaddedGrid):
    """Everything about one ``free`` array that does not depend on the goal: the
    subgoal graph (built on the first ``field`` or ``distances_to``), a whole field's
    scan layout (on the first ``field``), the full move graph and clearance weights (on
    the first Dijkstra), behind one lock.

    An index may *adopt* a base: the index of a map whose free cells are these plus a
    few more (the robot's map before its laser's last marks). Then its move graph and
    clearance weights are derived from the base's (``move_graph``: the same values,
    updated near the closed cells only), if the base had built them. A base that is
    not ``pinned`` (a prior map, kept for every run) hands its arrays over: they are
    updated in place, and the base builds its own again if it is ever planned on.
    """

    def __init__(self, free: np.ndarray) -> None:
        super().__init__(free)
        # Too small for the per-map cache: built for one plan and dropped after it.
        self.transient = free.size < _CACHE_MIN_CELLS
        self._ready = False  # the subgoal machinery, built on the first field or lengths
        self.scan: _ScanLayout | None = None  # a whole field's, built on the first field()
        self._layout_base: weakref.ref | None = None  # the map the subgoals came from
        self._full: MoveGraph | None = None
        self._weights: dict[tuple, ClearanceWeights] = {}
        self._lock = threading.Lock()
        # From an adopted base, until used: its graph and weights, the cells it had free.
        self._base_full: MoveGraph | None = None
        self._base_weights: dict[tuple, ClearanceWeights] = {}
        self._base: weakref.ref | None = None  # the adopted index, while it lives
        self._took_over = False  # the base's move graph was taken over
        self._closed = np.zeros(0, dtype=np.int64)
        self.pinned = False  # a session's prepared map: never hands its arrays over

    def adopt(self, candidates: Sequence[_GridIndex]) -> None:
        """Take as base the candidate with a built move graph whose free cells hold
        these with the fewest more, if any."""
        best = self.closest_superset(c for c in candidates if c._full is not None)
        if best is not None:
            self._base_full, self._base_weights = best._full, best._weights
            self._base = weakref.ref(best)
            self._closed = np.flatnonzero(best.fp > self.fp)

    def closest_superset(self, candidates: Iterable[_GridIndex]) -> _GridIndex | None:
        """The candidate of this shape whose free cells hold these with the fewest
        more (at least one more), if any."""
        best, fewest = None, None
        own = int(np.count_nonzero(self.fp))
        for base in candidates:
            if base is self or base.fp.shape != self.fp.shape or np.any(self.fp > base.fp):
                continue
            more = int(np.count_nonzero(base.fp)) - own
            if more > 0 and (fewest is None or more < fewest):
                best, fewest = base, more
        return best

    def prepare(self, base: _GridIndex | None = None) -> None:
        """Build what ``field`` and ``distances_to`` need (subgoals, their graph and rays);
        from ``base``'s subgoals, if given (a prepared map whose free cells hold
        these: see ``_SubgoalGraph._derive``). A whole field's scan layout waits for
        the first ``field`` (see ``_whole_field_layout``)."""
        with self._lock:
            if self._ready:
                return
            self.subgoals = _SubgoalGraph(self, None if base is None else base.subgoals)
            self.use_subgoals = self.subgoals.usable
            if self.use_subgoals and self.subgoals.changed is not None:
                self._layout_base = weakref.ref(base)
            self._ready = True

    def _whole_field_layout(self) -> None:
        """Build the components and scan layout of a whole field (after ``prepare``):
        from the layout of the map the subgoals were derived from, if it has one."""
        with self._lock:
            if self.scan is not None:
                return
            # With no corner cutting a diagonal move implies a 4-connected detour,
            # so the components of the move graph are the 4-connected ones (0: blocked).
            self.labels = ndimage.label(self.free2)[0]
            base = None if self._layout_base is None else self._layout_base()
            base_scan = None if base is None else base.scan
            changed = self.subgoals.changed if base_scan is not None else None
            self.scan = _ScanLayout(self, self.subgoals.max_dist, base_scan, changed)
            self._layout_base = None

    @property
    def sub(self) -> np.ndarray:
        """Flat padded indices of the subgoals (after ``prepare``)."""
        return self.subgoals.sub

    @property
    def sub_graph(self) -> csr_array:
        """The subgoal graph (after ``prepare``, when ``use_subgoals``)."""
        return self.subgoals.graph

    def field(self, goal: Cell) -> np.ndarray:
        """Exact distance field (cells, padded ``(Hp, Wp)``) to ``goal``."""
        fg = self.flat(goal)
        if not self._ready:
            self.prepare(_INDEXES.prepared_base(self))
        if not self.use_subgoals:
            return self.dijkstra_field(fg)
        self._whole_field_layout()
        dist = self.subgoals.seeded_field(fg)
        d2 = dist[: self.N].reshape(self.Hp, self.Wp)
        # Only the goal's component can be reached.
        self.scan.spread(d2, self.labels != self.labels[goal[0] + 1, goal[1] + 1])
        if not self._certified(dist):
            return self.dijkstra_field(fg)
        return d2

    def distances_to(self, start: Cell, cells: np.ndarray) -> np.ndarray:
        """Exact distances (cells) from ``start`` to each of ``cells`` (``(n, 2)``
        int, unpadded), without the whole field: ``field(start)`` there, to rounding.

        ``field`` spreads the seeds (``_SubgoalGraph.seeded_field``) along whole rows,
        then whole columns. Every cell's distance is that of a seed plus a free
        diagonal-first path from it, whose straight part lies in the cell's own row
        or column run, and the seeds' diagonal rays hold the diagonal parts. So a
        cell's distance is the least of ``seeded + |offset|`` over its row run and
        its column run: one row and one column per cell, not the grid. The sums are
        rounded once, not through ``_scan``'s offsets: they may differ from
        ``field``'s in the last bits (relative 2.4e-12 at most in 68 robots' travel times).
        """
        cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        rows, cols = cells[:, 0] + 1, cells[:, 1] + 1
        fg = self.flat(start)
        if not self._ready:
            self.prepare(_INDEXES.prepared_base(self))
        if not self.use_subgoals:
            return self.dijkstra_field(fg)[rows, cols]
        seeded = self.subgoals.seeded_field(fg)[: self.N].reshape(self.Hp, self.Wp)
        free = self.free2
        out = np.full(len(cells), np.inf)
        for d, f, at, n in (
            (seeded[rows], free[rows], cols, self.Wp),  # each cell's row
            (seeded[:, cols].T, free[:, cols].T, rows, self.Hp),  # its column
        ):
            pos = np.arange(n)[None, :]
            here = at[:, None]
            before = np.where(~f & (pos < here), pos, -1).max(axis=1, keepdims=True)
            after = np.where(~f & (pos > here), pos, n).min(axis=1, keepdims=True)
            run = (pos > before) & (pos < after)  # the cell's free run
            d = np.where(run, d + np.abs(pos - here), np.inf)
            np.minimum(out, d.min(axis=1), out=out)
        out[~free[rows, cols]] = np.inf
        return out

    def _certified(self, dist: np.ndarray) -> bool:
        """Whether ``|d(a) − d(b)| ≤ step + tol`` for every allowed move."""
        tol = self.scan.tol
        n = self.N
        buf = np.empty(n)
        with np.errstate(invalid="ignore"):  # inf - inf between unreachable cells
            for s, ln in zip(self.strides, self.lengths, strict=True):
                diff = buf[: n - s]
                np.subtract(dist[s:n], dist[: n - s], out=diff)
                np.abs(diff, out=diff)
                bad = diff > ln + tol
                bad &= self.allowed[s][s:n]
                if bad.any():
                    return False
        return True

    def _full_graph(self) -> MoveGraph:
        with self._lock:
            if self._full is None:
                base_full = self._base_full
                if base_full is not None and not base_full.spent:
                    base = self._base() if self._base is not None else None
                    take = base is not None and not base.pinned and base._full is base_full
                    self._full = base_full.derive(self, self._closed, take_over=take)
                    if take:  # the base's graph and weights are this index's now
                        with base._lock:
                            base._full, base._weights = None, {}
                        self._took_over = True
                else:
                    self._full = MoveGraph(self)
                    self._base_weights = {}  # weights on another graph's edges
                self._base_full, self._base = None, None
            return self._full

    def dijkstra_field(
        self, fg: int, weights: np.ndarray | None = None, limit: float = math.inf
    ) -> np.ndarray:
        """Distance field (padded ``(Hp, Wp)``) by SciPy's Dijkstra on the full graph;
        ``weights`` replaces the move lengths (same order as the graph's data); cells
        farther than ``limit`` (same unit) stay ``inf``, and Dijkstra stops there."""
        full = self._full_graph()
        graph = full.graph if weights is None else full.with_data(weights)
        d = dijkstra(graph, indices=int(full.node_of[fg]), limit=limit)
        out = np.full(self.N, np.inf)
        out[full.nodes] = d
        return out.reshape(self.Hp, self.Wp)

    def dijkstra_toward(
        self,
        fg: int,
        sf: int,
        clearance: ClearanceCost,
        cell_size: float,
        limit: float,
        lower: np.ndarray,
    ) -> np.ndarray:
        """``dijkstra_field(fg, clearance's weights, limit)`` searched over the cells that
        may lie on a way to ``sf`` within ``limit`` only (padded ``(Hp, Wp)``, cells).

        ``lower`` (unpadded, float32, cells) is at most the cost from ``fg`` to within
        float32's rounding (the field to the same goal on a map whose free cells hold
        these: its costs are no higher). Let ``h`` be the octile distance to ``sf``
        less a millionth of it, at most the cost from there (a move costs its length or
        more). The cells searched are the free ones with ``lower + octile ≤ limit`` (in
        float32, with room for its rounding: a few more, never fewer), so they hold
        every cell with ``d(v) + h(v) ≤ limit`` and every cell on its way from
        ``fg``, where ``d + h`` is no larger. The distances are exact there; elsewhere
        among the cells searched they are no lower than exact; off them ``inf``.

        Dijkstra runs on the whole graph with the moves out of the searched cells cut
        (``inf`` in a copy of the costs)."""
        full = self._full_graph()
        costs = self.clearance_weights(clearance, cell_size)
        Hp, Wp = self.Hp, self.Wp
        (sr, sc), (gr, gc) = divmod(sf, Wp), divmod(fg, Wp)
        # Every searched cell is within ``limit`` moves of both ends (the padding ring
        # holds no free cell): a box round both.
        n = int(math.floor(limit)) + 1
        r0, r1 = max(sr - n, gr - n, 1), min(sr + n, gr + n, Hp - 2) + 1
        c0, c1 = max(sc - n, gc - n, 1), min(sc + n, gc + n, Wp - 2) + 1
        dr = np.abs(np.arange(r0 - sr, r1 - sr, dtype=np.float32))[:, None]
        dc = np.abs(np.arange(c0 - sc, c1 - sc, dtype=np.float32))[None, :]
        f = np.minimum(dr, dc)
        f *= np.float32(SQRT2 - 2.0)  # octile = dr + dc − (2 − √2) · min(dr, dc)
        f += dr
        f += dc
        f += lower[r0 - 1 : r1 - 1, c0 - 1 : c1 - 1]
        bw = c1 - c0 + 2
        inside = np.zeros((r1 - r0 + 2, bw), dtype=bool)  # the box, a ring of False round
        core = inside[1:-1, 1:-1]
        np.less_equal(f, np.float32(limit * (1.0 + 1e-5) + 1e-3), out=core)
        core &= self.free2[r0:r1, c0:c1]
        # The moves to cut leave the searched cells next to an unsearched one.
        whole = inside[:-2, 1:-1] & inside[2:, 1:-1]
        for top, left in ((1, 0), (1, 2), (0, 0), (0, 2), (2, 0), (2, 2)):
            whole &= inside[top : top + r1 - r0, left : left + c1 - c0]
        rows, cols = np.divmod(np.flatnonzero(core & ~whole), c1 - c0)
        nodes = full.node_of[(rows + r0) * Wp + cols + c0]
        at_box = (rows + 1) * bw + cols + 1
        flat_inside = inside.ravel()
        cut = []
        for k, (step, _) in enumerate(self.moves()):
            drow = round(step / Wp)  # the move's rows and columns: |column| ≤ 1
            out = ~flat_inside[at_box + drow * bw + (step - drow * Wp)]
            edges = full.edge_at[nodes[out], k]
            cut.append(edges[edges >= 0])
        data = costs.copy()
        data[np.concatenate(cut)] = np.inf
        d = dijkstra(full.with_data(data), indices=int(full.node_of[fg]), limit=limit)
        out = np.full(self.N, np.inf)
        out[full.nodes] = d
        return out.reshape(Hp, Wp)

    def clearance_weights(self, clearance: ClearanceCost, cell_size: float) -> np.ndarray:
        """Move costs (cells) of the full graph under ``clearance`` (the last two kept)."""
        key = (clearance, cell_size)
        with self._lock:
            if key in self._weights:
                return self._weights[key].costs
        full = self._full_graph()
        base = self._base_weights.get(key)
        if base is not None and not base.spent:
            weights = full.derive_weights(
                self, base, self._closed, clearance, cell_size, take_over=self._took_over
            )
        else:
            weights = full.clearance_weights(self, clearance, cell_size)
        with self._lock:
            self._base_weights = {}
            self._weights[key] = weights
            while len(self._weights) > 2:
                self._weights.pop(next(iter(self._weights)))
        return weights.costs


def _shift(x: np.ndarray, k: int) -> np.ndarray:
    """``y[f] = x[f − k]``, False where ``f − k`` is out of range."""
    y = np.zeros_like(x)
    if k > 0:
        y[k:] = x[:-k]
    elif k < 0:
        y[:k] = x[-k:]
    else:
        y[:] = x
    return y


def _shift2(x: np.ndarray, k: int, axis: int, fill) -> np.ndarray:
    """``x`` shifted by ``k`` along ``axis`` (``y[i] = x[i − k]``), ``fill`` at the edge."""
    y = np.full_like(x, fill)
    src = [slice(None)] * 2
    dst = [slice(None)] * 2
    if k > 0:
        src[axis], dst[axis] = slice(None, -k), slice(k, None)
    else:
        src[axis], dst[axis] = slice(-k, None), slice(None, k)
    y[tuple(dst)] = x[tuple(src)]
    return y


def _scan(d2: np.ndarray, off_f: np.ndarray, off_b: np.ndarray, axis: int, tmp: np.ndarray):
    """In place, both ways along ``axis``: ``d[i] = min_j d[j] + |i − j|`` over ``j``
    in the same free run.

    One ``np.minimum.accumulate`` per direction over ``d − offset``, with
    ``offset = position ± big · run id``: a later run's values are lower by ``big``
    than any earlier run's, so no value crosses a blocked cell, except into a run
    with no finite value yet, where it arrives above ``big / 2`` (cleared after).
    """
    np.subtract(d2, off_f, out=tmp)
    np.minimum.accumulate(tmp, axis=axis, out=tmp)
    tmp += off_f
    np.minimum(d2, tmp, out=d2)
    np.subtract(d2, off_b, out=tmp)
    rev = tmp[:, ::-1] if axis == 1 else tmp[::-1]
    np.minimum.accumulate(rev, axis=axis, out=rev)
    tmp += off_b
    np.minimum(d2, tmp, out=d2)


class _IndexCache:
    """A small LRU of ``_GridIndex`` keyed by the content of ``free``."""

    def __init__(self, maxsize: int = 4) -> None:
        self.maxsize = maxsize
        self._items: OrderedDict[tuple, _GridIndex] = OrderedDict()
        self._pinned: OrderedDict[tuple, _GridIndex] = OrderedDict()  # see reset
        self._lock = threading.Lock()

    def get(self, free: np.ndarray, key: tuple | None = None) -> _GridIndex:
        if free.size < _CACHE_MIN_CELLS:
            return _GridIndex(free)
        key = key if key is not None else _map_key(free)
        with self._lock:
            index = self._items.get(key)
            if index is not None:
                self._items.move_to_end(key)
                return index
        index = _GridIndex(free)
        with self._lock:
            held = list(self._items.values()) + list(self._pinned.values())
        index.adopt(held)
        with self._lock:
            self._items[key] = index
            while len(self._items) > self.maxsize:
                self._items.popitem(last=False)
        return index

    def reset(self, keep: Sequence[np.ndarray]) -> None:
        """Hold the precomputations of the maps ``keep`` alone, in that order (oldest
        first), as a fresh process holds them after planning on those maps. Those
        already held, or pinned by an earlier reset, are reused; the others are built."""
        items: OrderedDict[tuple, _GridIndex] = OrderedDict()
        for free in keep:
            if free.size < _CACHE_MIN_CELLS:
                continue
            key = _map_key(free)
            with self._lock:
                index = self._items.get(key) or self._pinned.get(key)
            items[key] = index if index is not None else _GridIndex(free)
            items[key].pinned = True
        with self._lock:
            self._items = items
            self._pinned = OrderedDict(list(items.items())[-_PINNED_MAPS:])

    def prepared_base(self, index: _GridIndex) -> _GridIndex | None:
        """The held index with its subgoals built whose free cells hold ``index``'s
        with the fewest more, if any (its subgoals derive ``index``'s)."""
        with self._lock:
            held = list(self._items.values()) + list(self._pinned.values())
        return index.closest_superset(h for h in held if h._ready and h.use_subgoals)

    def holds(self, free: np.ndarray) -> bool:
        """Whether ``free``'s precomputation is kept (then planning on it starts at once)."""
        if free.size < _CACHE_MIN_CELLS:
            return False
        key = _map_key(free)
        with self._lock:
            return key in self._items


def _map_key(free: np.ndarray) -> tuple:
    digest = hashlib.blake2b(np.packbits(free).tobytes(), digest_size=16).digest()
    return (free.shape, digest)


_INDEXES = _IndexCache()


# -- public API ----------------------------------------------------------------
def distance_field(
    free: np.ndarray,
    goal: Sequence[int],
    cell_size: float = 1.0,
    clearance: ClearanceCost | None = None,
    limit: float | None = None,
) -> np.ndarray:
    """Path length from every cell to ``goal`` over 8-connected moves.

    Args:
        free: ``(rows, cols)`` bool, True where the robot may be (C-space free).
            Not modified.
        goal: ``(row, col)`` goal cell.
        cell_size: cell edge length, m; straight moves cost ``cell_size`` and
            diagonal ones ``√2 · cell_size``.
        clearance: optional extra cost near obstacles (see ``ClearanceCost``);
            then the field is a cost in metres and is computed by Dijkstra.
        limit: largest value to compute (the unit of the field); cells beyond it
            are ``inf``. With ``clearance`` Dijkstra stops there, so a limit
            around a near goal costs a fraction of the whole field.

    Returns:
        ``(rows, cols)`` float array, m (the unit of ``cell_size``): with
        ``clearance=None`` the exact shortest 8-connected path length (no corner
        cutting, see the module docstring); ``inf`` on blocked and unreachable cells.

    Raises:
        OutsideMap: ``goal`` is outside the array.
        GoalOccupied: ``goal`` is not free.

    The goal-independent precomputation is kept for the last few maps (keyed by
    the content of ``free``), so repeated goals on one map cost only the
    per-goal work; ``DistanceFieldCache`` also keeps the fields.
    """
    free = _free_array(free)
    g = _goal_cell(free, goal, cell_size)
    field = _field(_INDEXES.get(free), g, cell_size, clearance, limit)
    if limit is not None:
        field[field > limit] = np.inf
    return field


def path_lengths(
    free: np.ndarray, start: Sequence[int], cells: np.ndarray, cell_size: float = 1.0
) -> np.ndarray:
    """Shortest path length from ``start`` to each of ``cells`` over 8-connected moves.

    What ``distance_field(free, start, cell_size)[cells[:, 0], cells[:, 1]]`` holds
    (moves are symmetric: from ``start`` or to it), to floating-point rounding (the
    sums are made in another order: a few 1e-12 relative), at a fraction of its
    cost: a few cells' rows and columns instead of the whole grid.

    Args:
        free: ``(rows, cols)`` bool, True where the robot may be (as ``distance_field``).
        start: ``(row, col)`` start cell.
        cells: ``(n, 2)`` int ``(row, col)`` cells of the grid.
        cell_size: cell edge length, m.

    Returns:
        ``(n,)`` float, m (the unit of ``cell_size``); ``inf`` at blocked and
        unreachable cells.

    Raises:
        OutsideMap: ``start`` or one of ``cells`` is outside the array.
        GoalOccupied: ``start`` is not free.
    """
    free = _free_array(free)
    s = _goal_cell(free, start, cell_size)
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    outside = (cells < 0).any(axis=1) | (cells >= free.shape).any(axis=1)
    if outside.any():
        _cell(cells[outside][0], free.shape, "cell")  # raises OutsideMap
    return _INDEXES.get(free).distances_to(s, cells) * cell_size


def start_session(prepared: Sequence[np.ndarray] = ()) -> None:
    """Forget which maps earlier work prepared, but for ``prepared`` (oldest first).

    :func:`is_prepared` lets a caller pick the cheaper of two ways to plan, and the
    two may give different paths; the answer depends on the maps planned on before.
    A run calls this first, with the maps a fresh process would have prepared by
    then (its world's prior map), so that a run gives the same result in a fresh
    process and after other runs in a warm one. The precomputation of the last few
    maps given here is kept aside (pinned), so a warm process does not build it again.
    """
    _INDEXES.reset([_free_array(f) for f in prepared])


def is_prepared(free: np.ndarray) -> bool:
    """Whether the per-map precomputation of ``free`` is at hand (one of the last few
    large maps planned on), so that a field on it costs only the per-goal work."""
    return _INDEXES.holds(_free_array(free))


def _goal_cell(free: np.ndarray, goal: Sequence[int], cell_size: float) -> Cell:
    """The checked goal cell; raises ``OutsideMap``, ``GoalOccupied``."""
    if not (cell_size > 0 and math.isfinite(cell_size)):
        raise ValueError(f"cell_size must be a finite > 0 m, got {cell_size}")
    g = _cell(goal, free.shape, "goal")
    if not free[g]:
        raise GoalOccupied(
            f"goal cell {g} is not free",
            g,
            "pick a goal in free space or reduce the inflation radius",
        )
    return g


def _start_occupied(cell: Cell) -> StartOccupied:
    return StartOccupied(
        f"start cell {cell} is not free",
        cell,
        "move the start into free space (a robot inside the inflated obstacles "
        "must back off first) or reduce the inflation radius",
    )


def _field(
    index: _GridIndex,
    goal: Cell,
    cell_size: float,
    clearance: ClearanceCost | None,
    limit: float | None = None,
) -> np.ndarray:
    fg = index.flat(goal)
    cells = math.inf if limit is None else limit / cell_size
    if clearance is None:
        d2 = index.field(goal)
    elif index.transient:
        # A small map planned on once: a graph over all its cells costs less to build
        # than a move graph of its free cells (and is kept nowhere).
        graph = cell_cost_graph(index, clearance, cell_size)
        d2 = dijkstra(graph, indices=fg, limit=cells).reshape(index.Hp, index.Wp)
    else:
        weights = index.clearance_weights(clearance, cell_size)
        d2 = index.dijkstra_field(fg, weights, cells)
    return d2[1:-1, 1:-1] * cell_size


class DistanceFieldCache:
    """Memoised distance fields, e.g. one per region entry point per world.

    Fields are keyed by (content of ``free``, goal, ``cell_size``, ``clearance``)
    and returned read-only and shared; at most ``max_fields`` are kept (each is
    ``rows · cols · 8`` bytes: 4.8 MB for 1000 × 600), least recently used first out.

    Asked for a path's field (``start`` given, with ``clearance``), the cache may hold
    a field cut short: Dijkstra stops at a cost ``limit`` of ``FIRST_REACH`` times the
    octile distance from ``start`` times the dearest move cost per cell (plus a margin),
    or covers the whole map if the start lies beyond or near that cut. A cut field is
    exact up to the cut, and a path from a start at least two moves inside it reads no
    cell beyond it (every cell a path from ``start`` steps on or checks is within one
    move of a cell cheaper than ``d(start)``), so ``extract_path`` gives the path the
    whole field gives.

    ``length_hints`` maps goal cells to fields of path lengths (m) on a map whose free
    cells hold those of every map asked about (the prior map's fields to the region
    entries): for such a goal the first cut is ``HINT_REACH`` times the start's hinted
    length instead. A cut only decides how much of the field is computed, never the
    path, so the hints change the cost of a plan, not its result.

    ``lasting`` (a cache that outlives this one, e.g. a world's over all its runs) and
    ``lasting_map`` (a map, the prior): fields to hinted goals on that map are kept
    there whole, so that later runs of the same world plan on them at once (same
    paths: a whole field gives what a cut one gives).

    On another map whose free cells are among the lasting map's (a robot's map: the
    prior less its marks), a path field to a hinted goal is first searched *toward the
    start* (``_GridIndex.dijkstra_toward``), over the cells ``v`` that may lie on a way
    of cost ``limit`` from the goal to the start: ``lower(v) + h(v) ≤ limit``, with
    ``lower`` the lasting field (costs there are no higher: fewer free cells, no lower
    penalties) and ``h`` the octile distance to the start less a millionth (a move
    costs its length or more), ``limit`` ``TOWARD_SLACK`` above the lasting field's
    cost at the start plus ``2 r``, ``r`` = (2 + penalty weight) cells. Such a field
    is exact at every cell with ``d + h ≤ limit``: Dijkstra's distances are the least
    float sums over paths, and every cell on the way to such a cell is such a cell
    (``d`` grows by at least the move's length, ``h`` falls by less). The path from
    the start reads only such cells or cells it skips either way, once
    ``d(start) + r ≤ limit`` (checked; else the cut field): each step descends by at
    least its length (the steepest descent beats the move towards the best
    neighbour, whose drop is its cost), so ``d + h ≤ d(start)`` on the path; a
    neighbour lower than the cell it is read from has ``d + h`` at most ``√2`` more,
    a side cell of a diagonal move (free, next to the path) at most ``2 + weight``
    more; a neighbour no lower is skipped with its exact or any higher value. So the
    path is the one the whole field gives. Fields searched toward a start are not
    kept (they serve that start only).
    """

    FIRST_REACH = 1.0
    """A path field's first cut: this many times the octile distance from the start,
    times the dearest move cost per cell."""
    HINT_REACH = 1.35
    """With a length hint, the first cut: this many times the hinted path length. Path
    costs (clearance cost included) on the robots' maps came to 1.03-1.41 times the
    prior map's path lengths to the entries in 30 planar runs (office_06 to office_40)."""
    TOWARD_SLACK = 0.05
    """A field searched toward the start goes this fraction above the lasting field's
    cost there (a robot's marks raised the cost of 1 in 20 such plans more than this,
    in office_25 DPE seeds 0-2)."""
    LOWER_KEPT = 8
    """Lasting fields kept as float32 for searches toward a start (the latest goals)."""
    HINT_NEAR_CELLS = 12
    """A goal without a hint of its own takes that of a hinted goal this many cells away
    at most (plus the octile distance between them): a goal moved to a stand spot."""

    def __init__(
        self,
        max_fields: int = 32,
        length_hints: dict[Cell, np.ndarray] | None = None,
        lasting: DistanceFieldCache | None = None,
        lasting_map: np.ndarray | None = None,
    ) -> None:
        if max_fields < 1:
            raise ValueError(f"max_fields must be >= 1, got {max_fields}")
        self.max_fields = max_fields
        self.length_hints = dict(length_hints or {})
        self.lasting = lasting
        self._lasting_map = None if lasting_map is None else _free_array(lasting_map)
        self._lasting_key = None if lasting_map is None else _map_key(self._lasting_map)
        self._within: dict[tuple, bool] = {}  # map key: its free cells are the lasting map's
        # Per hinted goal (the last LOWER_KEPT): its lasting field, in cells as float32.
        self._lower: dict[Cell, tuple[np.ndarray, np.ndarray]] = {}
        self.hits = 0
        self.misses = 0
        self.searched_toward = 0  # of the misses, fields searched toward a start
        self._fields: OrderedDict[tuple, tuple[np.ndarray, float]] = OrderedDict()
        self._lock = threading.Lock()

    def __len__(self) -> int:
        return len(self._fields)

    def clear(self) -> None:
        """Forget all fields."""
        with self._lock:
            self._fields.clear()

    def get(
        self,
        free: np.ndarray,
        goal: Sequence[int],
        cell_size: float = 1.0,
        clearance: ClearanceCost | None = None,
        *,
        start: Sequence[int] | None = None,
    ) -> np.ndarray:
        """``distance_field(free, goal, cell_size, clearance)``, computed once (read-only);
        with ``start`` and ``clearance``, possibly cut beyond what a path from
        ``start`` reads (``inf`` there; see the class doc)."""
        free = _free_array(free)
        g = _goal_cell(free, goal, cell_size)
        map_key = _map_key(free)
        if self.lasting is not None and map_key == self._lasting_key and g in self.length_hints:
            return self.lasting.get(free, g, cell_size, clearance)  # whole, kept there
        key = (map_key, g, float(cell_size), clearance)
        cut = start is not None and clearance is not None
        margin = 2.0 * SQRT2 * cell_size * (1.0 + clearance.weight) if cut else 0.0
        with self._lock:
            hit = self._fields.get(key)
            if hit is not None and (hit[1] == math.inf or cut and _inside(hit, start, margin)):
                self._fields.move_to_end(key)
                self.hits += 1
                return hit[0]
        index = _INDEXES.get(free, map_key)
        entry = None
        if cut:
            toward = self._toward(index, free, map_key, g, start, cell_size, clearance)
            if toward is not None:
                with self._lock:
                    self.misses += 1
                    self.searched_toward += 1
                return toward
            limit = self._first_cut(free.shape, g, start, cell_size, clearance) + 2.0 * margin
            entry = (_field(index, g, cell_size, clearance, limit), limit)
            if not _inside(entry, start, margin):
                entry = None
        if entry is None:
            entry = (_field(index, g, cell_size, clearance), math.inf)
        entry[0].setflags(write=False)
        with self._lock:
            self.misses += 1
            self._fields[key] = entry
            while len(self._fields) > self.max_fields:
                self._fields.popitem(last=False)
        return entry[0]

    def _toward(
        self,
        index: _GridIndex,
        free: np.ndarray,
        map_key: tuple,
        goal: Cell,
        start: Sequence[int],
        cell_size: float,
        clearance: ClearanceCost,
    ) -> np.ndarray | None:
        """A path field searched toward ``start`` only (``_GridIndex.dijkstra_toward``;
        not kept), or None where there is none to be had: for a hinted goal on a map
        other than the lasting map whose free cells are among that map's, from the
        goal's whole field on the lasting map (kept there; its costs bound this map's
        from below). Searched up to ``TOWARD_SLACK`` above the lasting field's cost at
        the start, plus twice the reach of what a path reads; None if the start's cost
        here leaves less than that reach (then the usual cut field is computed)."""
        if self.lasting is None or map_key == self._lasting_key or goal not in self.length_hints:
            return None
        s = int(start[0]), int(start[1])
        if not (0 <= s[0] < free.shape[0] and 0 <= s[1] < free.shape[1]):
            return None
        if not self._within_lasting(free, map_key):
            return None
        whole = self.lasting.get(self._lasting_map, goal, cell_size, clearance)
        start_lower = float(whole[s]) / cell_size
        if not math.isfinite(start_lower):
            return None
        reach = (2.0 + clearance.weight) * (1.0 + 1e-6)  # cells, see the class doc
        limit = start_lower * (1.0 + self.TOWARD_SLACK) + 2.0 * reach
        with self._lock:
            kept = self._lower.get(goal)
        if kept is None or kept[0] is not whole:
            kept = (whole, (whole / cell_size).astype(np.float32))
            with self._lock:
                self._lower[goal] = kept
                while len(self._lower) > self.LOWER_KEPT:
                    self._lower.pop(next(iter(self._lower)))
        sf = index.flat(s)
        d2 = index.dijkstra_toward(index.flat(goal), sf, clearance, cell_size, limit, kept[1])
        if not d2.flat[sf] + reach <= limit:
            return None
        field = d2[1:-1, 1:-1] * cell_size
        field.setflags(write=False)
        return field

    def _within_lasting(self, free: np.ndarray, map_key: tuple) -> bool:
        """Whether every free cell of ``free`` is free on the lasting map."""
        with self._lock:
            known = self._within.get(map_key)
        if known is None:
            lasting = self._lasting_map
            known = lasting.shape == free.shape and not np.any(free & ~lasting)
            with self._lock:
                self._within[map_key] = known
                while len(self._within) > 8:
                    self._within.pop(next(iter(self._within)))
        return known

    def _first_cut(
        self, shape, goal: Cell, start: Sequence[int], cell_size: float, clearance: ClearanceCost
    ) -> float:
        """Where a path field from ``start`` is first cut, m of cost (before the margin)."""
        near, extra = self._hint_near(goal)
        if near is not None and near.shape == shape:
            length = float(near[int(start[0]), int(start[1])]) + extra * cell_size
            if math.isfinite(length):
                return self.HINT_REACH * length
        return self.FIRST_REACH * _octile(start, goal) * cell_size * (1.0 + clearance.weight)

    def _hint_near(self, goal: Cell) -> tuple[np.ndarray | None, float]:
        """The length hint of ``goal``, or of the hinted goal nearest it within
        ``HINT_NEAR_CELLS`` (a goal moved off an entry to room to turn), with the octile
        distance (cells) between the two; (None, 0) when there is none."""
        hint = self.length_hints.get(goal)
        if hint is not None:
            return hint, 0.0
        best, gap = None, math.inf
        for cell, field in self.length_hints.items():
            if max(abs(cell[0] - goal[0]), abs(cell[1] - goal[1])) <= self.HINT_NEAR_CELLS:
                d = _octile(cell, goal)
                if d < gap:
                    best, gap = field, d
        return best, (0.0 if best is None else gap)


def _octile(a: Sequence[int], b: Sequence[int]) -> float:
    """Octile distance between two cells, cells."""
    dr, dc = abs(int(a[0]) - int(b[0])), abs(int(a[1]) - int(b[1]))
    return max(dr, dc) + (SQRT2 - 1.0) * min(dr, dc)


def _inside(entry: tuple[np.ndarray, float], start: Sequence[int], margin: float) -> bool:
    """Whether a (field, cut) holds ``start`` at least ``margin`` inside its cut."""
    field, limit = entry
    r, c = int(start[0]), int(start[1])
    if not (0 <= r < field.shape[0] and 0 <= c < field.shape[1]):
        return False
    return bool(field[r, c] + margin <= limit)


# Moves as (d_row, d_col, length in cells), straight ones first.
_MOVES = ((-1, 0, 1.0), (1, 0, 1.0), (0, -1, 1.0), (0, 1, 1.0)) + tuple(
    (dr, dc, SQRT2) for dr in (-1, 1) for dc in (-1, 1)
)


def extract_path(
    dist: np.ndarray, start: Sequence[int], *, free: np.ndarray | None = None
) -> np.ndarray:
    """The cell path from ``start`` down ``dist`` to its goal (the cell where it is 0).

    Each step goes to the allowed 8-neighbour with the steepest descent, drop in
    ``dist`` per unit of move length (ties go to the previous direction, then
    straight moves). On an exact field (``clearance=None``) every such step is
    tight, ``dist[here] = dist[next] + move cost``, so the path is a shortest one
    and its length equals ``dist[start]``. On a clearance field it descends the
    cost, keeping off walls.

    Args:
        dist: ``(rows, cols)`` field from ``distance_field``; not modified.
        start: ``(row, col)`` start cell.
        free: the map, only to tell a blocked start (``StartOccupied``) from an
            unreachable one (``NoPathFound``).

    Returns:
        ``(K, 2)`` int array of ``(row, col)``, ``start`` first and the goal last.

    Raises:
        OutsideMap, StartOccupied, NoPathFound.
    """
    d = np.asarray(dist, dtype=float)
    if d.ndim != 2:
        raise ValueError(f"dist must be a 2-D array, got shape {d.shape}")
    s = _cell(start, d.shape, "start")
    if free is not None and _free_array(free).shape != d.shape:
        raise ValueError(f"free has shape {np.shape(free)}, dist {d.shape}; they must match")
    if free is not None and not _free_array(free)[s]:
        raise _start_occupied(s)
    if not np.isfinite(d[s]):
        raise NoPathFound(
            f"no path from {s} to the goal",
            s,
            "the start's free region is cut off from the goal's: check for a closed "
            "door or an inflation radius wider than a doorway",
        )
    H, W = d.shape
    Wp = W + 2
    padded = np.full((H + 2, Wp), np.inf)
    padded[1:-1, 1:-1] = d
    get = padded.ravel().item
    moves = [(dr * Wp + dc, dr * Wp if dc else 0, dc if dr else 0, ln) for dr, dc, ln in _MOVES]
    f = (s[0] + 1) * Wp + s[1] + 1
    here = get(f)
    out = [f]
    prev = -1
    inf = math.inf
    for _ in range(H * W):
        if here == 0.0:
            break
        best_k, best = -1, 0.0
        slopes = [0.0] * 8
        for k, (o, o1, o2, ln) in enumerate(moves):
            v = get(f + o)
            if v >= here or (o1 and (get(f + o1) == inf or get(f + o2) == inf)):
                continue
            slope = (here - v) / ln
            slopes[k] = slope
            if slope > best:
                best_k, best = k, slope
        if best_k < 0:
            r, c = divmod(f, Wp)
            raise NoPathFound(
                f"dist has no descent at {(r - 1, c - 1)} (value {here})",
                (r - 1, c - 1),
                "pass a field from distance_field(); its only minimum is the goal",
            )
        if prev >= 0 and slopes[prev] >= best * (1.0 - 1e-9):
            best_k = prev
        else:
            best_k = next(k for k in range(8) if slopes[k] >= best * (1.0 - 1e-9))
        prev = best_k
        f += moves[best_k][0]
        here = get(f)
        out.append(f)
    path = np.array(out, dtype=np.int64)
    return np.stack([path // Wp - 1, path % Wp - 1], axis=1)


def _ceil_div(a: np.ndarray, b: int) -> np.ndarray:
    return -((-a) // b)


def line_of_sight(free: np.ndarray, a: Sequence[int], b: Sequence[int]) -> bool:
    """Whether the straight segment between the centres of cells ``a`` and ``b``
    touches only free cells (closed squares; ``(row, col)`` cells in the map)."""
    free = _free_array(free)
    return _clear(free, _cell(a, free.shape, "segment start"), _cell(b, free.shape, "segment end"))


def _clear(free: np.ndarray, a: Cell, b: Cell) -> bool:
    """Whether every cell the segment between cells ``a`` and ``b`` touches is free."""
    return bool(_clear_from(free, a, np.array([b]))[0])


def _clear_from(free: np.ndarray, a: Cell, ends: np.ndarray) -> np.ndarray:
    """Per cell ``b`` of ``ends`` ``(n, 2)``: whether every cell the segment between the
    centres of ``a`` and ``b`` touches is free, all segments at once.

    The cells touched are a supercover: every cell whose closed square the segment
    touches (a segment through a lattice corner takes all four cells around it,
    matching the no-corner-cutting rule)."""
    ends = np.asarray(ends, dtype=np.int64).reshape(-1, 2)
    r0 = np.full(len(ends), a[0], dtype=np.int64)
    c0 = np.full(len(ends), a[1], dtype=np.int64)
    r1, c1 = ends[:, 0], ends[:, 1]
    # Steep segments transposed, then each run left to right.
    steep = np.abs(r1 - r0) > np.abs(c1 - c0)
    r0, c0 = np.where(steep, c0, r0), np.where(steep, r0, c0)
    r1, c1 = np.where(steep, c1, r1), np.where(steep, r1, c1)
    back = c1 < c0
    r0, r1 = np.where(back, r1, r0), np.where(back, r0, r1)
    c0, c1 = np.where(back, c1, c0), np.where(back, c0, c1)
    du, dv = c1 - c0, r1 - r0
    # One entry per (segment, column strip j), then one per cell of the strip. Strip j
    # spans x in [j, j + 1]; the segment runs from x = c0 + 1/2 to c1 + 1/2. In doubled
    # coordinates: v(X) = ((2 r0 + 1) du + (X − 2 c0 − 1) dv) / (2 du).
    strips = du + 1
    seg = np.repeat(np.arange(len(ends)), strips)
    j = c0[seg] + np.arange(seg.size) - np.repeat(np.cumsum(strips) - strips, strips)
    c0s, c1s, r0s, dus, dvs = c0[seg], c1[seg], r0[seg], du[seg], dv[seg]
    x_lo = np.maximum(2 * j, 2 * c0s + 1)
    x_hi = np.minimum(2 * j + 2, 2 * c1s + 1)
    n_lo = (2 * r0s + 1) * dus + (x_lo - 2 * c0s - 1) * dvs
    n_hi = (2 * r0s + 1) * dus + (x_hi - 2 * c0s - 1) * dvs
    den = np.maximum(2 * dus, 1)
    point = dus == 0  # a == b: its own cell
    lo = np.where(point, r0s, _ceil_div(np.minimum(n_lo, n_hi), den) - 1)
    hi = np.where(point, r0s, np.maximum(n_lo, n_hi) // den)
    width = hi - lo + 1
    strip = np.repeat(np.arange(seg.size), width)
    rows = lo[strip] + np.arange(strip.size) - np.repeat(np.cumsum(width) - width, width)
    cols = j[strip]
    flip = steep[seg[strip]]
    blocked = ~free[np.where(flip, cols, rows), np.where(flip, rows, cols)]
    return np.bincount(seg[strip], weights=blocked, minlength=len(ends)) == 0


_BISECT_AT_ONCE = 32
"""``simplify_path`` checks the candidates left for a bisection all at once when there
are at most this many."""


def simplify_path(path: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Waypoints of ``path`` joined by straight segments in line of sight.

    Greedy: from each waypoint, the next is the farthest later path cell found by
    galloping then bisecting whose segment touches only free cells
    (``line_of_sight``). Every segment of the result is checked; the first and
    last cells are kept. (The sight lines a waypoint's search may ask are checked
    together, which gives the same waypoints.)

    Args:
        path: ``(K, 2)`` ``(row, col)`` cells, e.g. from ``extract_path``.
        free: ``(rows, cols)`` bool map the path was planned on (C-space free).

    Returns:
        ``(K', 2)`` int array, ``K' ≤ K``, a subsequence of ``path``.

    Raises:
        ValueError: two consecutive path cells are not in line of sight (not a
            path on ``free``).
    """
    free = _free_array(free)
    p = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    off = ~np.all((p >= 0) & (p < free.shape), axis=1)
    if off.any():
        _cell(p[int(np.argmax(off))], free.shape, "path")  # raises OutsideMap
    cells = [tuple(q) for q in p.tolist()]
    if len(p) <= 2:
        for a, b in zip(cells[:-1], cells[1:], strict=True):
            _check_step(free, a, b)
        return p.copy()

    out = [0]
    i, last = 0, len(p) - 1
    while i < last:
        # What this waypoint's search asks first: the last cell, the next, the gallop's.
        ask = [last, i + 1]
        step = 1
        while i + 2 * step < last:
            ask.append(i + 2 * step)
            step *= 2
        seen = dict(zip(ask, _clear_from(free, cells[i], p[ask]).tolist(), strict=True))
        if seen[last]:
            out.append(last)
            break
        if not seen[i + 1]:
            _check_step(free, cells[i], cells[i + 1])  # raises
        good, bad, step = i + 1, last, 1
        while i + 2 * step < last:
            j = i + 2 * step
            if not seen[j]:
                bad = j
                break
            good, step = j, 2 * step
        while bad - good > 1:
            mid = (good + bad) // 2
            if mid not in seen:
                if bad - good - 1 <= _BISECT_AT_ONCE:  # every cell the bisection may ask
                    between = _clear_from(free, cells[i], p[good + 1 : bad]).tolist()
                    seen.update(zip(range(good + 1, bad), between, strict=True))
                else:
                    seen[mid] = _clear(free, cells[i], cells[mid])
            if seen[mid]:
                good = mid
            else:
                bad = mid
        out.append(good)
        i = good
    return p[out]


def _check_step(free: np.ndarray, a: Cell, b: Cell) -> None:
    if not _clear(free, a, b):
        raise ValueError(f"path step {a} -> {b} is not in line of sight on free")


def plan_path(
    free: np.ndarray,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    cell_size: float = 1.0,
    clearance: ClearanceCost | None = None,
    simplify: bool = True,
) -> np.ndarray:
    """Waypoints ``(K, 2)`` of ``(row, col)`` from ``start`` to ``goal``: the field,
    the descent and (when ``simplify``) line-of-sight simplification in one call.

    Raises:
        OutsideMap, StartOccupied, GoalOccupied, NoPathFound.
    """
    free = _free_array(free)
    s = _cell(start, free.shape, "start")
    if not free[s]:
        raise _start_occupied(s)
    dist = distance_field(free, goal, cell_size, clearance)
    path = extract_path(dist, s)
    return simplify_path(path, free) if simplify else path
