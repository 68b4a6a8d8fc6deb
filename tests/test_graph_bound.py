"""The graph simulator's travel bound for a robot between places (``entry_travel``)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import mjsearch.sim.graph as graph
from mjsearch.planning.strategies import Decision, StrategyConfig, make_strategy
from mjsearch.planning.wavefront import extract_path
from mjsearch.sim.config import RunConfig
from mjsearch.sim.graph import TimeModel, run_episode
from mjsearch.sim.runner import graph_episode
from mjsearch.sim.search_world import TARGET_SEPARATION_M, palette_for, prepare
from mjsearch.sim.targets import Target
from mjsearch.world.semantics import load_world

V = 0.5  # m/s


class Script:
    """A strategy that plays robot ``r``'s ``plan[r]``: its k-th decision is
    ``plan[r][k]`` (the last one from then on; None when that region is no
    candidate); records each robot's travel row."""

    config = StrategyConfig()

    def __init__(self, plan: dict[int, list[int]]) -> None:
        self.plan, self.count, self.rows = plan, {r: 0 for r in plan}, []

    def decide(self, view, rng):
        r = view.robot
        k = self.count[r]
        self.count[r] += 1
        self.rows.append((r, k, view.travel[r].copy()))
        region = self.plan[r][min(k, len(self.plan[r]) - 1)]
        if region is not None and not view.candidates()[region]:
            region = None
        return Decision(region, np.zeros(view.prob.shape[0]))


# ------------------------------------------------------------ hand-built model
# Robot 0 at the origin; regions 0 (A) and 1 (B), 0.5 m apart, 20 m east. Robot 1,
# 30 m west, covers 60 small regions one after another (2.5 s each, 2.5 s between
# them): an event every 2.5 s, and at each robot 0 turns from A to B or back.
A, B, SPAWN1, TICK = (20.0, 0.0), (20.0, 0.5), (-30.0, 0.0), (-30.0, 1.25)
N_TICKS = 60


def _pingpong(entry_travel: bool):
    entries = [A, B] + [TICK] * N_TICKS
    exits = [A, B] + [(-30.0, 2.5)] * N_TICKS
    model = TimeModel.from_points(
        spawns=[(0.0, 0.0), SPAWN1],
        entries=entries,
        exits=exits,
        cover=[5.0, 5.0] + [2.5] * N_TICKS,
    )
    if not entry_travel:
        model = dataclasses.replace(model, entry_travel=None)
    prior = np.full(2 + N_TICKS, 0.5 / N_TICKS)
    prior[:2] = 0.25
    script = Script({0: [0, 1] * 200, 1: list(range(2, 2 + N_TICKS)) + [None]})
    return model, prior, script


def _run(model, prior, script, monkeypatch, **kw):
    monkeypatch.setattr(graph, "make_strategy", lambda config: script)
    pts = [np.array([p]) for p in [A, B] + [TICK] * N_TICKS]
    target = Target(0, 0, A, "red")
    return run_episode(model, prior, pts, strategy=script.config, seed=0, targets=[target], **kw)


def _entered(result, robot):
    ev = result.record["events"]
    return [e["time"] for e in ev if e["kind"] == "entered" and e["robot"] == robot]


@pytest.mark.parametrize("entry_travel", [False, True])
def test_a_robot_that_turns_at_every_event(entry_travel, monkeypatch):
    model, prior, script = _pingpong(entry_travel)
    r = _run(model, prior, script, monkeypatch, time_limit=250.0)
    if not entry_travel:
        # Through the spawn only: each turn is "go back, then to the other", so it
        # shuttles between the spawn and 1.25 m east of it and never gets there.
        assert _entered(r, 0) == [] and r.outcome == "timed_out"
        assert min(row[:2].min() for rb, k, row in script.rows if rb == 0) > 37.0
    else:
        # Through the goal's entry: on to A's entry, then 1 s to B, so every turn
        # brings it 1.5 s nearer; it arrives 40 / 1.5 · 2.5 s ≈ 67 s after the start.
        assert r.outcome == "found_all"
        assert _entered(r, 0)[0] == pytest.approx(40 / 1.5 * 2.5, abs=2.5)


def test_rows_by_hand(monkeypatch):
    model, prior, script = _pingpong(True)
    _run(model, prior, script, monkeypatch, time_limit=20.0)
    d = model.entry_travel
    assert d[0, 1] == pytest.approx(1.0) and d[0, 2] == pytest.approx(math.dist(A, TICK) / V)
    # Robot 1 enters its first region at 2.5 s: robot 0 has gone 2.5 s toward A.
    (row,) = [row for r, k, row in script.rows if (r, k) == (0, 1)]
    assert row[0] == pytest.approx(40.0 - 2.5)
    assert row[1] == pytest.approx(37.5 + 1.0)  # on to A's entry, 0.5 m to B
    # ... not the 40.006 + 2.5 back through the spawn; a tick, behind it, through it:
    assert row[2] == pytest.approx(math.dist((0, 0), TICK) / V + 2.5)
    # Then it turns toward B (via A's entry) and, 2.5 s later, back toward A: the rest
    # of the way to B and 1 s back, 38.5 − 2.5 + 1, not 37.5 + 2.5 back through the spawn.
    (row,) = [row for r, k, row in script.rows if (r, k) == (0, 2)]
    assert row[0] == pytest.approx(37.0) and row[1] == pytest.approx(36.0)
    # Its true position: 5 s along the straight way to A, (2.5, 0) m.
    true = [math.dist((2.5, 0.0), p) / V for p in (A, B, TICK)]
    assert all(row[:3] >= np.array(true) - 1e-9)


def test_without_entry_travel_the_bound_is_through_the_place_left(monkeypatch):
    model, prior, script = _pingpong(False)
    _run(model, prior, script, monkeypatch, time_limit=20.0)
    (row,) = [row for r, k, row in script.rows if (r, k) == (0, 1)]
    np.testing.assert_allclose(row[1:], model.spawn_travel[0, 1:] + 2.5)
    assert row[0] == pytest.approx(37.5)


def test_entry_travel_validation():
    m = TimeModel.from_points(
        spawns=[(0, 0)], entries=[(3, 4), (0, 1)], exits=[(3, 4), (0, 2)], cover=[5, 6]
    )
    np.testing.assert_allclose(
        m.entry_travel, [[0, math.hypot(3, 3) / V], [math.hypot(3, 3) / V, 0]]
    )
    assert not m.entry_travel.flags.writeable
    kw = dict(spawn_travel=[[1.0, 2.0]], inter=np.zeros((2, 2)), cover=[1.0, 1.0])
    with pytest.raises(ValueError, match="entry_travel must have shape"):
        TimeModel(**kw, entry_travel=[[0.0]])
    with pytest.raises(ValueError, match="zero diagonal"):
        TimeModel(**kw, entry_travel=[[0.0, 1.0], [1.0, 2.0]])
    with pytest.raises(ValueError, match="entry_travel must hold"):
        TimeModel(**kw, entry_travel=[[0.0, -1.0], [1.0, 0.0]])


def test_search_world_fills_entry_travel():
    search = prepare(load_world("office_10"), n_robots=2)
    model, tables = search.time_model(2), search.tables
    assert np.diagonal(model.entry_travel).max() == 0.0
    for n, plan in enumerate(tables.plans):
        row = tables.travel_from(*plan.entry)
        others = np.arange(len(row)) != n
        np.testing.assert_array_equal(model.entry_travel[n, others], row[others])


# ---------------------------------------------- every row is a real path's time
class _Paths:
    """Per robot and region, the path ((K, 2) points, m) whose time a travel-row entry
    is, rebuilt here from the grid: wavefront routes from a spawn or a coverage exit;
    on the way, "back along the way come, then that path" or (with ``onward``) "the
    rest of the way to the goal's entry, then the wavefront route between entries",
    the shorter; the goal's, the rest of the way."""

    def __init__(self, search, onward: bool):
        self.search, self.onward = search, onward
        self.entries = [p.entry for p in search.tables.plans]
        self.paths: dict[int, list[np.ndarray]] = {}
        self.covered: set[int] = set()
        self._routes: dict = {}

    def route(self, xy, m):
        if (xy, m) not in self._routes:
            grid, field = self.search.grid, self.search.tables.entry_fields[m]
            row, col = grid.world_to_cell(*xy)
            start = [] if grid.free[row, col] else [xy]
            cell = (row, col) if not start else grid.nearest_free(*xy, 0.5)
            cells = extract_path(field, cell)
            pts = start + [grid.cell_to_world(int(a), int(b)) for a, b in cells]
            self._routes[xy, m] = np.array(pts)
        return self._routes[xy, m]

    def stand(self, r, xy):
        self.paths[r] = [self.route(tuple(xy), m) for m in range(len(self.entries))]

    @staticmethod
    def split(path, s):
        """The way back from ``s`` m along ``path`` and the rest of it."""
        steps = np.hypot(*np.diff(path, axis=0).T)
        arc = np.concatenate([[0.0], np.cumsum(steps)])
        k = min(int(np.searchsorted(arc, s, side="right")) - 1, len(path) - 2)
        if k < 0:
            return path[:1], path
        f = 0.0 if steps[k] == 0 else min(max((s - arc[k]) / steps[k], 0.0), 1.0)
        p = path[k] + f * (path[k + 1] - path[k])
        return np.vstack([p, path[k::-1]]), np.vstack([p, path[k + 1 :]])

    def now(self, sim, r, t):
        """Robot ``r``'s paths from where it is at ``t``, and where that is."""
        if sim.mode[r] != graph._TRAVEL:
            return self.paths[r], self.paths[r][0][0]
        g = sim.goal[r]
        back, on = self.split(self.paths[r][g], (t - sim.base_t[r]) * V)
        out = []
        for m, old in enumerate(self.paths[r]):
            ways = [np.vstack([back, old])]
            if self.onward:
                ways.append(np.vstack([on, self.route(self.entries[g], m)]))
            out.append(on if m == g else min(ways, key=_length))
        return out, on[0]


def _length(path):
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


@pytest.mark.parametrize(
    ("world", "onward"), [("office_10", False), ("office_10", True), ("office_25", True)]
)
def test_every_row_is_a_real_path_and_never_below_the_true_time(world, onward, monkeypatch):
    # Replays DPE runs with each robot's true position: every travel-row entry at every
    # decision is the time of the path rebuilt here, never below the wavefront time
    # from where the robot truly is.
    search = prepare(load_world(world), n_robots=2)
    tables, grid = search.tables, search.grid
    paths = _Paths(search, onward)
    sim_cls, dpe = graph._GraphSim, make_strategy(StrategyConfig())
    seen = {"rows": 0, "moving": 0}

    class Tracked(sim_cls):
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            seen["sim"] = self
            for r, s in enumerate(search.world.spawns[:2]):
                paths.stand(r, (s.x, s.y))
            paths.covered = set()

        def travel(self, t):
            seen["t"] = t
            return super().travel(t)

        def _rebase(self, r, t):
            paths.paths[r] = paths.now(self, r, t)[0]
            super()._rebase(r, t)

        def _next(self):
            out = super()._next()
            if out is not None and out[3] is graph.EventKind.COVERED:
                n = self.region[out[2]]
                paths.stand(out[2], tables.plans[n].exit)
                paths.covered.add(n)  # inter's zero diagonal: that entry is no path
            return out

    class Checked:
        config = dpe.config

        def decide(self, view, rng):
            sim, r, t = seen["sim"], view.robot, seen["t"]
            now, xy = paths.now(sim, r, t)
            live = np.array([m not in paths.covered for m in range(len(now))])
            row = view.travel[r]
            np.testing.assert_allclose(
                row[live], np.array([_length(p) / V for p in now])[live], rtol=1e-9, atol=1e-6
            )
            true = tables.travel_from(*xy)
            assert (row[live] >= true[live] - 2 * grid.resolution / V).all()
            seen["rows"] += 1
            seen["moving"] += sim.mode[r] == graph._TRAVEL
            return dpe.decide(view, rng)

    monkeypatch.setattr(graph, "_GraphSim", Tracked)
    monkeypatch.setattr(graph, "make_strategy", lambda config: Checked())
    for seed in range(4):
        if onward:
            graph_episode(search, RunConfig(world=world, sim="graph", seed=seed))
        else:
            model = dataclasses.replace(search.time_model(2), entry_travel=None)
            run_episode(
                model,
                search.world.priors,
                search.floor_points,
                strategy=StrategyConfig(),
                seed=seed,
                palette=palette_for(3),
                min_separation=TARGET_SEPARATION_M,
            )
    assert seen["rows"] > 40 and seen["moving"] > 10
