"""The whole 8-connected move graph of one grid, and how to update it when cells close.

A robot's own map is the prior map with a few more blocked cells each time its laser
marks something, and every such map needs its move graph (for Dijkstra) and its
clearance-cost weights. Building them costs about as much as a Dijkstra over the whole
map; *deriving* them from the last map's, where only cells near the change can differ,
costs a small fraction of that, and gives the same numbers:

- A derived graph keeps the nodes and edges of the graph it came from; a move the new
  grid no longer allows gets the length ``inf``, which Dijkstra never relaxes. With
  positive lengths Dijkstra's distances are the least fixed point of
  ``d(v) = min_u d(u) + w(u, v)`` in floating point, which does not depend on which
  dead edges or unreachable nodes the graph holds, so the fields are bit-identical to
  those of a graph built for the new grid.
- The clearance of a cell (distance to the nearest non-free cell) on the new grid is
  the smaller of its old clearance and its distance to the newly closed cells, and a
  Euclidean distance transform is exact, so the clearances, penalties and move costs
  recomputed near the change are the very values a full rebuild gives; beyond the
  penalty's radius nothing changes.

A derivation may *take over* the last map's arrays (update them in place, leaving that
graph spent) rather than copy them, when that map will not be planned on again as it is.
A small grid planned on once has no use for derivation: :func:`cell_cost_graph` builds
its costs on a graph with a node per cell (the same fixed point, as above).

The grid is a padded flat grid (``wavefront._PaddedGrid``): ``fp`` (flat free cells,
one blocked cell round the grid), ``N``, ``Hp``, ``Wp``, ``free2``, ``moves()`` and
``step_ok()``. Lengths and costs are in cells.
"""

from __future__ import annotations

import copy
import math
import threading
from collections import OrderedDict

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_array

from mjsearch.planning.grid import near_squared


class MoveGraph:
    """The 8-connected graph over the free cells of ``grid`` (built from scratch).

    Attributes:
        graph: CSR of move lengths (cells; ``inf`` on moves closed since the build).
        nodes: flat padded index of each node.
        node_of: the node of each flat index, or -1.
        edge_at: ``(nodes, 8)`` position in the graph's data of each (node, move) of
            the built grid, or -1 where that grid did not allow the move.
    """

    spent = False
    """True once a graph derived from this one took over its arrays (then it is unusable)."""

    def __init__(self, grid) -> None:
        # Only the grid's shape is kept: the grid (an index) owns its graph, and a
        # reference back would make a cycle that only the garbage collector frees.
        self.Hp, self.Wp = grid.Hp, grid.Wp
        fp = grid.fp
        nodes = np.flatnonzero(fp)
        node_of = np.full(fp.size, -1, dtype=np.int32)
        node_of[nodes] = np.arange(nodes.size, dtype=np.int32)
        ok = np.empty((nodes.size, 8), dtype=bool)
        nbr = np.empty((nodes.size, 8), dtype=np.int32)
        moves = grid.moves()
        for k, (step, _) in enumerate(moves):
            ok[:, k] = grid.step_ok(nodes, step)
            nbr[:, k] = node_of[nodes + step]
        indptr = np.zeros(nodes.size + 1, dtype=np.int64)
        np.cumsum(ok.sum(axis=1), out=indptr[1:])
        n_edges = int(indptr[-1])
        # 32-bit indices spare SciPy's Dijkstra a conversion of the whole graph per call.
        index_type = np.int32 if n_edges < 2**31 else np.int64
        self.indices = nbr[ok].astype(index_type)
        self.indptr = indptr.astype(index_type)
        self.edge_at = np.full(ok.shape, -1, dtype=np.int64)
        self.edge_at[ok] = np.arange(n_edges)
        self.lengths = np.broadcast_to(np.array([ln for _, ln in moves]), ok.shape)[ok]
        self.nodes, self.node_of = nodes, node_of
        self.graph = self.with_data(self.lengths)

    def with_data(self, data: np.ndarray) -> csr_array:
        """The graph with ``data`` (same order as :attr:`graph`'s) as its edge weights."""
        n = self.nodes.size
        return csr_array((data, self.indices, self.indptr), shape=(n, n))

    # -- derivation ----------------------------------------------------------------
    def derive(self, grid, closed: np.ndarray, take_over: bool = False) -> MoveGraph:
        """The graph of ``grid``, whose free cells are this graph's grid's less the
        flat padded indices ``closed``: the same nodes and edges, lengths updated
        within one cell of ``closed``. ``take_over``: update this graph's lengths in
        place (no copy of the whole graph) and leave this graph :attr:`spent`."""
        new = copy.copy(self)
        near = self._nodes_near(closed, 1)
        lengths = self.lengths if take_over else self.lengths.copy()
        if take_over:
            self.spent = True
            self.lengths = self.graph = None
        for k, (step, ln) in enumerate(grid.moves()):
            at = self.edge_at[near, k]
            has = at >= 0
            ok = grid.step_ok(self.nodes[near[has]], step)
            lengths[at[has]] = np.where(ok, ln, np.inf)
        new.lengths = lengths
        new.graph = new.with_data(lengths)
        return new

    def _nodes_near(self, cells: np.ndarray, pad: int) -> np.ndarray:
        """Nodes in the bounding box of the flat padded ``cells``, widened by ``pad``."""
        window = _window(cells, self.Hp, self.Wp, pad)
        rows = np.arange(window[0].start, window[0].stop)
        cols = np.arange(window[1].start, window[1].stop)
        ids = self.node_of[(rows[:, None] * self.Wp + cols[None, :]).ravel()]
        return ids[ids >= 0]

    # -- clearance cost --------------------------------------------------------------
    def clearance_weights(self, grid, clearance, cell_size: float) -> ClearanceWeights:
        """Move costs on ``grid`` (this graph's) under ``clearance`` (a
        ``wavefront.ClearanceCost``), from scratch."""
        metres, penalty = _penalties(grid, clearance, cell_size)
        costs = np.empty(self.edge_at.shape)
        nodes = self.nodes
        here = 1.0 + 0.5 * penalty[nodes]
        for k, (step, ln) in enumerate(grid.moves()):
            np.multiply(here + 0.5 * penalty[nodes + step], ln, out=costs[:, k])
        costs = costs[self.edge_at >= 0]
        costs[np.isinf(self.lengths)] = np.inf  # moves closed since the build
        return ClearanceWeights(costs, metres, penalty)

    def derive_weights(
        self,
        grid,
        base: ClearanceWeights,
        closed: np.ndarray,
        clearance,
        cell_size: float,
        take_over: bool = False,
    ) -> ClearanceWeights:
        """The move costs on ``grid`` (this derived graph's) under ``clearance``, from
        ``base``, those of the grid it was derived from, whose free cells were these
        plus the flat padded indices ``closed``. ``take_over``: update ``base``'s
        arrays in place and leave it spent."""
        reach = math.ceil(clearance.radius / cell_size)
        # Penalties change within ``reach`` cells of a closed cell; move costs within
        # one more; the clearances they read, one more again.
        window = _window(closed, grid.Hp, grid.Wp, reach + 3)
        if take_over:
            metres, penalty, costs = base.metres, base.penalty, base.costs
            base.spent = True
            base.metres = base.penalty = base.costs = None
        else:
            metres, penalty, costs = base.metres.copy(), base.penalty.copy(), base.costs.copy()
        local = np.ones(metres[window].shape, dtype=bool)
        rows, cols = np.divmod(closed, grid.Wp)
        local[rows - window[0].start, cols - window[1].start] = False
        np.minimum(
            metres[window], ndimage.distance_transform_edt(local) * cell_size, out=metres[window]
        )
        p2 = penalty[: grid.N].reshape(grid.Hp, grid.Wp)
        p2[window] = clearance.penalty_of(metres[window])
        p2[0, :] = p2[-1, :] = 0.0
        p2[:, 0] = p2[:, -1] = 0.0
        near = self._nodes_near(closed, reach + 2)
        here = 1.0 + 0.5 * penalty[self.nodes[near]]
        for k, (step, ln) in enumerate(grid.moves()):
            at = self.edge_at[near, k]
            has = at >= 0
            u = self.nodes[near[has]]
            cost = (here[has] + 0.5 * penalty[u + step]) * ln
            costs[at[has]] = np.where(grid.step_ok(u, step), cost, np.inf)
        return ClearanceWeights(costs, metres, penalty)


class ClearanceWeights:
    """One grid's move costs under a clearance cost, with what deriving them needs.

    Attributes:
        costs: move costs (cells) in the graph's data order; ``inf`` on closed moves.
        metres: ``(Hp, Wp)`` clearance of each padded cell, m (0 on non-free cells).
        penalty: flat padded penalty of each cell (extra m per m; 0 on the border).
    """

    __slots__ = ("costs", "metres", "penalty", "spent")

    def __init__(self, costs: np.ndarray, metres: np.ndarray, penalty: np.ndarray) -> None:
        self.costs, self.metres, self.penalty = costs, metres, penalty
        self.spent = False  # True once derived weights took over the arrays


def cell_cost_graph(grid, clearance, cell_size: float) -> csr_array:
    """Move costs on ``grid`` under ``clearance`` as a graph with a node per padded cell
    (``grid.N`` of them, flat padded index = node), for a small grid planned on once.

    Blocked cells are nodes too, cut off by ``inf`` moves, so there is no node list to
    build and the graph's layout depends on the grid's shape alone (kept for the last
    few shapes). The costs are those of :meth:`MoveGraph.clearance_weights`, computed
    the same way, so Dijkstra's fields on it are bit-identical (see the module doc).
    """
    n = grid.N
    # The penalty with a blank row and cell in front, so that every move's far end is
    # a slice of it.
    pad = grid.Wp + 1
    _, penalty = _penalties(grid, clearance, cell_size, front=pad, beyond=False)
    here = 1.0 + 0.5 * penalty[pad : pad + n]
    costs = np.empty((8, n))
    for k, (step, ln) in enumerate(grid.moves()):
        s = abs(step)
        ok = grid.allowed[s][s : s + n] if step > 0 else grid.allowed[s][:n]
        factor = np.where(ok, ln, np.inf)  # a positive cost times inf: a closed move
        np.add(here, 0.5 * penalty[pad + step : pad + step + n], out=costs[k])
        costs[k] *= factor
    indices, indptr = _cell_graph_layout(grid)
    return csr_array((costs.T.ravel(), indices, indptr), shape=(n, n))


def _penalties(
    grid, clearance, cell_size: float, front: int = 0, beyond: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """``(metres, penalty)`` of ``grid`` under ``clearance``: each padded cell's clearance
    ``(Hp, Wp)`` (m, 0 on non-free cells) and its penalty, flat over the padded cells
    and their tail after ``front`` blank entries (0 on the border). Not ``beyond``:
    the clearances are exact only up to a cell past ``clearance.radius`` (above it
    elsewhere, where the penalty is 0 all the same), from a transform that reaches no
    farther (``grid.near_squared``)."""
    if beyond:
        metres = ndimage.distance_transform_edt(grid.free2) * cell_size
    else:
        reach = int(math.ceil(clearance.radius / cell_size)) + 1
        metres = np.sqrt(near_squared(~grid.free2, reach), dtype=float) * cell_size
    penalty = np.zeros(front + grid.fp.size)
    p2 = penalty[front : front + grid.N].reshape(grid.Hp, grid.Wp)
    p2[1:-1, 1:-1] = clearance.penalty_of(metres[1:-1, 1:-1])
    return metres, penalty


_LAYOUTS: OrderedDict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = OrderedDict()
_LAYOUTS_LOCK = threading.Lock()
_MAX_LAYOUTS = 8


def _cell_graph_layout(grid) -> tuple[np.ndarray, np.ndarray]:
    """CSR ``indices`` and ``indptr`` of ``cell_cost_graph`` for ``grid``'s shape: eight
    moves per cell in ``grid.moves()`` order, a move off the grid pointing at its own
    cell (its cost is ``inf``)."""
    key = (grid.Hp, grid.Wp)
    with _LAYOUTS_LOCK:
        layout = _LAYOUTS.get(key)
        if layout is not None:
            _LAYOUTS.move_to_end(key)
            return layout
    n = grid.N
    cells = np.arange(n, dtype=np.int32)
    targets = np.empty((n, 8), dtype=np.int32)
    for k, (step, _) in enumerate(grid.moves()):
        t = cells + step
        targets[:, k] = np.where((t >= 0) & (t < n), t, cells)
    layout = (targets.ravel(), np.arange(0, 8 * n + 1, 8, dtype=np.int32))
    with _LAYOUTS_LOCK:
        _LAYOUTS[key] = layout
        while len(_LAYOUTS) > _MAX_LAYOUTS:
            _LAYOUTS.popitem(last=False)
    return layout


def _window(cells: np.ndarray, hp: int, wp: int, pad: int) -> tuple[slice, slice]:
    """The bounding box of the flat ``cells`` of an ``(hp, wp)`` grid, widened by ``pad``."""
    rows, cols = np.divmod(cells, wp)
    return (
        slice(max(int(rows.min()) - pad, 0), min(int(rows.max()) + pad + 1, hp)),
        slice(max(int(cols.min()) - pad, 0), min(int(cols.max()) + pad + 1, wp)),
    )
