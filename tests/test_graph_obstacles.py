"""The graph simulator with obstacles unknown to the robots (Fig. 5.4 on the graph sim)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mjsearch.sim.graph as graph
import mjsearch.sim.runner as runner
from mjsearch.planning.strategies import Decision, StrategyConfig
from mjsearch.planning.wavefront import distance_field
from mjsearch.sim.config import RunConfig
from mjsearch.sim.graph import Anchor, run_episode
from mjsearch.sim.obstacles import ObstacleTerrain
from mjsearch.sim.runner import graph_episode, run_graph
from mjsearch.sim.search_world import TARGET_SEPARATION_M, palette_for, prepare
from mjsearch.sim.targets import Target
from mjsearch.world.rasterize import rasterize
from mjsearch.world.semantics import load_world

# A ring: a west and an east room joined by a 1.2 m north lane and a 1.2 m south
# lane round a 4 m deep block. The robots start in the west room, robot 0 at the west
# end of the north lane: their short way east is the north lane; a box in that lane
# leaves only the south way.
RING = """<mujoco model="ring">
  <default>
    <default class="wall"><geom type="box" rgba="0.75 0.74 0.7 1"/></default>
    <default class="mark"><site group="5" type="box" rgba="0.2 0.5 0.9 0.2"/></default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1" pos="6 3 0"/>
    <geom name="wall_s" class="wall" size="6.05 0.05 0.6" pos="6 0 0.6"/>
    <geom name="wall_n" class="wall" size="6.05 0.05 0.6" pos="6 6.4 0.6"/>
    <geom name="wall_w" class="wall" size="0.05 3.2 0.6" pos="0 3.2 0.6"/>
    <geom name="wall_e" class="wall" size="0.05 3.2 0.6" pos="12 3.2 0.6"/>
    <geom name="block" class="wall" size="4 2 0.6" pos="6 3.2 0.6"/>
    <site name="region/west" class="mark" size="1 3.2 0.01" pos="1 3.2 0"/>
    <site name="region/north" class="mark" size="4 0.6 0.01" pos="6 5.8 0"/>
    <site name="region/south" class="mark" size="4 0.6 0.01" pos="6 0.6 0"/>
    <site name="region/east" class="mark" size="1 3.2 0.01" pos="11 3.2 0"/>
    <site name="spawn/0" class="mark" type="sphere" size="0.1" pos="1.025 5.825 0"/>
    <site name="spawn/1" class="mark" type="sphere" size="0.1" pos="1.025 4.525 0"/>
  </worldbody>
  <custom>
    <numeric name="prior/west" data="0.05"/>
    <numeric name="prior/north" data="0.05"/>
    <numeric name="prior/south" data="0.05"/>
    <numeric name="prior/east" data="0.85"/>
  </custom>
</mujoco>
"""
BOX = (6.0, 5.8, 0.25, 0.25, 0.0)  # x, y, half_x, half_y (m), yaw (rad): fills the lane
PB = StrategyConfig(name="PB")
# The same ring with the east room split into a north and a south half: from the
# spawns the way to either is the north lane, the south half's entry 6 s past the
# north half's.
RING2 = RING.replace(
    '<site name="region/east" class="mark" size="1 3.2 0.01" pos="11 3.2 0"/>',
    '<site name="region/ne" class="mark" size="1 1.6 0.01" pos="11 4.8 0"/>\n'
    '    <site name="region/se" class="mark" size="1 1.6 0.01" pos="11 1.6 0"/>',
).replace(
    '<numeric name="prior/east" data="0.85"/>',
    '<numeric name="prior/ne" data="0.45"/><numeric name="prior/se" data="0.4"/>',
)


class EntryTerrain(ObstacleTerrain):
    """``ObstacleTerrain`` with the ``Terrain``'s optional ``entry`` (the anchor at a
    region's entry), which ``ObstacleTerrain`` does not have yet."""

    def entry(self, known, region):
        anchor = self._anchor(known, *self.tables.plans[region].entry)
        row = anchor.row.copy()
        row[region] = 0.0
        return Anchor(row, known, anchor.place)


def _graph(config: RunConfig) -> dict:
    result = run_graph(config)
    result.pop("wall_time_s")
    return result


@pytest.fixture(scope="module")
def ring(tmp_path_factory):
    path = tmp_path_factory.mktemp("ring") / "ring.xml"
    path.write_text(RING)
    return prepare(load_world(path), n_robots=2)


def _episode(search, boxes, n_robots=1, strategy=PB, seed=0):
    world = search.world
    return run_episode(
        search.time_model(n_robots),
        world.priors,
        search.floor_points,
        strategy=strategy,
        seed=seed,
        n_targets=1,
        palette=palette_for(1),
        min_separation=TARGET_SEPARATION_M,
        targets=[Target(0, world.region_ids.index("east"), (11.5, 0.8), "red")],
        terrain=lambda rng, targets: ObstacleTerrain(search, boxes, n_robots),
    )


@pytest.mark.parametrize("seed", [0, 3])
def test_obstacles_are_the_full_runs(seed):
    from mjsearch.sim.episode import Episode

    config = RunConfig(world="office_06", obstacles=2, seed=seed, sidecar=False)
    episode = Episode(config)
    try:
        full, targets = episode.obstacles, [t.to_dict() for t in episode.targets]
    finally:
        episode.close()
    result = _graph(RunConfig(world="office_06", sim="graph", obstacles=2, seed=seed))
    recorded = result["graph"]["obstacles"]
    assert [(o["x"], o["y"], o["half_x"], o["half_y"], o["yaw"]) for o in recorded] == full
    assert [(t["index"], t["color"], t["position"]) for t in result["targets"]] == [
        (t["index"], t["color"], t["xy"]) for t in targets
    ]


def _run(search, config, model, terrain=None):
    """``config``'s run on ``model``, with ``terrain(search, [], 2)`` when given."""
    return run_episode(
        model,
        search.world.priors,
        search.floor_points,
        strategy=config.strategy,
        seed=config.seed,
        palette=palette_for(3),
        min_separation=TARGET_SEPARATION_M,
        time_limit=config.max_time_s,
        terrain=terrain and (lambda rng, targets: terrain(search, [], 2)),
    )


@pytest.mark.parametrize("world", ["office_10", "office_25"])
def test_no_obstacles_changes_nothing(world):
    # obstacles = 0 draws nothing and runs without a terrain; a terrain with no
    # obstacles walks every route and gives the same run, bit for bit: with the
    # terrain's entry anchors (a test terrain, and the runner's ObstacleTerrain) as
    # with the model's entry_travel.
    search = prepare(load_world(world), n_robots=2)
    for name in ("RS", "PB", "DPE"):
        for seed in (0, 1):
            strategy = StrategyConfig(name=name)
            config = RunConfig(world=world, sim="graph", seed=seed, strategy=strategy)
            plain = graph_episode(search, config)
            empty = _run(search, config, search.time_model(2), EntryTerrain)
            assert empty.to_dict() == plain.to_dict()
            assert "graph" not in _graph(config)
            assert plain.obstacles == () and empty.learned == ((), ())
            real = _run(search, config, search.time_model(2), ObstacleTerrain)
            assert real.to_dict() == plain.to_dict()  # the runner's terrain has entry anchors


def test_a_cut_route_is_blocked_where_it_meets_the_obstacle(ring):
    grid, speed = ring.grid, ring.tables.view.speed_mps
    east = ring.world.region_ids.index("east")
    clear = _episode(ring, [])
    assert [e["kind"] for e in clear.record["events"][:2]] == ["start", "entered"]
    r = _episode(ring, [BOX])
    events = r.record["events"]
    assert [e["kind"] for e in events[:3]] == ["start", "path_blocked", "entered"]
    blocked, entered = events[1], events[2]
    assert blocked["robot"] == 0 and blocked["region"] == east and entered["region"] == east
    # The route runs straight east along the lane (y = 5.825) from x = 1.025; the robot
    # radius (the C-space inflation) first touches the box 0.25 m before it.
    reach_x = BOX[0] - BOX[2] - grid.inflation_radius
    step = grid.resolution / speed
    assert blocked["time"] == pytest.approx((reach_x - 1.025) / speed, abs=2 * step)
    assert r.learned == ((0,),)
    # From there the robot knows the box: the way round by the south lane, on the map
    # with the box (computed here on its own), instead of the straight 5 m.
    box = rasterize([("rect", *BOX)], grid.shape, grid.origin, grid.resolution)
    true = grid.with_obstacles(box)
    entry = grid.world_to_cell(*ring.tables.plans[east].entry)
    field = distance_field(true.free, entry, grid.resolution)
    stand = true.nearest_free(blocked["time"] * speed + 1.025, 5.825, 0.5)
    detour = field[stand] / speed
    assert entered["time"] - blocked["time"] == pytest.approx(detour, abs=2 * step)
    straight = clear.record["events"][1]["time"] - blocked["time"]
    assert detour > straight + 2 * 4.0 / speed  # down and up round the 4 m block


def test_a_robot_learns_nothing_from_another(ring):
    # Both head east (PB without E_i) by the north lane: robot 1, behind robot 0, does
    # not learn of the box when robot 0 meets it, and meets it in its turn.
    pb = StrategyConfig(name="PB", coordination="none")
    r = _episode(ring, [BOX], n_robots=2, strategy=pb)
    blocks = [(e["robot"], e["time"]) for e in r.record["events"] if e["kind"] == "path_blocked"]
    assert [robot for robot, _ in blocks] == [0, 1]
    assert blocks[1][1] > blocks[0][1]
    assert r.learned == ((0,), (0,))


def test_coverage_takes_the_true_map(ring):
    # A box in the middle of the west room: its tour detours or moves a viewpoint.
    search = ring
    west = search.world.region_ids.index("west")
    plan = search.tables.plans[west]
    vp = plan.viewpoints[-1]
    terrain = ObstacleTerrain(search, [(vp.x, vp.y, 0.1, 0.1, 0.0)], 2)
    prior = search.tables.cover
    assert terrain.cover[west] != prior[west]
    assert math.dist(terrain.exits[west], plan.exit) > search.grid.inflation_radius
    others = [n for n in range(len(prior)) if n != west]
    assert terrain.cover[others] == pytest.approx(prior[others], rel=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_office_25_with_five_obstacles_finds_every_target(seed):
    blocked_any = False
    for name in ("RS", "PB", "DPE"):
        strategy = StrategyConfig(name=name)
        config = RunConfig(
            world="office_25", sim="graph", seed=seed, obstacles=5, strategy=strategy
        )
        result = _graph(config)
        assert result["all_found"], (name, seed, result["outcome"])
        assert len(result["graph"]["obstacles"]) == 5
        learned = result["graph"]["learned"]
        for robot in range(2):
            n = sum(e["kind"] == "path_blocked" and e["robot"] == robot for e in result["events"])
            # Each block teaches the robot at least one obstacle it did not know.
            assert (n == 0) == (learned[robot] == []) and len(learned[robot]) >= min(n, 1)
            blocked_any |= n > 0
    if seed == 0:
        assert blocked_any


def test_same_config_same_result():
    config = RunConfig(world="office_25", sim="graph", seed=3, obstacles=5)
    a, b = _graph(config), _graph(config)
    assert a == b
    assert any(e["kind"] == "path_blocked" for e in a["events"])
    other = _graph(RunConfig(world="office_25", sim="graph", seed=4, obstacles=5))
    assert other["graph"]["obstacles"] != a["graph"]["obstacles"]


class _Script:
    """Robot ``r``'s k-th decision is ``plan[r][k]`` (the last one from then on), None
    when that region is no candidate."""

    config = PB

    def __init__(self, plan):
        self.plan, self.count = plan, {r: 0 for r in plan}

    def decide(self, view, rng):
        k = self.count[view.robot]
        self.count[view.robot] += 1
        region = self.plan[view.robot][min(k, len(self.plan[view.robot]) - 1)]
        if region is not None and not view.candidates()[region]:
            region = None
        return Decision(region, np.zeros(view.prob.shape[0]))


@pytest.fixture(scope="module")
def ring2(tmp_path_factory):
    path = tmp_path_factory.mktemp("ring2") / "ring2.xml"
    path.write_text(RING2)
    return prepare(load_world(path), n_robots=2)


def _scripted(search, boxes, plan, monkeypatch):
    monkeypatch.setattr(graph, "make_strategy", lambda config: _Script(plan))
    world = search.world
    return run_episode(
        search.time_model(2),
        world.priors,
        search.floor_points,
        strategy=PB,
        seed=0,
        targets=[Target(0, world.region_ids.index("se"), (11.5, 0.8), "red")],
        terrain=lambda rng, targets: EntryTerrain(search, boxes, 2),
        time_limit=300.0,
    )


def test_on_through_the_goals_entry_meets_the_same_obstacle(ring2, monkeypatch):
    # Robot 0 heads for ne by the north lane; at 2.6 s (robot 1 enters west) it turns
    # to se, whose way is on through ne's entry (16.1 + 6 s, not back through the
    # spawn, 2.6 + 24.1 s). Without the box it gets there by that way; with it, it
    # meets the box where the trip to ne would have, and learns it.
    ids = ring2.world.region_ids
    west, ne, se = (ids.index(n) for n in ("west", "ne", "se"))
    ee = ring2.time_model(2).entry_travel
    turn = {0: [ne, se], 1: [west]}
    clear = _scripted(ring2, [], turn, monkeypatch).record["events"]
    (t1,) = [e["time"] for e in clear if e["kind"] == "entered" and e["robot"] == 1]
    (t0,) = [e["time"] for e in clear if e["kind"] == "entered" and e["robot"] == 0]
    spawn = ring2.time_model(2).spawn_travel[0]
    assert t0 == pytest.approx(t1 + (spawn[ne] - t1) + ee[ne, se])
    assert t0 < t1 + spawn[se]

    def blocks(plan):
        r = _scripted(ring2, [BOX], plan, monkeypatch)
        ev = r.record["events"]
        return [(e["time"], e["region"]) for e in ev if e["kind"] == "path_blocked"], r

    straight, _ = blocks({0: [ne], 1: [west]})
    turned, r = blocks(turn)
    assert len(straight) == 1 and turned == [(straight[0][0], se)]
    assert r.learned == ((0,), ()) and r.outcome == "found_all"
    # Then the way round by the south lane, on its own map with the box.
    assert any(e["kind"] == "entered" and e["region"] == se for e in r.record["events"])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_office_25_with_five_obstacles_and_entry_anchors(seed, monkeypatch):
    def terrain(search, boxes, n_robots):
        return EntryTerrain(search, boxes, n_robots)

    monkeypatch.setattr(runner, "obstacle_terrain", terrain)
    for name in ("RS", "PB", "DPE"):
        strategy = StrategyConfig(name=name)
        config = RunConfig(
            world="office_25", sim="graph", seed=seed, obstacles=5, strategy=strategy
        )
        a, b = _graph(config), _graph(config)
        assert a == b and a["all_found"], (name, seed, a["outcome"])
