"""Run one search from a ``RunConfig`` and produce its ``result.json``."""

from __future__ import annotations

import dataclasses
import time

from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.sim.config import RunConfig
from mjsearch.sim.graph import EpisodeResult, run_episode
from mjsearch.sim.heterogeneous import speed_scale
from mjsearch.sim.obstacles import obstacle_terrain, place_obstacles
from mjsearch.sim.result import Startup, build_result
from mjsearch.sim.search_world import (
    TARGET_SEPARATION_M,
    SearchWorld,
    fixed_targets,
    palette_for,
    prepare,
)
from mjsearch.world.semantics import load_world


def graph_episode(search_world: SearchWorld, config: RunConfig) -> EpisodeResult:
    """One region-level episode of ``config`` on a prepared world.

    With ``config.obstacles`` the boxes are drawn as the full run draws them (right
    after the targets, ``place_obstacles``), so both runs of a configuration share
    targets and obstacles; the robots do not know them (``ObstacleTerrain``).
    ``config.failures``, ``map_update`` and ``detection_prob`` go to ``run_episode``;
    ``config.robot_speeds`` scale each robot's durations (``TimeModel.speed_scale``,
    from ``sim/heterogeneous.py``).
    """
    world = search_world.world

    def terrain(rng, targets):
        boxes = place_obstacles(search_world, config.obstacles, rng, targets, config.robots)
        return obstacle_terrain(search_world, boxes, config.robots)

    model = search_world.time_model(config.robots)
    scale = speed_scale(config, search_world.tables.view.speed_mps)
    if scale is not None:  # heterogeneous team: robot k's durations × nominal / speed
        model = dataclasses.replace(model, speed_scale=scale)
    return run_episode(
        model,
        world.priors,
        search_world.floor_points,
        strategy=config.strategy,
        seed=config.seed,
        n_targets=config.targets,
        variation=config.prior_variation,
        time_limit=config.max_time_s,
        palette=palette_for(config.targets),
        min_separation=TARGET_SEPARATION_M,
        targets=fixed_targets(world),
        terrain=terrain if config.obstacles else None,
        failures=dict(config.failures),
        map_update=config.map_update,
        detection_prob=config.detection_prob,
    )


def run_graph(config: RunConfig, startup: Startup | None = None) -> dict:
    """One region-level episode (``--sim graph``); returns the result dict. ``startup``,
    when given, is told the step begun (``loading the world``, ``searching``)."""
    start = time.perf_counter()
    startup = startup or Startup()
    startup.stage = "loading the world"
    world = load_world(config.world)
    world.validate(n_robots=config.robots, robot_radius=ROBOT_RADIUS_M)
    config.check_world(len(world.regions))
    search_world = prepare(world, n_robots=config.robots)
    startup.world, startup.stage = world, "searching"
    episode = graph_episode(search_world, config)
    return build_result(
        config=config,
        world=world,
        simulator="graph",
        targets=episode.targets,
        record=episode.record,
        wall_time_s=time.perf_counter() - start,
        extra=_extra(episode) if config.obstacles else None,
    )


def _extra(episode: EpisodeResult) -> dict:
    """``result.json``'s ``graph`` key: the obstacles (as the full run records them) and,
    per robot, the indices of those on its own map at the end."""
    return {
        "graph": {
            "obstacles": [
                {"x": x, "y": y, "half_x": hx, "half_y": hy, "yaw": yaw}
                for x, y, hx, hy, yaw in episode.obstacles
            ],
            "learned": [list(k) for k in episode.learned],
        }
    }
